//! Baking a solid texture into a volume on the GPU (shaders/solid_bake.comp): an N x N x N
//! RGBA16F image of (t, dt/dp) over an object-space box, one compute dispatch. `bake_now` runs
//! it in a submission of its own; sampling the baked volume in the forward pass is not built
//! yet (docs/solid.md).

use crate::error::{Error, Result};
use crate::gpu::descriptors::{BufferBinding, DescriptorSet, SampledImagesBinding};
use crate::gpu::image::{Image, ImageDesc, ImageShape};
use crate::gpu::pipeline::{Pipeline, PipelineLayout, Specialization};
use crate::gpu::shader::ShaderModule;
use crate::gpu::{BarrierBatch, Buffer, Context, ImageUse};
use crate::gpu_scene::layout::GpuMaterial;
use crate::scene::Material;
use crate::shader_interface::{BINDING_BAKE_PARAMS, BINDING_BAKE_VOLUME, SET_COMPUTE};
use crate::shaders;
use ash::vk;
use bytemuck::{Pod, Zeroable};
use glam::Vec3;

/// The format of a baked volume: t and its three derivatives, half floats.
pub const BAKED_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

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

/// Bakes `material`'s solid texture over the box `min..max` into an n^3 volume, and leaves it
/// in use `then`.
pub fn bake_now(
    ctx: &Context,
    material: &Material,
    (min, max): (Vec3, Vec3),
    n: u32,
    then: ImageUse,
) -> Result<BakedSolid> {
    if material.solid.is_none() || n == 0 || !(min.is_finite() && max.is_finite()) {
        return Err(Error::Unsupported(format!(
            "baking material '{}': it needs a solid texture, a size of at least 1 and a finite box",
            material.name
        )));
    }
    let image = Image::new(
        ctx,
        &ImageDesc {
            name: &format!("{} baked solid ({n}^3)", material.name),
            format: BAKED_FORMAT,
            width: n,
            height: n,
            usage: vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_SRC,
            mip_levels: 1,
            shape: ImageShape::Volume { depth: n },
        },
    )?;
    let size = (max - min).max(Vec3::splat(1e-30));
    let params = BakeParams {
        material: GpuMaterial::new(material, &[]),
        box_min: min.extend(0.0).to_array(),
        box_size: size.extend(0.0).to_array(),
        permutation: crate::scene::noise_table::packed_words(),
    };
    let uniform =
        Buffer::upload(ctx, "bake parameters", bytemuck::bytes_of(&params), vk::BufferUsageFlags::UNIFORM_BUFFER)?;
    let set = DescriptorSet::new(
        ctx,
        "solid bake",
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
    let layout = PipelineLayout::new(ctx, "solid bake layout", &[set.layout], 0)?;
    let module = ShaderModule::new(ctx, "solid_bake.comp", shaders::SOLID_BAKE_COMP)?;
    let pipeline = Pipeline::compute(ctx, "solid bake", &module, &layout, &Specialization::none())?;
    ctx.submit_and_wait("solid bake", |cmd| {
        let mut batch = BarrierBatch::default();
        batch.use_image(&image, ImageUse::StorageCompute, true);
        batch.record(ctx, cmd);
        let groups = n.div_ceil(4);
        // SAFETY: every object outlives the submission, which is waited on; the volume is in
        // GENERAL for the storage writes after the batch.
        unsafe {
            let device = ctx.device();
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, pipeline.raw);
            device.cmd_bind_descriptor_sets(
                cmd,
                vk::PipelineBindPoint::COMPUTE,
                layout.raw,
                SET_COMPUTE,
                &[set.set],
                &[],
            );
            device.cmd_dispatch(cmd, groups, groups, groups);
        }
        let mut batch = BarrierBatch::default();
        batch.use_image(&image, then, false);
        batch.record(ctx, cmd);
        Ok(())
    })?;
    Ok(BakedSolid { image, box_min: min, box_size: size })
}
