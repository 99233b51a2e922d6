//! The scene's environment on the GPU: a cube map with its full mip chain (RGBA16F, or the
//! file's own R8G8B8A8 codes for an 8-bit KTX2 cube), built once when the renderer is made,
//! and a lat-long map (with mips): the source itself, or one resampled from six faces.
//! `--env-map spherical` and textured scenes read it.
//!
//! The environment pass (passes::environment) converts a lat-long source into the cube's
//! level 0 on the GPU; six face images are uploaded into the cube as they are; the mip
//! passes build the chains. Only the images the plan uses are made (`--env-map spherical`
//! makes no cube); a scene without an environment gets neither, and runs no pass.

use super::conv;
use crate::error::Result;
use crate::gpu::image::Image;
use crate::gpu::sampler::Sampler;
use crate::gpu::Context;
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::textures::upload_into;
use crate::plan::resources::{ImageSpec, Resource};
use crate::plan::FramePlan;
use crate::reference::environment::radiance;
use crate::scene::environment::{lat_long_direction, EnvSource, Environment};
use crate::scene::texture::{Filter, SamplerDesc, Wrap};
use crate::scene::Scene;
use ash::vk;
use half::f16;
use half::slice::HalfFloatSliceExt;

/// The environment's images, made where the plan uses them; the renderer keeps them in its
/// FrameImages.
pub struct EnvImages {
    pub cube: Option<Image>,
    pub lat_long: Option<Image>,
}

/// The environment's samplers.
pub struct EnvironmentMaps {
    cube_sampler: Sampler,
    lat_long_sampler: Sampler,
    /// Whether the scene has an environment (else neither image exists).
    pub present: bool,
}

/// RGB texels, slice after slice, as RGBA16F with alpha 1, into a vector sized once and
/// converted a chunk at a time by `half`'s slice conversion, which uses the CPU's F16C
/// instructions where it has them. (Texel by texel, through `f16::from_f32`, converting the
/// skybox replica's 6x256x256 cube with its chain took 6 ms of its 130 ms one-frame render;
/// as a flat_map over chained, flattened levels, whose size is not known ahead, 16 ms.)
fn to_half<'a>(slices: impl Iterator<Item = &'a [[f32; 3]]> + Clone) -> Vec<f16> {
    const CHUNK: usize = 1024;
    let mut out = vec![f16::ZERO; slices.clone().map(<[_]>::len).sum::<usize>() * 4];
    let mut rgba = Vec::with_capacity(CHUNK * 4);
    let mut at = 0;
    for texels in slices.flat_map(|slice| slice.chunks(CHUNK)) {
        rgba.clear();
        rgba.extend(texels.iter().flat_map(|&[r, g, b]| [r, g, b, 1.0]));
        out[at..at + rgba.len()].convert_from_f32_slice(&rgba);
        at += rgba.len();
    }
    out
}

fn linear_sampler(ctx: &Context, name: &str, wrap_s: Wrap) -> Result<Sampler> {
    let desc = SamplerDesc {
        wrap_s,
        wrap_t: Wrap::ClampToEdge,
        mag: Filter::Linear,
        min: Filter::Linear,
        mipmap: Some(Filter::Linear),
        max_anisotropy: 1,
    };
    crate::gpu_scene::conv::sampler(ctx, name, &desc)
}

impl EnvironmentMaps {
    /// Makes the images the plan describes (ENV_CUBE and ENV_LAT_LONG, where it has them)
    /// and uploads their level 0: six faces into the cube, a lat-long source into the
    /// lat-long map, or a lat-long map resampled from six faces on the CPU. The cube of a
    /// lat-long source is the environment pass's to fill; every chain is a mip pass's.
    pub fn new(ctx: &Context, scene: &Scene, plan: &FramePlan) -> Result<(EnvironmentMaps, EnvImages)> {
        let env = scene.environment.as_ref();
        let cube_sampler = linear_sampler(ctx, "environment cube sampler", Wrap::ClampToEdge)?;
        // Longitude wraps around; latitude stops at the poles.
        let lat_long_sampler = linear_sampler(ctx, "environment lat-long sampler", Wrap::Repeat)?;
        let maps = EnvironmentMaps { cube_sampler, lat_long_sampler, present: env.is_some() };
        let mut images = EnvImages { cube: None, lat_long: None };
        let Some(env) = env else {
            return Ok((maps, images));
        };
        if let Some(spec) = plan.images.images(Resource::ENV_LAT_LONG).first() {
            let image = conv::image(ctx, spec)?;
            let (levels, texels) = lat_long_texels(env, spec);
            upload_into(ctx, &image, levels, bytemuck::cast_slice(&texels))?;
            images.lat_long = Some(image);
        }
        if let Some(spec) = plan.images.images(Resource::ENV_CUBE).first() {
            let image = conv::image(ctx, spec)?;
            if let EnvSource::Faces { faces, .. } = &env.source {
                match &env.rgba8 {
                    Some(codes) => upload_into(ctx, &image, env.own_levels(), &codes.bytes)?,
                    None => {
                        let levels = faces.iter().chain(&env.own_mips).map(Vec::as_slice);
                        upload_into(ctx, &image, env.own_levels(), bytemuck::cast_slice(&to_half(levels)))?
                    }
                }
            }
            images.cube = Some(image);
        }
        Ok((maps, images))
    }

    /// The sampler the environment pass reads the lat-long map with.
    pub fn lat_long_sampler(&self) -> &Sampler {
        &self.lat_long_sampler
    }

    /// The cube binding and the lat-long binding of the scene's descriptor set, where the
    /// images exist.
    pub fn bindings(&self, images: &FrameImages) -> [Option<(vk::ImageView, vk::Sampler)>; 2] {
        [
            images.one(Resource::ENV_CUBE).map(|c| (c.view(), self.cube_sampler.raw)),
            images.one(Resource::ENV_LAT_LONG).map(|l| (l.view(), self.lat_long_sampler.raw)),
        ]
    }
}

/// The lat-long map's texels as RGBA16F, its levels as the plan has room for them: the
/// source's (with the file's own levels), or for six faces a map resampled on the CPU
/// (bilinear within each face), level 0 only; with how many levels they hold.
fn lat_long_texels(env: &Environment, spec: &ImageSpec) -> (u32, Vec<f16>) {
    match &env.source {
        EnvSource::LatLong { texels, .. } => {
            let levels = std::iter::once(texels.as_slice()).chain(env.own_mips.iter().map(Vec::as_slice));
            (env.own_levels(), to_half(levels))
        }
        EnvSource::Faces { .. } => {
            let (w, h) = (spec.width, spec.height);
            let texels: Vec<[f32; 3]> = (0..h)
                .flat_map(|y| (0..w).map(move |x| (x, y)))
                .map(|(x, y)| {
                    let d =
                        lat_long_direction((f64::from(x) + 0.5) / f64::from(w), (f64::from(y) + 0.5) / f64::from(h));
                    radiance(env, glam::DVec3::from_array(d)).as_vec3().to_array()
                })
                .collect();
            (1, to_half(std::iter::once(texels.as_slice())))
        }
    }
}
