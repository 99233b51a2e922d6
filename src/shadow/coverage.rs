//! How many texels a point light's cube faces need, from what the camera sees of them.
//!
//! A face's map is spread over the part of the scene inside its 90-degree pyramid; what
//! matters is how many screen pixels that part covers. If it covers A pixels and fills a
//! fraction f of the face's square, a face of side sqrt(A / f) gives it one texel per pixel
//! on average (along each axis). Each face gets the power of two that gives at least
//! MIN_TEXELS_PER_PIXEL of that, up to --shadow-res: at 1280x720 the default scene's lit
//! faces need 900-1900 texels for one per pixel and get 512-2048, and a face that sees
//! nothing on screen (the one looking up) gets MIN_POINT_FACE.
//!
//! Both areas come from points sampled through the scene's bounds: the ones inside the face's
//! pyramid and inside the camera's view, projected onto the screen and onto the face, and the
//! areas of their convex hulls. Pure arithmetic: the frame plan sizes the atlas from it.

use super::views::{cube_face, Bounds, CUBE_FACES};
use glam::{DMat4, DVec2, DVec3};

/// The smallest side a point light's faces get (a face that sees nothing on screen, or any
/// face of a small render): six faces of 256^2 cost little to draw and keep (1.5 MiB), and
/// below that small renders' shadow edges and bias errors grow (builtin:shadows at 192x108:
/// the lamp's misclassified pixels 1% with 64-128 texel faces; tests/shadows.rs).
pub const MIN_POINT_FACE: u32 = 256;
/// The least texels per screen pixel, along each axis, a face's side is rounded up to (so a
/// face gets 1.41-2.83). With 0.8 (0.8-1.6), builtin:default's cool rim light misclassified
/// 1.1% of its pixels at 640x360 against 0.33% with faces of 2048; with 1.41, 0.66%
/// (tests/shadows.rs, coverage_sized_point_faces_stay_close_to_full_ones).
pub const MIN_TEXELS_PER_PIXEL: f64 = 1.41;
/// Samples along each axis of the scene's bounds (a flat axis gets one).
const SAMPLES_PER_AXIS: usize = 24;

/// What the camera is: world to Vulkan clip space (Y down, depth in [0, 1]) and the render's
/// size in pixels.
#[derive(Clone, Copy, Debug)]
pub struct Screen {
    pub view_proj: DMat4,
    pub width: u32,
    pub height: u32,
}

/// The side, in texels, of each cube face of a point light at `position` in a scene of
/// `bounds` seen through `screen`: powers of two between MIN_POINT_FACE and the largest one
/// within `max_side`.
pub fn point_face_sides(position: DVec3, bounds: &Bounds, screen: &Screen, max_side: u32) -> [u32; 6] {
    std::array::from_fn(|face| side_for(face_need(position, face, bounds, screen), max_side))
}

/// The side a need of `texels` rounds to.
fn side_for(texels: f64, max_side: u32) -> u32 {
    let largest = 1u32 << max_side.max(1).ilog2();
    let texels = texels * MIN_TEXELS_PER_PIXEL;
    if !texels.is_finite() || texels >= f64::from(largest) {
        return largest;
    }
    (texels.ceil().max(1.0) as u32).next_power_of_two().clamp(MIN_POINT_FACE.min(largest), largest)
}

/// The side face `face` needs for one texel per screen pixel over what it covers.
fn face_need(position: DVec3, face: usize, bounds: &Bounds, screen: &Screen) -> f64 {
    let (s_axis, t_axis, major) = CUBE_FACES[face];
    let size = DVec2::new(f64::from(screen.width), f64::from(screen.height));
    let mut on_screen = Vec::new();
    let mut on_face = Vec::new();
    for p in samples(bounds) {
        let r = p - position;
        if cube_face(r) != face || r.dot(major) <= 0.0 {
            continue;
        }
        let clip = screen.view_proj * p.extend(1.0);
        if clip.w <= 0.0 || clip.z < 0.0 || clip.z > clip.w {
            continue;
        }
        let ndc = DVec2::new(clip.x, clip.y) / clip.w;
        if ndc.x.abs() > 1.0 || ndc.y.abs() > 1.0 {
            continue;
        }
        on_screen.push((ndc * 0.5 + 0.5) * size);
        let m = r.dot(major);
        on_face.push(DVec2::new(r.dot(s_axis), r.dot(t_axis)) / m);
    }
    let screen_area = hull_area(&mut on_screen);
    // The face's square is [-1, 1]^2: area 4.
    let face_fraction = hull_area(&mut on_face) / 4.0;
    if screen_area <= 0.0 || face_fraction <= 0.0 {
        return 0.0;
    }
    (screen_area / face_fraction).sqrt()
}

/// Points on a grid through the bounds, corners included.
fn samples(bounds: &Bounds) -> Vec<DVec3> {
    if bounds.is_empty() {
        return Vec::new();
    }
    let extent = bounds.max - bounds.min;
    let steps = |e: f64| if e > 0.0 { SAMPLES_PER_AXIS } else { 1 };
    let (nx, ny, nz) = (steps(extent.x), steps(extent.y), steps(extent.z));
    let at = |i: usize, n: usize| if n == 1 { 0.5 } else { i as f64 / (n - 1) as f64 };
    let mut points = Vec::with_capacity(nx * ny * nz);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                points.push(bounds.min + extent * DVec3::new(at(i, nx), at(j, ny), at(k, nz)));
            }
        }
    }
    points
}

/// The area of the convex hull of `points` (Andrew's monotone chain); 0 for fewer than three.
fn hull_area(points: &mut [DVec2]) -> f64 {
    if points.len() < 3 {
        return 0.0;
    }
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<DVec2> = Vec::with_capacity(points.len() + 1);
    for pass in 0..2 {
        let start = hull.len();
        let ordered: Box<dyn Iterator<Item = &DVec2>> =
            if pass == 0 { Box::new(points.iter()) } else { Box::new(points.iter().rev()) };
        for &p in ordered {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
                hull.pop();
            }
            hull.push(p);
        }
        // The chain's last point starts the other chain.
        hull.pop();
    }
    let n = hull.len();
    (0..n).map(|i| hull[i].perp_dot(hull[(i + 1) % n])).sum::<f64>().abs() * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec4;

    /// A camera at `eye` looking at the origin, 90 degrees vertically, reverse-Z like the
    /// renderer's (only x, y and the sign of w matter here).
    fn screen(eye: DVec3, width: u32, height: u32) -> Screen {
        let view = DMat4::look_at_rh(eye, DVec3::ZERO, DVec3::Y);
        let aspect = f64::from(width) / f64::from(height);
        let proj = DMat4::from_cols(
            DVec4::new(1.0 / aspect, 0.0, 0.0, 0.0),
            DVec4::new(0.0, -1.0, 0.0, 0.0),
            DVec4::new(0.0, 0.0, 0.0, -1.0),
            DVec4::new(0.0, 0.0, 0.1, 0.0),
        );
        Screen { view_proj: proj * view, width, height }
    }

    #[test]
    fn hull_areas_of_squares_and_degenerate_sets() {
        let mut square: Vec<DVec2> = [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0), (1.0, 1.0), (1.0, 0.0)]
            .map(|(x, y)| DVec2::new(x, y))
            .to_vec();
        assert!((hull_area(&mut square) - 4.0).abs() < 1e-12);
        let mut line: Vec<DVec2> = (0..5).map(|i| DVec2::splat(f64::from(i))).collect();
        assert_eq!(hull_area(&mut line), 0.0);
        assert_eq!(hull_area(&mut [DVec2::ZERO, DVec2::X]), 0.0);
    }

    #[test]
    fn sides_round_up_to_powers_of_two_within_the_limits() {
        assert_eq!(side_for(0.0, 2048), MIN_POINT_FACE);
        assert_eq!(side_for(100.0, 2048), MIN_POINT_FACE);
        assert_eq!(side_for(300.0, 2048), 512);
        assert_eq!(side_for(720.0, 2048), 1024, "1.42 texels per pixel");
        assert_eq!(side_for(730.0, 2048), 2048, "1024 would give 1.40");
        assert_eq!(side_for(5000.0, 2048), 2048);
        assert_eq!(side_for(300.0, 1000), 512);
        assert_eq!(side_for(f64::NAN, 512), 512);
        assert_eq!(side_for(10.0, 32), 32);
    }

    /// A light over a ground seen from above: the face looking down covers the ground in
    /// view, so it needs about the screen's size; a render four times as wide and high needs
    /// four times the side; the same scene off screen needs the least.
    #[test]
    fn the_side_follows_the_screen_coverage() {
        let ground = Bounds { min: DVec3::new(-1.0, 0.0, -1.0), max: DVec3::new(1.0, 0.0, 1.0) };
        let light = DVec3::new(0.0, 1.0, 0.0);
        let down = 3; // -Y
        let small = point_face_sides(light, &ground, &screen(DVec3::new(0.0, 3.0, 0.01), 512, 512), 8192);
        let large = point_face_sides(light, &ground, &screen(DVec3::new(0.0, 3.0, 0.01), 2048, 2048), 8192);
        assert_eq!(large[down], 4 * small[down], "{small:?} {large:?}");
        assert!((256..=1024).contains(&small[down]), "{small:?}");
        assert_eq!(large[2], MIN_POINT_FACE, "nothing above the light: {large:?}");
        let away = point_face_sides(light, &ground, &screen(DVec3::new(0.0, -3.0, 50.0), 2048, 2048), 8192);
        assert!(away.iter().all(|&s| s <= small[down]), "{away:?}");
        let behind =
            Screen { view_proj: DMat4::from_diagonal(DVec4::new(1.0, 1.0, 1.0, -1.0)), width: 512, height: 512 };
        assert_eq!(point_face_sides(light, &ground, &behind, 8192), [MIN_POINT_FACE; 6]);
    }
}
