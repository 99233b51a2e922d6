//! The scene's textures on the GPU, decided: one image per (scene image, colour space), in
//! the order textures first use them, each with its size (within the device's largest
//! image), its format (RGBA8, or BC7 for a KTX2 where the device samples it and nothing has
//! to be built from it), where its levels come from (none, blits, the CPU's box filter, the
//! file's own), and each texture slot's image and sampler under `--filter`. The upload
//! follows this and the mip pass builds the blitted chains; `blinn plan` lists it.

use super::minification::MipNeed;
use super::resources::{full_chain, Access, Format, ImageSpec, Resource, Shape, Usage, Use};
use super::{DeviceLimits, MipTarget, PassKind, PlannedPass};
use crate::error::{Error, Result};
use crate::scene::texture::{Filter, ImageData};
use crate::scene::{SamplerDesc, Scene};
use crate::settings::{FilterOverride, MipGeneration, Settings, Transcode};

/// Where an image's levels below the base come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MipSource {
    /// One level only.
    None,
    /// A chain of linear blits on the GPU (the mip pass).
    Blit,
    /// Computed on the CPU (scene::mips) and copied with the base level.
    Cpu,
    /// The file's own levels (a KTX2's), copied as they are.
    Own,
}

/// One texture image as it is uploaded.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureImage {
    /// The scene image it holds, and whether it is read as sRGB.
    pub image: usize,
    pub srgb: bool,
    pub spec: ImageSpec,
    pub mips: MipSource,
}

impl TextureImage {
    /// The levels copied from the host: the base, or every level built on the CPU or carried
    /// by the file.
    pub fn copied_levels(&self) -> u32 {
        match self.mips {
            MipSource::None | MipSource::Blit => 1,
            MipSource::Cpu | MipSource::Own => self.spec.levels,
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct TexturePlan {
    pub images: Vec<TextureImage>,
    /// Per scene texture: its image (an index into `images`) and its sampler.
    pub slots: Vec<(usize, SamplerDesc)>,
    /// Some sampler filters anisotropically on this device (the forward shader's ANISOTROPIC).
    pub anisotropic: bool,
    /// Images over the device's largest size, downscaled.
    pub warnings: Vec<String>,
}

impl TexturePlan {
    /// The images' specs, the TEXTURES resource.
    pub fn specs(&self) -> Vec<ImageSpec> {
        self.images.iter().map(|t| t.spec.clone()).collect()
    }

    /// The usages the plan's accesses gave the TEXTURES resource's images (ResourceTable::
    /// finish), which the upload makes them with.
    pub fn take_usages(&mut self, finished: &[ImageSpec]) {
        for (image, spec) in self.images.iter_mut().zip(finished) {
            image.spec.usage = spec.usage;
        }
    }

    /// Per image: whether the mip pass blits its chain.
    pub fn blitted(&self) -> Vec<bool> {
        self.images.iter().map(|t| t.mips == MipSource::Blit).collect()
    }
}

/// The sampler of a texture whose file asks for `file`, under `--filter` (which keeps the
/// file's wrap modes).
pub fn sampler_of(filter: Option<FilterOverride>, file: SamplerDesc) -> SamplerDesc {
    let Some(filter) = filter else { return file };
    let (texel, mipmap) = match filter {
        // The notes' point sampling and bilinear filtering read the base level only.
        FilterOverride::Nearest => (Filter::Nearest, None),
        FilterOverride::Bilinear => (Filter::Linear, None),
        // EWA fetches texels itself; the sampler only has to allow every level.
        FilterOverride::Ewa => (Filter::Nearest, Some(Filter::Nearest)),
        _ => (Filter::Linear, Some(Filter::Linear)),
    };
    SamplerDesc { mag: texel, min: texel, mipmap, max_anisotropy: filter.anisotropy(), ..file }
}

/// The size an image of `width` x `height` is uploaded at on a device whose images are at
/// most `limit` a side: its own, or scaled down to fit, keeping the aspect ratio.
pub fn fitted_size(width: u32, height: u32, limit: u32) -> (u32, u32) {
    if width <= limit && height <= limit {
        return (width, height);
    }
    let scale = f64::from(limit) / f64::from(width.max(height));
    let side = |n: u32| ((f64::from(n) * scale).floor() as u32).clamp(1, limit);
    (side(width), side(height))
}

/// The textures of `scene` under `settings` on a device with `limits`, each texture's mip
/// chain as `needs` says.
pub fn plan(scene: &Scene, settings: &Settings, needs: &[MipNeed], limits: &DeviceLimits) -> Result<TexturePlan> {
    let mut plan = TexturePlan::default();
    let mut mipmapped: Vec<bool> = Vec::new();
    for (t, texture) in scene.textures.iter().enumerate() {
        let key = (texture.image, texture.srgb);
        let image = match plan.images.iter().position(|i| (i.image, i.srgb) == key) {
            Some(i) => i,
            None => {
                plan.images.push(TextureImage {
                    image: texture.image,
                    srgb: texture.srgb,
                    spec: ImageSpec::new("", Format::Rgba8Unorm, (1, 1), Shape::Flat),
                    mips: MipSource::None,
                });
                mipmapped.push(false);
                plan.images.len() - 1
            }
        };
        // An image shared by several textures gets a chain if any of them needs one.
        mipmapped[image] |= needs.get(t).is_none_or(|n| n.needs_chain());
        let sampler = sampler_of(settings.filter, texture.sampler);
        plan.anisotropic |= sampler.max_anisotropy > 1 && limits.max_anisotropy > 1;
        plan.slots.push((image, sampler));
    }
    for (image, mipmapped) in plan.images.iter_mut().zip(mipmapped) {
        let data = &scene.images[image.image];
        let (w, h) = fitted_size(data.width, data.height, limits.max_image_dimension_2d);
        if (w, h) != (data.width, data.height) {
            plan.warnings.push(format!(
                "image '{}' is {}x{}, over this device's limit of {}: downscaled to {w}x{h}",
                data.name, data.width, data.height, limits.max_image_dimension_2d
            ));
        }
        // A downscaled image keeps none of its file's levels.
        let own_levels = if (w, h) == (data.width, data.height) { data.own_levels() } else { 1 };
        let basis = data.basis.is_some() && own_levels == data.own_levels();
        *image =
            texture_image(data, (image.image, image.srgb), (w, h, own_levels, basis), mipmapped, settings, limits)?;
    }
    Ok(plan)
}

/// The decisions for one image outside a frame (a test kernel's texture), as `plan` makes
/// them for a scene's: under `settings`' `--mips` and `--transcode`, at its own size (or the
/// device's largest), with the usage a frame's texture has (sampled, uploaded, its chain
/// blitted, read back).
pub fn image_plan(
    data: &ImageData,
    srgb: bool,
    mipmapped: bool,
    settings: &Settings,
    limits: &DeviceLimits,
) -> Result<TextureImage> {
    let (w, h) = fitted_size(data.width, data.height, limits.max_image_dimension_2d);
    let own = if (w, h) == (data.width, data.height) { data.own_levels() } else { 1 };
    let size = (w, h, own, data.basis.is_some() && own == data.own_levels());
    let mut image = texture_image(data, (0, srgb), size, mipmapped, settings, limits)?;
    image.spec.usage = Usage::SAMPLED | Usage::TRANSFER_SRC | Usage::TRANSFER_DST;
    Ok(image)
}

/// One image's decisions: `size` is (width, height, the levels the file carries, whether it
/// is a KTX2 that can be transcoded).
fn texture_image(
    data: &ImageData,
    (image, srgb): (usize, bool),
    (w, h, own_levels, basis): (u32, u32, u32, bool),
    mipmapped: bool,
    settings: &Settings,
    limits: &DeviceLimits,
) -> Result<TextureImage> {
    let rgba8 = if srgb { Format::Rgba8Srgb } else { Format::Rgba8Unorm };
    let generation = match settings.mips {
        MipGeneration::Auto if limits.cpu_device => MipGeneration::Cpu,
        MipGeneration::Auto => MipGeneration::Blit,
        chosen => chosen,
    };
    let mips = match (mipmapped && full_chain(w, h) > 1, generation) {
        (false, _) => MipSource::None,
        (true, _) if own_levels > 1 => MipSource::Own,
        (true, MipGeneration::Cpu) => MipSource::Cpu,
        (true, _) if limits.linear_blits.contains(rgba8) => MipSource::Blit,
        (true, _) => MipSource::Cpu,
    };
    let bc7 = if srgb { Format::Bc7Srgb } else { Format::Bc7Unorm };
    let samples_bc7 = limits.sampled_linear.contains(bc7);
    let use_bc7 = match (basis, settings.transcode) {
        (false, _) | (_, Transcode::Rgba8) => false,
        (true, Transcode::Auto) => matches!(mips, MipSource::None | MipSource::Own) && samples_bc7,
        (true, Transcode::Bc7) if !samples_bc7 => {
            return Err(Error::Usage(format!(
                "--transcode bc7: this device cannot sample BC7 with linear filtering (texture {}); use --transcode \
                 auto or rgba8",
                data.name
            )))
        }
        (true, Transcode::Bc7) if matches!(mips, MipSource::Blit | MipSource::Cpu) => {
            return Err(Error::Usage(format!(
                "--transcode bc7: texture {} is minified, and its KTX2 carries no mip levels to use, so blinn has to \
                 build a chain, which it does from RGBA8; use --transcode auto or rgba8",
                data.name
            )))
        }
        (true, Transcode::Bc7) => true,
    };
    let levels = match mips {
        MipSource::None => 1,
        MipSource::Own => own_levels,
        MipSource::Blit | MipSource::Cpu => full_chain(w, h),
    };
    let name = format!("{} ({})", data.name, if srgb { "sRGB" } else { "linear" });
    let format = if use_bc7 { bc7 } else { rgba8 };
    let spec = ImageSpec::new(name, format, (w, h), Shape::Flat).with_levels(levels).uploaded();
    Ok(TextureImage { image, srgb, spec, mips })
}

/// The textures' mip pass, where some texture needs a chain that its file does not carry:
/// it blits the chains that are blitted (the CPU's are uploaded with their base), and a
/// capture lists every chain under it.
pub fn mips_pass(scene: &Scene, settings: &Settings, needs: &[MipNeed]) -> Option<PlannedPass> {
    let own_levels = |t: usize| scene.images[scene.textures[t].image].own_levels();
    let chains = needs.iter().enumerate().filter(|&(t, n)| n.needs_chain() && own_levels(t) == 1).count();
    let how = match settings.mips {
        MipGeneration::Blit => "linear blits",
        MipGeneration::Auto => "blits on a GPU, a box filter on a CPU device",
        MipGeneration::Cpu => "box filter on the CPU",
    };
    (chains > 0).then(|| {
        PlannedPass::new(
            PassKind::Mips(MipTarget::Textures),
            format!("builds the mip chains of {chains} of {} texture(s) ({how}), once", needs.len()),
            vec![Use::new(Resource::TEXTURES, Access::MipBlits)],
        )
        .unread("nothing samples the textures")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn images_over_the_device_limit_shrink_to_fit_keeping_their_aspect() {
        assert_eq!(fitted_size(40, 20, 16), (16, 8));
        assert_eq!(fitted_size(16, 16, 16), (16, 16));
        assert_eq!(fitted_size(1, 100, 10), (1, 10));
    }
}
