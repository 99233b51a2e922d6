//! `blinn study normals`: the three `--normals` weightings (plain, area, angle) that give a
//! mesh without normals its vertex normals, on UV spheres and on a sphere whose quads are
//! split along random diagonals (so that the faces around a vertex differ in number, angle
//! and area, as in a mesh from a modeller), against the analytic normal (the position on the
//! unit sphere) and against the shading study's f64 Blinn-Phong image of the exact sphere.
//! The analytic normals are a row too: what any weighting could reach on that mesh.
//!
//! Time: the frame's GPU time, which the weighting cannot change (the same vertices reach the
//! GPU), and the CPU time of computing the normals, the only place the weighting costs.

use super::report::{Column, PlotSpec, Row, Table};
use super::{metrics, shading, timing};
use crate::error::Result;
use crate::gpu::Context;
use crate::renderer::Renderer;
use crate::scene::normals::{vertex_normals_weighted, NormalWeighting};
use crate::scene::shapes::uv_sphere;
use crate::scene::{builtin, Mesh};
use crate::settings::Settings;
use std::time::Instant;

/// The meshes: (label, segments, rings, random diagonals).
pub const MESHES: [(&str, u32, u32, bool); 3] =
    [("uv 16x8", 16, 8, false), ("uv 32x16", 32, 16, false), ("irregular 32x16", 32, 16, true)];

/// Runs of the CPU normal computation whose median is reported.
const CPU_RUNS: usize = 9;

/// A unit UV sphere whose quads are each split along one of their two diagonals, chosen by a
/// fixed hash of the quad: the vertices stay on the sphere (the analytic normal is still the
/// position) while the triangle fans around them become irregular.
pub fn irregular_sphere(segments: u32, rings: u32) -> Mesh {
    let mut mesh = uv_sphere("irregular sphere", segments, rings);
    let row = segments + 1;
    let mut indices = Vec::with_capacity(mesh.indices.len());
    for ring in 0..rings {
        for seg in 0..segments {
            let a = ring * row + seg;
            let b = a + row;
            let pole = ring == 0 || ring == rings - 1;
            // The pole rows keep their single triangles (the other one has zero area).
            if pole || hash(ring * 7919 + seg) & 1 == 0 {
                if ring != 0 {
                    indices.extend_from_slice(&[a, b, a + 1]);
                }
                if ring != rings - 1 {
                    indices.extend_from_slice(&[a + 1, b, b + 1]);
                }
            } else {
                // The other diagonal, a to b + 1, with the same winding.
                indices.extend_from_slice(&[a, b, b + 1, a, b + 1, a + 1]);
            }
        }
    }
    mesh.indices = indices;
    mesh
}

/// A 32-bit integer hash (the "lowbias32" mix), so that the diagonals look random but are the
/// same in every run.
fn hash(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^ (x >> 16)
}

/// Mean and largest angle, in degrees, between each vertex normal and the analytic one, over
/// the vertices a triangle uses (a UV sphere's last pole vertex is on none: it gets +Y).
pub fn angle_errors(mesh: &Mesh) -> (f64, f64) {
    let mut used = vec![false; mesh.positions.len()];
    mesh.indices.iter().for_each(|&i| used[i as usize] = true);
    let angles: Vec<f64> = mesh
        .positions
        .iter()
        .zip(&mesh.normals)
        .zip(used)
        .filter(|(_, used)| *used)
        .map(|((p, n), _)| p.as_dvec3().normalize().angle_between(n.as_dvec3().normalize()).to_degrees())
        .collect();
    let mean = angles.iter().sum::<f64>() / angles.len().max(1) as f64;
    (mean, angles.iter().copied().fold(0.0, f64::max))
}

/// The normals of `mesh` with `weighting`, and the median CPU milliseconds of computing them.
fn weighted(mesh: &Mesh, weighting: NormalWeighting) -> (Vec<glam::Vec3>, f64) {
    let mut times = Vec::with_capacity(CPU_RUNS);
    let mut normals = Vec::new();
    for _ in 0..CPU_RUNS {
        let start = Instant::now();
        normals = vertex_normals_weighted(&mesh.positions, &mesh.indices, weighting);
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    (normals, times[CPU_RUNS / 2])
}

pub fn study(ctx: &Context, width: u32, height: u32) -> Result<Table> {
    let reference = shading::reference_image(width, height);
    let mut rows = Vec::new();
    for (name, segments, rings, irregular) in MESHES {
        let base = if irregular { irregular_sphere(segments, rings) } else { uv_sphere("sphere", segments, rings) };
        let variants = NormalWeighting::ALL
            .iter()
            .map(|&w| {
                let (normals, cpu_ms) = weighted(&base, w);
                (w.name().to_string(), Mesh { normals, ..base.clone() }, cpu_ms)
            })
            .chain(std::iter::once(("analytic".to_string(), base.clone(), 0.0)));
        for (weighting, mesh, cpu_ms) in variants {
            let label = format!("{weighting} {name}");
            let (mean_angle, max_angle) = angle_errors(&mesh);
            let mut scene = builtin::sphere_scene();
            scene.meshes[0] = mesh;
            let settings = Settings { width, height, ..Settings::default() };
            let mut renderer = Renderer::new(ctx, &scene, &settings)?;
            let (frame, gpu_ms) = timing::median_gpu_ms(&mut renderer, &label)?;
            rows.push(Row {
                label,
                values: vec![
                    gpu_ms,
                    cpu_ms,
                    mean_angle,
                    max_angle,
                    metrics::rmse(&frame.rgba, &reference)?,
                    metrics::flip_mean(&frame.rgba, &reference, width, height)?,
                ],
            });
        }
    }
    timing::progress_done();
    let column = |name: &str, unit: &str| Column { name: name.into(), unit: unit.into() };
    Ok(Table {
        title: format!(
            "Vertex-normal weighting (--normals) on spheres at {width}x{height}, against the analytic normal and f64 shading"
        ),
        columns: vec![
            column("GPU time", "ms"),
            column("CPU normals", "ms"),
            column("mean angle error", "deg"),
            column("max angle error", "deg"),
            column("RMSE", "linear"),
            column("FLIP mean", ""),
        ],
        rows,
    })
}

pub fn plot() -> PlotSpec {
    PlotSpec {
        x_column: 0,
        y_column: 4,
        log_x: true,
        log_y: true,
        title: "Vertex-normal weighting: RMSE against f64 shading, against GPU time".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_irregular_sphere_keeps_its_triangles_and_winding() {
        let (regular, irregular) = (uv_sphere("s", 32, 16), irregular_sphere(32, 16));
        assert_eq!(irregular.indices.len(), regular.indices.len());
        assert_ne!(irregular.indices, regular.indices, "some diagonals are flipped");
        // Every face still faces outward: its normal points away from the centre.
        for tri in irregular.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| irregular.positions[tri[k] as usize]);
            let n = (b - a).cross(c - a);
            assert!(n.dot(a + b + c) > 0.0, "an inward face {tri:?}");
        }
    }

    #[test]
    fn analytic_normals_have_no_angle_error_and_weighted_ones_some() {
        let sphere = irregular_sphere(32, 16);
        let (mean, max) = angle_errors(&sphere);
        assert!(mean < 1e-4 && max < 1e-3, "analytic: mean {mean}, max {max} degrees");
        let plain = Mesh { normals: weighted(&sphere, NormalWeighting::Plain).0, ..sphere.clone() };
        let angle = Mesh { normals: weighted(&sphere, NormalWeighting::Angle).0, ..sphere };
        let (plain_mean, _) = angle_errors(&plain);
        let (angle_mean, _) = angle_errors(&angle);
        // On irregular fans the angle weighting is the one independent of the split.
        assert!(angle_mean < plain_mean, "angle {angle_mean} against plain {plain_mean} degrees");
        assert!(plain_mean > 0.01, "plain {plain_mean} degrees");
    }
}
