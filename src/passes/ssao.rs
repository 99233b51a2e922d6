//! `--ao ssao`'s two compute passes: the AO ray-marched against the pre-pass's depth and
//! normals (shaders/ssao.comp), then its bilateral blur (shaders/ssao_blur.comp). Both read the
//! frame constants through the scene's frame buffer at the frame's dynamic offset, so a moving
//! camera (the viewer) and jittered sub-frames (--spp) see their own matrices.

use super::pass::{FrameResources, Pass};
use crate::error::{Error, Result};
use crate::gpu::descriptors::{BufferBinding, DescriptorSet, SampledImagesBinding};
use crate::gpu::pipeline::{Pipeline, PipelineLayout, Specialization};
use crate::gpu::recording::Recorder;
use crate::gpu::sampler::{Sampler, SamplerInfo};
use crate::gpu::shader::ShaderModule;
use crate::gpu::Context;
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::GpuScene;
use crate::plan::ao::AoPlan;
use crate::plan::resources::Resource;
use crate::plan::PassKind;
use crate::shader_interface::{
    BINDING_AO_DEPTH, BINDING_AO_FRAME, BINDING_AO_INPUT, BINDING_AO_NORMALS, BINDING_AO_OUTPUT, SET_COMPUTE,
};
use crate::shaders;
use ash::vk;

pub struct SsaoPass {
    kind: PassKind,
    _sampler: Sampler,
    set: DescriptorSet,
    layout: PipelineLayout,
    pipeline: Pipeline,
    push: [u32; 4],
    extent: vk::Extent2D,
}

fn nearest(ctx: &Context) -> Result<Sampler> {
    Sampler::new(ctx, "ssao nearest", &SamplerInfo::clamped(vk::Filter::NEAREST))
}

impl SsaoPass {
    /// `kind`: PassKind::Ssao or PassKind::SsaoBlur, over `images` (which the plan made).
    pub fn new(
        ctx: &Context,
        kind: PassKind,
        plan: &AoPlan,
        scene: &GpuScene,
        images: &FrameImages,
    ) -> Result<SsaoPass> {
        let one = |r| images.one(r);
        let (Some(normals), Some(raw), Some(ao)) =
            (one(Resource::AO_NORMALS), one(Resource::AO_RAW), one(Resource::AO))
        else {
            return Err(Error::Unsupported("the SSAO passes need the plan's AO images".into()));
        };
        let (name, spirv, output, input) = match kind {
            PassKind::Ssao => ("ssao", shaders::SSAO_COMP, raw, None),
            PassKind::SsaoBlur => ("ssao blur", shaders::SSAO_BLUR_COMP, ao, Some(raw)),
            other => return Err(Error::Unsupported(format!("{} is not an SSAO pass", other.name()))),
        };
        let sampler = nearest(ctx)?;
        let compute = vk::ShaderStageFlags::COMPUTE;
        let sampled = |binding, image: &crate::gpu::Image| SampledImagesBinding {
            binding,
            stages: compute,
            images: vec![(image.view(), sampler.raw)],
            storage: false,
        };
        let mut image_bindings = vec![sampled(BINDING_AO_DEPTH, images.depth()), sampled(BINDING_AO_NORMALS, normals)];
        image_bindings.extend(input.map(|i| sampled(BINDING_AO_INPUT, i)));
        image_bindings.push(SampledImagesBinding {
            binding: BINDING_AO_OUTPUT,
            stages: compute,
            images: vec![(output.view(), vk::Sampler::null())],
            storage: true,
        });
        let set = DescriptorSet::new(
            ctx,
            name,
            &[BufferBinding {
                binding: BINDING_AO_FRAME,
                kind: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
                stages: compute,
                buffer: &scene.frame,
                range: scene.frame_stride(),
            }],
            &image_bindings,
        )?;
        let layout = PipelineLayout::new(ctx, &format!("{name} layout"), &[set.layout], 16)?;
        let module = ShaderModule::new(&format!("{name}.comp"), spirv)?;
        let pipeline = Pipeline::compute(ctx, name, &module, &layout, &Specialization::none())?;
        let push = [plan.radius.to_bits(), plan.samples, 0x5eed, 0];
        Ok(SsaoPass { kind, _sampler: sampler, set, layout, pipeline, push, extent: output.extent() })
    }
}

impl Pass for SsaoPass {
    fn kind(&self) -> PassKind {
        self.kind
    }

    fn record(&self, _step: u32, rec: &Recorder, frame: &FrameResources) {
        // The depth, the normals and the input are sampled, the output written in GENERAL.
        let groups = [self.extent.width.div_ceil(8), self.extent.height.div_ceil(8), 1];
        let set = (SET_COMPUTE, &self.set, &[frame.frame_offset][..]);
        rec.compute((&self.pipeline, &self.layout), set, bytemuck::cast_slice(&self.push), groups);
    }
}
