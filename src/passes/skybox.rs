//! The skybox pass: the environment along each pixel's view ray. Where no drawn material
//! blends, it runs after the forward pass, depth-tested (EQUAL, no writes) against the far
//! plane (reverse-Z: depth 0), so only the pixels geometry left open look up the sky, as
//! wgpu's skybox example does. Where something blends it runs first and fills the target,
//! and the forward pass loads it: blended surfaces then blend over the sky without the
//! forward pass being split in two, at the price of a lookup for every pixel.

use super::pass::{DrawRecord, FrameResources, Pass};
use super::variants::{SkyboxEnv, SkyboxFragVariant, VariantKey};
use crate::error::{Error, Result};
use crate::gpu::pipeline::{Blend, GraphicsDesc, Pipeline, PipelineLayout, Specialization};
use crate::gpu::recording::{self, Attachment, Load, Recorder};
use crate::gpu::shader::ShaderModule;
use crate::gpu::Context;
use crate::gpu_scene::GpuScene;
use crate::plan::features::EnvRead;
use crate::plan::PassKind;
use crate::shader_interface::SET_SCENE;
use crate::shaders;
use ash::vk;

pub struct SkyboxPass {
    layout: PipelineLayout,
    pipeline: Pipeline,
    /// After the forward pass, tested against its depth (SceneBindings::sky_after_geometry).
    after_geometry: bool,
}

impl SkyboxPass {
    /// `source`: where the environment is read (never EnvRead::None: then no skybox runs).
    /// `magnified`: plan::minification::skybox_magnified, the shader's MAGNIFIED.
    /// `depth_format`: the forward pass's depth, when the sky is drawn after it.
    pub fn new(
        ctx: &Context,
        (source, magnified): (EnvRead, bool),
        scene: &GpuScene,
        color_format: vk::Format,
        depth_format: Option<vk::Format>,
    ) -> Result<SkyboxPass> {
        let env = SkyboxEnv::of(source).ok_or_else(|| Error::Unsupported("the skybox needs an environment".into()))?;
        let layout = PipelineLayout::new(ctx, "skybox layout", &[scene.descriptors.layout], 16)?;
        let vertex = ShaderModule::new("skybox.vert", shaders::SKYBOX_VERT)?;
        let fragment = ShaderModule::new("skybox.frag", SkyboxFragVariant { env }.spirv())?;
        let specialization = Specialization::from_pairs(&crate::plan::constants::skybox_pairs(magnified));
        let pipeline = Pipeline::graphics(
            ctx,
            &GraphicsDesc {
                name: "skybox",
                vertex: &vertex,
                fragment: Some(&fragment),
                tessellation: None,
                specialization: &specialization,
                layout: &layout,
                color_format: Some(color_format),
                depth_format: depth_format.unwrap_or(vk::Format::UNDEFINED),
                depth_bias: None,
                // The triangle lies at depth 0, the far plane, where the clear left it.
                depth_compare: if depth_format.is_some() { vk::CompareOp::EQUAL } else { vk::CompareOp::ALWAYS },
                blend: Blend::Off,
                depth_write: false,
            },
        )?;
        Ok(SkyboxPass { layout, pipeline, after_geometry: depth_format.is_some() })
    }
}

impl Pass for SkyboxPass {
    fn kind(&self) -> PassKind {
        PassKind::Skybox
    }

    fn draws(&self, _frame: &FrameResources) -> Vec<DrawRecord> {
        vec![DrawRecord::full_screen_triangle("environment", &self.pipeline.name)]
    }

    fn record(&self, _step: u32, rec: &Recorder, frame: &FrameResources) {
        let colour = frame.images.colour();
        // First, the triangle covers every pixel: nothing to clear or keep. After the
        // geometry, it fills in around it, tested against the depth that later passes (the
        // volume pass) read too.
        let load = if self.after_geometry { Load::Keep } else { Load::DontCare };
        let depth = self.after_geometry.then(|| Attachment { image: frame.images.depth(), load: Load::Keep });
        rec.begin_rendering(recording::whole(colour), Some(Attachment { image: colour, load }), depth);
        rec.set_faces(vk::CullModeFlags::NONE, vk::FrontFace::COUNTER_CLOCKWISE);
        rec.bind_pipeline(&self.pipeline);
        let scene_set = &frame.scene.descriptors;
        rec.bind_set(vk::PipelineBindPoint::GRAPHICS, &self.layout, SET_SCENE, scene_set, &[frame.frame_offset]);
        rec.draw(3);
        rec.end_rendering();
    }
}
