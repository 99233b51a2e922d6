//! Samplers from the scene's sampler descriptions (glTF wrap and filter modes).

use super::context::Context;
use super::deferred::Retired;
use crate::error::{Result, VkContext};
use crate::scene::texture::{Filter, SamplerDesc, Wrap};
use ash::vk;

pub struct Sampler {
    ctx: Context,
    pub raw: vk::Sampler,
}

fn filter(f: Filter) -> vk::Filter {
    match f {
        Filter::Nearest => vk::Filter::NEAREST,
        Filter::Linear => vk::Filter::LINEAR,
    }
}

fn address(w: Wrap) -> vk::SamplerAddressMode {
    match w {
        Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
        Wrap::MirroredRepeat => vk::SamplerAddressMode::MIRRORED_REPEAT,
        Wrap::ClampToEdge => vk::SamplerAddressMode::CLAMP_TO_EDGE,
    }
}

impl Sampler {
    /// Whether a sampler made from `desc` filters anisotropically: only when the device has
    /// the feature, clamped to its limit.
    pub fn is_anisotropic(ctx: &Context, desc: &SamplerDesc) -> bool {
        let max_anisotropy = (desc.max_anisotropy as f32).min(ctx.info().max_anisotropy);
        desc.max_anisotropy > 1 && ctx.info().sampler_anisotropy && max_anisotropy > 1.0
    }

    pub fn new(ctx: &Context, name: &str, desc: &SamplerDesc) -> Result<Sampler> {
        let max_anisotropy = (desc.max_anisotropy as f32).min(ctx.info().max_anisotropy);
        let anisotropic = Sampler::is_anisotropic(ctx, desc);
        let (mipmap_mode, max_lod) = match desc.mipmap {
            Some(Filter::Nearest) => (vk::SamplerMipmapMode::NEAREST, vk::LOD_CLAMP_NONE),
            Some(Filter::Linear) => (vk::SamplerMipmapMode::LINEAR, vk::LOD_CLAMP_NONE),
            // Level 0 only: glTF's NEAREST and LINEAR minification filters.
            None => (vk::SamplerMipmapMode::NEAREST, 0.0),
        };
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(filter(desc.mag))
            .min_filter(filter(desc.min))
            .mipmap_mode(mipmap_mode)
            .address_mode_u(address(desc.wrap_s))
            .address_mode_v(address(desc.wrap_t))
            .address_mode_w(vk::SamplerAddressMode::REPEAT)
            .anisotropy_enable(anisotropic)
            .max_anisotropy(if anisotropic { max_anisotropy } else { 1.0 })
            .min_lod(0.0)
            .max_lod(max_lod);
        // SAFETY: valid device and create info.
        let raw = unsafe { ctx.device().create_sampler(&info, None) }.vk("vkCreateSampler")?;
        ctx.set_name(raw, name);
        Ok(Sampler { ctx: ctx.clone(), raw })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        self.ctx.retire(Retired::Sampler(self.raw));
    }
}
