//! Volume rendering: whether the volume pass runs, and what it does.

use super::features;
use super::resources::{Access, Resource, Use};
use super::{PassKind, PlannedPass, SkippedEffect};
use crate::scene::Scene;
use crate::settings::{Settings, VolumeCompositing, VolumeSampling, VolumeStep};

/// The volume pass, after the forward pass, or why a scene's volumes are not drawn; None
/// for a scene without volumes (nothing to say).
pub fn volume_pass(scene: &Scene, settings: &Settings) -> Option<std::result::Result<PlannedPass, SkippedEffect>> {
    if scene.volumes.is_empty() {
        return None;
    }
    if !features::shows_lighting(settings.debug) {
        let reason = format!("--debug {} shows no volumes", settings.debug.name());
        return Some(Err(SkippedEffect { effect: "volume rendering", reason }));
    }
    let names: Vec<String> = scene
        .volumes
        .iter()
        .map(|v| format!("{} ({}x{}x{})", v.name, v.data.width, v.data.height, v.data.depth))
        .collect();
    let v = &settings.volume;
    let lit = scene.volumes.iter().filter(|volume| volume.look.shading.is_some()).count();
    let lighting = match (lit, scene.lights.len()) {
        (0, _) => String::new(),
        (_, lights) => format!(
            ", {} lit (Blinn-Phong, the value's gradient as the normal) by {lights} light(s) and the ambient, unshadowed",
            if lit == scene.volumes.len() { "samples".to_string() } else { format!("{lit} volume(s)' samples") }
        ),
    };
    Some(Ok(PlannedPass {
        kind: PassKind::Volume,
        reason: format!(
            "ray-marches {} after the opaque geometry, stopping at its depth: {}, {}, step {}, at most {} steps{}{}{lighting}",
            names.join(", "),
            match v.compositing {
                VolumeCompositing::FrontToBack => format!("front to back to alpha {}", v.cutoff),
                VolumeCompositing::BackToFront => "back to front".into(),
            },
            match v.sampling {
                VolumeSampling::Trilinear => "trilinear",
                VolumeSampling::Nearest => "nearest",
            },
            match v.step {
                VolumeStep::Voxels(n) => format!("{n} voxel(s)"),
                VolumeStep::World(w) => format!("{w} world units"),
            },
            v.max_steps,
            if v.correction { ", opacity corrected" } else { "" },
            if v.skipping { ", skipping empty blocks" } else { "" },
        ),
        uses: vec![
            Use::new(Resource::SceneBuffers, Access::BufferRead),
            Use::new(Resource::Depth, Access::SampledCompute),
            Use::new(Resource::Volumes, Access::SampledCompute),
            Use::new(Resource::HdrColour, Access::StorageReadWrite),
        ]
        .into_iter()
        .chain(v.skipping.then(|| Use::new(Resource::VolumeOccupancy, Access::SampledCompute)))
        .collect(),
        side_effect: false,
    }))
}
