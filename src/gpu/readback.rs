//! Reading an image back to the CPU: a colour target as linear RGBA f32, a depth image as
//! f32 depths, a texture's level as its RGBA8 bytes, a volume's level slice after slice.

use super::barriers::BarrierBatch;
use super::buffer::Buffer;
use super::context::Context;
use super::image::Image;
use super::image_use::ImageUse;
use crate::error::{Error, Result};
use ash::vk;
use gpu_allocator::MemoryLocation;

pub struct Readback {
    buffer: Buffer,
    format: vk::Format,
    width: u32,
    height: u32,
    /// Slices of a volume's level; 1 otherwise.
    depth: u32,
    level: u32,
}

fn grey(v: f32) -> [f32; 4] {
    [v, v, v, 1.0]
}

fn bytes_per_pixel(format: vk::Format) -> Result<u64> {
    match format {
        vk::Format::R16G16B16A16_SFLOAT => Ok(8),
        vk::Format::R32G32B32A32_SFLOAT => Ok(16),
        vk::Format::D32_SFLOAT => Ok(4),
        vk::Format::D16_UNORM => Ok(2),
        vk::Format::R8G8B8A8_UNORM | vk::Format::R8G8B8A8_SRGB => Ok(4),
        // Volumes' one-channel formats.
        vk::Format::R8_UNORM => Ok(1),
        vk::Format::R32_SFLOAT => Ok(4),
        other => Err(Error::Unsupported(format!("readback of {other:?}"))),
    }
}

impl Readback {
    pub fn new(ctx: &Context, image: &Image) -> Result<Readback> {
        Readback::of_level(ctx, image, 0)
    }

    /// A readback of mip level `level` (every layer).
    pub fn of_level(ctx: &Context, image: &Image, level: u32) -> Result<Readback> {
        if level >= image.mip_levels() {
            return Err(Error::Unsupported(format!("{} has no level {level}", image.name())));
        }
        let (width, height, depth) = image.level_extent(level);
        let extent = vk::Extent2D { width, height };
        let size = bytes_per_pixel(image.format())?
            * u64::from(extent.width)
            * u64::from(extent.height)
            * u64::from(depth)
            * u64::from(image.layers());
        let buffer = Buffer::new(
            ctx,
            &format!("{} readback", image.name()),
            size,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        Ok(Readback { buffer, format: image.format(), width: extent.width, height: extent.height, depth, level })
    }

    /// Copies `image` (level 0, every layer) to the host in a submission of its own and waits
    /// for it: for debug views read outside a frame.
    pub fn read_now(ctx: &Context, image: &Image) -> Result<Readback> {
        Readback::read_level_now(ctx, image, 0)
    }

    /// As read_now, for mip level `level`. The image is left a copy source: the passes that
    /// use it next declare their use, and get the barrier back.
    pub fn read_level_now(ctx: &Context, image: &Image, level: u32) -> Result<Readback> {
        let readback = Readback::of_level(ctx, image, level)?;
        ctx.submit_and_wait(&format!("{} readback", image.name()), |cmd| {
            readback.record(ctx, cmd, image);
            Ok(())
        })?;
        Ok(readback)
    }

    /// Records the transition to a copy source, the copy, and the barrier that makes the copy
    /// visible to the host once the submission has completed.
    pub fn record(&self, ctx: &Context, cmd: vk::CommandBuffer, image: &Image) {
        let mut batch = BarrierBatch::default();
        batch.use_levels(image, self.level..self.level + 1, ImageUse::TransferSrc, false);
        batch.record(ctx, cmd);
        let region = [vk::BufferImageCopy::default()
            .image_subresource(
                vk::ImageSubresourceLayers::default()
                    .aspect_mask(image.aspect())
                    .mip_level(self.level)
                    .layer_count(image.layers()),
            )
            .image_extent(vk::Extent3D { width: self.width, height: self.height, depth: self.depth })];
        let mut to_host = BarrierBatch::default();
        to_host.transfer_to_host();
        // SAFETY: the image is in TRANSFER_SRC_OPTIMAL after the batch; the buffer fits it.
        unsafe {
            ctx.device().cmd_copy_image_to_buffer(
                cmd,
                image.raw(),
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                self.buffer.raw(),
                &region,
            );
        }
        to_host.record(ctx, cmd);
    }

    /// The pixels, row-major from the top-left, RGBA linear f32 (layer after layer for a cube
    /// map's six).
    pub fn rgba_f32(&self) -> Result<Vec<f32>> {
        let bytes = self.buffer.read_bytes()?;
        Ok(match self.format {
            vk::Format::R16G16B16A16_SFLOAT => {
                bytes.chunks_exact(2).map(|c| half::f16::from_le_bytes([c[0], c[1]]).to_f32()).collect()
            }
            vk::Format::R32G32B32A32_SFLOAT => {
                bytes.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect()
            }
            // An 8-bit linear environment cube's own codes. (sRGB codes are decoded above the
            // gpu layer, which has no sRGB table: renderer::linear_rgba.)
            vk::Format::R8G8B8A8_UNORM => bytes.iter().map(|&b| f32::from(b) / 255.0).collect(),
            // One channel: grey, opaque.
            vk::Format::R8_UNORM => bytes.iter().flat_map(|&b| grey(f32::from(b) / 255.0)).collect(),
            vk::Format::R32_SFLOAT => {
                bytes.chunks_exact(4).flat_map(|c| grey(f32::from_le_bytes([c[0], c[1], c[2], c[3]]))).collect()
            }
            other => return Err(Error::Unsupported(format!("float readback of {other:?}"))),
        })
    }

    /// The texels of a depth image, row-major from the top-left, as f32 depths.
    pub fn depth_f32(&self) -> Result<Vec<f32>> {
        let bytes = self.buffer.read_bytes()?;
        Ok(match self.format {
            vk::Format::D16_UNORM => {
                bytes.chunks_exact(2).map(|c| f32::from(u16::from_le_bytes([c[0], c[1]])) / 65535.0).collect()
            }
            vk::Format::D32_SFLOAT => {
                bytes.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect()
            }
            other => return Err(Error::Unsupported(format!("depth readback of {other:?}"))),
        })
    }

    /// The format read back.
    pub fn format(&self) -> vk::Format {
        self.format
    }

    /// The texels as stored, for 8-bit formats (sRGB-encoded for an sRGB image).
    pub fn rgba8(&self) -> Result<Vec<u8>> {
        match self.format {
            vk::Format::R8G8B8A8_UNORM | vk::Format::R8G8B8A8_SRGB => Ok(self.buffer.read_bytes()?.to_vec()),
            other => Err(Error::Unsupported(format!("8-bit readback of {other:?}"))),
        }
    }

    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Slices read (a volume's depth at the level; 1 for 2D images).
    pub fn depth(&self) -> u32 {
        self.depth
    }
}
