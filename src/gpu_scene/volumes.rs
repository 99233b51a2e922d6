//! Volumes on the GPU: a 3D image per scene::volume::VolumeData, in its format: the plan's
//! one level for the volume pass, or a full mip chain where a caller asks for one (blitted on
//! the GPU where the format blits with linear filtering, else box-filtered on the CPU and
//! uploaded with level 0, as for 2D textures).

use crate::error::{Error, Result};
use crate::gpu::image::{mip_count_3d, Image, ImageDesc, ImageShape};
use crate::gpu::upload::{upload_levels, LevelsUpload, TexelBlocks};
use crate::gpu::{Context, ImageUse};
use crate::plan::resources::ImageSpec;
use crate::scene::volume::{VolumeData, VolumeFormat};
use ash::vk;

pub fn vk_format(format: VolumeFormat) -> vk::Format {
    match format {
        VolumeFormat::R8 => vk::Format::R8_UNORM,
        VolumeFormat::R16F => vk::Format::R16_SFLOAT,
        VolumeFormat::R32F => vk::Format::R32_SFLOAT,
        VolumeFormat::Rgba8 => vk::Format::R8G8B8A8_UNORM,
    }
}

/// How a volume's chain is made (asked for, or as it was made).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VolumeMips {
    None,
    Blit,
    Cpu,
}

pub struct UploadedVolume {
    pub image: Image,
    pub mips: VolumeMips,
}

/// One scene volume as the plan describes it (one level), uploaded and left sampled by
/// compute shaders, as the volume pass reads it.
pub fn upload_planned(ctx: &Context, spec: &ImageSpec, volume: &VolumeData) -> Result<Image> {
    check(volume)?;
    let image = super::conv::image(ctx, spec)?;
    let upload =
        LevelsUpload { image: &image, levels: 1, bytes: &volume.bytes(), blocks: TexelBlocks::of(image.format()) };
    upload_levels(ctx, &format!("{} upload", volume.name), &[upload])?;
    crate::gpu::blit::build_chain_now(ctx, &image, false, ImageUse::SampledByCompute)?;
    Ok(image)
}

fn check(volume: &VolumeData) -> Result<()> {
    if !volume.is_consistent() {
        return Err(Error::Unsupported(format!(
            "volume {}: {}x{}x{} {} does not match its {} values",
            volume.name,
            volume.width,
            volume.height,
            volume.depth,
            volume.format.name(),
            volume.texels.len()
        )));
    }
    Ok(())
}

/// Uploads `volume` with the chain `wanted` asks for (blits falling back to the CPU's box
/// filter where the format cannot be blitted linearly) and leaves the image in use `then`.
pub fn upload_volume(ctx: &Context, volume: &VolumeData, wanted: VolumeMips, then: ImageUse) -> Result<UploadedVolume> {
    check(volume)?;
    let format = vk_format(volume.format);
    let mips = match wanted {
        VolumeMips::Blit if !crate::gpu_scene::textures::supports_linear_blit(ctx, format) => VolumeMips::Cpu,
        other => other,
    };
    let full = mip_count_3d(volume.width, volume.height, volume.depth);
    let (levels, copied, bytes) = match mips {
        VolumeMips::None => (1, 1, volume.bytes()),
        VolumeMips::Blit => (full, 1, volume.bytes()),
        VolumeMips::Cpu => {
            let mut bytes = volume.bytes();
            for level in volume.mip_chain() {
                bytes.extend(level.bytes());
            }
            (full, full, bytes)
        }
    };
    let image = Image::new(
        ctx,
        &ImageDesc {
            name: &volume.name,
            format,
            width: volume.width,
            height: volume.height,
            usage: vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC,
            mip_levels: levels,
            shape: ImageShape::Volume { depth: volume.depth },
        },
    )?;
    let upload = LevelsUpload { image: &image, levels: copied, bytes: &bytes, blocks: TexelBlocks::of(format) };
    upload_levels(ctx, &format!("{} upload", volume.name), &[upload])?;
    crate::gpu::blit::build_chain_now(ctx, &image, mips == VolumeMips::Blit, then)?;
    Ok(UploadedVolume { image, mips })
}
