//! A glTF file repacked as one self-contained GLB: every buffer moved into the binary chunk
//! and every image into a buffer view, so that a copy can be edited as JSON and written
//! anywhere (`blinn bake-ao`'s output) without the files it named next to it.
//!
//! The JSON is the file's own (serde_json values, so properties blinn does not know survive);
//! only `buffers`, `bufferViews[*].buffer/byteOffset` and image `uri`s change.

use super::source;
use crate::error::{Error, Result};
use serde_json::{json, Value};
use std::path::Path;

/// The document and its single binary buffer.
pub struct PackedGltf {
    pub json: Value,
    pub bin: Vec<u8>,
}

const GLB_MAGIC: &[u8; 4] = b"glTF";
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

fn align4(bytes: &mut Vec<u8>, fill: u8) {
    while bytes.len() % 4 != 0 {
        bytes.push(fill);
    }
}

/// The file's JSON text: the whole file, or a GLB's first chunk (source::parse has checked
/// the GLB's structure already).
fn json_text(bytes: &[u8]) -> &[u8] {
    if !bytes.starts_with(GLB_MAGIC) {
        return bytes;
    }
    let length = u32::from_le_bytes([bytes[12], bytes[13], bytes[14], bytes[15]]) as usize;
    &bytes[20..20 + length]
}

/// The MIME type glTF needs for an image moved into a buffer view, from its bytes.
fn mime_type(bytes: &[u8]) -> Option<&'static str> {
    if bytes.starts_with(b"\x89PNG") {
        Some("image/png")
    } else if bytes.starts_with(&[0xFF, 0xD8]) {
        Some("image/jpeg")
    } else if bytes.starts_with(b"\xABKTX 20\xBB") {
        Some("image/ktx2")
    } else {
        None
    }
}

impl PackedGltf {
    /// Reads `path` (.gltf or .glb) with everything it refers to. Files whose buffers are
    /// meshopt-compressed are refused: their fallback buffers have no bytes to move.
    pub fn read(path: &Path) -> Result<PackedGltf> {
        let bad = |reason: String| Error::bad_input(path, reason);
        let (document, blob) = source::parse(path).map_err(bad)?;
        if document.extensions_used().any(|e| e == super::meshopt::EXTENSION) {
            return Err(bad(format!(
                "uses {}: blinn cannot rewrite compressed buffers; write the file without it first \
                 (gltfpack without -c)",
                super::meshopt::EXTENSION
            )));
        }
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let buffers = source::load_buffers(&document, blob, &base).map_err(|(e, r)| bad(format!("{e}: {r}")))?;
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        let mut json: Value =
            serde_json::from_slice(json_text(&bytes)).map_err(|e| bad(format!("the JSON does not parse: {e}")))?;
        let mut bin = Vec::new();
        let mut offsets = Vec::new();
        for buffer in &buffers {
            align4(&mut bin, 0);
            offsets.push(bin.len() as u64);
            bin.extend_from_slice(buffer);
        }
        for view in json["bufferViews"].as_array_mut().into_iter().flatten() {
            let buffer = view["buffer"].as_u64().unwrap_or(0) as usize;
            let offset = view["byteOffset"].as_u64().unwrap_or(0);
            view["buffer"] = json!(0);
            view["byteOffset"] = json!(offset + offsets[buffer]);
        }
        let mut packed = PackedGltf { json, bin };
        for image in document.images() {
            let i = image.index();
            if packed.json["images"][i].get("uri").is_none() {
                continue;
            }
            let encoded = source::image_bytes(&image, &buffers, &base).map_err(|e| bad(format!("images[{i}]: {e}")))?;
            let mime = mime_type(&encoded)
                .ok_or_else(|| bad(format!("images[{i}]: neither PNG, JPEG nor KTX2, so it cannot be embedded")))?;
            let view = packed.push_view(&encoded, None);
            let entry = packed.json["images"][i].as_object_mut().expect("images[i] is an object");
            entry.remove("uri");
            entry.insert("bufferView".into(), json!(view));
            entry.insert("mimeType".into(), json!(mime));
        }
        Ok(packed)
    }

    /// Appends `bytes` as a new buffer view (4-byte aligned, optionally with a `target`) and
    /// returns its index.
    pub fn push_view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        align4(&mut self.bin, 0);
        let mut view = json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() });
        if let Some(target) = target {
            view["target"] = json!(target);
        }
        self.bin.extend_from_slice(bytes);
        push(&mut self.json, "bufferViews", view)
    }

    /// The GLB file: header, JSON chunk (space padded), binary chunk (zero padded).
    pub fn to_glb(&self) -> Vec<u8> {
        let mut json = self.json.clone();
        json["buffers"] = json!([{ "byteLength": self.bin.len() }]);
        let mut text = serde_json::to_vec(&json).expect("a serde_json value always serializes");
        align4(&mut text, b' ');
        let mut bin = self.bin.clone();
        align4(&mut bin, 0);
        let total = 12 + 8 + text.len() + 8 + bin.len();
        let mut out = Vec::with_capacity(total);
        out.extend_from_slice(GLB_MAGIC);
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&(total as u32).to_le_bytes());
        for (kind, chunk) in [(CHUNK_JSON, &text), (CHUNK_BIN, &bin)] {
            out.extend_from_slice(&(chunk.len() as u32).to_le_bytes());
            out.extend_from_slice(&kind.to_le_bytes());
            out.extend_from_slice(chunk);
        }
        out
    }
}

/// Appends `value` to the top-level array `key` (created if missing); returns its index.
pub fn push(json: &mut Value, key: &str, value: Value) -> usize {
    if !json[key].is_array() {
        json[key] = json!([]);
    }
    let array = json[key].as_array_mut().expect("just made an array");
    array.push(value);
    array.len() - 1
}
