//! Runs shaders/shadow_cases.comp: the shadow filters of shaders/include/shadow.glsl (hard,
//! bilinear and PCF, the last two read by gather), one lookup per case, against one tile of a
//! texture of depths the caller chooses, its guard ring included.

use ash::vk;
use blinn::gpu::descriptors::{DescriptorSet, SampledImagesBinding};
use blinn::gpu::{Buffer, Context, ImageUse};
use blinn::gpu_scene::shadow_maps::ATLAS_SAMPLER;
use blinn::gpu_scene::textures::{upload_textures, TextureUpload};
use blinn::plan::textures::image_plan;
use blinn::scene::texture::ImageData;
use blinn::settings::{MipGeneration, Settings, Transcode};
use blinn::shader_interface::BINDING_SHADOW_ATLAS;
use blinn::shaders;
use blinn::Result;
use bytemuck::{Pod, Zeroable};
use gpu_allocator::MemoryLocation;

/// One lookup: where the receiver lands in the tile (in texels), its depth, and the filter
/// (shader_interface's SHADOW_HARD, SHADOW_BILINEAR, SHADOW_PCF3 or SHADOW_PCF5).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ShadowCase {
    pub x: [f32; 2],
    pub depth: f32,
    pub kernel: u32,
}

/// The lit fraction of each case as the GPU computes it, the texture's red channel read as
/// the stored depths (UNORM: code / 255) and the tile the square of `side` texels from
/// `origin`.
pub fn evaluate(
    ctx: &Context,
    depths: &ImageData,
    origin: [u32; 2],
    side: u32,
    cases: &[ShadowCase],
) -> Result<Vec<f32>> {
    if cases.is_empty() {
        return Ok(Vec::new());
    }
    let settings = Settings { mips: MipGeneration::Blit, transcode: Transcode::Rgba8, ..Settings::default() };
    let plan = image_plan(depths, false, false, &settings, &blinn::renderer::device_limits(ctx))?;
    let textures = upload_textures(ctx, &[TextureUpload { plan: &plan, data: depths }])?;
    let texture = &textures.images[0];
    blinn::gpu::blit::build_chain_now(ctx, texture, false, ImageUse::SampledByCompute)?;
    let sampler = blinn::gpu_scene::conv::sampler(ctx, "shadow cases sampler", &ATLAS_SAMPLER)?;
    let input = Buffer::upload(ctx, "shadow cases", bytemuck::cast_slice(cases), vk::BufferUsageFlags::STORAGE_BUFFER)?;
    let output = Buffer::new(
        ctx,
        "shadow results",
        (cases.len() * size_of::<f32>()) as u64,
        vk::BufferUsageFlags::STORAGE_BUFFER,
        MemoryLocation::GpuToCpu,
    )?;
    let set = DescriptorSet::new(
        ctx,
        "shadow cases",
        &super::case_bindings(&input, &output),
        &[SampledImagesBinding {
            binding: BINDING_SHADOW_ATLAS,
            stages: vk::ShaderStageFlags::COMPUTE,
            images: vec![(texture.view(), sampler.raw)],
            storage: false,
        }],
    )?;
    let push = [cases.len() as u32, origin[0], origin[1], side];
    super::dispatch_cases(ctx, "shadow cases", shaders::SHADOW_CASES_COMP, &set, push)?;
    Ok(bytemuck::cast_slice(output.read_bytes()?).to_vec())
}
