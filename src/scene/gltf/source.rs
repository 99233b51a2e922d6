//! Reading a .gltf or .glb file: the JSON document, the buffers it names (GLB binary chunk,
//! data: URIs, files next to it) and the encoded bytes of its images.

use super::element::ElementError;
use std::path::Path;

/// Files bigger than this are refused before they are read.
pub const MAX_FILE_BYTES: u64 = 2 << 30;

fn read_file(path: &Path) -> Result<Vec<u8>, String> {
    use std::io::Read;
    let cannot = |e: std::io::Error| format!("cannot read '{}': {e}", path.display());
    let meta = std::fs::metadata(path).map_err(cannot)?;
    // Regular files only: a URI naming /dev/zero, /dev/stdin or a FIFO has length 0 in its
    // metadata and would be read forever (or block), and a folder cannot be read at all.
    if !meta.is_file() {
        return Err(format!("'{}' is not a regular file", path.display()));
    }
    let too_big = |len: u64| format!("'{}' is {len} bytes, more than blinn reads ({MAX_FILE_BYTES})", path.display());
    if meta.len() > MAX_FILE_BYTES {
        return Err(too_big(meta.len()));
    }
    // The file may grow after the metadata was read: never read past the limit.
    let mut data = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path).map_err(cannot)?.take(MAX_FILE_BYTES + 1).read_to_end(&mut data).map_err(cannot)?;
    if data.len() as u64 > MAX_FILE_BYTES {
        return Err(too_big(data.len() as u64));
    }
    Ok(data)
}

pub const MESH_QUANTIZATION: &str = "KHR_mesh_quantization";
pub const TEXTURE_BASISU: &str = "KHR_texture_basisu";
pub const TEXTURE_WEBP: &str = "EXT_texture_webp";

/// The image a texture samples: its KHR_texture_basisu source (a KTX2) where it has one,
/// else its EXT_texture_webp source, else its plain `source` (usually the PNG or JPEG
/// fallback of either). `extensions`: the texture's extension objects gltf does not read
/// itself.
pub fn texture_image(
    extensions: Option<&serde_json::Map<String, serde_json::Value>>,
    source: Option<usize>,
) -> Option<usize> {
    extension_source(extensions, TEXTURE_BASISU).or_else(|| extension_source(extensions, TEXTURE_WEBP)).or(source)
}

/// The `source` image of a texture's extension object `name`.
fn extension_source(extensions: Option<&serde_json::Map<String, serde_json::Value>>, name: &str) -> Option<usize> {
    let source = extensions?.get(name)?.get("source")?.as_u64()?;
    usize::try_from(source).ok()
}

/// How many of the document's textures sample their EXT_texture_webp image though they also
/// have a plain `source` (a PNG or JPEG fallback that is then not read).
pub fn webp_over_fallback(document: &gltf::Document) -> usize {
    document
        .textures()
        .filter(|t| {
            let extensions = t.extensions();
            extension_source(extensions, TEXTURE_BASISU).is_none()
                && extension_source(extensions, TEXTURE_WEBP).is_some()
                && t.source().is_some()
        })
        .count()
}

/// Required extensions blinn implements itself (the attribute types of scene::gltf::geometry,
/// the buffer views of scene::gltf::meshopt).
const HANDLED_BY_BLINN: &[&str] = &[
    MESH_QUANTIZATION,
    super::meshopt::EXTENSION,
    super::draco::EXTENSION,
    super::instancing::EXTENSION,
    TEXTURE_WEBP,
];

/// Parses the file (JSON or GLB). Errors are the whole-file kind: unreadable, truncated,
/// not JSON, or invalid glTF with the paths the validator reports.
pub fn parse(path: &Path) -> Result<(gltf::Document, Option<Vec<u8>>), String> {
    let bytes = read_file(path)?;
    if bytes.starts_with(b"glTF") {
        check_glb(&bytes)?;
    }
    // Not `Gltf::from_slice`: its validation panics on a POSITION index past the accessors,
    // and `gltf` unwraps some fields its validation lets through. `check_what_gltf_assumes`
    // refuses those first, then the document is validated as `from_slice` would.
    let gltf = gltf::Gltf::from_slice_without_validation(&bytes).map_err(describe_gltf_error)?;
    let mut root = gltf.document.into_json();
    // First: without a required extension the rest of the file may not make sense (Draco's
    // accessors have no bufferView), and that is what the user needs to hear.
    if let Some(refusal) = super::extensions::refusal(&root.extensions_required) {
        return Err(refusal);
    }
    check_what_gltf_assumes(&root)?;
    // gltf 1.4 does not know these; blinn reads them itself, so gltf's check that it
    // supports every required extension must not see them.
    root.extensions_required.retain(|e| !HANDLED_BY_BLINN.contains(&e.as_str()));
    validate(&root).map_err(describe_gltf_error)?;
    Ok((gltf::Document::from_json_without_validation(root), gltf.blob))
}

/// gltf's own validation, less its one rule that does not hold for Draco: the accessors of a
/// KHR_draco_mesh_compression primitive have no bufferView (their data is in the stream).
fn validate(root: &gltf::json::Root) -> Result<(), gltf::Error> {
    use gltf::json::validation::Validate;
    let draco_accessors: std::collections::HashSet<usize> = root
        .meshes
        .iter()
        .flat_map(|m| &m.primitives)
        .filter(|p| p.extensions.as_ref().is_some_and(|e| e.others.contains_key(super::draco::EXTENSION)))
        .flat_map(|p| p.attributes.values().map(|a| a.value()).chain(p.indices.map(|i| i.value())))
        .collect();
    let exempt: std::collections::HashSet<String> =
        draco_accessors.iter().map(|i| format!("accessors[{i}].bufferView")).collect();
    let mut errors = Vec::new();
    root.validate(root, gltf::json::Path::new, &mut |path, error| {
        let path = path();
        let draco_data = matches!(error, gltf::json::validation::Error::Missing) && exempt.contains(path.as_str());
        if !draco_data {
            errors.push((path, error));
        }
    });
    if errors.is_empty() {
        Ok(())
    } else {
        Err(gltf::Error::Validation(errors))
    }
}

/// What gltf 1.4.1 assumes without checking, each a panic on a file its validation accepts
/// (the first two found by fuzz/, the rest by reading gltf's unwraps next to them):
/// - its validation hook for primitives reads `accessors[POSITION]` (for the min/max rule)
///   before the index is checked;
/// - `Image::source` unwraps `uri` when there is no `bufferView`, and `mimeType` when there is;
/// - `Camera::projection` unwraps the object its `type` names (the validation only checks
///   that one of `perspective` and `orthographic` is there).
fn check_what_gltf_assumes(root: &gltf::json::Root) -> Result<(), String> {
    use gltf::json::validation::Checked;
    for (i, texture) in root.textures.iter().enumerate() {
        let source = (texture.source.value() != u32::MAX as usize).then(|| texture.source.value());
        match texture_image(texture.extensions.as_ref().map(|e| &e.others), source) {
            None => return Err(format!("textures[{i}]: has no source (and no {TEXTURE_BASISU} source)")),
            Some(image) if image >= root.images.len() => {
                return Err(format!(
                    "textures[{i}]: its image {image} does not exist (the file has {})",
                    root.images.len()
                ))
            }
            Some(_) => {}
        }
    }
    let positions = Checked::Valid(gltf::Semantic::Positions);
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            if let Some(index) = prim.attributes.get(&positions) {
                if index.value() >= root.accessors.len() {
                    return Err(format!(
                        "meshes[{m}].primitives[{p}].attributes.POSITION: accessor {} does not exist (the file has {})",
                        index.value(),
                        root.accessors.len()
                    ));
                }
            }
        }
    }
    for (i, image) in root.images.iter().enumerate() {
        match (&image.buffer_view, &image.mime_type, &image.uri) {
            (Some(_), None, _) => {
                return Err(format!("images[{i}]: has a bufferView but no mimeType, which glTF requires with it"))
            }
            (None, _, None) => return Err(format!("images[{i}]: has neither a uri nor a bufferView")),
            _ => {}
        }
    }
    for (i, camera) in root.cameras.iter().enumerate() {
        let missing = match camera.type_ {
            Checked::Valid(gltf::json::camera::Type::Perspective) if camera.perspective.is_none() => "perspective",
            Checked::Valid(gltf::json::camera::Type::Orthographic) if camera.orthographic.is_none() => "orthographic",
            _ => continue,
        };
        return Err(format!("cameras[{i}]: its type is \"{missing}\" but it has no \"{missing}\" object"));
    }
    Ok(())
}

const GLB_HEADER: usize = 12;
const GLB_CHUNK_HEADER: usize = 8;

/// Checks the GLB header and chunk lengths before `gltf` reads them, for two reasons: gltf 1.4
/// subtracts the header size from the declared length unchecked (a panic on a length below
/// 12), and it reports every truncation as "could not completely read the object", without
/// saying which chunk is cut. Chunk types and everything else are left to `gltf`.
fn check_glb(bytes: &[u8]) -> Result<(), String> {
    let len = bytes.len();
    if len < GLB_HEADER {
        return Err(format!("GLB header: the file has only {len} bytes of the 12-byte header (truncated file?)"));
    }
    let u32_at = |at: usize| u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]) as usize;
    let version = u32_at(4);
    if version != 2 {
        return Err(format!("GLB header: version {version}; blinn reads glTF 2.0 (GLB version 2)"));
    }
    let declared = u32_at(8);
    if declared < GLB_HEADER {
        return Err(format!("GLB header: length {declared} is smaller than the 12-byte header itself"));
    }
    // The JSON chunk must be there; a BIN chunk follows if there are bytes after it.
    let mut at = GLB_HEADER;
    for name in ["JSON", "BIN"] {
        if name == "BIN" && at >= len {
            break;
        }
        let element = format!("GLB {name} chunk");
        if at + GLB_CHUNK_HEADER > len {
            return Err(format!(
                "{element}: its 8-byte header at byte {at} is cut off; the file ends at byte {len} (truncated file?)"
            ));
        }
        let length = u32_at(at);
        let start = at + GLB_CHUNK_HEADER;
        if length > len - start {
            return Err(format!(
                "{element}: declares {length} bytes from byte {start}, but the file ends at byte {len} (truncated file?)"
            ));
        }
        at = start + length;
    }
    if len < declared {
        return Err(format!("GLB header: length {declared}, but the file has only {len} bytes (truncated file?)"));
    }
    Ok(())
}

fn describe_gltf_error(e: gltf::Error) -> String {
    match e {
        gltf::Error::Binary(b) => format!("not a valid binary glTF (.glb): {b}"),
        gltf::Error::Deserialize(j) => format!("not valid glTF JSON: {j}"),
        gltf::Error::Validation(list) => {
            let items: Vec<String> = list
                .iter()
                .take(8)
                .map(|(path, err)| match err {
                    // gltf says only "Unsupported extension": say that the file needs it to be
                    // read at all, and what blinn does support.
                    gltf::json::validation::Error::Unsupported if path.as_str().starts_with("extensionsRequired") => {
                        format!(
                            "{path}: the file requires this extension and blinn does not support it \
                             (supported: {})",
                            super::extensions::READ.join(", ")
                        )
                    }
                    _ => format!("{path}: {err}"),
                })
                .collect();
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
            // No bytes of its own: the compressed views are decoded into it (meshopt.rs).
            gltf::buffer::Source::Bin if super::meshopt::is_fallback(&buffer) => {
                super::meshopt::fallback_bytes(&buffer)?
            }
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
        // The buffer is byteLength bytes; more in the file (GLB padding, a longer .bin) is not
        // part of it, so a buffer view reaching there is out of bounds, as glTF defines.
        let mut data = data;
        data.truncate(buffer.length());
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
