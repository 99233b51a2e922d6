//! The forward pass: dynamic rendering into the HDR target with reverse-Z D32 depth, back-face
//! culling, one draw per mesh instance, Blinn-Phong at the chosen shading frequency.

use super::{whole_viewport, FrameResources, Pass};
use crate::error::Result;
use crate::gpu::pipeline::{GraphicsDesc, Pipeline, PipelineLayout, Specialization};
use crate::gpu::shader::ShaderModule;
use crate::gpu::{BarrierBatch, Context, Image, ImageDesc, ImageUse};
use crate::plan::PassKind;
use crate::renderer::gpu_scene::GpuScene;
use crate::renderer::layout::PushConstants;
use crate::settings::{DebugView, FilterOverride, Settings, Shading};
use crate::shaders;
use ash::vk;

pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
/// Linear-space background; alpha 0 marks pixels no geometry covered.
pub const CLEAR_COLOR: [f32; 4] = [0.018, 0.022, 0.032, 0.0];

pub struct ForwardPass {
    /// Flat shading and the barycentric view draw non-indexed and pull whole triangles.
    pulls_triangles: bool,
    layout: PipelineLayout,
    opaque: Pipeline,
    /// Only when the scene has blended materials.
    blend: Option<Pipeline>,
    depth: Image,
    /// The skybox pass filled the target first: load it instead of clearing.
    over_skybox: bool,
}

impl ForwardPass {
    /// `shadow_maps`: how many the frame has (0: the shadow code is compiled out);
    /// `env_mode`: the ENV_MODE constant (0: no environment, and no skybox before this pass).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        ctx: &Context,
        settings: &Settings,
        shadow_maps: u32,
        env_mode: u32,
        scene: &GpuScene,
        color_format: vk::Format,
        extent: vk::Extent2D,
    ) -> Result<ForwardPass> {
        let (shading, debug, filter) = (settings.shading, settings.debug, settings.filter);
        // With no shadow map the comparison code is compiled out.
        let shadow_kernel = if shadow_maps == 0 { 0 } else { settings.shadows.kernel() };
        let layout =
            PipelineLayout::new(ctx, "forward layout", &[scene.descriptors.layout], size_of::<PushConstants>() as u32)?;
        let vertex = ShaderModule::new(ctx, "forward.vert", shaders::FORWARD_VERT)?;
        // Textured scenes read the environment from its lat-long map only: see
        // ENV_LAT_LONG_ONLY in shaders/include/env_lookup.glsl for why.
        let fragment = if scene.textured && env_mode != 0 {
            ShaderModule::new(ctx, "forward_lat_long.frag", shaders::FORWARD_LAT_LONG_FRAG)?
        } else {
            ShaderModule::new(ctx, "forward.frag", shaders::FORWARD_FRAG)?
        };
        let specialization = Specialization::new(&[
            shading.shader_id(),
            scene.texture_count,
            u32::from(scene.textured),
            debug.shader_id(),
            u32::from(filter == Some(FilterOverride::Ewa)),
            shadow_kernel,
            env_mode,
        ]);
        let pipeline = |name: &str, blend: bool| {
            Pipeline::graphics(
                ctx,
                &GraphicsDesc {
                    name,
                    vertex: &vertex,
                    fragment: Some(&fragment),
                    specialization: &specialization,
                    layout: &layout,
                    color_format: Some(color_format),
                    depth_format: DEPTH_FORMAT,
                    depth_bias: None,
                    // Reverse-Z: nearer is larger.
                    depth_compare: vk::CompareOp::GREATER,
                    blend,
                },
            )
        };
        let opaque = pipeline(&format!("forward {}", shading.name()), false)?;
        let blend = if scene.ranges.iter().any(|r| r.blend) {
            Some(pipeline(&format!("forward {} blended", shading.name()), true)?)
        } else {
            None
        };
        let depth = Image::new(
            ctx,
            &ImageDesc {
                name: "depth",
                format: DEPTH_FORMAT,
                width: extent.width,
                height: extent.height,
                usage: vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
                mip_levels: 1,
                cube: false,
            },
        )?;
        let pulls_triangles = shading == Shading::Flat || debug == DebugView::Barycentric;
        Ok(ForwardPass { pulls_triangles, layout, opaque, blend, depth, over_skybox: env_mode != 0 })
    }

    pub fn pipeline_name(&self) -> &str {
        &self.opaque.name
    }
}

impl Pass for ForwardPass {
    fn kind(&self) -> PassKind {
        PassKind::Forward
    }

    fn declare(&self, frame: &FrameResources, batch: &mut BarrierBatch) {
        // Depth is cleared, and colour too unless the skybox filled it.
        batch.use_image(frame.color, ImageUse::ColorAttachment, !self.over_skybox);
        batch.use_image(&self.depth, ImageUse::DepthAttachment, true);
        batch.use_image(&frame.shadows.atlas, ImageUse::SampledByGraphics, false);
    }

    fn record(&self, ctx: &Context, cmd: vk::CommandBuffer, frame: &FrameResources) {
        let device = ctx.device();
        let extent = frame.color.extent();
        let color = [vk::RenderingAttachmentInfo::default()
            .image_view(frame.color.view())
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(if self.over_skybox { vk::AttachmentLoadOp::LOAD } else { vk::AttachmentLoadOp::CLEAR })
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue { color: vk::ClearColorValue { float32: CLEAR_COLOR } })];
        let depth = vk::RenderingAttachmentInfo::default()
            .image_view(self.depth.view())
            .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::DONT_CARE)
            .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 0.0, stencil: 0 } });
        let area = vk::Rect2D { offset: vk::Offset2D::default(), extent };
        let rendering = vk::RenderingInfo::default()
            .render_area(area)
            .layer_count(1)
            .color_attachments(&color)
            .depth_attachment(&depth);
        let viewport = whole_viewport(extent);
        let scene = frame.scene;
        // SAFETY: the barrier batch put both attachments in the layouts used here; every bound
        // object outlives the submission, which the renderer waits for.
        unsafe {
            device.cmd_begin_rendering(cmd, &rendering);
            device.cmd_set_viewport(cmd, 0, &[viewport]);
            device.cmd_set_scissor(cmd, 0, &[area]);
            device.cmd_bind_descriptor_sets(
                cmd,
                vk::PipelineBindPoint::GRAPHICS,
                self.layout.raw,
                0,
                &[scene.descriptors.set],
                &[],
            );
            device.cmd_bind_index_buffer(cmd, scene.indices.raw(), 0, vk::IndexType::UINT32);
            // The ranges come opaque first, then blended back to front (see GpuScene).
            let mut bound = None;
            for range in &scene.ranges {
                let pipeline = match (&self.blend, range.blend) {
                    (Some(blend), true) => blend,
                    _ => &self.opaque,
                };
                if bound != Some(pipeline.raw) {
                    device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw);
                    bound = Some(pipeline.raw);
                }
                let cull = if range.double_sided { vk::CullModeFlags::NONE } else { vk::CullModeFlags::BACK };
                device.cmd_set_cull_mode(cmd, cull);
                // glTF: a transform with a negative determinant makes the front faces clockwise.
                // Counter-clockwise stays counter-clockwise in Vulkan's framebuffer because the
                // projection flips Y.
                let front = if range.mirrored { vk::FrontFace::CLOCKWISE } else { vk::FrontFace::COUNTER_CLOCKWISE };
                device.cmd_set_front_face(cmd, front);
                let push = PushConstants {
                    draw_index: range.draw_index,
                    first_index: range.first_index,
                    base_vertex: range.base_vertex,
                    pad: 0,
                };
                device.cmd_push_constants(
                    cmd,
                    self.layout.raw,
                    vk::ShaderStageFlags::ALL_GRAPHICS | vk::ShaderStageFlags::COMPUTE,
                    0,
                    bytemuck::bytes_of(&push),
                );
                if self.pulls_triangles {
                    // The vertex shader fetches whole triangles itself: a non-indexed draw.
                    device.cmd_draw(cmd, range.index_count, 1, 0, 0);
                } else {
                    device.cmd_draw_indexed(cmd, range.index_count, 1, range.first_index, range.base_vertex, 0);
                }
            }
            device.cmd_end_rendering(cmd);
        }
    }
}
