//! Ambient occlusion baked by ray casting: per instance, into a texture through a UV set that
//! maps the surface one to one (uv_layout), else per vertex; every value is
//! reference::ao's f64 estimate, cast on all CPU cores.
//!
//! Reproducible: point k of the bake (texels and vertices numbered in instance order) draws
//! its ray jitter from hash(seed, k), whichever thread computes it, so one seed gives the same
//! numbers bit for bit on any machine with the same f64 arithmetic.

pub mod gltf_copy;
pub mod uv_layout;

use crate::reference::ao::{ambient_occlusion_seeded, mix, AoRays};
use crate::reference::visibility::TriangleBvh;
use crate::scene::{Mesh, MeshInstance, Scene};
use glam::{DMat3, DMat4, DVec3};
use std::sync::atomic::{AtomicUsize, Ordering};

#[derive(Clone, Copy, Debug)]
pub struct BakeOptions {
    /// Rays per point (at least 1).
    pub rays: u32,
    /// How far a ray looks; None: a tenth of the scene's bounding-box diagonal.
    pub distance: Option<f64>,
    /// Side of each baked texture, in texels.
    pub size: u32,
    pub seed: u64,
    /// Worker threads; 0: one per CPU core.
    pub threads: usize,
}

impl Default for BakeOptions {
    fn default() -> Self {
        BakeOptions { rays: 64, distance: None, size: 256, seed: 0, threads: 0 }
    }
}

/// Where one instance's AO went.
#[derive(Clone, Debug, PartialEq)]
pub enum InstanceAo {
    /// `size` x `size` texels, row-major, row 0 at v = 0 (glTF's top row), read through UV
    /// set `uv_set`.
    Texture { uv_set: u32, size: u32, texels: Vec<f32> },
    /// One value per vertex of the mesh (`_AO`), because no UV set can hold a texture.
    Vertex { values: Vec<f32>, why: String },
}

#[derive(Clone, Debug)]
pub struct BakedInstance {
    pub instance: usize,
    pub ao: InstanceAo,
    /// Why the other UV set (or sets) were not used, for the report.
    pub notes: Vec<String>,
}

#[derive(Clone, Debug)]
pub struct Bake {
    pub distance: f64,
    pub rays: u32,
    pub instances: Vec<BakedInstance>,
    /// Points whose AO was computed (texels covered, vertices).
    pub points: usize,
    pub seconds: f64,
}

/// A point to compute: world position and unit normal.
#[derive(Clone, Copy)]
struct Point {
    p: DVec3,
    n: DVec3,
}

/// What each instance will be baked as, before the rays: the texel map's points or the
/// vertices'.
enum Layout {
    Texture { uv_set: u32, map: uv_layout::TexelMap },
    Vertex { why: String },
}

fn world_normal_matrix(transform: DMat4) -> DMat3 {
    DMat3::from_mat4(transform).inverse().transpose()
}

fn triangle_areas(mesh: &Mesh) -> Vec<f64> {
    mesh.indices
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[t[k] as usize].as_dvec3());
            (b - a).cross(c - a).length() * 0.5
        })
        .collect()
}

/// The first UV set (0, then 1) that maps `mesh` one to one, with why each one before it
/// could not; Vertex with the reasons when none can.
fn choose_layout(mesh: &Mesh, size: u32, notes: &mut Vec<String>) -> Layout {
    let areas = triangle_areas(mesh);
    let mut reasons = Vec::new();
    for (set, uv) in [(0u32, &mesh.uv0), (1, &mesh.uv1)] {
        match uv_layout::texel_map(uv, &mesh.indices, &areas, size) {
            Ok(map) => {
                notes.extend(reasons.iter().map(|r: &String| format!("not {r}")));
                return Layout::Texture { uv_set: set, map };
            }
            Err(e) => reasons.push(format!("TEXCOORD_{set}: {e}")),
        }
    }
    Layout::Vertex { why: format!("no UV set can hold a texture ({})", reasons.join("; ")) }
}

/// The points of `layout` for `instance`, in texel or vertex order.
fn points_of(mesh: &Mesh, instance: &MeshInstance, layout: &Layout) -> Vec<Point> {
    let model = instance.transform.as_dmat4();
    let normals = world_normal_matrix(model);
    let world = |i: usize| model.transform_point3(mesh.positions[i].as_dvec3());
    match layout {
        // At a texel, the geometric normal of its triangle: occlusion is a property of the
        // surface, and an interpolated normal would tilt the hemisphere into the facet.
        Layout::Texture { map, .. } => map
            .hits
            .iter()
            .flatten()
            .map(|hit| {
                let t = &mesh.indices[hit.triangle * 3..hit.triangle * 3 + 3];
                let [a, b, c] = [0, 1, 2].map(|k| world(t[k] as usize));
                let w = hit.barycentric;
                let n = (b - a).cross(c - a).normalize_or(DVec3::Y);
                Point { p: a * w[0] + b * w[1] + c * w[2], n }
            })
            .collect(),
        // At a vertex, the mesh's normal there (its faces' average where they share it).
        Layout::Vertex { .. } => (0..mesh.positions.len())
            .map(|i| {
                let n = mesh.normals.get(i).map_or(DVec3::Y, |n| (normals * n.as_dvec3()).normalize_or(DVec3::Y));
                Point { p: world(i), n }
            })
            .collect(),
    }
}

/// The AO distance `options` gives for `scene`: the flag's, else a tenth of the diagonal.
pub fn distance_for(scene: &Scene, options: &BakeOptions) -> f64 {
    options
        .distance
        .unwrap_or_else(|| scene.bounds().map_or(1.0, |(lo, hi)| f64::from((hi - lo).length()) * 0.1).max(1e-6))
}

/// Bakes every instance of `scene`. `progress(done, total)` is called from the calling
/// thread while the workers run, about ten times a second, and once at the end.
pub fn bake(scene: &Scene, options: &BakeOptions, progress: &mut dyn FnMut(usize, usize)) -> Bake {
    let start = std::time::Instant::now();
    let distance = distance_for(scene, options);
    let rays = options.rays.max(1);
    let bvh = TriangleBvh::from_scene(scene);
    // Rays start this far above the surface: far enough to leave the f32 triangles' rounding,
    // small against any gap that matters.
    let diagonal = scene.bounds().map_or(1.0, |(lo, hi)| f64::from((hi - lo).length()));
    let offset = diagonal * 1e-5;
    let mut notes = Vec::new();
    let mut layouts = Vec::new();
    let mut points = Vec::new();
    let mut spans = Vec::new();
    for instance in &scene.instances {
        let mesh = &scene.meshes[instance.mesh];
        let mut instance_notes = Vec::new();
        let layout = choose_layout(mesh, options.size, &mut instance_notes);
        let first = points.len();
        points.extend(points_of(mesh, instance, &layout));
        spans.push(first..points.len());
        layouts.push(layout);
        notes.push(instance_notes);
    }
    let values =
        cast_all(&bvh, &points, AoRays { count: rays, distance, offset, seed: options.seed }, options, progress);
    let instances = layouts
        .into_iter()
        .zip(spans)
        .zip(notes)
        .enumerate()
        .map(|(instance, ((layout, span), notes))| {
            let ao = match layout {
                Layout::Texture { uv_set, map } => {
                    let mut texels = vec![1.0f32; (map.size * map.size) as usize];
                    let mut covered = vec![false; texels.len()];
                    let mut computed = values[span].iter();
                    for (i, hit) in map.hits.iter().enumerate() {
                        if hit.is_some() {
                            texels[i] = *computed.next().expect("one value per covered texel");
                            covered[i] = true;
                        }
                    }
                    uv_layout::dilate(&mut texels, &mut covered, map.size, 4);
                    InstanceAo::Texture { uv_set, size: map.size, texels }
                }
                Layout::Vertex { why } => InstanceAo::Vertex { values: values[span].to_vec(), why },
            };
            BakedInstance { instance, ao, notes }
        })
        .collect();
    Bake { distance, rays, instances, points: points.len(), seconds: start.elapsed().as_secs_f64() }
}

/// The AO of every point, on `options.threads` workers pulling chunks from a shared counter.
fn cast_all(
    bvh: &TriangleBvh,
    points: &[Point],
    rays: AoRays,
    options: &BakeOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Vec<f32> {
    const CHUNK: usize = 64;
    let threads = match options.threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    };
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let total = points.len();
    let mut values = vec![0.0f32; total];
    let chunks: Vec<(usize, Vec<f32>)> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut out = Vec::new();
                    loop {
                        let first = next.fetch_add(CHUNK, Ordering::Relaxed);
                        if first >= total {
                            return out;
                        }
                        let end = (first + CHUNK).min(total);
                        let chunk = (first..end)
                            .map(|k| {
                                let Point { p, n } = points[k];
                                let seed = mix(rays.seed ^ mix(k as u64));
                                ambient_occlusion_seeded(bvh, p, n, AoRays { seed, ..rays }) as f32
                            })
                            .collect();
                        done.fetch_add(end - first, Ordering::Relaxed);
                        out.push((first, chunk));
                    }
                })
            })
            .collect();
        while workers.iter().any(|w| !w.is_finished()) {
            progress(done.load(Ordering::Relaxed), total);
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        workers.into_iter().flat_map(|w| w.join().expect("a bake worker panicked")).collect()
    });
    for (first, chunk) in chunks {
        values[first..first + chunk.len()].copy_from_slice(&chunk);
    }
    progress(total, total);
    values
}

/// Puts `bake`'s results into `scene` itself (for rendering it without writing a file): a
/// texture per instance becomes the occlusion map of a copy of its material, vertex AO the
/// mesh's `ao` (on a copy of the mesh where several instances share it).
pub fn apply(scene: &mut Scene, bake: &Bake) {
    use crate::scene::texture::{Filter, ImageData, SamplerDesc, Texture, TextureRef, Wrap};
    for baked in &bake.instances {
        let instance = scene.instances[baked.instance].clone();
        match &baked.ao {
            InstanceAo::Texture { uv_set, size, texels } => {
                let rgba: Vec<u8> = texels.iter().flat_map(|&a| [to_u8(a), 0, 0, 255]).collect();
                scene.images.push(ImageData::new(format!("baked AO {}", baked.instance), *size, *size, rgba));
                let sampler = SamplerDesc {
                    wrap_s: Wrap::ClampToEdge,
                    wrap_t: Wrap::ClampToEdge,
                    mag: Filter::Linear,
                    min: Filter::Linear,
                    mipmap: Some(Filter::Linear),
                    max_anisotropy: 1,
                };
                let image = scene.images.len() - 1;
                scene.textures.push(Texture {
                    name: format!("baked AO {}", baked.instance),
                    image,
                    srgb: false,
                    sampler,
                });
                let mut material = scene.materials[instance.material].clone();
                material.occlusion_texture = Some(TextureRef {
                    texture: scene.textures.len() - 1,
                    texcoord: *uv_set,
                    transform: glam::Mat3::IDENTITY,
                });
                material.occlusion_strength = 1.0;
                scene.materials.push(material);
                scene.instances[baked.instance].material = scene.materials.len() - 1;
            }
            InstanceAo::Vertex { values, .. } => {
                let mut mesh = scene.meshes[instance.mesh].clone();
                mesh.ao = values.clone();
                scene.meshes.push(mesh);
                scene.instances[baked.instance].mesh = scene.meshes.len() - 1;
            }
        }
    }
}

/// A texel's 8-bit value: AO in [0, 1] to 0..255, rounded.
pub fn to_u8(ao: f32) -> u8 {
    (ao.clamp(0.0, 1.0) * 255.0).round() as u8
}
