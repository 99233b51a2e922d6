//! `blinn study surface`: bump mapping, a normal map, and displacement by tessellation at
//! levels 1 to 64 and auto, on one coarse sphere (32 x 16) carrying builtin:bumps's height
//! field, above a ground under a low sun; against the f64 displaced sphere
//! (reference::displaced), ray-cast at every pixel centre through a fine mesh of it
//! (512 x 256). Measured per row:
//! - shading error: the angle between the shading normal (`--debug normals`) and the exact
//!   normal of the displaced surface, where both the render and the reference see the sphere;
//! - silhouette error: the pixels whose sphere coverage differs from the reference's;
//! - shadow error: the pixels whose hard shadow (2048 texels) disagrees with f64 visibility
//!   against the displaced sphere and the ground (study::shadow_metrics);
//! - GPU time of the shadow and forward passes (study::timing).
//!
//! The notes' point in numbers: bump mapping and normal maps shade like the displaced surface
//! but keep the sphere's outline and its shadow; displacement moves both, and converges as
//! the level rises. Levels above the device's maximum are clamped to it (the label says so).

use super::report::{Column, PlotSpec, Row, Table};
use super::shadow_metrics::compare;
use super::timing;
use crate::error::Result;
use crate::gpu::Context;
use crate::reference::displaced::DisplacedSphere;
use crate::reference::raycast::pixel_ray;
use crate::reference::shadow_factor::{shadow_factors_of, Emitter, ReferencePixel};
use crate::reference::visibility::TriangleBvh;
use crate::renderer::{Frame, Renderer};
use crate::scene::bumps::bumps_height;
use crate::scene::material::{HeightDifference, HeightMap, HeightMode};
use crate::scene::shapes::{ground_plane, uv_sphere};
use crate::scene::texture::{ImageData, SamplerDesc, Texture, TextureRef};
use crate::scene::{Camera, Light, LightKind, LightShadow, Material, Mesh, MeshInstance, Scene};
use crate::settings::{DebugView, Settings, ShadowFilter, TargetFormat, Tessellation};
use glam::{DVec3, Mat4, Vec3};
use std::f64::consts::{PI, TAU};

/// World units per unit of h: the bumps rise up to 0.135 above a unit sphere.
pub const SCALE: f64 = 0.15;
/// The height and normal maps' side in texels.
pub const MAP_SIDE: u32 = 512;
/// The tessellation levels of the displacement rows (then auto).
pub const LEVELS: [u32; 7] = [1, 2, 4, 8, 16, 32, 64];
/// The ground's height: below the lowest point of the displaced sphere (radius 1 + 0.15 x 0.1).
const GROUND_Y: f32 = -1.25;

/// What a row draws on the sphere.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Technique {
    /// No map: the undisplaced sphere.
    Plain,
    Bump,
    /// A normal map holding the displaced surface's exact normal in tangent space.
    NormalMap,
    Displacement(Tessellation),
    /// Displacement with the bump on top ("both").
    Both(Tessellation),
}

impl Technique {
    /// Every row of the study, in order.
    pub fn all() -> Vec<Technique> {
        let mut rows = vec![Technique::Plain, Technique::Bump, Technique::NormalMap];
        rows.extend(LEVELS.map(|n| Technique::Displacement(Tessellation::Level(n))));
        rows.push(Technique::Displacement(Tessellation::Auto));
        rows.push(Technique::Both(Tessellation::Level(1)));
        rows.push(Technique::Both(Tessellation::Auto));
        rows
    }

    /// The row's label; a level over the device's maximum names the level used.
    pub fn label(self, device_max: u32) -> String {
        let tess = |t: Tessellation| match t {
            Tessellation::Level(n) if n > device_max => format!("{n} (device max {device_max})"),
            t => t.to_string(),
        };
        match self {
            Technique::Plain => "no map".into(),
            Technique::Bump => "bump".into(),
            Technique::NormalMap => "normal map".into(),
            Technique::Displacement(t) => format!("displacement {}", tess(t)),
            Technique::Both(t) => format!("both {}", tess(t)),
        }
    }

    fn tessellation(self) -> Tessellation {
        match self {
            Technique::Displacement(t) | Technique::Both(t) => t,
            _ => Tessellation::Off,
        }
    }
}

/// The f64 surface the rows are judged against.
pub fn exact_sphere() -> DisplacedSphere<fn(f64, f64) -> f64> {
    DisplacedSphere { centre: DVec3::ZERO, radius: 1.0, c: SCALE, field: bumps_height }
}

fn map_image(name: &str, texel: impl Fn(f64, f64) -> [u8; 3]) -> ImageData {
    let side = MAP_SIDE;
    let rgba8 = (0..side * side)
        .flat_map(|i| {
            let (u, v) = ((f64::from(i % side) + 0.5) / f64::from(side), (f64::from(i / side) + 0.5) / f64::from(side));
            let [r, g, b] = texel(u, v);
            [r, g, b, 255]
        })
        .collect();
    ImageData::new(name, side, side, rgba8)
}

fn unorm8(x: f64) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// The exact normal in glTF tangent space: +X along P_u, +Y along -P_v (image up), +Z the
/// sphere's normal; the undisplaced normal where the frame degenerates (the poles).
fn tangent_space_normal(u: f64, v: f64) -> DVec3 {
    let (theta, phi) = (PI * v, TAU * u);
    let n0 = DVec3::new(theta.sin() * phi.sin(), theta.cos(), theta.sin() * phi.cos());
    let t = DVec3::new(phi.cos(), 0.0, -phi.sin());
    let b = -DVec3::new(theta.cos() * phi.sin(), -theta.sin(), theta.cos() * phi.cos());
    let n = exact_sphere().normal(u, v);
    if theta.sin() < 1e-3 || !n.is_finite() || n == DVec3::ZERO {
        return DVec3::Z;
    }
    DVec3::new(n.dot(t), n.dot(b), n.dot(n0)).normalize()
}

/// The study's scene for one row: the sphere (and, with `ground`, the ground and its shadow).
pub fn scene(technique: Technique, ground: bool) -> Scene {
    let kd = Vec3::new(0.62, 0.58, 0.52);
    let mut sphere = Material::blinn_phong("sphere", kd * 0.15, kd, Vec3::splat(0.25), 48.0);
    let height = |mode| HeightMap {
        texture: TextureRef::new(0, 0),
        scale: SCALE as f32,
        mode,
        difference: HeightDifference::Forward,
    };
    let image = match technique {
        Technique::Plain => None,
        Technique::NormalMap => {
            sphere.normal_texture = Some(TextureRef::new(0, 0));
            Some(map_image("normals", |u, v| {
                let n = tangent_space_normal(u, v);
                [n.x, n.y, n.z].map(|x| unorm8(x * 0.5 + 0.5))
            }))
        }
        Technique::Bump | Technique::Displacement(_) | Technique::Both(_) => {
            sphere.height = Some(height(match technique {
                Technique::Bump => HeightMode::Bump,
                Technique::Displacement(_) => HeightMode::Displacement,
                _ => HeightMode::Both,
            }));
            Some(map_image("height", |u, v| [unorm8(bumps_height(u, v)); 3]))
        }
    };
    let mut scene = Scene { name: format!("surface study: {technique:?}"), ..Scene::default() };
    scene.ambient = Vec3::new(0.04, 0.045, 0.06);
    scene.meshes = vec![uv_sphere("sphere", 32, 16)];
    scene.materials = vec![sphere];
    if let Some(image) = image {
        scene.images = vec![image];
        scene.textures = vec![Texture { name: "map".into(), image: 0, srgb: false, sampler: SamplerDesc::default() }];
    }
    scene.instances = vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }];
    if ground {
        add_ground(&mut scene);
    }
    scene.lights = vec![Light {
        name: "low sun".into(),
        kind: LightKind::Directional { direction: Vec3::new(-0.8, -0.45, -0.4).normalize() },
        color: Vec3::new(1.0, 0.93, 0.82),
        intensity: 2.4,
        range: None,
        shadow: LightShadow::default(),
        attenuation: Default::default(),
    }];
    scene.camera = Some(Camera::look_at(Vec3::new(0.0, 1.1, 3.9), Vec3::new(0.0, -0.25, 0.0), 45.0, 0.1));
    scene
}

fn add_ground(scene: &mut Scene) {
    let kd = Vec3::splat(0.6);
    scene.meshes.push(ground_plane("ground", 8.0, 1));
    scene.materials.push(Material::blinn_phong("ground", kd * 0.15, kd, Vec3::ZERO, 1.0));
    scene.instances.push(MeshInstance {
        mesh: scene.meshes.len() - 1,
        material: scene.materials.len() - 1,
        transform: Mat4::from_translation(Vec3::new(0.0, GROUND_Y, 0.0)),
    });
}

/// What every row is compared with, at one size.
pub struct Reference {
    pub width: u32,
    pub height: u32,
    /// Per pixel: the exact normal where the centre ray meets the displaced sphere first.
    pub normals: Vec<Option<DVec3>>,
    /// Per pixel, the f64 hard shadow of the sun over the displaced sphere and the ground.
    pub shadows: Vec<Option<ReferencePixel>>,
}

impl Reference {
    pub fn new(width: u32, height: u32) -> Result<Reference> {
        let exact = exact_sphere();
        let triangles = exact.triangles(512, 256);
        let sphere_only = TriangleBvh::new(triangles.clone());
        let camera = scene(Technique::Plain, false).camera.expect("the study's scene has a camera");
        let mut normals = Vec::with_capacity((width * height) as usize);
        for y in 0..height {
            for x in 0..width {
                let (origin, dir) = pixel_ray(&camera, width, height, x, y);
                normals.push(sphere_only.closest_hit(origin, dir).map(|(t, _, _)| {
                    let (u, v) = exact.uv_of(origin + dir * t);
                    exact.normal(u, v)
                }));
            }
        }
        // The scene as the f64 reference sees it: the fine displaced mesh, no height map.
        let mut world = scene(Technique::Plain, false);
        let positions: Vec<Vec3> = triangles.iter().flatten().map(|p| p.as_vec3()).collect();
        let indices = (0..positions.len() as u32).collect();
        world.meshes[0] = Mesh { name: "displaced sphere".into(), positions, indices, ..Mesh::default() };
        add_ground(&mut world);
        let bvh = TriangleBvh::from_scene(&world);
        let shadows = shadow_factors_of(&world, &bvh, &camera, (width, height), 0, Emitter::Point)?;
        Ok(Reference { width, height, normals, shadows })
    }
}

/// One row's errors against the reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceErrors {
    /// Degrees, over the pixels where both see the sphere (away from the poles).
    pub shading_mean: f64,
    pub shading_p95: f64,
    /// Pixels whose sphere coverage differs, and the reference's sphere pixels.
    pub silhouette: usize,
    pub outline: usize,
    /// The fraction of pixels whose hard shadow is wrong.
    pub shadow_misclassified: f64,
}

fn settings_for(technique: Technique, reference: &Reference) -> Settings {
    Settings {
        width: reference.width,
        height: reference.height,
        tessellation: technique.tessellation(),
        shadows: ShadowFilter::Hard,
        ..Settings::default()
    }
}

fn debug_frame(ctx: &Context, scene: &Scene, base: &Settings, debug: DebugView) -> Result<Frame> {
    let settings = Settings { debug, target_format: TargetFormat::Rgba32F, ..base.clone() };
    Renderer::new(ctx, scene, &settings)?.render()
}

/// Renders one row's debug views and compares them with the reference.
pub fn errors(ctx: &Context, technique: Technique, reference: &Reference) -> Result<SurfaceErrors> {
    let settings = settings_for(technique, reference);
    let normals = debug_frame(ctx, &scene(technique, false), &settings, DebugView::Normals)?;
    let (mut angles, mut silhouette) = (Vec::new(), 0usize);
    for (pixel, truth) in normals.rgba.chunks_exact(4).zip(&reference.normals) {
        let covered = pixel[3] > 0.5;
        silhouette += usize::from(covered != truth.is_some());
        let Some(truth) = truth.filter(|n| n.y.abs() < 0.95) else { continue };
        if covered {
            let shown = DVec3::new(f64::from(pixel[0]), f64::from(pixel[1]), f64::from(pixel[2])) * 2.0 - 1.0;
            angles.push(shown.normalize_or_zero().dot(truth).clamp(-1.0, 1.0).acos().to_degrees());
        }
    }
    let shadow = debug_frame(ctx, &scene(technique, true), &settings, DebugView::ShadowFactor)?;
    let factors: Vec<f32> = shadow.rgba.chunks_exact(4).map(|p| if p[3] > 0.0 { p[0] } else { f32::NAN }).collect();
    let shadows = compare(&factors, &reference.shadows, reference.width, reference.height)?;
    angles.sort_by(f64::total_cmp);
    let mean = angles.iter().sum::<f64>() / angles.len().max(1) as f64;
    let p95 = angles.get(angles.len() * 95 / 100).copied().unwrap_or(f64::NAN);
    Ok(SurfaceErrors {
        shading_mean: mean,
        shading_p95: p95,
        silhouette,
        outline: reference.normals.iter().filter(|n| n.is_some()).count(),
        shadow_misclassified: shadows.misclassified,
    })
}

pub fn study(ctx: &Context, width: u32, height: u32) -> Result<Table> {
    timing::step("f64 reference: the displaced sphere, 262144 triangles");
    let reference = Reference::new(width, height)?;
    let device_max = ctx.info().max_tessellation_level;
    let mut rows = Vec::new();
    for technique in Technique::all() {
        let label = technique.label(device_max);
        let e = errors(ctx, technique, &reference)?;
        let mut renderer = Renderer::new(ctx, &scene(technique, true), &settings_for(technique, &reference))?;
        let times = timing::median_pass_ms(&mut renderer, &label, &["shadow", "forward"])?;
        rows.push(Row {
            label,
            values: vec![
                times[0],
                times[1],
                times[0] + times[1],
                e.shading_mean,
                e.shading_p95,
                e.silhouette as f64,
                100.0 * e.silhouette as f64 / e.outline.max(1) as f64,
                100.0 * e.shadow_misclassified,
            ],
        });
    }
    timing::progress_done();
    let column = |name: &str, unit: &str| Column { name: name.into(), unit: unit.into() };
    Ok(Table {
        title: format!(
            "Bump, normal and displacement mapping at {width}x{height}: a 32x16 sphere with builtin:bumps's field (c = {SCALE}), against the f64 displaced sphere"
        ),
        columns: vec![
            column("shadow pass", "ms"),
            column("forward pass", "ms"),
            column("GPU time", "ms"),
            column("shading error mean", "deg"),
            column("shading error p95", "deg"),
            column("silhouette pixels differing", ""),
            column("silhouette error", "% of outline"),
            column("shadow misclassified", "%"),
        ],
        rows,
    })
}

pub fn plot() -> PlotSpec {
    PlotSpec {
        x_column: 2,
        y_column: 6,
        log_x: true,
        log_y: true,
        title: "Surface detail: silhouette error against GPU time (bump, normal map, displacement levels)".into(),
    }
}

/// The side-by-side picture: bump, normal map, displacement auto and both auto, shaded, left
/// to right; linear RGBA of `width * 4` x `height`.
pub fn side_by_side(ctx: &Context, width: u32, height: u32) -> Result<(Vec<f32>, u32, u32)> {
    let techniques = [
        Technique::Bump,
        Technique::NormalMap,
        Technique::Displacement(Tessellation::Auto),
        Technique::Both(Tessellation::Auto),
    ];
    let mut frames = Vec::new();
    for technique in techniques {
        let settings = Settings { width, height, tessellation: technique.tessellation(), ..Settings::default() };
        frames.push(Renderer::new(ctx, &scene(technique, true), &settings)?.render()?);
    }
    let row_len = (width * 4) as usize;
    let mut rgba = Vec::with_capacity(row_len * 4 * height as usize);
    for y in 0..height as usize {
        for frame in &frames {
            rgba.extend_from_slice(&frame.rgba[y * row_len..(y + 1) * row_len]);
        }
    }
    Ok((rgba, width * 4, height))
}
