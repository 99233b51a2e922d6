//! Every mapping from the scene's and the plan's types to Vulkan's, in one place: samplers,
//! formats, image usages and shapes, and the one function that makes the plan's images.

use crate::error::Result;
use crate::gpu::image::{Image, ImageDesc, ImageShape};
use crate::gpu::sampler::{Sampler, SamplerInfo};
use crate::gpu::Context;
use crate::plan::resources::{Format, ImageSpec, Shape, Usage};
use crate::scene::texture::{Filter, SamplerDesc, Wrap};
use ash::vk;

pub fn format(format: Format) -> vk::Format {
    match format {
        Format::Rgba8Unorm => vk::Format::R8G8B8A8_UNORM,
        Format::Rgba8Srgb => vk::Format::R8G8B8A8_SRGB,
        Format::Bc7Unorm => vk::Format::BC7_UNORM_BLOCK,
        Format::Bc7Srgb => vk::Format::BC7_SRGB_BLOCK,
        Format::Rgba16F => vk::Format::R16G16B16A16_SFLOAT,
        Format::Rgba32F => vk::Format::R32G32B32A32_SFLOAT,
        Format::R8Unorm => vk::Format::R8_UNORM,
        Format::R16F => vk::Format::R16_SFLOAT,
        Format::R32F => vk::Format::R32_SFLOAT,
        Format::D16 => vk::Format::D16_UNORM,
        Format::D32 => vk::Format::D32_SFLOAT,
    }
}

pub fn usage(usage: Usage) -> vk::ImageUsageFlags {
    [
        (Usage::COLOUR_TARGET, vk::ImageUsageFlags::COLOR_ATTACHMENT),
        (Usage::DEPTH_TARGET, vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT),
        (Usage::SAMPLED, vk::ImageUsageFlags::SAMPLED),
        (Usage::STORAGE, vk::ImageUsageFlags::STORAGE),
        (Usage::TRANSFER_SRC, vk::ImageUsageFlags::TRANSFER_SRC),
        (Usage::TRANSFER_DST, vk::ImageUsageFlags::TRANSFER_DST),
    ]
    .into_iter()
    .filter(|(u, _)| usage.contains(*u))
    .fold(vk::ImageUsageFlags::empty(), |flags, (_, f)| flags | f)
}

fn shape(shape: Shape) -> ImageShape {
    match shape {
        Shape::Flat => ImageShape::Flat,
        Shape::Cube => ImageShape::Cube,
        Shape::Volume { depth } => ImageShape::Volume { depth },
    }
}

/// An image as the plan describes it: the one way the renderer makes the images of a frame.
pub fn image(ctx: &Context, spec: &ImageSpec) -> Result<Image> {
    Image::new(
        ctx,
        &ImageDesc {
            name: &spec.name,
            format: format(spec.format),
            width: spec.width,
            height: spec.height,
            usage: usage(spec.usage),
            mip_levels: spec.levels,
            shape: shape(spec.shape),
        },
    )
}

fn filter(f: Filter) -> vk::Filter {
    match f {
        Filter::Nearest => vk::Filter::NEAREST,
        Filter::Linear => vk::Filter::LINEAR,
    }
}

fn mipmap_mode(f: Filter) -> vk::SamplerMipmapMode {
    match f {
        Filter::Nearest => vk::SamplerMipmapMode::NEAREST,
        Filter::Linear => vk::SamplerMipmapMode::LINEAR,
    }
}

fn address(w: Wrap) -> vk::SamplerAddressMode {
    match w {
        Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
        Wrap::MirroredRepeat => vk::SamplerAddressMode::MIRRORED_REPEAT,
        Wrap::ClampToEdge => vk::SamplerAddressMode::CLAMP_TO_EDGE,
    }
}

/// A scene (glTF) sampler in Vulkan's terms.
pub fn sampler_info(desc: &SamplerDesc) -> SamplerInfo {
    SamplerInfo {
        mag: filter(desc.mag),
        min: filter(desc.min),
        mipmap: desc.mipmap.map(mipmap_mode),
        address_u: address(desc.wrap_s),
        address_v: address(desc.wrap_t),
        // glTF samplers are 2D: the third axis and the border are never read.
        address_w: vk::SamplerAddressMode::REPEAT,
        border: vk::BorderColor::FLOAT_TRANSPARENT_BLACK,
        max_anisotropy: desc.max_anisotropy,
    }
}

/// A sampler made from a scene sampler description.
pub fn sampler(ctx: &Context, name: &str, desc: &SamplerDesc) -> Result<Sampler> {
    Sampler::new(ctx, name, &sampler_info(desc))
}

/// Whether a sampler made from `desc` filters anisotropically on this device.
pub fn is_anisotropic(ctx: &Context, desc: &SamplerDesc) -> bool {
    Sampler::is_anisotropic(ctx, &sampler_info(desc))
}
