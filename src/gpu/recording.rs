//! Recording commands into a command buffer: the binds, pushes, dispatches, draws and
//! rendering scopes that every pass records, each one safe call here, so that a pass file
//! holds its pipeline and the commands it records rather than the same unsafe preamble.
//!
//! A `Recorder` is made once per command buffer by the code that owns the buffer's
//! recording (the executor, a one-off submission). Its one obligation, stated at
//! `Recorder::new`, covers every call after it: the buffer is recording, and every object
//! named to it outlives the submission.

use super::buffer::Buffer;
use super::context::Context;
use super::descriptors::DescriptorSet;
use super::image::Image;
use super::pipeline::{Pipeline, PipelineLayout};
use ash::vk;

/// Records into one command buffer.
#[derive(Clone, Copy)]
pub struct Recorder<'a> {
    ctx: &'a Context,
    cmd: vk::CommandBuffer,
}

/// What happens to an attachment's old contents when rendering begins.
#[derive(Clone, Copy, Debug)]
pub enum Load {
    /// Cleared to this colour (a colour attachment) or depth (`[depth, 0, 0, 0]`).
    Clear([f32; 4]),
    /// Kept, to draw over.
    Keep,
    /// Undefined: every pixel will be written.
    DontCare,
}

/// One attachment of a rendering scope, stored at its end.
#[derive(Clone, Copy)]
pub struct Attachment<'a> {
    pub image: &'a Image,
    pub load: Load,
}

impl<'a> Recorder<'a> {
    /// # Safety
    /// `cmd` is a command buffer of `ctx`'s device in the recording state, and every object
    /// passed to this recorder's methods (pipelines, layouts, sets, buffers, images) stays
    /// alive until the GPU has finished the submission. Each method records one command or a
    /// few, with Vulkan's own valid-usage rules: the executor puts every image in the layout
    /// the command expects (renderer::record), and RAII with deferred destruction
    /// (gpu::deferred) keeps what the GPU may still use.
    pub unsafe fn new(ctx: &'a Context, cmd: vk::CommandBuffer) -> Recorder<'a> {
        Recorder { ctx, cmd }
    }

    pub fn context(&self) -> &'a Context {
        self.ctx
    }

    pub fn command_buffer(&self) -> vk::CommandBuffer {
        self.cmd
    }

    pub fn bind_pipeline(&self, pipeline: &Pipeline) {
        // SAFETY: Recorder::new's contract.
        unsafe { self.ctx.device().cmd_bind_pipeline(self.cmd, pipeline.bind_point, pipeline.raw) }
    }

    /// Binds `set` as set number `index` of `layout`, with the offsets of its dynamic
    /// buffers, for the pipelines of `bind_point`.
    pub fn bind_set(
        &self,
        bind_point: vk::PipelineBindPoint,
        layout: &PipelineLayout,
        index: u32,
        set: &DescriptorSet,
        dynamic_offsets: &[u32],
    ) {
        // SAFETY: Recorder::new's contract.
        unsafe {
            self.ctx.device().cmd_bind_descriptor_sets(
                self.cmd,
                bind_point,
                layout.raw,
                index,
                &[set.set],
                dynamic_offsets,
            )
        }
    }

    /// Writes `bytes` at offset 0 of `layout`'s push constants (every layout here has one
    /// range, for all stages: gpu::pipeline::PipelineLayout).
    pub fn push(&self, layout: &PipelineLayout, bytes: &[u8]) {
        // SAFETY: Recorder::new's contract; the range is the layout's own.
        unsafe {
            self.ctx.device().cmd_push_constants(
                self.cmd,
                layout.raw,
                vk::ShaderStageFlags::ALL_GRAPHICS | vk::ShaderStageFlags::COMPUTE,
                0,
                bytes,
            )
        }
    }

    pub fn dispatch(&self, [x, y, z]: [u32; 3]) {
        // SAFETY: Recorder::new's contract.
        unsafe { self.ctx.device().cmd_dispatch(self.cmd, x, y, z) }
    }

    /// One compute dispatch: `pipeline` with `set` as set `index` of `layout`, `push` as its
    /// push constants (none when empty), over `groups` workgroups.
    pub fn compute(
        &self,
        (pipeline, layout): (&Pipeline, &PipelineLayout),
        (index, set, dynamic_offsets): (u32, &DescriptorSet, &[u32]),
        push: &[u8],
        groups: [u32; 3],
    ) {
        self.bind_pipeline(pipeline);
        self.bind_set(vk::PipelineBindPoint::COMPUTE, layout, index, set, dynamic_offsets);
        if !push.is_empty() {
            self.push(layout, push);
        }
        self.dispatch(groups);
    }

    /// Begins dynamic rendering over `area` of the attachments, with the viewport and the
    /// scissor set to `area` (depth 0 to 1). Pair with `end_rendering`.
    pub fn begin_rendering(&self, area: vk::Rect2D, colour: Option<Attachment>, depth: Option<Attachment>) {
        let info = |a: &Attachment, layout| {
            let (load, clear) = match a.load {
                Load::Clear(c) => (vk::AttachmentLoadOp::CLEAR, c),
                Load::Keep => (vk::AttachmentLoadOp::LOAD, [0.0; 4]),
                Load::DontCare => (vk::AttachmentLoadOp::DONT_CARE, [0.0; 4]),
            };
            let value = if layout == vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL {
                vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: clear[0], stencil: 0 } }
            } else {
                vk::ClearValue { color: vk::ClearColorValue { float32: clear } }
            };
            vk::RenderingAttachmentInfo::default()
                .image_view(a.image.view())
                .image_layout(layout)
                .load_op(load)
                .store_op(vk::AttachmentStoreOp::STORE)
                .clear_value(value)
        };
        let colours: Vec<_> = colour.iter().map(|c| info(c, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)).collect();
        let depth = depth.map(|d| info(&d, vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL));
        let mut rendering = vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(&colours);
        if let Some(depth) = &depth {
            rendering = rendering.depth_attachment(depth);
        }
        let viewport = vk::Viewport {
            x: area.offset.x as f32,
            y: area.offset.y as f32,
            width: area.extent.width as f32,
            height: area.extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        // SAFETY: Recorder::new's contract; the attachments' layouts are the executor's.
        unsafe {
            self.ctx.cmds().begin_rendering(self.cmd, &rendering);
            self.ctx.device().cmd_set_viewport(self.cmd, 0, &[viewport]);
            self.ctx.device().cmd_set_scissor(self.cmd, 0, &[area]);
        }
    }

    pub fn end_rendering(&self) {
        // SAFETY: Recorder::new's contract; after a begin_rendering.
        unsafe { self.ctx.cmds().end_rendering(self.cmd) }
    }

    /// The dynamic rasterisation state of the draws that follow.
    pub fn set_faces(&self, cull: vk::CullModeFlags, front: vk::FrontFace) {
        // SAFETY: Recorder::new's contract; every graphics pipeline has both states dynamic.
        unsafe {
            self.ctx.cmds().set_cull_mode(self.cmd, cull);
            self.ctx.cmds().set_front_face(self.cmd, front);
        }
    }

    pub fn bind_index_buffer(&self, indices: &Buffer) {
        // SAFETY: Recorder::new's contract.
        unsafe { self.ctx.device().cmd_bind_index_buffer(self.cmd, indices.raw(), 0, vk::IndexType::UINT32) }
    }

    /// `count` vertices, without an index buffer, once.
    pub fn draw(&self, count: u32) {
        self.draw_instances(count, 0..1);
    }

    /// `count` vertices, without an index buffer, for each of `instances` (gl_InstanceIndex
    /// runs over the range itself).
    pub fn draw_instances(&self, count: u32, instances: std::ops::Range<u32>) {
        let n = instances.end.saturating_sub(instances.start);
        // SAFETY: Recorder::new's contract.
        unsafe { self.ctx.device().cmd_draw(self.cmd, count, n, 0, instances.start) }
    }

    /// `count` indices from `first_index`, for each of `instances`.
    pub fn draw_indexed(&self, count: u32, first_index: u32, base_vertex: i32, instances: std::ops::Range<u32>) {
        let n = instances.end.saturating_sub(instances.start);
        // SAFETY: Recorder::new's contract.
        unsafe { self.ctx.device().cmd_draw_indexed(self.cmd, count, n, first_index, base_vertex, instances.start) }
    }
}

/// The whole of an image's level 0 as a render area.
pub fn whole(image: &Image) -> vk::Rect2D {
    vk::Rect2D { offset: vk::Offset2D::default(), extent: image.extent() }
}
