//! The mip pass: levels 1.. of images from their level 0 by successive linear blits, each
//! level filtered from the one above (sRGB images in linear space, as vkCmdBlitImage does for
//! sRGB formats). One step per level, so that the executor puts a barrier between a level's
//! writes and the blit that reads it. Runs once: for the textures whose chains are built on
//! the GPU, the environment's cube and its lat-long map.

use super::pass::{FrameResources, ImageAccess, Pass};
use crate::gpu::blit::blit_level;
use crate::gpu::recording::Recorder;
use crate::gpu::{Image, ImageUse};
use crate::plan::{MipTarget, PassKind};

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

    fn record(&self, step: u32, rec: &Recorder, frame: &FrameResources) {
        for image in self.images(frame).into_iter().filter(|i| i.mip_levels() > step + 1) {
            blit_level(rec.context(), rec.command_buffer(), image, step + 1);
        }
    }
}
