//! Runs shaders/ewa_cases.comp: the EWA filter of shaders/include/ewa.glsl (the code behind
//! `--filter ewa`), one lookup per case, against one texture uploaded with its full mip chain
//! exactly as the renderer uploads textures (linear UNORM, levels by GPU blits).

use ash::vk;
use blinn::gpu::descriptors::{DescriptorSet, SampledImagesBinding};
use blinn::gpu::image::mip_count;
use blinn::gpu::{Buffer, Context};
use blinn::gpu_scene::layout::wrap_code;
use blinn::gpu_scene::textures::{upload_textures, TextureUpload};
use blinn::plan::textures::{image_plan, MipSource};
use blinn::scene::texture::{Filter, ImageData, SamplerDesc, Wrap};
use blinn::settings::{MipGeneration, Settings, Transcode};
use blinn::shader_interface::BINDING_CASES_TEXTURE;
use blinn::shaders;
use blinn::{Error, Result};
use bytemuck::{Pod, Zeroable};
use glam::{Vec2, Vec4};
use gpu_allocator::MemoryLocation;

/// One lookup: uv, ddx, ddy in normalized texture coordinates, the wrap modes of s and t.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct EwaCase {
    pub uv: [f32; 2],
    pub ddx: [f32; 2],
    pub ddy: [f32; 2],
    /// EWA_WRAP_* of shader_interface.rs (`wrap_code`).
    pub wrap: [u32; 2],
}

const _: () = assert!(size_of::<EwaCase>() == 32);

impl EwaCase {
    pub fn new(uv: Vec2, ddx: Vec2, ddy: Vec2, wrap: [Wrap; 2]) -> EwaCase {
        EwaCase { uv: uv.into(), ddx: ddx.into(), ddy: ddy.into(), wrap: [wrap_code(wrap[0]), wrap_code(wrap[1])] }
    }
}

/// What one lookup returned, with what it did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EwaResult {
    pub color: Vec4,
    /// texelFetch calls made (at most MAX_EWA_TAPS).
    pub taps: u32,
    /// The finer of the two levels blended (the last level when only the 1x1 level was read).
    pub level: u32,
    /// The level position: floor is `level`, fract the weight of the next coarser level.
    pub lod: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct GpuResult {
    color: [f32; 4],
    info: [u32; 2],
    lod: f32,
    pad: f32,
}

const _: () = assert!(size_of::<GpuResult>() == 32);

/// The filtered colour of each case as the GPU computes it.
pub fn evaluate(ctx: &Context, image: &ImageData, cases: &[EwaCase]) -> Result<Vec<Vec4>> {
    Ok(evaluate_detailed(ctx, image, cases)?.into_iter().map(|r| r.color).collect())
}

/// As `evaluate`, with the tap count and the level of each lookup.
pub fn evaluate_detailed(ctx: &Context, image: &ImageData, cases: &[EwaCase]) -> Result<Vec<EwaResult>> {
    run(ctx, image, cases, Mode::Filter)
}

/// One mip level as the GPU stored it: RGBA in [0, 1], row-major from the top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct StoredLevel {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<Vec4>,
}

/// Every level of `image` after the same upload `evaluate` does, read back texel by texel
/// with texelFetch: the exact data the filter sees (the levels come from the driver's blits).
pub fn stored_levels(ctx: &Context, image: &ImageData) -> Result<Vec<StoredLevel>> {
    let sizes: Vec<(u32, u32)> = (0..mip_count(image.width, image.height))
        .map(|k| ((image.width >> k).max(1), (image.height >> k).max(1)))
        .collect();
    let mut cases = Vec::new();
    for (k, &(w, h)) in sizes.iter().enumerate() {
        for y in 0..h {
            for x in 0..w {
                let texel = [x as f32 + 0.5, y as f32 + 0.5];
                cases.push(EwaCase { uv: texel, ddx: [0.0; 2], ddy: [0.0; 2], wrap: [k as u32, 0] });
            }
        }
    }
    let mut texels = run(ctx, image, &cases, Mode::Fetch)?.into_iter().map(|r| r.color);
    Ok(sizes
        .iter()
        .map(|&(width, height)| StoredLevel {
            width,
            height,
            texels: texels.by_ref().take((width * height) as usize).collect(),
        })
        .collect())
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Mode {
    Filter = 0,
    Fetch = 1,
}

fn run(ctx: &Context, image: &ImageData, cases: &[EwaCase], mode: Mode) -> Result<Vec<EwaResult>> {
    if cases.is_empty() {
        return Ok(Vec::new());
    }
    let settings = Settings { mips: MipGeneration::Blit, transcode: Transcode::Rgba8, ..Settings::default() };
    let plan = image_plan(image, false, true, &settings, &blinn::renderer::device_limits(ctx))?;
    let textures = upload_textures(ctx, &[TextureUpload { plan: &plan, data: image }])?;
    let texture = &textures.images[0];
    let blitted = plan.mips == MipSource::Blit;
    blinn::gpu::blit::build_chain_now(ctx, texture, blitted, blinn::gpu::ImageUse::SampledByCompute)?;
    if texture.mip_levels() != mip_count(image.width, image.height) {
        return Err(Error::Unsupported(format!(
            "the EWA kernel needs a full mip chain; {} has {} of {} levels (no linear blits for RGBA8?)",
            image.name,
            texture.mip_levels(),
            mip_count(image.width, image.height)
        )));
    }
    // The kernel reads texels with texelFetch; the sampler's filter and wrap are unused.
    let sampler = blinn::gpu_scene::conv::sampler(
        ctx,
        "ewa cases sampler",
        &SamplerDesc {
            wrap_s: Wrap::ClampToEdge,
            wrap_t: Wrap::ClampToEdge,
            mag: Filter::Nearest,
            min: Filter::Nearest,
            mipmap: Some(Filter::Nearest),
            max_anisotropy: 1,
        },
    )?;
    let input = Buffer::upload(ctx, "ewa cases", bytemuck::cast_slice(cases), vk::BufferUsageFlags::STORAGE_BUFFER)?;
    let output = Buffer::new(
        ctx,
        "ewa results",
        (cases.len() * size_of::<GpuResult>()) as u64,
        vk::BufferUsageFlags::STORAGE_BUFFER,
        MemoryLocation::GpuToCpu,
    )?;
    let stage = vk::ShaderStageFlags::COMPUTE;
    let set = DescriptorSet::new(
        ctx,
        "ewa cases",
        &super::case_bindings(&input, &output),
        &[SampledImagesBinding {
            binding: BINDING_CASES_TEXTURE,
            stages: stage,
            images: vec![(texture.view(), sampler.raw)],
            storage: false,
        }],
    )?;
    // build_chain_now's submission was waited on and left the image sampled by compute
    // shaders, so the compute reads need no image barrier.
    let count = cases.len() as u32;
    super::dispatch_cases(ctx, "ewa cases", shaders::EWA_CASES_COMP, &set, [count, mode as u32, 0, 0])?;
    let results: &[GpuResult] = bytemuck::cast_slice(output.read_bytes()?);
    Ok(results
        .iter()
        .map(|r| EwaResult { color: Vec4::from_array(r.color), taps: r.info[0], level: r.info[1], lod: r.lod })
        .collect())
}
