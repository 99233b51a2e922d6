//! Every mapping from the scene's sampler and texture types to Vulkan's, in one place.

use crate::error::Result;
use crate::gpu::sampler::{Sampler, SamplerInfo};
use crate::gpu::Context;
use crate::scene::texture::{Filter, SamplerDesc, Wrap};
use ash::vk;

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
