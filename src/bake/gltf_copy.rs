//! A bake written into a copy of its glTF file: per baked (node, primitive), an occlusion
//! texture on a copy of the primitive's material, or an `_AO` vertex attribute (glTF's
//! application-specific attribute prefix: other viewers ignore it). A mesh that several
//! nodes draw is copied for every node after the first, since each node has its own AO.

use super::{to_u8, Bake, InstanceAo};
use crate::error::{Error, Result};
use crate::scene::gltf::packed::{push, PackedGltf};
use crate::scene::InstanceSource;
use serde_json::{json, Value};
use std::collections::HashMap;
use std::path::Path;

const ARRAY_BUFFER: u32 = 34962;
const FLOAT: u32 = 5126;
const LINEAR: u32 = 9729;
const LINEAR_MIPMAP_LINEAR: u32 = 9987;
const CLAMP_TO_EDGE: u32 = 33071;

/// What writing did that the user should know.
#[derive(Debug, Default)]
pub struct CopyReport {
    pub warnings: Vec<String>,
}

/// A grayscale PNG of `texels` (size x size, AO 0..1 to 0..255).
fn png(texels: &[f32], size: u32) -> Vec<u8> {
    let gray: Vec<u8> = texels.iter().map(|&a| to_u8(a)).collect();
    let image = image::GrayImage::from_raw(size, size, gray).expect("size x size texels");
    let mut out = std::io::Cursor::new(Vec::new());
    image.write_to(&mut out, image::ImageFormat::Png).expect("encoding a PNG in memory");
    out.into_inner()
}

/// The copy of `input` with `bake` (of the scene loaded from it, whose instances came from
/// `sources`) written in, as GLB bytes.
pub fn bake_into_copy(input: &Path, sources: &[InstanceSource], bake: &Bake) -> Result<(Vec<u8>, CopyReport)> {
    let mut packed = PackedGltf::read(input)?;
    let mut report = CopyReport::default();
    // node -> the mesh it draws in the copy; mesh -> the node that keeps the original.
    let mut node_mesh: HashMap<usize, usize> = HashMap::new();
    let mut mesh_owner: HashMap<usize, usize> = HashMap::new();
    let mut done: Vec<(usize, usize)> = Vec::new();
    let mut sampler = None;
    for baked in &bake.instances {
        let Some(&InstanceSource { node, mesh, primitive }) = sources.get(baked.instance) else {
            return Err(Error::bad_input(input, "the scene and its file disagree (an instance has no source)"));
        };
        if done.contains(&(node, primitive)) {
            report.warnings.push(format!(
                "nodes[{node}] is reached through more than one parent; its AO is the first placement's"
            ));
            continue;
        }
        done.push((node, primitive));
        let target = *node_mesh.entry(node).or_insert_with(|| match mesh_owner.get(&mesh) {
            None => {
                mesh_owner.insert(mesh, node);
                mesh
            }
            Some(_) => {
                let copy = packed.json["meshes"][mesh].clone();
                let index = push(&mut packed.json, "meshes", copy);
                packed.json["nodes"][node]["mesh"] = json!(index);
                index
            }
        });
        let prim = format!("meshes[{target}].primitives[{primitive}]");
        match &baked.ao {
            InstanceAo::Vertex { values, .. } => {
                let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
                let view = packed.push_view(&bytes, Some(ARRAY_BUFFER));
                let (lo, hi) =
                    values.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)));
                let accessor = json!({
                    "bufferView": view, "componentType": FLOAT, "count": values.len(), "type": "SCALAR",
                    "min": [lo], "max": [hi],
                });
                let accessor = push(&mut packed.json, "accessors", accessor);
                let attributes = &mut packed.json["meshes"][target]["primitives"][primitive]["attributes"];
                if !attributes.is_object() {
                    return Err(Error::bad_input(input, format!("{prim}: has no attributes object")));
                }
                attributes["_AO"] = json!(accessor);
            }
            InstanceAo::Texture { uv_set, size, texels } => {
                let view = packed.push_view(&png(texels, *size), None);
                let name = format!("AO of nodes[{node}] primitive {primitive}");
                let image = push(
                    &mut packed.json,
                    "images",
                    json!({ "bufferView": view, "mimeType": "image/png", "name": name }),
                );
                let sampler = *sampler.get_or_insert_with(|| {
                    let s = json!({ "magFilter": LINEAR, "minFilter": LINEAR_MIPMAP_LINEAR, "wrapS": CLAMP_TO_EDGE, "wrapT": CLAMP_TO_EDGE });
                    push(&mut packed.json, "samplers", s)
                });
                let texture =
                    push(&mut packed.json, "textures", json!({ "sampler": sampler, "source": image, "name": name }));
                let original =
                    packed.json["meshes"][target]["primitives"][primitive].get("material").and_then(Value::as_u64);
                let mut material = match original {
                    Some(m) => packed.json["materials"][m as usize].clone(),
                    // glTF's default material, spelled out.
                    None => json!({}),
                };
                if material.get("occlusionTexture").is_some() {
                    report
                        .warnings
                        .push(format!("{prim}: its material's occlusion texture is replaced by the baked one"));
                }
                material["occlusionTexture"] = json!({ "index": texture, "texCoord": uv_set });
                let base = material.get("name").and_then(Value::as_str).unwrap_or("material").to_string();
                material["name"] = json!(format!("{base} (AO of nodes[{node}])"));
                let material = push(&mut packed.json, "materials", material);
                packed.json["meshes"][target]["primitives"][primitive]["material"] = json!(material);
            }
        }
    }
    Ok((packed.to_glb(), report))
}
