//! `blinn study volume`: what a volume's accuracy costs. builtin:volume (Bucky, CUDA's
//! transfer function) at steps of 2 to 1/8 voxel, with opacity correction on and off,
//! empty-space skipping on and off, trilinear and nearest sampling, against the f64 march at
//! 1/16 of a voxel, trilinear and corrected (the volume as its transfer function and density
//! define it; without correction the picture changes with the step, so it cannot converge to
//! it): RMSE and mean FLIP of the linear RGB, and the volume pass's GPU time; and the
//! default settings lit by the scene's key light (--volume-shading on) against the lit march.

use super::report::{Column, PlotSpec, Row, Table};
use super::{metrics, timing};
use crate::error::Result;
use crate::gpu::Context;
use crate::plan::volume::world_step;
use crate::reference::blinn_phong::RefLight;
use crate::reference::raycast::pixel_ray;
use crate::reference::volume::{march, Compositing, March, Sampling, Shading, Transfer};
use crate::renderer::Renderer;
use crate::scene::volume_look::SceneVolume;
use crate::scene::Scene;
use crate::settings::{Settings, TargetFormat, VolumeCompositing, VolumeSampling, VolumeSettings, VolumeStep};

pub const STEPS: [f32; 5] = [2.0, 1.0, 0.5, 0.25, 0.125];
/// The truth's step, in voxels.
pub const TRUTH_STEP: f32 = 1.0 / 16.0;

/// The f64 march the volume pass does for `volume` of `scene` under `settings`, lit (where
/// the look says so) by the scene's lights and ambient.
pub fn march_for(scene: &Scene, volume: &SceneVolume, settings: &VolumeSettings) -> March {
    let look = &volume.look;
    let shading = look.shading.map(|s| Shading {
        specular: f64::from(s.specular),
        shininess: f64::from(s.shininess),
        ambient: scene.ambient.as_dvec3(),
        lights: scene.lights.iter().map(RefLight::from).collect(),
    });
    March {
        step: world_step(volume, settings.step),
        max_steps: settings.max_steps,
        density: f64::from(look.density),
        brightness: f64::from(look.brightness),
        offset: f64::from(look.offset),
        scale: f64::from(look.scale),
        transfer: Transfer { points: look.transfer.iter().map(|(x, c)| (f64::from(*x), c.as_dvec4())).collect() },
        compositing: match settings.compositing {
            VolumeCompositing::FrontToBack => Compositing::FrontToBack,
            VolumeCompositing::BackToFront => Compositing::BackToFront,
        },
        sampling: match settings.sampling {
            VolumeSampling::Trilinear => Sampling::Trilinear,
            VolumeSampling::Nearest => Sampling::Nearest,
        },
        cutoff: f64::from(settings.cutoff),
        correction: settings.correction_step().map(|r| world_step(volume, r)),
        shading,
    }
}

/// The f64 march of `scene`'s first volume at every pixel centre of a `size` x `size` frame,
/// from the near plane as the pass's rays start, composited over `under` (the clear colour)
/// as the pass does: linear RGBA, row-major from the top.
pub fn truth_image(scene: &Scene, settings: &VolumeSettings, size: u32, under: [f32; 4]) -> Vec<f32> {
    let camera = scene.camera_or_default();
    let volume = &scene.volumes[0];
    let m = march_for(scene, volume, settings);
    let forward = (camera.target - camera.eye).normalize().as_dvec3();
    let pixel = |i: u32| {
        let (eye, dir) = pixel_ray(&camera, size, size, i % size, i / size);
        let origin = eye + dir * (f64::from(camera.znear) / dir.dot(forward));
        let c = march(&volume.data, &volume.box_matrix, (origin, dir), f64::INFINITY, &m);
        let a = c.w.clamp(0.0, 1.0);
        [0, 1, 2].map(|k| (c[k] + (1.0 - a) * f64::from(under[k])) as f32)
    };
    let pixels = super::per_pixel((size * size) as usize, |i| pixel(i as u32));
    pixels.into_iter().flat_map(|[r, g, b]| [r, g, b, 1.0]).collect()
}

/// The render's RGB with alpha set to 1, as the truth image has it.
fn opaque(rgba: &[f32]) -> Vec<f32> {
    rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2], 1.0]).collect()
}

/// One configuration the study renders at every step.
struct Config {
    sampling: VolumeSampling,
    corrected: bool,
    skipping: bool,
    /// Blinn-Phong lighting of the samples, against the lit truth.
    shaded: bool,
}

fn configs() -> Vec<Config> {
    let mut all = Vec::new();
    for sampling in [VolumeSampling::Trilinear, VolumeSampling::Nearest] {
        for corrected in [true, false] {
            for skipping in [true, false] {
                all.push(Config { sampling, corrected, skipping, shaded: false });
            }
        }
    }
    // What lighting costs, at the default settings otherwise.
    all.push(Config { sampling: VolumeSampling::Trilinear, corrected: true, skipping: true, shaded: true });
    all
}

pub fn study(ctx: &Context, size: u32) -> Result<Table> {
    let scene = crate::scene::builtin::load("volume")?;
    let under = crate::passes::forward::CLEAR_COLOR;
    let truth_settings =
        VolumeSettings { step: VolumeStep::Voxels(TRUTH_STEP), max_steps: 1 << 20, ..VolumeSettings::default() };
    // builtin:volume is unlit; the lit configuration lights its samples, as
    // `--volume-shading on` does.
    let lit_scene = {
        let mut lit = scene.clone();
        for volume in &mut lit.volumes {
            volume.look.shading = Some(Default::default());
        }
        lit
    };
    timing::step(&format!("truth: the f64 march at 1/16 voxel, {size}x{size}"));
    let truth = truth_image(&scene, &truth_settings, size, under);
    timing::step(&format!("truth: the f64 march at 1/16 voxel, lit, {size}x{size}"));
    let lit_truth = truth_image(&lit_scene, &truth_settings, size, under);
    let mut rows = Vec::new();
    for config in configs() {
        for step in STEPS {
            let Config { sampling, corrected, skipping, shaded } = config;
            let volume = VolumeSettings {
                step: VolumeStep::Voxels(step),
                sampling,
                correction: corrected,
                skipping,
                ..VolumeSettings::default()
            };
            let settings = Settings {
                width: size,
                height: size,
                target_format: TargetFormat::Rgba32F,
                volume,
                ..Settings::default()
            };
            let label = format!(
                "{} voxel, {}, correction {}, skipping {}{}",
                step,
                if sampling == VolumeSampling::Trilinear { "trilinear" } else { "nearest" },
                if corrected { "on" } else { "off" },
                if skipping { "on" } else { "off" },
                if shaded { ", shaded" } else { "" }
            );
            let mut renderer = Renderer::new(ctx, if shaded { &lit_scene } else { &scene }, &settings)?;
            let times = timing::median_pass_ms(&mut renderer, &label, &["", "volume"])?;
            let frame = renderer.render()?;
            let rgb = opaque(&frame.rgba);
            let truth = if shaded { &lit_truth } else { &truth };
            rows.push(Row {
                label,
                values: vec![
                    f64::from(step),
                    times[0],
                    times[1],
                    metrics::rmse(&rgb, truth)?,
                    metrics::flip_mean(&rgb, truth, size, size)?,
                ],
            });
        }
    }
    timing::progress_done();
    let column = |name: &str, unit: &str| Column { name: name.into(), unit: unit.into() };
    Ok(Table {
        title: format!(
            "Volume rendering at {size}x{size}: builtin:volume against the f64 march at 1/16 voxel (trilinear, opacity corrected; lit for the shaded rows)"
        ),
        columns: vec![
            column("step", "voxels"),
            column("GPU time", "ms"),
            column("volume pass GPU time", "ms"),
            column("RMSE", "linear"),
            column("FLIP mean", ""),
        ],
        rows,
    })
}

pub fn plot() -> PlotSpec {
    PlotSpec {
        x_column: 2,
        y_column: 3,
        log_x: true,
        log_y: true,
        title: "Volume rendering: RMSE against the volume pass's GPU time (step x correction x skipping x sampling)"
            .into(),
    }
}
