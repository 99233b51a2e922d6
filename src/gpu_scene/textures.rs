//! Texture upload, as the plan decided each image (plan::textures): its format, size and
//! levels, and where the levels below the base come from. Blitted chains are the mip pass's
//! (passes::mips; sRGB images are filtered in linear space, as vkCmdBlitImage does for sRGB
//! formats); a CPU chain (`scene::mips`) and a KTX2's own levels are copied with the base
//! level, the KTX2 transcoded to BC7 where the plan chose it.

use super::conv;
use crate::error::{Error, Result};
use crate::gpu::context::Context;
use crate::gpu::image::Image;
use crate::gpu::upload::{upload_levels, LevelsUpload, TexelBlocks};
use crate::plan::resources::Format;
use crate::plan::textures::{MipSource, TextureImage};
use crate::scene::mips;
use crate::scene::texture::ImageData;

/// One image to upload: the plan's decisions and the pixels (at the planned size).
pub struct TextureUpload<'a> {
    pub plan: &'a TextureImage,
    pub data: &'a ImageData,
}

/// The uploaded images, the GPU time of the copies, and the wall time of the chains built
/// on the CPU (None where none was).
pub struct UploadedTextures {
    pub images: Vec<Image>,
    pub gpu_ms: Option<f64>,
    pub mips_cpu_ms: Option<f64>,
}

/// Uploads every texture in one submission: the levels the plan says are copied.
pub fn upload_textures(ctx: &Context, uploads: &[TextureUpload]) -> Result<UploadedTextures> {
    let mut images = Vec::with_capacity(uploads.len());
    let mut bytes = Vec::with_capacity(uploads.len());
    let mut cpu_chains = Vec::new();
    for up in uploads {
        let (data, spec) = (up.data, &up.plan.spec);
        let (w, h) = (data.width, data.height);
        if data.rgba8.len() != (w as usize) * (h as usize) * 4 || (w, h) != (spec.width, spec.height) {
            return Err(Error::Unsupported(format!("texture {}: {w}x{h} does not match its pixels", spec.name)));
        }
        let (level_bytes, cpu_ms) = texels(up)?;
        cpu_chains.extend(cpu_ms);
        images.push(conv::image(ctx, spec)?);
        bytes.push(level_bytes);
    }
    let level_uploads: Vec<LevelsUpload> = images
        .iter()
        .zip(uploads)
        .zip(&bytes)
        .map(|((image, up), bytes)| LevelsUpload {
            image,
            levels: up.plan.copied_levels(),
            bytes,
            blocks: TexelBlocks::of(image.format()),
        })
        .collect();
    let gpu_ms = upload_levels(ctx, "texture upload", &level_uploads)?;
    let mips_cpu_ms = (!cpu_chains.is_empty()).then(|| cpu_chains.iter().sum());
    Ok(UploadedTextures { images, gpu_ms, mips_cpu_ms })
}

/// The bytes of the levels copied, and the wall time of a CPU chain.
fn texels(up: &TextureUpload) -> Result<(Vec<u8>, Option<f64>)> {
    let data = up.data;
    let copied = up.plan.copied_levels() as usize;
    if matches!(up.plan.spec.format, Format::Bc7Srgb | Format::Bc7Unorm) {
        let basis =
            data.basis.as_ref().ok_or_else(|| Error::Unsupported(format!("{}: BC7 without a KTX2", data.name)))?;
        let levels = crate::scene::basis::transcode_bc7(basis).map_err(|e| Error::bad_input(&data.name, e))?;
        return Ok((levels.into_iter().take(copied).flatten().collect(), None));
    }
    let mut bytes = data.rgba8.clone();
    match up.plan.mips {
        MipSource::Cpu => {
            let start = std::time::Instant::now();
            let levels = mips::generate(data, up.plan.srgb);
            bytes.reserve_exact(levels.iter().map(|l| l.rgba8.len()).sum());
            levels.iter().for_each(|l| bytes.extend_from_slice(&l.rgba8));
            return Ok((bytes, Some(start.elapsed().as_secs_f64() * 1e3)));
        }
        MipSource::Own => data.own_mips.iter().for_each(|l| bytes.extend_from_slice(&l.rgba8)),
        MipSource::None | MipSource::Blit => {}
    }
    Ok((bytes, None))
}

/// Copies the bytes of `image`'s first `levels` levels (every layer of a level, layer after
/// layer, level after level) in a submission of its own.
pub fn upload_into(ctx: &Context, image: &Image, levels: u32, bytes: &[u8]) -> Result<()> {
    let upload = LevelsUpload { image, levels, bytes, blocks: TexelBlocks::of(image.format()) };
    upload_levels(ctx, &format!("{} upload", image.name()), &[upload]).map(|_| ())
}

/// Whether `ctx`'s device can blit `format` with linear filtering.
pub(crate) fn supports_linear_blit(ctx: &Context, format: ash::vk::Format) -> bool {
    use ash::vk::FormatFeatureFlags as F;
    format_features(ctx, format).contains(F::BLIT_SRC | F::BLIT_DST | F::SAMPLED_IMAGE_FILTER_LINEAR)
}

/// Whether the device samples `format` with linear filtering.
pub(crate) fn samples_linearly(ctx: &Context, format: ash::vk::Format) -> bool {
    use ash::vk::FormatFeatureFlags as F;
    format_features(ctx, format).contains(F::SAMPLED_IMAGE | F::SAMPLED_IMAGE_FILTER_LINEAR)
}

fn format_features(ctx: &Context, format: ash::vk::Format) -> ash::vk::FormatFeatureFlags {
    // SAFETY: plain query on the context's physical device.
    let props = unsafe { ctx.instance().get_physical_device_format_properties(ctx.physical_device(), format) };
    props.optimal_tiling_features
}
