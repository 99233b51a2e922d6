//! The scene's textures on the GPU, as the plan lays them out (plan::textures): its images,
//! downscaled where the plan says, one sampler per distinct sampler description, and the
//! image and sampler of each texture slot.

use super::conv;
use super::textures::{upload_textures, TextureUpload};
use crate::error::Result;
use crate::gpu::sampler::Sampler;
use crate::gpu::{Context, Image};
use crate::plan::textures::TexturePlan;
use crate::scene::texture::ImageData;
use crate::scene::{SamplerDesc, Scene};
use ash::vk;
use std::borrow::Cow;

/// The samplers and slots of the scene's textures (the images go into FrameImages).
pub struct TextureSet {
    pub samplers: Vec<Sampler>,
    /// The (image, sampler) of each texture slot.
    pub slots: Vec<(usize, usize)>,
    /// Bytes of the base levels uploaded.
    pub bytes: u64,
    /// GPU time of the uploads' copies.
    pub gpu_ms: Option<f64>,
    /// Wall time of the mip chains built on the CPU (None where none was).
    pub mips_cpu_ms: Option<f64>,
}

impl TextureSet {
    /// Uploads the images of `plan` and makes its samplers; returns the images with the set.
    pub fn upload(ctx: &Context, scene: &Scene, plan: &TexturePlan) -> Result<(TextureSet, Vec<Image>)> {
        // Images over the device's limit are downscaled once, up front.
        let data: Vec<Cow<ImageData>> = plan
            .images
            .iter()
            .map(|t| {
                let image = &scene.images[t.image];
                match (t.spec.width, t.spec.height) == (image.width, image.height) {
                    true => Cow::Borrowed(image),
                    false => Cow::Owned(downscale_to(image, (t.spec.width, t.spec.height))),
                }
            })
            .collect();
        let uploads: Vec<TextureUpload> =
            plan.images.iter().zip(&data).map(|(plan, data)| TextureUpload { plan, data }).collect();
        let uploaded = upload_textures(ctx, &uploads)?;
        let mut descs: Vec<SamplerDesc> = Vec::new();
        let mut slots = Vec::with_capacity(plan.slots.len());
        for &(image, desc) in &plan.slots {
            let sampler = descs.iter().position(|d| *d == desc).unwrap_or_else(|| {
                descs.push(desc);
                descs.len() - 1
            });
            slots.push((image, sampler));
        }
        let samplers = descs
            .iter()
            .enumerate()
            .map(|(i, d)| conv::sampler(ctx, &format!("sampler {i}"), d))
            .collect::<Result<Vec<_>>>()?;
        let bytes = data.iter().map(|d| d.rgba8.len() as u64).sum();
        let set = TextureSet { samplers, slots, bytes, gpu_ms: uploaded.gpu_ms, mips_cpu_ms: uploaded.mips_cpu_ms };
        Ok((set, uploaded.images))
    }

    /// The (view, sampler) of each texture slot: the shaders' texture array.
    pub fn bindings(&self, images: &[Image]) -> Vec<(vk::ImageView, vk::Sampler)> {
        self.slots.iter().map(|&(i, s)| (images[i].view(), self.samplers[s].raw)).collect()
    }
}

/// The image scaled to `(w, h)`.
fn downscale_to(img: &ImageData, (w, h): (u32, u32)) -> ImageData {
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
    fn a_flat_image_stays_flat_when_downscaled() {
        let img = ImageData::new("wide", 40, 20, vec![200; 40 * 20 * 4]);
        let small = downscale_to(&img, (16, 8));
        assert_eq!((small.width, small.height, small.rgba8.len()), (16, 8, 16 * 8 * 4));
        assert!(small.rgba8.iter().all(|&v| v == 200));
    }
}
