//! Barriers derived from declared uses. A pass says how it uses each image; the previous use of
//! each mip level is tracked on the image, and the batch turns the pair into one image barrier. All barriers at a
//! pass boundary go out in a single vkCmdPipelineBarrier2.

use super::context::Context;
use super::image::Image;
use super::image_use::ImageUse;
use ash::vk;

/// One recorded transition, kept for logs and the capture manifest. `image` names the mip
/// levels when the transition covers only some.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TransitionRecord {
    pub image: String,
    pub from: ImageUse,
    pub to: ImageUse,
}

/// The barriers for one pass boundary.
#[derive(Default)]
pub struct BarrierBatch<'a> {
    images: Vec<vk::ImageMemoryBarrier2<'a>>,
    memory: Vec<vk::MemoryBarrier2<'a>>,
    pub records: Vec<TransitionRecord>,
}

impl<'a> BarrierBatch<'a> {
    /// Declares the next use of every level of `image`. `discard` says the old contents are
    /// not needed (the pass clears or overwrites everything), which lets the layout start
    /// from UNDEFINED.
    pub fn use_image(&mut self, image: &Image, next: ImageUse, discard: bool) {
        self.use_levels(image, 0..image.mip_levels(), next, discard);
    }

    /// Declares the next use of mip levels `levels` of `image` (every layer). Levels whose
    /// last uses differ get a barrier each; runs of levels in the same use share one.
    pub fn use_levels(&mut self, image: &Image, levels: std::ops::Range<u32>, next: ImageUse, discard: bool) {
        // The common case in a frame: an image read again as it was last read.
        if !next.writes() && image.last_use_is(levels.clone(), next) {
            return;
        }
        let mut level = levels.start;
        while level < levels.end {
            let prev = image.last_use_of(level);
            let run = (level..levels.end).take_while(|l| image.last_use_of(*l) == prev).count() as u32;
            self.transition(image, level..level + run, prev, next, discard);
            level += run;
        }
        image.set_last_use(levels, next);
    }

    fn transition(
        &mut self,
        image: &Image,
        levels: std::ops::Range<u32>,
        prev: ImageUse,
        next: ImageUse,
        discard: bool,
    ) {
        // Two reads in the same layout need no barrier; anything involving a write does.
        if prev == next && !next.writes() {
            return;
        }
        let old_layout = if discard { vk::ImageLayout::UNDEFINED } else { prev.layout() };
        let range = image.full_range().base_mip_level(levels.start).level_count(levels.end - levels.start);
        self.images.push(
            vk::ImageMemoryBarrier2::default()
                .src_stage_mask(prev.stages())
                .src_access_mask(prev.access() & write_bits(prev))
                .dst_stage_mask(next.stages())
                .dst_access_mask(next.access())
                .old_layout(old_layout)
                .new_layout(next.layout())
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .image(image.raw())
                .subresource_range(range),
        );
        let whole = levels.start == 0 && levels.end == image.mip_levels();
        let name = match (whole, levels.end - levels.start) {
            (true, _) => image.name().to_string(),
            (false, 1) => format!("{} (level {})", image.name(), levels.start),
            (false, _) => format!("{} (levels {}..{})", image.name(), levels.start, levels.end),
        };
        self.records.push(TransitionRecord { image: name, from: prev, to: next });
    }

    /// Makes transfer writes (a copy into a buffer) visible to the host once the submission
    /// has completed.
    pub fn transfer_to_host(&mut self) {
        self.memory.push(
            vk::MemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)
                .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::HOST)
                .dst_access_mask(vk::AccessFlags2::HOST_READ),
        );
    }

    /// Makes compute shader writes to buffers visible to the host.
    pub fn compute_to_host(&mut self) {
        self.memory.push(
            vk::MemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::COMPUTE_SHADER)
                .src_access_mask(vk::AccessFlags2::SHADER_STORAGE_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::HOST)
                .dst_access_mask(vk::AccessFlags2::HOST_READ),
        );
    }

    /// Makes transfer writes into buffers visible to the shaders of every later stage.
    pub fn transfer_to_shaders(&mut self) {
        self.memory.push(
            vk::MemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)
                .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
                .dst_access_mask(vk::AccessFlags2::MEMORY_READ),
        );
    }

    /// A barrier on an image this module does not track (a swapchain's), from one layout,
    /// stage and access set to another; as for tracked images, only writes are made
    /// available.
    pub fn external(&mut self, image: vk::Image, range: vk::ImageSubresourceRange, from: ExternalUse, to: ExternalUse) {
        use vk::AccessFlags2 as A;
        let writes =
            A::COLOR_ATTACHMENT_WRITE | A::DEPTH_STENCIL_ATTACHMENT_WRITE | A::TRANSFER_WRITE | A::SHADER_STORAGE_WRITE;
        self.images.push(
            vk::ImageMemoryBarrier2::default()
                .src_stage_mask(from.stages)
                .src_access_mask(from.access & writes)
                .dst_stage_mask(to.stages)
                .dst_access_mask(to.access)
                .old_layout(from.layout)
                .new_layout(to.layout)
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .image(image)
                .subresource_range(range),
        );
    }

    pub fn is_empty(&self) -> bool {
        self.images.is_empty() && self.memory.is_empty()
    }

    /// Records the whole batch as one vkCmdPipelineBarrier2 (nothing when empty).
    pub fn record(&self, ctx: &Context, cmd: vk::CommandBuffer) {
        if self.is_empty() {
            return;
        }
        let dep = vk::DependencyInfo::default().image_memory_barriers(&self.images).memory_barriers(&self.memory);
        // SAFETY: the barriers refer to live images owned by the caller.
        unsafe { ctx.cmds().pipeline_barrier2(cmd, &dep) };
    }
}

/// One side of a barrier on an untracked image.
#[derive(Clone, Copy, Debug)]
pub struct ExternalUse {
    pub layout: vk::ImageLayout,
    pub stages: vk::PipelineStageFlags2,
    pub access: vk::AccessFlags2,
}

/// Only writes need to be made available; read-only source accesses are an execution dependency.
fn write_bits(prev: ImageUse) -> vk::AccessFlags2 {
    use vk::AccessFlags2 as A;
    if prev.writes() {
        A::COLOR_ATTACHMENT_WRITE | A::DEPTH_STENCIL_ATTACHMENT_WRITE | A::TRANSFER_WRITE | A::SHADER_STORAGE_WRITE
    } else {
        A::NONE
    }
}

#[cfg(test)]
mod tests {
    use super::ImageUse;

    #[test]
    fn every_use_has_a_consistent_layout_stage_and_access() {
        let all = [
            ImageUse::ColorAttachment,
            ImageUse::DepthAttachment,
            ImageUse::TransferSrc,
            ImageUse::TransferDst,
            ImageUse::SampledByFragment,
            ImageUse::SampledByCompute,
            ImageUse::StorageCompute,
        ];
        for u in all {
            assert_ne!(u.layout(), ash::vk::ImageLayout::UNDEFINED, "{u:?}");
            assert!(!u.stages().is_empty(), "{u:?}");
            assert!(!u.access().is_empty(), "{u:?}");
        }
        assert!(!ImageUse::SampledByFragment.writes());
        assert!(ImageUse::TransferDst.writes());
    }
}
