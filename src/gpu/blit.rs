//! Mip chains by blits: each level of every layer (every slice of a volume) filtered linearly
//! from the one above. passes::mips records them inside a frame, one step per level;
//! build_chain_now runs a whole chain in a submission of its own.

use super::barriers::BarrierBatch;
use super::context::Context;
use super::image::Image;
use super::image_use::ImageUse;
use crate::error::Result;
use ash::vk;

/// Level `level` of every layer (every slice of a volume) from level `level - 1`.
pub fn blit_level(ctx: &Context, cmd: vk::CommandBuffer, image: &Image, level: u32) {
    let corner = |l: u32| {
        let (w, h, d) = image.level_extent(l);
        [vk::Offset3D::default(), vk::Offset3D { x: w as i32, y: h as i32, z: d as i32 }]
    };
    let layers = |mip| {
        vk::ImageSubresourceLayers::default()
            .aspect_mask(vk::ImageAspectFlags::COLOR)
            .mip_level(mip)
            .layer_count(image.layers())
    };
    let blits = [vk::ImageBlit2::default()
        .src_subresource(layers(level - 1))
        .src_offsets(corner(level - 1))
        .dst_subresource(layers(level))
        .dst_offsets(corner(level))];
    let info = vk::BlitImageInfo2::default()
        .src_image(image.raw())
        .src_image_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)
        .dst_image(image.raw())
        .dst_image_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
        .regions(&blits)
        .filter(vk::Filter::LINEAR);
    // SAFETY: source and destination are different levels of the same live image, in the
    // layouts the executor's barriers for this step put them in.
    unsafe { ctx.cmds().blit_image2(cmd, &info) };
}

/// Outside a frame (compute kernels that sample a chain): builds `image`'s chain (when
/// `blit`; a chain uploaded whole needs none) in a submission of its own, in the pass's steps
/// with the same derived barriers, and leaves the whole image in use `then`.
pub fn build_chain_now(ctx: &Context, image: &Image, blit: bool, then: ImageUse) -> Result<()> {
    let steps = if blit { image.mip_levels() - 1 } else { 0 };
    ctx.submit_and_wait(&format!("{} mip chain", image.name()), |cmd| {
        for step in 0..steps {
            let mut batch = BarrierBatch::default();
            batch.use_levels(image, step..step + 1, ImageUse::TransferSrc, false);
            batch.use_levels(image, step + 1..step + 2, ImageUse::TransferDst, true);
            batch.record(ctx, cmd);
            blit_level(ctx, cmd, image, step + 1);
        }
        let mut batch = BarrierBatch::default();
        batch.use_image(image, then, false);
        batch.record(ctx, cmd);
        Ok(())
    })
}
