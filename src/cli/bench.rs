//! `blinn bench`: measured frames of one scene, or a sweep of one quantity into a table.

use super::args::RenderArgs;
use super::prepare::{prepare, Prepared};
use super::validation_verdict;
use blinn::bench::BenchOptions;
use blinn::bench_sweep::Sweep;
use blinn::gpu::Context;
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
pub struct BenchCommand {
    /// Frames measured, after the warm-up (default 100; 10 per point of a sweep).
    #[arg(long, value_name = "N")]
    frames: Option<u32>,
    /// Instead of one scene, sweep one quantity and write a table and a plot into -o DIR:
    /// pixels (256^2 to 2048^2), triangles (1k to 4M), lights (1 to 64) or draws (1 to 10k).
    #[arg(long, value_name = "KIND", value_parser = super::args::enum_parser::<Sweep>())]
    sweep: Option<Sweep>,
    /// The folder a sweep writes BENCH-KIND.md, .csv, .json, .svg and .png into.
    #[arg(short, long, value_name = "DIR", default_value = "bench")]
    output: PathBuf,
    /// Frames rendered first and not measured (after the first frame, which is reported).
    #[arg(long, default_value_t = 5, value_name = "N")]
    warmup: u32,
    /// Print JSON (schema blinn-bench/1) instead of text.
    #[arg(long)]
    json: bool,
    /// Render the shadow maps in every frame instead of reusing them (like for like with a
    /// renderer that draws them each frame).
    #[arg(long)]
    redraw_shadows: bool,
    #[command(flatten)]
    args: RenderArgs,
}

pub fn run(cmd: BenchCommand) -> anyhow::Result<ExitCode> {
    let BenchCommand { frames, sweep, output: out_dir, warmup, json, redraw_shadows, args } = cmd;
    let frames = frames.unwrap_or(if sweep.is_some() { 10 } else { 100 });
    if frames == 0 {
        return Err(blinn::Error::Usage("--frames must be at least 1".into()).into());
    }
    let options = BenchOptions { frames, warmup, redraw_shadows };
    if let Some(sweep) = sweep {
        return run_sweep(sweep, options, &out_dir, &args);
    }
    // Timed as the frame of a PNG render would be.
    let Prepared { scene, settings, .. } = prepare(&args, true)?.ending_as_8_bit();
    let device_start = std::time::Instant::now();
    let ctx = Context::new(&args.device.context_options())?;
    let clock = blinn::bench::ProcessClock {
        started: super::started(),
        instance_device_ms: device_start.elapsed().as_secs_f64() * 1e3,
    };
    let mut progress = |done: u32| {
        if done % 25 == 0 || done == frames {
            eprintln!("bench: {done}/{frames} frames");
        }
    };
    let report = blinn::bench::run(&ctx, &scene, &settings, options, clock, &mut progress)?;
    if json {
        say!("{}", serde_json::to_string_pretty(&report.to_json())?);
    } else {
        say!("{}", report.to_text().trim_end());
    }
    Ok(validation_verdict(ctx, ()))
}

/// `--sweep KIND`: the table and plot of generated scenes, written into `out_dir`.
fn run_sweep(sweep: Sweep, options: BenchOptions, out_dir: &Path, args: &RenderArgs) -> anyhow::Result<ExitCode> {
    blinn::study::report::ensure_folder(out_dir)?;
    let ctx = Context::new(&args.device.context_options())?;
    let mut progress = |step: &str| eprintln!("bench: {step}");
    let table = blinn::bench_sweep::table(&ctx, sweep, options, &mut progress)?;
    let machine = blinn::study::machine_description(ctx.info());
    let stem = format!("bench-{sweep}");
    let plot = blinn::bench_sweep::plot(sweep);
    for path in blinn::study::report::write_all(out_dir, &stem, &table, &plot, &machine)? {
        say!("wrote {}", path.display());
    }
    Ok(validation_verdict(ctx, ()))
}
