//! The renderer owns the GPU copy of a scene and executes a frame plan into an offscreen
//! target. It knows no window and no capture: it runs the plan's passes in order, each wrapped
//! in a debug label and a timestamp pair, with the barriers the passes declared.

pub mod environment;
pub mod gpu_scene;
pub mod layout;
pub mod shadow_maps;
pub mod supersample;

use crate::error::Result;
use crate::gpu::barriers::TransitionRecord;
use crate::gpu::queries::{PassStatistics, PipelineStatistics, Timestamps};
use crate::gpu::readback::Readback;
use crate::gpu::{labels, BarrierBatch, Context, Image, ImageDesc};
use crate::passes::forward::ForwardPass;
use crate::passes::shadow::{ShadowPass, ShadowPipeline};
use crate::passes::skybox::SkyboxPass;
use crate::passes::{DrawRecord, FrameResources, Pass};
use crate::plan::features::{forward_variants, SceneBindings};
use crate::plan::{FramePlan, PassKind};
use crate::scene::Scene;
use crate::settings::{Settings, TargetFormat};
use ash::vk;
use environment::EnvironmentMaps;
use gpu_scene::{GpuScene, UploadParams};
use shadow_maps::ShadowMaps;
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

/// What a capture lists of one recorded pass.
#[derive(Clone, Debug)]
pub struct PassLog {
    pub kind: PassKind,
    pub label: String,
    /// The layout transitions recorded before the pass.
    pub barriers: Vec<TransitionRecord>,
    pub draws: Vec<DrawRecord>,
    /// Pipeline statistics, where the device has the query.
    pub statistics: Option<PassStatistics>,
    pub gpu_ms: Option<f64>,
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
}

const READBACK_SPAN: &str = "readback";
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
    /// Whether the shadow maps hold this scene's shadows (after the first frame).
    shadows_current: bool,
    color: Image,
    passes: Vec<Box<dyn Pass>>,
    readback: Readback,
    timestamps: Option<Timestamps>,
    /// Made for the first logged frame (captures).
    statistics: Option<PipelineStatistics>,
    spp: u32,
    pub setup: SetupTimings,
}

pub fn color_format(format: TargetFormat) -> vk::Format {
    match format {
        TargetFormat::Rgba16F => vk::Format::R16G16B16A16_SFLOAT,
        TargetFormat::Rgba32F => vk::Format::R32G32B32A32_SFLOAT,
    }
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
        let mut plan = FramePlan::build(scene, settings);
        // Every shadow map is a tile (six for a point light) of one depth image, read through
        // one binding; the environment has up to two (cube and lat-long). They share the
        // per-stage sampler limit (32 on lavapipe) with the textures. The atlas's side bounds
        // how many tiles fit.
        let samplers = ctx.info().max_per_stage_samplers as usize;
        let textures = scene.textures.len();
        let wanted = SceneBindings::of(scene, settings, !plan.shadow_lights().is_empty());
        let others = [wanted.shadow_atlas, wanted.env_cube, wanted.env_lat_long_bound].iter().filter(|b| **b).count();
        if textures + others > samplers {
            return Err(crate::Error::Unsupported(format!(
                "the scene has {textures} textures; this device allows {samplers} sampled images per shader stage, {others} of them for the shadow maps and the environment"
            )));
        }
        let max_tiles = crate::shadow::atlas::max_tiles(settings.shadow_res, ctx.info().max_image_dimension_2d);
        let fitting = crate::shadow::atlas::maps_within_tiles(scene, &plan.shadow_lights(), max_tiles);
        let over_budget = plan.limit_shadow_maps(
            fitting,
            &format!(
                "the shadow maps would need more than the {max_tiles} tiles of {r}x{r} that fit in this device's largest image ({d}x{d}); lower --shadow-res",
                r = settings.shadow_res,
                d = ctx.info().max_image_dimension_2d
            ),
        );
        let camera = settings.camera.unwrap_or_else(|| scene.camera_or_default());
        let ambient = settings.ambient.unwrap_or(scene.ambient);
        let aspect = settings.width as f32 / settings.height as f32;

        // The environment pass runs here, once (plan.once).
        let start = Instant::now();
        let bindings = SceneBindings::of(scene, settings, !plan.shadow_lights().is_empty());
        let environment = EnvironmentMaps::new(ctx, scene.environment.as_ref(), settings.env_res, &bindings)?;
        let environment_ms = start.elapsed().as_secs_f64() * 1e3;
        let variants = forward_variants(scene, settings);
        let start = Instant::now();
        let shadows = ShadowMaps::new(ctx, scene, settings, &plan)?;
        let debug_light = settings.debug_light.or_else(|| plan.shadow_lights().first().copied()).unwrap_or(0);
        let texture_mips: Vec<bool> =
            crate::plan::minification::mip_needs(scene, settings).iter().map(|n| n.needs_chain()).collect();
        let params = UploadParams {
            texture_mips: &texture_mips,
            camera: &camera,
            ambient,
            aspect,
            filter: settings.filter,
            mips: settings.mips,
            shadows: &shadows,
            environment: &environment,
            shadow_normal_offset: settings.shadow_bias.normal,
            debug_light: debug_light as u32,
        };
        let mut gpu_scene = GpuScene::upload(ctx, scene, &params)?;
        gpu_scene.warnings.extend(over_budget);
        let setup_upload = start.elapsed();

        let format = color_format(settings.target_format);
        let color = Image::new(
            ctx,
            &ImageDesc {
                name: "hdr colour",
                format,
                width: settings.width,
                height: settings.height,
                usage: vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
                mip_levels: 1,
                cube: false,
            },
        )?;
        let start = Instant::now();
        let mut passes: Vec<Box<dyn Pass>> = Vec::new();
        let mut shadow_pipeline: Option<Rc<ShadowPipeline>> = None;
        for planned in &plan.passes {
            match planned.kind {
                PassKind::Forward => passes.push(Box::new(ForwardPass::new(
                    ctx,
                    settings,
                    &bindings,
                    &variants,
                    &gpu_scene,
                    (format, color.extent()),
                )?)),
                PassKind::Skybox => {
                    let magnified = environment.face_size(bindings.skybox_env).is_some_and(|n| {
                        crate::plan::minification::skybox_magnified(&camera, settings.height, f64::from(n))
                    });
                    passes.push(Box::new(SkyboxPass::new(ctx, bindings.skybox_env, magnified, &gpu_scene, format)?))
                }
                PassKind::Environment | PassKind::MipChains => {
                    unreachable!("{} runs once, not per frame", planned.kind.name())
                }
                PassKind::Shadow { light, map } => {
                    let pipeline = match &shadow_pipeline {
                        Some(p) => Rc::clone(p),
                        None => shadow_pipeline.insert(ShadowPipeline::new(ctx, &gpu_scene, settings)?).clone(),
                    };
                    let casting = plan.casting_instances(light).to_vec();
                    passes.push(Box::new(ShadowPass::new(pipeline, light, map, casting)));
                }
            }
        }
        let pipelines_ms = start.elapsed().as_secs_f64() * 1e3;
        let readback = Readback::new(ctx, &color)?;
        // One span per pass, and one for the readback copy.
        let timestamps = Timestamps::new(ctx, plan.passes.len() as u32 + 1)?;
        let setup = SetupTimings {
            upload_ms: setup_upload.as_secs_f64() * 1e3,
            upload_bytes: gpu_scene.uploaded_bytes,
            pipelines_ms,
            environment_ms: environment.present.then_some(environment_ms),
            environment_gpu_ms: environment.conversion_ms,
            textures_gpu_ms: gpu_scene.textures_gpu_ms,
        };
        Ok(Renderer {
            ctx: ctx.clone(),
            plan,
            scene: gpu_scene,
            shadows,
            environment,
            shadows_current: false,
            color,
            passes,
            readback,
            timestamps,
            statistics: None,
            spp: settings.spp,
            setup,
        })
    }

    /// Things the user should know about the upload (downscaled textures).
    pub fn warnings(&self) -> &[String] {
        &self.scene.warnings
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
        let Some(atlas) = &self.shadows.atlas else {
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
        let Some(cube) = &self.environment.cube else {
            return Err(crate::Error::Usage(
                "--debug env shows the cube map, and --env-map spherical makes none: drop --env-map spherical".into(),
            ));
        };
        let faces = Readback::read_now(&self.ctx, cube)?.rgba_f32()?;
        Ok(crate::capture::images::cube_cross(&faces, cube.extent().width as usize))
    }

    /// Each uploaded texture image's name and mip level count (1: no chain was built).
    pub fn texture_levels(&self) -> Vec<(String, u32)> {
        self.scene.textures.iter().map(|t| (t.name().to_string(), t.mip_levels())).collect()
    }

    /// Textures' device memory with mips, and without (base levels only).
    pub fn texture_memory(&self) -> (u64, u64) {
        self.scene.texture_memory()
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

    /// Runs the frame's passes one submission each, every shadow pass included, and calls
    /// `after` once each pass has completed: a capture reads the pass's outputs there, as
    /// they are at that point of the frame. The shadow maps are current afterwards.
    pub fn render_pass_by_pass(
        &mut self,
        mut after: impl FnMut(&dyn Pass, &FrameResources) -> Result<()>,
    ) -> Result<()> {
        let ctx = self.ctx.clone();
        let resources =
            FrameResources { scene: &self.scene, frame_offset: 0, color: &self.color, shadows: &self.shadows };
        for pass in &self.passes {
            ctx.submit_and_wait(&pass.kind().label(), |cmd| {
                let mut recording = Recording { timestamps: None, statistics: None, log: None };
                record_passes(&ctx, cmd, std::slice::from_ref(pass), &resources, false, &mut recording);
                Ok(())
            })?;
            after(pass.as_ref(), &resources)?;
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
        let resources = FrameResources {
            scene: &self.scene,
            frame_offset: self.scene.frame_offset(slot),
            color: &self.color,
            shadows: &self.shadows,
        };
        let mut recording = Recording { timestamps, statistics: None, log: None };
        let recorded = record_passes(&self.ctx, cmd, &self.passes, &resources, self.shadows_current, &mut recording);
        self.shadows_current = true;
        recorded
    }

    /// One frame for `blinn bench`: the passes only (no readback), submitted and waited
    /// for, with the CPU time spent recording, the wall time, and GPU time per pass and for
    /// the whole frame from timestamps.
    pub fn timed_frame(&mut self) -> Result<FrameTiming> {
        let ctx = self.ctx.clone();
        let skip_shadows = self.shadows_current;
        let resources =
            FrameResources { scene: &self.scene, frame_offset: 0, color: &self.color, shadows: &self.shadows };
        let passes = &self.passes;
        let timestamps = &mut self.timestamps;
        let mut record_ms = 0.0;
        let mut recorded = Vec::new();
        let start = Instant::now();
        ctx.submit_and_wait("bench frame", |cmd| {
            let recording_start = Instant::now();
            if let Some(ts) = timestamps.as_mut() {
                ts.reset(cmd);
            }
            // The whole frame's span takes the slot the readback's has in a render.
            let frame_span = timestamps.as_mut().and_then(|ts| ts.begin(cmd, FRAME_SPAN));
            let mut recording = Recording { timestamps: timestamps.as_mut(), statistics: None, log: None };
            recorded = record_passes(&ctx, cmd, passes, &resources, skip_shadows, &mut recording);
            if let (Some(ts), Some(span)) = (timestamps.as_mut(), frame_span) {
                ts.end(cmd, span);
            }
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
        &self.color
    }

    /// Moves the camera, for frames that use frame-constant slot `slot` (which no frame in
    /// flight may be reading).
    pub fn set_camera(&mut self, slot: u32, camera: &crate::scene::Camera) -> Result<()> {
        let extent = self.color.extent();
        self.scene.set_camera(slot, camera, extent.width as f32 / extent.height.max(1) as f32)
    }

    /// The context the renderer draws with.
    pub fn context(&self) -> &Context {
        &self.ctx
    }

    /// The environment's cube map and lat-long map, where they exist.
    pub fn environment_images(&self) -> (Option<&Image>, Option<&Image>) {
        (self.environment.cube.as_ref(), self.environment.lat_long.as_ref())
    }

    /// The uploaded texture images (one per scene image and colour space).
    pub fn texture_images(&self) -> &[Image] {
        &self.scene.textures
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
        let statistics = if log.is_some() { self.statistics.as_mut() } else { None };
        // The shadow maps depend on the lights and the casters only, which a renderer's scene
        // does not change: once rendered, they are current until invalidate_shadows.
        let skip_shadows = self.shadows_current;
        let resources =
            FrameResources { scene: &self.scene, frame_offset: 0, color: &self.color, shadows: &self.shadows };
        let mut recorded = Vec::new();
        let passes = &self.passes;
        let timestamps = &mut self.timestamps;
        let readback = &self.readback;
        let mut statistics = statistics;
        ctx.submit_and_wait("frame", |cmd| {
            if let Some(ts) = timestamps.as_mut() {
                ts.reset(cmd);
            }
            if let Some(stats) = statistics.as_mut() {
                stats.reset(cmd);
            }
            let mut recording =
                Recording { timestamps: timestamps.as_mut(), statistics: statistics.take(), log: log.as_deref_mut() };
            recorded = record_passes(&ctx, cmd, passes, &resources, skip_shadows, &mut recording);
            labels::begin(&ctx, cmd, READBACK_SPAN);
            let span = timestamps.as_mut().and_then(|ts| ts.begin(cmd, READBACK_SPAN));
            readback.record(&ctx, cmd, resources.color);
            if let (Some(ts), Some(span)) = (timestamps.as_mut(), span) {
                ts.end(cmd, span);
            }
            labels::end(&ctx, cmd);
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

/// What a recording of the passes also writes: timestamps, statistics, the capture log.
struct Recording<'a> {
    timestamps: Option<&'a mut Timestamps>,
    statistics: Option<&'a mut PipelineStatistics>,
    log: Option<&'a mut Vec<PassLog>>,
}

/// Records every pass (the shadow passes unless `skip_shadows`), each in a debug label and a
/// timestamp span with the barriers it declared; returns the passes recorded.
fn record_passes(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    passes: &[Box<dyn Pass>],
    resources: &FrameResources,
    skip_shadows: bool,
    rec: &mut Recording,
) -> Vec<PassKind> {
    let mut recorded = Vec::new();
    for pass in passes {
        if skip_shadows && matches!(pass.kind(), PassKind::Shadow { .. }) {
            continue;
        }
        let label = pass.kind().label();
        labels::begin(ctx, cmd, &label);
        let span = rec.timestamps.as_deref_mut().and_then(|ts| ts.begin(cmd, &label));
        let mut batch = BarrierBatch::default();
        pass.declare(resources, &mut batch);
        batch.record(ctx, cmd);
        let query = rec.statistics.as_deref_mut().and_then(|s| s.begin(cmd));
        pass.record(ctx, cmd, resources);
        if let (Some(stats), Some(query)) = (rec.statistics.as_deref_mut(), query) {
            stats.end(cmd, query);
        }
        if let (Some(ts), Some(span)) = (rec.timestamps.as_deref_mut(), span) {
            ts.end(cmd, span);
        }
        if let Some(log) = rec.log.as_deref_mut() {
            log.push(PassLog {
                kind: pass.kind(),
                label: label.clone(),
                barriers: batch.records.clone(),
                draws: pass.draws(resources),
                statistics: None,
                gpu_ms: None,
            });
        }
        labels::end(ctx, cmd);
        recorded.push(pass.kind());
    }
    recorded
}
