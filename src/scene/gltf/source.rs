//! Reading a .gltf or .glb file: the JSON document, the buffers it names (GLB binary chunk,
//! data: URIs, files next to it) and the encoded bytes of its images.

use std::path::Path;

/// Files bigger than this are refused before they are read.
pub const MAX_FILE_BYTES: u64 = 2 << 30;

/// An error with the element it concerns, e.g. ("buffers[1]", "cannot read 'a.bin': ...").
pub type ElementError = (String, String);

fn read_file(path: &Path) -> Result<Vec<u8>, String> {
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot read '{}': {e}", path.display()))?;
    if meta.len() > MAX_FILE_BYTES {
        return Err(format!("'{}' is {} bytes, more than blinn reads ({MAX_FILE_BYTES})", path.display(), meta.len()));
    }
    std::fs::read(path).map_err(|e| format!("cannot read '{}': {e}", path.display()))
}

/// Parses the file (JSON or GLB). Errors are the whole-file kind: unreadable, truncated,
/// not JSON, or invalid glTF with the paths the validator reports.
pub fn parse(path: &Path) -> Result<(gltf::Document, Option<Vec<u8>>), String> {
    let bytes = read_file(path)?;
    let gltf = gltf::Gltf::from_slice(&bytes).map_err(describe_gltf_error)?;
    Ok((gltf.document, gltf.blob))
}

fn describe_gltf_error(e: gltf::Error) -> String {
    match e {
        gltf::Error::Binary(b) => format!("not a valid binary glTF (.glb): {b}"),
        gltf::Error::Deserialize(j) => format!("not valid glTF JSON: {j}"),
        gltf::Error::Validation(list) => {
            let items: Vec<String> = list.iter().take(8).map(|(path, err)| format!("{path}: {err}")).collect();
            let more = if list.len() > 8 { format!(" (and {} more)", list.len() - 8) } else { String::new() };
            format!("invalid glTF: {}{more}", items.join("; "))
        }
        other => other.to_string(),
    }
}

/// Loads every buffer and checks that each has at least its declared byteLength.
pub fn load_buffers(
    document: &gltf::Document,
    blob: Option<Vec<u8>>,
    base: &Path,
) -> Result<Vec<Vec<u8>>, ElementError> {
    let mut blob = blob;
    let mut buffers = Vec::new();
    for buffer in document.buffers() {
        let element = format!("buffers[{}]", buffer.index());
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => blob
                .take()
                .ok_or_else(|| (element.clone(), "refers to the GLB binary chunk, which is missing".into()))?,
            gltf::buffer::Source::Uri(uri) => read_uri(uri, base).map_err(|e| (element.clone(), e))?,
        };
        if data.len() < buffer.length() {
            return Err((
                element,
                format!("byteLength is {} but only {} bytes are there (truncated file?)", buffer.length(), data.len()),
            ));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// The encoded bytes of an image (PNG, JPEG, ...), from a buffer view, a data: URI or a file.
pub fn image_bytes(image: &gltf::Image, buffers: &[Vec<u8>], base: &Path) -> Result<Vec<u8>, String> {
    match image.source() {
        gltf::image::Source::View { view, .. } => {
            let buffer = buffers.get(view.buffer().index()).ok_or("its buffer view names a missing buffer")?;
            let end = view.offset().checked_add(view.length()).filter(|&e| e <= buffer.len());
            match end {
                Some(end) => Ok(buffer[view.offset()..end].to_vec()),
                None => Err(format!("bufferViews[{}] lies outside its buffer", view.index())),
            }
        }
        gltf::image::Source::Uri { uri, .. } => read_uri(uri, base),
    }
}

fn read_uri(uri: &str, base: &Path) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (header, payload) = rest.split_once(',').ok_or("a data: URI without a comma")?;
        if !header.ends_with(";base64") {
            return Err("only base64 data: URIs are supported".into());
        }
        return decode_base64(payload).ok_or_else(|| "the data: URI is not valid base64".into());
    }
    if uri.contains("://") {
        return Err(format!("'{uri}' is not a local file; blinn reads only files and data: URIs"));
    }
    let relative = percent_decode(uri).ok_or_else(|| format!("'{uri}' has a bad %-escape"))?;
    read_file(&base.join(relative))
}

/// Decodes %XX escapes (glTF URIs are RFC 3986 references).
fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// Standard base64 with optional padding; `None` on any other character.
fn decode_base64(s: &str) -> Option<Vec<u8>> {
    fn value(c: u8) -> Option<u32> {
        match c {
            b'A'..=b'Z' => Some(u32::from(c - b'A')),
            b'a'..=b'z' => Some(u32::from(c - b'a') + 26),
            b'0'..=b'9' => Some(u32::from(c - b'0') + 52),
            b'+' => Some(62),
            b'/' => Some(63),
            _ => None,
        }
    }
    let trimmed = s.trim_end_matches('=');
    let mut out = Vec::with_capacity(trimmed.len() * 3 / 4);
    let mut acc = 0u32;
    let mut bits = 0;
    for c in trimmed.bytes() {
        acc = (acc << 6) | value(c)?;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_and_percent_decoding() {
        assert_eq!(decode_base64("aGVsbG8=").unwrap(), b"hello");
        assert_eq!(decode_base64("AAECAw").unwrap(), [0, 1, 2, 3]);
        assert!(decode_base64("a*b").is_none());
        assert_eq!(percent_decode("my%20file.bin").unwrap(), "my file.bin");
        assert!(percent_decode("bad%2").is_none());
    }
}
