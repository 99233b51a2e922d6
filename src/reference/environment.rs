//! The f64 ground truth of environment lookups: E(d) read straight from the source map with
//! bilinear filtering, the way the GPU's level 0 would be read if nothing were resampled.
//! For a lat-long source this is what the cube map approximates; for six faces, what the
//! cube map holds.

use crate::reference::raycast::image_ray;
use crate::scene::environment::{lat_long_uv, EnvSource, Environment};
use crate::scene::Camera;
use crate::shadow::views::{cube_face, CUBE_FACES};
use glam::DVec3;

/// The truth of a filtered render: per pixel (row-major), the mean of `f(origin, direction)`
/// over `rays` x `rays` stratified rays through it (1: the pixel's centre); None where any
/// ray gives None.
pub fn pixel_average(
    camera: &Camera,
    size: (u32, u32),
    rays: u32,
    f: impl Fn(DVec3, DVec3) -> Option<DVec3>,
) -> Vec<Option<DVec3>> {
    let (w, h) = size;
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let mut sum = DVec3::ZERO;
            for j in 0..rays {
                for i in 0..rays {
                    let sx = f64::from(x) + (f64::from(i) + 0.5) / f64::from(rays);
                    let sy = f64::from(y) + (f64::from(j) + 0.5) / f64::from(rays);
                    let (o, d) = image_ray(camera, w, h, sx, sy);
                    sum += f(o, d)?;
                }
            }
            Some(sum / f64::from(rays * rays))
        })
        .collect()
}

/// E(d) for a unit (or any non-zero) direction d.
pub fn radiance(env: &Environment, d: DVec3) -> DVec3 {
    let d = d.normalize();
    match &env.source {
        EnvSource::LatLong { width, height, texels } => {
            let (u, v) = lat_long_uv(d.to_array());
            // Longitude wraps, latitude clamps at the poles (the GPU's sampler does the same).
            bilinear(*width, *height, texels, u, v, true)
        }
        EnvSource::Faces { size, faces } => {
            let (face, u, v) = face_uv(d);
            bilinear(*size, *size, &faces[face], u, v, false)
        }
    }
}

/// The cube face direction d falls in and its coordinates there, in [0, 1] (Vulkan's
/// selection and sc, tc, ma table).
pub fn face_uv(d: DVec3) -> (usize, f64, f64) {
    let face = cube_face(d);
    let (s, t, major) = CUBE_FACES[face];
    let ma = d.dot(major).abs();
    (face, (d.dot(s) / ma + 1.0) * 0.5, (d.dot(t) / ma + 1.0) * 0.5)
}

/// Bilinear lookup at (u, v) of a w x h image with texel centres at (i + 0.5) / w; u wraps
/// when `wrap_u`, else clamps, and v always clamps.
fn bilinear(w: u32, h: u32, texels: &[[f32; 3]], u: f64, v: f64, wrap_u: bool) -> DVec3 {
    let (w, h) = (i64::from(w), i64::from(h));
    let x = u * w as f64 - 0.5;
    let y = v * h as f64 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let at = |i: i64, j: i64| {
        let i = if wrap_u { i.rem_euclid(w) } else { i.clamp(0, w - 1) };
        let j = j.clamp(0, h - 1);
        let t = texels[(j * w + i) as usize];
        DVec3::new(f64::from(t[0]), f64::from(t[1]), f64::from(t[2]))
    };
    let (x0, y0) = (x0 as i64, y0 as i64);
    let top = at(x0, y0).lerp(at(x0 + 1, y0), fx);
    let bottom = at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), fx);
    top.lerp(bottom, fy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookups_hit_texel_centres_exactly_and_wrap_the_seam() {
        // 4x2 lat-long: texel (i, j) holds i + 10 j in red.
        let texels: Vec<[f32; 3]> = (0..8).map(|k| [(k % 4) as f32 + 10.0 * (k / 4) as f32, 0.0, 0.0]).collect();
        let (env, _) = Environment::lat_long("t", 4, 2, texels).unwrap();
        let centre = |i: f64, j: f64| crate::scene::environment::lat_long_direction((i + 0.5) / 4.0, (j + 0.5) / 2.0);
        for (i, j) in [(0.0, 0.0), (3.0, 1.0), (2.0, 0.0)] {
            let e = radiance(&env, DVec3::from_array(centre(i, j)));
            assert!((e.x - (i + 10.0 * j)).abs() < 1e-9, "{i} {j}: {e}");
        }
        // Halfway across the seam between the last and the first column: their mean.
        let seam = radiance(&env, DVec3::from_array(crate::scene::environment::lat_long_direction(0.0, 0.25)));
        assert!((seam.x - 1.5).abs() < 1e-9, "{seam}");
        // Face coordinates of a few directions, against Vulkan's table.
        assert_eq!(face_uv(DVec3::X), (0, 0.5, 0.5));
        let (f, u, v) = face_uv(DVec3::new(0.5, 1.0, -1.0));
        assert_eq!(f, 2);
        assert!((u - 0.75).abs() < 1e-12 && v.abs() < 1e-12, "{u} {v}");
    }
}
