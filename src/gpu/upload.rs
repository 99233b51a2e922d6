//! Uploads through staging buffers: bytes into the first levels of images, every layer (or a
//! volume's every slice) of a level after the other, base level first; or a run of a volume's
//! slices. The images are left as copy destinations (their tracked use); whoever reads them
//! next declares its use and gets the barrier.

use super::barriers::BarrierBatch;
use super::buffer::Buffer;
use super::context::Context;
use super::image::Image;
use super::image_use::ImageUse;
use super::queries::Timestamps;
use crate::error::{Error, Result};
use ash::vk;
use gpu_allocator::MemoryLocation;

/// How a format lays out its texels: blocks of `side` x `side` texels, `bytes` each (a
/// plain format is 1 x 1 texel blocks; BC7 is 4 x 4 texels in 16 bytes). A level's edge
/// blocks are whole even where the level's side is not a multiple of `side`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TexelBlocks {
    pub side: u32,
    pub bytes: u64,
}

impl TexelBlocks {
    pub const RGBA8: TexelBlocks = TexelBlocks { side: 1, bytes: 4 };
    pub const RGBA16F: TexelBlocks = TexelBlocks { side: 1, bytes: 8 };
    pub const BC7: TexelBlocks = TexelBlocks { side: 4, bytes: 16 };

    /// The layout of the formats blinn uploads: BC7 blocks, RGBA16F, the single-channel
    /// volume formats, and RGBA8 otherwise.
    pub fn of(format: vk::Format) -> TexelBlocks {
        let texel = |bytes| TexelBlocks { side: 1, bytes };
        match format {
            vk::Format::BC7_SRGB_BLOCK | vk::Format::BC7_UNORM_BLOCK => TexelBlocks::BC7,
            vk::Format::R16G16B16A16_SFLOAT => TexelBlocks::RGBA16F,
            vk::Format::R32G32B32A32_SFLOAT => texel(16),
            vk::Format::R8_UNORM => texel(1),
            vk::Format::R16_SFLOAT | vk::Format::R16_UNORM => texel(2),
            vk::Format::R32_SFLOAT => texel(4),
            _ => TexelBlocks::RGBA8,
        }
    }

    /// Bytes of one w x h layer.
    pub fn layer_bytes(self, (w, h): (u32, u32)) -> u64 {
        u64::from(w.div_ceil(self.side)) * u64::from(h.div_ceil(self.side)) * self.bytes
    }
}

/// The bytes of `levels` levels of one image, laid out as `blocks`.
pub struct LevelsUpload<'a> {
    pub image: &'a Image,
    pub levels: u32,
    pub bytes: &'a [u8],
    pub blocks: TexelBlocks,
}

/// Bytes of level `level` of `image`: every layer, or every slice of a volume.
fn level_bytes(image: &Image, level: u32, blocks: TexelBlocks) -> u64 {
    let (w, h, d) = image.level_extent(level);
    blocks.layer_bytes((w, h)) * u64::from(image.layers()) * u64::from(d)
}

/// Bytes that `levels` levels of `image` take, laid out as `blocks`.
pub fn levels_bytes(image: &Image, levels: u32, blocks: TexelBlocks) -> u64 {
    (0..levels).map(|l| level_bytes(image, l, blocks)).sum()
}

/// Uploads every image's levels in one submission and waits; returns the GPU time of the
/// copies where the device has timestamps.
pub fn upload_levels(ctx: &Context, name: &str, uploads: &[LevelsUpload]) -> Result<Option<f64>> {
    if uploads.is_empty() {
        return Ok(None);
    }
    let mut staging = Vec::with_capacity(uploads.len());
    for up in uploads {
        let want = levels_bytes(up.image, up.levels, up.blocks);
        if up.bytes.len() as u64 != want || up.levels == 0 || up.levels > up.image.mip_levels() {
            return Err(Error::Unsupported(format!(
                "{}: {} bytes for {} level(s), which take {want}",
                up.image.name(),
                up.bytes.len(),
                up.levels
            )));
        }
        let mut buffer = Buffer::new(
            ctx,
            &format!("{} (staging)", up.image.name()),
            want,
            vk::BufferUsageFlags::TRANSFER_SRC,
            MemoryLocation::CpuToGpu,
        )?;
        buffer.write_bytes(up.bytes)?;
        staging.push(buffer);
    }
    let mut timestamps = Timestamps::new(ctx, 1)?;
    ctx.submit_and_wait(name, |cmd| {
        if let Some(ts) = timestamps.as_mut() {
            ts.reset(cmd);
        }
        let span = timestamps.as_mut().and_then(|ts| ts.begin(cmd, name));
        let mut batch = BarrierBatch::default();
        for up in uploads {
            batch.use_levels(up.image, 0..up.levels, ImageUse::TransferDst, true);
        }
        batch.record(ctx, cmd);
        for (up, buffer) in uploads.iter().zip(&staging) {
            record_copies(ctx, cmd, up, buffer);
        }
        if let (Some(ts), Some(span)) = (timestamps.as_mut(), span) {
            ts.end(cmd, span);
        }
        Ok(())
    })?;
    Ok(match &timestamps {
        Some(ts) => ts.read_ms()?.first().map(|(_, ms)| *ms),
        None => None,
    })
}

fn record_copies(ctx: &Context, cmd: vk::CommandBuffer, up: &LevelsUpload, staging: &Buffer) {
    let mut offset = 0u64;
    let regions: Vec<_> = (0..up.levels)
        .map(|level| {
            let (w, h, d) = up.image.level_extent(level);
            let region = vk::BufferImageCopy::default()
                .buffer_offset(offset)
                .image_subresource(
                    vk::ImageSubresourceLayers::default()
                        .aspect_mask(vk::ImageAspectFlags::COLOR)
                        .mip_level(level)
                        .layer_count(up.image.layers()),
                )
                .image_extent(vk::Extent3D { width: w, height: h, depth: d });
            offset += level_bytes(up.image, level, up.blocks);
            region
        })
        .collect();
    // SAFETY: the staging buffer holds every level (checked above); the levels are copy
    // destinations after the batch.
    unsafe {
        ctx.device().cmd_copy_buffer_to_image(
            cmd,
            staging.raw(),
            up.image.raw(),
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            &regions,
        )
    };
}

/// Uploads slices `first..first + count` of level 0 of volume `image` from `bytes` (laid out
/// as `blocks`, slice after slice) in one submission, and waits. The rest of the volume keeps
/// what it held; the whole image is left a copy destination.
pub fn upload_slices(
    ctx: &Context,
    image: &Image,
    first: u32,
    count: u32,
    bytes: &[u8],
    blocks: TexelBlocks,
) -> Result<()> {
    let e = image.extent();
    let want = blocks.layer_bytes((e.width, e.height)) * u64::from(count);
    if !image.is_volume() || count == 0 || first + count > image.depth() || bytes.len() as u64 != want {
        return Err(Error::Unsupported(format!(
            "{}: slices {first}..{} from {} bytes, of a {}x{}x{} {} (a slice run takes {want})",
            image.name(),
            first + count,
            bytes.len(),
            e.width,
            e.height,
            image.depth(),
            if image.is_volume() { "volume" } else { "2D image" },
        )));
    }
    let mut staging = Buffer::new(
        ctx,
        &format!("{} slices (staging)", image.name()),
        want,
        vk::BufferUsageFlags::TRANSFER_SRC,
        MemoryLocation::CpuToGpu,
    )?;
    staging.write_bytes(bytes)?;
    ctx.submit_and_wait(&format!("{} slices {first}..{}", image.name(), first + count), |cmd| {
        let mut batch = BarrierBatch::default();
        // The other slices are kept: no discard.
        batch.use_levels(image, 0..1, ImageUse::TransferDst, false);
        batch.record(ctx, cmd);
        let region = vk::BufferImageCopy::default()
            .image_subresource(
                vk::ImageSubresourceLayers::default()
                    .aspect_mask(vk::ImageAspectFlags::COLOR)
                    .mip_level(0)
                    .layer_count(1),
            )
            .image_offset(vk::Offset3D { x: 0, y: 0, z: first as i32 })
            .image_extent(vk::Extent3D { width: e.width, height: e.height, depth: count });
        // SAFETY: the staging buffer holds exactly the slices (checked above); level 0 is a
        // copy destination after the batch.
        unsafe {
            ctx.device().cmd_copy_buffer_to_image(
                cmd,
                staging.raw(),
                image.raw(),
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[region],
            )
        };
        Ok(())
    })
}
