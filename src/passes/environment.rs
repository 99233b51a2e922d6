//! The environment pass: a lat-long map into level 0 of the cube map, one compute dispatch
//! over the six faces (shaders/env_convert.comp). Runs once; the mip pass then builds the
//! cube's chain.

use super::pass::{FrameResources, Pass};
use crate::error::Result;
use crate::gpu::descriptors::{DescriptorSet, SampledImagesBinding};
use crate::gpu::image::LevelView;
use crate::gpu::pipeline::{Pipeline, PipelineLayout, Specialization};
use crate::gpu::recording::Recorder;
use crate::gpu::shader::ShaderModule;
use crate::gpu::Context;
use crate::gpu_scene::environment::EnvironmentMaps;
use crate::gpu_scene::images::FrameImages;
use crate::plan::resources::Resource;
use crate::plan::PassKind;
use crate::shader_interface::{BINDING_CONVERT_CUBE, BINDING_CONVERT_LAT_LONG, SET_COMPUTE};
use crate::shaders;
use ash::vk;

pub struct EnvironmentPass {
    // Kept alive for the descriptor set that refers to it.
    _level0: LevelView,
    set: DescriptorSet,
    layout: PipelineLayout,
    pipeline: Pipeline,
    size: u32,
    lod: f32,
}

impl EnvironmentPass {
    /// The pass over `images`' lat-long map and cube, which the plan made for it.
    pub fn new(ctx: &Context, maps: &EnvironmentMaps, images: &FrameImages) -> Result<EnvironmentPass> {
        let (Some(lat_long), Some(cube)) = (images.one(Resource::ENV_LAT_LONG), images.one(Resource::ENV_CUBE)) else {
            return Err(crate::Error::Unsupported("the environment pass needs a lat-long map and a cube".into()));
        };
        let size = cube.extent().width;
        // The lat-long level whose texels (2 pi / width radians at the equator) are as large
        // as a cube texel at a face's centre ((pi / 2) / size).
        let lod = (f64::from(lat_long.extent().width) / (4.0 * f64::from(size))).log2().max(0.0) as f32;
        let level0 = cube.level_view(0)?;
        let set = DescriptorSet::new(
            ctx,
            "environment conversion",
            &[],
            &[
                SampledImagesBinding {
                    binding: BINDING_CONVERT_LAT_LONG,
                    stages: vk::ShaderStageFlags::COMPUTE,
                    images: vec![(lat_long.view(), maps.lat_long_sampler().raw)],
                    storage: false,
                },
                SampledImagesBinding {
                    binding: BINDING_CONVERT_CUBE,
                    stages: vk::ShaderStageFlags::COMPUTE,
                    images: vec![(level0.raw, vk::Sampler::null())],
                    storage: true,
                },
            ],
        )?;
        let layout = PipelineLayout::new(ctx, "environment conversion layout", &[set.layout], 16)?;
        let module = ShaderModule::new("env_convert.comp", shaders::ENV_CONVERT_COMP)?;
        let pipeline = Pipeline::compute(ctx, "environment conversion", &module, &layout, &Specialization::none())?;
        Ok(EnvironmentPass { _level0: level0, set, layout, pipeline, size, lod })
    }
}

impl Pass for EnvironmentPass {
    fn kind(&self) -> PassKind {
        PassKind::Environment
    }

    fn record(&self, _step: u32, rec: &Recorder, _frame: &FrameResources) {
        // The lat-long map is sampled, the cube's level 0 written in GENERAL.
        let push = [self.size, self.lod.to_bits(), 0, 0];
        let groups = [self.size.div_ceil(8), self.size.div_ceil(8), 6];
        rec.compute((&self.pipeline, &self.layout), (SET_COMPUTE, &self.set, &[]), bytemuck::cast_slice(&push), groups);
    }
}
