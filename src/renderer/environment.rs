//! The scene's environment on the GPU: a cube map with its full mip chain (RGBA16F), built
//! once when the renderer is made, and a lat-long map (with mips): the source itself, or
//! one resampled from six faces. `--env-map spherical` and textured scenes read it.
//!
//! The environment pass converts a lat-long source on the GPU (shaders/env_convert.comp, one
//! compute dispatch over the six faces of level 0), then blits the mip chain; six face
//! images are uploaded into the cube as they are. A scene without an environment gets 1x1
//! placeholders that the compiled-out environment code never reads, and runs no pass.

use crate::error::{Error, Result};
use crate::gpu::descriptors::{DescriptorSet, SampledImagesBinding};
use crate::gpu::image::{mip_count, Image, ImageDesc};
use crate::gpu::pipeline::{Pipeline, PipelineLayout, Specialization};
use crate::gpu::queries::Timestamps;
use crate::gpu::sampler::Sampler;
use crate::gpu::shader::ShaderModule;
use crate::gpu::texture::{record_mip_chain, upload_half_float};
use crate::gpu::Context;
use crate::reference::environment::radiance;
use crate::scene::environment::{lat_long_direction, EnvSource, Environment};
use crate::scene::texture::{Filter, SamplerDesc, Wrap};
use crate::shaders;
use ash::vk;
use half::f16;

/// The largest `--env-res`.
pub const MAX_FACE_SIZE: u32 = 4096;

pub struct EnvironmentMaps {
    pub cube: Image,
    pub lat_long: Image,
    cube_sampler: Sampler,
    lat_long_sampler: Sampler,
    /// Whether the scene has an environment (else both images are placeholders).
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
    /// `face_size`: `--env-res`, or None for the source's natural size.
    pub fn new(ctx: &Context, env: Option<&Environment>, face_size: Option<u32>) -> Result<EnvironmentMaps> {
        let cube_sampler = linear_sampler(ctx, "environment cube sampler", Wrap::ClampToEdge)?;
        // Longitude wraps around; latitude stops at the poles.
        let lat_long_sampler = linear_sampler(ctx, "environment lat-long sampler", Wrap::Repeat)?;
        let Some(env) = env else {
            let black = to_half(std::iter::repeat_n([0.0; 3], 6));
            return Ok(EnvironmentMaps {
                cube: upload_half_float(ctx, "environment (none: placeholder cube)", (1, 1), true, &black)?,
                lat_long: upload_half_float(ctx, "environment (none: placeholder)", (1, 1), false, &black[..4])?,
                cube_sampler,
                lat_long_sampler,
                present: false,
                conversion_ms: None,
            });
        };
        let size = face_size.unwrap_or_else(|| env.natural_face_size()).clamp(1, MAX_FACE_SIZE);
        // The cube, the lat-long map, and for a lat-long source the conversion still to run.
        let (cube, lat_long, conversion) = match &env.source {
            EnvSource::Faces { size: n, faces } => {
                if face_size.is_some_and(|s| s != *n) {
                    return Err(Error::Usage(format!(
                        "--env-res {size}: {} is a set of {n}x{n} faces, which are used at their own size",
                        env.name
                    )));
                }
                let texels = to_half(faces.iter().flat_map(|f| f.iter().copied()));
                let cube =
                    upload_half_float(ctx, &format!("environment cube '{}'", env.name), (*n, *n), true, &texels)?;
                // A lat-long map of the faces, 4N x 2N, resampled on the CPU (bilinear within
                // each face): what --env-map spherical and textured scenes read.
                let (w, h) = ((4 * n).min(4096), (2 * n).min(2048));
                let lat_long_texels = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| {
                    let d =
                        lat_long_direction((f64::from(x) + 0.5) / f64::from(w), (f64::from(y) + 0.5) / f64::from(h));
                    radiance(env, glam::DVec3::from_array(d)).as_vec3().to_array()
                });
                let name = format!("environment lat-long '{}' (from its faces)", env.name);
                let lat_long = upload_half_float(ctx, &name, (w, h), false, &to_half(lat_long_texels))?;
                (cube, lat_long, None)
            }
            EnvSource::LatLong { width, height, texels } => {
                let lat_long = upload_half_float(
                    ctx,
                    &format!("environment lat-long '{}'", env.name),
                    (*width, *height),
                    false,
                    &to_half(texels.iter().copied()),
                )?;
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
                // The lat-long level whose texels (2 pi / width radians at the equator) are as
                // large as a cube texel at a face's centre ((pi / 2) / size radians).
                let lod = (f64::from(*width) / (4.0 * f64::from(size))).log2().max(0.0) as f32;
                (cube, lat_long, Some(lod))
            }
        };
        let mut maps =
            EnvironmentMaps { cube, lat_long, cube_sampler, lat_long_sampler, present: true, conversion_ms: None };
        if let Some(lod) = conversion {
            maps.conversion_ms = maps.convert(ctx, size, lod)?;
        }
        Ok(maps)
    }

    /// The environment pass: lat-long into the cube's level 0, then the mip chain.
    fn convert(&self, ctx: &Context, size: u32, lod: f32) -> Result<Option<f64>> {
        let level0 = self.cube.level_view(0)?;
        let set = DescriptorSet::new(
            ctx,
            "environment conversion",
            &[],
            &[
                SampledImagesBinding {
                    binding: 0,
                    stages: vk::ShaderStageFlags::COMPUTE,
                    images: vec![(self.lat_long.view(), self.lat_long_sampler.raw)],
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
            let whole = self.cube.full_range();
            let to_general = [vk::ImageMemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::NONE)
                .dst_stage_mask(vk::PipelineStageFlags2::COMPUTE_SHADER)
                .dst_access_mask(vk::AccessFlags2::SHADER_STORAGE_WRITE)
                .old_layout(vk::ImageLayout::UNDEFINED)
                .new_layout(vk::ImageLayout::GENERAL)
                .image(self.cube.raw())
                .subresource_range(whole)];
            let to_transfer = [vk::ImageMemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::COMPUTE_SHADER)
                .src_access_mask(vk::AccessFlags2::SHADER_STORAGE_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)
                .dst_access_mask(vk::AccessFlags2::TRANSFER_READ | vk::AccessFlags2::TRANSFER_WRITE)
                .old_layout(vk::ImageLayout::GENERAL)
                .new_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
                .image(self.cube.raw())
                .subresource_range(whole)];
            let push = [size, lod.to_bits(), 0, 0];
            // SAFETY: every object outlives the submission, which is waited on.
            unsafe {
                device.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&to_general));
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
                device.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&to_transfer));
            }
            record_mip_chain(ctx, cmd, &self.cube);
            if let (Some(ts), Some(span)) = (timestamps.as_mut(), span) {
                ts.end(cmd, span);
            }
            Ok(())
        })?;
        self.cube.set_last_use(crate::gpu::barriers::ImageUse::SampledByGraphics);
        Ok(match &timestamps {
            Some(ts) => ts.read_ms()?.first().map(|(_, ms)| *ms),
            None => None,
        })
    }

    /// The cube binding and the lat-long binding of the scene's descriptor set.
    pub fn bindings(&self) -> [(vk::ImageView, vk::Sampler); 2] {
        [(self.cube.view(), self.cube_sampler.raw), (self.lat_long.view(), self.lat_long_sampler.raw)]
    }
}
