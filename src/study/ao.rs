//! `blinn study ao`: what ambient occlusion's accuracy costs. builtin:ao seen as AO alone
//! (every material white in the ambient term only, ambient 1, no lights: a pixel's value is
//! its AO) with `--ao off`, with AO baked into textures at several ray counts (`--ao map`),
//! and with SSAO at several ray counts, radii and resolutions, each against the f64 truth at
//! every pixel: the AO of the point the pixel's centre ray meets (reference::ao, TRUTH_RAYS
//! rays within the same distance). Error: RMSE over the pixels that show geometry, and mean
//! FLIP over the frame. Time: the bake's wall time on the CPU (once), the AO passes' GPU time
//! per frame.

use super::report::{Column, PlotSpec, Row, Table};
use super::{metrics, timing};
use crate::bake::{self, BakeOptions};
use crate::error::Result;
use crate::gpu::Context;
use crate::reference::ao::{ambient_occlusion_seeded, AoRays};
use crate::reference::raycast::pixel_ray;
use crate::reference::visibility::TriangleBvh;
use crate::renderer::Renderer;
use crate::scene::ao_scene::ao_scene;
use crate::scene::{Camera, Material, Scene};
use crate::settings::{AoMode, AoResolution, Settings, ShadowFilter, TargetFormat};
use glam::Vec3;

/// Rays per pixel of the truth: its own error is about 4e-3 (reference::ao's tests).
pub const TRUTH_RAYS: u32 = 1024;
pub const BAKE_RAYS: [u32; 4] = [4, 16, 64, 256];
/// The baked textures' side.
pub const BAKE_SIZE: u32 = 256;
pub const SSAO_SAMPLES: [u32; 4] = [4, 8, 16, 32];
/// SSAO radii as multiples of the truth's distance.
pub const SSAO_RADII: [f32; 3] = [0.5, 1.0, 2.0];

/// `scene` as AO alone: every material ka = 1, kd = ks = 0, nothing emitted or reflected,
/// no texture but the occlusion map; no lights, no environment, ambient 1.
pub fn ao_only(scene: &Scene) -> Scene {
    let mut out = scene.clone();
    out.lights.clear();
    out.environment = None;
    out.ambient = Vec3::ONE;
    for m in &mut out.materials {
        *m = Material {
            name: m.name.clone(),
            occlusion_texture: m.occlusion_texture.clone(),
            occlusion_strength: m.occlusion_strength,
            alpha_mode: m.alpha_mode,
            double_sided: m.double_sided,
            ..Material::blinn_phong(&m.name, Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1.0)
        };
    }
    out
}

/// The f64 AO at every pixel's centre ray hit (row-major, top row first), None where the ray
/// meets nothing; the hemisphere is the hit triangle's, turned towards the eye. On every
/// core, each pixel with its own seed.
pub fn truth(
    scene: &Scene,
    camera: &Camera,
    (width, height): (u32, u32),
    rays: u32,
    distance: f64,
) -> Vec<Option<f64>> {
    let bvh = TriangleBvh::from_scene(scene);
    let diagonal = scene.bounds().map_or(1.0, |(lo, hi)| f64::from((hi - lo).length()));
    let offset = diagonal * 1e-5;
    let pixel = |i: usize| {
        let (x, y) = ((i % width as usize) as u32, (i / width as usize) as u32);
        let (origin, dir) = pixel_ray(camera, width, height, x, y);
        let (t, n, _) = bvh.closest_hit(origin, dir)?;
        let n = if n.dot(dir) > 0.0 { -n } else { n };
        let seed = (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0xa0;
        Some(ambient_occlusion_seeded(&bvh, origin + dir * t, n, AoRays { count: rays, distance, offset, seed }))
    };
    super::per_pixel((width * height) as usize, pixel)
}

/// RMSE of a render's red channel against the truth over the pixels that show geometry,
/// and how many those are.
pub fn hit_rmse(rgba: &[f32], truth: &[Option<f64>]) -> (f64, usize) {
    let (sum, n) = rgba.chunks_exact(4).zip(truth).fold((0.0, 0usize), |(sum, n), (p, t)| match t {
        Some(t) => (sum + (f64::from(p[0]) - t).powi(2), n + 1),
        None => (sum, n),
    });
    ((sum / n.max(1) as f64).sqrt(), n)
}

/// The truth as an RGBA image (grey AO), for FLIP; where nothing is hit, the render's own
/// pixel (the background is not what is measured).
pub fn truth_image(truth: &[Option<f64>], rgba: &[f32]) -> Vec<f32> {
    truth
        .iter()
        .zip(rgba.chunks_exact(4))
        .flat_map(|(t, p)| match t {
            Some(t) => [*t as f32, *t as f32, *t as f32, 1.0],
            None => [p[0], p[1], p[2], p[3]],
        })
        .collect()
}

pub fn settings(width: u32, height: u32, ao: AoMode) -> Settings {
    Settings {
        width,
        height,
        ao,
        shadows: ShadowFilter::Off,
        target_format: TargetFormat::Rgba32F,
        ..Settings::default()
    }
}

/// The distance the study's truth and its bakes use: bake-ao's default for builtin:ao.
pub fn distance(scene: &Scene) -> f64 {
    bake::distance_for(scene, &BakeOptions::default())
}

pub fn study(ctx: &Context, width: u32, height: u32) -> Result<Table> {
    let base = ao_scene();
    let camera = base.camera_or_default();
    let scene = ao_only(&base);
    let d = distance(&scene);
    let mut truths = Vec::new();
    for factor in SSAO_RADII {
        timing::step(&format!("truth: {TRUTH_RAYS} rays a pixel within {:.3}", d * f64::from(factor)));
        truths.push(truth(&scene, &camera, (width, height), TRUTH_RAYS, d * f64::from(factor)));
    }
    let truth_at_d = &truths[1];
    let mut rows = Vec::new();
    let mut measure =
        |label: String, scene: &Scene, s: Settings, truth: &[Option<f64>], bake_ms: f64, radius: f64| -> Result<()> {
            let mut renderer = Renderer::new(ctx, scene, &s)?;
            let times = timing::median_pass_ms(&mut renderer, &label, &["", "ao pre-pass", "ssao"])?;
            let frame = renderer.render()?;
            let (rmse, _) = hit_rmse(&frame.rgba, truth);
            let flip = metrics::flip_mean(&frame.rgba, &truth_image(truth, &frame.rgba), width, height)?;
            let samples = if s.ao == AoMode::Ssao { f64::from(s.ao_samples) } else { 0.0 };
            let scale = if s.ao_resolution == AoResolution::Half { 0.5 } else { 1.0 };
            rows.push(Row {
                label,
                values: vec![samples, radius, scale, bake_ms, times[1] + times[2], times[0], rmse, flip],
            });
            Ok(())
        };
    measure("off".into(), &scene, settings(width, height, AoMode::Off), truth_at_d, 0.0, d)?;
    for rays in BAKE_RAYS {
        let options = BakeOptions { rays, distance: Some(d), size: BAKE_SIZE, ..BakeOptions::default() };
        timing::step(&format!("bake: {rays} rays a texel"));
        let baked = bake::bake(&scene, &options, &mut |done, total| {
            timing::progress(&format!("bake: {rays} rays a texel, {done}/{total}"))
        });
        let mut with_maps = scene.clone();
        bake::apply(&mut with_maps, &baked);
        let label = format!("map: baked at {rays} rays, {BAKE_SIZE}^2");
        measure(label, &with_maps, settings(width, height, AoMode::Map), truth_at_d, baked.seconds * 1e3, d)?;
    }
    for (factor, truth) in SSAO_RADII.iter().zip(&truths) {
        for resolution in [AoResolution::Full, AoResolution::Half] {
            for samples in SSAO_SAMPLES {
                let radius = d * f64::from(*factor);
                let s = Settings {
                    ao_samples: samples,
                    ao_radius: Some(radius as f32),
                    ao_resolution: resolution,
                    ..settings(width, height, AoMode::Ssao)
                };
                let label = format!("ssao: {samples} rays, radius {factor}d, {resolution} resolution");
                measure(label, &scene, s, truth, 0.0, radius)?;
            }
        }
    }
    timing::progress_done();
    let column = |name: &str, unit: &str| Column { name: name.into(), unit: unit.into() };
    Ok(Table {
        title: format!(
            "Ambient occlusion at {width}x{height} on builtin:ao, against {TRUTH_RAYS} f64 rays a pixel within the same distance (d = {d:.4})"
        ),
        columns: vec![
            column("SSAO rays", ""),
            column("distance", "scene units"),
            column("AO resolution", "of the frame's"),
            column("bake time (CPU, once)", "ms"),
            column("AO GPU time", "ms"),
            column("GPU time", "ms"),
            column("RMSE", "AO"),
            column("FLIP mean", ""),
        ],
        rows,
    })
}

pub fn plot() -> PlotSpec {
    PlotSpec {
        x_column: 5,
        y_column: 6,
        log_x: true,
        log_y: true,
        title: "Ambient occlusion: RMSE against the frame's GPU time (off, baked maps, SSAO)".into(),
    }
}
