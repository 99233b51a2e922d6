//! `--debug overdraw`'s two passes (plan::overdraw says what they count): every mesh
//! instance drawn into the count image, additive and without a depth test, with the forward
//! pass's face culling (shaders/overdraw.vert, .frag); then one full-screen triangle that
//! colours the target by each pixel's count (shaders/overdraw_heat.vert, .frag).

use super::pass::{DrawRecord, FrameResources, Pass};
use crate::error::{Error, Result};
use crate::gpu::descriptors::{DescriptorSet, SampledImagesBinding};
use crate::gpu::pipeline::{Blend, GraphicsDesc, Pipeline, PipelineLayout, Specialization};
use crate::gpu::recording::{self, Attachment, Load, Recorder};
use crate::gpu::sampler::{Sampler, SamplerInfo};
use crate::gpu::shader::ShaderModule;
use crate::gpu::{Context, Image};
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::GpuScene;
use crate::plan::overdraw::{COUNT_PIPELINE, HEAT_MAP_PIPELINE};
use crate::plan::resources::Resource;
use crate::plan::PassKind;
use crate::shader_interface::{BINDING_OVERDRAW_COUNTS, SET_OVERDRAW, SET_SCENE};
use crate::shaders;
use ash::vk;

/// A pipeline without depth, writing one colour target of `format`.
fn pipeline(
    ctx: &Context,
    name: &str,
    shaders: (&ShaderModule, &ShaderModule),
    layout: &PipelineLayout,
    format: vk::Format,
    blend: Blend,
) -> Result<Pipeline> {
    Pipeline::graphics(
        ctx,
        &GraphicsDesc {
            name,
            vertex: shaders.0,
            fragment: Some(shaders.1),
            tessellation: None,
            specialization: &Specialization::none(),
            layout,
            color_format: Some(format),
            depth_format: vk::Format::UNDEFINED,
            depth_bias: None,
            depth_compare: vk::CompareOp::ALWAYS,
            blend,
            depth_write: false,
        },
    )
}

fn count_image(images: &FrameImages) -> Result<&Image> {
    images.one(Resource::OVERDRAW_COUNT).ok_or_else(|| Error::Unsupported("overdraw without its count image".into()))
}

/// The count: 1 added per fragment.
pub struct OverdrawPass {
    layout: PipelineLayout,
    pipeline: Pipeline,
}

impl OverdrawPass {
    pub fn new(ctx: &Context, scene: &GpuScene, images: &FrameImages) -> Result<OverdrawPass> {
        let format = count_image(images)?.format();
        let layout = PipelineLayout::new(ctx, "overdraw layout", &[scene.descriptors.layout], 4)?;
        let vertex = ShaderModule::new("overdraw.vert", shaders::OVERDRAW_VERT)?;
        let fragment = ShaderModule::new("overdraw.frag", shaders::OVERDRAW_FRAG)?;
        let pipeline = pipeline(ctx, COUNT_PIPELINE, (&vertex, &fragment), &layout, format, Blend::Add)?;
        Ok(OverdrawPass { layout, pipeline })
    }
}

impl Pass for OverdrawPass {
    fn kind(&self) -> PassKind {
        PassKind::Overdraw
    }

    fn draws(&self, frame: &FrameResources) -> Vec<DrawRecord> {
        let scene = frame.scene;
        scene.ranges.iter().map(|range| DrawRecord::of_range(scene, range, &self.pipeline.name)).collect()
    }

    fn record(&self, _step: u32, rec: &Recorder, frame: &FrameResources) {
        let Some(counts) = frame.images.one(Resource::OVERDRAW_COUNT) else { return };
        let scene = frame.scene;
        rec.begin_rendering(
            recording::whole(counts),
            Some(Attachment { image: counts, load: Load::Clear([0.0; 4]) }),
            None,
        );
        rec.bind_pipeline(&self.pipeline);
        rec.bind_set(
            vk::PipelineBindPoint::GRAPHICS,
            &self.layout,
            SET_SCENE,
            &scene.descriptors,
            &[frame.frame_offset],
        );
        rec.bind_index_buffer(&scene.indices);
        for range in &scene.ranges {
            // The forward pass's culling: a face it would not draw is not counted.
            let (cull, front) = range.faces();
            rec.set_faces(cull, front);
            rec.push(&self.layout, bytemuck::bytes_of(&range.draw_index));
            rec.draw_indexed(range.index_count, range.first_index, range.base_vertex, 0..range.instance_count);
        }
        rec.end_rendering();
    }
}

/// The heat map: the colour target filled from the counts.
pub struct OverdrawHeatPass {
    _sampler: Sampler,
    set: DescriptorSet,
    layout: PipelineLayout,
    pipeline: Pipeline,
}

impl OverdrawHeatPass {
    pub fn new(ctx: &Context, images: &FrameImages) -> Result<OverdrawHeatPass> {
        let counts = count_image(images)?;
        let sampler = Sampler::new(ctx, "overdraw counts", &SamplerInfo::clamped(vk::Filter::NEAREST))?;
        let binding = SampledImagesBinding {
            binding: BINDING_OVERDRAW_COUNTS,
            stages: vk::ShaderStageFlags::FRAGMENT,
            images: vec![(counts.view(), sampler.raw)],
            storage: false,
        };
        let set = DescriptorSet::new(ctx, "overdraw heat map", &[], &[binding])?;
        let layout = PipelineLayout::new(ctx, "overdraw heat map layout", &[set.layout], 0)?;
        let vertex = ShaderModule::new("overdraw_heat.vert", shaders::OVERDRAW_HEAT_VERT)?;
        let fragment = ShaderModule::new("overdraw_heat.frag", shaders::OVERDRAW_HEAT_FRAG)?;
        let format = images.colour().format();
        let pipeline = pipeline(ctx, HEAT_MAP_PIPELINE, (&vertex, &fragment), &layout, format, Blend::Off)?;
        Ok(OverdrawHeatPass { _sampler: sampler, set, layout, pipeline })
    }
}

impl Pass for OverdrawHeatPass {
    fn kind(&self) -> PassKind {
        PassKind::OverdrawHeat
    }

    fn draws(&self, _frame: &FrameResources) -> Vec<DrawRecord> {
        vec![DrawRecord::full_screen_triangle("overdraw counts", &self.pipeline.name)]
    }

    fn record(&self, _step: u32, rec: &Recorder, frame: &FrameResources) {
        let colour = frame.images.colour();
        // The triangle covers every pixel: nothing to clear or keep.
        rec.begin_rendering(recording::whole(colour), Some(Attachment { image: colour, load: Load::DontCare }), None);
        rec.set_faces(vk::CullModeFlags::NONE, vk::FrontFace::COUNTER_CLOCKWISE);
        rec.bind_pipeline(&self.pipeline);
        rec.bind_set(vk::PipelineBindPoint::GRAPHICS, &self.layout, SET_OVERDRAW, &self.set, &[]);
        rec.draw(3);
        rec.end_rendering();
    }
}
