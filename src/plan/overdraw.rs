//! `--debug overdraw`: how many fragments the scene's draws rasterize in each pixel, as a
//! heat map. Two passes after everything else: the first draws every mesh instance into a
//! count image with additive blending and the depth test off, each fragment adding 1; the
//! second, one full-screen triangle, colours each pixel of the colour target by its count
//! and keeps the count in alpha. The heat map replaces the colour target whole, so
//! reachability culls every pass whose output only that target showed (forward, skybox,
//! volumes, shadows).
//!
//! With the depth test off the count is every fragment rasterized: what a renderer without
//! early depth rejection would shade, the upper bound of the forward pass's work. Faces are
//! culled as the forward pass culls them, alpha masks are not applied, and displaced
//! materials count their undisplaced triangles.

use super::resources::{Access, Format, ImageSpec, Resource, ResourceTable, Shape, Use};
use super::view::FrameView;
use super::{PassKind, PlannedPass, PlannedPipeline};
use crate::scene::Scene;
use crate::settings::{DebugView, Settings};

impl Resource {
    /// Fragments rasterized per pixel, in every channel (half floats count exactly to 2048;
    /// RGBA16F, not R16F, because every device blends it and blinn reads it back).
    pub const OVERDRAW_COUNT: Resource = Resource::named("overdraw count");
}

/// The pipelines, as `blinn plan` and captures name them.
pub const COUNT_PIPELINE: &str = "overdraw count";
pub const HEAT_MAP_PIPELINE: &str = "overdraw heat map";

/// The two passes `--debug overdraw` appends to the frame, with the count image; none
/// without it.
pub fn passes(scene: &Scene, settings: &Settings, view: &FrameView, images: &mut ResourceTable) -> Vec<PlannedPass> {
    if settings.debug != DebugView::Overdraw {
        return Vec::new();
    }
    let spec = ImageSpec::new("overdraw count", Format::Rgba16F, (view.width, view.height), Shape::Flat);
    images.declare(Resource::OVERDRAW_COUNT, vec![spec]);
    let count = PlannedPass::new(
        PassKind::Overdraw,
        format!(
            "counts the fragments of {}, {} triangles, in each pixel (additive, no depth test)",
            crate::scene::draw_batches::DrawCount::of(scene),
            scene.triangle_count()
        ),
        vec![
            Use::new(Resource::SCENE_BUFFERS, Access::BufferRead),
            Use::new(Resource::OVERDRAW_COUNT, Access::ColourTarget { keep: false }),
        ],
    )
    .pipelines(vec![PlannedPipeline::new(COUNT_PIPELINE, Vec::new())]);
    let heat = PlannedPass::new(
        PassKind::OverdrawHeat,
        "colours each pixel by its count (0 black, 1 blue, 2 cyan, 4 green, 8 yellow, 16 red, 32+ white), the count in alpha",
        vec![
            Use::new(Resource::OVERDRAW_COUNT, Access::SampledFragment),
            Use::new(Resource::HDR_COLOUR, Access::ColourTarget { keep: false }),
        ],
    )
    .pipelines(vec![PlannedPipeline::new(HEAT_MAP_PIPELINE, Vec::new())]);
    vec![count, heat]
}
