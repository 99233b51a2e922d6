//! The volume pass's settings: how rays march and composite. (The flags that override a
//! volume's look, its content, edit the scene: the command line's VolumeArgs.)

use crate::error::{Error, Result};
use crate::flags::{enum_parser, fraction, on_off, parsed};
use clap::Args;
use std::str::FromStr;

const VOLUMES: &str = "Volumes";

/// `--volume-step`: in voxels (the smallest voxel side along the box's axes) or world units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VolumeStep {
    Voxels(f32),
    World(f32),
}

impl FromStr for VolumeStep {
    type Err = Error;

    fn from_str(s: &str) -> Result<VolumeStep> {
        let (number, world) =
            s.strip_suffix("world").map_or((s.strip_suffix("vox").unwrap_or(s), false), |n| (n, true));
        match number.trim().parse::<f32>() {
            Ok(n) if n.is_finite() && n > 0.0 => Ok(if world { VolumeStep::World(n) } else { VolumeStep::Voxels(n) }),
            _ => Err(Error::Usage(format!("--volume-step {s}: expected a positive N (voxels) or Nworld"))),
        }
    }
}

crate::choice! {
    /// `--volume-compositing`: the order samples are composited in.
    pub enum VolumeCompositing for "--volume-compositing", default FrontToBack {
        /// From the eye, stopping at the cutoff.
        FrontToBack = "front-to-back",
        /// From the box's far side towards the eye (CUDA volumeRender's older kernel).
        BackToFront = "back-to-front",
    }

    /// `--volume-sampling`: how the volume is read between voxels.
    pub enum VolumeSampling for "--volume-sampling", default Trilinear {
        Trilinear = "trilinear",
        Nearest = "nearest",
    }

    /// `--volume-transfer-order`: where the transfer function applies.
    pub enum TransferOrder for "--volume-transfer-order", default After {
        /// To the interpolated value.
        After = "after",
        /// To each voxel, then interpolated.
        Before = "before",
    }
}

#[derive(Clone, Debug, PartialEq, Args)]
pub struct VolumeSettings {
    /// The step between samples: N voxels, or N world units with the suffix "world"
    /// (0.01world).
    #[arg(long = "volume-step", value_name = "N[world]", default_value = "0.5", value_parser = parsed::<VolumeStep>(), help_heading = VOLUMES)]
    pub step: VolumeStep,
    /// The most samples a ray takes.
    #[arg(long = "volume-max-steps", value_name = "N", default_value_t = 4096, value_parser = clap::value_parser!(u32).range(1..=1_000_000), help_heading = VOLUMES)]
    pub max_steps: u32,
    /// Front to back: stop once the accumulated alpha passes this (0 to 1).
    #[arg(long = "volume-cutoff", value_name = "A", default_value_t = 0.95, value_parser = fraction(), help_heading = VOLUMES)]
    pub cutoff: f32,
    /// Between voxels: trilinear, or the nearest voxel.
    #[arg(long = "volume-sampling", value_name = "MODE", value_parser = enum_parser::<VolumeSampling>(), default_value_t, help_heading = VOLUMES)]
    pub sampling: VolumeSampling,
    /// The order samples are composited in.
    #[arg(long = "volume-compositing", value_name = "ORDER", value_parser = enum_parser::<VolumeCompositing>(), default_value_t, help_heading = VOLUMES)]
    pub compositing: VolumeCompositing,
    /// Opacity correction for the step, to one voxel (alpha' = 1 - (1 - alpha)^(step / voxel)):
    /// on, or off to reproduce renderers without it.
    #[arg(long = "volume-correction", value_name = "on|off", default_value = "on", action = clap::ArgAction::Set, value_parser = on_off(), help_heading = VOLUMES)]
    pub correction: bool,
    /// Start each pixel's ray a hashed fraction of a step in (against banding).
    #[arg(long = "volume-jitter", value_name = "on|off", default_value = "off", action = clap::ArgAction::Set, value_parser = on_off(), help_heading = VOLUMES)]
    pub jitter: bool,
    /// Apply the transfer function after interpolating the voxels (default) or to each voxel
    /// before.
    #[arg(long = "volume-transfer-order", value_name = "ORDER", value_parser = enum_parser::<TransferOrder>(), default_value_t, help_heading = VOLUMES)]
    pub transfer_order: TransferOrder,
    /// Empty-space skipping: rays step over blocks of 8^3 voxels the transfer function makes
    /// fully transparent (the image is the same either way).
    #[arg(long = "volume-skipping", value_name = "on|off", default_value = "on", action = clap::ArgAction::Set, value_parser = on_off(), help_heading = VOLUMES)]
    pub skipping: bool,
}

impl Default for VolumeSettings {
    fn default() -> VolumeSettings {
        crate::flags::defaults()
    }
}

impl VolumeSettings {
    /// The reference step opacity is corrected to (one voxel), or None without correction.
    pub fn correction_step(&self) -> Option<VolumeStep> {
        self.correction.then_some(VolumeStep::Voxels(1.0))
    }
}
