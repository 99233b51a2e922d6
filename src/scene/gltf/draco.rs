//! KHR_draco_mesh_compression: a primitive whose attributes and indices are one Draco stream
//! in a buffer view. The stream is decoded with the pure-Rust `draco-core` decoder into the
//! primitive's attributes (each glTF semantic found through the extension's map of Draco
//! attribute ids) and its triangle list. Every id and index is checked against what the
//! stream holds, and the decoder's output is capped, so a damaged stream is an error naming
//! the primitive, never a panic.

use super::accessor::{components, view_bytes, Floats, MAX_ELEMENTS};
use super::element::ElementError;
use draco_core::decode_limits::DecodeLimits;
use draco_core::decoder_buffer::DecoderBuffer;
use draco_core::draco_types::DataType;
use draco_core::geometry_attribute::PointAttribute;
use draco_core::mesh::Mesh;
use draco_core::mesh_decoder::MeshDecoder;
use serde_json::Value;
use std::collections::HashMap;

pub const EXTENSION: &str = "KHR_draco_mesh_compression";

/// The most decoded attribute bytes one primitive may hold: as much as blinn reads from
/// accessors of MAX_ELEMENTS elements, and far more than any model needs.
const MAX_DECODED_BYTES: u64 = 1 << 30;

/// One primitive's geometry as its Draco stream holds it: the attributes by glTF semantic
/// name (POSITION, TEXCOORD_1, ...) and the triangle list.
pub struct Decoded {
    attributes: HashMap<String, Floats>,
    pub indices: Vec<u32>,
}

impl Decoded {
    /// The decoded attribute `semantic`, `None` where the stream does not carry it (the
    /// primitive may still have it uncompressed).
    pub fn attribute(&self, semantic: &str) -> Option<&Floats> {
        self.attributes.get(semantic)
    }
}

/// Decodes `prim`'s Draco stream; `None` where it has none. `element` names the primitive
/// in errors.
pub fn decode(
    document: &gltf::Document,
    prim: &gltf::Primitive,
    buffers: &[Vec<u8>],
    element: &str,
) -> Result<Option<Decoded>, ElementError> {
    let Some(ext) = prim.extension_value(EXTENSION) else { return Ok(None) };
    let name = format!("{element}.extensions.{EXTENSION}");
    let fail = |reason: String| (name.clone(), reason);
    let view_index = ext.get("bufferView").and_then(Value::as_u64).ok_or_else(|| fail("has no bufferView".into()))?;
    let view = document
        .views()
        .nth(view_index as usize)
        .ok_or_else(|| fail(format!("bufferView {view_index} does not exist")))?;
    let bytes = view_bytes(&view, buffers).map_err(fail)?;
    let ids = attribute_ids(ext).map_err(fail)?;
    let mesh = decode_stream(bytes).map_err(|e| fail(format!("the Draco stream does not decode: {e}")))?;

    let vertex_count = mesh.num_points();
    let mut indices = Vec::with_capacity(mesh.num_faces() * 3);
    for face in mesh.faces() {
        for p in face {
            if p.0 as usize >= vertex_count {
                return Err(fail(format!("a decoded face names point {}, but the stream has {vertex_count}", p.0)));
            }
            indices.push(p.0);
        }
    }
    let mut attributes = HashMap::new();
    for (semantic, id) in ids {
        let attribute_name = format!("{name}.attributes.{semantic}");
        let accessor = prim
            .attributes()
            .find(|(s, _)| s.to_string() == semantic)
            .map(|(_, a)| a)
            .ok_or_else(|| (attribute_name.clone(), "names an attribute the primitive does not have".into()))?;
        let attribute = mesh.attribute_by_unique_id(id).ok_or_else(|| {
            (attribute_name.clone(), format!("names Draco attribute {id}, which the stream does not hold"))
        })?;
        let floats = read(attribute, &accessor, vertex_count).map_err(|e| (attribute_name.clone(), e))?;
        attributes.insert(semantic, floats);
    }
    if !attributes.contains_key("POSITION") && prim.get(&gltf::Semantic::Positions).is_some() {
        return Err(fail("does not map POSITION to a Draco attribute".into()));
    }
    Ok(Some(Decoded { attributes, indices }))
}

/// The extension's `attributes`: glTF semantic name to Draco attribute id.
fn attribute_ids(ext: &Value) -> Result<Vec<(String, u32)>, String> {
    let map = ext.get("attributes").and_then(Value::as_object).ok_or("has no attributes object")?;
    map.iter()
        .map(|(semantic, id)| match id.as_u64().and_then(|id| u32::try_from(id).ok()) {
            Some(id) => Ok((semantic.clone(), id)),
            None => Err(format!("attributes.{semantic} is not a Draco attribute id (a non-negative integer)")),
        })
        .collect()
}

/// Decodes one stream under blinn's limits. The decoder is written to return errors on any
/// input, but a decoder's panic must still not take the program down with a damaged file.
fn decode_stream(bytes: &[u8]) -> Result<Mesh, String> {
    let limits = DecodeLimits::default()
        .with_max_points(MAX_ELEMENTS as u64)
        .with_max_faces(MAX_ELEMENTS as u64)
        .with_max_decoded_bytes(MAX_DECODED_BYTES);
    let decoded = std::panic::catch_unwind(|| {
        let mut buffer = DecoderBuffer::new(bytes).with_limits(limits);
        let mut mesh = Mesh::new();
        MeshDecoder::new().decode(&mut buffer, &mut mesh).map(|()| mesh)
    });
    match decoded {
        Ok(Ok(mesh)) => Ok(mesh),
        Ok(Err(e)) => Err(e.to_string()),
        Err(_) => Err("the decoder gave up on it".into()),
    }
}

/// One decoded attribute as `accessor` declares it: its component count, and normalized
/// integers mapped to [0, 1] or [-1, 1] as glTF defines.
fn read(attribute: &PointAttribute, accessor: &gltf::Accessor, vertex_count: usize) -> Result<Floats, String> {
    let components = components(accessor.dimensions());
    if usize::from(attribute.num_components()) != components {
        return Err(format!(
            "the Draco attribute has {} component(s) but accessors[{}] has {components}",
            attribute.num_components(),
            accessor.index()
        ));
    }
    let mut values = attribute.read_f32s(vertex_count, components);
    if accessor.normalized() {
        let (scale, signed) = match attribute.data_type() {
            DataType::Uint8 => (255.0, false),
            DataType::Int8 => (127.0, true),
            DataType::Uint16 => (65535.0, false),
            DataType::Int16 => (32767.0, true),
            other => return Err(format!("accessors[{}] is normalized, but Draco stores {other:?}", accessor.index())),
        };
        for v in &mut values {
            *v = if signed { (*v / scale).max(-1.0) } else { *v / scale };
        }
    }
    let from_integers = attribute.data_type() != DataType::Float32;
    Ok(Floats { values, components, from_integers })
}
