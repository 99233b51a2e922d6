//! The volume occupancy pass (shaders/volume_occupancy.comp), once: per volume, a grid with
//! one texel per block of VOLUME_BLOCK^3 voxels, 1 where the transfer function shows some
//! value of the block (and its one-voxel apron), 0 where every sample there is transparent.
//! The volume pass steps over the 0 blocks.

use super::pass::{FrameResources, Pass};
use super::volume::params_buffer;
use crate::error::{Error, Result};
use crate::gpu::descriptors::{BufferBinding, DescriptorSet, SampledImagesBinding};
use crate::gpu::pipeline::{Pipeline, PipelineLayout, Specialization};
use crate::gpu::recording::Recorder;
use crate::gpu::shader::ShaderModule;
use crate::gpu::{Buffer, Context};
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::GpuScene;
use crate::plan::resources::Resource;
use crate::plan::volume::grid_size;
use crate::plan::{FramePlan, PassKind};
use crate::scene::volume_look::SceneVolume;
use crate::shader_interface::{BINDING_VOLUME_DATA, BINDING_VOLUME_OCCUPANCY, BINDING_VOLUME_PARAMS, SET_COMPUTE};
use crate::shaders;
use ash::vk;

struct Job {
    _params: Buffer,
    set: DescriptorSet,
    blocks: [u32; 3],
}

pub struct VolumeOccupancyPass {
    jobs: Vec<Job>,
    _sampler: crate::gpu::sampler::Sampler,
    layout: PipelineLayout,
    pipeline: Pipeline,
}

impl VolumeOccupancyPass {
    /// The grids of `volumes` (the frame's VOLUME_OCCUPANCY images) from their volumes (its
    /// VOLUMES) under the plan's march.
    pub fn new(
        ctx: &Context,
        volumes: &[SceneVolume],
        plan: &FramePlan,
        scene: &GpuScene,
        frame: &FrameImages,
    ) -> Result<VolumeOccupancyPass> {
        let Some(march) = &plan.volume else {
            return Err(Error::Unsupported("the occupancy pass needs the plan's march".into()));
        };
        let (images, grids) = (frame.of(Resource::VOLUMES), frame.of(Resource::VOLUME_OCCUPANCY));
        let sampler = super::volume::sampler(ctx, vk::Filter::NEAREST, "occupancy nearest")?;
        let compute = vk::ShaderStageFlags::COMPUTE;
        let mut jobs = Vec::new();
        for (index, ((volume, image), grid)) in volumes.iter().zip(images).zip(grids).enumerate() {
            let params = params_buffer(ctx, volume, (march, index), scene.origin)?;
            let set = DescriptorSet::new(
                ctx,
                &format!("volume occupancy: {}", volume.name),
                &[BufferBinding {
                    binding: BINDING_VOLUME_PARAMS,
                    kind: vk::DescriptorType::UNIFORM_BUFFER,
                    stages: compute,
                    buffer: &params,
                    range: vk::WHOLE_SIZE,
                }],
                &[
                    SampledImagesBinding {
                        binding: BINDING_VOLUME_DATA,
                        stages: compute,
                        images: vec![(image.view(), sampler.raw)],
                        storage: false,
                    },
                    SampledImagesBinding {
                        binding: BINDING_VOLUME_OCCUPANCY,
                        stages: compute,
                        images: vec![(grid.view(), vk::Sampler::null())],
                        storage: true,
                    },
                ],
            )?;
            let blocks = grid_size([volume.data.width, volume.data.height, volume.data.depth]);
            jobs.push(Job { _params: params, set, blocks });
        }
        let Some(first) = jobs.first() else {
            return Err(Error::Unsupported("the occupancy pass needs a volume".into()));
        };
        let layout = PipelineLayout::new(ctx, "volume occupancy layout", &[first.set.layout], 0)?;
        let module = ShaderModule::new("volume_occupancy.comp", shaders::VOLUME_OCCUPANCY_COMP)?;
        let pipeline = Pipeline::compute(ctx, "volume occupancy", &module, &layout, &Specialization::none())?;
        Ok(VolumeOccupancyPass { jobs, _sampler: sampler, layout, pipeline })
    }
}

impl Pass for VolumeOccupancyPass {
    fn kind(&self) -> PassKind {
        PassKind::VolumeOccupancy
    }

    fn record(&self, _step: u32, rec: &Recorder, _frame: &FrameResources) {
        // The volumes are sampled from their upload on, the grids written in GENERAL.
        for job in &self.jobs {
            let groups = job.blocks.map(|b| b.div_ceil(4));
            rec.compute((&self.pipeline, &self.layout), (SET_COMPUTE, &job.set, &[]), &[], groups);
        }
    }
}
