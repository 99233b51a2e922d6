//! `blinn study environment`: cube-map resolution against the lat-long map sampled directly
//! (`--env-map spherical`), for builtin:mirror's generated sky and a real HDR environment.
//! Errors are against the f64 lookup of the source (reference::environment), averaged over
//! 4x4 stratified rays per pixel, so that aliasing counts as error; both sides are mapped
//! through x / (1 + x) first (see mapped_error):
//! - sky: the skybox in the scene's view;
//! - pole: the skybox looking straight up, where the lat-long map's texels crowd together
//!   (its distortion) while the cube's stay within a factor of 5.2 in solid angle;
//! - mirror: a perfect mirror sphere, per reflected ray.
//!
//! Time: the environment pass's GPU time (once per environment) and the frame's.

use super::report::{Column, PlotSpec, Row, Table};
use super::timing;
use crate::error::Result;
use crate::gpu::Context;
use crate::reference::environment::{pixel_average, radiance};
use crate::reference::raycast::intersect_sphere;
use crate::renderer::Renderer;
use crate::scene::environment::Environment;
use crate::scene::{builtin, Camera, Scene};
use crate::settings::{EnvMap, Settings, TargetFormat};
use glam::{DVec3, Vec3};

pub const FACE_SIZES: [u32; 5] = [32, 64, 128, 256, 512];
/// Stratified rays per pixel side of the reference.
const RAYS: u32 = 4;

/// Mean absolute error per channel after mapping both through x / (1 + x), over the pixels
/// with a truth. The mapping keeps HDR outliers (a sun of 65504 in a real environment) from
/// drowning every other pixel, the way a display would.
fn mapped_error(rgba: &[f32], truth: &[Option<DVec3>]) -> f64 {
    let map = |v: DVec3| v / (DVec3::ONE + v.max(DVec3::ZERO));
    let (mut err, mut n) = (0.0, 0usize);
    for (p, t) in rgba.chunks_exact(4).zip(truth) {
        if let Some(t) = t {
            let got = DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
            err += (map(got) - map(*t)).abs().element_sum() / 3.0;
            n += 1;
        }
    }
    err / (n.max(1) as f64)
}

struct Views {
    scene_view: Camera,
    pole: Camera,
    mirror: Camera,
}

fn views(scene_view: Camera) -> Views {
    Views {
        scene_view,
        pole: Camera { up: Vec3::Z, ..Camera::look_at(Vec3::ZERO, Vec3::Y, 60.0, 0.1) },
        mirror: Camera::look_at(Vec3::new(-2.2, 0.5, 3.5), Vec3::new(-2.2, 0.0, 0.0), 40.0, 0.1),
    }
}

fn render(ctx: &Context, scene: &Scene, settings: &Settings, camera: Camera) -> Result<Vec<f32>> {
    let settings = Settings { camera: Some(camera), ..settings.clone() };
    Ok(Renderer::new(ctx, scene, &settings)?.render()?.rgba)
}

fn row(
    ctx: &Context,
    label: String,
    env: &Environment,
    v: &Views,
    settings: &Settings,
    size: (u32, u32),
) -> Result<Row> {
    timing::step(&label);
    let sky = Scene { name: "sky".into(), environment: Some(env.clone()), ..Scene::default() };
    let mut mirror = builtin::mirror_scene();
    mirror.instances.truncate(1);
    mirror.lights.clear();
    mirror.ambient = Vec3::ZERO;
    mirror.environment = Some(env.clone());
    let sky_truth = |_: DVec3, d: DVec3| Some(radiance(env, d));
    let centre = DVec3::new(-2.2, 0.0, 0.0);
    let mirror_truth = |o: DVec3, d: DVec3| {
        let t = intersect_sphere(o, d, centre, 1.0)?;
        let n = (o + d * t - centre).normalize();
        (n.dot(-d) > 0.2).then(|| radiance(env, d - n * (2.0 * d.dot(n))))
    };
    let sky_error =
        mapped_error(&render(ctx, &sky, settings, v.scene_view)?, &pixel_average(&v.scene_view, size, RAYS, sky_truth));
    let pole_error =
        mapped_error(&render(ctx, &sky, settings, v.pole)?, &pixel_average(&v.pole, size, RAYS, sky_truth));
    let mirror_error =
        mapped_error(&render(ctx, &mirror, settings, v.mirror)?, &pixel_average(&v.mirror, size, RAYS, mirror_truth));
    let timed = Settings { camera: Some(v.scene_view), ..settings.clone() };
    let mut renderer = Renderer::new(ctx, &builtin_with(env), &timed)?;
    let conversion = renderer.setup.environment_gpu_ms.unwrap_or(0.0);
    let (_, frame_ms) = timing::median_gpu_ms(&mut renderer, &label)?;
    Ok(Row { label, values: vec![conversion, frame_ms, sky_error, pole_error, mirror_error] })
}

/// builtin:mirror under `env`: what the frame time is measured on.
fn builtin_with(env: &Environment) -> Scene {
    let mut scene = builtin::mirror_scene();
    scene.environment = Some(env.clone());
    scene
}

/// `sources`: (name, environment) pairs, lat-long each.
pub fn study(ctx: &Context, sources: &[(String, Environment)], width: u32, height: u32) -> Result<Table> {
    let size = (width, height);
    let v = views(builtin::mirror_scene().camera.expect("builtin:mirror has a camera"));
    let base = Settings { width, height, target_format: TargetFormat::Rgba32F, ..Settings::default() };
    let mut rows = Vec::new();
    for (name, env) in sources {
        for n in FACE_SIZES {
            let settings = Settings { env_res: Some(n), env_map: EnvMap::Cube, ..base.clone() };
            rows.push(row(ctx, format!("{name} cube {n}"), env, &v, &settings, size)?);
        }
        let settings = Settings { env_map: EnvMap::Spherical, ..base.clone() };
        rows.push(row(ctx, format!("{name} spherical"), env, &v, &settings, size)?);
    }
    timing::progress_done();
    let column = |name: &str, unit: &str| Column { name: name.into(), unit: unit.into() };
    Ok(Table {
        title: format!(
            "Environment: cube face size against the lat-long map, at {width}x{height}, against the f64 lookup of the source ({RAYS}x{RAYS} rays per pixel)"
        ),
        columns: vec![
            column("environment pass", "ms"),
            column("GPU time", "ms"),
            column("sky error", ""),
            column("pole error", ""),
            column("mirror error", ""),
        ],
        rows,
    })
}

pub fn plot() -> PlotSpec {
    PlotSpec {
        x_column: 1,
        y_column: 4,
        log_x: false,
        log_y: true,
        title: "Environment: mirror-sphere error against frame GPU time (cube sizes and the lat-long map)".into(),
    }
}
