//! Making a renderer: the plan, the images it uses, the scene's upload, a pass object for
//! every planned pass, and the once-passes run.

use super::record::{self, Scheduled};
use super::Renderer;
use crate::error::Result;
use crate::gpu::queries::Timestamps;
use crate::gpu::readback::Readback;
use crate::gpu::{Context, Image, ImageDesc, ImageShape};
use crate::gpu_scene::environment::EnvironmentMaps;
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::shadow_maps::ShadowMaps;
use crate::gpu_scene::texture_set::TextureSet;
use crate::gpu_scene::{GpuScene, UploadParams};
use crate::passes::environment::EnvironmentPass;
use crate::passes::forward::{ForwardPass, ForwardRole, AO_NORMALS_FORMAT, DEPTH_FORMAT};
use crate::passes::mips::MipsPass;
use crate::passes::shadow::{ShadowPass, ShadowPipeline};
use crate::passes::skybox::SkyboxPass;
use crate::passes::ssao::{SsaoPass, AO_FORMAT};
use crate::passes::volume::VolumePass;
use crate::passes::{FrameResources, Pass};
use crate::plan::{DeviceLimits, FramePlan, MipTarget, PassKind, PlannedPass};
use crate::scene::Scene;
use crate::settings::{Settings, TargetFormat};
use ash::vk;
use std::rc::Rc;
use std::time::Instant;

/// Wall-clock time of the set-up steps, for `--timings`.
#[derive(Clone, Debug, Default)]
pub struct SetupTimings {
    pub upload_ms: f64,
    pub upload_bytes: u64,
    pub pipelines_ms: f64,
    /// Wall time of the environment's upload and of the once-passes, and the GPU time of the
    /// environment's once-passes (timestamps).
    pub environment_ms: Option<f64>,
    pub environment_gpu_ms: Option<f64>,
    /// GPU time of the texture uploads and their mip blits (timestamps).
    pub textures_gpu_ms: Option<f64>,
    /// Wall time of the textures' mip chains built on the CPU (`--mips cpu`, and the
    /// default on a CPU device), inside the upload's time.
    pub mips_cpu_ms: Option<f64>,
    /// GPU time of each once-pass (timestamps).
    pub once_gpu_ms: Vec<(String, f64)>,
}

impl SetupTimings {
    /// `upload`: wall time and bytes of the uploads, wall time of the pipelines;
    /// `environment_ms`: wall time of the environment's upload and the once-passes.
    fn of(
        plan: &FramePlan,
        upload: (f64, u64, f64),
        environment_ms: f64,
        once_gpu_ms: &[(String, f64)],
        (texture_upload_gpu_ms, mips_cpu_ms): (Option<f64>, Option<f64>),
    ) -> SetupTimings {
        let gpu = |keep: fn(PassKind) -> bool| -> Option<f64> {
            let times: Vec<f64> =
                plan.once.iter().zip(once_gpu_ms).filter(|(p, _)| keep(p.kind)).map(|(_, (_, ms))| *ms).collect();
            (!times.is_empty()).then(|| times.iter().sum())
        };
        let textures_mips = gpu(|k| k == PassKind::Mips(MipTarget::Textures));
        SetupTimings {
            upload_ms: upload.0,
            upload_bytes: upload.1,
            pipelines_ms: upload.2,
            environment_ms: plan
                .once
                .iter()
                .any(|p| {
                    matches!(p.kind, PassKind::Environment | PassKind::Mips(MipTarget::EnvCube | MipTarget::EnvLatLong))
                })
                .then_some(environment_ms),
            environment_gpu_ms: gpu(|k| {
                matches!(k, PassKind::Environment | PassKind::Mips(MipTarget::EnvCube | MipTarget::EnvLatLong))
            }),
            textures_gpu_ms: match (texture_upload_gpu_ms, textures_mips) {
                (None, None) => None,
                (a, b) => Some(a.unwrap_or(0.0) + b.unwrap_or(0.0)),
            },
            mips_cpu_ms,
            once_gpu_ms: once_gpu_ms.to_vec(),
        }
    }
}

pub fn color_format(format: TargetFormat) -> vk::Format {
    match format {
        TargetFormat::Rgba16F | TargetFormat::Auto => vk::Format::R16G16B16A16_SFLOAT,
        TargetFormat::Rgba32F => vk::Format::R32G32B32A32_SFLOAT,
        TargetFormat::Srgb8 => vk::Format::R8G8B8A8_SRGB,
    }
}

/// The limits of `ctx`'s device that shape a frame plan.
pub fn device_limits(ctx: &Context) -> DeviceLimits {
    DeviceLimits {
        sampled_images_per_stage: ctx.info().max_per_stage_samplers,
        max_image_dimension_2d: ctx.info().max_image_dimension_2d,
        max_tessellation_level: if ctx.info().tessellation { ctx.info().max_tessellation_level } else { 0 },
    }
}

/// The HDR target and the depth buffer.
/// `sampled_depth`: a compute pass reads the depth buffer (SSAO, the volume pass);
/// `storage_colour`: the volume pass composites into the colour target.
/// `depth`: whether any pass uses a depth buffer.
fn targets(
    ctx: &Context,
    (settings, plan): (&Settings, &FramePlan),
    (depth, sampled_depth, storage_colour): (bool, bool, bool),
) -> Result<(Image, Option<Image>)> {
    let target = |name: &str, format, usage| {
        Image::new(
            ctx,
            &ImageDesc {
                name,
                format,
                width: settings.width,
                height: settings.height,
                usage,
                mip_levels: 1,
                shape: ImageShape::Flat,
            },
        )
    };
    let storage = if storage_colour { vk::ImageUsageFlags::STORAGE } else { vk::ImageUsageFlags::empty() };
    let colour = target(
        "hdr colour",
        color_format(plan.colour),
        vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC | storage,
    )?;
    // Captures read the depth back.
    let sampled = if sampled_depth { vk::ImageUsageFlags::SAMPLED } else { vk::ImageUsageFlags::empty() };
    let usage = vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC | sampled;
    let depth = if depth { Some(target("depth", DEPTH_FORMAT, usage)?) } else { None };
    Ok((colour, depth))
}

/// `--ao ssao`'s images: the pre-pass's normals at the frame's size, the AO before and after
/// its blur at the AO's (ao_normals, ao_raw, ao).
type AoImages = (Option<Image>, Option<Image>, Option<Image>);

fn ao_images(ctx: &Context, settings: &Settings, plan: &FramePlan) -> Result<AoImages> {
    let Some(ao) = &plan.ao else { return Ok((None, None, None)) };
    let image = |name: &str, format, (width, height): (u32, u32), usage| {
        let desc = ImageDesc { name, format, width, height, usage, mip_levels: 1, shape: ImageShape::Flat };
        Image::new(ctx, &desc).map(Some)
    };
    let read = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_SRC;
    let frame = (settings.width, settings.height);
    let extent = crate::plan::ao::ao_extent(ao, settings.width, settings.height);
    let storage = read | vk::ImageUsageFlags::STORAGE;
    Ok((
        image("ao normals", AO_NORMALS_FORMAT, frame, read | vk::ImageUsageFlags::COLOR_ATTACHMENT)?,
        image("ao (unblurred)", AO_FORMAT, extent, storage)?,
        image("ao", AO_FORMAT, extent, storage)?,
    ))
}

/// A baked solid material and its box (corner, size).
type BakeJob<'a> = (&'a crate::scene::Material, (glam::Vec3, glam::Vec3));

/// The object that records each planned pass, pipelines made.
fn schedule(
    ctx: &Context,
    settings: &Settings,
    plan: &FramePlan,
    planned: &[PlannedPass],
    parts: (&GpuScene, &EnvironmentMaps, &FrameImages, &[bool]),
    (baked, volumes): (&[BakeJob], &[crate::scene::volume_look::SceneVolume]),
) -> Result<Vec<Scheduled>> {
    let (scene, environment, images, blit_chain) = parts;
    let mut scheduled = Vec::with_capacity(planned.len());
    let mut shadow_pipeline: Option<Rc<ShadowPipeline>> = None;
    for p in planned {
        let pass: Box<dyn Pass> = match p.kind {
            PassKind::Forward => {
                Box::new(ForwardPass::new(ctx, settings, plan, scene, (ForwardRole::Shade, images.colour.format()))?)
            }
            PassKind::AoPrepass => {
                Box::new(ForwardPass::new(ctx, settings, plan, scene, (ForwardRole::AoPrepass, AO_NORMALS_FORMAT))?)
            }
            PassKind::VolumeOccupancy => Box::new(crate::passes::volume_occupancy::VolumeOccupancyPass::new(
                ctx,
                (volumes, &images.volumes, &images.volume_occupancy),
                &settings.volume,
                scene,
            )?),
            PassKind::Volume => Box::new(VolumePass::new(
                ctx,
                (volumes, &images.volumes, &images.volume_occupancy),
                &settings.volume,
                (scene, plan.light_kinds),
                (&images.colour, images.depth()),
            )?),
            PassKind::Ssao | PassKind::SsaoBlur => {
                let ao = plan.ao.as_ref().expect("the plan has SSAO passes only with an AO plan");
                Box::new(SsaoPass::new(ctx, p.kind, ao, scene, images)?)
            }
            PassKind::Skybox => Box::new(SkyboxPass::new(
                ctx,
                (plan.bindings.skybox_env, plan.skybox_magnified),
                scene,
                images.colour.format(),
                plan.bindings.sky_after_geometry.then(|| images.depth().format()),
            )?),
            PassKind::Shadow { light, map } => {
                let pipeline = match &shadow_pipeline {
                    Some(p) => Rc::clone(p),
                    None => shadow_pipeline.insert(ShadowPipeline::new(ctx, scene, settings, plan)?).clone(),
                };
                Box::new(ShadowPass::new(pipeline, light, map, plan.casting_instances(light).to_vec()))
            }
            PassKind::Environment => Box::new(EnvironmentPass::new(ctx, environment, images)?),
            PassKind::SolidBake => {
                Box::new(crate::passes::solid_bake::SolidBakePass::new(ctx, baked, &images.solid_volumes)?)
            }
            PassKind::Mips(target) => {
                let blitted = if target == MipTarget::Textures { blit_chain.to_vec() } else { Vec::new() };
                Box::new(MipsPass::new(target, blitted))
            }
        };
        scheduled.push(Scheduled { planned: p.clone(), pass });
    }
    Ok(scheduled)
}

impl Renderer {
    pub fn new(ctx: &Context, scene: &Scene, settings: &Settings) -> Result<Renderer> {
        if let Some(light) = settings.debug_light.filter(|&l| l >= scene.lights.len()) {
            return Err(crate::Error::Usage(format!(
                "--light {light}: the scene has {} light(s), numbered from 0",
                scene.lights.len()
            )));
        }
        let plan = FramePlan::build(scene, settings, &device_limits(ctx))?;
        let start = Instant::now();
        let (environment, env_images) = EnvironmentMaps::new(ctx, scene, settings, &plan)?;
        let environment_upload_ms = start.elapsed().as_secs_f64() * 1e3;
        let start = Instant::now();
        let (shadows, atlas) = ShadowMaps::new(ctx, scene, settings, &plan)?;
        let mut textures =
            TextureSet::upload(ctx, scene, &plan.texture_mips(), settings.filter, settings.mips, settings.transcode)?;
        let volumes = plan.has(PassKind::Volume);
        let (colour, depth) = targets(
            ctx,
            (settings, &plan),
            (plan.uses(crate::plan::resources::Resource::Depth), plan.ao.is_some() || volumes, volumes),
        )?;
        let volume_images = if volumes {
            scene
                .volumes
                .iter()
                .map(|v| {
                    let uploaded = crate::gpu_scene::volumes::upload_volume(
                        ctx,
                        &v.data,
                        false,
                        settings.mips,
                        crate::gpu::ImageUse::SampledByCompute,
                    )?;
                    Ok(uploaded.image)
                })
                .collect::<Result<Vec<_>>>()?
        } else {
            Vec::new()
        };
        let (ao_normals, ao_raw, ao) = ao_images(ctx, settings, &plan)?;
        let images = FrameImages {
            colour,
            depth,
            shadow_atlas: atlas,
            env_cube: env_images.cube,
            env_lat_long: env_images.lat_long,
            textures: std::mem::take(&mut textures.images),
            solid_volumes: plan
                .baked
                .iter()
                .map(|&m| crate::passes::solid_bake::volume_image(ctx, &scene.materials[m], plan.bake_size))
                .collect::<Result<_>>()?,
            ao_normals,
            ao_raw,
            ao,
            volumes: volume_images,
            volume_occupancy: if plan.has(PassKind::VolumeOccupancy) {
                scene
                    .volumes
                    .iter()
                    .map(|v| crate::passes::volume_occupancy::grid_image(ctx, v))
                    .collect::<Result<_>>()?
            } else {
                Vec::new()
            },
        };
        let bake_boxes: Vec<(usize, glam::Vec3, glam::Vec3)> = plan
            .baked
            .iter()
            .map(|&m| {
                let (corner, size) = crate::passes::solid_bake::bake_box(scene, m);
                (m, corner, size)
            })
            .collect();
        let bake_jobs: Vec<(&crate::scene::Material, (glam::Vec3, glam::Vec3))> =
            bake_boxes.iter().map(|&(m, corner, size)| (&scene.materials[m], (corner, size))).collect();
        let params = UploadParams {
            camera: &plan.view.camera,
            ambient: settings.ambient.unwrap_or(scene.ambient),
            aspect: plan.view.aspect,
            shadows: &shadows,
            environment: &environment,
            textures: &textures,
            shadow_normal_offset: settings.shadow_bias.normal,
            debug_light: plan.debug_light as u32,
            viewport: (settings.width, settings.height),
            baked: &bake_boxes,
        };
        let gpu_scene = GpuScene::upload(ctx, scene, &params, &images)?;
        let upload_ms = start.elapsed().as_secs_f64() * 1e3;

        let start = Instant::now();
        let parts = (&gpu_scene, &environment, &images, textures.blit_chain.as_slice());
        let once = schedule(ctx, settings, &plan, &plan.once, parts, (&bake_jobs, &scene.volumes))?;
        let passes = schedule(ctx, settings, &plan, &plan.passes, parts, (&bake_jobs, &scene.volumes))?;
        let pipelines_ms = start.elapsed().as_secs_f64() * 1e3;
        let start = Instant::now();
        let frame = FrameResources { scene: &gpu_scene, frame_offset: 0, images: &images, shadows: &shadows };
        let once_gpu_ms = record::run_once(ctx, &once, &frame)?;
        let once_ms = start.elapsed().as_secs_f64() * 1e3;
        let setup = SetupTimings::of(
            &plan,
            (upload_ms, gpu_scene.uploaded_bytes, pipelines_ms),
            environment_upload_ms + once_ms,
            &once_gpu_ms,
            (textures.gpu_ms, textures.mips_cpu_ms),
        );
        let readback = Readback::new(ctx, &images.colour)?;
        // One span per pass, and one for the readback copy.
        let timestamps = Timestamps::new(ctx, plan.passes.len() as u32 + 1)?;
        let warnings = plan.warnings.iter().chain(&textures.warnings).cloned().collect();
        Ok(Renderer {
            ctx: ctx.clone(),
            plan,
            scene: gpu_scene,
            shadows,
            environment,
            _textures: textures,
            images,
            shadows_current: false,
            passes,
            readback,
            timestamps,
            statistics: None,
            spp: settings.spp,
            decode_srgb8: true,
            warnings,
            setup,
        })
    }
}
