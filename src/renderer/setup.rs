//! Making a renderer: the plan, the images of its resource table (uploaded or made empty, each
//! as the plan describes it), the scene's upload, a pass object for every planned pass
//! (passes::build), and the once-passes run.

use super::record::{self, Scheduled};
use super::Renderer;
use crate::error::Result;
use crate::gpu::queries::Timestamps;
use crate::gpu::readback::Readback;
use crate::gpu::Context;
use crate::gpu_scene::environment::EnvironmentMaps;
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::shadow_maps::ShadowMaps;
use crate::gpu_scene::texture_set::TextureSet;
use crate::gpu_scene::{conv, textures, GpuScene, UploadParams};
use crate::passes::{FrameResources, PassInputs};
use crate::plan::resources::{Format, Formats, Resource};
use crate::plan::{DeviceLimits, FramePlan, MipTarget, PassKind};
use crate::scene::Scene;
use crate::settings::Settings;
use ash::vk;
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

/// The limits and capabilities of `ctx`'s device that shape a frame plan.
pub fn device_limits(ctx: &Context) -> DeviceLimits {
    let info = ctx.info();
    let formats = |test: fn(&Context, vk::Format) -> bool| {
        Formats::of(Format::ALL.into_iter().filter(|&f| test(ctx, conv::format(f))))
    };
    DeviceLimits {
        sampled_images_per_stage: info.max_per_stage_samplers,
        max_image_dimension_2d: info.max_image_dimension_2d,
        max_tessellation_level: if info.tessellation { info.max_tessellation_level } else { 0 },
        max_anisotropy: if info.sampler_anisotropy { info.max_anisotropy as u32 } else { 1 },
        cpu_device: info.kind == crate::gpu::device_select::DeviceKind::Cpu,
        linear_blits: formats(textures::supports_linear_blit),
        sampled_linear: formats(textures::samples_linearly),
    }
}

/// Each baked solid material of the plan, with the object-space box it is baked over.
fn bake_boxes(scene: &Scene, plan: &FramePlan) -> Vec<(usize, glam::Vec3, glam::Vec3)> {
    plan.solid
        .materials
        .iter()
        .map(|&m| {
            let (corner, size) = crate::passes::solid_bake::bake_box(scene, m);
            (m, corner, size)
        })
        .collect()
}

/// The images of the plan's table that no upload fills, made as it describes them.
fn empty_images(ctx: &Context, plan: &FramePlan, images: &mut FrameImages) -> Result<()> {
    for (resource, specs) in plan.images.iter() {
        if specs.iter().all(|spec| !spec.uploaded) && images.of(resource).is_empty() {
            images.insert(resource, specs.iter().map(|spec| conv::image(ctx, spec)).collect::<Result<_>>()?);
        }
    }
    Ok(())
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
        let mut images = FrameImages::default();
        let start = Instant::now();
        let (environment, env_images) = EnvironmentMaps::new(ctx, scene, &plan)?;
        images.insert(Resource::ENV_CUBE, env_images.cube.into_iter().collect());
        images.insert(Resource::ENV_LAT_LONG, env_images.lat_long.into_iter().collect());
        let environment_upload_ms = start.elapsed().as_secs_f64() * 1e3;
        let start = Instant::now();
        let (shadows, atlas) = ShadowMaps::new(ctx, scene, &plan)?;
        images.insert(Resource::SHADOW_ATLAS, atlas.into_iter().collect());
        let (textures, texture_images) = TextureSet::upload(ctx, scene, &plan.textures)?;
        images.insert(Resource::TEXTURES, texture_images);
        let volumes = plan.images.images(Resource::VOLUMES).iter().zip(&scene.volumes);
        let volumes = volumes.map(|(spec, v)| crate::gpu_scene::volumes::upload_planned(ctx, spec, &v.data));
        images.insert(Resource::VOLUMES, volumes.collect::<Result<_>>()?);
        empty_images(ctx, &plan, &mut images)?;
        let bake_boxes = bake_boxes(scene, &plan);
        let bake_jobs: Vec<(&crate::scene::Material, (glam::Vec3, glam::Vec3))> =
            bake_boxes.iter().map(|&(m, corner, size)| (&scene.materials[m], (corner, size))).collect();
        let params = UploadParams {
            plan: &plan,
            shadows: &shadows,
            environment: &environment,
            textures: &textures,
            baked: &bake_boxes,
        };
        let gpu_scene = GpuScene::upload(ctx, scene, &params, &images)?;
        let upload_ms = start.elapsed().as_secs_f64() * 1e3;

        let start = Instant::now();
        let inputs = PassInputs {
            ctx,
            plan: &plan,
            scene: &gpu_scene,
            images: &images,
            environment: &environment,
            volumes: &scene.volumes,
            baked: &bake_jobs,
        };
        let schedule = |planned: &[crate::plan::PlannedPass]| -> Result<Vec<Scheduled>> {
            let passes = crate::passes::build(planned, &inputs)?;
            Ok(planned.iter().cloned().zip(passes).map(|(planned, pass)| Scheduled { planned, pass }).collect())
        };
        let once = schedule(&plan.once)?;
        let passes = schedule(&plan.passes)?;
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
        let readback = Readback::new(ctx, images.colour())?;
        // One span per pass, and one for the readback copy.
        let timestamps = Timestamps::new(ctx, plan.passes.len() as u32 + 1)?;
        let warnings = plan.warnings.clone();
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
