//! `blinn study hdr-format`: the colour target's precision (`--hdr-format rgba32f|rgba16f|
//! srgb8`) on builtin:sphere's light and material (a 512x256 sphere, so that tessellation
//! adds less than rgba16f's rounding to the error: RMSE 1.4e-5 against 9.7e-5), against the shading study's f64 Blinn-Phong image of the exact sphere and
//! against the rgba32f frame. The three targets hold the same shading rounded to 24, 11 and 8
//! bits (the last in sRGB steps and clipped at 1, where the highlight exceeds it), so the
//! error against rgba32f can only rise from rgba32f to rgba16f to srgb8.
//!
//! Time: the frame's GPU time; the target's bytes per pixel are 16, 8 and 4. The light casts
//! no shadow here: a convex sphere cannot shadow its lit side, and the point light's six
//! shadow passes would double the frame's time for nothing.

use super::report::{Column, PlotSpec, Row, Table};
use super::{metrics, shading, timing};
use crate::error::Result;
use crate::gpu::Context;
use crate::renderer::Renderer;
use crate::scene::builtin;
use crate::scene::shapes::uv_sphere;
use crate::settings::{Settings, TargetFormat};

/// The sphere's segments around (and half as many rings): fine enough that tessellation
/// leaves an error below rgba16f's rounding, a quarter of builtin:sphere's triangles.
pub const SEGMENTS: u32 = 512;

/// The formats, widest first: the first is what the others are compared with.
pub const FORMATS: [TargetFormat; 3] = [TargetFormat::Rgba32F, TargetFormat::Rgba16F, TargetFormat::Srgb8];

/// Largest absolute difference of any RGB channel.
fn max_abs(test: &[f32], reference: &[f32]) -> f64 {
    test.chunks_exact(4)
        .zip(reference.chunks_exact(4))
        .flat_map(|(t, r)| (0..3).map(move |k| (f64::from(t[k]) - f64::from(r[k])).abs()))
        .fold(0.0, f64::max)
}

pub fn study(ctx: &Context, width: u32, height: u32) -> Result<Table> {
    let truth = shading::reference_image(width, height);
    let mut scene = builtin::sphere_scene();
    scene.lights.iter_mut().for_each(|l| l.shadow.cast = false);
    scene.meshes[0] = uv_sphere("sphere", SEGMENTS, SEGMENTS / 2);
    let mut frames = Vec::new();
    for format in FORMATS {
        let settings = Settings { width, height, target_format: format, ..Settings::default() };
        let mut renderer = Renderer::new(ctx, &scene, &settings)?;
        let (frame, gpu_ms) = timing::median_gpu_ms(&mut renderer, &format.to_string())?;
        frames.push((format, frame.rgba, gpu_ms));
    }
    timing::progress_done();
    let widest = frames[0].1.clone();
    let mut rows = Vec::new();
    for (format, rgba, gpu_ms) in frames {
        rows.push(Row {
            label: format.to_string(),
            values: vec![
                gpu_ms,
                metrics::rmse(&rgba, &truth)?,
                metrics::flip_mean(&rgba, &truth, width, height)?,
                metrics::rmse(&rgba, &widest)?,
                max_abs(&rgba, &widest),
            ],
        });
    }
    let column = |name: &str, unit: &str| Column { name: name.into(), unit: unit.into() };
    Ok(Table {
        title: format!("Colour target precision (--hdr-format) on builtin:sphere at {width}x{height}, against f64 shading and rgba32f"),
        columns: vec![
            column("GPU time", "ms"),
            column("RMSE vs f64", "linear"),
            column("FLIP mean vs f64", ""),
            column("RMSE vs rgba32f", "linear"),
            column("max error vs rgba32f", "linear"),
        ],
        rows,
    })
}

pub fn plot() -> PlotSpec {
    PlotSpec {
        x_column: 0,
        y_column: 1,
        log_x: true,
        log_y: true,
        title: "Colour target precision: RMSE against f64 shading, against GPU time".into(),
    }
}
