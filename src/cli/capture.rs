//! `blinn capture`: one frame's passes, images and numbers, in a folder with an index.html.

use super::args::RenderArgs;
use super::prepare::{prepare, Prepared};
use super::{end_renderdoc_capture, renderdoc_if, validation_verdict};
use blinn::gpu::Context;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Args)]
pub struct CaptureCommand {
    /// The folder to write (it must not exist, unless --force).
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
    /// Replace DIR if it exists (only once the new capture is complete).
    #[arg(long)]
    force: bool,
    /// Also bracket the logged frame in a RenderDoc capture (see `blinn render --help`).
    #[arg(long)]
    renderdoc: bool,
    #[command(flatten)]
    args: RenderArgs,
}

pub fn run(cmd: CaptureCommand) -> anyhow::Result<ExitCode> {
    let CaptureCommand { output: dir, force, renderdoc, args } = cmd;
    blinn::capture::check_destination(&dir, force)?;
    // The frame as a PNG render draws it, so the manifest's plan is `blinn plan`'s.
    let Prepared { scene_name, scene, settings, .. } = prepare(&args, true)?.ending_as_8_bit();
    let ctx = Context::new(&args.device.context_options())?;
    let rd = renderdoc_if(renderdoc)?;
    if let Some(rd) = &rd {
        rd.start_frame(&format!("blinn capture {scene_name}"));
    }
    let start = Instant::now();
    let mut progress = |step: &str| eprintln!("capture: {step}");
    let result = blinn::capture::capture(&ctx, &scene, &settings, &dir, force, &mut progress);
    end_renderdoc_capture(rd.as_ref());
    let captured = result?;
    for warning in &captured.warnings {
        eprintln!("blinn: warning: {scene_name}: {warning}");
    }
    let images: usize = captured.passes.iter().map(|p| p.images.len()).sum::<usize>()
        + captured.once.iter().map(|o| o.images.len()).sum::<usize>();
    say!(
        "wrote {} ({} passes, {} once, {images} images, {:.1} s): open {} in a browser",
        dir.display(),
        captured.passes.len(),
        captured.once.len(),
        start.elapsed().as_secs_f64(),
        dir.join("index.html").display()
    );
    Ok(validation_verdict(ctx, ()))
}
