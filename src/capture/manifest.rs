//! `manifest.json`, schema `blinn-capture/1`:
//!
//! ```text
//! { schema, scene, blinn: version,
//!   device: {name, driver, driver_info, api, pipeline_statistics},
//!   settings: {width, height, shading, shadows, shadow_res, shadow_depth, env_map},
//!   plan: <blinn-plan/1, as `blinn plan --json`>,
//!   frame: image,
//!   once: [{name, kind, reason, gpu_ms, images: [image]}],
//!   passes: [{index, name, kind, reason, gpu_ms,
//!             statistics: {input_primitives, vertex_invocations, clipping_primitives,
//!                          fragment_invocations} | null,
//!             draws: [{mesh, material, pipeline, count, instances, indexed}],
//!             barriers: [{image, from, to}],
//!             images: [image]}],
//!   allocations: {total_bytes, items: [{name, bytes}]},
//!   warnings: [string] }
//! image = {name, role, width, height, format, level, png, exr}
//! ```
//!
//! Paths are relative to the capture folder; `gpu_ms` is from timestamps (null without
//! them), `barriers` are the transitions recorded before the pass in the ordinary frame,
//! `allocations` are gpu-allocator's live allocations while the frame was rendered.

use super::Capture;
use crate::plan::FramePlan;
use crate::renderer::Renderer;
use crate::scene::Scene;
use crate::settings::Settings;
use serde_json::{json, Value};

pub const SCHEMA: &str = "blinn-capture/1";

pub fn build(capture: &Capture, renderer: &Renderer, scene: &Scene, settings: &Settings, plan: &FramePlan) -> Value {
    let ctx = renderer.context();
    let info = ctx.info();
    let plan_json = crate::plan::report::to_json(plan, scene, settings);
    let report = ctx.memory_report();
    let passes: Vec<Value> = capture
        .passes
        .iter()
        .map(|p| {
            json!({
                "index": p.index,
                "name": p.log.label,
                "kind": p.log.kind.name(),
                "reason": p.reason,
                "gpu_ms": p.log.gpu_ms,
                "statistics": p.log.statistics.map(|s| json!({
                    "input_primitives": s.input_primitives,
                    "vertex_invocations": s.vertex_invocations,
                    "clipping_primitives": s.clipping_primitives,
                    "fragment_invocations": s.fragment_invocations,
                })),
                "draws": p.log.draws.iter().map(|d| json!({
                    "mesh": d.mesh,
                    "material": d.material,
                    "pipeline": d.pipeline,
                    "count": d.count,
                    "instances": d.instances,
                    "indexed": d.indexed,
                })).collect::<Vec<_>>(),
                "barriers": p.log.barriers.iter().map(|b| json!({
                    "image": b.image,
                    "from": format!("{:?}", b.from),
                    "to": format!("{:?}", b.to),
                })).collect::<Vec<_>>(),
                "images": p.images.iter().map(|i| i.to_json()).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "schema": SCHEMA,
        "scene": scene.name,
        "blinn": env!("CARGO_PKG_VERSION"),
        "device": {
            "name": info.name,
            "driver": info.driver_name,
            "driver_info": info.driver_info,
            "api": format!(
                "{}.{}.{}",
                ash::vk::api_version_major(info.api_version),
                ash::vk::api_version_minor(info.api_version),
                ash::vk::api_version_patch(info.api_version)
            ),
            "pipeline_statistics": info.pipeline_statistics,
        },
        "settings": plan_json["settings"].clone(),
        "plan": plan_json,
        "frame": capture.frame.to_json(),
        "once": capture.once.iter().map(|o| json!({
            "name": o.name,
            "kind": o.kind.name(),
            "reason": o.reason,
            "gpu_ms": o.gpu_ms,
            "images": o.images.iter().map(|i| i.to_json()).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "passes": passes,
        "allocations": {
            "total_bytes": report.total_allocated_bytes,
            "items": report.allocations.iter().map(|a| json!({"name": a.name, "bytes": a.size})).collect::<Vec<_>>(),
        },
        "warnings": capture.warnings,
    })
}
