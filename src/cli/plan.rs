//! `blinn plan`: the frame plan of a scene, as text or JSON, without a device.

use super::args::RenderArgs;
use super::prepare::{prepare, Prepared};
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
    let Prepared { scene, settings, .. } = prepare(&cmd.render, true)?;
    let plan = blinn::plan::FramePlan::build(&scene, &settings);
    if cmd.json {
        say!("{}", serde_json::to_string_pretty(&blinn::plan_report::to_json(&plan, &scene, &settings))?);
    } else {
        say!("{}", blinn::plan_report::to_text(&plan, &scene, &settings).trim_end());
    }
    Ok(ExitCode::SUCCESS)
}
