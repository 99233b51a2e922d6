//! `blinn study noise`: what antialiasing solid textures costs and buys. An fBm floor
//! (scale 8, seen towards the horizon, where one pixel spans many lattice cells of the fine
//! octaves) at 1, 2, 4 and 8 octaves, computed per pixel with `--noise-aa off` and `clamp`,
//! against the same pattern supersampled at 256 jittered samples a pixel with every octave
//! (the truth): RMSE and PSNR in linear light, mean FLIP, the frame's GPU time (the forward
//! pass is its only pass), and the memory the technique adds; and the same pattern baked
//! into 64^3, 128^3 and 256^3 volumes (`--solid baked N`, sampled trilinearly), with the
//! once-only bake's GPU time and its volume's bytes.

use super::report::{Column, PlotSpec, Row, Table};
use super::{metrics, timing};
use crate::error::Result;
use crate::gpu::Context;
use crate::renderer::Renderer;
use crate::scene::solid::{SolidPattern, SolidTexture};
use crate::scene::{shapes, Camera, Light, LightKind, LightShadow, Material, MeshInstance, Scene};
use crate::settings::{NoiseAa, Settings, ShadowFilter, SolidMode, TargetFormat};
use glam::{Mat4, Vec3};

pub const OCTAVES: [u32; 4] = [1, 2, 4, 8];
/// Samples a pixel of the truth.
pub const TRUTH_SPP: u32 = 256;
/// The baked rows' volume sides.
pub const BAKE_SIZES: [u32; 3] = [64, 128, 256];

/// The floor: a 60-unit fBm plane under a light straight down, the camera low over it.
pub fn scene(octaves: u32) -> Scene {
    let solid = SolidTexture { scale: 8.0, octaves, ..SolidTexture::new(SolidPattern::Fbm) };
    let material =
        Material { solid: Some(solid), ..Material::blinn_phong("fbm", Vec3::ZERO, Vec3::splat(0.8), Vec3::ZERO, 1.0) };
    Scene {
        name: format!("noise study, {octaves} octaves"),
        meshes: vec![shapes::ground_plane("floor", 60.0, 1)],
        materials: vec![material],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
        lights: vec![Light {
            name: "down".into(),
            kind: LightKind::Directional { direction: Vec3::NEG_Y },
            color: Vec3::ONE,
            intensity: 1.0,
            range: None,
            shadow: LightShadow { cast: false, ..LightShadow::default() },
            attenuation: Default::default(),
        }],
        camera: Some(Camera::look_at(Vec3::new(0.0, 0.6, 4.0), Vec3::new(0.0, 0.2, -4.0), 50.0, 0.1)),
        ..Scene::default()
    }
}

fn settings(width: u32, height: u32, noise_aa: NoiseAa, spp: u32) -> Settings {
    Settings {
        width,
        height,
        noise_aa,
        spp,
        solid: SolidMode::Computed,
        shadows: ShadowFilter::Off,
        target_format: TargetFormat::Rgba32F,
        ..Settings::default()
    }
}

pub fn study(ctx: &Context, width: u32, height: u32) -> Result<Table> {
    let mut rows = Vec::new();
    for octaves in OCTAVES {
        let scene = scene(octaves);
        timing::step(&format!("truth: {octaves} octaves at {TRUTH_SPP} samples a pixel"));
        let truth = Renderer::new(ctx, &scene, &settings(width, height, NoiseAa::Off, TRUTH_SPP))?.render()?.rgba;
        let mut configs: Vec<(String, Settings)> = [NoiseAa::Off, NoiseAa::Clamp]
            .map(|aa| (format!("{octaves} octaves, computed, --noise-aa {aa}"), settings(width, height, aa, 1)))
            .to_vec();
        for n in BAKE_SIZES {
            let baked = Settings { solid: SolidMode::Baked(n), ..settings(width, height, NoiseAa::Off, 1) };
            configs.push((format!("{octaves} octaves, baked {n}^3"), baked));
        }
        for (label, s) in configs {
            let mut renderer = Renderer::new(ctx, &scene, &s)?;
            let bake_ms = renderer.setup.once_gpu_ms.iter().fold(0.0, |sum, (_, ms)| sum + ms);
            let memory = match s.solid {
                SolidMode::Baked(n) => f64::from(n).powi(3) * 8.0,
                SolidMode::Computed => 0.0,
            };
            let (frame, gpu_ms) = timing::median_gpu_ms(&mut renderer, &label)?;
            rows.push(Row {
                label,
                values: vec![
                    f64::from(octaves),
                    gpu_ms,
                    bake_ms,
                    metrics::rmse(&frame.rgba, &truth)?,
                    metrics::psnr(&frame.rgba, &truth)?,
                    metrics::flip_mean(&frame.rgba, &truth, width, height)?,
                    memory,
                ],
            });
        }
    }
    timing::progress_done();
    let column = |name: &str, unit: &str| Column { name: name.into(), unit: unit.into() };
    Ok(Table {
        title: format!(
            "Solid-texture antialiasing at {width}x{height}: an fBm floor towards the horizon, against {TRUTH_SPP} samples a pixel"
        ),
        columns: vec![
            column("octaves", ""),
            column("GPU time", "ms"),
            column("bake GPU time (once)", "ms"),
            column("RMSE", "linear"),
            column("PSNR", "dB"),
            column("FLIP mean", ""),
            column("memory", "bytes"),
        ],
        rows,
    })
}

pub fn plot() -> PlotSpec {
    PlotSpec {
        x_column: 1,
        y_column: 3,
        log_x: true,
        log_y: true,
        title: "Solid textures: RMSE against GPU time (octaves x computed, clamped, baked)".into(),
    }
}
