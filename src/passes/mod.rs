//! One file per pass. A pass is made from what the plan decided for it (`build`, the one
//! place that maps a planned pass to its object) and records its commands (pass.rs says
//! what the executor asks of it); the executor
//! (renderer::record) derives its barriers from the uses the plan declared for it, and wraps
//! it in a debug label, a timestamp pair and, in a capture, a pipeline-statistics query.

pub mod environment;
pub mod forward;
pub mod mips;
pub mod overdraw;
pub mod pass;
pub mod shadow;
pub mod skybox;
pub mod solid_bake;
pub mod ssao;
pub mod variants;
pub mod volume;
pub mod volume_occupancy;

pub use pass::{DrawRecord, FrameResources, ImageAccess, Pass};

use crate::error::Result;
use crate::gpu::{Context, Image};
use crate::gpu_scene::environment::EnvironmentMaps;
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::GpuScene;
use crate::plan::resources::Resource;
use crate::plan::{FramePlan, MipTarget, PassKind, PlannedPass};
use crate::scene::volume_look::SceneVolume;
use crate::scene::Material;
use std::rc::Rc;

/// What passes are made from: the plan, the GPU copy of the scene, the frame's images, the
/// environment's samplers, and the scene's volumes and baked materials (each baked
/// material with its object-space box, corner and size).
pub struct PassInputs<'a> {
    pub ctx: &'a Context,
    pub plan: &'a FramePlan,
    pub scene: &'a GpuScene,
    pub images: &'a FrameImages,
    pub environment: &'a EnvironmentMaps,
    pub volumes: &'a [SceneVolume],
    pub baked: &'a [(&'a Material, (glam::Vec3, glam::Vec3))],
}

/// Makes what records each of `planned`, pipelines built; the shadow passes share theirs.
pub fn build(planned: &[PlannedPass], inputs: &PassInputs) -> Result<Vec<Box<dyn Pass>>> {
    let PassInputs { ctx, plan, scene, images, .. } = *inputs;
    let mut shadow_pipeline: Option<Rc<shadow::ShadowPipeline>> = None;
    let mut out: Vec<Box<dyn Pass>> = Vec::with_capacity(planned.len());
    for p in planned {
        let format = |r: Resource| images.one(r).map_or(ash::vk::Format::UNDEFINED, Image::format);
        let targets = |colour| (colour, format(Resource::DEPTH));
        out.push(match p.kind {
            PassKind::Forward => {
                let (colour, depth) = targets(format(Resource::HDR_COLOUR));
                Box::new(forward::ForwardPass::new(ctx, plan, scene, (forward::ForwardRole::Shade, colour, depth))?)
            }
            PassKind::AoPrepass => {
                let (normals, depth) = targets(format(Resource::AO_NORMALS));
                Box::new(forward::ForwardPass::new(
                    ctx,
                    plan,
                    scene,
                    (forward::ForwardRole::AoPrepass, normals, depth),
                )?)
            }
            PassKind::VolumeOccupancy => {
                Box::new(volume_occupancy::VolumeOccupancyPass::new(ctx, inputs.volumes, plan, scene, images)?)
            }
            PassKind::Volume => Box::new(volume::VolumePass::new(ctx, inputs.volumes, plan, scene, images)?),
            PassKind::Ssao | PassKind::SsaoBlur => {
                let ao = plan.ao.as_ref().ok_or_else(|| crate::Error::Unsupported("SSAO without its plan".into()))?;
                Box::new(ssao::SsaoPass::new(ctx, p.kind, ao, scene, images)?)
            }
            PassKind::Skybox => Box::new(skybox::SkyboxPass::new(
                ctx,
                (plan.bindings.skybox_env, plan.skybox_magnified),
                scene,
                format(Resource::HDR_COLOUR),
                plan.bindings.sky_after_geometry.then(|| format(Resource::DEPTH)),
            )?),
            PassKind::Shadow { light, map } => {
                let pipeline = match &shadow_pipeline {
                    Some(p) => Rc::clone(p),
                    None => shadow_pipeline.insert(shadow::ShadowPipeline::new(ctx, scene, plan)?).clone(),
                };
                Box::new(shadow::ShadowPass::new(pipeline, light, map, plan.casting_instances(light).to_vec()))
            }
            PassKind::Environment => Box::new(environment::EnvironmentPass::new(ctx, inputs.environment, images)?),
            PassKind::SolidBake => {
                Box::new(solid_bake::SolidBakePass::new(ctx, inputs.baked, images.of(Resource::SOLID_VOLUMES))?)
            }
            PassKind::Overdraw => Box::new(overdraw::OverdrawPass::new(ctx, scene, images)?),
            PassKind::OverdrawHeat => Box::new(overdraw::OverdrawHeatPass::new(ctx, images)?),
            PassKind::Mips(target) => {
                let blitted = if target == MipTarget::Textures { plan.textures.blitted() } else { Vec::new() };
                Box::new(mips::MipsPass::new(target, blitted))
            }
        });
    }
    Ok(out)
}
