//! Texture upload: RGBA8 pixels into a sampled image, with the mip chain generated on the GPU
//! by successive linear blits (each level filtered from the one above; sRGB images are
//! filtered in linear space, as vkCmdBlitImage does for sRGB formats). Where the format
//! cannot be blitted with linear filtering, or when asked to, the chain is built on the CPU
//! (`scene::mips`) and every level is copied from the staging buffer instead.

use super::barriers::ImageUse;
use super::buffer::Buffer;
use super::context::Context;
use super::image::{mip_count, Image, ImageDesc};
use crate::error::{Error, Result};
use crate::scene::mips;
use crate::scene::texture::ImageData;
use crate::settings::MipGeneration;
use ash::vk;
use gpu_allocator::MemoryLocation;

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

/// Uploads every texture in one submission and leaves each in SHADER_READ_ONLY_OPTIMAL.
/// `generation` picks how mip chains are built; the CPU is used regardless where the
/// format lacks linear blits.
pub fn upload_textures(ctx: &Context, uploads: &[TextureUpload], generation: MipGeneration) -> Result<Vec<Image>> {
    Ok(upload_textures_timed(ctx, uploads, generation)?.0)
}

/// As upload_textures, with the GPU time of the copies and mip blits (timestamps).
pub fn upload_textures_timed(
    ctx: &Context,
    uploads: &[TextureUpload],
    generation: MipGeneration,
) -> Result<(Vec<Image>, Option<f64>)> {
    let mut images = Vec::with_capacity(uploads.len());
    let mut staging = Vec::with_capacity(uploads.len());
    for up in uploads {
        let (w, h) = (up.data.width, up.data.height);
        if up.data.rgba8.len() != (w as usize) * (h as usize) * 4 || w == 0 || h == 0 {
            return Err(Error::Unsupported(format!("texture {}: {w}x{h} does not match its pixels", up.name)));
        }
        let format = format_for(up.srgb);
        let generation = match generation {
            MipGeneration::Auto if ctx.info().kind == super::device_select::DeviceKind::Cpu => MipGeneration::Cpu,
            MipGeneration::Auto => MipGeneration::Blit,
            chosen => chosen,
        };
        let source = match (up.mipmapped && mip_count(w, h) > 1, generation) {
            (false, _) => MipSource::None,
            (true, MipGeneration::Cpu) => MipSource::Cpu,
            (true, MipGeneration::Blit) if supports_linear_blit(ctx, format) => MipSource::Blit,
            (true, MipGeneration::Blit | MipGeneration::Auto) => MipSource::Cpu,
        };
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
        let mut bytes = up.data.rgba8.clone();
        if source == MipSource::Cpu {
            for level in mips::generate(up.data, up.srgb) {
                bytes.extend_from_slice(&level.rgba8);
            }
        }
        let mut buffer = Buffer::new(
            ctx,
            &format!("{} (staging)", up.name),
            bytes.len() as u64,
            vk::BufferUsageFlags::TRANSFER_SRC,
            MemoryLocation::CpuToGpu,
        )?;
        buffer.write_bytes(&bytes)?;
        images.push(image);
        staging.push((buffer, source));
    }
    if images.is_empty() {
        return Ok((images, None));
    }
    let mut timestamps = super::queries::Timestamps::new(ctx, 1)?;
    ctx.submit_and_wait("texture upload", |cmd| {
        if let Some(ts) = timestamps.as_mut() {
            ts.reset(cmd);
        }
        let span = timestamps.as_mut().and_then(|ts| ts.begin(cmd, "textures"));
        for (image, (buffer, source)) in images.iter().zip(&staging) {
            match source {
                MipSource::Blit => record_upload_and_blits(ctx, cmd, image, buffer),
                MipSource::None | MipSource::Cpu => record_upload_of_every_level(ctx, cmd, image, buffer),
            }
        }
        if let (Some(ts), Some(span)) = (timestamps.as_mut(), span) {
            ts.end(cmd, span);
        }
        Ok(())
    })?;
    for image in &images {
        image.set_last_use(ImageUse::SampledByFragment);
    }
    let gpu_ms = match &timestamps {
        Some(ts) => ts.read_ms()?.first().map(|(_, ms)| *ms),
        None => None,
    };
    Ok((images, gpu_ms))
}

fn supports_linear_blit(ctx: &Context, format: vk::Format) -> bool {
    // SAFETY: plain query on the context's physical device.
    let props = unsafe { ctx.instance().get_physical_device_format_properties(ctx.physical_device(), format) };
    let needed = vk::FormatFeatureFlags::BLIT_SRC
        | vk::FormatFeatureFlags::BLIT_DST
        | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR;
    props.optimal_tiling_features.contains(needed)
}

fn level_barrier<'a>(
    image: &Image,
    levels: std::ops::Range<u32>,
    (src_stage, src_access, old): (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout),
    (dst_stage, dst_access, new): (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout),
) -> vk::ImageMemoryBarrier2<'a> {
    vk::ImageMemoryBarrier2::default()
        .src_stage_mask(src_stage)
        .src_access_mask(src_access)
        .dst_stage_mask(dst_stage)
        .dst_access_mask(dst_access)
        .old_layout(old)
        .new_layout(new)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image.raw())
        .subresource_range(
            vk::ImageSubresourceRange::default()
                .aspect_mask(vk::ImageAspectFlags::COLOR)
                .base_mip_level(levels.start)
                .level_count(levels.end - levels.start)
                .layer_count(image.layers()),
        )
}

fn barrier(ctx: &Context, cmd: vk::CommandBuffer, barriers: &[vk::ImageMemoryBarrier2]) {
    // SAFETY: the barriers refer to images alive for the whole submission.
    unsafe { ctx.cmds().pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(barriers)) };
}

fn level_size(extent: vk::Extent2D, level: u32) -> (u32, u32) {
    ((extent.width >> level).max(1), (extent.height >> level).max(1))
}

/// Copies every level from the staging buffer, where they lie one after another (base first).
fn record_upload_of_every_level(ctx: &Context, cmd: vk::CommandBuffer, image: &Image, staging: &Buffer) {
    use vk::AccessFlags2 as A;
    use vk::ImageLayout as L;
    use vk::PipelineStageFlags2 as S;
    let levels = image.mip_levels();
    let transfer_dst = (S::ALL_TRANSFER, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL);
    let sampled = (S::FRAGMENT_SHADER, A::SHADER_SAMPLED_READ, L::SHADER_READ_ONLY_OPTIMAL);
    barrier(ctx, cmd, &[level_barrier(image, 0..levels, (S::NONE, A::NONE, L::UNDEFINED), transfer_dst)]);
    let mut offset = 0u64;
    let regions: Vec<_> = (0..levels)
        .map(|level| {
            let (w, h) = level_size(image.extent(), level);
            let region = vk::BufferImageCopy::default()
                .buffer_offset(offset)
                .image_subresource(
                    vk::ImageSubresourceLayers::default()
                        .aspect_mask(vk::ImageAspectFlags::COLOR)
                        .mip_level(level)
                        .layer_count(1),
                )
                .image_extent(vk::Extent3D { width: w, height: h, depth: 1 });
            offset += u64::from(w) * u64::from(h) * 4;
            region
        })
        .collect();
    // SAFETY: the staging buffer holds every level (the caller sized it from the same chain).
    unsafe {
        ctx.device().cmd_copy_buffer_to_image(cmd, staging.raw(), image.raw(), L::TRANSFER_DST_OPTIMAL, &regions)
    };
    barrier(ctx, cmd, &[level_barrier(image, 0..levels, transfer_dst, sampled)]);
}

fn record_upload_and_blits(ctx: &Context, cmd: vk::CommandBuffer, image: &Image, staging: &Buffer) {
    use vk::AccessFlags2 as A;
    use vk::ImageLayout as L;
    use vk::PipelineStageFlags2 as S;
    let levels = image.mip_levels();
    let transfer_dst = (S::ALL_TRANSFER, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL);
    barrier(ctx, cmd, &[level_barrier(image, 0..levels, (S::NONE, A::NONE, L::UNDEFINED), transfer_dst)]);
    let extent = image.extent();
    let region = vk::BufferImageCopy::default()
        .image_subresource(
            vk::ImageSubresourceLayers::default().aspect_mask(vk::ImageAspectFlags::COLOR).layer_count(image.layers()),
        )
        .image_extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 });
    // SAFETY: the staging buffer holds the base level of every layer (checked by the caller).
    unsafe {
        ctx.device().cmd_copy_buffer_to_image(cmd, staging.raw(), image.raw(), L::TRANSFER_DST_OPTIMAL, &[region])
    };
    record_mip_chain(ctx, cmd, image);
}

/// Builds levels 1.. of every layer from level 0 by successive linear blits, and leaves the
/// whole image in SHADER_READ_ONLY_OPTIMAL for the vertex and fragment stages. Every level
/// must be in TRANSFER_DST_OPTIMAL, level 0 written, its writes made visible to transfers.
pub fn record_mip_chain(ctx: &Context, cmd: vk::CommandBuffer, image: &Image) {
    use vk::AccessFlags2 as A;
    use vk::ImageLayout as L;
    use vk::PipelineStageFlags2 as S;
    let levels = image.mip_levels();
    let extent = image.extent();
    let transfer_dst = (S::ALL_TRANSFER, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL);
    let transfer_src = (S::ALL_TRANSFER, A::TRANSFER_READ, L::TRANSFER_SRC_OPTIMAL);
    let sampled = (S::VERTEX_SHADER | S::FRAGMENT_SHADER, A::SHADER_SAMPLED_READ, L::SHADER_READ_ONLY_OPTIMAL);
    let size = |level: u32| {
        let (w, h) = level_size(extent, level);
        [vk::Offset3D::default(), vk::Offset3D { x: w as i32, y: h as i32, z: 1 }]
    };
    for level in 1..levels {
        // Level - 1 is complete: make it the blit source.
        barrier(ctx, cmd, &[level_barrier(image, level - 1..level, transfer_dst, transfer_src)]);
        let layers = |mip| {
            vk::ImageSubresourceLayers::default()
                .aspect_mask(vk::ImageAspectFlags::COLOR)
                .mip_level(mip)
                .layer_count(image.layers())
        };
        let blit = vk::ImageBlit2::default()
            .src_subresource(layers(level - 1))
            .src_offsets(size(level - 1))
            .dst_subresource(layers(level))
            .dst_offsets(size(level));
        let blits = [blit];
        let info = vk::BlitImageInfo2::default()
            .src_image(image.raw())
            .src_image_layout(L::TRANSFER_SRC_OPTIMAL)
            .dst_image(image.raw())
            .dst_image_layout(L::TRANSFER_DST_OPTIMAL)
            .regions(&blits)
            .filter(vk::Filter::LINEAR);
        // SAFETY: source and destination are different levels of the same live image.
        unsafe { ctx.cmds().blit_image2(cmd, &info) };
    }
    // Levels 0..n-1 are blit sources now, the last is still a transfer destination.
    let mut to_sampled = vec![level_barrier(image, levels - 1..levels, transfer_dst, sampled)];
    if levels > 1 {
        to_sampled.push(level_barrier(image, 0..levels - 1, transfer_src, sampled));
    }
    barrier(ctx, cmd, &to_sampled);
}

/// Uploads linear RGBA half floats (every layer's base level, layer after layer) into a
/// RGBA16F image, plain or cube, with a full mip chain by blits; leaves it sampled.
pub fn upload_half_float(
    ctx: &Context,
    name: &str,
    side: (u32, u32),
    cube: bool,
    texels: &[half::f16],
) -> Result<Image> {
    let (w, h) = side;
    let layers = if cube { 6 } else { 1 };
    if texels.len() != (w as usize) * (h as usize) * 4 * layers || w == 0 || h == 0 {
        return Err(Error::Unsupported(format!("{name}: {w}x{h}x{layers} does not match its texels")));
    }
    let format = vk::Format::R16G16B16A16_SFLOAT;
    let image = Image::new(
        ctx,
        &ImageDesc {
            name,
            format,
            width: w,
            height: h,
            usage: vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC,
            mip_levels: mip_count(w, h),
            cube,
        },
    )?;
    let bytes: Vec<u8> = texels.iter().flat_map(|t| t.to_le_bytes()).collect();
    let mut buffer = Buffer::new(
        ctx,
        &format!("{name} (staging)"),
        bytes.len() as u64,
        vk::BufferUsageFlags::TRANSFER_SRC,
        MemoryLocation::CpuToGpu,
    )?;
    buffer.write_bytes(&bytes)?;
    ctx.submit_and_wait(&format!("{name} upload"), |cmd| {
        record_upload_and_blits(ctx, cmd, &image, &buffer);
        Ok(())
    })?;
    image.set_last_use(ImageUse::SampledByGraphics);
    Ok(image)
}
