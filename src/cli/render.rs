//! `blinn render`: one frame of a scene, offscreen, to a PNG or an EXR.

use super::args::RenderArgs;
use super::prepare::{prepare, Prepared};
use super::timings::{self, RenderTimings};
use super::{end_renderdoc_capture, renderdoc_if, validation_verdict};
use anyhow::Context as _;
use blinn::gpu::Context;
use blinn::output::{self, OutputFormat};
use blinn::renderer::{Frame, Renderer};
use blinn::scene::builtin;
use blinn::settings::{DebugView, Tonemap};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Args)]
pub struct RenderCommand {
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

pub fn run(cmd: RenderCommand) -> anyhow::Result<ExitCode> {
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
    // The scene is read and built on a second thread while this one makes the Vulkan device:
    // neither needs the other, and on two cores a one-frame render starts sooner. A bad scene
    // is reported before a missing device.
    let ((prepared, prepare_ms), (ctx, device_ms)) = std::thread::scope(|s| {
        let scene = s.spawn(|| {
            let start = Instant::now();
            (prepare(&args, true), timings::ms(start))
        });
        let start = Instant::now();
        let ctx = Context::new(&args.device.context_options());
        let device_ms = timings::ms(start);
        (scene.join().expect("the scene thread panicked"), (ctx, device_ms))
    });
    let prepared = prepared?;
    let ctx = ctx?;
    let prepared = if format == OutputFormat::Png { prepared.ending_as_8_bit() } else { prepared };
    let Prepared { scene_name, scene, settings, load_timings } = prepared;
    let rd = renderdoc_if(renderdoc)?;
    let start = Instant::now();
    let mut renderer = Renderer::new(&ctx, &scene, &settings)?;
    let renderer_ms = timings::ms(start);
    for warning in renderer.warnings() {
        eprintln!("blinn: warning: {scene_name}: {warning}");
    }
    // An 8-bit sRGB frame with nothing to change in it is written from its own bytes.
    let as_rendered = settings.debug != DebugView::ShadowMap
        && settings.debug != DebugView::Env
        && settings.exposure == 0.0
        && settings.tonemap == Tonemap::None;
    renderer.bytes_only_frames(format == OutputFormat::Png && as_rendered);
    let start = Instant::now();
    if let Some(rd) = &rd {
        rd.start_frame(&format!("blinn render {scene_name}"));
    }
    let rendered = renderer.render();
    end_renderdoc_capture(rd.as_ref());
    let mut frame = rendered?;
    let frame_ms = timings::ms(start);
    let start = Instant::now();
    // These two debug views replace the frame with an image of a resource.
    if settings.debug == DebugView::ShadowMap {
        (frame.rgba, frame.width, frame.height) = renderer.shadow_map_view(settings.debug_light)?;
    }
    if settings.debug == DebugView::Env {
        (frame.rgba, frame.width, frame.height) = renderer.environment_cross()?;
    }
    let device_name = ctx.info().name.clone();
    let say_wrote = |frame: &Frame| {
        say!(
            "wrote {} ({}x{}, {}, {} shading, {})",
            out_path.display(),
            frame.width,
            frame.height,
            scene.name,
            settings.shading,
            device_name
        );
    };
    let image = Image { path: &out_path, format, as_rendered, exposure: settings.exposure, tonemap: settings.tonemap };
    if !args.timings {
        // The image is encoded and written while the GPU objects and the device go: on two
        // cores the two overlap, and a one-frame render ends 8-10 ms sooner.
        let (written, verdict) = std::thread::scope(|s| {
            let writer = s.spawn(|| image.write(&mut frame));
            let verdict = validation_verdict(ctx, renderer);
            (writer.join().expect("the image writer panicked"), verdict)
        });
        written?;
        say_wrote(&frame);
        return Ok(verdict);
    }
    image.write(&mut frame)?;
    let encode_ms = timings::ms(start);
    say_wrote(&frame);
    let measured = RenderTimings {
        load: load_timings,
        prepare_ms,
        device_ms,
        renderer_ms,
        frame_ms,
        encode_ms,
        total_ms: timings::ms(total),
    };
    timings::print(&ctx, &renderer, &frame, format, &measured);
    Ok(validation_verdict(ctx, renderer))
}

/// Where and how the frame is written.
struct Image<'a> {
    path: &'a std::path::Path,
    format: OutputFormat,
    /// Nothing to change in the frame: an 8-bit sRGB one is written from its own bytes.
    as_rendered: bool,
    exposure: f32,
    tonemap: Tonemap,
}

impl Image<'_> {
    fn write(&self, frame: &mut Frame) -> anyhow::Result<()> {
        let bytes = match &frame.srgb8 {
            Some(srgb8) if self.format == OutputFormat::Png && self.as_rendered => {
                output::encode_png_rgba8(srgb8, frame.width, frame.height)?
            }
            _ => {
                frame.decode();
                output::encode(&frame.rgba, frame.width, frame.height, self.format, self.exposure, self.tonemap)?
            }
        };
        output::write_atomically(self.path, &bytes).with_context(|| "writing the image")
    }
}
