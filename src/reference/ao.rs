//! Ambient occlusion in f64, the ground truth for occlusion maps, baked AO and screen-space
//! AO: at a surface point, the fraction of cosine-weighted hemisphere directions whose ray
//! escapes the scene's triangles within a distance d (1 fully open, 0 fully enclosed).
//!
//! The directions are stratified and reproducible: `rays` cells of an m x n grid on the unit
//! square (m = floor(sqrt rays), n = ceil(rays / m)), one point in each at an offset hashed
//! from the cell (splitmix64, a fixed seed: the same rays every time), mapped to the unit disk
//! by Shirley and Chiu's concentric map and lifted to the hemisphere (Malley's method: a
//! uniform disk point lifted is cosine-distributed). Cell centres alone would line the
//! samples up with the concentric map's rows, so that an occluder whose edge follows them (a
//! ceiling: AO = (h / d)^2) is met at O(1 / sqrt(rays)); the jitter makes each boundary cell
//! an independent coin, and the expected error of such stratified estimates falls about as
//! rays^(-3/4) (`tests` below, one draw of that error: 0.035 at 16 rays, 4.1e-3 at 256 and
//! 3.7e-3 at 4096).

use super::shadow_factor::concentric_disk;
use super::visibility::TriangleBvh;
use crate::shadow::views::basis;
use glam::DVec3;

/// splitmix64: a well-mixed 64-bit hash, for reproducible jitter (bake's per-point seeds
/// too).
pub fn mix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// A number in [0, 1) from the hash of `k`.
fn unit(k: u64) -> f64 {
    (mix(k) >> 11) as f64 / (1u64 << 53) as f64
}

/// The `rays` stratified cosine-weighted directions about the unit normal `n` (seed 0).
pub fn hemisphere_directions(n: DVec3, rays: u32) -> Vec<DVec3> {
    hemisphere_directions_seeded(n, rays, 0)
}

/// As hemisphere_directions, with the jitter drawn from `seed`: a bake gives each point its
/// own seed, so that neighbouring texels' errors are independent noise instead of one
/// pattern repeated (which shows as bands).
pub fn hemisphere_directions_seeded(n: DVec3, rays: u32, seed: u64) -> Vec<DVec3> {
    // Seed 0 keeps the keys 2k, 2k + 1 of the unseeded directions.
    let salt = seed.wrapping_mul(0xd1b5_4a32_d192_ed03);
    let rays = rays.max(1);
    let m = (f64::from(rays).sqrt().floor() as u32).max(1);
    let columns = rays.div_ceil(m);
    let (t, b) = basis(n);
    (0..rays)
        .map(|k| {
            let (i, j) = (k % columns, k / columns);
            let u = (f64::from(i) + unit((2 * u64::from(k)) ^ salt)) / f64::from(columns);
            let v = (f64::from(j) + unit((2 * u64::from(k) + 1) ^ salt)) / f64::from(m);
            let d = concentric_disk(u, v);
            let z = (1.0 - d.length_squared()).max(0.0).sqrt();
            (t * d.x + b * d.y + n * z).normalize()
        })
        .collect()
}

/// The AO at point `p` with unit normal `n`: the fraction of `rays` cosine-weighted
/// directions whose ray, leaving `offset` along n (against self-hits), meets no triangle of
/// `bvh` within `distance`. Distance 0 (or less) sees nothing: 1.
pub fn ambient_occlusion(bvh: &TriangleBvh, p: DVec3, n: DVec3, rays: u32, distance: f64, offset: f64) -> f64 {
    ambient_occlusion_seeded(bvh, p, n, AoRays { count: rays, distance, offset, seed: 0 })
}

/// How ambient_occlusion_seeded casts its rays.
#[derive(Clone, Copy, Debug)]
pub struct AoRays {
    pub count: u32,
    pub distance: f64,
    /// How far along n the rays start (against self-hits).
    pub offset: f64,
    /// The jitter's seed (hemisphere_directions_seeded).
    pub seed: u64,
}

/// As ambient_occlusion, with the directions of `rays.seed`.
pub fn ambient_occlusion_seeded(bvh: &TriangleBvh, p: DVec3, n: DVec3, rays: AoRays) -> f64 {
    let AoRays { count: rays, distance, offset, seed } = rays;
    // NaN counts as 0 too.
    if distance.is_nan() || distance <= 0.0 {
        return 1.0;
    }
    let n = n.normalize_or(DVec3::Z);
    let origin = p + n * offset;
    let directions = hemisphere_directions_seeded(n, rays, seed);
    let escaped = directions.iter().filter(|&&d| !bvh.any_hit(origin, d, distance)).count();
    escaped as f64 / directions.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles of the square of half-side `s` at height `y`, facing down and up.
    fn square(y: f64, s: f64) -> Vec<[DVec3; 3]> {
        let c = |x: f64, z: f64| DVec3::new(x, y, z);
        vec![[c(-s, -s), c(s, -s), c(s, s)], [c(-s, -s), c(s, s), c(-s, s)]]
    }

    #[test]
    fn the_directions_are_cosine_distributed_unit_vectors_above_the_surface() {
        let n = DVec3::new(0.3, 0.9, -0.2).normalize();
        let dirs = hemisphere_directions(n, 4096);
        assert!(dirs.iter().all(|d| (d.length() - 1.0).abs() < 1e-12 && d.dot(n) >= 0.0));
        // Under a cosine distribution, E[cos] = 2/3 and E[cos^2] = 1/2.
        let mean = |f: &dyn Fn(f64) -> f64| dirs.iter().map(|d| f(d.dot(n))).sum::<f64>() / dirs.len() as f64;
        assert!((mean(&|c| c) - 2.0 / 3.0).abs() < 2e-3, "{}", mean(&|c| c));
        assert!((mean(&|c| c * c) - 0.5).abs() < 2e-3, "{}", mean(&|c| c * c));
        assert_eq!(dirs, hemisphere_directions(n, 4096), "the same rays every time");
    }

    #[test]
    fn an_open_plane_is_fully_open_and_a_closed_box_fully_closed() {
        let floor = TriangleBvh::new(square(0.0, 10.0));
        assert_eq!(ambient_occlusion(&floor, DVec3::ZERO, DVec3::Y, 256, 5.0, 1e-9), 1.0);
        // A closed unit cube around the point: every ray hits a wall within 2.
        let mut cube = Vec::new();
        for axis in 0..3 {
            for sign in [-1.0, 1.0] {
                for t in square(sign * 0.5, 0.5) {
                    cube.push(t.map(|v| match axis {
                        0 => v,
                        1 => DVec3::new(v.y, v.x, v.z),
                        _ => DVec3::new(v.x, v.z, v.y),
                    }));
                }
            }
        }
        let cube = TriangleBvh::new(cube);
        assert_eq!(ambient_occlusion(&cube, DVec3::new(0.1, -0.45, 0.2), DVec3::Y, 256, 2.0, 1e-9), 0.0);
        // Distance 0 sees nothing, and one ray gives 0 or 1.
        assert_eq!(ambient_occlusion(&cube, DVec3::ZERO, DVec3::Y, 256, 0.0, 1e-9), 1.0);
        assert_eq!(ambient_occlusion(&cube, DVec3::ZERO, DVec3::Y, 1, 2.0, 1e-9), 0.0);
        assert_eq!(ambient_occlusion(&floor, DVec3::ZERO, DVec3::Y, 1, 2.0, 1e-9), 1.0);
    }

    /// Under a ceiling at height h, a ray at cos(theta) = mu from the normal meets it at h / mu,
    /// so it escapes within d exactly when mu < h / d: the cosine-weighted fraction is
    /// (h / d)^2. The estimate converges to it as the rays increase.
    #[test]
    fn under_a_ceiling_the_estimate_converges_to_h_over_d_squared() {
        let (h, d) = (0.6, 1.5);
        // Half-side d is enough: every ray that must hit travels at most d sideways.
        let ceiling = TriangleBvh::new(square(h, 2.0 * d));
        let want = (h / d) * (h / d);
        let errors: Vec<f64> = [16, 256, 4096]
            .map(|rays| (ambient_occlusion(&ceiling, DVec3::ZERO, DVec3::Y, rays, d, 1e-9) - want).abs())
            .to_vec();
        println!("AO under a ceiling: want {want}, errors {errors:?} at 16, 256, 4096 rays");
        assert!(errors[0] > 4.0 * errors[2] && errors[1] > errors[2], "{errors:?}");
        assert!(errors[2] < 1e-2, "{errors:?}");
    }

    /// At the middle of the bottom of a long slot of width w and depth h, the open fraction of
    /// the cosine-weighted hemisphere is the view factor to the opening, an infinite strip of
    /// half-width w/2 at height h: (w/2) / sqrt((w/2)^2 + h^2). A thin crevice makes it small
    /// (0.0286 for builtin:ao's, w = 0.08, h = 1.4), where relative errors grow.
    #[test]
    fn the_bottom_of_a_thin_crevice_sees_only_its_opening() {
        let (w, h, length) = (0.08, 1.4, 400.0);
        // The two walls: planes x = -w/2 and x = +w/2, from the floor to h, very long in z.
        let wall = |x: f64| {
            let c = |y: f64, z: f64| DVec3::new(x, y, z);
            vec![[c(0.0, -length), c(h, -length), c(h, length)], [c(0.0, -length), c(h, length), c(0.0, length)]]
        };
        let slot = TriangleBvh::new([wall(-w / 2.0), wall(w / 2.0)].concat());
        let want = (w / 2.0) / ((w / 2.0) * (w / 2.0) + h * h).sqrt();
        let got = ambient_occlusion(&slot, DVec3::ZERO, DVec3::Y, 4096, 1e3, 1e-9);
        println!("crevice bottom: want {want:.5}, got {got:.5}");
        // One draw's error, binomial at worst: sqrt(p (1 - p) / 4096) = 2.6e-3.
        assert!((got - want).abs() < 5e-3, "want {want}, got {got}");
    }
}
