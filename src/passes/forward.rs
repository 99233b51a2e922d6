//! The forward pass: dynamic rendering into the HDR target with reverse-Z D32 depth, back-face
//! culling, one draw per mesh instance, Blinn-Phong at the chosen shading frequency. The same
//! draws, with pipelines specialised to write geometric normals, are `--ao ssao`'s pre-pass.

use super::pass::{DrawRecord, FrameResources, Pass};
use super::variants::{ForwardFragVariant, ForwardVertVariant, TextureVariant, VariantKey};
use crate::error::Result;
use crate::gpu::pipeline::{Blend, GraphicsDesc, Pipeline, PipelineLayout, Specialization};
use crate::gpu::recording::{self, Attachment, Load, Recorder};
use crate::gpu::shader::ShaderModule;
use crate::gpu::Context;
use crate::gpu_scene::layout::PushConstants;
use crate::gpu_scene::{DrawRange, GpuScene};
use crate::plan::features::EnvRead;
use crate::plan::resources::Resource;
use crate::plan::{FramePlan, PassKind};
use crate::shader_interface::{SET_MATERIAL, SET_SCENE};
use ash::vk;

/// Which pass a ForwardPass records.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForwardRole {
    /// Shades into the HDR target.
    Shade,
    /// `--ao ssao`'s pre-pass: depth and geometric normals of the opaque draws.
    AoPrepass,
}
/// The default background (scene::DEFAULT_BACKGROUND; a scene's own is Scene::background).
pub const CLEAR_COLOR: [f32; 4] = crate::scene::DEFAULT_BACKGROUND;

pub struct ForwardPass {
    role: ForwardRole,
    /// Flat shading and the barycentric view draw non-indexed and pull whole triangles.
    pulls_triangles: bool,
    layout: PipelineLayout,
    /// One per plan::features::ForwardVariant, in its order.
    pipelines: Vec<Pipeline>,
    /// The pipeline of each scene material (0 for materials no instance uses).
    material_pipeline: Vec<usize>,
    /// The skybox pass filled the target first: load it instead of clearing.
    over_skybox: bool,
    /// The scene's background, linear RGB, alpha 0.
    clear_colour: [f32; 4],
    /// A depth buffer is attached (plan::features::forward_needs_depth; always in the pre-pass).
    depth: bool,
}

impl ForwardPass {
    /// One pipeline per variant, as the plan decided it (plan::forward::ForwardPlan): the
    /// shader variant matches the scene's bindings, and each variant's constants keep only
    /// the code its materials need. `targets` are the colour target's and the depth buffer's
    /// formats (the pre-pass's normals, for the pre-pass).
    pub fn new(
        ctx: &Context,
        plan: &FramePlan,
        scene: &GpuScene,
        (role, color_format, depth_format): (ForwardRole, vk::Format, vk::Format),
    ) -> Result<ForwardPass> {
        let bindings = &plan.bindings;
        let forward = &plan.forward;
        let prepass = role == ForwardRole::AoPrepass;
        let depth = prepass || bindings.forward_depth;
        let layout = PipelineLayout::new(
            ctx,
            "forward layout",
            &[scene.descriptors.layout, scene.material_set.layout],
            size_of::<PushConstants>() as u32,
        )?;
        // The pre-pass declares only the bindings it reads: the textures (a displaced
        // material's height map), not the shadow atlas, the environment or the AO it feeds.
        let vertex_variant =
            ForwardVertVariant { shadow_atlas: bindings.shadow_atlas && !prepass, lights: plan.facts.light_count > 0 };
        let vertex = ShaderModule::new("forward.vert", vertex_variant.spirv())?;
        let fragment_variant = ForwardFragVariant {
            shadow_atlas: bindings.shadow_atlas && !prepass,
            textures: TextureVariant::of(bindings.textures, forward.ewa),
            env: if prepass { EnvRead::None } else { bindings.forward_env },
            solid_volumes: bindings.solid_volumes > 0 && !prepass,
            ssao: bindings.ssao && !prepass,
        };
        let fragment = ShaderModule::new("forward.frag", fragment_variant.spirv())?;
        // The tessellation stages, where the plan has a displaced material.
        let tessellation = if forward.tessellated {
            Some((
                ShaderModule::new("forward.tesc", crate::shaders::FORWARD_TESC)?,
                ShaderModule::new("forward.tese", crate::shaders::FORWARD_TESE)?,
            ))
        } else {
            None
        };
        let mut pipelines = Vec::with_capacity(plan.variants.len());
        let mut material_pipeline = vec![0; plan.facts.material_count];
        for (index, ((variant, name), constants)) in
            plan.variants.iter().zip(&forward.names).zip(&forward.constants).enumerate()
        {
            let constants = if prepass { constants.for_ao_prepass() } else { *constants };
            let specialization = Specialization::from_pairs(&constants.pairs());
            let name = match role {
                ForwardRole::Shade => name.clone(),
                ForwardRole::AoPrepass => format!("ao pre-pass: {name}"),
            };
            pipelines.push(Pipeline::graphics(
                ctx,
                &GraphicsDesc {
                    name: &name,
                    vertex: &vertex,
                    fragment: Some(&fragment),
                    tessellation: tessellation.as_ref().filter(|_| variant.features.displaced).map(|(c, e)| (c, e)),
                    specialization: &specialization,
                    layout: &layout,
                    color_format: Some(color_format),
                    depth_format: if depth { depth_format } else { vk::Format::UNDEFINED },
                    depth_bias: None,
                    // Reverse-Z: nearer is larger.
                    depth_compare: if depth { vk::CompareOp::GREATER } else { vk::CompareOp::ALWAYS },
                    blend: if variant.blend && !prepass { Blend::Alpha } else { Blend::Off },
                    depth_write: true,
                },
            )?);
            for &m in &variant.materials {
                material_pipeline[m] = index;
            }
        }
        Ok(ForwardPass {
            role,
            pulls_triangles: forward.pulls_triangles,
            layout,
            pipelines,
            material_pipeline,
            over_skybox: bindings.skybox_env != EnvRead::None && !bindings.sky_after_geometry,
            clear_colour: scene.clear_colour,
            depth,
        })
    }

    /// One draw: its pipeline and material bound where they change, its cull mode and front
    /// face, its push constants.
    fn record_draw(&self, rec: &Recorder, scene: &GpuScene, range: &DrawRange, bound: &mut Bound) {
        let Some(pipeline) = self.material_pipeline.get(range.material).and_then(|&p| self.pipelines.get(p)) else {
            return;
        };
        // Blended surfaces occlude nothing in the AO: the pre-pass draws the opaque ones.
        if self.role == ForwardRole::AoPrepass && range.blend {
            return;
        }
        let push = PushConstants {
            draw_index: range.draw_index,
            first_index: range.first_index,
            base_vertex: range.base_vertex,
            pad: 0,
        };
        if bound.pipeline != Some(pipeline.raw) {
            rec.bind_pipeline(pipeline);
            bound.pipeline = Some(pipeline.raw);
        }
        if bound.material != Some(range.material) {
            let offset = [scene.material_offset(range.material)];
            rec.bind_set(vk::PipelineBindPoint::GRAPHICS, &self.layout, SET_MATERIAL, &scene.material_set, &offset);
            bound.material = Some(range.material);
        }
        let (cull, front) = range.faces();
        rec.set_faces(cull, front);
        rec.push(&self.layout, bytemuck::bytes_of(&push));
        if self.pulls_triangles {
            // The vertex shader fetches whole triangles itself: a non-indexed draw.
            rec.draw_instances(range.index_count, 0..range.instance_count);
        } else {
            rec.draw_indexed(range.index_count, range.first_index, range.base_vertex, 0..range.instance_count);
        }
    }

    /// The names of the pipelines built, in variant order.
    pub fn pipeline_names(&self) -> Vec<&str> {
        self.pipelines.iter().map(|p| p.name.as_str()).collect()
    }
}

impl Pass for ForwardPass {
    fn kind(&self) -> PassKind {
        match self.role {
            ForwardRole::Shade => PassKind::Forward,
            ForwardRole::AoPrepass => PassKind::AoPrepass,
        }
    }

    fn draws(&self, frame: &FrameResources) -> Vec<DrawRecord> {
        let scene = frame.scene;
        scene
            .ranges
            .iter()
            .filter(|range| self.role == ForwardRole::Shade || !range.blend)
            .filter_map(|range| {
                let pipeline = self.pipelines.get(*self.material_pipeline.get(range.material)?)?;
                Some(DrawRecord {
                    indexed: !self.pulls_triangles,
                    ..DrawRecord::of_range(scene, range, &pipeline.name)
                })
            })
            .collect()
    }

    fn record(&self, _step: u32, rec: &Recorder, frame: &FrameResources) {
        let prepass = self.role == ForwardRole::AoPrepass;
        let colour = match frame.images.one(Resource::AO_NORMALS) {
            Some(normals) if prepass => normals,
            _ => frame.images.colour(),
        };
        // The pre-pass clears to alpha 0: no geometry there.
        let load = match (prepass, self.over_skybox) {
            (true, _) => Load::Clear([0.0; 4]),
            (false, true) => Load::Keep,
            (false, false) => Load::Clear(self.clear_colour),
        };
        // Cleared to 0, the far plane of reverse-Z; kept: the AO reads the pre-pass's, the
        // volume pass forward's, and captures both.
        let depth = frame.images.one(Resource::DEPTH).filter(|_| self.depth);
        let depth = depth.map(|image| Attachment { image, load: Load::Clear([0.0; 4]) });
        rec.begin_rendering(recording::whole(colour), Some(Attachment { image: colour, load }), depth);
        let scene = frame.scene;
        rec.bind_set(
            vk::PipelineBindPoint::GRAPHICS,
            &self.layout,
            SET_SCENE,
            &scene.descriptors,
            &[frame.frame_offset],
        );
        rec.bind_index_buffer(&scene.indices);
        // The ranges come opaque first, then blended back to front (see GpuScene).
        let mut bound = Bound::default();
        for range in &scene.ranges {
            self.record_draw(rec, scene, range, &mut bound);
        }
        rec.end_rendering();
    }
}

/// What the draws before bound, so that a draw rebinds only what changes.
#[derive(Default)]
struct Bound {
    pipeline: Option<vk::Pipeline>,
    material: Option<usize>,
}
