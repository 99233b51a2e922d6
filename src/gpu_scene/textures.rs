//! Texture upload: RGBA8 pixels into a sampled image. A mip chain is built on the GPU by the
//! mip pass's successive linear blits (passes::mips; sRGB images are filtered in linear
//! space, as vkCmdBlitImage does for sRGB formats), or, where the format cannot be blitted
//! with linear filtering or when asked to, on the CPU (`scene::mips`), every level then
//! copied from the staging buffer.

use crate::error::{Error, Result};
use crate::gpu::context::Context;
use crate::gpu::image::{mip_count, Image, ImageDesc};
use crate::gpu::upload::{upload_levels, LevelsUpload};
use crate::scene::mips;
use crate::scene::texture::ImageData;
use crate::settings::MipGeneration;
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
}

/// The uploaded images, which of them a mip pass still has to build the chain of by blits,
/// and the GPU time of the copies.
pub struct UploadedTextures {
    pub images: Vec<Image>,
    pub blit_chain: Vec<bool>,
    pub gpu_ms: Option<f64>,
}

/// Uploads every texture in one submission: level 0, or every level where the chain is
/// built on the CPU. `generation` picks how chains are built; the CPU is used regardless
/// where the format lacks linear blits. The blits themselves are passes::mips.
pub fn upload_textures(
    ctx: &Context,
    uploads: &[TextureUpload],
    generation: MipGeneration,
) -> Result<UploadedTextures> {
    let mut images = Vec::with_capacity(uploads.len());
    let mut sources = Vec::with_capacity(uploads.len());
    let mut bytes = Vec::with_capacity(uploads.len());
    for up in uploads {
        let (w, h) = (up.data.width, up.data.height);
        if up.data.rgba8.len() != (w as usize) * (h as usize) * 4 || w == 0 || h == 0 {
            return Err(Error::Unsupported(format!("texture {}: {w}x{h} does not match its pixels", up.name)));
        }
        let format = format_for(up.srgb);
        let source = mip_source(ctx, up, generation, format);
        let image = Image::new(
            ctx,
            &ImageDesc {
                name: &up.name,
                format,
                width: w,
                height: h,
                usage: vk::ImageUsageFlags::SAMPLED
                    | vk::ImageUsageFlags::TRANSFER_DST
                    | vk::ImageUsageFlags::TRANSFER_SRC,
                mip_levels: if source == MipSource::None { 1 } else { mip_count(w, h) },
                cube: false,
            },
        )?;
        let mut levels = up.data.rgba8.clone();
        if source == MipSource::Cpu {
            for level in mips::generate(up.data, up.srgb) {
                levels.extend_from_slice(&level.rgba8);
            }
        }
        images.push(image);
        sources.push(source);
        bytes.push(levels);
    }
    let level_uploads: Vec<LevelsUpload> = images
        .iter()
        .zip(&sources)
        .zip(&bytes)
        .map(|((image, source), bytes)| LevelsUpload {
            image,
            levels: if *source == MipSource::Cpu { image.mip_levels() } else { 1 },
            bytes,
        })
        .collect();
    let gpu_ms = upload_levels(ctx, "texture upload", &level_uploads, 4)?;
    let blit_chain = sources.iter().map(|s| *s == MipSource::Blit).collect();
    Ok(UploadedTextures { images, blit_chain, gpu_ms })
}

fn mip_source(ctx: &Context, up: &TextureUpload, generation: MipGeneration, format: vk::Format) -> MipSource {
    let generation = match generation {
        MipGeneration::Auto if ctx.info().kind == crate::gpu::device_select::DeviceKind::Cpu => MipGeneration::Cpu,
        MipGeneration::Auto => MipGeneration::Blit,
        chosen => chosen,
    };
    match (up.mipmapped && mip_count(up.data.width, up.data.height) > 1, generation) {
        (false, _) => MipSource::None,
        (true, MipGeneration::Cpu) => MipSource::Cpu,
        (true, MipGeneration::Blit) if supports_linear_blit(ctx, format) => MipSource::Blit,
        (true, MipGeneration::Blit | MipGeneration::Auto) => MipSource::Cpu,
    }
}

fn supports_linear_blit(ctx: &Context, format: vk::Format) -> bool {
    // SAFETY: plain query on the context's physical device.
    let props = unsafe { ctx.instance().get_physical_device_format_properties(ctx.physical_device(), format) };
    let needed = vk::FormatFeatureFlags::BLIT_SRC
        | vk::FormatFeatureFlags::BLIT_DST
        | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR;
    props.optimal_tiling_features.contains(needed)
}

/// A RGBA16F image, plain or cube, with room for a full mip chain, and linear RGBA half
/// floats (every layer's base level, layer after layer) uploaded into its level 0; the rest of
/// the chain is a mip pass's. `storage`: a compute shader writes it (the cube a lat-long map
/// is converted into).
pub fn half_float_image(
    ctx: &Context,
    name: &str,
    side: (u32, u32),
    cube: bool,
    texels: Option<&[half::f16]>,
) -> Result<Image> {
    let (w, h) = side;
    let layers = if cube { 6 } else { 1 };
    if texels.is_some_and(|t| t.len() != (w as usize) * (h as usize) * 4 * layers) || w == 0 || h == 0 {
        return Err(Error::Unsupported(format!("{name}: {w}x{h}x{layers} does not match its texels")));
    }
    let storage = if texels.is_none() { vk::ImageUsageFlags::STORAGE } else { vk::ImageUsageFlags::empty() };
    let image = Image::new(
        ctx,
        &ImageDesc {
            name,
            format: vk::Format::R16G16B16A16_SFLOAT,
            width: w,
            height: h,
            usage: vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::TRANSFER_DST
                | vk::ImageUsageFlags::TRANSFER_SRC
                | storage,
            mip_levels: mip_count(w, h),
            cube,
        },
    )?;
    if let Some(texels) = texels {
        let bytes: Vec<u8> = texels.iter().flat_map(|t| t.to_le_bytes()).collect();
        upload_levels(ctx, &format!("{name} upload"), &[LevelsUpload { image: &image, levels: 1, bytes: &bytes }], 8)?;
    }
    Ok(image)
}
