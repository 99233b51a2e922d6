//! The scene's environment on the GPU: a cube map with its full mip chain (RGBA16F, or the
//! file's own R8G8B8A8 codes for an 8-bit KTX2 cube), built once when the renderer is made,
//! and a lat-long map (with mips): the source itself, or one resampled from six faces.
//! `--env-map spherical` and textured scenes read it.
//!
//! The environment pass (passes::environment) converts a lat-long source into the cube's
//! level 0 on the GPU; six face images are uploaded into the cube as they are; the mip
//! passes build the chains. Only the images the plan uses are made (`--env-map spherical`
//! makes no cube); a scene without an environment gets neither, and runs no pass.

use crate::error::{Error, Result};
use crate::gpu::image::Image;
use crate::gpu::sampler::Sampler;
use crate::gpu::Context;
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::textures::{half_float_image, rgba_image};
use crate::plan::environment::{cube_size, lat_long_size};
use crate::plan::resources::Resource;
use crate::plan::FramePlan;
use crate::reference::environment::radiance;
use crate::scene::environment::{lat_long_direction, EnvSource, Environment};
use crate::scene::texture::{Filter, SamplerDesc, Wrap};
use crate::scene::Scene;
use crate::settings::Settings;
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
    /// Makes the images the plan uses (plan::FramePlan::uses) and uploads their level 0:
    /// six faces into the cube, a lat-long source into the lat-long map, or a lat-long map
    /// resampled from six faces on the CPU. The cube of a lat-long source is the environment
    /// pass's to fill; every chain is a mip pass's.
    pub fn new(
        ctx: &Context,
        scene: &Scene,
        settings: &Settings,
        plan: &FramePlan,
    ) -> Result<(EnvironmentMaps, EnvImages)> {
        let env = scene.environment.as_ref();
        let cube_sampler = linear_sampler(ctx, "environment cube sampler", Wrap::ClampToEdge)?;
        // Longitude wraps around; latitude stops at the poles.
        let lat_long_sampler = linear_sampler(ctx, "environment lat-long sampler", Wrap::Repeat)?;
        let maps = EnvironmentMaps { cube_sampler, lat_long_sampler, present: env.is_some() };
        let mut images = EnvImages { cube: None, lat_long: None };
        let Some(env) = env else {
            return Ok((maps, images));
        };
        if let (EnvSource::Faces { size: n, .. }, Some(asked)) = (&env.source, settings.env_res) {
            if asked != *n {
                return Err(Error::Usage(format!(
                    "--env-res {asked}: {} is a set of {n}x{n} faces, which are used at their own size",
                    env.name
                )));
            }
        }
        if plan.uses(Resource::EnvLatLong) {
            images.lat_long = Some(lat_long_image(ctx, env)?);
        }
        if plan.uses(Resource::EnvCube) {
            let n = cube_size(env, settings);
            let name = format!("environment cube '{}'", env.name);
            images.cube = Some(match &env.source {
                EnvSource::Faces { faces, .. } => match &env.rgba8 {
                    Some(codes) => {
                        let format = if codes.srgb { vk::Format::R8G8B8A8_SRGB } else { vk::Format::R8G8B8A8_UNORM };
                        rgba_image(ctx, &name, ((n, n), true), format, Some(&codes.bytes), env.own_levels())?
                    }
                    None => {
                        let levels = faces.iter().chain(&env.own_mips).map(Vec::as_slice);
                        half_float_image(ctx, &name, (n, n), true, Some(&to_half(levels)), env.own_levels())?
                    }
                },
                EnvSource::LatLong { .. } => half_float_image(ctx, &name, (n, n), true, None, 1)?,
            });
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
            images.env_cube.as_ref().map(|c| (c.view(), self.cube_sampler.raw)),
            images.env_lat_long.as_ref().map(|l| (l.view(), self.lat_long_sampler.raw)),
        ]
    }
}

/// The lat-long map with room for its chain, level 0 uploaded: the source, or for six faces
/// a 4N x 2N map resampled on the CPU (bilinear within each face).
fn lat_long_image(ctx: &Context, env: &Environment) -> Result<Image> {
    let (w, h) = lat_long_size(env);
    match &env.source {
        EnvSource::LatLong { texels, .. } => {
            let name = format!("environment lat-long '{}'", env.name);
            let levels = std::iter::once(texels.as_slice()).chain(env.own_mips.iter().map(Vec::as_slice));
            half_float_image(ctx, &name, (w, h), false, Some(&to_half(levels)), env.own_levels())
        }
        EnvSource::Faces { .. } => {
            let texels: Vec<[f32; 3]> = (0..h)
                .flat_map(|y| (0..w).map(move |x| (x, y)))
                .map(|(x, y)| {
                    let d =
                        lat_long_direction((f64::from(x) + 0.5) / f64::from(w), (f64::from(y) + 0.5) / f64::from(h));
                    radiance(env, glam::DVec3::from_array(d)).as_vec3().to_array()
                })
                .collect();
            let name = format!("environment lat-long '{}' (from its faces)", env.name);
            half_float_image(ctx, &name, (w, h), false, Some(&to_half(std::iter::once(texels.as_slice()))), 1)
        }
    }
}
