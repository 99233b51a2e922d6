//! Samplers: RAII over vk::Sampler, named for validation messages and captures.

use super::context::Context;
use super::deferred::Retired;
use crate::error::{Result, VkContext};
use ash::vk;

pub struct Sampler {
    ctx: Context,
    pub raw: vk::Sampler,
}

/// How a sampler filters and addresses, in Vulkan's terms (gpu_scene::conv makes one from a
/// scene's sampler). `mipmap: None` samples level 0 only.
#[derive(Clone, Copy, Debug)]
pub struct SamplerInfo {
    pub mag: vk::Filter,
    pub min: vk::Filter,
    pub mipmap: Option<vk::SamplerMipmapMode>,
    pub address_u: vk::SamplerAddressMode,
    pub address_v: vk::SamplerAddressMode,
    /// The third axis, for volumes (2D images ignore it).
    pub address_w: vk::SamplerAddressMode,
    /// The colour CLAMP_TO_BORDER returns outside the image.
    pub border: vk::BorderColor,
    /// 1 for none; 2..16 for anisotropic filtering.
    pub max_anisotropy: u32,
}

impl SamplerInfo {
    /// Level 0 only, `filter` both ways, clamped to the edge on every axis: how the passes
    /// read their own images (AO, volumes, depth).
    pub fn clamped(filter: vk::Filter) -> SamplerInfo {
        let clamp = vk::SamplerAddressMode::CLAMP_TO_EDGE;
        SamplerInfo {
            mag: filter,
            min: filter,
            mipmap: None,
            address_u: clamp,
            address_v: clamp,
            address_w: clamp,
            border: vk::BorderColor::FLOAT_TRANSPARENT_BLACK,
            max_anisotropy: 1,
        }
    }
}

impl Sampler {
    /// Whether a sampler made from `desc` filters anisotropically: only when the device has
    /// the feature, clamped to its limit.
    pub fn is_anisotropic(ctx: &Context, desc: &SamplerInfo) -> bool {
        let max_anisotropy = (desc.max_anisotropy as f32).min(ctx.info().max_anisotropy);
        desc.max_anisotropy > 1 && ctx.info().sampler_anisotropy && max_anisotropy > 1.0
    }

    pub fn new(ctx: &Context, name: &str, desc: &SamplerInfo) -> Result<Sampler> {
        let max_anisotropy = (desc.max_anisotropy as f32).min(ctx.info().max_anisotropy);
        let anisotropic = Sampler::is_anisotropic(ctx, desc);
        let (mipmap_mode, max_lod) = match desc.mipmap {
            Some(mode) => (mode, vk::LOD_CLAMP_NONE),
            // Level 0 only: glTF's NEAREST and LINEAR minification filters.
            None => (vk::SamplerMipmapMode::NEAREST, 0.0),
        };
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(desc.mag)
            .min_filter(desc.min)
            .mipmap_mode(mipmap_mode)
            .address_mode_u(desc.address_u)
            .address_mode_v(desc.address_v)
            .address_mode_w(desc.address_w)
            .border_color(desc.border)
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
