//! `blinn study shadows`: shadow-map resolution x filter on builtin:shadows, against f64
//! ray-cast visibility for each of its four lights (sun, spot, point lamp, grazing light),
//! a sweep of the depth bias from none to 8 times the default (acne against peter-panning),
//! 16-bit shadow depth against 32, and PCSS's constants (its blocker-search and filter grids
//! and its reach) one at a time around their defaults. Errors are pooled over the four
//! lights' shadow-factor views (pixel-weighted); GPU time is that of the shaded frame.
//!
//! Two references: the light as a point (what hard shadows and PCF approximate; the
//! misclassified fraction, acne and peter-panning are measured against it) and the light as
//! the extended emitter PCSS assumes (8x8 stratified samples; the mean absolute error of soft
//! shadows is measured against it, over every pixel and over the penumbrae alone). Pixels a
//! light does not reach (facing away, outside a spot's cone) are left out.

use super::report::{Column, PlotSpec, Row, Table};
use super::shadow_metrics::{compare, ShadowErrors};
use super::timing;
use crate::error::Result;
use crate::gpu::Context;
use crate::gpu_scene::shadow_maps::{light_size_param, scene_bounds};
use crate::reference::shadow_factor::{shadow_factors_of, Emitter, ReferencePixel};
use crate::reference::visibility::TriangleBvh;
use crate::renderer::Renderer;
use crate::scene::{builtin, Scene};
use crate::settings::{DebugView, PcssConstants, Settings, ShadowBias, ShadowDepth, ShadowFilter, TargetFormat};

pub const RESOLUTIONS: [u32; 4] = [256, 512, 1024, 2048];
pub const FILTERS: [ShadowFilter; 5] =
    [ShadowFilter::Hard, ShadowFilter::Bilinear, ShadowFilter::Pcf3, ShadowFilter::Pcf5, ShadowFilter::Pcss];
/// Extra rows at 2048 texels, hard shadows: no bias at all (acne), and 20 times the default
/// depth bias with 8 times its normal offset (peter-panning): the README's two pictures.
pub const BIASES: [(&str, ShadowBias); 2] = [
    ("bias 0,0,0", ShadowBias { constant: 0.0, slope: 0.0, normal: 0.0 }),
    ("bias 80,30,12", ShadowBias { constant: 80.0, slope: 30.0, normal: 12.0 }),
];
/// The depth-bias sweep: the default bias (constant, slope and normal offset together) times
/// each factor, hard shadows at 2048: acne at the small end, peter-panning at the large.
pub const BIAS_SCALES: [f32; 7] = [0.0, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0];
/// `--shadow-depth d16` at these resolutions and filters (the default d32's rows are the
/// resolution x filter grid's).
pub const DEPTH_ROWS: [(u32, ShadowFilter); 4] =
    [(512, ShadowFilter::Hard), (512, ShadowFilter::Pcf3), (2048, ShadowFilter::Hard), (2048, ShadowFilter::Pcf3)];
/// PCSS at 2048 texels with one constant changed from its default (search grid 8, filter
/// grid 5, reach 24 texels; the "pcss 2048" row of the grid): fewer and more samples of each
/// step, and half and twice the reach.
pub const PCSS_SWEEP: [(&str, PcssConstants); 6] = [
    ("search 4", PcssConstants { search_grid: 4, filter_grid: 5, max_texels: 24 }),
    ("search 12", PcssConstants { search_grid: 12, filter_grid: 5, max_texels: 24 }),
    ("filter 3", PcssConstants { search_grid: 8, filter_grid: 3, max_texels: 24 }),
    ("filter 8", PcssConstants { search_grid: 8, filter_grid: 8, max_texels: 24 }),
    ("reach 12", PcssConstants { search_grid: 8, filter_grid: 5, max_texels: 12 }),
    ("reach 48", PcssConstants { search_grid: 8, filter_grid: 5, max_texels: 48 }),
];
/// Samples per side of the extended-light reference (64 per pixel).
pub const AREA_SAMPLES: u32 = 8;

struct References {
    point: Vec<Vec<Option<ReferencePixel>>>,
    area: Vec<Vec<Option<ReferencePixel>>>,
}

fn references(scene: &Scene, width: u32, height: u32) -> Result<References> {
    let bvh = TriangleBvh::from_scene(scene);
    let camera = scene.camera.expect("builtin:shadows has a camera");
    let bounds = scene_bounds(scene);
    let (mut point, mut area) = (Vec::new(), Vec::new());
    for (i, light) in scene.lights.iter().enumerate() {
        timing::step(&format!("f64 reference: light {i} '{}'", light.name));
        point.push(shadow_factors_of(scene, &bvh, &camera, (width, height), i, Emitter::Point)?);
        let size = light_size_param(&light.kind, light.shadow.size.map(f64::from), &bounds);
        let emitter = Emitter::Area { size, samples: AREA_SAMPLES };
        area.push(shadow_factors_of(scene, &bvh, &camera, (width, height), i, emitter)?);
    }
    Ok(References { point, area })
}

/// Pixel-weighted means of the lights' errors (peter-panning weighted by contact pixels).
fn pooled(errors: &[ShadowErrors]) -> ShadowErrors {
    let pixels: usize = errors.iter().map(|e| e.pixels).sum();
    let contact: usize = errors.iter().map(|e| e.contact_pixels).sum();
    let mean = |f: fn(&ShadowErrors) -> f64| {
        errors.iter().map(|e| f(e) * e.pixels as f64).sum::<f64>() / (pixels.max(1) as f64)
    };
    ShadowErrors {
        pixels,
        misclassified: mean(|e| e.misclassified),
        mean_abs_error: mean(|e| e.mean_abs_error),
        acne: mean(|e| e.acne),
        peter_panning: errors.iter().map(|e| e.peter_panning * e.contact_pixels as f64).sum::<f64>()
            / (contact.max(1) as f64),
        contact_pixels: contact,
        penumbra_mae: errors.iter().map(|e| e.penumbra_mae * e.penumbra_pixels as f64).sum::<f64>()
            / (errors.iter().map(|e| e.penumbra_pixels).sum::<usize>().max(1) as f64),
        penumbra_pixels: errors.iter().map(|e| e.penumbra_pixels).sum(),
    }
}

fn row(ctx: &Context, scene: &Scene, refs: &References, label: String, base: &Settings) -> Result<Row> {
    let (mut against_point, mut against_area) = (Vec::new(), Vec::new());
    for light in 0..scene.lights.len() {
        let settings = Settings {
            debug: DebugView::ShadowFactor,
            debug_light: Some(light),
            target_format: TargetFormat::Rgba32F,
            ..base.clone()
        };
        let frame = Renderer::new(ctx, scene, &settings)?.render()?;
        // Background pixels (alpha 0) are left out; the references have None there too.
        let test: Vec<f32> = frame.rgba.chunks_exact(4).map(|p| if p[3] > 0.0 { p[0] } else { f32::NAN }).collect();
        against_point.push(compare(&test, &refs.point[light], base.width, base.height)?);
        against_area.push(compare(&test, &refs.area[light], base.width, base.height)?);
    }
    let (point, area) = (pooled(&against_point), pooled(&against_area));
    let mut renderer = Renderer::new(ctx, scene, base)?;
    let times = timing::median_pass_ms(&mut renderer, &label, &["shadow", "forward"])?;
    Ok(Row {
        label,
        values: vec![
            times[0],
            times[1],
            times[0] + times[1],
            100.0 * point.misclassified,
            point.mean_abs_error,
            area.mean_abs_error,
            area.penumbra_mae,
            100.0 * point.acne,
            100.0 * point.peter_panning,
        ],
    })
}

pub fn study(ctx: &Context, width: u32, height: u32) -> Result<Table> {
    let scene = builtin::shadows_scene();
    let refs = references(&scene, width, height)?;
    let mut rows = Vec::new();
    for res in RESOLUTIONS {
        for shadows in FILTERS {
            let settings = Settings { width, height, shadows, shadow_res: res, ..Settings::default() };
            rows.push(row(ctx, &scene, &refs, format!("{} {res}", shadows.name()), &settings)?);
        }
    }
    for (name, bias) in BIASES {
        let settings =
            Settings { width, height, shadows: ShadowFilter::Hard, shadow_bias: bias, ..Settings::default() };
        rows.push(row(ctx, &scene, &refs, format!("hard 2048 {name}"), &settings)?);
    }
    let default_bias = Settings::default().shadow_bias;
    for scale in BIAS_SCALES {
        let bias = ShadowBias {
            constant: default_bias.constant * scale,
            slope: default_bias.slope * scale,
            normal: default_bias.normal * scale,
        };
        let settings =
            Settings { width, height, shadows: ShadowFilter::Hard, shadow_bias: bias, ..Settings::default() };
        rows.push(row(ctx, &scene, &refs, format!("hard 2048 bias x{scale}"), &settings)?);
    }
    // Against the rows above of the same resolution and filter, which are d32.
    for (res, shadows) in DEPTH_ROWS {
        let settings =
            Settings { width, height, shadows, shadow_res: res, shadow_depth: ShadowDepth::D16, ..Settings::default() };
        rows.push(row(ctx, &scene, &refs, format!("{} {res} d16", shadows.name()), &settings)?);
    }
    rows.extend(pcss_rows(ctx, &scene, &refs, width, height)?);
    timing::progress_done();
    Ok(table(width, height, rows))
}

fn pcss_rows(ctx: &Context, scene: &Scene, refs: &References, width: u32, height: u32) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    for (name, pcss) in PCSS_SWEEP {
        let settings = Settings { width, height, shadows: ShadowFilter::Pcss, pcss, ..Settings::default() };
        rows.push(row(ctx, scene, refs, format!("pcss 2048 {name}"), &settings)?);
    }
    Ok(rows)
}

/// The PCSS rows alone, after the default's ("pcss 2048"): what tests/studies.rs checks
/// without running the whole study.
pub fn pcss_study(ctx: &Context, width: u32, height: u32) -> Result<Table> {
    let scene = builtin::shadows_scene();
    let refs = references(&scene, width, height)?;
    let settings = Settings { width, height, shadows: ShadowFilter::Pcss, ..Settings::default() };
    let mut rows = vec![row(ctx, &scene, &refs, "pcss 2048".into(), &settings)?];
    rows.extend(pcss_rows(ctx, &scene, &refs, width, height)?);
    timing::progress_done();
    Ok(table(width, height, rows))
}

fn table(width: u32, height: u32, rows: Vec<Row>) -> Table {
    let column = |name: &str, unit: &str| Column { name: name.into(), unit: unit.into() };
    Table {
        title: format!(
            "Shadow maps on builtin:shadows at {width}x{height}: resolution x filter, against f64 ray-cast visibility (4 lights pooled)"
        ),
        columns: vec![
            column("shadow passes", "ms"),
            column("forward pass", "ms"),
            column("GPU time", "ms"),
            column("misclassified", "%"),
            column("MAE vs point light", ""),
            column("MAE vs area light", ""),
            column("penumbra MAE vs area light", ""),
            column("acne", "%"),
            column("peter-panning", "%"),
        ],
        rows,
    }
}

pub fn plot() -> PlotSpec {
    PlotSpec {
        x_column: 2,
        y_column: 3,
        log_x: true,
        log_y: true,
        title: "Shadow maps: misclassified pixels against GPU time (resolution x filter)".into(),
    }
}
