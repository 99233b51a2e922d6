//! The blinn command line. Every subcommand is a thin call into the library.

use anyhow::Context as _;
use blinn::gpu::renderdoc::{self, RenderDoc};
use blinn::gpu::{Context, ContextOptions};
use blinn::output::{self, OutputFormat};
use blinn::renderer::Renderer;
use blinn::scene::gltf::{self, LoadOptions, LoadTimings};
use blinn::scene::normals::NormalWeighting;
use blinn::scene::{builtin, Camera, Scene};
use blinn::settings::{
    DebugView, EnvMap, FilterOverride, MipGeneration, Settings, Shading, ShadowBias, ShadowDepth, ShadowFilter,
    TargetFormat, Tonemap,
};
use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand, ValueEnum};
use glam::Vec3;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// println! that ignores a closed stdout (`blinn render --timings | head` must not panic).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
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
enum Command {
    /// Render a scene offscreen to a PNG (8-bit sRGB) or an EXR (linear float32).
    #[command(
        after_help = "Examples:\n  blinn render -o default.png\n  blinn render builtin:default --shading flat --width 640 --height 360 -o flat.png\n  blinn render builtin:sphere -o sphere.exr --hdr-format rgba32f\n  blinn render --eye 0,3,8 --target 0,0.5,0 --fov 35 --tonemap aces --exposure 0.5 -o look.png\n  blinn render --list-builtins"
    )]
    Render(Box<RenderCommand>),
    /// Capture one frame: every pass's outputs (PNG and EXR), GPU time, pipeline statistics,
    /// draws and barriers, the work done once with every mip level, in manifest.json and a
    /// self-contained index.html.
    #[command(
        after_help = "Examples:\n  blinn capture builtin:mirror -o mirror-capture\n  blinn capture model.gltf --env sky.hdr -o cap --width 640 --height 360\n  blinn capture builtin:shadows -o cap --force\n  renderdoccmd capture -w -c frame blinn capture builtin:default -o cap --renderdoc\n\nThen open DIR/index.html in a browser. manifest.json follows schema blinn-capture/1 (README, Frame capture)."
    )]
    Capture(Box<CaptureCommand>),
    /// Open the scene in a window: orbit, pan and zoom, and change the quality settings live.
    View(Box<ViewCommand>),
    /// Measure frames of a scene: GPU time per pass and per frame, CPU recording time, wall
    /// time, the first frame, and GPU memory by category.
    #[command(
        after_help = "Examples:\n  blinn bench builtin:default --frames 100\n  blinn bench --sweep draws -o bench\n  blinn bench builtin:wgpu-shadow --width 1024 --height 768 --shadow-res 512 --redraw-shadows\n  blinn bench builtin:wgpu-mipmap --json > mipmap.json\n\nJSON schema blinn-bench/1 (README, Performance)."
    )]
    Bench(Box<BenchCommand>),
    /// Show the frame plan: the passes a scene needs with why, what is skipped with why, and
    /// the pipelines and resources they imply. Takes render's scene and effect flags.
    #[command(
        after_help = "Examples:\n  blinn plan\n  blinn plan builtin:mirror --json\n  blinn plan builtin:shadows --shadows off\n  blinn plan model.gltf --env sky.hdr\n\nJSON schema blinn-plan/1 (see README, Frame plan)."
    )]
    Plan(Box<PlanArgs>),
    /// Measure what accuracy costs in time: error against ground truth and GPU time per frame.
    #[command(
        after_help = "Examples:\n  blinn study filtering -o study\n  blinn study shading -o study --width 256 --height 256\n  blinn study shadows -o study\n  blinn study environment -o study\n  blinn study savings -o study --width 1280 --height 720\n  blinn study all -o study\n\nWrites STUDY-SCENE.md, .csv, .json, .svg and .png into the folder."
    )]
    Study(StudyArgs),
    /// Show the Vulkan devices, which one blinn picks, and whether validation is available.
    #[command(after_help = "Example:\n  blinn info\n  BLINN_DEVICE=llvmpipe blinn info")]
    Info(DeviceArgs),
}

#[derive(Args)]
struct DeviceArgs {
    /// Use the device whose name contains NAME (or with this index); default: a real GPU
    /// when present, else lavapipe. Also BLINN_DEVICE.
    #[arg(long, value_name = "NAME")]
    device: Option<String>,
    /// Enable Khronos validation with synchronization validation (also BLINN_VALIDATION=1).
    #[arg(long)]
    validation: bool,
}

#[derive(Args)]
struct RenderCommand {
    /// Output image: .png (8-bit sRGB) or .exr (linear float32 RGBA).
    #[arg(short, long, default_value = "out.png")]
    output: PathBuf,
    /// Bracket the frame in a RenderDoc capture (run under `renderdoccmd capture`, or with
    /// RenderDoc's layer enabled), titled with the scene, and print the .rdc path.
    #[arg(long)]
    renderdoc: bool,
    #[command(flatten)]
    args: RenderArgs,
}

#[derive(Args)]
struct CaptureCommand {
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

#[derive(Args)]
struct ViewCommand {
    /// How frames reach the screen: fifo (vsync), mailbox or immediate; fifo when the one
    /// asked for is missing.
    #[arg(long, default_value = "fifo", value_name = "MODE")]
    present_mode: String,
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

#[derive(Args)]
struct BenchCommand {
    /// Frames measured, after the warm-up (default 100; 10 per point of a sweep).
    #[arg(long, value_name = "N")]
    frames: Option<u32>,
    /// Instead of one scene, sweep one quantity and write a table and a plot into -o DIR:
    /// pixels (256^2 to 2048^2), triangles (1k to 4M), lights (1 to 64) or draws (1 to 10k).
    #[arg(long, value_name = "KIND")]
    sweep: Option<String>,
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

#[derive(Args)]
struct PlanArgs {
    /// Print the plan as JSON (schema blinn-plan/1) instead of text.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    render: RenderArgs,
}

#[derive(Args)]
struct RenderArgs {
    /// A .gltf or .glb file, or builtin:NAME (see --list-builtins); default builtin:default.
    scene: Option<String>,
    /// Which scene of a glTF file to render (default: its default scene).
    #[arg(long = "scene", value_name = "N")]
    scene_index: Option<usize>,
    /// Render from the file's camera N (default: its first camera, else one framing the scene).
    #[arg(long, value_name = "N")]
    camera: Option<usize>,
    /// How vertex normals are built where a glTF mesh has none.
    #[arg(long, value_enum, default_value_t = NormalsArg::Angle)]
    normals: NormalsArg,
    /// Texture filtering for every texture, replacing the file's samplers:
    /// nearest, bilinear, trilinear, aniso2, aniso4, aniso8 or aniso16.
    #[arg(long, value_name = "MODE")]
    filter: Option<String>,
    /// Samples per pixel: N jittered sub-pixel samples (stratified when N is a square),
    /// averaged in float32; `--spp 512 --filter bilinear` is the texture-filtering reference.
    #[arg(long, value_name = "N", default_value_t = 1)]
    spp: u32,
    /// How mip chains are built: auto (cpu on a CPU device such as lavapipe, where it is
    /// faster, else blit), blit (linear blits on the GPU; the CPU where a format cannot be
    /// blitted) or cpu (a box filter in linear light, for every texture).
    #[arg(long, value_enum, default_value_t = MipsArg::Auto)]
    mips: MipsArg,
    /// Shadow maps: off, hard (one comparison), bilinear (the four around, bilinearly
    /// weighted), pcf3 or pcf5 (the mean of 3x3 or 5x5 comparisons), or pcss (soft shadows sized by each light's extras.light_size).
    #[arg(long, value_name = "MODE", default_value = "pcf3")]
    shadows: String,
    /// Shadow map width and height in texels (a point light's six cube faces each get this).
    #[arg(long, value_name = "N", default_value_t = 2048)]
    shadow_res: u32,
    /// Shadow map depth format: d32 (D32_SFLOAT) or d16 (D16_UNORM).
    #[arg(long, value_name = "FORMAT", default_value = "d32")]
    shadow_depth: String,
    /// Shadow bias: constant and slope-scaled depth bias (vkCmdSetDepthBias factors) and the
    /// normal offset in shadow texels; 0,0,0 shows acne, large values peter-panning.
    #[arg(long, value_name = "C,S,N", default_value = "4,1.5,1.5")]
    shadow_bias: String,
    /// The environment: an equirectangular .hdr or .exr (2:1), or a folder of six faces
    /// (posx, negx, posy, negy, posz, negz); `none` drops the scene's own. Default: the
    /// scene's (scenes[i].extras.blinn.environment), else none.
    #[arg(long, value_name = "FILE|none")]
    env: Option<String>,
    /// How the environment is sampled: cube (the cube map) or spherical (the lat-long map).
    #[arg(long, value_name = "MAP", default_value = "cube")]
    env_map: String,
    /// The cube map's face size (default: the lat-long width / 4, or the faces' own size).
    #[arg(long, value_name = "N")]
    env_res: Option<u32>,
    /// Turn every effect on, whether the scene calls for it or not (every light casts, a black
    /// environment where there is none, the textured shader): what the derived plan saves.
    #[arg(long)]
    force_all: bool,
    /// Render as `blinn view` does, for a camera that may move: directional shadow maps fit
    /// the whole scene and every texture gets its mip chain (to compare with a screenshot).
    #[arg(long)]
    free_camera: bool,
    /// The light `--debug shadow-factor` shows (default: the first that casts shadows).
    #[arg(long, value_name = "N")]
    light: Option<usize>,
    /// Show one quantity instead of the shading.
    #[arg(long, value_enum, value_name = "VIEW")]
    debug: Option<DebugArg>,
    /// Image width (default 1280, or 720 times the camera's aspect ratio).
    #[arg(long)]
    width: Option<u32>,
    /// Image height (default 720).
    #[arg(long)]
    height: Option<u32>,
    /// Camera position, overriding the scene's camera.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    eye: Option<Vec3>,
    /// Point the camera looks at (with --eye).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    target: Option<Vec3>,
    /// Camera up vector.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    up: Option<Vec3>,
    /// Vertical field of view in degrees.
    #[arg(long, value_name = "DEG")]
    fov: Option<f32>,
    /// Shading frequency: one normal per face, lighting per vertex, or lighting per pixel.
    #[arg(long, value_enum, default_value_t = ShadingArg::Phong)]
    shading: ShadingArg,
    /// Ambient light Ia, overriding the scene's.
    #[arg(long, value_name = "R,G,B", value_parser = parse_vec3, allow_hyphen_values = true)]
    ambient: Option<Vec3>,
    /// Exposure in stops: output = radiance * 2^EV.
    #[arg(long, value_name = "EV", default_value_t = 0.0, allow_negative_numbers = true)]
    exposure: f32,
    /// Tone mapping for PNG output (EXR stays linear).
    #[arg(long, value_enum, default_value_t = TonemapArg::None)]
    tonemap: TonemapArg,
    /// Precision of the HDR colour target.
    #[arg(long, value_enum, default_value_t = HdrFormatArg::Rgba16f)]
    hdr_format: HdrFormatArg,
    /// Print where the time went: device setup, upload, pipelines, GPU time per pass, readback, encode.
    #[arg(long)]
    timings: bool,
    /// List the built-in scenes and exit.
    #[arg(long)]
    list_builtins: bool,
    #[command(flatten)]
    device: DeviceArgs,
}

#[derive(Clone, Copy, ValueEnum)]
enum ShadingArg {
    Flat,
    Gouraud,
    Phong,
}

#[derive(Args)]
struct StudyArgs {
    /// Which study: filtering (every --filter on builtin:checkerboard and a glTF scene),
    /// shading (flat/Gouraud/Phong against tessellation), shadows (shadow-map resolution x
    /// filter, and depth bias, on builtin:shadows), environment (cube face size against the
    /// lat-long map, on builtin:mirror's sky and assets/env/chinese_garden_1k.hdr), savings
    /// (every built-in scene's frame time with its own plan and with --force-all), or all.
    #[arg(value_enum)]
    which: StudyKind,
    /// Folder for the tables and plots (created if missing).
    #[arg(short, long, default_value = "study")]
    output: PathBuf,
    #[arg(long, default_value_t = 320)]
    width: u32,
    #[arg(long, default_value_t = 180)]
    height: u32,
    /// The glTF scene of the filtering study.
    #[arg(long, default_value = "assets/gltf-samples/DamagedHelmet/glTF/DamagedHelmet.gltf")]
    gltf: PathBuf,
    #[command(flatten)]
    device: DeviceArgs,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum StudyKind {
    Filtering,
    Shading,
    Shadows,
    Environment,
    Savings,
    All,
}

#[derive(Clone, Copy, ValueEnum)]
enum DebugArg {
    MipLevel,
    Uv,
    Normals,
    Barycentric,
    ShadowFactor,
    ShadowMap,
    Env,
}

#[derive(Clone, Copy, ValueEnum)]
enum MipsArg {
    Auto,
    Blit,
    Cpu,
}

#[derive(Clone, Copy, ValueEnum)]
enum NormalsArg {
    Plain,
    Area,
    Angle,
}

#[derive(Clone, Copy, ValueEnum)]
enum TonemapArg {
    None,
    Reinhard,
    Aces,
}

#[derive(Clone, Copy, ValueEnum)]
enum HdrFormatArg {
    Rgba16f,
    Rgba32f,
}

fn parse_vec3(s: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y, z] = parts.as_slice() else {
        return Err(format!("expected three comma-separated numbers like 1,2.5,-3, got '{s}'"));
    };
    let num = |t: &str| t.parse::<f32>().ok().filter(|v| v.is_finite()).ok_or(format!("'{t}' is not a finite number"));
    Ok(Vec3::new(num(x)?, num(y)?, num(z)?))
}

fn main() -> ExitCode {
    // The viewer's key map comes from one table, so `view --help` shows it as it is.
    let view_help = format!(
        "Examples:\n  blinn view\n  blinn view assets/gltf-samples/DamagedHelmet/glTF/DamagedHelmet.gltf --env assets/env/chinese_garden_1k.hdr\n  blinn view builtin:shadows --present-mode mailbox\n  xvfb-run -a blinn view builtin:mirror --frames 10 --screenshot last.png\n\nKeys:\n{}",
        blinn::viewer::controls::key_map()
    );
    let matches = Cli::command().mut_subcommand("view", |c| c.after_help(view_help)).get_matches();
    let cli = match Cli::from_arg_matches(&matches) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    let result = match cli.command {
        Command::Render(cmd) => render(*cmd),
        Command::Capture(cmd) => capture(*cmd),
        Command::View(cmd) => view(*cmd),
        Command::Bench(cmd) => bench(*cmd),
        Command::Plan(args) => plan(*args),
        Command::Info(args) => info(args),
        Command::Study(args) => study(args),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            eprintln!("blinn: {err:#}");
            let code = err.downcast_ref::<blinn::Error>().map(blinn::Error::exit_code).unwrap_or(1);
            ExitCode::from(code as u8)
        }
    }
}

fn context_options(args: &DeviceArgs) -> ContextOptions {
    let mut options = ContextOptions::from_env();
    options.validation |= args.validation;
    if args.device.is_some() {
        options.device = args.device.clone();
    }
    options
}

/// A loaded scene, with what the user should be told and how long loading took.
struct LoadedScene {
    scene: Scene,
    warnings: Vec<String>,
    load_timings: Option<LoadTimings>,
}

fn load_scene(name: &str, args: &RenderArgs) -> blinn::Result<LoadedScene> {
    if let Some(builtin_name) = name.strip_prefix("builtin:") {
        if args.scene_index.is_some() {
            return Err(blinn::Error::Usage("--scene selects a scene of a glTF file, not of a built-in".into()));
        }
        let scene = builtin::load(builtin_name)?;
        return Ok(LoadedScene { scene, warnings: Vec::new(), load_timings: None });
    }
    let path = Path::new(name);
    if !path.exists() {
        return Err(blinn::Error::bad_input(path, "no such file"));
    }
    let options = LoadOptions {
        scene: args.scene_index,
        normals: match args.normals {
            NormalsArg::Plain => NormalWeighting::Plain,
            NormalsArg::Area => NormalWeighting::Area,
            NormalsArg::Angle => NormalWeighting::Angle,
        },
    };
    let loaded = gltf::load(path, &options)?;
    Ok(LoadedScene { scene: loaded.scene, warnings: loaded.warnings, load_timings: Some(loaded.timings) })
}

/// `--env`: replaces (or with `none` drops) the scene's environment; returns any warning.
fn apply_env_arg(args: &RenderArgs, scene: &mut Scene) -> blinn::Result<Option<String>> {
    match args.env.as_deref() {
        None => Ok(None),
        Some("none") => {
            scene.environment = None;
            Ok(None)
        }
        Some(file) => {
            let (env, warning) = blinn::scene::environment::load(Path::new(file))?;
            scene.environment = Some(env);
            Ok(warning)
        }
    }
}

fn settings_from(args: &RenderArgs, scene: &mut Scene) -> blinn::Result<Settings> {
    if let Some(n) = args.camera {
        let Some(camera) = scene.cameras.get(n) else {
            return Err(blinn::Error::Usage(format!(
                "--camera {n}: the scene has {} camera(s){}",
                scene.cameras.len(),
                if scene.cameras.is_empty() { "" } else { ", numbered from 0" }
            )));
        };
        scene.camera = Some(*camera);
    }
    // A camera's aspect ratio sets the default width; the render size always sets the aspect.
    let aspect = scene.camera.and_then(|c| c.aspect_ratio).filter(|a| a.is_finite() && *a > 0.0);
    let height = args.height.unwrap_or(720);
    let width = args.width.unwrap_or_else(|| match (aspect, args.height) {
        (Some(a), _) => ((height as f32 * a).round() as u32).clamp(1, blinn::settings::MAX_DIMENSION),
        (None, _) => 1280,
    });
    let mut settings = Settings {
        width,
        height,
        filter: args.filter.as_deref().map(FilterOverride::parse).transpose()?,
        spp: args.spp,
        shadows: ShadowFilter::parse(&args.shadows)?,
        shadow_res: args.shadow_res,
        shadow_depth: ShadowDepth::parse(&args.shadow_depth)?,
        shadow_bias: ShadowBias::parse(&args.shadow_bias)?,
        env_map: match args.env_map.as_str() {
            "cube" => EnvMap::Cube,
            "spherical" => EnvMap::Spherical,
            other => return Err(blinn::Error::Usage(format!("--env-map must be cube or spherical, got '{other}'"))),
        },
        env_res: args.env_res,
        debug_light: args.light,
        free_camera: args.free_camera,
        mips: match args.mips {
            MipsArg::Auto => MipGeneration::Auto,
            MipsArg::Blit => MipGeneration::Blit,
            MipsArg::Cpu => MipGeneration::Cpu,
        },
        debug: match args.debug {
            None => DebugView::None,
            Some(DebugArg::MipLevel) => DebugView::MipLevel,
            Some(DebugArg::Uv) => DebugView::Uv,
            Some(DebugArg::Normals) => DebugView::Normals,
            Some(DebugArg::Barycentric) => DebugView::Barycentric,
            Some(DebugArg::ShadowFactor) => DebugView::ShadowFactor,
            Some(DebugArg::ShadowMap) => DebugView::ShadowMap,
            Some(DebugArg::Env) => DebugView::Env,
        },
        shading: match args.shading {
            ShadingArg::Flat => Shading::Flat,
            ShadingArg::Gouraud => Shading::Gouraud,
            ShadingArg::Phong => Shading::Phong,
        },
        ambient: args.ambient,
        exposure: args.exposure,
        tonemap: match args.tonemap {
            TonemapArg::None => Tonemap::None,
            TonemapArg::Reinhard => Tonemap::Reinhard,
            TonemapArg::Aces => Tonemap::Aces,
        },
        target_format: match args.hdr_format {
            HdrFormatArg::Rgba16f => TargetFormat::Rgba16F,
            HdrFormatArg::Rgba32f => TargetFormat::Rgba32F,
        },
        ..Settings::default()
    };
    if args.eye.is_some() || args.target.is_some() || args.up.is_some() || args.fov.is_some() {
        let base = scene.camera_or_default();
        settings.camera = Some(Camera {
            eye: args.eye.unwrap_or(base.eye),
            target: args.target.unwrap_or(base.target),
            up: args.up.unwrap_or(base.up),
            yfov_degrees: args.fov.unwrap_or(base.yfov_degrees),
            ..base
        });
    }
    settings.validate()?;
    Ok(settings)
}

fn plan(args: PlanArgs) -> anyhow::Result<ExitCode> {
    let Prepared { scene, settings, .. } = prepare(&args.render, true)?;
    let plan = blinn::plan::FramePlan::build(&scene, &settings);
    if args.json {
        say!("{}", serde_json::to_string_pretty(&blinn::plan_report::to_json(&plan, &scene, &settings))?);
    } else {
        say!("{}", blinn::plan_report::to_text(&plan, &scene, &settings).trim_end());
    }
    Ok(ExitCode::SUCCESS)
}

/// RenderDoc, when `--renderdoc` asked for it: attached, or a usage error saying how to
/// attach it. Call after the context exists (RenderDoc's layer loads with the instance).
fn renderdoc_if(wanted: bool) -> anyhow::Result<Option<RenderDoc>> {
    if !wanted {
        return Ok(None);
    }
    let rd = RenderDoc::attached().ok_or_else(|| blinn::Error::Usage(renderdoc::HOW_TO_ATTACH.into()))?;
    // Validation messages stay visible to blinn (and so fail a validated run) while capturing.
    rd.unmute_debug_output();
    Ok(Some(rd))
}

fn end_renderdoc_capture(rd: Option<&RenderDoc>) {
    if let Some(rd) = rd {
        match rd.end_frame() {
            Some(path) => say!("renderdoc: wrote {path}"),
            None => eprintln!("blinn: warning: RenderDoc did not write a capture"),
        }
    }
}

fn parse_resize(s: &str) -> Result<(u64, u32, u32), blinn::Error> {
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

/// A command's scene and settings from render's flags: loaded, with --env applied and, if
/// `force_all`, --force-all's effects added; the warnings printed.
struct Prepared {
    scene_name: String,
    scene: Scene,
    settings: Settings,
    load_timings: Option<LoadTimings>,
}

fn prepare(args: &RenderArgs, force_all: bool) -> anyhow::Result<Prepared> {
    let scene_name = args.scene.clone().unwrap_or_else(|| "builtin:default".into());
    let LoadedScene { mut scene, mut warnings, load_timings } = load_scene(&scene_name, args)?;
    warnings.extend(apply_env_arg(args, &mut scene)?);
    let mut settings = settings_from(args, &mut scene)?;
    if force_all && args.force_all {
        (scene, settings) = blinn::plan::force_all(&scene, &settings);
    }
    for warning in &warnings {
        eprintln!("blinn: warning: {scene_name}: {warning}");
    }
    Ok(Prepared { scene_name, scene, settings, load_timings })
}

fn bench(cmd: BenchCommand) -> anyhow::Result<ExitCode> {
    let BenchCommand { frames, sweep, output: out_dir, warmup, json, redraw_shadows, args } = cmd;
    let sweep = sweep.as_deref().map(blinn::bench_sweep::Sweep::parse).transpose()?;
    let frames = frames.unwrap_or(if sweep.is_some() { 10 } else { 100 });
    if frames == 0 {
        return Err(blinn::Error::Usage("--frames must be at least 1".into()).into());
    }
    if let Some(sweep) = sweep {
        blinn::study::report::ensure_folder(&out_dir)?;
        let ctx = Context::new(&context_options(&args.device))?;
        let options = blinn::bench::BenchOptions { frames, warmup, redraw_shadows };
        let mut progress = |step: &str| eprintln!("bench: {step}");
        let table = blinn::bench_sweep::table(&ctx, sweep, options, &mut progress)?;
        let machine = blinn::study::machine_description(ctx.info());
        let stem = format!("bench-{}", sweep.name());
        for path in
            blinn::study::report::write_all(&out_dir, &stem, &table, &blinn::bench_sweep::plot(sweep), &machine)?
        {
            say!("wrote {}", path.display());
        }
        return Ok(validation_verdict(ctx, ()));
    }
    let Prepared { scene, settings, .. } = prepare(&args, true)?;
    let ctx = Context::new(&context_options(&args.device))?;
    let options = blinn::bench::BenchOptions { frames, warmup, redraw_shadows };
    let mut progress = |done: u32| {
        if done % 25 == 0 || done == frames {
            eprintln!("bench: {done}/{frames} frames");
        }
    };
    let report = blinn::bench::run(&ctx, &scene, &settings, options, &mut progress)?;
    if json {
        say!("{}", serde_json::to_string_pretty(&report.to_json())?);
    } else {
        say!("{}", report.to_text().trim_end());
    }
    Ok(validation_verdict(ctx, ()))
}

fn view(cmd: ViewCommand) -> anyhow::Result<ExitCode> {
    let ViewCommand { present_mode, frames, screenshot, resize_at, press, args } = cmd;
    let presses = press
        .iter()
        .map(|p| {
            let bad = || blinn::Error::Usage(format!("--press {p}: expected FRAME:KEY, like 3:Digit5"));
            let (frame, key) = p.split_once(':').ok_or_else(bad)?;
            let action = blinn::viewer::controls::action_for(key).ok_or_else(bad)?;
            Ok((frame.parse::<u64>().map_err(|_| bad())?, action))
        })
        .collect::<Result<Vec<_>, blinn::Error>>()?;
    let present_mode = blinn::viewer::swapchain::PresentMode::parse(&present_mode)?;
    let resize_at = resize_at.as_deref().map(parse_resize).transpose()?;
    if let Some(path) = &screenshot {
        output::destination_folder(path)?;
        if OutputFormat::from_path(path)? != OutputFormat::Png {
            return Err(
                blinn::Error::Usage(format!("--screenshot {}: the screenshot is a .png", path.display())).into()
            );
        }
    }
    // The viewer applies --force-all itself, at every rebuild (a key toggles it).
    let Prepared { scene_name, scene, mut settings, .. } = prepare(&args, false)?;
    settings.force_all = args.force_all;
    let (ctx, event_loop) = blinn::viewer::context_and_loop(context_options(&args.device))?;
    say!("blinn view {scene_name} on {}; press h for the keys", ctx.info().name);
    let options = blinn::viewer::ViewOptions {
        present_mode,
        frames,
        screenshot: screenshot.clone(),
        resize_at,
        presses,
        title: format!("blinn view {scene_name}"),
    };
    let summary = blinn::viewer::run(&ctx, event_loop, scene, settings, options)?;
    if let (Some(path), Some(shot)) = (&screenshot, &summary.screenshot) {
        let image = image::RgbaImage::from_raw(shot.width, shot.height, shot.rgba8.clone())
            .ok_or_else(|| blinn::Error::Unsupported("the screenshot's size does not match its pixels".into()))?;
        let rgb = image::DynamicImage::ImageRgba8(image).into_rgb8();
        let mut bytes = Vec::new();
        rgb.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
            .map_err(|e| blinn::Error::Unsupported(format!("encoding the screenshot: {e}")))?;
        output::write_atomically(path, &bytes)?;
        say!("wrote {} ({}x{}, the last of {} frames)", path.display(), shot.width, shot.height, summary.frames);
    }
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
    Ok(validation_verdict(ctx, ()))
}

fn capture(cmd: CaptureCommand) -> anyhow::Result<ExitCode> {
    let CaptureCommand { output: dir, force, renderdoc, args } = cmd;
    blinn::capture::check_destination(&dir, force)?;
    let Prepared { scene_name, scene, settings, .. } = prepare(&args, true)?;
    let ctx = Context::new(&context_options(&args.device))?;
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

fn render(cmd: RenderCommand) -> anyhow::Result<ExitCode> {
    let RenderCommand { output: out_path, renderdoc, args } = cmd;
    if args.list_builtins {
        for (name, description) in builtin::BUILTINS {
            say!("builtin:{name:<10} {description}");
        }
        return Ok(ExitCode::SUCCESS);
    }
    let total = Instant::now();
    let format = OutputFormat::from_path(&out_path)?;
    output::destination_folder(&out_path)?;
    let Prepared { scene_name, scene, settings, load_timings } = prepare(&args, true)?;

    let start = Instant::now();
    let ctx = Context::new(&context_options(&args.device))?;
    let device_ms = ms(start);
    let rd = renderdoc_if(renderdoc)?;
    let mut renderer = Renderer::new(&ctx, &scene, &settings)?;
    for warning in renderer.warnings() {
        eprintln!("blinn: warning: {scene_name}: {warning}");
    }
    let start = Instant::now();
    if let Some(rd) = &rd {
        rd.start_frame(&format!("blinn render {scene_name}"));
    }
    let rendered = renderer.render();
    end_renderdoc_capture(rd.as_ref());
    let mut frame = rendered?;
    let frame_ms = ms(start);
    let start = Instant::now();
    if settings.debug == DebugView::ShadowMap {
        (frame.rgba, frame.width, frame.height) = renderer.shadow_map_view(settings.debug_light)?;
    }
    if settings.debug == DebugView::Env {
        (frame.rgba, frame.width, frame.height) = renderer.environment_cross()?;
    }
    let bytes = output::encode(&frame.rgba, frame.width, frame.height, format, settings.exposure, settings.tonemap)?;
    output::write_atomically(&out_path, &bytes).with_context(|| "writing the image")?;
    let encode_ms = ms(start);

    say!(
        "wrote {} ({}x{}, {}, {} shading, {})",
        out_path.display(),
        frame.width,
        frame.height,
        scene.name,
        settings.shading.name(),
        ctx.info().name
    );
    if args.timings {
        say!("timings on {} ({}):", ctx.info().name, ctx.info().driver_info);
        let row = |name: &str, v: f64, note: String| say!("  {name:<22} {v:>9.2} ms  {note}");
        if let Some(t) = &load_timings {
            row("load: parse + buffers", t.parse_ms, String::new());
            row("load: geometry", t.geometry_ms, "(accessors, normals, tangents)".into());
            row("load: decode images", t.decode_ms, String::new());
        }
        row("device setup", device_ms, String::new());
        row(
            "scene upload",
            renderer.setup.upload_ms,
            format!("{:.1} MiB", renderer.setup.upload_bytes as f64 / 1048576.0),
        );
        let (with_mips, base) = renderer.texture_memory();
        if base > 0 {
            let mib = |b: u64| b as f64 / 1048576.0;
            say!(
                "  textures: {:.1} MiB with mip chains, {:.1} MiB for the base levels alone (ratio {:.3})",
                mib(with_mips),
                mib(base),
                with_mips as f64 / base as f64
            );
        }
        if let Some(ms) = renderer.setup.environment_ms {
            let gpu = renderer.setup.environment_gpu_ms.map_or(String::new(), |g| format!("(gpu {g:.2} ms, once)"));
            row("environment", ms, gpu);
        }
        let cache = match ctx.pipeline_cache_status() {
            blinn::gpu::pipeline_cache::CacheStatus::Disabled => "(pipeline cache off)".to_string(),
            blinn::gpu::pipeline_cache::CacheStatus::Missing => "(pipeline cache: cold, none yet)".to_string(),
            blinn::gpu::pipeline_cache::CacheStatus::Loaded { bytes } => {
                format!("(pipeline cache: warm, {bytes} bytes)")
            }
            blinn::gpu::pipeline_cache::CacheStatus::Rejected(why) => format!("(pipeline cache ignored: {why})"),
        };
        row("pipeline creation", renderer.setup.pipelines_ms, cache);
        for (pass, gpu) in &frame.pass_gpu_ms {
            row(&format!("gpu: {pass} pass"), *gpu, "(timestamps)".into());
        }
        if let Some(gpu) = frame.readback_gpu_ms {
            row("gpu: readback copy", gpu, "(timestamps)".into());
        }
        row("frame submit+wait", frame_ms - frame.host_readback_ms, "(record, submit, wait for the GPU)".into());
        row("readback to host", frame.host_readback_ms, "(mapped buffer to f32 pixels)".into());
        row(
            &format!("encode+write {}", if format == OutputFormat::Png { "png" } else { "exr" }),
            encode_ms,
            String::new(),
        );
        row("total", ms(total), String::new());
    }
    Ok(validation_verdict(ctx, renderer))
}

/// With validation on, any error or warning makes the run fail (exit code 1). The verdict is
/// taken after everything is destroyed, so leaks reported at vkDestroyDevice count too.
fn validation_verdict<T>(ctx: Context, owner_of_gpu_objects: T) -> ExitCode {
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

fn study(args: StudyArgs) -> anyhow::Result<ExitCode> {
    use blinn::study::{self, report};
    let settings = Settings { width: args.width, height: args.height, ..Settings::default() };
    settings.validate()?;
    let gltf_scene = if matches!(args.which, StudyKind::Filtering | StudyKind::All) {
        if !args.gltf.exists() {
            return Err(blinn::Error::bad_input(&args.gltf, "no such file (give another with --gltf)").into());
        }
        Some(gltf::load(&args.gltf, &LoadOptions::default())?.scene)
    } else {
        None
    };
    // After the inputs are checked, so that a bad --gltf creates no folder.
    report::ensure_folder(&args.output)?;
    let ctx = Context::new(&context_options(&args.device))?;
    let machine = study::machine_description(ctx.info());
    let mut written = Vec::new();
    if let Some(gltf_scene) = &gltf_scene {
        let stem = args.gltf.file_stem().map_or("gltf".into(), |s| s.to_string_lossy().to_lowercase());
        for (name, scene) in [("checkerboard", builtin::checkerboard_scene()), (stem.as_str(), gltf_scene.clone())] {
            let table = study::filtering::study_scene(&ctx, name, &scene, args.width, args.height)?;
            say!("{}", report::to_markdown(&table, &machine));
            let stem = format!("filtering-{name}");
            written.extend(report::write_all(&args.output, &stem, &table, &study::filtering::plot(name), &machine)?);
        }
    }
    if matches!(args.which, StudyKind::Shading | StudyKind::All) {
        let table = study::shading::study(&ctx, args.width, args.height)?;
        say!("{}", report::to_markdown(&table, &machine));
        written.extend(report::write_all(&args.output, "shading", &table, &study::shading::plot(), &machine)?);
    }
    if matches!(args.which, StudyKind::Environment | StudyKind::All) {
        let garden = Path::new("assets/env/chinese_garden_1k.hdr");
        let (env, _) = blinn::scene::environment::load(garden)?;
        let sources = [("sky".to_string(), builtin::mirror_environment()), ("garden".to_string(), env)];
        let table = study::environment::study(&ctx, &sources, args.width, args.height)?;
        say!("{}", report::to_markdown(&table, &machine));
        written.extend(report::write_all(&args.output, "environment", &table, &study::environment::plot(), &machine)?);
    }
    if matches!(args.which, StudyKind::Savings | StudyKind::All) {
        let table = study::savings::study(&ctx, args.width, args.height)?;
        say!("{}", report::to_markdown(&table, &machine));
        written.extend(report::write_all(&args.output, "savings", &table, &study::savings::plot(), &machine)?);
    }
    if matches!(args.which, StudyKind::Shadows | StudyKind::All) {
        let table = study::shadows::study(&ctx, args.width, args.height)?;
        say!("{}", report::to_markdown(&table, &machine));
        written.extend(report::write_all(&args.output, "shadows", &table, &study::shadows::plot(), &machine)?);
    }
    for path in &written {
        say!("wrote {}", path.display());
    }
    Ok(validation_verdict(ctx, ()))
}

fn ms(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}

fn info(args: DeviceArgs) -> anyhow::Result<ExitCode> {
    let options = context_options(&args);
    let instance = blinn::gpu::instance::Instance::new(false, &[])?;
    // SAFETY: plain queries on a loaded entry.
    let version = unsafe { instance.entry.try_enumerate_instance_version() }.ok().flatten().unwrap_or(0);
    let layers = unsafe { instance.entry.enumerate_instance_layer_properties() }.unwrap_or_default();
    let has_validation =
        layers.iter().any(|l| l.layer_name_as_c_str().is_ok_and(|n| n.to_bytes() == b"VK_LAYER_KHRONOS_validation"));
    say!(
        "Vulkan loader {}.{}.{}",
        ash::vk::api_version_major(version),
        ash::vk::api_version_minor(version),
        ash::vk::api_version_patch(version)
    );
    say!(
        "validation layer: {}",
        if has_validation {
            "VK_LAYER_KHRONOS_validation available"
        } else {
            "not installed (apt-get install vulkan-validationlayers)"
        }
    );
    let devices = blinn::gpu::context::list_devices(&instance)?;
    say!("devices:");
    for (i, d) in devices.iter().enumerate() {
        say!("  {i}: {}", d.describe());
    }
    drop(instance);
    let ctx = Context::new(&options)?;
    let info = ctx.info();
    say!("chosen: {} ({}; {} {})", info.name, info.kind.name(), info.driver_name, info.driver_info);
    say!("  timestamps: {} valid bits, {} ns per tick", info.timestamp_valid_bits, info.timestamp_period);
    Ok(validation_verdict(ctx, ()))
}
