//! `blinn plan`: the frame plan of a scene, as text or JSON. The plan is built with the
//! limits of the device a render would use, so it is the plan that runs; without a Vulkan
//! device it assumes one without limits, and says so.

use super::args::RenderArgs;
use super::prepare::{prepare, Prepared};
use blinn::gpu::Context;
use blinn::plan::{DeviceLimits, FramePlan};
use clap::Args;
use std::process::ExitCode;

#[derive(Args)]
pub struct PlanCommand {
    /// Print the plan as JSON (schema blinn-plan/1) instead of text.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    render: RenderArgs,
}

pub fn run(cmd: PlanCommand) -> anyhow::Result<ExitCode> {
    // The plan of a PNG render.
    let Prepared { scene, settings, .. } = prepare(&cmd.render, true)?.ending_as_8_bit();
    let limits = match Context::new(&cmd.render.device.context_options()) {
        Ok(ctx) => blinn::renderer::device_limits(&ctx),
        // A --device that names no device is the user's to fix.
        Err(e) if e.exit_code() == 2 => return Err(e.into()),
        Err(e) => {
            eprintln!("blinn: no Vulkan device ({e}); the plan assumes a device without limits");
            DeviceLimits::UNLIMITED
        }
    };
    let plan = FramePlan::build(&scene, &settings, &limits)?;
    if cmd.json {
        say!("{}", serde_json::to_string_pretty(&blinn::plan::report::to_json(&plan, &scene, &settings))?);
    } else {
        say!("{}", blinn::plan::report::to_text(&plan, &scene, &settings).trim_end());
    }
    Ok(ExitCode::SUCCESS)
}
