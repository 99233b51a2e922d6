//! The renderer owns the GPU copy of a scene and executes a frame plan into an offscreen
//! target. It knows no window and no capture: it runs the plan's passes in order, each wrapped
//! in a debug label and a timestamp pair, with the barriers the passes declared.

pub mod record;
pub mod supersample;

use crate::error::Result;
use crate::gpu::queries::{PipelineStatistics, Timestamps};
use crate::gpu::readback::Readback;
use crate::gpu::{Context, Image, ImageDesc};
use crate::gpu_scene::environment::EnvironmentMaps;
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::shadow_maps::{self, ShadowMaps};
use crate::gpu_scene::texture_set::TextureSet;
use crate::gpu_scene::{GpuScene, UploadParams};
use crate::passes::environment::EnvironmentPass;
use crate::passes::forward::{ForwardPass, DEPTH_FORMAT};
use crate::passes::mips::MipsPass;
use crate::passes::shadow::{ShadowPass, ShadowPipeline};
use crate::passes::skybox::SkyboxPass;
use crate::passes::{FrameResources, Pass};
use crate::plan::{DeviceLimits, FramePlan, MipTarget, PassKind, PlannedPass};
use crate::scene::Scene;
use crate::settings::{Settings, TargetFormat};
use ash::vk;
pub use record::PassLog;
use record::{FrameOptions, Recording, Scheduled, READBACK_SPAN};
use std::rc::Rc;
use std::time::Instant;

/// One rendered frame, read back: linear RGBA f32, row-major from the top-left.
pub struct Frame {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<f32>,
    /// GPU time per pass from timestamps, in milliseconds (empty if the device has none).
    pub pass_gpu_ms: Vec<(String, f64)>,
    /// GPU time of the copy from the colour target into the host-visible buffer.
    pub readback_gpu_ms: Option<f64>,
    /// CPU time to convert the mapped buffer into `rgba`.
    pub host_readback_ms: f64,
    /// The passes actually recorded, in order.
    pub recorded: Vec<PassKind>,
}

/// Wall-clock time of the set-up steps, for `--timings`.
#[derive(Clone, Debug, Default)]
pub struct SetupTimings {
    pub upload_ms: f64,
    pub upload_bytes: u64,
    pub pipelines_ms: f64,
    /// Wall time of the environment's upload and pass, and the pass's GPU time (timestamps).
    pub environment_ms: Option<f64>,
    pub environment_gpu_ms: Option<f64>,
    /// GPU time of the texture uploads and their mip blits (timestamps).
    pub textures_gpu_ms: Option<f64>,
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
        texture_upload_gpu_ms: Option<f64>,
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
            once_gpu_ms: once_gpu_ms.to_vec(),
        }
    }
}

const FRAME_SPAN: &str = "frame";

/// What `Renderer::timed_frame` measured.
#[derive(Clone, Debug)]
pub struct FrameTiming {
    /// CPU time to record the command buffer.
    pub record_ms: f64,
    /// Wall time from recording to the GPU having finished.
    pub wall_ms: f64,
    pub frame_gpu_ms: Option<f64>,
    pub pass_gpu_ms: Vec<(String, f64)>,
    pub recorded: Vec<PassKind>,
}

pub struct Renderer {
    ctx: Context,
    plan: FramePlan,
    scene: GpuScene,
    shadows: ShadowMaps,
    environment: EnvironmentMaps,
    /// Owns the textures' samplers, which the descriptor set refers to (the images are in
    /// `images`).
    _textures: TextureSet,
    /// One entry per plan resource.
    images: FrameImages,
    /// Whether the shadow maps hold this scene's shadows (after the first frame).
    shadows_current: bool,
    passes: Vec<Scheduled>,
    readback: Readback,
    timestamps: Option<Timestamps>,
    /// Made for the first logged frame (captures).
    statistics: Option<PipelineStatistics>,
    spp: u32,
    warnings: Vec<String>,
    pub setup: SetupTimings,
}

pub fn color_format(format: TargetFormat) -> vk::Format {
    match format {
        TargetFormat::Rgba16F => vk::Format::R16G16B16A16_SFLOAT,
        TargetFormat::Rgba32F => vk::Format::R32G32B32A32_SFLOAT,
    }
}

/// The limits of `ctx`'s device that shape a frame plan.
pub fn device_limits(ctx: &Context) -> DeviceLimits {
    DeviceLimits {
        sampled_images_per_stage: ctx.info().max_per_stage_samplers,
        max_image_dimension_2d: ctx.info().max_image_dimension_2d,
    }
}

/// The HDR target and the depth buffer.
fn targets(ctx: &Context, settings: &Settings) -> Result<(Image, Image)> {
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
                cube: false,
            },
        )
    };
    let colour = target(
        "hdr colour",
        color_format(settings.target_format),
        vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
    )?;
    // Captures read the depth back.
    let depth = target(
        "depth",
        DEPTH_FORMAT,
        vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
    )?;
    Ok((colour, depth))
}

/// The object that records each planned pass, pipelines made.
fn schedule(
    ctx: &Context,
    settings: &Settings,
    plan: &FramePlan,
    planned: &[PlannedPass],
    parts: (&GpuScene, &EnvironmentMaps, &FrameImages, &[bool]),
) -> Result<Vec<Scheduled>> {
    let (scene, environment, images, blit_chain) = parts;
    let mut scheduled = Vec::with_capacity(planned.len());
    let mut shadow_pipeline: Option<Rc<ShadowPipeline>> = None;
    for p in planned {
        let pass: Box<dyn Pass> = match p.kind {
            PassKind::Forward => Box::new(ForwardPass::new(ctx, settings, plan, scene, images.colour.format())?),
            PassKind::Skybox => Box::new(SkyboxPass::new(
                ctx,
                plan.bindings.skybox_env,
                plan.skybox_magnified,
                scene,
                images.colour.format(),
            )?),
            PassKind::Shadow { light, map } => {
                let pipeline = match &shadow_pipeline {
                    Some(p) => Rc::clone(p),
                    None => shadow_pipeline.insert(ShadowPipeline::new(ctx, scene, settings)?).clone(),
                };
                Box::new(ShadowPass::new(pipeline, light, map, plan.casting_instances(light).to_vec()))
            }
            PassKind::Environment => Box::new(EnvironmentPass::new(ctx, environment, images)?),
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
        settings.validate()?;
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
        let mut textures = TextureSet::upload(ctx, scene, &plan.texture_mips(), settings.filter, settings.mips)?;
        let (colour, depth) = targets(ctx, settings)?;
        let images = FrameImages {
            colour,
            depth,
            shadow_atlas: atlas,
            env_cube: env_images.cube,
            env_lat_long: env_images.lat_long,
            textures: std::mem::take(&mut textures.images),
        };
        let camera = settings.camera.unwrap_or_else(|| scene.camera_or_default());
        let params = UploadParams {
            camera: &camera,
            ambient: settings.ambient.unwrap_or(scene.ambient),
            aspect: settings.width as f32 / settings.height as f32,
            shadows: &shadows,
            environment: &environment,
            textures: &textures,
            shadow_normal_offset: settings.shadow_bias.normal,
            debug_light: plan.debug_light as u32,
        };
        let gpu_scene = GpuScene::upload(ctx, scene, &params, &images)?;
        let upload_ms = start.elapsed().as_secs_f64() * 1e3;

        let start = Instant::now();
        let parts = (&gpu_scene, &environment, &images, textures.blit_chain.as_slice());
        let once = schedule(ctx, settings, &plan, &plan.once, parts)?;
        let passes = schedule(ctx, settings, &plan, &plan.passes, parts)?;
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
            textures.gpu_ms,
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
            warnings,
            setup,
        })
    }

    /// Things the user should know: textures downscaled, shadow maps dropped by the device's
    /// limits.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    pub fn plan(&self) -> &FramePlan {
        &self.plan
    }

    /// Renders `spp` jittered samples per pixel (settings) and returns their mean; GPU times
    /// are summed over the samples.
    pub fn render(&mut self) -> Result<Frame> {
        let offsets = supersample::offsets(self.spp);
        if offsets.len() == 1 {
            return self.render_once();
        }
        let (width, height) = self.readback.size();
        let mut sum: Option<Frame> = None;
        let mut accumulated = vec![0.0f32; (width * height * 4) as usize];
        for &[dx, dy] in &offsets {
            self.scene.set_jitter(dx, dy, width, height)?;
            let frame = self.render_once()?;
            for (a, v) in accumulated.iter_mut().zip(&frame.rgba) {
                *a += v;
            }
            sum = Some(match sum {
                None => frame,
                Some(mut total) => {
                    // By label: samples after the first reuse the shadow maps, so their passes
                    // are fewer.
                    for (label, ms) in &frame.pass_gpu_ms {
                        match total.pass_gpu_ms.iter_mut().find(|(l, _)| l == label) {
                            Some((_, t)) => *t += ms,
                            None => total.pass_gpu_ms.push((label.clone(), *ms)),
                        }
                    }
                    total.readback_gpu_ms = total.readback_gpu_ms.zip(frame.readback_gpu_ms).map(|(a, b)| a + b);
                    total.host_readback_ms += frame.host_readback_ms;
                    total
                }
            });
        }
        self.scene.set_jitter(0.0, 0.0, width, height)?;
        let n = offsets.len() as f32;
        let mut frame = sum.expect("at least one sample");
        frame.rgba = accumulated.into_iter().map(|v| v / n).collect();
        Ok(frame)
    }

    /// `--debug shadow-map`: the shadow map of `light` (default: the first casting light) as
    /// an RGBA image (see DebugView::ShadowMap), read back from the atlas of the last frame.
    pub fn shadow_map_view(&self, light: Option<usize>) -> Result<(Vec<f32>, u32, u32)> {
        let map = match light {
            Some(l) => self.shadows.maps.iter().find(|m| m.light == l),
            None => self.shadows.maps.first(),
        };
        let Some(map) = map else {
            return Err(crate::Error::Usage(match light {
                Some(l) => format!("--debug shadow-map: light {l} has no shadow map (see `blinn plan` for why)"),
                None => "--debug shadow-map: no light casts a shadow map in this scene".into(),
            }));
        };
        let Some(atlas) = &self.images.shadow_atlas else {
            return Err(crate::Error::Usage("--debug shadow-map: no light casts a shadow map in this scene".into()));
        };
        let depth = Readback::read_now(&self.ctx, atlas)?.depth_f32()?;
        Ok(shadow_maps::compose_view(&self.shadows, map, &depth))
    }

    /// `--debug env`: level 0 of the environment's cube map as a cross (DebugView::Env),
    /// transparent where the cross has no face.
    pub fn environment_cross(&self) -> Result<(Vec<f32>, u32, u32)> {
        if !self.environment.present {
            return Err(crate::Error::Usage(
                "--debug env: the scene has no environment (add one with --env FILE)".into(),
            ));
        }
        let Some(cube) = &self.images.env_cube else {
            return Err(crate::Error::Usage(
                "--debug env shows the cube map, and --env-map spherical makes none: drop --env-map spherical".into(),
            ));
        };
        let faces = Readback::read_now(&self.ctx, cube)?.rgba_f32()?;
        Ok(crate::output::cube_cross(&faces, cube.extent().width as usize))
    }

    /// Each uploaded texture image's name and mip level count (1: no chain was built).
    pub fn texture_levels(&self) -> Vec<(String, u32)> {
        self.images.textures.iter().map(|t| (t.name().to_string(), t.mip_levels())).collect()
    }

    /// Textures' device memory with mips, and without (base levels only).
    pub fn texture_memory(&self) -> (u64, u64) {
        let textures = &self.images.textures;
        let with_mips = textures.iter().map(|t| t.memory_size()).sum();
        let base = textures.iter().map(|t| u64::from(t.extent().width) * u64::from(t.extent().height) * 4).sum();
        (with_mips, base)
    }

    /// Records every planned pass and the readback, submits, waits, and returns the pixels.
    /// Makes the next frame render the shadow maps again: to call when a light or a shadow
    /// caster has changed. Until then, frames after the first reuse them.
    pub fn invalidate_shadows(&mut self) {
        self.shadows_current = false;
    }

    fn render_once(&mut self) -> Result<Frame> {
        self.render_once_logged(None)
    }

    /// Renders one frame (no supersampling) and logs, for each pass recorded, its barriers,
    /// its draws, its GPU time and its pipeline statistics: what a capture lists.
    pub fn render_logged(&mut self) -> Result<(Frame, Vec<PassLog>)> {
        let mut log = Vec::new();
        let frame = self.render_once_logged(Some(&mut log))?;
        for (entry, (_, ms)) in log.iter_mut().zip(&frame.pass_gpu_ms) {
            entry.gpu_ms = Some(*ms);
        }
        Ok((frame, log))
    }

    fn frame_resources(&self, slot: u32) -> FrameResources<'_> {
        FrameResources {
            scene: &self.scene,
            frame_offset: self.scene.frame_offset(slot),
            images: &self.images,
            shadows: &self.shadows,
        }
    }

    /// Runs the frame's passes one submission each, every shadow pass included, and calls
    /// `after` once each pass has completed: a capture reads the pass's outputs there, as
    /// they are at that point of the frame. The shadow maps are current afterwards.
    pub fn render_pass_by_pass(
        &mut self,
        mut after: impl FnMut(&PlannedPass, &FrameResources) -> Result<()>,
    ) -> Result<()> {
        let ctx = self.ctx.clone();
        let frame = self.frame_resources(0);
        for s in &self.passes {
            ctx.submit_and_wait(&s.planned.kind.label(), |cmd| {
                let options = FrameOptions::default();
                record::record_frame(&ctx, cmd, std::slice::from_ref(s), &frame, options, &mut Recording::default());
                Ok(())
            })?;
            after(&s.planned, &frame)?;
        }
        self.shadows_current = true;
        Ok(())
    }

    /// Records the frame's passes into `cmd` for the viewer, with frame-constant slot
    /// `slot`, leaving the image in the HDR target (color_image). The shadow passes are
    /// recorded only while the maps are not current; the queue's order makes them current
    /// for every later submission.
    pub fn record_frame(
        &mut self,
        cmd: vk::CommandBuffer,
        slot: u32,
        timestamps: Option<&mut Timestamps>,
    ) -> Vec<PassKind> {
        let frame = self.frame_resources(slot);
        let options = FrameOptions { skip_shadows: self.shadows_current, ..FrameOptions::default() };
        let mut rec = Recording { timestamps, ..Recording::default() };
        let recorded = record::record_frame(&self.ctx, cmd, &self.passes, &frame, options, &mut rec);
        self.shadows_current = true;
        recorded
    }

    /// One frame for `blinn bench`: the passes only (no readback), submitted and waited
    /// for, with the CPU time spent recording, the wall time, and GPU time per pass and for
    /// the whole frame from timestamps.
    pub fn timed_frame(&mut self) -> Result<FrameTiming> {
        let ctx = self.ctx.clone();
        let frame =
            FrameResources { scene: &self.scene, frame_offset: 0, images: &self.images, shadows: &self.shadows };
        // The whole frame's span takes the slot the readback's has in a render.
        let options = FrameOptions {
            skip_shadows: self.shadows_current,
            frame_span: Some(FRAME_SPAN),
            ..FrameOptions::default()
        };
        let (passes, timestamps) = (&self.passes, &mut self.timestamps);
        let mut record_ms = 0.0;
        let mut recorded = Vec::new();
        let start = Instant::now();
        ctx.submit_and_wait("bench frame", |cmd| {
            let recording_start = Instant::now();
            let mut rec = Recording { timestamps: timestamps.as_mut(), ..Recording::default() };
            recorded = record::record_frame(&ctx, cmd, passes, &frame, options, &mut rec);
            record_ms = recording_start.elapsed().as_secs_f64() * 1e3;
            Ok(())
        })?;
        let wall_ms = start.elapsed().as_secs_f64() * 1e3;
        self.shadows_current = true;
        let mut pass_gpu_ms = match &self.timestamps {
            Some(ts) => ts.read_ms()?,
            None => Vec::new(),
        };
        let frame_gpu_ms = match pass_gpu_ms.first() {
            Some((label, _)) if label == FRAME_SPAN => Some(pass_gpu_ms.remove(0).1),
            _ => None,
        };
        Ok(FrameTiming { record_ms, wall_ms, frame_gpu_ms, pass_gpu_ms, recorded })
    }

    /// The HDR target the passes draw into.
    pub fn color_image(&self) -> &Image {
        &self.images.colour
    }

    /// Moves the camera, for frames that use frame-constant slot `slot` (which no frame in
    /// flight may be reading).
    pub fn set_camera(&mut self, slot: u32, camera: &crate::scene::Camera) -> Result<()> {
        let extent = self.images.colour.extent();
        self.scene.set_camera(slot, camera, extent.width as f32 / extent.height.max(1) as f32)
    }

    /// The context the renderer draws with.
    pub fn context(&self) -> &Context {
        &self.ctx
    }

    /// The environment's cube map and lat-long map, where they exist.
    pub fn environment_images(&self) -> (Option<&Image>, Option<&Image>) {
        (self.images.env_cube.as_ref(), self.images.env_lat_long.as_ref())
    }

    /// The uploaded texture images (one per scene image and colour space).
    pub fn texture_images(&self) -> &[Image] {
        &self.images.textures
    }

    /// The shadow maps of the frame (light, tiles) and their atlas.
    pub fn shadow_maps(&self) -> &ShadowMaps {
        &self.shadows
    }

    fn render_once_logged(&mut self, mut log: Option<&mut Vec<PassLog>>) -> Result<Frame> {
        let ctx = self.ctx.clone();
        if log.is_some() && self.statistics.is_none() {
            self.statistics = PipelineStatistics::new(&ctx, self.passes.len() as u32)?;
        }
        let logging = log.is_some();
        // The shadow maps depend on the lights and the casters only, which a renderer's scene
        // does not change: once rendered, they are current until invalidate_shadows.
        let options = FrameOptions {
            skip_shadows: self.shadows_current,
            readback: Some(&self.readback),
            ..FrameOptions::default()
        };
        let frame =
            FrameResources { scene: &self.scene, frame_offset: 0, images: &self.images, shadows: &self.shadows };
        let (passes, timestamps) = (&self.passes, &mut self.timestamps);
        let statistics = if logging { self.statistics.as_mut() } else { None };
        let mut rec = Recording { timestamps: timestamps.as_mut(), statistics, log: log.as_deref_mut() };
        let mut recorded = Vec::new();
        ctx.submit_and_wait("frame", |cmd| {
            recorded = record::record_frame(&ctx, cmd, passes, &frame, options, &mut rec);
            Ok(())
        })?;
        self.shadows_current = true;
        if let (Some(log), Some(stats)) = (log, self.statistics.as_ref()) {
            for (entry, s) in log.iter_mut().zip(stats.read()?) {
                entry.statistics = Some(s);
            }
        }
        let mut pass_gpu_ms = match &self.timestamps {
            Some(ts) => ts.read_ms()?,
            None => Vec::new(),
        };
        let readback_gpu_ms = match pass_gpu_ms.last() {
            Some((label, _)) if label == READBACK_SPAN => pass_gpu_ms.pop().map(|(_, ms)| ms),
            _ => None,
        };
        let (width, height) = self.readback.size();
        let start = Instant::now();
        let rgba = self.readback.rgba_f32()?;
        let host_readback_ms = start.elapsed().as_secs_f64() * 1e3;
        Ok(Frame { width, height, rgba, pass_gpu_ms, readback_gpu_ms, host_readback_ms, recorded })
    }
}
