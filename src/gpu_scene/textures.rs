//! Texture upload: RGBA8 pixels into a sampled image. A mip chain is built on the GPU by the
//! mip pass's successive linear blits (passes::mips; sRGB images are filtered in linear
//! space, as vkCmdBlitImage does for sRGB formats), or, where the format cannot be blitted
//! with linear filtering or when asked to, on the CPU (`scene::mips`), every level then
//! copied from the staging buffer. A KTX2 image brings its own levels, which are copied as
//! they are (transcoded to BC7 where the device samples it, else as RGBA8).

use crate::error::{Error, Result};
use crate::gpu::context::Context;
use crate::gpu::image::{mip_count, Image, ImageDesc, ImageShape};
use crate::gpu::upload::{upload_levels, LevelsUpload, TexelBlocks};
use crate::scene::mips;
use crate::scene::texture::ImageData;
use crate::settings::{MipGeneration, Transcode};
use ash::vk;

/// One image to upload.
pub struct TextureUpload<'a> {
    pub name: String,
    pub data: &'a ImageData,
    pub srgb: bool,
    pub mipmapped: bool,
}

pub fn format_for(srgb: bool) -> vk::Format {
    if srgb {
        vk::Format::R8G8B8A8_SRGB
    } else {
        vk::Format::R8G8B8A8_UNORM
    }
}

/// Where an image's levels below the base come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum MipSource {
    /// One level only.
    None,
    /// A chain of linear blits on the GPU.
    Blit,
    /// Computed by `scene::mips` and copied with the base level.
    Cpu,
    /// The file's own levels (a KTX2's), copied as they are.
    Own,
}

/// The uploaded images, which of them a mip pass still has to build the chain of by blits,
/// the GPU time of the copies, and the wall time of the chains built on the CPU (None where
/// none was).
pub struct UploadedTextures {
    pub images: Vec<Image>,
    pub blit_chain: Vec<bool>,
    pub gpu_ms: Option<f64>,
    pub mips_cpu_ms: Option<f64>,
}

/// What one image becomes on the GPU: its format, its levels, and the bytes to copy.
struct Prepared {
    format: vk::Format,
    blocks: TexelBlocks,
    source: MipSource,
    /// Levels the image is made with, and how many of them are copied.
    mip_levels: u32,
    copied_levels: u32,
    bytes: Vec<u8>,
    /// Wall time of the CPU mip chain (MipSource::Cpu only).
    mips_cpu_ms: Option<f64>,
}

/// Uploads every texture in one submission: level 0, or every level where the chain is
/// built on the CPU or comes with the file. `generation` picks how chains are built; the CPU
/// is used regardless where the format lacks linear blits. The blits themselves are
/// passes::mips. `transcode` picks BC7 or RGBA8 for KTX2 images.
pub fn upload_textures(
    ctx: &Context,
    uploads: &[TextureUpload],
    generation: MipGeneration,
    transcode: Transcode,
) -> Result<UploadedTextures> {
    let mut images = Vec::with_capacity(uploads.len());
    let mut prepared = Vec::with_capacity(uploads.len());
    for up in uploads {
        let (w, h) = (up.data.width, up.data.height);
        if up.data.rgba8.len() != (w as usize) * (h as usize) * 4 || w == 0 || h == 0 {
            return Err(Error::Unsupported(format!("texture {}: {w}x{h} does not match its pixels", up.name)));
        }
        let p = prepare(ctx, up, generation, transcode)?;
        let image = Image::new(
            ctx,
            &ImageDesc {
                name: &up.name,
                format: p.format,
                width: w,
                height: h,
                usage: vk::ImageUsageFlags::SAMPLED
                    | vk::ImageUsageFlags::TRANSFER_DST
                    | vk::ImageUsageFlags::TRANSFER_SRC,
                mip_levels: p.mip_levels,
                shape: ImageShape::Flat,
            },
        )?;
        images.push(image);
        prepared.push(p);
    }
    let level_uploads: Vec<LevelsUpload> = images
        .iter()
        .zip(&prepared)
        .map(|(image, p)| LevelsUpload { image, levels: p.copied_levels, bytes: &p.bytes, blocks: p.blocks })
        .collect();
    let gpu_ms = upload_levels(ctx, "texture upload", &level_uploads)?;
    let blit_chain = prepared.iter().map(|p| p.source == MipSource::Blit).collect();
    let cpu_chains: Vec<f64> = prepared.iter().filter_map(|p| p.mips_cpu_ms).collect();
    let mips_cpu_ms = (!cpu_chains.is_empty()).then(|| cpu_chains.iter().sum());
    Ok(UploadedTextures { images, blit_chain, gpu_ms, mips_cpu_ms })
}

fn prepare(ctx: &Context, up: &TextureUpload, generation: MipGeneration, transcode: Transcode) -> Result<Prepared> {
    let data = up.data;
    let rgba8 = format_for(up.srgb);
    let source = mip_source(ctx, up, generation, rgba8);
    let (mip_levels, copied_levels) = match source {
        MipSource::None => (1, 1),
        MipSource::Own => (data.own_levels(), data.own_levels()),
        MipSource::Blit => (mip_count(data.width, data.height), 1),
        MipSource::Cpu => (mip_count(data.width, data.height), mip_count(data.width, data.height)),
    };
    let bc7 = bc7_format(up.srgb);
    let use_bc7 = match (&data.basis, transcode) {
        (None, _) | (_, Transcode::Rgba8) => false,
        (Some(_), Transcode::Auto) => matches!(source, MipSource::None | MipSource::Own) && samples_linearly(ctx, bc7),
        (Some(_), Transcode::Bc7) => {
            if !samples_linearly(ctx, bc7) {
                return Err(Error::Usage(format!(
                    "--transcode bc7: this device cannot sample {bc7:?} with linear filtering (texture {}); \
                     use --transcode auto or rgba8",
                    up.name
                )));
            }
            if matches!(source, MipSource::Blit | MipSource::Cpu) {
                return Err(Error::Usage(format!(
                    "--transcode bc7: texture {} is minified, and its KTX2 carries no mip levels to use, so \
                     blinn has to build a chain, which it does from RGBA8; use --transcode auto or rgba8",
                    up.name
                )));
            }
            true
        }
    };
    if let (true, Some(basis)) = (use_bc7, &data.basis) {
        let levels = crate::scene::basis::transcode_bc7(basis).map_err(|e| Error::bad_input(&data.name, e))?;
        let bytes = levels.into_iter().take(copied_levels as usize).flatten().collect();
        return Ok(Prepared {
            format: bc7,
            blocks: TexelBlocks::of(bc7),
            source,
            mip_levels,
            copied_levels,
            bytes,
            mips_cpu_ms: None,
        });
    }
    let mut bytes = data.rgba8.clone();
    let mut mips_cpu_ms = None;
    match source {
        MipSource::Cpu => {
            let start = std::time::Instant::now();
            let levels = mips::generate(data, up.srgb);
            bytes.reserve_exact(levels.iter().map(|l| l.rgba8.len()).sum());
            levels.iter().for_each(|l| bytes.extend_from_slice(&l.rgba8));
            mips_cpu_ms = Some(start.elapsed().as_secs_f64() * 1e3);
        }
        MipSource::Own => data.own_mips.iter().for_each(|l| bytes.extend_from_slice(&l.rgba8)),
        MipSource::None | MipSource::Blit => {}
    }
    Ok(Prepared {
        format: rgba8,
        blocks: TexelBlocks::of(rgba8),
        source,
        mip_levels,
        copied_levels,
        bytes,
        mips_cpu_ms,
    })
}

fn bc7_format(srgb: bool) -> vk::Format {
    if srgb {
        vk::Format::BC7_SRGB_BLOCK
    } else {
        vk::Format::BC7_UNORM_BLOCK
    }
}

fn mip_source(ctx: &Context, up: &TextureUpload, generation: MipGeneration, format: vk::Format) -> MipSource {
    let generation = match generation {
        MipGeneration::Auto if ctx.info().kind == crate::gpu::device_select::DeviceKind::Cpu => MipGeneration::Cpu,
        MipGeneration::Auto => MipGeneration::Blit,
        chosen => chosen,
    };
    match (up.mipmapped && mip_count(up.data.width, up.data.height) > 1, generation) {
        (false, _) => MipSource::None,
        (true, _) if up.data.own_levels() > 1 => MipSource::Own,
        (true, MipGeneration::Cpu) => MipSource::Cpu,
        (true, MipGeneration::Blit) if supports_linear_blit(ctx, format) => MipSource::Blit,
        (true, MipGeneration::Blit | MipGeneration::Auto) => MipSource::Cpu,
    }
}

fn format_features(ctx: &Context, format: vk::Format) -> vk::FormatFeatureFlags {
    // SAFETY: plain query on the context's physical device.
    let props = unsafe { ctx.instance().get_physical_device_format_properties(ctx.physical_device(), format) };
    props.optimal_tiling_features
}

pub(crate) fn supports_linear_blit(ctx: &Context, format: vk::Format) -> bool {
    let needed = vk::FormatFeatureFlags::BLIT_SRC
        | vk::FormatFeatureFlags::BLIT_DST
        | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR;
    format_features(ctx, format).contains(needed)
}

/// Whether the device samples `format` with linear filtering.
fn samples_linearly(ctx: &Context, format: vk::Format) -> bool {
    let needed = vk::FormatFeatureFlags::SAMPLED_IMAGE | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR;
    format_features(ctx, format).contains(needed)
}

/// A RGBA16F image, plain or cube, and linear RGBA half floats uploaded into it (every
/// layer of a level, layer after layer, level after level). `levels`: how many levels the
/// texels hold. With one, the image has room for a full chain, which is a mip pass's; with
/// more (a KTX2's own), the image has exactly those. `storage`: without texels, a compute
/// shader writes it (the cube a lat-long map is converted into).
pub fn half_float_image(
    ctx: &Context,
    name: &str,
    side: (u32, u32),
    cube: bool,
    texels: Option<&[half::f16]>,
    levels: u32,
) -> Result<Image> {
    // Vulkan reads texels in the host's byte order, which is the slice's own.
    let bytes = texels.map(bytemuck::cast_slice::<half::f16, u8>);
    rgba_image(ctx, name, (side, cube), vk::Format::R16G16B16A16_SFLOAT, bytes, levels)
}

/// half_float_image's image in `format`, a four-channel format of one texel per block
/// (RGBA16F, or R8G8B8A8 for an environment's own 8-bit codes), its levels' bytes uploaded.
pub fn rgba_image(
    ctx: &Context,
    name: &str,
    (side, cube): ((u32, u32), bool),
    format: vk::Format,
    bytes: Option<&[u8]>,
    levels: u32,
) -> Result<Image> {
    let (w, h) = side;
    let layers: usize = if cube { 6 } else { 1 };
    let blocks = TexelBlocks::of(format);
    let level_bytes = |l: u32| ((w >> l).max(1) as usize) * ((h >> l).max(1) as usize) * blocks.bytes as usize * layers;
    let want: usize = (0..levels).map(level_bytes).sum();
    if bytes.is_some_and(|b| b.len() != want) || w == 0 || h == 0 || levels == 0 || levels > mip_count(w, h) {
        return Err(Error::Unsupported(format!(
            "{name}: {w}x{h}x{layers} in {levels} level(s) does not match its texels"
        )));
    }
    let storage = if bytes.is_none() { vk::ImageUsageFlags::STORAGE } else { vk::ImageUsageFlags::empty() };
    let image = Image::new(
        ctx,
        &ImageDesc {
            name,
            format,
            width: w,
            height: h,
            usage: vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::TRANSFER_DST
                | vk::ImageUsageFlags::TRANSFER_SRC
                | storage,
            mip_levels: if levels > 1 { levels } else { mip_count(w, h) },
            shape: if cube { ImageShape::Cube } else { ImageShape::Flat },
        },
    )?;
    if let Some(bytes) = bytes {
        let upload = LevelsUpload { image: &image, levels, bytes, blocks };
        upload_levels(ctx, &format!("{name} upload"), &[upload])?;
    }
    Ok(image)
}
