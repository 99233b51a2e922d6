//! Volume rendering: whether the volume pass runs, how it marches, and the volumes' images
//! with their occupancy grids.

use super::features;
use super::resources::{Access, Format, ImageSpec, Resource, ResourceTable, Shape, Use};
use super::{PassKind, PlannedPass, PlannedPipeline, SkippedEffect};
use crate::scene::volume::VolumeFormat;
use crate::scene::volume_look::SceneVolume;
use crate::scene::Scene;
use crate::settings::{Settings, TargetFormat, TransferOrder, VolumeCompositing, VolumeSampling, VolumeStep};

impl Resource {
    /// The scene's volumes, one 3D image each.
    pub const VOLUMES: Resource = Resource::named("volumes");
    /// Empty-space skipping's grid per volume: 1 per block of 8^3 voxels that shows something.
    pub const VOLUME_OCCUPANCY: Resource = Resource::named("volume occupancy");
}

/// The volume pass, after the forward pass, or why a scene's volumes are not drawn; None
/// for a scene without volumes (nothing to say).
fn volume_pass(scene: &Scene, settings: &Settings, colour: TargetFormat) -> Option<Result<PlannedPass, SkippedEffect>> {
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
    let reason = format!(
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
    );
    let uses = vec![
        Use::new(Resource::SCENE_BUFFERS, Access::BufferRead),
        Use::new(Resource::DEPTH, Access::SampledCompute),
        Use::new(Resource::VOLUMES, Access::SampledCompute),
        Use::new(Resource::HDR_COLOUR, Access::StorageReadWrite),
    ]
    .into_iter()
    .chain(v.skipping.then(|| Use::new(Resource::VOLUME_OCCUPANCY, Access::SampledCompute)))
    .collect();
    // One pipeline per lighting the volumes use, with the light array's size.
    let pipelines = [false, true]
        .into_iter()
        .filter(|&shaded| scene.volumes.iter().any(|v| v.look.shading.is_some() == shaded))
        .map(|shaded| {
            let mut specialization = vec![("target", colour.to_string())];
            if shaded {
                specialization.push(("lights", scene.lights.len().to_string()));
            }
            PlannedPipeline::new(if shaded { "volume (lit)" } else { "volume" }, specialization)
        })
        .collect();
    Some(Ok(PlannedPass::new(PassKind::Volume, reason, uses).unread("nothing shows the volumes").pipelines(pipelines)))
}

/// Voxels a block side of the occupancy grid (shaders/include/volume.glsl's VOLUME_BLOCK).
pub const BLOCK: u32 = 8;

/// The occupancy grid's size in blocks for a volume of `dims` voxels.
pub fn grid_size(dims: [u32; 3]) -> [u32; 3] {
    dims.map(|d| d.div_ceil(BLOCK))
}

/// What the volume pass marches with, decided.
#[derive(Clone, Debug, PartialEq)]
pub struct VolumePlan {
    /// Per scene volume: the step between samples, and the step opacity is corrected to
    /// (None: no correction), in world units.
    pub steps: Vec<(f64, Option<f64>)>,
    /// Per scene volume: whether its samples are lit (its look, with the flags' overrides).
    pub lit: Vec<bool>,
    pub max_steps: u32,
    /// Front to back: the alpha at which a ray stops.
    pub cutoff: f32,
    pub back_to_front: bool,
    /// The transfer function applies to each voxel, before interpolation.
    pub transfer_before: bool,
    pub jitter: bool,
    /// Empty-space skipping over the occupancy grid.
    pub skipping: bool,
    /// Nearest-voxel sampling instead of trilinear.
    pub nearest: bool,
}

/// The march's step in world units: `--volume-step` in world units as it is, in voxels
/// times the smallest voxel side along the box's axes.
pub fn world_step(volume: &SceneVolume, step: VolumeStep) -> f64 {
    match step {
        VolumeStep::World(s) => f64::from(s),
        VolumeStep::Voxels(n) => {
            let m = volume.box_matrix;
            let dims = [volume.data.width, volume.data.height, volume.data.depth];
            let voxel = (0..3).map(|k| m.col(k).truncate().length() / f64::from(dims[k])).fold(f64::INFINITY, f64::min);
            f64::from(n) * voxel
        }
    }
}

/// The volume pass and, with skipping, the occupancy pass before it.
pub struct VolumePasses {
    pub march: PlannedPass,
    pub occupancy: Option<PlannedPass>,
}

/// The volume passes of a scene with volumes, their plan and their images; or why its
/// volumes are not drawn; None for a scene without volumes (nothing to say).
pub fn plan(
    scene: &Scene,
    settings: &Settings,
    colour: TargetFormat,
    images: &mut ResourceTable,
) -> Option<Result<(VolumePlan, VolumePasses), SkippedEffect>> {
    let march = match volume_pass(scene, settings, colour)? {
        Ok(pass) => pass,
        Err(why) => return Some(Err(why)),
    };
    let v = &settings.volume;
    let plan = VolumePlan {
        steps: scene
            .volumes
            .iter()
            .map(|volume| (world_step(volume, v.step), v.correction_step().map(|r| world_step(volume, r))))
            .collect(),
        lit: scene.volumes.iter().map(|volume| volume.look.shading.is_some()).collect(),
        max_steps: v.max_steps,
        cutoff: v.cutoff,
        back_to_front: v.compositing == VolumeCompositing::BackToFront,
        transfer_before: v.transfer_order == TransferOrder::Before,
        jitter: v.jitter,
        skipping: v.skipping,
        nearest: v.sampling == VolumeSampling::Nearest,
    };
    let volumes = scene.volumes.iter().map(|volume| {
        let d = &volume.data;
        let format = match d.format {
            VolumeFormat::R8 => Format::R8Unorm,
            VolumeFormat::R16F => Format::R16F,
            VolumeFormat::R32F => Format::R32F,
            VolumeFormat::Rgba8 => Format::Rgba8Unorm,
        };
        ImageSpec::new(d.name.clone(), format, (d.width, d.height), Shape::Volume { depth: d.depth }).uploaded()
    });
    images.declare(Resource::VOLUMES, volumes.collect());
    let grids = scene.volumes.iter().map(|volume| {
        let [w, h, d] = grid_size([volume.data.width, volume.data.height, volume.data.depth]);
        let name = format!("{} occupancy ({w}x{h}x{d} blocks)", volume.name);
        ImageSpec::new(name, Format::R32F, (w, h), Shape::Volume { depth: d })
    });
    images.declare(Resource::VOLUME_OCCUPANCY, grids.collect());
    let occupancy = v.skipping.then(|| {
        PlannedPass::new(
            PassKind::VolumeOccupancy,
            "empty-space skipping: per block of 8^3 voxels (and a one-voxel apron), whether the transfer function \
             shows any of its values; rays step over the empty ones, once",
            vec![
                Use::new(Resource::VOLUMES, Access::SampledCompute),
                Use::new(Resource::VOLUME_OCCUPANCY, Access::StorageWrite),
            ],
        )
        .unread("nothing shows the volumes")
        .pipelines(vec![PlannedPipeline::new("volume occupancy", vec![("block", "8^3 voxels".into())])])
    });
    Some(Ok((plan, VolumePasses { march, occupancy })))
}
