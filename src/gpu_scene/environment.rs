//! The scene's environment on the GPU: a cube map with its full mip chain (RGBA16F), built
//! once when the renderer is made, and a lat-long map (with mips): the source itself, or
//! one resampled from six faces. `--env-map spherical` and textured scenes read it.
//!
//! The environment pass converts a lat-long source on the GPU (shaders/env_convert.comp, one
//! compute dispatch over the six faces of level 0), then blits the mip chain; six face
//! images are uploaded into the cube as they are. Only the images something reads are made
//! (`--env-map spherical` makes no cube); a scene without an environment gets neither, and
//! runs no pass.

use crate::error::{Error, Result};
use crate::gpu::descriptors::{DescriptorSet, SampledImagesBinding};
use crate::gpu::image::{mip_count, Image, ImageDesc};
use crate::gpu::pipeline::{Pipeline, PipelineLayout, Specialization};
use crate::gpu::queries::Timestamps;
use crate::gpu::sampler::Sampler;
use crate::gpu::shader::ShaderModule;
use crate::gpu::texture::{record_mip_chain, upload_half_float};
use crate::gpu::Context;
use crate::plan::features::{EnvRead, SceneBindings};
use crate::reference::environment::radiance;
use crate::scene::environment::{lat_long_direction, EnvSource, Environment};
use crate::scene::texture::{Filter, SamplerDesc, Wrap};
use crate::shaders;
use ash::vk;
use half::f16;

/// The largest `--env-res`.
pub const MAX_FACE_SIZE: u32 = 4096;

pub struct EnvironmentMaps {
    /// Made when something reads it (plan::features::SceneBindings).
    pub cube: Option<Image>,
    pub lat_long: Option<Image>,
    cube_sampler: Sampler,
    lat_long_sampler: Sampler,
    /// Whether the scene has an environment (else neither image exists).
    pub present: bool,
    /// GPU time of the conversion and mip blits, when there was a conversion and timestamps.
    pub conversion_ms: Option<f64>,
}

fn to_half(texels: impl Iterator<Item = [f32; 3]>) -> Vec<f16> {
    texels.flat_map(|[r, g, b]| [f16::from_f32(r), f16::from_f32(g), f16::from_f32(b), f16::ONE]).collect()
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
    Sampler::new(ctx, name, &desc)
}

impl EnvironmentMaps {
    /// `face_size`: `--env-res`, or None for the source's natural size. `needs` says which
    /// images something reads (plan::features): only those are made.
    pub fn new(
        ctx: &Context,
        env: Option<&Environment>,
        face_size: Option<u32>,
        needs: &SceneBindings,
    ) -> Result<EnvironmentMaps> {
        let cube_sampler = linear_sampler(ctx, "environment cube sampler", Wrap::ClampToEdge)?;
        // Longitude wraps around; latitude stops at the poles.
        let lat_long_sampler = linear_sampler(ctx, "environment lat-long sampler", Wrap::Repeat)?;
        let mut maps = EnvironmentMaps {
            cube: None,
            lat_long: None,
            cube_sampler,
            lat_long_sampler,
            present: env.is_some(),
            conversion_ms: None,
        };
        let Some(env) = env else {
            return Ok(maps);
        };
        let size = face_size.unwrap_or_else(|| env.natural_face_size()).clamp(1, MAX_FACE_SIZE);
        match &env.source {
            EnvSource::Faces { size: n, faces } => {
                if face_size.is_some_and(|s| s != *n) {
                    return Err(Error::Usage(format!(
                        "--env-res {size}: {} is a set of {n}x{n} faces, which are used at their own size",
                        env.name
                    )));
                }
                if needs.env_cube {
                    let texels = to_half(faces.iter().flat_map(|f| f.iter().copied()));
                    let name = format!("environment cube '{}'", env.name);
                    maps.cube = Some(upload_half_float(ctx, &name, (*n, *n), true, &texels)?);
                }
                if needs.env_lat_long_image {
                    // A lat-long map of the faces, 4N x 2N, resampled on the CPU (bilinear
                    // within each face): what --env-map spherical and textured scenes read.
                    let (w, h) = ((4 * n).min(4096), (2 * n).min(2048));
                    let lat_long_texels = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| {
                        let d = lat_long_direction(
                            (f64::from(x) + 0.5) / f64::from(w),
                            (f64::from(y) + 0.5) / f64::from(h),
                        );
                        radiance(env, glam::DVec3::from_array(d)).as_vec3().to_array()
                    });
                    let name = format!("environment lat-long '{}' (from its faces)", env.name);
                    maps.lat_long = Some(upload_half_float(ctx, &name, (w, h), false, &to_half(lat_long_texels))?);
                }
            }
            EnvSource::LatLong { width, height, texels } => {
                let lat_long = upload_half_float(
                    ctx,
                    &format!("environment lat-long '{}'", env.name),
                    (*width, *height),
                    false,
                    &to_half(texels.iter().copied()),
                )?;
                if needs.env_cube {
                    let cube = Image::new(
                        ctx,
                        &ImageDesc {
                            name: &format!("environment cube '{}'", env.name),
                            format: vk::Format::R16G16B16A16_SFLOAT,
                            width: size,
                            height: size,
                            usage: vk::ImageUsageFlags::STORAGE
                                | vk::ImageUsageFlags::SAMPLED
                                | vk::ImageUsageFlags::TRANSFER_SRC
                                | vk::ImageUsageFlags::TRANSFER_DST,
                            mip_levels: mip_count(size, size),
                            cube: true,
                        },
                    )?;
                    // The lat-long level whose texels (2 pi / width radians at the equator)
                    // are as large as a cube texel at a face's centre ((pi / 2) / size).
                    let lod = (f64::from(*width) / (4.0 * f64::from(size))).log2().max(0.0) as f32;
                    maps.conversion_ms = convert(ctx, &maps.lat_long_sampler, &lat_long, &cube, size, lod)?;
                    maps.cube = Some(cube);
                }
                maps.lat_long = Some(lat_long);
            }
        }
        Ok(maps)
    }

    /// The cube binding and the lat-long binding of the scene's descriptor set, where the
    /// images exist.
    /// The face size N that the shaders count levels in (env_face_size in env_lookup.glsl):
    /// the cube's, or the lat-long map's width / 4; None when `source` was not made.
    pub fn face_size(&self, source: EnvRead) -> Option<u32> {
        match source {
            EnvRead::Cube => self.cube.as_ref().map(|c| c.extent().width),
            EnvRead::LatLong => self.lat_long.as_ref().map(|m| m.extent().width / 4),
            EnvRead::None => None,
        }
    }

    pub fn bindings(&self) -> [Option<(vk::ImageView, vk::Sampler)>; 2] {
        [
            self.cube.as_ref().map(|c| (c.view(), self.cube_sampler.raw)),
            self.lat_long.as_ref().map(|l| (l.view(), self.lat_long_sampler.raw)),
        ]
    }
}

/// The environment pass: lat-long into the cube's level 0, then the mip chain.
fn convert(
    ctx: &Context,
    sampler: &Sampler,
    lat_long: &Image,
    cube: &Image,
    size: u32,
    lod: f32,
) -> Result<Option<f64>> {
    let level0 = cube.level_view(0)?;
    let set = DescriptorSet::new(
        ctx,
        "environment conversion",
        &[],
        &[
            SampledImagesBinding {
                binding: 0,
                stages: vk::ShaderStageFlags::COMPUTE,
                images: vec![(lat_long.view(), sampler.raw)],
                storage: false,
            },
            SampledImagesBinding {
                binding: 1,
                stages: vk::ShaderStageFlags::COMPUTE,
                images: vec![(level0.raw, vk::Sampler::null())],
                storage: true,
            },
        ],
    )?;
    let layout = PipelineLayout::new(ctx, "environment conversion layout", &[set.layout], 16)?;
    let module = ShaderModule::new(ctx, "env_convert.comp", shaders::ENV_CONVERT_COMP)?;
    let pipeline = Pipeline::compute(ctx, "environment conversion", &module, &layout, &Specialization::new(&[]))?;
    let mut timestamps = Timestamps::new(ctx, 1)?;
    ctx.submit_and_wait("environment pass", |cmd| {
        let device = ctx.device();
        if let Some(ts) = timestamps.as_mut() {
            ts.reset(cmd);
        }
        let span = timestamps.as_mut().and_then(|ts| ts.begin(cmd, "environment"));
        let whole = cube.full_range();
        let to_general = [vk::ImageMemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::NONE)
            .dst_stage_mask(vk::PipelineStageFlags2::COMPUTE_SHADER)
            .dst_access_mask(vk::AccessFlags2::SHADER_STORAGE_WRITE)
            .old_layout(vk::ImageLayout::UNDEFINED)
            .new_layout(vk::ImageLayout::GENERAL)
            .image(cube.raw())
            .subresource_range(whole)];
        let to_transfer = [vk::ImageMemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::COMPUTE_SHADER)
            .src_access_mask(vk::AccessFlags2::SHADER_STORAGE_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)
            .dst_access_mask(vk::AccessFlags2::TRANSFER_READ | vk::AccessFlags2::TRANSFER_WRITE)
            .old_layout(vk::ImageLayout::GENERAL)
            .new_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
            .image(cube.raw())
            .subresource_range(whole)];
        let push = [size, lod.to_bits(), 0, 0];
        // SAFETY: every object outlives the submission, which is waited on.
        unsafe {
            ctx.cmds().pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&to_general));
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, pipeline.raw);
            device.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::COMPUTE, layout.raw, 0, &[set.set], &[]);
            device.cmd_push_constants(
                cmd,
                layout.raw,
                vk::ShaderStageFlags::ALL_GRAPHICS | vk::ShaderStageFlags::COMPUTE,
                0,
                bytemuck::cast_slice(&push),
            );
            device.cmd_dispatch(cmd, size.div_ceil(8), size.div_ceil(8), 6);
            ctx.cmds().pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&to_transfer));
        }
        record_mip_chain(ctx, cmd, cube);
        if let (Some(ts), Some(span)) = (timestamps.as_mut(), span) {
            ts.end(cmd, span);
        }
        Ok(())
    })?;
    cube.set_last_use(crate::gpu::barriers::ImageUse::SampledByGraphics);
    Ok(match &timestamps {
        Some(ts) => ts.read_ms()?.first().map(|(_, ms)| *ms),
        None => None,
    })
}
