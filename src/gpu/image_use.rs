//! How a pass uses an image: one layout, one stage set and one access set per use. The image
//! remembers its last use per mip level and the barrier batch pairs it with the next one;
//! both depend on this file, which depends on neither.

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
    /// Sampled in the fragment and the tessellation-evaluation stage (textures, where a
    /// displaced material reads its height map there). Only on devices with tessellation.
    SampledByTessellation,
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
            ImageUse::SampledByFragment
            | ImageUse::SampledByGraphics
            | ImageUse::SampledByTessellation
            | ImageUse::SampledByCompute => vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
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
            ImageUse::SampledByTessellation => S::TESSELLATION_EVALUATION_SHADER | S::FRAGMENT_SHADER,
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
            ImageUse::SampledByFragment
            | ImageUse::SampledByGraphics
            | ImageUse::SampledByTessellation
            | ImageUse::SampledByCompute => A::SHADER_SAMPLED_READ,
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
