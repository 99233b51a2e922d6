//! `blinn study savings`: what deriving the frame plan from the scene saves. Each built-in
//! scene's GPU time per frame (timestamps, median of the timed frames) with its own plan and
//! with `--force-all` (plan::force_all: every effect on).

use super::report::{Column, PlotSpec, Row, Table};
use super::timing;
use crate::error::Result;
use crate::gpu::Context;
use crate::plan::force_all;
use crate::renderer::Renderer;
use crate::scene::builtin;
use crate::settings::Settings;

pub fn study(ctx: &Context, width: u32, height: u32) -> Result<Table> {
    let base = Settings { width, height, ..Settings::default() };
    let mut rows = Vec::new();
    for (name, _) in builtin::BUILTINS {
        let scene = builtin::load(name)?;
        let (forced_scene, forced_settings) = force_all(&scene, &base);
        let mut values = Vec::new();
        for (label, scene, settings) in [("derived", &scene, &base), ("forced", &forced_scene, &forced_settings)] {
            let mut renderer = Renderer::new(ctx, scene, settings)?;
            let passes = renderer.plan().passes.len() as f64;
            let (_, ms) = timing::median_gpu_ms(&mut renderer, &format!("builtin:{name} {label}"))?;
            values.extend([passes, ms]);
        }
        rows.push(Row { label: format!("builtin:{name}"), values });
    }
    timing::progress_done();
    let column = |name: &str, unit: &str| Column { name: name.into(), unit: unit.into() };
    Ok(Table {
        title: format!(
            "GPU time per frame with the plan derived from the scene and with --force-all, at {width}x{height}"
        ),
        columns: vec![
            column("passes", ""),
            column("GPU time", "ms"),
            column("passes forced", ""),
            column("GPU time forced", "ms"),
        ],
        rows,
    })
}

pub fn plot() -> PlotSpec {
    PlotSpec {
        x_column: 1,
        y_column: 3,
        log_x: true,
        log_y: true,
        title: "GPU time per frame: --force-all against the derived plan".into(),
    }
}
