//! `blinn study filtering`: every filter mode on builtin:checkerboard and on a glTF scene,
//! GPU time per frame against the error from the notes' ground truth, a 512-sample render
//! with bilinear magnification (`--spp 512 --filter bilinear`); and bilinear at `--spp` 4,
//! 16 and 64, what supersampling costs on the way to that truth.

use super::report::{Column, PlotSpec, Row, Table};
use super::{metrics, timing};
use crate::error::Result;
use crate::gpu::Context;
use crate::renderer::Renderer;
use crate::scene::Scene;
use crate::settings::{FilterOverride, Settings};

pub const REFERENCE_SPP: u32 = 512;

/// The filters of the study, in the notes' order.
pub const FILTERS: [(&str, FilterOverride); 8] = [
    ("nearest", FilterOverride::Nearest),
    ("bilinear", FilterOverride::Bilinear),
    ("trilinear", FilterOverride::Trilinear),
    ("aniso2", FilterOverride::Aniso2),
    ("aniso4", FilterOverride::Aniso4),
    ("aniso8", FilterOverride::Aniso8),
    ("aniso16", FilterOverride::Aniso16),
    ("ewa", FilterOverride::Ewa),
];

/// `--spp` rows: bilinear filtering supersampled, converging to the reference (which is
/// the same at 512); GPU time is the sum over the samples.
pub const SUPERSAMPLED: [u32; 3] = [4, 16, 64];

/// One scene's table: a row per filter, and per supersampling rate of bilinear, with GPU
/// time, RMSE, PSNR and mean FLIP.
pub fn study_scene(ctx: &Context, name: &str, scene: &Scene, width: u32, height: u32) -> Result<Table> {
    let base = Settings { width, height, ..Settings::default() };
    timing::step(&format!("{name}: reference, {REFERENCE_SPP} samples per pixel"));
    let reference_settings = Settings { spp: REFERENCE_SPP, filter: Some(FilterOverride::Bilinear), ..base.clone() };
    let reference = Renderer::new(ctx, scene, &reference_settings)?.render()?.rgba;
    let mut rows = Vec::new();
    let configs = FILTERS
        .iter()
        .map(|&(label, filter)| (label.to_string(), filter, 1))
        .chain(SUPERSAMPLED.iter().map(|&spp| (format!("bilinear spp{spp}"), FilterOverride::Bilinear, spp)));
    for (label, filter, spp) in configs {
        let settings = Settings { filter: Some(filter), spp, ..base.clone() };
        let mut renderer = Renderer::new(ctx, scene, &settings)?;
        let (frame, gpu_ms) = timing::median_gpu_ms(&mut renderer, &format!("{name}: {label}"))?;
        rows.push(Row {
            label,
            values: vec![
                gpu_ms,
                metrics::flip_mean(&frame.rgba, &reference, width, height)?,
                metrics::rmse(&frame.rgba, &reference)?,
                metrics::psnr(&frame.rgba, &reference)?,
            ],
        });
    }
    timing::progress_done();
    Ok(Table {
        title: format!("Texture filtering on {name} at {width}x{height}, against {REFERENCE_SPP} spp bilinear"),
        columns: vec![
            Column { name: "GPU time".into(), unit: "ms".into() },
            Column { name: "FLIP mean".into(), unit: String::new() },
            Column { name: "RMSE".into(), unit: "linear".into() },
            Column { name: "PSNR".into(), unit: "dB".into() },
        ],
        rows,
    })
}

pub fn plot(name: &str) -> PlotSpec {
    PlotSpec {
        x_column: 0,
        y_column: 1,
        log_x: true,
        log_y: false,
        title: format!("{name}: FLIP error against GPU time per frame"),
    }
}
