//! `blinn view`: the scene in a window, with the quality settings on keys.

use super::args::{enum_parser, RenderArgs};
use super::prepare::{prepare, Prepared};
use super::validation_verdict;
use blinn::output::{self, OutputFormat};
use blinn::viewer::controls::Action;
use blinn::viewer::swapchain::PresentMode;
use blinn::viewer::{ViewOptions, ViewSummary};
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
pub struct ViewCommand {
    /// How frames reach the screen: fifo (vsync), mailbox or immediate; fifo when the one
    /// asked for is missing.
    #[arg(long, value_name = "MODE", value_parser = enum_parser::<PresentMode>(), default_value_t = PresentMode::Fifo)]
    present_mode: PresentMode,
    /// Close after N frames (for tests and measurements).
    #[arg(long, value_name = "N")]
    frames: Option<u64>,
    /// With --frames: save the last presented frame as a PNG.
    #[arg(long, value_name = "FILE.png", requires = "frames")]
    screenshot: Option<PathBuf>,
    /// Ask for a new window size after FRAME frames, as FRAME:WxH (tests).
    #[arg(long, value_name = "FRAME:WxH", hide = true)]
    resize_at: Option<String>,
    /// Act on a key after FRAME frames, as FRAME:KEY with KEY as in the key map (KeyC,
    /// Digit5, ...); repeatable (tests).
    #[arg(long, value_name = "FRAME:KEY", hide = true)]
    press: Vec<String>,
    #[command(flatten)]
    args: RenderArgs,
}

pub fn run(cmd: ViewCommand) -> anyhow::Result<ExitCode> {
    let ViewCommand { present_mode, frames, screenshot, resize_at, press, args } = cmd;
    let presses = press.iter().map(|p| parse_press(p)).collect::<Result<Vec<_>, _>>()?;
    let resize_at = resize_at.as_deref().map(parse_resize).transpose()?;
    if let Some(path) = &screenshot {
        check_screenshot_path(path)?;
    }
    // The viewer applies --force-all itself, at every rebuild (a key toggles it).
    let Prepared { scene_name, scene, mut settings, .. } = prepare(&args, false)?;
    settings.derived.force_all = args.force_all;
    let (ctx, event_loop) = blinn::viewer::context_and_loop(args.device.context_options())?;
    say!("blinn view {scene_name} on {}; press h for the keys", ctx.info().name);
    let options = ViewOptions {
        present_mode,
        frames,
        screenshot: screenshot.clone(),
        resize_at,
        presses,
        title: format!("blinn view {scene_name}"),
    };
    let summary = blinn::viewer::run(&ctx, event_loop, scene, settings, options)?;
    if let (Some(path), Some(shot)) = (&screenshot, &summary.screenshot) {
        output::write_atomically(path, &output::encode_png_rgba8(&shot.rgba8, shot.width, shot.height)?)?;
        say!("wrote {} ({}x{}, the last of {} frames)", path.display(), shot.width, shot.height, summary.frames);
    }
    print_summary(&summary);
    Ok(validation_verdict(ctx, ()))
}

fn print_summary(summary: &ViewSummary) {
    say!("{} frames, {} resize(s), {} renderer build(s)", summary.frames, summary.resizes, summary.renderer_builds);
    // The first frames compile the pipelines' shader variants and render the shadow maps.
    let median = |v: &[f64]| {
        let mut v: Vec<f64> = v.iter().skip(2).copied().collect();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied()
    };
    if let (Some(frame), Some(gpu)) = (median(&summary.frame_ms), median(&summary.gpu_ms)) {
        say!("median after the first two frames: {frame:.2} ms per frame, GPU {gpu:.2} ms");
    }
}

/// `--screenshot`: a .png in a folder that exists, checked before the window opens.
fn check_screenshot_path(path: &Path) -> blinn::Result<()> {
    output::destination_folder(path)?;
    if OutputFormat::from_path(path)? != OutputFormat::Png {
        return Err(blinn::Error::Usage(format!("--screenshot {}: the screenshot is a .png", path.display())));
    }
    Ok(())
}

/// `--press FRAME:KEY`.
fn parse_press(p: &str) -> blinn::Result<(u64, Action)> {
    let bad = || blinn::Error::Usage(format!("--press {p}: expected FRAME:KEY, like 3:Digit5"));
    let (frame, key) = p.split_once(':').ok_or_else(bad)?;
    let action = blinn::viewer::controls::action_for(key).ok_or_else(bad)?;
    Ok((frame.parse::<u64>().map_err(|_| bad())?, action))
}

/// `--resize-at FRAME:WxH`.
fn parse_resize(s: &str) -> blinn::Result<(u64, u32, u32)> {
    let bad = || blinn::Error::Usage(format!("--resize-at {s}: expected FRAME:WxH, like 5:320x200"));
    let (frame, size) = s.split_once(':').ok_or_else(bad)?;
    let (w, h) = size.split_once('x').ok_or_else(bad)?;
    let frame = frame.parse().map_err(|_| bad())?;
    let (w, h): (u32, u32) = (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
    if w == 0 || h == 0 {
        return Err(bad());
    }
    Ok((frame, w, h))
}
