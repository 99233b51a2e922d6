//! glTF 2.0 import (.gltf with external or data: URI buffers and images, and .glb). The file is
//! taken as it is where glTF allows it, and refused with the file, the element and the reason
//! where it is broken.

mod accessor;
mod draco;
mod element;
pub mod extensions;
mod geometry;
mod images;
mod instancing;
mod materials;
mod meshopt;
mod nodes;
pub mod packed;
mod source;
mod volumes;

pub use images::decode as decode_image;

use crate::error::{Error, Result};
use crate::scene::normals::NormalWeighting;
use crate::scene::{InstanceSource, Light, LightKind, LightShadow, Material, MeshInstance, Scene, Texture};
use element::ElementError;
use glam::Vec3;
use std::collections::HashMap;
use std::path::Path;
use std::time::Instant;

#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// `--scene N`; default: the file's default scene, else its first.
    pub scene: Option<usize>,
    pub normals: NormalWeighting,
}

/// Where the load time went, for `--timings`.
#[derive(Clone, Debug, Default)]
pub struct LoadTimings {
    pub parse_ms: f64,
    pub geometry_ms: f64,
    pub decode_ms: f64,
}

pub struct Loaded {
    pub scene: Scene,
    /// Things the user should know that did not stop the load.
    pub warnings: Vec<String>,
    pub timings: LoadTimings,
}

/// Ambient light Ia when the file sets none (`scenes[i].extras.blinn.ambient`).
pub const DEFAULT_AMBIENT: Vec3 = Vec3::splat(0.1);

fn ms(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}

pub fn load(path: &Path, options: &LoadOptions) -> Result<Loaded> {
    let bad = |(element, reason): ElementError| bad_input(path, &element, &reason);
    let start = Instant::now();
    let (document, blob) = source::parse(path).map_err(|e| bad_input(path, "", &e))?;
    let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let mut buffers = source::load_buffers(&document, blob, &base).map_err(bad)?;
    meshopt::decode_views(&document, &mut buffers).map_err(bad)?;
    let parse_ms = ms(start);

    let start = Instant::now();
    let gltf_scene = chosen_scene(&document, path, options)?;
    let scene_element = format!("scenes[{}]", gltf_scene.as_ref().map_or(0, |s| s.index()));
    let quantized = document.extensions_used().any(|e| e == source::MESH_QUANTIZATION);
    let instance_data = nodes::InstanceData { buffers: &buffers, quantized };
    let flat = nodes::flatten(&document, &root_nodes(&document, gltf_scene.as_ref()), &instance_data).map_err(bad)?;
    let mut table = materials::TextureTable::default();
    let scene_materials = convert_materials(&document, &mut table).map_err(bad)?;
    let colour =
        |field: &str| colour_extra(gltf_scene.as_ref(), field).map_err(|e| bad_input(path, &scene_element, &e));
    let (ambient, background) = (colour("ambient")?, colour("background")?);
    let mut scene = Scene {
        name: path.display().to_string(),
        ambient: ambient.unwrap_or(DEFAULT_AMBIENT),
        background,
        ..Scene::default()
    };
    let notes =
        add_meshes(&mut scene, &document, &flat.meshes, &buffers, options.normals, scene_materials).map_err(bad)?;
    let geometry_ms = ms(start);

    let start = Instant::now();
    add_textures(&mut scene, &document, table.textures, &buffers, &base).map_err(bad)?;
    let decode_ms = ms(start);

    scene.cameras = flat.cameras;
    scene.camera = scene.cameras.first().copied();
    scene.lights = flat.lights;
    let mut warnings = extensions::warnings(&document);
    let webp = source::webp_over_fallback(&document);
    if webp > 0 {
        warnings.push(format!(
            "{}: {webp} texture(s) read from their WebP image; their PNG/JPEG fallback is not read",
            source::TEXTURE_WEBP
        ));
    }
    warnings.extend(notes_to_warnings(&notes));
    if scene.lights.is_empty() {
        scene.lights.push(default_light(&scene));
        warnings.push("the scene has no lights: added a default directional light from above the camera's left".into());
    }
    scene.volumes =
        volumes::volumes_of(gltf_scene.as_ref(), &base)?.map_err(|e| bad_input(path, &scene_element, &e))?;
    if let Some(relative) = environment_of(gltf_scene.as_ref()).map_err(|e| bad_input(path, &scene_element, &e))? {
        let file = path.parent().unwrap_or(Path::new(".")).join(&relative);
        let (env, warning) = crate::scene::environment_files::load(&file)?;
        warnings.extend(warning);
        scene.environment = Some(env);
    }
    // As with the default light: a file whose metals would render black gets something to
    // reflect (`--env` replaces it, `--env none` drops it).
    if let Some(reason) = crate::scene::neutral_environment::reason_to_add(&scene) {
        warnings.push(format!("added blinn's neutral studio environment: {reason}"));
        scene.environment = Some(crate::scene::neutral_environment::studio(reason));
    }
    Ok(Loaded { scene, warnings, timings: LoadTimings { parse_ms, geometry_ms, decode_ms } })
}

/// The refusal of a broken file: the file, then the element (where there is one) and the reason.
fn bad_input(path: &Path, element: &str, reason: &str) -> Error {
    let reason = if element.is_empty() { reason.to_string() } else { format!("{element}: {reason}") };
    Error::bad_input(path, reason)
}

/// `--scene N`, else the file's default scene, else its first; `None` for a file without scenes.
fn chosen_scene<'a>(
    document: &'a gltf::Document,
    path: &Path,
    options: &LoadOptions,
) -> Result<Option<gltf::Scene<'a>>> {
    Ok(match options.scene {
        Some(n) => Some(document.scenes().nth(n).ok_or_else(|| {
            Error::Usage(format!("--scene {n}: {} has {} scene(s)", path.display(), document.scenes().len()))
        })?),
        None => document.default_scene().or_else(|| document.scenes().next()),
    })
}

/// The nodes the hierarchy walk starts from: the scene's roots.
fn root_nodes<'a>(document: &'a gltf::Document, scene: Option<&gltf::Scene<'a>>) -> Vec<gltf::Node<'a>> {
    match scene {
        Some(s) => s.nodes().collect(),
        // No scenes: every node that is nobody's child.
        None => {
            let children: std::collections::HashSet<usize> =
                document.nodes().flat_map(|n| n.children().map(|c| c.index())).collect();
            document.nodes().filter(|n| !children.contains(&n.index())).collect()
        }
    }
}

/// Every material of the file, in file order, registering the textures they use in `table`.
fn convert_materials(
    document: &gltf::Document,
    table: &mut materials::TextureTable,
) -> std::result::Result<Vec<Material>, ElementError> {
    document.materials().map(|m| materials::convert(document, &m, table)).collect()
}

/// Converts the meshes the nodes draw into `scene` (meshes, instances and materials, with
/// glTF's default material added where a primitive needs it), and says what it left out.
fn add_meshes(
    scene: &mut Scene,
    document: &gltf::Document,
    mesh_nodes: &[nodes::MeshNode],
    buffers: &[Vec<u8>],
    weighting: NormalWeighting,
    materials: Vec<Material>,
) -> std::result::Result<geometry::GeometryNotes, ElementError> {
    let mut meshes = MeshTable {
        document,
        buffers,
        quantized: document.extensions_used().any(|e| e == source::MESH_QUANTIZATION),
        weighting,
        materials,
        default_material: None,
        meshes: Vec::new(),
        notes: geometry::GeometryNotes::default(),
        converted: HashMap::new(),
    };
    for node in mesh_nodes {
        let Some(mesh) = document.meshes().nth(node.mesh) else { continue };
        for (part, material, primitive) in meshes.parts_of(&mesh)? {
            scene.instances.push(MeshInstance { mesh: part, material, transform: node.transform });
            scene.sources.push(InstanceSource { node: node.node, mesh: mesh.index(), primitive });
        }
    }
    let MeshTable { materials, meshes, notes, .. } = meshes;
    scene.meshes = meshes;
    scene.materials = materials;
    Ok(notes)
}

/// Decodes the images `textures` use into `scene` and points each texture at its image there.
fn add_textures(
    scene: &mut Scene,
    document: &gltf::Document,
    textures: Vec<Texture>,
    buffers: &[Vec<u8>],
    base: &Path,
) -> std::result::Result<(), ElementError> {
    // Only the images some texture uses are decoded.
    let mut wanted: Vec<usize> = textures.iter().map(|t| t.image).collect();
    wanted.sort_unstable();
    wanted.dedup();
    scene.images = images::decode_all(document, &wanted, buffers, base)?;
    let image_slot: HashMap<usize, usize> = wanted.iter().enumerate().map(|(slot, &img)| (img, slot)).collect();
    scene.textures = textures;
    for t in &mut scene.textures {
        t.image = image_slot[&t.image];
    }
    Ok(())
}

/// `scenes[i].extras.blinn.environment = "path"`, relative to the glTF file.
fn environment_of(scene: Option<&gltf::Scene>) -> std::result::Result<Option<String>, String> {
    let Some(raw) = scene.and_then(|s| s.extras().as_ref()) else { return Ok(None) };
    let value: serde_json::Value = serde_json::from_str(raw.get()).map_err(|e| format!("extras: {e}"))?;
    match value.get("blinn").and_then(|b| b.get("environment")) {
        None => Ok(None),
        Some(serde_json::Value::String(s)) if !s.is_empty() => Ok(Some(s.clone())),
        Some(_) => Err("extras.blinn.environment must be a path (a non-empty string)".into()),
    }
}

/// A converted primitive: (scene mesh, scene material, primitive index in the glTF mesh).
type Part = (usize, usize, usize);

/// Converts each glTF mesh once, however many nodes use it; `converted` maps a glTF mesh
/// index to its parts.
struct MeshTable<'a> {
    document: &'a gltf::Document,
    buffers: &'a [Vec<u8>],
    /// The file declares KHR_mesh_quantization: integer attributes are allowed.
    quantized: bool,
    weighting: NormalWeighting,
    materials: Vec<Material>,
    /// Index of glTF's default material in `materials`, added when a primitive needs it.
    default_material: Option<usize>,
    meshes: Vec<crate::scene::Mesh>,
    notes: geometry::GeometryNotes,
    converted: HashMap<usize, Vec<Part>>,
}

impl MeshTable<'_> {
    fn parts_of(&mut self, mesh: &gltf::Mesh) -> std::result::Result<Vec<Part>, (String, String)> {
        if let Some(parts) = self.converted.get(&mesh.index()) {
            return Ok(parts.clone());
        }
        if mesh.primitives().len() == 0 {
            return Err((format!("meshes[{}]", mesh.index()), "has no primitives".into()));
        }
        let mut parts = Vec::new();
        for prim in mesh.primitives() {
            // A normal map and a height map in any mode bend the normal in tangent space.
            let needs_tangents = prim
                .material()
                .index()
                .and_then(|i| self.materials.get(i))
                .is_some_and(|m| m.normal_texture.is_some() || m.height.is_some());
            let source = geometry::Source { document: self.document, buffers: self.buffers, quantized: self.quantized };
            let converted =
                geometry::convert_primitive(mesh, &prim, source, self.weighting, needs_tangents, &mut self.notes)?;
            let Some(p) = converted else { continue };
            let material = match p.material {
                Some(i) => i,
                None => *self.default_material.get_or_insert_with(|| {
                    self.materials.push(materials::gltf_default_material());
                    self.materials.len() - 1
                }),
            };
            self.meshes.push(p.mesh);
            parts.push((self.meshes.len() - 1, material, prim.index()));
        }
        self.converted.insert(mesh.index(), parts.clone());
        Ok(parts)
    }
}

/// `scenes[i].extras.blinn.FIELD = [r, g, b]` (ambient, background): linear RGB.
fn colour_extra(scene: Option<&gltf::Scene>, field: &str) -> std::result::Result<Option<Vec3>, String> {
    let Some(raw) = scene.and_then(|s| s.extras().as_ref()) else { return Ok(None) };
    let value: serde_json::Value = serde_json::from_str(raw.get()).map_err(|e| format!("extras: {e}"))?;
    let Some(colour) = value.get("blinn").and_then(|b| b.get(field)) else { return Ok(None) };
    let rgb: Option<Vec<f32>> =
        colour.as_array().map(|a| a.iter().filter_map(|x| x.as_f64()).map(|x| x as f32).collect());
    match rgb {
        Some(v) if v.len() == 3 && v.iter().all(|x| x.is_finite() && *x >= 0.0) => Ok(Some(Vec3::from_slice(&v))),
        _ => Err(format!("extras.blinn.{field} must be three non-negative numbers [r, g, b]")),
    }
}

/// A white directional light coming from above and to the left of the camera's view.
fn default_light(scene: &Scene) -> Light {
    let camera = scene.camera_or_default();
    let forward = (camera.target - camera.eye).normalize_or(-Vec3::Z);
    let right = forward.cross(camera.up).normalize_or(Vec3::X);
    let up = right.cross(forward);
    Light {
        name: "default light".into(),
        kind: LightKind::Directional { direction: (forward - up * 0.8 + right * 0.5).normalize() },
        color: Vec3::ONE,
        // With kd up to 1 and Ia = 0.1, a surface facing the light reaches about 1.1.
        intensity: 1.0,
        range: None,
        shadow: LightShadow::default(),
        attenuation: Default::default(),
    }
}

fn notes_to_warnings(n: &geometry::GeometryNotes) -> Vec<String> {
    let mut w = Vec::new();
    if n.skipped_points > 0 {
        w.push(format!("skipped {} primitive(s) of points: blinn draws triangles only", n.skipped_points));
    }
    if n.skipped_lines > 0 {
        w.push(format!("skipped {} primitive(s) of lines: blinn draws triangles only", n.skipped_lines));
    }
    if n.dropped_nonfinite_triangles > 0 {
        w.push(format!("dropped {} triangle(s) with NaN or Inf positions", n.dropped_nonfinite_triangles));
    }
    w
}
