//! `blinn render --timings`: where the time went, one row per step.

use blinn::gpu::pipeline_cache::CacheStatus;
use blinn::gpu::Context;
use blinn::output::OutputFormat;
use blinn::renderer::{Frame, Renderer};
use blinn::scene::gltf::LoadTimings;
use std::time::Instant;

/// What the command measured itself, in ms; the renderer and the frame hold the rest.
pub struct RenderTimings {
    /// Loading a glTF file (none for a built-in scene).
    pub load: Option<LoadTimings>,
    /// Reading the arguments and building the scene (the load above included), while the
    /// device is made on the other thread.
    pub prepare_ms: f64,
    pub device_ms: f64,
    /// Making the renderer: the uploads, pipelines and environment below, and the rest.
    pub renderer_ms: f64,
    /// Rendering the frame, readback included.
    pub frame_ms: f64,
    pub encode_ms: f64,
    pub total_ms: f64,
}

/// Milliseconds since `start`.
pub fn ms(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}

pub fn print(ctx: &Context, renderer: &Renderer, frame: &Frame, format: OutputFormat, t: &RenderTimings) {
    say!("timings on {} ({}):", ctx.info().name, ctx.info().driver_info);
    let row = |name: &str, v: f64, note: String| say!("  {name:<22} {v:>9.2} ms  {note}");
    if let Some(load) = &t.load {
        row("load: parse + buffers", load.parse_ms, String::new());
        row("load: geometry", load.geometry_ms, "(accessors, normals, tangents)".into());
        row("load: decode images", load.decode_ms, String::new());
    }
    row("scene (args, build)", t.prepare_ms, "(alongside the device setup)".into());
    row("device setup", t.device_ms, String::new());
    let setup = &renderer.setup;
    row("scene upload", setup.upload_ms, format!("{:.1} MiB", mib(setup.upload_bytes)));
    let (with_mips, base) = renderer.texture_memory();
    if base > 0 {
        say!(
            "  textures: {:.1} MiB with mip chains, {:.1} MiB for the base levels alone (ratio {:.3})",
            mib(with_mips),
            mib(base),
            with_mips as f64 / base as f64
        );
    }
    if let Some(ms) = setup.mips_cpu_ms {
        row("  of which mips on CPU", ms, "(box filter, inside the upload)".into());
    }
    if let Some(ms) = setup.environment_ms {
        let gpu = setup.environment_gpu_ms.map_or(String::new(), |g| format!("(gpu {g:.2} ms, once)"));
        row("environment", ms, gpu);
    }
    row("pipeline creation", setup.pipelines_ms, cache_note(ctx.pipeline_cache_status()));
    let listed = setup.upload_ms + setup.pipelines_ms + setup.environment_ms.unwrap_or(0.0);
    row("renderer: the rest", t.renderer_ms - listed, "(images, descriptors, once-passes)".into());
    for (pass, gpu) in &frame.pass_gpu_ms {
        row(&format!("gpu: {pass} pass"), *gpu, "(timestamps)".into());
    }
    if let Some(gpu) = frame.readback_gpu_ms {
        row("gpu: readback copy", gpu, "(timestamps)".into());
    }
    row("frame submit+wait", t.frame_ms - frame.host_readback_ms, "(record, submit, wait for the GPU)".into());
    row("readback to host", frame.host_readback_ms, "(mapped buffer to host memory, f32 where decoded)".into());
    let extension = if format == OutputFormat::Png { "png" } else { "exr" };
    row(&format!("encode+write {extension}"), t.encode_ms, String::new());
    row("total", t.total_ms, String::new());
}

fn mib(bytes: u64) -> f64 {
    bytes as f64 / 1048576.0
}

/// Whether the pipelines came from the cache.
fn cache_note(status: &CacheStatus) -> String {
    match status {
        CacheStatus::Disabled => "(pipeline cache off)".to_string(),
        CacheStatus::Missing => "(pipeline cache: cold, none yet)".to_string(),
        CacheStatus::Loaded { bytes } => format!("(pipeline cache: warm, {bytes} bytes)"),
        CacheStatus::Rejected(why) => format!("(pipeline cache ignored: {why})"),
    }
}
