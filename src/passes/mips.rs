//! The mip pass: levels 1.. of images from their level 0 by successive linear blits, each
//! level filtered from the one above (sRGB images in linear space, as vkCmdBlitImage does for
//! sRGB formats). One step per level, so that the executor puts a barrier between a level's
//! writes and the blit that reads it. Runs once: for the textures whose chains are built on
//! the GPU, the environment's cube and its lat-long map.

use super::{FrameResources, ImageAccess, Pass};
use crate::gpu::{Context, Image, ImageUse};
use crate::plan::{MipTarget, PassKind};
use ash::vk;

pub struct MipsPass {
    target: MipTarget,
    /// Per image of the target's resource: whether this pass builds its chain (textures whose
    /// chain is built on the CPU, or that have none, are left alone).
    blitted: Vec<bool>,
}

impl MipsPass {
    pub fn new(target: MipTarget, blitted: Vec<bool>) -> MipsPass {
        MipsPass { target, blitted }
    }

    fn images<'a>(&self, frame: &FrameResources<'a>) -> Vec<&'a Image> {
        let all = frame.images.of(self.target.resource());
        all.iter()
            .zip(self.blitted.iter().chain(std::iter::repeat(&true)))
            .filter(|(_, b)| **b)
            .map(|(i, _)| i)
            .collect()
    }
}

impl Pass for MipsPass {
    fn kind(&self) -> PassKind {
        PassKind::Mips(self.target)
    }

    /// Step s makes level s + 1 from level s.
    fn steps(&self, frame: &FrameResources) -> u32 {
        self.images(frame).iter().map(|i| i.mip_levels() - 1).max().unwrap_or(0)
    }

    fn step_uses<'a>(&self, step: u32, frame: &FrameResources<'a>) -> Option<Vec<ImageAccess<'a>>> {
        let mut uses = Vec::new();
        for image in self.images(frame).into_iter().filter(|i| i.mip_levels() > step + 1) {
            uses.push(ImageAccess { image, usage: ImageUse::TransferSrc, levels: step..step + 1, discard: false });
            uses.push(ImageAccess { image, usage: ImageUse::TransferDst, levels: step + 1..step + 2, discard: true });
        }
        Some(uses)
    }

    fn record(&self, step: u32, ctx: &Context, cmd: vk::CommandBuffer, frame: &FrameResources) {
        for image in self.images(frame).into_iter().filter(|i| i.mip_levels() > step + 1) {
            blit_level(ctx, cmd, image, step + 1);
        }
    }
}

/// Level `level` of every layer from level `level - 1`.
fn blit_level(ctx: &Context, cmd: vk::CommandBuffer, image: &Image, level: u32) {
    let extent = image.extent();
    let corner = |l: u32| {
        let (w, h) = ((extent.width >> l).max(1), (extent.height >> l).max(1));
        [vk::Offset3D::default(), vk::Offset3D { x: w as i32, y: h as i32, z: 1 }]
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
pub fn build_chain_now(ctx: &Context, image: &Image, blit: bool, then: ImageUse) -> crate::Result<()> {
    let steps = if blit { image.mip_levels() - 1 } else { 0 };
    ctx.submit_and_wait(&format!("{} mip chain", image.name()), |cmd| {
        for step in 0..steps {
            let mut batch = crate::gpu::BarrierBatch::default();
            batch.use_levels(image, step..step + 1, ImageUse::TransferSrc, false);
            batch.use_levels(image, step + 1..step + 2, ImageUse::TransferDst, true);
            batch.record(ctx, cmd);
            blit_level(ctx, cmd, image, step + 1);
        }
        let mut batch = crate::gpu::BarrierBatch::default();
        batch.use_image(image, then, false);
        batch.record(ctx, cmd);
        Ok(())
    })
}
