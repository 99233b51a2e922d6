//! The scene's textures on the GPU: one image per (scene image, colour space), downscaled to
//! the device's limit where needed, one sampler per distinct sampler description, and the
//! image and sampler of each texture slot.

use super::conv;
use super::textures::{upload_textures, TextureUpload};
use crate::error::Result;
use crate::gpu::sampler::Sampler;
use crate::gpu::{Context, Image};
use crate::scene::texture::ImageData;
use crate::scene::{SamplerDesc, Scene};
use crate::settings::{FilterOverride, MipGeneration, Transcode};
use ash::vk;
use std::collections::HashMap;

/// The scene's textures on the GPU: one image per (scene image, colour space), one sampler per
/// distinct sampler description, and the (view, sampler) pair of each texture slot.
pub struct TextureSet {
    /// Moved into FrameImages by the renderer.
    pub images: Vec<Image>,
    /// Per image: whether the mip pass builds its chain by blits.
    pub blit_chain: Vec<bool>,
    /// Whether some sampler filters anisotropically.
    pub anisotropic: bool,
    pub samplers: Vec<Sampler>,
    /// The (image, sampler) of each texture slot.
    pub slots: Vec<(usize, usize)>,
    pub bytes: u64,
    pub warnings: Vec<String>,
    /// GPU time of the uploads' copies.
    pub gpu_ms: Option<f64>,
    /// Wall time of the mip chains built on the CPU (None where none was).
    pub mips_cpu_ms: Option<f64>,
}

impl TextureSet {
    /// `texture_mips`: per scene texture, whether it gets a mip chain (plan::minification).
    pub fn upload(
        ctx: &Context,
        scene: &Scene,
        texture_mips: &[bool],
        filter: Option<FilterOverride>,
        mips: MipGeneration,
        transcode: Transcode,
    ) -> Result<TextureSet> {
        let limit = ctx.info().max_image_dimension_2d;
        let mut warnings = Vec::new();
        // Images over the device's limit are downscaled once, up front.
        let fitted: Vec<std::borrow::Cow<ImageData>> = scene
            .images
            .iter()
            .map(|img| {
                if img.width <= limit && img.height <= limit {
                    return std::borrow::Cow::Borrowed(img);
                }
                let scaled = downscale_to(img, limit);
                warnings.push(format!(
                    "image '{}' is {}x{}, over this device's limit of {limit}: downscaled to {}x{}",
                    img.name, img.width, img.height, scaled.width, scaled.height
                ));
                std::borrow::Cow::Owned(scaled)
            })
            .collect();

        let mut image_keys: HashMap<(usize, bool), usize> = HashMap::new();
        let mut uploads = Vec::new();
        let mut sampler_keys: HashMap<SamplerDesc, usize> = HashMap::new();
        let mut sampler_descs = Vec::new();
        let mut slots = Vec::new();
        for (t, texture) in scene.textures.iter().enumerate() {
            let desc = crate::plan::textures::sampler_of(filter, texture.sampler);
            let image = *image_keys.entry((texture.image, texture.srgb)).or_insert_with(|| {
                uploads.push(TextureUpload {
                    name: format!("{} ({})", fitted[texture.image].name, if texture.srgb { "sRGB" } else { "linear" }),
                    data: &fitted[texture.image],
                    srgb: texture.srgb,
                    mipmapped: false,
                });
                uploads.len() - 1
            });
            // An image shared by several textures gets a chain if any of them needs one.
            uploads[image].mipmapped |= texture_mips.get(t).copied().unwrap_or(true);
            let sampler = *sampler_keys.entry(desc).or_insert_with(|| {
                sampler_descs.push(desc);
                sampler_descs.len() - 1
            });
            slots.push((image, sampler));
        }
        let bytes = uploads.iter().map(|u| u.data.rgba8.len() as u64).sum();
        let uploaded = upload_textures(ctx, &uploads, mips, transcode)?;
        let anisotropic = sampler_descs.iter().any(|d| conv::is_anisotropic(ctx, d));
        let samplers = sampler_descs
            .iter()
            .enumerate()
            .map(|(i, d)| conv::sampler(ctx, &format!("sampler {i}"), d))
            .collect::<Result<Vec<_>>>()?;
        Ok(TextureSet {
            images: uploaded.images,
            blit_chain: uploaded.blit_chain,
            anisotropic,
            samplers,
            slots,
            bytes,
            warnings,
            gpu_ms: uploaded.gpu_ms,
            mips_cpu_ms: uploaded.mips_cpu_ms,
        })
    }

    /// The (view, sampler) of each texture slot: the shaders' texture array.
    pub fn bindings(&self, images: &[Image]) -> Vec<(vk::ImageView, vk::Sampler)> {
        self.slots.iter().map(|&(i, s)| (images[i].view(), self.samplers[s].raw)).collect()
    }
}

/// The image scaled so that neither side exceeds `limit`, keeping the aspect ratio.
fn downscale_to(img: &ImageData, limit: u32) -> ImageData {
    let scale = f64::from(limit) / f64::from(img.width.max(img.height));
    let w = ((f64::from(img.width) * scale).floor() as u32).clamp(1, limit);
    let h = ((f64::from(img.height) * scale).floor() as u32).clamp(1, limit);
    let Some(source) = image::RgbaImage::from_raw(img.width, img.height, img.rgba8.clone()) else {
        return img.clone(); // malformed: upload_textures reports it
    };
    let scaled = image::imageops::resize(&source, w, h, image::imageops::FilterType::Triangle);
    ImageData::new(img.name.clone(), w, h, scaled.into_raw())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn images_over_the_device_limit_shrink_to_fit_keeping_their_aspect() {
        let img = ImageData::new("wide", 40, 20, vec![200; 40 * 20 * 4]);
        let small = downscale_to(&img, 16);
        assert_eq!((small.width, small.height), (16, 8));
        assert_eq!(small.rgba8.len(), 16 * 8 * 4);
        assert!(small.rgba8.iter().all(|&v| v == 200), "a flat image stays flat");
    }
}
