//! The shadow pass: the depth of every mesh instance from one light into its tiles of the
//! shadow atlas (one, or a point light's six cube faces; reverse-Z, cleared to 0 = far).
//! Depth-only, both faces drawn, so open and thin meshes cast too; blended materials cast
//! nothing, and alpha-masked ones cast as if opaque (the pass has no fragment shader to test
//! the mask). Flat instances that can shadow nothing from the light (a ground under
//! everything) are left out (shadow::casters). Displaced materials are drawn by a second,
//! tessellated pipeline that displaces them as the forward pass does, at the camera's levels,
//! so the shadow is cast by the surface that is seen. The pipelines serve every light; each
//! pass has its own tiles and matrices.

use super::pass::{DrawRecord, FrameResources, Pass};
use crate::error::Result;
use crate::gpu::pipeline::{Blend, GraphicsDesc, Pipeline, PipelineLayout, Specialization};
use crate::gpu::recording::{Attachment, Load, Recorder};
use crate::gpu::shader::ShaderModule;
use crate::gpu::{Context, Image};
use crate::gpu_scene::conv;
use crate::gpu_scene::shadow_maps::ShadowMaps;
use crate::gpu_scene::{DrawRange, GpuScene};
use crate::plan::resources::Resource;
use crate::plan::shadows::{SHADOW_DISPLACED_PIPELINE, SHADOW_PIPELINE};
use crate::plan::{FramePlan, PassKind};
use crate::shader_interface::{SET_MATERIAL, SET_SCENE};
use crate::shaders;
use ash::vk;
use bytemuck::{Pod, Zeroable};
use glam::Mat4;
use std::ops::Range;
use std::rc::Rc;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ShadowPush {
    view_proj: [[f32; 4]; 4],
    draw_index: u32,
    pad: [u32; 3],
}

/// The pipelines every shadow pass shares.
pub struct ShadowPipeline {
    /// The scene's set and the material's (read by the tessellated pipeline).
    layout: PipelineLayout,
    pipeline: Pipeline,
    /// Where some material is displaced (FramePlan::displaced_materials).
    displaced: Option<Pipeline>,
    /// Per scene material: drawn by `displaced`.
    displaced_materials: Vec<bool>,
}

impl ShadowPipeline {
    pub fn new(ctx: &Context, scene: &GpuScene, plan: &FramePlan) -> Result<Rc<ShadowPipeline>> {
        // Depth bias (--shadow-bias), in vkCmdSetDepthBias units: with reversed depth a
        // caster is pushed away from the light by making its stored depth smaller, hence the
        // negated factors. The default constant is a few units of the format's resolution at
        // the caster's depth, the slope about one texel's depth change on surfaces seen at an
        // angle; with the shader's normal offset they keep the built-in scenes free of acne
        // (docs/shadows.md).
        let shadow = &plan.shadow;
        let (constant, slope, _) = shadow.bias;
        let layout = PipelineLayout::new(
            ctx,
            "shadow layout",
            &[scene.descriptors.layout, scene.material_set.layout],
            size_of::<ShadowPush>() as u32,
        )?;
        let desc = |name, vertex, tessellation, specialization| GraphicsDesc {
            name,
            vertex,
            fragment: None,
            tessellation,
            specialization,
            layout: &layout,
            color_format: None,
            depth_format: conv::format(shadow.depth),
            depth_compare: vk::CompareOp::GREATER,
            blend: Blend::Off,
            depth_write: true,
            depth_bias: Some((-constant, -slope)),
        };
        let vertex = ShaderModule::new("shadow.vert", shaders::SHADOW_VERT)?;
        let no_constants = Specialization::none();
        let pipeline = Pipeline::graphics(ctx, &desc(SHADOW_PIPELINE, &vertex, None, &no_constants))?;
        let displaced = match &shadow.tessellation {
            Some(tessellation) => {
                let vertex = ShaderModule::new("shadow_displaced.vert", shaders::SHADOW_DISPLACED_VERT)?;
                let control = ShaderModule::new("forward.tesc", shaders::FORWARD_TESC)?;
                let evaluation = ShaderModule::new("shadow.tese", shaders::SHADOW_TESE)?;
                let specialization = Specialization::from_pairs(&tessellation.pairs());
                let stages = Some((&control, &evaluation));
                Some(Pipeline::graphics(ctx, &desc(SHADOW_DISPLACED_PIPELINE, &vertex, stages, &specialization))?)
            }
            None => None,
        };
        Ok(Rc::new(ShadowPipeline { layout, pipeline, displaced, displaced_materials: shadow.displaced.clone() }))
    }

    /// The pipeline that draws `material`'s instances.
    fn for_material(&self, material: usize) -> &Pipeline {
        match &self.displaced {
            Some(displaced) if self.displaced_materials.get(material).copied().unwrap_or(false) => displaced,
            _ => &self.pipeline,
        }
    }
}

pub struct ShadowPass {
    pipeline: Rc<ShadowPipeline>,
    light: usize,
    map: usize,
    /// Per scene instance: whether it is drawn (shadow::casters leaves out flat instances
    /// that can shadow nothing from this light).
    casting: Vec<bool>,
}

impl ShadowPass {
    pub fn new(pipeline: Rc<ShadowPipeline>, light: usize, map: usize, casting: Vec<bool>) -> ShadowPass {
        ShadowPass { pipeline, light, map, casting }
    }

    /// The draws this pass makes: each opaque or masked range with the runs of its instances
    /// that cast (an instanced range may hold a flat copy that shadows nothing). Blended
    /// (transparent) surfaces cast no shadow: a shadow map cannot say how much light they
    /// let through, and a full shadow behind glass is the worse error.
    fn drawn<'a>(&'a self, scene: &'a GpuScene) -> impl Iterator<Item = (&'a DrawRange, Range<u32>)> + 'a {
        scene.ranges.iter().filter(|r| !r.blend).flat_map(move |range| {
            let casts = |k: u32| self.casting.get((range.draw_index + k) as usize).copied().unwrap_or(true);
            casting_runs(range.instance_count, casts).into_iter().map(move |run| (range, run))
        })
    }
}

impl Pass for ShadowPass {
    fn kind(&self) -> PassKind {
        PassKind::Shadow { light: self.light, map: self.map }
    }

    fn draws(&self, frame: &FrameResources) -> Vec<DrawRecord> {
        let scene = frame.scene;
        let tiles = frame.shadows.maps.get(self.map).map_or(0, |m| m.views.len());
        let per_tile = self.drawn(scene).map(|(range, run)| DrawRecord {
            instances: run.len() as u32,
            ..DrawRecord::of_range(scene, range, &self.pipeline.for_material(range.material).name)
        });
        let per_tile: Vec<DrawRecord> = per_tile.collect();
        (0..tiles).flat_map(|_| per_tile.iter().cloned()).collect()
    }

    fn record(&self, _step: u32, rec: &Recorder, frame: &FrameResources) {
        let map = &frame.shadows.maps[self.map];
        // A shadow pass exists only for a map of the atlas.
        let Some(atlas) = frame.images.one(Resource::SHADOW_ATLAS) else { return };
        for face in 0..map.views.len() as u32 {
            let (area, view_proj) = ShadowMaps::face_drawing(map, face);
            self.record_tile(rec, frame, atlas, area, &view_proj);
        }
    }
}

impl ShadowPass {
    /// Renders one tile and its guard ring: the render area is what it draws, so the clear
    /// (to 0, reverse-Z's far plane) touches only that.
    fn record_tile(&self, rec: &Recorder, frame: &FrameResources, atlas: &Image, area: vk::Rect2D, view_proj: &Mat4) {
        let scene = frame.scene;
        let layout = &self.pipeline.layout;
        let graphics = vk::PipelineBindPoint::GRAPHICS;
        rec.begin_rendering(area, None, Some(Attachment { image: atlas, load: Load::Clear([0.0; 4]) }));
        rec.bind_set(graphics, layout, SET_SCENE, &scene.descriptors, &[frame.frame_offset]);
        rec.bind_index_buffer(&scene.indices);
        rec.set_faces(vk::CullModeFlags::NONE, vk::FrontFace::COUNTER_CLOCKWISE);
        let (mut bound_pipeline, mut bound_material) = (None, None);
        for (range, run) in self.drawn(scene) {
            let pipeline = self.pipeline.for_material(range.material);
            if bound_pipeline != Some(pipeline.raw) {
                rec.bind_pipeline(pipeline);
                bound_pipeline = Some(pipeline.raw);
            }
            // Only the tessellated pipeline reads the material (its height map and scale).
            if self.pipeline.displaced.is_some() && bound_material != Some(range.material) {
                let offset = [scene.material_offset(range.material)];
                rec.bind_set(graphics, layout, SET_MATERIAL, &scene.material_set, &offset);
                bound_material = Some(range.material);
            }
            let push =
                ShadowPush { view_proj: view_proj.to_cols_array_2d(), draw_index: range.draw_index, pad: [0; 3] };
            rec.push(layout, bytemuck::bytes_of(&push));
            rec.draw_indexed(range.index_count, range.first_index, range.base_vertex, run);
        }
        rec.end_rendering();
    }
}

/// The runs of consecutive instances among `0..count` for which `casts` holds.
fn casting_runs(count: u32, casts: impl Fn(u32) -> bool) -> Vec<Range<u32>> {
    let mut runs: Vec<Range<u32>> = Vec::new();
    for k in (0..count).filter(|&k| casts(k)) {
        match runs.last_mut() {
            Some(run) if run.end == k => run.end += 1,
            _ => runs.push(k..k + 1),
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::casting_runs;

    #[test]
    fn an_instanced_draw_leaves_out_the_copies_that_cast_nothing() {
        let casting = [true, true, false, true, false, false, true];
        let runs = casting_runs(casting.len() as u32, |k| casting[k as usize]);
        assert_eq!(runs, [0..2, 3..4, 6..7]);
        assert!(casting_runs(3, |_| false).is_empty());
        assert_eq!(casting_runs(3, |_| true), vec![0..3_u32]);
    }
}
