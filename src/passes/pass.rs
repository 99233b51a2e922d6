//! What a pass is to the executor: the commands it records in each of its steps, the image
//! uses of a step where they are finer than the plan's, the draws a capture lists, and what a
//! frame gives it to read and write.

use crate::gpu::recording::Recorder;
use crate::gpu::{Image, ImageUse};
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::shadow_maps::ShadowMaps;
use crate::gpu_scene::{DrawRange, GpuScene};
use crate::plan::PassKind;
use crate::shader_interface::{SET_MATERIAL, SET_SCENE};

// A pipeline layout numbers its sets in the order it lists them, and every graphics layout
// here lists the scene's set first and the material's second: the numbers the shaders use.
const _: () = assert!(SET_SCENE == 0 && SET_MATERIAL == 1);

/// What a pass may read or write during a frame.
pub struct FrameResources<'a> {
    pub scene: &'a GpuScene,
    /// The dynamic offset of this frame's constants (GpuScene::frame_offset).
    pub frame_offset: u32,
    /// The images, one entry per plan resource.
    pub images: &'a FrameImages,
    pub shadows: &'a ShadowMaps,
}

/// One image use of one step of a pass, in the executor's terms.
pub struct ImageAccess<'a> {
    pub image: &'a Image,
    pub usage: ImageUse,
    pub levels: std::ops::Range<u32>,
    /// The old contents of these levels are not needed.
    pub discard: bool,
}

pub trait Pass {
    fn kind(&self) -> PassKind;

    /// How many steps the pass records, each after barriers of its own: one, or one per
    /// level of a mip chain.
    fn steps(&self, _frame: &FrameResources) -> u32 {
        1
    }

    /// The image uses of step `step` where they are finer than the plan's (a mip chain's,
    /// level by level); None: the plan's uses, which the executor maps to images.
    fn step_uses<'a>(&self, _step: u32, _frame: &FrameResources<'a>) -> Option<Vec<ImageAccess<'a>>> {
        None
    }

    fn record(&self, step: u32, rec: &Recorder, frame: &FrameResources);

    /// The draws `record` records, for captures.
    fn draws(&self, _frame: &FrameResources) -> Vec<DrawRecord> {
        Vec::new()
    }

    /// Whether a capture may wrap the pass in a pipeline-statistics query (see VolumePass
    /// for the one that may not).
    fn takes_statistics(&self) -> bool {
        true
    }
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

impl DrawRecord {
    /// An indexed draw of `range`, all its instances, with `pipeline`.
    pub fn of_range(scene: &GpuScene, range: &DrawRange, pipeline: &str) -> DrawRecord {
        DrawRecord {
            mesh: scene.names.mesh(range.mesh),
            material: scene.names.material(range.material),
            pipeline: pipeline.to_string(),
            count: range.index_count,
            instances: range.instance_count,
            indexed: true,
        }
    }

    /// The full-screen triangle a pass fills the target with, reading `material`.
    pub fn full_screen_triangle(material: &str, pipeline: &str) -> DrawRecord {
        DrawRecord {
            mesh: "full-screen triangle".into(),
            material: material.into(),
            pipeline: pipeline.to_string(),
            count: 3,
            instances: 1,
            indexed: false,
        }
    }
}
