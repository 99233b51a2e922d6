//! Baking solid textures into volumes on the GPU (shaders/solid_bake.comp): per material, an
//! N x N x N RGBA16F image of (t, dt/dp) over the object-space box its instances' meshes span,
//! one compute dispatch. The solid bake pass runs once (`--solid baked N`); `bake_now` bakes
//! one material in a submission of its own.

use super::pass::{FrameResources, Pass};
use crate::error::{Error, Result};
use crate::gpu::descriptors::{BufferBinding, DescriptorSet, SampledImagesBinding};
use crate::gpu::image::Image;
use crate::gpu::pipeline::{Pipeline, PipelineLayout, Specialization};
use crate::gpu::recording::Recorder;
use crate::gpu::shader::ShaderModule;
use crate::gpu::{BarrierBatch, Buffer, Context, ImageUse};
use crate::gpu_scene::layout::GpuMaterial;
use crate::plan::resources::{Format, ImageSpec, Shape, Usage};
use crate::plan::PassKind;
use crate::scene::{Material, Scene};
use crate::shader_interface::{BINDING_BAKE_PARAMS, BINDING_BAKE_VOLUME, SET_COMPUTE};
use crate::shaders;
use ash::vk;
use bytemuck::{Pod, Zeroable};
use glam::Vec3;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct BakeParams {
    material: GpuMaterial,
    box_min: [f32; 4],
    box_size: [f32; 4],
    permutation: [[u32; 4]; 16],
}

/// A baked volume and the object-space box it covers.
pub struct BakedSolid {
    pub image: Image,
    pub box_min: Vec3,
    pub box_size: Vec3,
}

/// The object-space box that material `m`'s instances' meshes span (a unit box around the
/// origin when none has a vertex), grown by a thousandth so that no surface point sits on
/// its faces, and its size (at least 1e-6 on every axis, for a flat mesh).
pub fn bake_box(scene: &Scene, m: usize) -> (Vec3, Vec3) {
    let points = scene.instances.iter().filter(|i| i.material == m).flat_map(|i| scene.meshes[i.mesh].positions.iter());
    let (lo, hi) = points.fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    if !(lo.is_finite() && hi.is_finite()) {
        return (Vec3::splat(-1.0), Vec3::splat(2.0));
    }
    let margin = (hi - lo).max_element().max(1e-6) * 1e-3;
    let (lo, hi) = (lo - margin, hi + margin);
    (lo, (hi - lo).max(Vec3::splat(1e-6)))
}

/// One material's bake: its parameters and the set that binds them with its volume.
struct Job {
    _uniform: Buffer,
    set: DescriptorSet,
    n: u32,
}

fn job(ctx: &Context, material: &Material, (corner, size): (Vec3, Vec3), image: &Image) -> Result<Job> {
    if material.solid.is_none() || !(corner.is_finite() && size.is_finite()) {
        return Err(Error::Unsupported(format!(
            "baking material '{}': it needs a solid texture and a finite box",
            material.name
        )));
    }
    let params = BakeParams {
        material: GpuMaterial::new(material, &[]),
        box_min: corner.extend(0.0).to_array(),
        box_size: size.extend(0.0).to_array(),
        permutation: crate::scene::noise_table::packed_words(),
    };
    let uniform =
        Buffer::upload(ctx, "bake parameters", bytemuck::bytes_of(&params), vk::BufferUsageFlags::UNIFORM_BUFFER)?;
    let set = DescriptorSet::new(
        ctx,
        &format!("solid bake: {}", material.name),
        &[BufferBinding {
            binding: BINDING_BAKE_PARAMS,
            kind: vk::DescriptorType::UNIFORM_BUFFER,
            stages: vk::ShaderStageFlags::COMPUTE,
            buffer: &uniform,
            range: vk::WHOLE_SIZE,
        }],
        &[SampledImagesBinding {
            binding: BINDING_BAKE_VOLUME,
            stages: vk::ShaderStageFlags::COMPUTE,
            images: vec![(image.view(), vk::Sampler::null())],
            storage: true,
        }],
    )?;
    Ok(Job { _uniform: uniform, set, n: image.extent().width })
}

/// The once pass of `--solid baked N`: every baked material's volume, one dispatch each.
pub struct SolidBakePass {
    jobs: Vec<Job>,
    layout: PipelineLayout,
    pipeline: Pipeline,
}

impl SolidBakePass {
    /// `baked`: per volume of `volumes` (in order), its material and box.
    pub fn new(ctx: &Context, baked: &[(&Material, (Vec3, Vec3))], volumes: &[Image]) -> Result<SolidBakePass> {
        let jobs: Vec<Job> =
            baked.iter().zip(volumes).map(|((m, bounds), image)| job(ctx, m, *bounds, image)).collect::<Result<_>>()?;
        let Some(first) = jobs.first() else {
            return Err(Error::Unsupported("the solid bake pass needs a baked material".into()));
        };
        // Every job's set has the same bindings, so one pipeline layout serves them all.
        let layout = PipelineLayout::new(ctx, "solid bake layout", &[first.set.layout], 0)?;
        let module = ShaderModule::new("solid_bake.comp", shaders::SOLID_BAKE_COMP)?;
        let pipeline = Pipeline::compute(ctx, "solid bake", &module, &layout, &Specialization::none())?;
        Ok(SolidBakePass { jobs, layout, pipeline })
    }

    fn record_jobs(&self, rec: &Recorder) {
        // The volumes are written in GENERAL (the executor's barrier, or bake_now's).
        for job in &self.jobs {
            let groups = job.n.div_ceil(4);
            rec.compute((&self.pipeline, &self.layout), (SET_COMPUTE, &job.set, &[]), &[], [groups; 3]);
        }
    }
}

impl Pass for SolidBakePass {
    fn kind(&self) -> PassKind {
        PassKind::SolidBake
    }

    fn record(&self, _step: u32, rec: &Recorder, _frame: &FrameResources) {
        self.record_jobs(rec);
    }
}

/// Bakes `material`'s solid texture over the box `min..max` into an n^3 volume in a
/// submission of its own, and leaves it in use `then`.
pub fn bake_now(
    ctx: &Context,
    material: &Material,
    (min, max): (Vec3, Vec3),
    n: u32,
    then: ImageUse,
) -> Result<BakedSolid> {
    if n == 0 {
        return Err(Error::Unsupported(format!("baking material '{}': a size of at least 1", material.name)));
    }
    // The volume the plan describes for a baked material (plan::solid), read as the frame's is.
    let usage = Usage::STORAGE | Usage::SAMPLED | Usage::TRANSFER_SRC;
    let name = format!("{} baked solid ({n}^3)", material.name);
    let spec = ImageSpec { usage, ..ImageSpec::new(name, Format::Rgba16F, (n, n), Shape::Volume { depth: n }) };
    let image = crate::gpu_scene::conv::image(ctx, &spec)?;
    let size = (max - min).max(Vec3::splat(1e-30));
    let pass = SolidBakePass::new(ctx, &[(material, (min, size))], std::slice::from_ref(&image))?;
    ctx.submit_and_wait("solid bake", |cmd| {
        let mut batch = BarrierBatch::default();
        batch.use_image(&image, ImageUse::StorageCompute, true);
        batch.record(ctx, cmd);
        // SAFETY: `cmd` is recording, and the pass and the image outlive the submission,
        // which is waited on.
        pass.record_jobs(&unsafe { Recorder::new(ctx, cmd) });
        let mut batch = BarrierBatch::default();
        batch.use_image(&image, then, false);
        batch.record(ctx, cmd);
        Ok(())
    })?;
    Ok(BakedSolid { image, box_min: min, box_size: size })
}
