//! The volume pass's settings (`--volume-*`): how rays march and composite, and the
//! overrides of a volume's own look.

use crate::scene::volume_look::{VolumeLook, VolumeShading};
use glam::Vec4;

/// `--volume-step`: in voxels (the smallest voxel side along the box's axes) or world units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VolumeStep {
    Voxels(f32),
    World(f32),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum VolumeCompositing {
    /// From the eye, stopping at the cutoff.
    #[default]
    FrontToBack,
    /// From the box's far side towards the eye (CUDA volumeRender's older kernel).
    BackToFront,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum VolumeSampling {
    #[default]
    Trilinear,
    Nearest,
}

#[derive(Clone, Debug, PartialEq)]
pub struct VolumeSettings {
    pub step: VolumeStep,
    pub max_steps: u32,
    /// Front to back: stop once the accumulated alpha passes this.
    pub cutoff: f32,
    pub sampling: VolumeSampling,
    pub compositing: VolumeCompositing,
    /// Opacity correction to this reference step (alpha' = 1 - (1 - alpha)^(step / ref));
    /// None: off.
    pub correction: Option<VolumeStep>,
    /// Start each pixel's ray a hashed fraction of a step in, against banding.
    pub jitter: bool,
    /// The transfer function of each voxel, then interpolated (instead of the interpolated
    /// value's).
    pub transfer_before_interpolation: bool,
    /// Step over blocks the transfer function makes fully transparent (the occupancy grid).
    pub skipping: bool,
    pub density: Option<f32>,
    pub brightness: Option<f32>,
    pub offset: Option<f32>,
    pub scale: Option<f32>,
    pub transfer: Option<Vec<(f32, Vec4)>>,
    /// `--volume-shading on|off`: light every volume's samples or none (None: as each
    /// volume says).
    pub shading: Option<bool>,
    pub specular: Option<f32>,
    pub shininess: Option<f32>,
}

impl Default for VolumeSettings {
    fn default() -> Self {
        VolumeSettings {
            step: VolumeStep::Voxels(0.5),
            max_steps: 4096,
            cutoff: 0.95,
            sampling: VolumeSampling::Trilinear,
            compositing: VolumeCompositing::FrontToBack,
            // Corrected to one voxel: a volume looks the same at every step.
            correction: Some(VolumeStep::Voxels(1.0)),
            jitter: false,
            transfer_before_interpolation: false,
            skipping: true,
            density: None,
            brightness: None,
            offset: None,
            scale: None,
            transfer: None,
            shading: None,
            specular: None,
            shininess: None,
        }
    }
}

impl VolumeSettings {
    /// A volume's look with the flags' overrides.
    pub fn look_of(&self, own: &VolumeLook) -> VolumeLook {
        VolumeLook {
            transfer: self.transfer.clone().unwrap_or_else(|| own.transfer.clone()),
            density: self.density.unwrap_or(own.density),
            brightness: self.brightness.unwrap_or(own.brightness),
            offset: self.offset.unwrap_or(own.offset),
            scale: self.scale.unwrap_or(own.scale),
            shading: self.shading_of(own.shading),
        }
    }

    fn shading_of(&self, own: Option<VolumeShading>) -> Option<VolumeShading> {
        let on = self.shading.unwrap_or(own.is_some());
        on.then(|| {
            let base = own.unwrap_or_default();
            VolumeShading {
                specular: self.specular.unwrap_or(base.specular),
                shininess: self.shininess.unwrap_or(base.shininess),
            }
        })
    }
}
