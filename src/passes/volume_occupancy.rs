//! The volume occupancy pass (shaders/volume_occupancy.comp), once: per volume, a grid with
//! one texel per block of VOLUME_BLOCK^3 voxels, 1 where the transfer function shows some
//! value of the block (and its one-voxel apron), 0 where every sample there is transparent.
//! The volume pass steps over the 0 blocks.

use super::volume::params_buffer;
use super::{FrameResources, Pass};
use crate::error::{Error, Result};
use crate::gpu::descriptors::{BufferBinding, DescriptorSet, SampledImagesBinding};
use crate::gpu::image::{ImageDesc, ImageShape};
use crate::gpu::pipeline::{Pipeline, PipelineLayout, Specialization};
use crate::gpu::recording::Recorder;
use crate::gpu::shader::ShaderModule;
use crate::gpu::{Buffer, Context, Image};
use crate::gpu_scene::GpuScene;
use crate::plan::PassKind;
use crate::scene::volume_look::SceneVolume;
use crate::settings::VolumeSettings;
use crate::shader_interface::{BINDING_VOLUME_DATA, BINDING_VOLUME_OCCUPANCY, BINDING_VOLUME_PARAMS, SET_COMPUTE};
use crate::shaders;
use ash::vk;

/// Voxels a block side (shaders/include/volume.glsl's VOLUME_BLOCK).
pub const BLOCK: u32 = 8;

/// The grid's size in blocks for a volume of `dims` voxels.
pub fn grid_size(dims: [u32; 3]) -> [u32; 3] {
    dims.map(|d| d.div_ceil(BLOCK))
}

/// An empty grid for `volume`, R32F (a storage format every device has).
pub fn grid_image(ctx: &Context, volume: &SceneVolume) -> Result<Image> {
    let [w, h, d] = grid_size([volume.data.width, volume.data.height, volume.data.depth]);
    Image::new(
        ctx,
        &ImageDesc {
            name: &format!("{} occupancy ({w}x{h}x{d} blocks)", volume.name),
            format: vk::Format::R32_SFLOAT,
            width: w,
            height: h,
            usage: vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_SRC,
            mip_levels: 1,
            shape: ImageShape::Volume { depth: d },
        },
    )
}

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
    pub fn new(
        ctx: &Context,
        (volumes, images, grids): (&[SceneVolume], &[Image], &[Image]),
        settings: &VolumeSettings,
        scene: &GpuScene,
    ) -> Result<VolumeOccupancyPass> {
        let sampler = super::volume::sampler(ctx, vk::Filter::NEAREST, "occupancy nearest")?;
        let compute = vk::ShaderStageFlags::COMPUTE;
        let mut jobs = Vec::new();
        for ((volume, image), grid) in volumes.iter().zip(images).zip(grids) {
            let params = params_buffer(ctx, volume, settings, scene.origin)?;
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
