//! The frame's shadow maps: one D32 depth image per shadow-casting light of the plan, with
//! the light's view, and the sampler the forward pass reads them through. A frame whose plan
//! has no shadow pass creates no depth image: the shader's shadow-map binding then holds a
//! 1x1 placeholder that the compiled-out shadow code never reads.

use crate::error::Result;
use crate::gpu::image::{Image, ImageDesc};
use crate::gpu::sampler::Sampler;
use crate::gpu::texture::{upload_textures, TextureUpload};
use crate::gpu::Context;
use crate::plan::FramePlan;
use crate::scene::texture::{Filter, ImageData, SamplerDesc, Wrap};
use crate::scene::{LightKind, Scene};
use crate::settings::{MipGeneration, Settings};
use crate::shadow::views::{self, Bounds, LightView};
use ash::vk;
use glam::DVec3;

pub const SHADOW_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// One light's shadow map.
pub struct ShadowMap {
    pub light: usize,
    pub view: LightView,
    pub image: Image,
}

pub struct ShadowMaps {
    pub maps: Vec<ShadowMap>,
    placeholder: Option<Image>,
    sampler: Sampler,
}

impl ShadowMaps {
    pub fn new(ctx: &Context, scene: &Scene, settings: &Settings, plan: &FramePlan) -> Result<ShadowMaps> {
        let bounds = scene_bounds(scene);
        let res = settings.shadow_res;
        let mut maps = Vec::new();
        for light in plan.shadow_lights() {
            let view = match scene.lights[light].kind {
                LightKind::Directional { direction } => views::directional(direction.as_dvec3(), &bounds, res),
                LightKind::Spot { position, direction, outer_cone, .. } => {
                    views::spot(position.as_dvec3(), direction.as_dvec3(), f64::from(outer_cone), &bounds, res)
                }
                LightKind::Point { .. } => unreachable!("the plan gives point lights no shadow map yet"),
            };
            let image = Image::new(
                ctx,
                &ImageDesc {
                    name: &format!("shadow map: light {light} '{}'", scene.lights[light].name),
                    format: SHADOW_FORMAT,
                    width: res,
                    height: res,
                    usage: vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
                    mip_levels: 1,
                },
            )?;
            maps.push(ShadowMap { light, view, image });
        }
        let placeholder = if maps.is_empty() {
            let one = ImageData { name: "no shadow map".into(), width: 1, height: 1, rgba8: vec![255; 4] };
            let upload =
                TextureUpload { name: "no shadow map (placeholder)".into(), data: &one, srgb: false, mipmapped: false };
            upload_textures(ctx, &[upload], MipGeneration::Blit)?.pop()
        } else {
            None
        };
        // The shader reads texels with texelFetch: the sampler only has to exist.
        let nearest = SamplerDesc {
            wrap_s: Wrap::ClampToEdge,
            wrap_t: Wrap::ClampToEdge,
            mag: Filter::Nearest,
            min: Filter::Nearest,
            mipmap: None,
            max_anisotropy: 1,
        };
        let sampler = Sampler::new(ctx, "shadow map sampler", &nearest)?;
        Ok(ShadowMaps { maps, placeholder, sampler })
    }

    /// The images the shadow-map binding holds, in map order (the placeholder when empty).
    pub fn bindings(&self) -> Vec<(vk::ImageView, vk::Sampler)> {
        let images = self.maps.iter().map(|m| &m.image).chain(self.placeholder.as_ref());
        images.map(|i| (i.view(), self.sampler.raw)).collect()
    }

    /// Every image the forward pass samples through the binding.
    pub fn sampled_images(&self) -> impl Iterator<Item = &Image> {
        self.maps.iter().map(|m| &m.image).chain(self.placeholder.as_ref())
    }
}

/// The scene's world-space bounds in f64; a scene without geometry gets a unit box.
pub fn scene_bounds(scene: &Scene) -> Bounds {
    match scene.bounds() {
        Some((lo, hi)) => Bounds { min: lo.as_dvec3(), max: hi.as_dvec3() },
        None => Bounds { min: DVec3::splat(-1.0), max: DVec3::splat(1.0) },
    }
}
