//! The blinn command line: the subcommands, one module each, every one a thin call into the
//! library, and what they share.

/// println! that ignores a closed stdout (`blinn render --timings | head` must not panic).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

pub mod args;
pub mod bake_ao;
pub mod bench;
pub mod capture;
pub mod info;
pub mod plan;
pub mod prepare;
pub mod render;
pub mod study;
pub mod timings;
pub mod view;
pub mod volume_args;

use blinn::gpu::renderdoc::{self, RenderDoc};
use blinn::gpu::Context;
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::process::ExitCode;
use std::sync::OnceLock;
use std::time::Instant;

/// When main began: what `blinn bench` counts a process's start-up from.
static STARTED: OnceLock<Instant> = OnceLock::new();

/// Notes the process's start; main calls it first.
pub fn mark_start() {
    STARTED.get_or_init(Instant::now);
}

/// When the process started (main), or now if nothing marked it.
pub fn started() -> Instant {
    *STARTED.get_or_init(Instant::now)
}

#[derive(Parser)]
#[command(
    name = "blinn",
    version,
    about = "An explicit Vulkan 1.3 renderer: Blinn-Phong, deterministic offscreen renders, measured accuracy",
    after_help = "Examples:\n  blinn render -o default.png\n  blinn render builtin:sphere --shading gouraud -o sphere.exr --timings\n  blinn plan builtin:mirror\n  blinn info\n\nEnvironment:\n  BLINN_VALIDATION=1  Khronos validation + synchronization validation; any message fails the run\n  BLINN_DEVICE=NAME   force a device by (part of) its name or its index, like --device"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Render a scene offscreen to a PNG (8-bit sRGB) or an EXR (linear float32).
    #[command(
        after_help = "Examples:\n  blinn render -o default.png\n  blinn render builtin:default --shading flat --width 640 --height 360 -o flat.png\n  blinn render builtin:sphere -o sphere.exr --hdr-format rgba32f\n  blinn render --eye 0,3,8 --target 0,0.5,0 --fov 35 --tonemap aces --exposure 0.5 -o look.png\n  blinn render builtin:volume --volume-shading on --volume-density 0.3 -o bucky.png\n  blinn render --volume head.vti --volume-transfer ramp.json -o head.png\n  blinn render --list-builtins"
    )]
    Render(Box<render::RenderCommand>),
    /// Capture one frame: every pass's outputs (PNG and EXR), GPU time, pipeline statistics,
    /// draws and barriers, the work done once with every mip level, in manifest.json and a
    /// self-contained index.html.
    #[command(
        after_help = "Examples:\n  blinn capture builtin:mirror -o mirror-capture\n  blinn capture model.gltf --env sky.hdr -o cap --width 640 --height 360\n  blinn capture builtin:shadows -o cap --force\n  renderdoccmd capture -w -c frame blinn capture builtin:default -o cap --renderdoc\n\nThen open DIR/index.html in a browser. manifest.json follows schema blinn-capture/1 (docs/capture.md)."
    )]
    Capture(Box<capture::CaptureCommand>),
    /// Open the scene in a window: orbit, pan and zoom, and change the quality settings live.
    View(Box<view::ViewCommand>),
    /// Measure frames of a scene: GPU time per pass and per frame, CPU recording time, wall
    /// time, the first frame, and GPU memory by category.
    #[command(
        after_help = "Examples:\n  blinn bench builtin:default --frames 100\n  blinn bench --sweep draws -o bench\n  blinn bench builtin:wgpu-shadow --width 1024 --height 768 --shadow-res 512 --redraw-shadows\n  blinn bench builtin:wgpu-mipmap --json > mipmap.json\n\nJSON schema blinn-bench/1 (docs/performance.md)."
    )]
    Bench(Box<bench::BenchCommand>),
    /// Show the frame plan: the passes a scene needs with why, what is skipped with why, and
    /// the pipelines and resources they imply. Takes render's scene and effect flags.
    #[command(
        after_help = "Examples:\n  blinn plan\n  blinn plan builtin:mirror --json\n  blinn plan builtin:shadows --shadows off\n  blinn plan model.gltf --env sky.hdr\n\nJSON schema blinn-plan/1 (see docs/plan.md)."
    )]
    Plan(Box<plan::PlanCommand>),
    /// Measure what accuracy costs in time: error against ground truth and GPU time per frame.
    #[command(
        after_help = "Examples:\n  blinn study filtering -o study\n  blinn study shading -o study --width 256 --height 256\n  blinn study shadows -o study\n  blinn study environment -o study\n  blinn study environment -o study --env sky.hdr\n  blinn study ao -o study --width 320 --height 180\n  blinn study savings -o study --width 1280 --height 720\n  blinn study all -o study\n\nWrites STUDY-SCENE.md, .csv, .json, .svg and .png into the folder."
    )]
    Study(study::StudyCommand),
    /// Bake ambient occlusion by ray casting on the CPU into a copy of a glTF file: an
    /// occlusion texture where a UV set maps the mesh one to one, a per-vertex _AO otherwise.
    #[command(after_help = bake_ao::AFTER_HELP)]
    BakeAo(bake_ao::BakeAoCommand),
    /// Show the Vulkan devices, which one blinn picks, and whether validation is available.
    #[command(after_help = "Example:\n  blinn info\n  BLINN_DEVICE=llvmpipe blinn info")]
    Info(args::DeviceArgs),
}

/// The command line, parsed; --help, --version and a usage error (exit code 2) end the
/// process here.
pub fn parse() -> Command {
    // The viewer's key map comes from one table, so `view --help` shows it as it is.
    let view_help = format!(
        "Examples:\n  blinn view\n  blinn view assets/gltf-samples/DamagedHelmet/glTF/DamagedHelmet.gltf --env assets/env/chinese_garden_1k.hdr\n  blinn view builtin:shadows --present-mode mailbox\n  xvfb-run -a blinn view builtin:mirror --frames 10 --screenshot last.png\n\nKeys:\n{}",
        blinn::viewer::controls::key_map()
    );
    let matches = Cli::command().mut_subcommand("view", |c| c.after_help(view_help)).get_matches();
    match Cli::from_arg_matches(&matches) {
        Ok(cli) => cli.command,
        Err(e) => e.exit(),
    }
}

/// With validation on, any error or warning makes the run fail (exit code 1). The verdict is
/// taken after everything is destroyed, so leaks reported at vkDestroyDevice count too.
pub fn validation_verdict<T>(ctx: Context, owner_of_gpu_objects: T) -> ExitCode {
    let log = ctx.validation_log();
    drop(owner_of_gpu_objects);
    drop(ctx);
    match log.map(|log| log.counts()) {
        Some(counts) if !counts.is_clean() => {
            eprintln!("blinn: validation reported {} error(s) and {} warning(s)", counts.errors, counts.warnings);
            ExitCode::from(1)
        }
        _ => ExitCode::SUCCESS,
    }
}

/// RenderDoc, when `--renderdoc` asked for it: attached, or a usage error saying how to
/// attach it. Call after the context exists (RenderDoc's layer loads with the instance).
pub fn renderdoc_if(wanted: bool) -> anyhow::Result<Option<RenderDoc>> {
    if !wanted {
        return Ok(None);
    }
    let rd = RenderDoc::attached().ok_or_else(|| blinn::Error::Usage(renderdoc::HOW_TO_ATTACH.into()))?;
    // Validation messages stay visible to blinn (and so fail a validated run) while capturing.
    rd.unmute_debug_output();
    Ok(Some(rd))
}

pub fn end_renderdoc_capture(rd: Option<&RenderDoc>) {
    if let Some(rd) = rd {
        match rd.end_frame() {
            Some(path) => say!("renderdoc: wrote {path}"),
            None => eprintln!("blinn: warning: RenderDoc did not write a capture"),
        }
    }
}
