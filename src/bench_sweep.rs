//! `blinn bench --sweep pixels|triangles|lights|draws`: how the frame's cost grows with one
//! quantity, everything else held still. Each point is `blinn bench` of a generated scene
//! (medians of the measured frames); the table and a log-log plot go through the studies'
//! report writer (Markdown, CSV, JSON, SVG, PNG).
//!
//! - pixels: builtin:wgpu-shadow from 256x256 to 2048x2048 (its shadow maps are reused, so
//!   the forward pass is what grows);
//! - triangles: one sphere from about 1k to 4M triangles, at 512x512, one light, no shadows;
//! - lights: a sphere on a plane under 1 to 64 point lights, at 512x512, no shadows;
//! - draws: 1 to 10,000 small cubes, one draw each, at 512x512, no shadows; CPU recording
//!   time per draw is the quantity to watch.

use crate::bench::{run, BenchOptions};
use crate::error::Result;
use crate::gpu::Context;
use crate::scene::shapes::{ground_plane, unit_cube, uv_sphere};
use crate::scene::{builtin, Camera, Light, LightKind, LightShadow, Material, MeshInstance, Scene};
use crate::settings::{Settings, ShadowFilter};
use crate::study::report::{Column, PlotSpec, Row, Table};
use glam::{Mat4, Vec3};

crate::choice! {
    /// `--sweep`: the quantity a sweep grows.
    pub enum Sweep for "--sweep", default Pixels {
        Pixels = "pixels",
        Triangles = "triangles",
        Lights = "lights",
        Draws = "draws",
    }
}

fn material() -> Material {
    Material::blinn_phong("clay", Vec3::new(0.6, 0.45, 0.35), Vec3::new(0.6, 0.45, 0.35), Vec3::splat(0.3), 32.0)
}

fn point(i: usize, n: usize) -> Light {
    let a = i as f32 / n as f32 * std::f32::consts::TAU;
    Light {
        name: format!("light {i}"),
        kind: LightKind::Point { position: Vec3::new(3.0 * a.cos(), 2.5, 3.0 * a.sin()) },
        color: Vec3::ONE,
        intensity: 8.0 / n as f32,
        range: None,
        shadow: LightShadow { cast: false, ..LightShadow::default() },
        attenuation: Default::default(),
    }
}

fn base(name: &str) -> Scene {
    Scene {
        name: name.into(),
        ambient: Vec3::splat(0.05),
        materials: vec![material()],
        camera: Some(Camera::look_at(Vec3::new(0.0, 2.0, 5.0), Vec3::ZERO, 45.0, 0.1)),
        ..Scene::default()
    }
}

/// One sphere of about `triangles` triangles.
fn sphere_scene(triangles: u32) -> Scene {
    let segments = ((f64::from(triangles)).sqrt().round() as u32).max(4);
    let mut scene = base(&format!("sphere of {segments}x{} segments", segments / 2));
    scene.meshes.push(uv_sphere("sphere", segments, (segments / 2).max(2)));
    scene.instances.push(MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY });
    scene.lights.push(point(0, 1));
    scene
}

fn lights_scene(lights: usize) -> Scene {
    let mut scene = base(&format!("sphere and plane under {lights} lights"));
    scene.meshes.push(uv_sphere("sphere", 64, 32));
    scene.meshes.push(ground_plane("ground", 8.0, 8));
    scene.instances.push(MeshInstance { mesh: 0, material: 0, transform: Mat4::from_translation(Vec3::Y) });
    scene.instances.push(MeshInstance { mesh: 1, material: 0, transform: Mat4::IDENTITY });
    scene.lights = (0..lights).map(|i| point(i, lights)).collect();
    scene
}

fn draws_scene(draws: usize) -> Scene {
    let mut scene = base(&format!("{draws} cubes"));
    // Two copies of the cube, alternating: consecutive instances of one mesh would be one
    // instanced draw (scene::draw_batches), and this sweep measures draws.
    scene.meshes.push(unit_cube("cube"));
    scene.meshes.push(unit_cube("cube copy"));
    let side = (draws as f64).sqrt().ceil() as usize;
    let spacing = 4.0 / side as f32;
    for i in 0..draws {
        let (x, z) = ((i % side) as f32, (i / side) as f32);
        let t = Vec3::new((x - 0.5 * side as f32) * spacing, 0.0, (z - 0.5 * side as f32) * spacing);
        scene.instances.push(MeshInstance {
            mesh: i % 2,
            material: 0,
            transform: Mat4::from_translation(t) * Mat4::from_scale(Vec3::splat(0.3 * spacing)),
        });
    }
    scene.lights.push(point(0, 1));
    scene
}

/// The sweep's table: one row per point.
pub fn table(ctx: &Context, sweep: Sweep, options: BenchOptions, progress: &mut dyn FnMut(&str)) -> Result<Table> {
    let quiet = Settings { width: 512, height: 512, shadows: ShadowFilter::Off, ..Settings::default() };
    let points: Vec<(f64, Scene, Settings)> = match sweep {
        Sweep::Pixels => [256u32, 512, 1024, 2048]
            .into_iter()
            .map(|side| {
                let settings = Settings { width: side, height: side, shadow_res: 512, ..Settings::default() };
                (f64::from(side * side), builtin::load("wgpu-shadow").expect("a built-in"), settings)
            })
            .collect(),
        Sweep::Triangles => [1_000u32, 4_000, 16_000, 64_000, 256_000, 1_000_000, 4_000_000]
            .into_iter()
            .map(|t| {
                let scene = sphere_scene(t);
                let real = scene.triangle_count() as f64;
                (real, scene, quiet.clone())
            })
            .collect(),
        Sweep::Lights => {
            [1usize, 2, 4, 8, 16, 32, 64].into_iter().map(|n| (n as f64, lights_scene(n), quiet.clone())).collect()
        }
        Sweep::Draws => {
            [1usize, 10, 100, 1000, 10_000].into_iter().map(|n| (n as f64, draws_scene(n), quiet.clone())).collect()
        }
    };
    let mut rows = Vec::new();
    for (x, scene, settings) in points {
        progress(&format!("{} = {x}: {}", sweep.name(), scene.name));
        // A sweep reports frame times only; its start-up split is not read.
        let clock = super::bench::ProcessClock { started: std::time::Instant::now(), instance_device_ms: 0.0 };
        let report = run(ctx, &scene, &settings, options, clock, &mut |_| {})?;
        let gpu = report.frame_gpu.map_or(f64::NAN, |s| s.median);
        let draws = scene.instances.len() as f64;
        rows.push(Row {
            label: format!("{} {x}", sweep.name()),
            values: vec![x, gpu, report.wall.median, report.record.median, 1000.0 * report.record.median / draws],
        });
    }
    let column = |name: &str, unit: &str| Column { name: name.into(), unit: unit.into() };
    Ok(Table {
        title: format!("blinn bench --sweep {}: medians of {} frames per point", sweep.name(), options.frames),
        columns: vec![
            column(sweep.name(), ""),
            column("GPU time", "ms"),
            column("wall time", "ms"),
            column("CPU record", "ms"),
            column("CPU record per draw", "us"),
        ],
        rows,
    })
}

pub fn plot(sweep: Sweep) -> PlotSpec {
    // The draws sweep is about the CPU: its plot is recording time per draw.
    let y_column = if sweep == Sweep::Draws { 4 } else { 1 };
    PlotSpec {
        x_column: 0,
        y_column,
        log_x: true,
        log_y: true,
        title: match sweep {
            Sweep::Draws => "CPU recording time per draw against the number of draws".into(),
            other => format!("GPU time per frame against {}", other.name()),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_generated_scenes_have_what_the_sweep_says() {
        let t = sphere_scene(4_000_000).triangle_count();
        assert!((3_600_000..4_400_000).contains(&t), "{t} triangles");
        assert_eq!(lights_scene(64).lights.len(), 64);
        assert_eq!(draws_scene(10_000).instances.len(), 10_000);
        assert_eq!(crate::scene::draw_batches::draw_batches(&draws_scene(10_000)).len(), 10_000, "one draw each");
        assert!("colours".parse::<Sweep>().is_err());
    }
}
