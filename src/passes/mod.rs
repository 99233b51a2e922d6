//! One file per pass. A pass declares how it uses images (the renderer derives the barriers)
//! and records its commands; the renderer wraps it in a label and a timestamp pair.

pub mod forward;
pub mod shadow;
pub mod skybox;

use crate::gpu::{BarrierBatch, Context, Image};
use crate::plan::PassKind;
use crate::renderer::gpu_scene::GpuScene;
use crate::renderer::shadow_maps::ShadowMaps;
use ash::vk;

/// What a pass may read or write during a frame.
pub struct FrameResources<'a> {
    pub scene: &'a GpuScene,
    /// The dynamic offset of this frame's constants (GpuScene::frame_offset).
    pub frame_offset: u32,
    pub color: &'a Image,
    pub shadows: &'a ShadowMaps,
}

pub trait Pass {
    fn kind(&self) -> PassKind;
    /// Declares every image use of the pass, before it records anything.
    fn declare(&self, frame: &FrameResources, batch: &mut BarrierBatch);
    fn record(&self, ctx: &Context, cmd: vk::CommandBuffer, frame: &FrameResources);
    /// The images the pass writes, for captures.
    fn outputs<'a>(&'a self, frame: &FrameResources<'a>) -> Vec<&'a Image>;
    /// The draws `record` records, for captures.
    fn draws(&self, frame: &FrameResources) -> Vec<DrawRecord>;
}

/// One draw call as a capture lists it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DrawRecord {
    pub mesh: String,
    pub material: String,
    pub pipeline: String,
    /// Indices (indexed draws) or vertices drawn.
    pub count: u32,
    pub instances: u32,
    pub indexed: bool,
}

/// The viewport covering a whole attachment, depth 0 to 1.
pub fn whole_viewport(extent: vk::Extent2D) -> vk::Viewport {
    vk::Viewport {
        x: 0.0,
        y: 0.0,
        width: extent.width as f32,
        height: extent.height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    }
}
