//! `blinn study shading`: flat, Gouraud and Phong shading on spheres of rising tessellation,
//! against Blinn-Phong evaluated in f64 on the analytic sphere at every pixel centre. The
//! notes' claim: the three converge as the mesh gets finer.

use super::report::{Column, PlotSpec, Row, Table};
use super::{metrics, timing};
use crate::error::Result;
use crate::gpu::Context;
use crate::passes::forward::CLEAR_COLOR;
use crate::reference::blinn_phong::{shade, RefLight, RefMaterial};
use crate::reference::raycast::{intersect_sphere, pixel_ray};
use crate::renderer::Renderer;
use crate::scene::builtin;
use crate::scene::shapes::uv_sphere;
use crate::settings::{Settings, Shading};
use glam::DVec3;

/// (segments, rings) of the spheres, coarse to fine.
pub const TESSELLATIONS: [(u32, u32); 6] = [(8, 4), (16, 8), (32, 16), (64, 32), (128, 64), (256, 128)];

/// builtin:sphere's light and material on the analytic unit sphere, as an f64 image with the
/// renderer's clear colour where the pixel centre's ray misses. The normals and hdr-format
/// studies use it too.
pub fn reference_image(width: u32, height: u32) -> Vec<f32> {
    let scene = builtin::sphere_scene();
    let camera = scene.camera.expect("builtin:sphere has a camera");
    let material = RefMaterial::from(&scene.materials[0]);
    let lights: Vec<RefLight> = scene.lights.iter().map(RefLight::from).collect();
    let mut rgba = Vec::with_capacity((width * height * 4) as usize);
    for y in 0..height {
        for x in 0..width {
            let (origin, dir) = pixel_ray(&camera, width, height, x, y);
            match intersect_sphere(origin, dir, DVec3::ZERO, 1.0) {
                Some(t) => {
                    let p = origin + dir * t;
                    let c = shade(p, p, origin, &material, scene.ambient.as_dvec3(), &lights);
                    rgba.extend([c.x as f32, c.y as f32, c.z as f32, 1.0]);
                }
                None => rgba.extend(CLEAR_COLOR),
            }
        }
    }
    rgba
}

pub fn study(ctx: &Context, width: u32, height: u32) -> Result<Table> {
    let reference = reference_image(width, height);
    let mut rows = Vec::new();
    for (segments, rings) in TESSELLATIONS {
        let mut scene = builtin::sphere_scene();
        scene.meshes[0] = uv_sphere("sphere", segments, rings);
        let triangles = scene.triangle_count() as f64;
        for shading in Shading::ALL {
            let settings = Settings { width, height, shading, ..Settings::default() };
            let mut renderer = Renderer::new(ctx, &scene, &settings)?;
            let label = format!("{} {segments}x{rings}", shading.name());
            let (frame, gpu_ms) = timing::median_gpu_ms(&mut renderer, &label)?;
            rows.push(Row {
                label,
                values: vec![
                    triangles,
                    gpu_ms,
                    metrics::rmse(&frame.rgba, &reference)?,
                    metrics::psnr(&frame.rgba, &reference)?,
                    metrics::flip_mean(&frame.rgba, &reference, width, height)?,
                ],
            });
        }
    }
    timing::progress_done();
    Ok(Table {
        title: format!("Shading frequency against tessellation at {width}x{height}, against f64 on the exact sphere"),
        columns: vec![
            Column { name: "triangles".into(), unit: String::new() },
            Column { name: "GPU time".into(), unit: "ms".into() },
            Column { name: "RMSE".into(), unit: "linear".into() },
            Column { name: "PSNR".into(), unit: "dB".into() },
            Column { name: "FLIP mean".into(), unit: String::new() },
        ],
        rows,
    })
}

pub fn plot() -> PlotSpec {
    PlotSpec {
        x_column: 1,
        y_column: 2,
        log_x: true,
        log_y: true,
        title: "Flat, Gouraud and Phong: RMSE against GPU time as tessellation rises".into(),
    }
}
