//! `blinn bench`: frames of one scene, measured. Per pass, the GPU time from timestamps
//! (min, median, max); per frame, the GPU time of the whole frame, the CPU time to record
//! it, and the wall time to record, submit and wait; the first frame's time with the
//! renderer's creation (uploads, the work done once, pipelines, and lavapipe's compile of
//! each shader variant at its first draw); and GPU memory by category from gpu-allocator,
//! against the sizes `blinn plan` gives the same resources.

use crate::error::Result;
use crate::gpu::pipeline_cache::CacheStatus;
use crate::gpu::Context;
use crate::plan::FramePlan;
use crate::renderer::{FrameTiming, Renderer, SetupTimings};
use crate::scene::Scene;
use crate::settings::Settings;
use serde_json::{json, Value};
use std::time::Instant;

/// When the process started and how long making the Vulkan instance and device took: what
/// the caller measured before the renderer existed.
#[derive(Clone, Copy, Debug)]
pub struct ProcessClock {
    pub started: Instant,
    pub instance_device_ms: f64,
}

/// Where a one-frame process's time goes before its first picture is on the host, in ms: the
/// steps of `blinn render`, encoding aside.
#[derive(Clone, Debug, PartialEq)]
pub struct Startup {
    /// Making the Vulkan instance and device (and loading the pipeline cache).
    pub instance_device_ms: f64,
    /// Making the renderer: uploads, pipelines, once-passes (SetupTimings splits it).
    pub renderer_ms: f64,
    /// "hit" (pipelines came from a cache file), "miss" (none, or an unusable one) or "off".
    pub pipeline_cache: &'static str,
    /// The first frame's record, submit and wait, its readback copy included.
    pub first_frame_ms: f64,
    /// The first frame's passes on the GPU (timestamps; includes the shadow maps' first draw).
    pub first_frame_gpu_ms: f64,
    /// The readback: the GPU copy into a host buffer and its conversion to f32 pixels.
    pub readback_ms: f64,
    /// From the process's start (main) to the first frame's pixels on the host.
    pub process_ms: f64,
}

#[derive(Clone, Copy, Debug)]
pub struct BenchOptions {
    pub frames: u32,
    pub warmup: u32,
    /// Render the shadow maps in every frame, as a renderer without blinn's reuse would
    /// (the like-for-like comparison with wgpu's shadow example).
    pub redraw_shadows: bool,
}

/// min, median and max of some milliseconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    pub min: f64,
    pub median: f64,
    pub max: f64,
}

impl Spread {
    pub fn of(values: &[f64]) -> Option<Spread> {
        if values.is_empty() {
            return None;
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let median = if v.len() % 2 == 1 { v[v.len() / 2] } else { 0.5 * (v[v.len() / 2 - 1] + v[v.len() / 2]) };
        Some(Spread { min: v[0], median, max: v[v.len() - 1] })
    }

    fn json(self) -> Value {
        json!({"min": self.min, "median": self.median, "max": self.max})
    }
}

/// GPU memory of one kind of resource.
#[derive(Clone, Debug, PartialEq)]
pub struct MemoryCategory {
    pub name: &'static str,
    /// What gpu-allocator handed out (with its alignment and padding).
    pub allocated: u64,
    /// What `blinn plan` says the resources themselves take.
    pub planned: u64,
}

pub struct BenchReport {
    pub scene: String,
    pub device: String,
    pub width: u32,
    pub height: u32,
    pub frames: u32,
    pub first_frame_ms: f64,
    pub startup: Startup,
    pub setup: SetupTimings,
    pub passes: Vec<(String, Spread)>,
    pub frame_gpu: Option<Spread>,
    pub record: Spread,
    pub wall: Spread,
    pub memory: Vec<MemoryCategory>,
}

/// The category of an allocation, by the name blinn gave it.
fn category(name: &str) -> &'static str {
    if name.starts_with("shadow atlas") {
        "shadow maps"
    } else if name.starts_with("environment") {
        "environment"
    } else if name.starts_with("scene ") || name == "frame constants" {
        "scene buffers"
    } else if name.starts_with("hdr colour") || name == "depth" || name == "ao" || name.starts_with("ao ") {
        // The SSAO pre-pass's normals and the AO images are per-frame targets too.
        "targets"
    } else {
        "textures"
    }
}

const CATEGORIES: [&str; 5] = ["targets", "shadow maps", "environment", "textures", "scene buffers"];

fn memory(ctx: &Context, plan: &FramePlan, scene: &Scene) -> Vec<MemoryCategory> {
    let report = ctx.memory_report();
    let planned = crate::plan::report::resources(plan, scene);
    CATEGORIES
        .iter()
        .map(|&name| MemoryCategory {
            name,
            allocated: report.allocations.iter().filter(|a| category(&a.name) == name).map(|a| a.size).sum(),
            planned: planned
                .iter()
                .filter(|r| {
                    let planned_name = if r.name == "readback" { "hdr colour readback" } else { r.name.as_str() };
                    let category =
                        if planned_name.starts_with("textures") { "textures" } else { category(planned_name) };
                    category == name
                })
                .map(|r| r.bytes)
                .sum(),
        })
        .collect()
}

/// Makes a renderer, renders `warmup` frames and then `frames` measured ones.
pub fn run(
    ctx: &Context,
    scene: &Scene,
    settings: &Settings,
    options: BenchOptions,
    clock: ProcessClock,
    progress: &mut dyn FnMut(u32),
) -> Result<BenchReport> {
    let ms = |since: Instant| since.elapsed().as_secs_f64() * 1e3;
    let start = Instant::now();
    let mut renderer = Renderer::new(ctx, scene, settings)?;
    let renderer_ms = ms(start);
    // The first frame as `blinn render` draws it: with its readback.
    let frame_start = Instant::now();
    let first = renderer.render()?;
    let first_frame_ms = ms(start);
    let startup = Startup {
        instance_device_ms: clock.instance_device_ms,
        renderer_ms,
        pipeline_cache: cache_outcome(ctx.pipeline_cache_status()),
        first_frame_ms: ms(frame_start) - first.host_readback_ms,
        first_frame_gpu_ms: first.pass_gpu_ms.iter().map(|(_, ms)| ms).sum(),
        readback_ms: first.readback_gpu_ms.unwrap_or(0.0) + first.host_readback_ms,
        process_ms: ms(clock.started),
    };
    drop(first);
    for _ in 0..options.warmup {
        if options.redraw_shadows {
            renderer.invalidate_shadows();
        }
        renderer.timed_frame()?;
    }
    let mut timings: Vec<FrameTiming> = Vec::new();
    for i in 0..options.frames {
        if options.redraw_shadows {
            renderer.invalidate_shadows();
        }
        timings.push(renderer.timed_frame()?);
        progress(i + 1);
    }
    let mut names: Vec<String> = Vec::new();
    for t in &timings {
        for (name, _) in &t.pass_gpu_ms {
            if !names.contains(name) {
                names.push(name.clone());
            }
        }
    }
    let passes = names
        .into_iter()
        .filter_map(|name| {
            let values: Vec<f64> = timings
                .iter()
                .flat_map(|t| t.pass_gpu_ms.iter().filter(|(n, _)| *n == name).map(|(_, ms)| *ms))
                .collect();
            Spread::of(&values).map(|s| (name, s))
        })
        .collect();
    let frame_gpu: Vec<f64> = timings.iter().filter_map(|t| t.frame_gpu_ms).collect();
    let record: Vec<f64> = timings.iter().map(|t| t.record_ms).collect();
    let wall: Vec<f64> = timings.iter().map(|t| t.wall_ms).collect();
    let empty = Spread { min: 0.0, median: 0.0, max: 0.0 };
    let plan = renderer.plan().clone();
    Ok(BenchReport {
        scene: scene.name.clone(),
        device: format!("{} ({})", ctx.info().name, ctx.info().driver_info),
        width: settings.width,
        height: settings.height,
        frames: options.frames,
        first_frame_ms,
        startup,
        setup: renderer.setup.clone(),
        passes,
        frame_gpu: Spread::of(&frame_gpu),
        record: Spread::of(&record).unwrap_or(empty),
        wall: Spread::of(&wall).unwrap_or(empty),
        memory: memory(ctx, &plan, scene),
    })
}

impl BenchReport {
    pub fn to_json(&self) -> Value {
        json!({
            "schema": "blinn-bench/1",
            "scene": self.scene,
            "device": self.device,
            "width": self.width,
            "height": self.height,
            "frames": self.frames,
            "first_frame_ms": self.first_frame_ms,
            "startup": {
                "instance_device_ms": self.startup.instance_device_ms,
                "renderer_ms": self.startup.renderer_ms,
                "pipeline_cache": self.startup.pipeline_cache,
                "first_frame_ms": self.startup.first_frame_ms,
                "first_frame_gpu_ms": self.startup.first_frame_gpu_ms,
                "readback_ms": self.startup.readback_ms,
                "process_ms": self.startup.process_ms,
            },
            "setup": {
                "upload_ms": self.setup.upload_ms,
                "pipelines_ms": self.setup.pipelines_ms,
                "environment_ms": self.setup.environment_ms,
                "environment_gpu_ms": self.setup.environment_gpu_ms,
                "textures_gpu_ms": self.setup.textures_gpu_ms,
                "mips_cpu_ms": self.setup.mips_cpu_ms,
            },
            "passes": self.passes.iter().map(|(n, s)| json!({"name": n, "gpu_ms": s.json()})).collect::<Vec<_>>(),
            "frame_gpu_ms": self.frame_gpu.map(Spread::json),
            "record_ms": self.record.json(),
            "wall_ms": self.wall.json(),
            "memory": self.memory.iter().map(|m| json!({"category": m.name, "allocated": m.allocated, "planned": m.planned})).collect::<Vec<_>>(),
        })
    }

    pub fn to_text(&self) -> String {
        let mut out =
            format!("{} at {}x{} on {}: {} frames\n", self.scene, self.width, self.height, self.device, self.frames);
        let st = &self.startup;
        out.push_str(&format!(
            "  start-up: {:.1} ms to the first picture on the host: instance+device {:.1}, renderer {:.1} (pipeline cache {}), first frame {:.1} (gpu {:.1}), readback {:.1}\n",
            st.process_ms,
            st.instance_device_ms,
            st.renderer_ms,
            st.pipeline_cache,
            st.first_frame_ms,
            st.first_frame_gpu_ms,
            st.readback_ms
        ));
        out.push_str(&format!("  first frame (renderer made, pipelines, first draw): {:.1} ms\n", self.first_frame_ms));
        out.push_str(&format!(
            "  setup: upload {:.1} ms{}{}, pipelines {:.1} ms{}\n",
            self.setup.upload_ms,
            self.setup.textures_gpu_ms.map_or(String::new(), |g| format!(" (textures and mip blits: {g:.2} ms GPU)")),
            self.setup.mips_cpu_ms.map_or(String::new(), |c| format!(" (mip chains on the CPU: {c:.2} ms)")),
            self.setup.pipelines_ms,
            self.setup.environment_ms.map_or(String::new(), |e| format!(", environment {e:.1} ms"))
        ));
        out.push_str("  per frame                  min     median        max\n");
        let row = |out: &mut String, name: &str, s: Spread| {
            out.push_str(&format!("  {name:<22} {:>8.3} {:>10.3} {:>10.3} ms\n", s.min, s.median, s.max));
        };
        if let Some(s) = self.frame_gpu {
            row(&mut out, "gpu: whole frame", s);
        }
        for (name, s) in &self.passes {
            row(&mut out, &format!("gpu: {name}"), *s);
        }
        row(&mut out, "cpu: record", self.record);
        row(&mut out, "wall: record+submit+wait", self.wall);
        out.push_str("  memory                 allocated    planned\n");
        for m in self.memory.iter().filter(|m| m.allocated > 0 || m.planned > 0) {
            out.push_str(&format!(
                "  {:<20} {:>9.2} MiB {:>7.2} MiB\n",
                m.name,
                m.allocated as f64 / 1048576.0,
                m.planned as f64 / 1048576.0
            ));
        }
        out
    }
}

/// The pipeline cache's part in start-up: "hit" when pipelines were made with a loaded cache
/// file (on lavapipe the file is only a header, and a hit saves nothing), "miss" without a
/// usable one, "off" when disabled.
fn cache_outcome(status: &CacheStatus) -> &'static str {
    match status {
        CacheStatus::Loaded { .. } => "hit",
        CacheStatus::Missing | CacheStatus::Rejected(_) => "miss",
        CacheStatus::Disabled => "off",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spreads_take_the_middle_and_the_ends() {
        assert_eq!(Spread::of(&[3.0, 1.0, 2.0]), Some(Spread { min: 1.0, median: 2.0, max: 3.0 }));
        assert_eq!(Spread::of(&[4.0, 1.0, 2.0, 3.0]).unwrap().median, 2.5);
        assert_eq!(Spread::of(&[]), None);
    }

    #[test]
    fn allocations_fall_into_their_categories() {
        assert_eq!(category("shadow atlas"), "shadow maps");
        assert_eq!(category("environment cube 'sky'"), "environment");
        assert_eq!(category("scene vertices"), "scene buffers");
        assert_eq!(category("hdr colour readback"), "targets");
        assert_eq!(
            (category("ao normals"), category("ao (unblurred)"), category("ao")),
            ("targets", "targets", "targets")
        );
        assert_eq!(category("Duck (sRGB)"), "textures");
    }
}
