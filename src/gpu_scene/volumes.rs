//! Volumes on the GPU: a 3D image per scene::volume::VolumeData, in its format, with a full
//! mip chain where asked. The chain is blitted on the GPU where the format blits with linear
//! filtering (and --mips is not cpu), else box-filtered on the CPU and uploaded with level 0,
//! as for 2D textures.

use crate::error::{Error, Result};
use crate::gpu::image::{mip_count_3d, Image, ImageDesc, ImageShape};
use crate::gpu::upload::{upload_levels, LevelsUpload, TexelBlocks};
use crate::gpu::{Context, ImageUse};
use crate::scene::volume::{VolumeData, VolumeFormat};
use crate::settings::MipGeneration;
use ash::vk;

pub fn vk_format(format: VolumeFormat) -> vk::Format {
    match format {
        VolumeFormat::R8 => vk::Format::R8_UNORM,
        VolumeFormat::R16F => vk::Format::R16_SFLOAT,
        VolumeFormat::R32F => vk::Format::R32_SFLOAT,
        VolumeFormat::Rgba8 => vk::Format::R8G8B8A8_UNORM,
    }
}

/// How a volume's chain was made.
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

/// Uploads `volume` (and, with `mipmapped`, its full chain) and leaves the image in use `then`.
pub fn upload_volume(
    ctx: &Context,
    volume: &VolumeData,
    mipmapped: bool,
    generation: MipGeneration,
    then: ImageUse,
) -> Result<UploadedVolume> {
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
    let format = vk_format(volume.format);
    let mips = match (mipmapped, generation) {
        (false, _) => VolumeMips::None,
        (true, MipGeneration::Cpu) => VolumeMips::Cpu,
        (true, _) if crate::gpu_scene::textures::supports_linear_blit(ctx, format) => VolumeMips::Blit,
        (true, _) => VolumeMips::Cpu,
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
