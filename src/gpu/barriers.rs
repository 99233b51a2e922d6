//! Barriers derived from declared uses. A pass says how it uses each image; the previous use is
//! tracked on the image, and the batch turns the pair into one image barrier. All barriers at a
//! pass boundary go out in a single vkCmdPipelineBarrier2.

use super::context::Context;
use super::image::Image;
use ash::vk;

/// How a pass uses an image. Each use has exactly one layout, stage set and access set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageUse {
    /// Nothing yet (freshly created): contents undefined.
    Undefined,
    ColorAttachment,
    DepthAttachment,
    TransferSrc,
    TransferDst,
    SampledByFragment,
    /// Sampled in the vertex and the fragment stage (shadow maps: Gouraud and flat shading
    /// light per vertex).
    SampledByGraphics,
    SampledByCompute,
    StorageCompute,
}

impl ImageUse {
    pub fn layout(self) -> vk::ImageLayout {
        match self {
            ImageUse::Undefined => vk::ImageLayout::UNDEFINED,
            ImageUse::ColorAttachment => vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            ImageUse::DepthAttachment => vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL,
            ImageUse::TransferSrc => vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            ImageUse::TransferDst => vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            ImageUse::SampledByFragment | ImageUse::SampledByGraphics | ImageUse::SampledByCompute => {
                vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL
            }
            ImageUse::StorageCompute => vk::ImageLayout::GENERAL,
        }
    }

    pub fn stages(self) -> vk::PipelineStageFlags2 {
        use vk::PipelineStageFlags2 as S;
        match self {
            ImageUse::Undefined => S::NONE,
            ImageUse::ColorAttachment => S::COLOR_ATTACHMENT_OUTPUT,
            ImageUse::DepthAttachment => S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
            ImageUse::TransferSrc | ImageUse::TransferDst => S::ALL_TRANSFER,
            ImageUse::SampledByFragment => S::FRAGMENT_SHADER,
            ImageUse::SampledByGraphics => S::VERTEX_SHADER | S::FRAGMENT_SHADER,
            ImageUse::SampledByCompute | ImageUse::StorageCompute => S::COMPUTE_SHADER,
        }
    }

    pub fn access(self) -> vk::AccessFlags2 {
        use vk::AccessFlags2 as A;
        match self {
            ImageUse::Undefined => A::NONE,
            ImageUse::ColorAttachment => A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
            ImageUse::DepthAttachment => A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            ImageUse::TransferSrc => A::TRANSFER_READ,
            ImageUse::TransferDst => A::TRANSFER_WRITE,
            ImageUse::SampledByFragment | ImageUse::SampledByGraphics | ImageUse::SampledByCompute => {
                A::SHADER_SAMPLED_READ
            }
            ImageUse::StorageCompute => A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE,
        }
    }

    pub fn writes(self) -> bool {
        matches!(
            self,
            ImageUse::ColorAttachment | ImageUse::DepthAttachment | ImageUse::TransferDst | ImageUse::StorageCompute
        )
    }
}

/// One recorded transition, kept for logs and the capture manifest.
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
    pub records: Vec<TransitionRecord>,
}

impl<'a> BarrierBatch<'a> {
    /// Declares the next use of `image`. `discard` says the old contents are not needed (the
    /// pass clears or overwrites everything), which lets the layout start from UNDEFINED.
    pub fn use_image(&mut self, image: &Image, next: ImageUse, discard: bool) {
        let prev = image.last_use();
        image.set_last_use(next);
        // Two reads in the same layout need no barrier; anything involving a write does.
        if prev == next && !next.writes() {
            return;
        }
        let old_layout = if discard { vk::ImageLayout::UNDEFINED } else { prev.layout() };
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
                .subresource_range(image.full_range()),
        );
        self.records.push(TransitionRecord { image: image.name().to_string(), from: prev, to: next });
    }

    pub fn is_empty(&self) -> bool {
        self.images.is_empty()
    }

    /// Records the whole batch as one vkCmdPipelineBarrier2 (nothing when empty).
    pub fn record(&self, ctx: &Context, cmd: vk::CommandBuffer) {
        if self.images.is_empty() {
            return;
        }
        let dep = vk::DependencyInfo::default().image_memory_barriers(&self.images);
        // SAFETY: the barriers refer to live images owned by the caller.
        unsafe { ctx.cmds().pipeline_barrier2(cmd, &dep) };
    }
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
