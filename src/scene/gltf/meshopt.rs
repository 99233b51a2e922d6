//! EXT_meshopt_compression: a buffer view whose bytes are stored compressed elsewhere (in
//! another buffer, at the extension's offset) is decoded with meshoptimizer's decoder (the
//! `meshopt` crate) into the view's own place, which is often a "fallback" buffer with no data
//! of its own. Every count, stride and range is checked first, so a broken file is an error
//! naming the view, never a panic; the decoder itself is safe on untrusted input.

use super::element::ElementError;
use serde_json::Value;

pub const EXTENSION: &str = "EXT_meshopt_compression";

/// The largest fallback buffer blinn allocates: a file asking for more is broken or hostile.
const MAX_FALLBACK_BYTES: usize = 1 << 30;

/// Whether `buffer` is a fallback: it has no bytes of its own, and the decoded views fill it.
pub fn is_fallback(buffer: &gltf::Buffer) -> bool {
    buffer.extension_value(EXTENSION).and_then(|e| e.get("fallback")).and_then(Value::as_bool) == Some(true)
}

/// A fallback buffer's bytes: zeros, to be filled by decode_views.
pub fn fallback_bytes(buffer: &gltf::Buffer) -> Result<Vec<u8>, ElementError> {
    let length = buffer.length();
    if length > MAX_FALLBACK_BYTES {
        return Err((
            format!("buffers[{}]", buffer.index()),
            format!("a fallback buffer of {length} bytes, more than blinn accepts ({MAX_FALLBACK_BYTES})"),
        ));
    }
    Ok(vec![0; length])
}

/// One view's compression, as the extension states it.
struct Compressed {
    buffer: usize,
    offset: usize,
    length: usize,
    stride: usize,
    count: usize,
    mode: String,
    filter: String,
}

fn parse(ext: &Value) -> Result<Compressed, String> {
    let size = |key: &str, default: Option<usize>| -> Result<usize, String> {
        match ext.get(key) {
            Some(v) => v.as_u64().map(|v| v as usize).ok_or_else(|| format!("{key} is not a non-negative integer")),
            None => default.ok_or_else(|| format!("has no {key}")),
        }
    };
    let text = |key: &str, default: Option<&str>| -> Result<String, String> {
        match ext.get(key) {
            Some(v) => v.as_str().map(str::to_string).ok_or_else(|| format!("{key} is not a string")),
            None => default.map(str::to_string).ok_or_else(|| format!("has no {key}")),
        }
    };
    Ok(Compressed {
        buffer: size("buffer", None)?,
        offset: size("byteOffset", Some(0))?,
        length: size("byteLength", None)?,
        stride: size("byteStride", None)?,
        count: size("count", None)?,
        mode: text("mode", None)?,
        filter: text("filter", Some("NONE"))?,
    })
}

/// Decodes every compressed view of `document` into its place in `buffers`.
pub fn decode_views(document: &gltf::Document, buffers: &mut [Vec<u8>]) -> Result<(), ElementError> {
    for view in document.views() {
        let Some(ext) = view.extension_value(EXTENSION) else { continue };
        let element = format!("bufferViews[{}].extensions.{EXTENSION}", view.index());
        let c = parse(ext).map_err(|e| (element.clone(), e))?;
        let encoded = source_bytes(&c, buffers).map_err(|e| (element.clone(), e))?;
        let decoded = decode(&c, &encoded).map_err(|e| (element.clone(), e))?;
        let target = buffers
            .get_mut(view.buffer().index())
            .and_then(|b| b.get_mut(view.offset()..view.offset().checked_add(decoded.len())?))
            .filter(|_| decoded.len() <= view.length())
            .ok_or_else(|| {
                (
                    element.clone(),
                    format!("{} decoded bytes do not fit the view's {} bytes", decoded.len(), view.length()),
                )
            })?;
        target.copy_from_slice(&decoded);
    }
    Ok(())
}

fn source_bytes(c: &Compressed, buffers: &[Vec<u8>]) -> Result<Vec<u8>, String> {
    let buffer = buffers.get(c.buffer).ok_or_else(|| format!("buffer {} does not exist", c.buffer))?;
    c.offset
        .checked_add(c.length)
        .and_then(|end| buffer.get(c.offset..end))
        .map(<[u8]>::to_vec)
        .ok_or_else(|| format!("bytes {}..+{} lie outside buffer {}", c.offset, c.length, c.buffer))
}

/// The view's bytes: `count` elements of `stride` bytes, decoded by `mode`, then unfiltered.
fn decode(c: &Compressed, encoded: &[u8]) -> Result<Vec<u8>, String> {
    let ok_stride = match c.mode.as_str() {
        "ATTRIBUTES" => c.stride % 4 == 0 && (4..=256).contains(&c.stride),
        "TRIANGLES" => matches!(c.stride, 2 | 4) && c.count % 3 == 0,
        "INDICES" => matches!(c.stride, 2 | 4),
        other => return Err(format!("mode {other} is not ATTRIBUTES, TRIANGLES or INDICES")),
    };
    if !ok_stride {
        return Err(format!("byteStride {} and count {} do not suit mode {}", c.stride, c.count, c.mode));
    }
    let bytes =
        c.count.checked_mul(c.stride).filter(|&n| n <= MAX_FALLBACK_BYTES).ok_or("count x byteStride is too large")?;
    let mut out = vec![0u8; bytes];
    let (dst, src) = (out.as_mut_ptr().cast::<std::ffi::c_void>(), encoded.as_ptr());
    // SAFETY: `out` holds count * stride bytes, as each decoder writes; `encoded` is read
    // within its length, and meshoptimizer's decoders are safe on untrusted input.
    let status = unsafe {
        match c.mode.as_str() {
            "ATTRIBUTES" => meshopt::ffi::meshopt_decodeVertexBuffer(dst, c.count, c.stride, src, encoded.len()),
            "TRIANGLES" => meshopt::ffi::meshopt_decodeIndexBuffer(dst, c.count, c.stride, src, encoded.len()),
            _ => meshopt::ffi::meshopt_decodeIndexSequence(dst, c.count, c.stride, src, encoded.len()),
        }
    };
    if status != 0 {
        return Err(format!("the {} data does not decode (meshoptimizer error {status})", c.mode));
    }
    unfilter(c, &mut out)?;
    Ok(out)
}

fn unfilter(c: &Compressed, out: &mut [u8]) -> Result<(), String> {
    let dst = out.as_mut_ptr().cast::<std::ffi::c_void>();
    let suits = match c.filter.as_str() {
        "NONE" => return Ok(()),
        "OCTAHEDRAL" => matches!(c.stride, 4 | 8),
        "QUATERNION" => c.stride == 8,
        "EXPONENTIAL" => c.stride % 4 == 0,
        other => return Err(format!("filter {other} is not NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL")),
    };
    if !suits || c.mode != "ATTRIBUTES" {
        return Err(format!("filter {} does not suit mode {} with byteStride {}", c.filter, c.mode, c.stride));
    }
    // SAFETY: `out` holds count elements of stride bytes, which the filter rewrites in place.
    unsafe {
        match c.filter.as_str() {
            "OCTAHEDRAL" => meshopt::ffi::meshopt_decodeFilterOct(dst, c.count, c.stride),
            "QUATERNION" => meshopt::ffi::meshopt_decodeFilterQuat(dst, c.count, c.stride),
            _ => meshopt::ffi::meshopt_decodeFilterExp(dst, c.count, c.stride),
        }
    }
    Ok(())
}
