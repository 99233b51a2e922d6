//! The light's views for shadow maps: from a light and the scene's bounds to the matrices
//! that take world positions to shadow-map clip space. Computed in f64 and rounded once, so
//! that scenes with bounds of 1e5 keep their small objects' precision as far as f32 allows.
//!
//! Conventions, shared with the shadow pass and the shader:
//! - Depth is reversed like the main pass: 1 at the light (or the near plane), falling to 0
//!   far away; nearer is greater, so the depth test and the shadow comparison use GREATER.
//! - Clip x and y map to the map's u and v with v growing downward (Vulkan NDC).
//! - Point lights get six views in Vulkan's cube-map face order (+X, -X, +Y, -Y, +Z, -Z),
//!   each face's (s, t) axes as the spec's cube-map face selection table gives them, so a
//!   direction r is found in face `cube_face(r)` at u = (sc / |ma| + 1) / 2,
//!   v = (tc / |ma| + 1) / 2.
//!
//! No look-at is used anywhere: every basis is built from the direction alone with a helper
//! axis that is never parallel to it, so a light pointing straight down (parallel to +Y,
//! the usual up vector) is an ordinary case.

use glam::{DMat4, DVec3, DVec4, Mat4};

/// The scene's world-space bounds in f64; a scene without geometry gets a unit box.
pub fn scene_bounds(scene: &crate::scene::Scene) -> Bounds {
    match scene.bounds() {
        Some((lo, hi)) => Bounds { min: lo.as_dvec3(), max: hi.as_dvec3() },
        None => Bounds { min: DVec3::splat(-1.0), max: DVec3::splat(1.0) },
    }
}

/// One view of a light: world position to shadow-map clip space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightView {
    pub view_proj: Mat4,
    /// The same in f64, for rebasing onto another origin without losing precision.
    pub view_proj_f64: DMat4,
    /// True for perspective views (spot and point faces), whose depth is near / distance.
    pub perspective: bool,
    /// One texel's size in world units for a map of the resolution the view was made for;
    /// for perspective views, at distance 1 along the view's axis.
    pub texel: f32,
    /// How depth maps to distance from the light: for a perspective view the near plane
    /// (distance = near / depth); for an orthographic one the depth range's length in world
    /// units (distance from its light-facing side = (1 - depth) * span).
    pub depth_scale: f32,
}

impl LightView {
    /// The view for positions relative to `origin` (camera-relative rendering): composed in
    /// f64, so a large origin costs no precision.
    pub fn relative_to(&self, origin: DVec3) -> LightView {
        let m = self.view_proj_f64 * DMat4::from_translation(origin);
        LightView { view_proj: m.as_mat4(), view_proj_f64: m, ..*self }
    }
}

/// An axis-aligned box, f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: DVec3,
    pub max: DVec3,
}

impl Bounds {
    /// Holds nothing: its union with any box is that box.
    pub const EMPTY: Bounds = Bounds { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) };

    pub fn union(self, o: Bounds) -> Bounds {
        Bounds { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    pub fn corners(&self) -> [DVec3; 8] {
        std::array::from_fn(|i| {
            DVec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            )
        })
    }

    pub fn centre(&self) -> DVec3 {
        (self.min + self.max) * 0.5
    }

    /// Half the diagonal, never zero: a scene of zero extent gets a radius relative to its
    /// position (or 1e-3 at the origin), so every matrix below stays invertible.
    pub fn radius(&self) -> f64 {
        let r = (self.max - self.min).length() * 0.5;
        let floor = 1e-6 * self.centre().abs().max_element().max(1e3);
        if r.is_finite() {
            r.max(floor)
        } else {
            floor
        }
    }
}

/// Two unit axes perpendicular to `d` (unit) and to each other, right-handed with it:
/// right x down = d. The helper axis is whichever world axis is least aligned with d.
pub fn basis(d: DVec3) -> (DVec3, DVec3) {
    let helper = if d.x.abs() <= d.y.abs() && d.x.abs() <= d.z.abs() {
        DVec3::X
    } else if d.y.abs() <= d.z.abs() {
        DVec3::Y
    } else {
        DVec3::Z
    };
    let right = helper.cross(d).normalize();
    let down = d.cross(right);
    (right, down)
}

/// A matrix from its four rows.
fn from_rows(r0: DVec4, r1: DVec4, r2: DVec4, r3: DVec4) -> DMat4 {
    DMat4::from_cols(r0, r1, r2, r3).transpose()
}

/// A row that computes dot(axis, p - origin) from homogeneous p.
fn relative_row(axis: DVec3, origin: DVec3, scale: f64) -> DVec4 {
    (axis * scale).extend(-axis.dot(origin) * scale)
}

/// The orthographic view of a directional light travelling along `direction` that holds the
/// whole of `bounds`: a square of side 2r (r the bounds' radius) around the bounds' centre,
/// whatever the light's rotation, with the centre snapped to whole texels of a `resolution`
/// map. Depth runs from 1 at the side facing the light to 0 at the far side.
///
/// This view depends on the light and the scene only, never on the camera; `directional_for`
/// spends the texels on what the camera sees instead, and falls back to this one.
pub fn directional(direction: DVec3, bounds: &Bounds, resolution: u32) -> LightView {
    directional_around(direction, bounds.centre(), bounds.radius(), bounds, resolution)
}

/// What a perspective camera sees, as the directional fit needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraFrustum {
    pub eye: DVec3,
    /// Unit viewing direction.
    pub forward: DVec3,
    /// tan of half the vertical field of view, and width / height.
    pub tan_half_y: f64,
    pub aspect: f64,
    pub near: f64,
    /// `None` for an infinite far plane.
    pub far: Option<f64>,
}

/// The smallest sphere centred on the camera's axis around its frustum, cut where the scene's
/// bounds end (an infinite frustum sees nothing beyond them). `None` when the scene lies
/// wholly behind the near plane or the camera is degenerate.
pub fn view_sphere(camera: &CameraFrustum, bounds: &Bounds) -> Option<(DVec3, f64)> {
    let corners = (0..8).map(|i| {
        DVec3::new(
            if i & 1 == 0 { bounds.min.x } else { bounds.max.x },
            if i & 2 == 0 { bounds.min.y } else { bounds.max.y },
            if i & 4 == 0 { bounds.min.z } else { bounds.max.z },
        )
    });
    let deepest = corners.map(|c| (c - camera.eye).dot(camera.forward)).fold(f64::NEG_INFINITY, f64::max);
    let n = camera.near;
    let f = camera.far.map_or(deepest, |far| far.min(deepest));
    if !(f > n && n > 0.0 && camera.tan_half_y > 0.0 && camera.aspect > 0.0) {
        return None;
    }
    // A corner at distance d lies d * spread off the axis.
    let spread = camera.tan_half_y * (1.0 + camera.aspect * camera.aspect).sqrt();
    let (rn, rf) = (n * spread, f * spread);
    // The centre at distance t is as far from the near corners as from the far ones.
    let t = ((f * f + rf * rf - n * n - rn * rn) / (2.0 * (f - n))).clamp(n, f);
    let radius = ((t - n).powi(2) + rn * rn).sqrt().max(((f - t).powi(2) + rf * rf).sqrt());
    let centre = camera.eye + camera.forward * t;
    (centre.is_finite() && radius.is_finite()).then_some((centre, radius))
}

/// A directional light's view fitted to what the camera sees: a square around the view
/// sphere, its depth still spanning the whole scene, so every caster that can shadow what
/// is seen is in the map, in view or not. Two things keep it from shimmering as the camera
/// moves: the square's half-side is the scene's radius divided by a power of 2^(1/4) (the
/// smallest such that holds the view sphere), so it changes only in steps, and its centre is
/// snapped to whole texels, so between steps the texel grid stays put in the world. When the
/// view sphere is no smaller than the scene's, this is `directional`.
pub fn directional_for(direction: DVec3, camera: &CameraFrustum, bounds: &Bounds, resolution: u32) -> LightView {
    let scene_radius = bounds.radius();
    match view_sphere(camera, bounds) {
        Some((centre, r)) if r < scene_radius => {
            let steps = (4.0 * (scene_radius / r).log2()).floor();
            let half = scene_radius / 2f64.powf(steps / 4.0);
            directional_around(direction, centre, half.max(r), bounds, resolution)
        }
        _ => directional(direction, bounds, resolution),
    }
}

/// The square of half-side `r` around `centre` (snapped to texels), depth over `bounds`.
fn directional_around(direction: DVec3, centre: DVec3, r: f64, bounds: &Bounds, resolution: u32) -> LightView {
    let d = direction.normalize();
    let (right, down) = basis(d);
    let scene_c = bounds.centre();
    let scene_r = bounds.radius();
    // Snap the square's centre to the texel grid in light space: moving it by less than a
    // texel never moves the map's texels, only which ones are covered.
    let texel = 2.0 * r / f64::from(resolution.max(1));
    let snap = |v: f64| (v / texel).round() * texel;
    let (cx, cy) = (snap(right.dot(centre)), snap(down.dot(centre)));
    // A margin of one texel on each side keeps the snapped square around the sphere.
    let half = r + texel;
    let near = d.dot(scene_c) - scene_r;
    let depth_span = 2.0 * scene_r;
    let m = from_rows(
        (right / half).extend(-cx / half),
        (down / half).extend(-cy / half),
        // depth = (far - dot(d, p)) / span = 1 - (dot(d, p) - near) / span
        (-d / depth_span).extend(1.0 + near / depth_span),
        DVec4::W,
    );
    LightView {
        view_proj: m.as_mat4(),
        view_proj_f64: m,
        perspective: false,
        texel: (2.0 * half / f64::from(resolution.max(1))) as f32,
        depth_scale: depth_span as f32,
    }
}

/// The near plane of perspective shadow views: a small fraction of the scene's size, so
/// that nearly everything between the light and the scene is in view, and depth
/// (near / distance) keeps its precision where the casters are.
pub fn near_plane(bounds: &Bounds) -> f64 {
    bounds.radius() * 1e-3
}

/// A perspective view from `origin` looking along `axis` (unit), with the given right and down
/// axes and tan of the half field of view: clip = (right . r / t, down . r / t, near, axis . r)
/// with r = p - origin, so depth = near / distance along the axis (reversed, infinite far).
fn perspective_view(
    origin: DVec3,
    (axis, right, down): (DVec3, DVec3, DVec3),
    tan_half: f64,
    near: f64,
    resolution: u32,
) -> LightView {
    let m = from_rows(
        relative_row(right, origin, 1.0 / tan_half),
        relative_row(down, origin, 1.0 / tan_half),
        DVec4::new(0.0, 0.0, 0.0, near),
        relative_row(axis, origin, 1.0),
    );
    LightView {
        view_proj: m.as_mat4(),
        view_proj_f64: m,
        perspective: true,
        texel: (2.0 * tan_half / f64::from(resolution.max(1))) as f32,
        depth_scale: near as f32,
    }
}

/// The view of a spot light: its cone's outer angle plus a margin of a few texels, so that
/// the cone's edge is not where the map ends. Cones wider than 85 degrees (half-angle) are
/// clamped there: a perspective view cannot reach 90.
pub fn spot(position: DVec3, direction: DVec3, outer_cone: f64, bounds: &Bounds, resolution: u32) -> LightView {
    let d = direction.normalize();
    let (right, down) = basis(d);
    let margin = 1.0 + 4.0 / f64::from(resolution.max(8));
    let half = outer_cone.clamp(1e-3, 85f64.to_radians());
    perspective_view(position, (d, right, down), half.tan() * margin, near_plane(bounds), resolution)
}

/// The face axes (s, t, major) of Vulkan's cube-map face selection, in face order.
pub const CUBE_FACES: [(DVec3, DVec3, DVec3); 6] = [
    (DVec3::new(0.0, 0.0, -1.0), DVec3::new(0.0, -1.0, 0.0), DVec3::X),
    (DVec3::new(0.0, 0.0, 1.0), DVec3::new(0.0, -1.0, 0.0), DVec3::NEG_X),
    (DVec3::X, DVec3::Z, DVec3::Y),
    (DVec3::X, DVec3::NEG_Z, DVec3::NEG_Y),
    (DVec3::X, DVec3::new(0.0, -1.0, 0.0), DVec3::Z),
    (DVec3::NEG_X, DVec3::new(0.0, -1.0, 0.0), DVec3::NEG_Z),
];

/// The six views of a point light, one per cube face in Vulkan's order; each covers exactly
/// its face's 90 degrees, so the faces meet without gaps.
pub fn point(position: DVec3, bounds: &Bounds, resolution: u32) -> [LightView; 6] {
    let near = near_plane(bounds);
    CUBE_FACES.map(|(s, t, major)| perspective_view(position, (major, s, t), 1.0, near, resolution))
}

/// The cube face a direction falls in (the largest-magnitude component wins; ties go to x,
/// then y, as in the spec's selection order). NaN components count as 0.
pub fn cube_face(r: DVec3) -> usize {
    let a = DVec3::new(r.x.abs(), r.y.abs(), r.z.abs());
    let a = DVec3::new(zero_nan(a.x), zero_nan(a.y), zero_nan(a.z));
    if a.x >= a.y && a.x >= a.z {
        if r.x >= 0.0 {
            0
        } else {
            1
        }
    } else if a.y >= a.z {
        if r.y >= 0.0 {
            2
        } else {
            3
        }
    } else if r.z >= 0.0 {
        4
    } else {
        5
    }
}

fn zero_nan(v: f64) -> f64 {
    if v.is_nan() {
        0.0
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn project(view: &LightView, p: DVec3) -> DVec3 {
        let c = view.view_proj.as_dmat4() * p.extend(1.0);
        c.truncate() / c.w
    }

    fn unit_box() -> Bounds {
        Bounds { min: DVec3::splat(-1.0), max: DVec3::splat(1.0) }
    }

    fn corners(b: &Bounds) -> Vec<DVec3> {
        (0..8)
            .map(|i| {
                DVec3::new(
                    if i & 1 == 0 { b.min.x } else { b.max.x },
                    if i & 2 == 0 { b.min.y } else { b.max.y },
                    if i & 4 == 0 { b.min.z } else { b.max.z },
                )
            })
            .collect()
    }

    fn assert_inside(view: &LightView, b: &Bounds, what: &str) {
        for p in corners(b) {
            let q = project(view, p);
            assert!(q.is_finite(), "{what}: {p} -> {q}");
            assert!(q.x.abs() <= 1.0 && q.y.abs() <= 1.0, "{what}: {p} -> {q} outside the map");
            assert!((-1e-6..=1.0 + 1e-6).contains(&q.z), "{what}: {p} -> depth {}", q.z);
        }
    }

    #[test]
    fn bases_are_orthonormal_for_every_direction_including_the_axes() {
        let dirs = [DVec3::Y, DVec3::NEG_Y, DVec3::X, DVec3::Z, DVec3::new(1.0, 1e-12, 0.0), DVec3::new(1.0, 2.0, 3.0)];
        for d in dirs {
            let d = d.normalize();
            let (r, w) = basis(d);
            assert!((r.length() - 1.0).abs() < 1e-12 && (w.length() - 1.0).abs() < 1e-12, "{d}");
            assert!(r.dot(d).abs() < 1e-12 && w.dot(d).abs() < 1e-12 && r.dot(w).abs() < 1e-12, "{d}");
            assert!((r.cross(w) - d).length() < 1e-12, "{d}: not right-handed");
        }
    }

    /// Hard case: the light straight down, parallel to the usual up vector.
    #[test]
    fn a_directional_light_parallel_to_up_sees_the_whole_scene() {
        for d in [DVec3::NEG_Y, DVec3::Y, DVec3::new(0.3, -1.0, 0.2)] {
            let view = directional(d, &unit_box(), 2048);
            assert_inside(&view, &unit_box(), &format!("direction {d}"));
        }
        // Nearer the light is greater depth.
        let view = directional(DVec3::NEG_Y, &unit_box(), 2048);
        assert!(project(&view, DVec3::Y).z > project(&view, DVec3::NEG_Y).z);
    }

    #[test]
    fn the_directional_map_moves_by_whole_texels_only() {
        let res = 1024;
        let a = unit_box();
        let shift = DVec3::new(0.3e-3, 0.0, 0.2e-3); // well under a texel (2.0 * sqrt(3) / 1024)
        let b = Bounds { min: a.min + shift, max: a.max + shift };
        let (va, vb) =
            (directional(DVec3::new(0.2, -1.0, 0.1), &a, res), directional(DVec3::new(0.2, -1.0, 0.1), &b, res));
        // A world point lands on the same texel position in both maps (to rounding).
        let p = DVec3::new(0.25, 0.0, -0.5);
        let (qa, qb) = (project(&va, p), project(&vb, p));
        let texels = (qa.truncate() - qb.truncate()) * f64::from(res) * 0.5;
        assert!(texels.length() < 1e-3, "moved by {texels} texels");
    }

    /// Hard cases: bounds of 1e5 and a scene of zero extent.
    #[test]
    fn huge_and_zero_extent_scenes_give_finite_views() {
        let huge = Bounds { min: DVec3::splat(-1e5), max: DVec3::new(1e5, 10.0, 1e5) };
        assert_inside(&directional(DVec3::new(0.1, -1.0, 0.0), &huge, 4096), &huge, "1e5 bounds");
        for p in [DVec3::ZERO, DVec3::splat(1e5)] {
            let point_scene = Bounds { min: p, max: p };
            let view = directional(DVec3::NEG_Y, &point_scene, 1024);
            let q = project(&view, p);
            // The matrix is f32: at 1e5 the point itself is only known to an f32 ulp (0.008),
            // so the bound is 4 ulps of the position, in map units (half-size = the radius).
            let bound = 1e-6 + 4.0 * f64::from(f32::EPSILON) * p.abs().max_element() / point_scene.radius();
            assert!(q.is_finite() && q.x.abs() < bound && q.y.abs() < bound, "zero extent at {p}: {q}, bound {bound}");
            for (i, face) in point(p + DVec3::ONE, &point_scene, 256).iter().enumerate() {
                assert!(face.view_proj.is_finite(), "face {i} at {p}");
            }
        }
    }

    #[test]
    fn spot_views_cover_the_cone_and_depth_is_near_over_distance() {
        let b = unit_box();
        let pos = DVec3::new(0.0, 5.0, 0.0);
        let view = spot(pos, DVec3::NEG_Y, 30f64.to_radians(), &b, 1024);
        // A point on the cone's edge is inside the map, just.
        let edge = pos + DVec3::new(30f64.to_radians().tan() * 4.0, -4.0, 0.0);
        let q = project(&view, edge);
        let reach = q.x.abs().max(q.y.abs());
        assert!(reach < 1.0 && reach > 0.99, "{q}");
        // Relative to f32 rounding of the matrix.
        assert!((q.z / (near_plane(&b) / 4.0) - 1.0).abs() < 1e-6, "{q}");
        // A cone of 90 degrees is clamped, not infinite.
        assert!(spot(pos, DVec3::NEG_Y, 90f64.to_radians(), &b, 1024).view_proj.is_finite());
    }

    #[test]
    fn cube_faces_follow_vulkan_and_meet_without_gaps() {
        let pos = DVec3::new(0.5, 0.25, -0.5);
        let faces = point(pos, &unit_box(), 256);
        // Each face's own axis projects to its centre; Vulkan's table for a few directions.
        for (i, (_, _, major)) in CUBE_FACES.iter().enumerate() {
            let q = project(&faces[i], pos + *major);
            assert!(q.x.abs() < 1e-12 && q.y.abs() < 1e-12, "face {i}: {q}");
            assert_eq!(cube_face(*major), i);
        }
        // +X face: sc = -rz, tc = -ry.
        let q = project(&faces[0], pos + DVec3::new(1.0, 0.5, 0.25));
        assert!((q.x + 0.25).abs() < 1e-12 && (q.y + 0.5).abs() < 1e-12, "{q}");
        // A direction exactly on the edge between +X and +Z lands on the edge of both.
        let r = DVec3::new(1.0, 0.2, 1.0);
        let (a, b) = (project(&faces[0], pos + r), project(&faces[4], pos + r));
        assert!((a.x.abs() - 1.0).abs() < 1e-12 && (b.x.abs() - 1.0).abs() < 1e-12, "{a} {b}");
        assert!((a.y - b.y).abs() < 1e-12, "the faces disagree along the shared edge: {a} {b}");
        assert_eq!(cube_face(DVec3::new(f64::NAN, 0.0, -1.0)), 5);
    }

    fn frustum(eye: DVec3, target: DVec3) -> CameraFrustum {
        CameraFrustum {
            eye,
            forward: (target - eye).normalize(),
            tan_half_y: 25f64.to_radians().tan(),
            aspect: 16.0 / 9.0,
            near: 0.1,
            far: None,
        }
    }

    /// The view sphere holds the frustum's corners, cut at the scene's far side.
    #[test]
    fn the_view_sphere_holds_the_visible_frustum() {
        let bounds = Bounds { min: DVec3::new(-100.0, -1.0, -100.0), max: DVec3::new(100.0, 1.0, 100.0) };
        let cam = frustum(DVec3::new(0.0, 2.0, 5.0), DVec3::ZERO);
        let (c, r) = view_sphere(&cam, &bounds).unwrap();
        let deepest = [-100.0, 100.0]
            .iter()
            .flat_map(|&x| [-1.0, 1.0].map(move |y| (x, y)))
            .flat_map(|(x, y)| [-100.0, 100.0].map(move |z| DVec3::new(x, y, z)))
            .map(|c| (c - cam.eye).dot(cam.forward))
            .fold(f64::NEG_INFINITY, f64::max);
        for &d in &[cam.near, deepest] {
            let h = d * cam.tan_half_y;
            let w = h * cam.aspect;
            let corner_off_axis = (h * h + w * w).sqrt();
            let corner = cam.eye + cam.forward * d;
            let dist = ((corner - c).length_squared() + corner_off_axis * corner_off_axis).sqrt();
            assert!(dist <= r * (1.0 + 1e-9), "corner at {d}: {dist} > {r}");
        }
        // A camera looking away from the scene sees none of it.
        let away = frustum(DVec3::new(0.0, 0.0, 200.0), DVec3::new(0.0, 0.0, 300.0));
        assert!(view_sphere(&away, &bounds).is_none());
    }

    /// Fitted to a camera close to the ground of a big scene, the map's texels are far
    /// smaller than the whole-scene map's, and a small camera move shifts the map by whole
    /// texels only: a fixed world point keeps its position within its texel.
    #[test]
    fn the_camera_fit_is_tighter_and_moves_by_whole_texels() {
        let bounds = Bounds { min: DVec3::new(-500.0, -1.0, -500.0), max: DVec3::new(500.0, 1.0, 500.0) };
        let d = DVec3::new(0.3, -1.0, 0.2);
        let cam = frustum(DVec3::new(0.0, 2.0, 5.0), DVec3::new(0.0, 0.0, 0.0));
        let fitted = directional_for(d, &cam, &bounds, 2048);
        let whole = directional(d, &bounds, 2048);
        assert!(fitted.texel < whole.texel, "{} vs {}", fitted.texel, whole.texel);
        let moved = CameraFrustum { eye: cam.eye + DVec3::new(0.013, 0.0, -0.007), ..cam };
        let shifted = directional_for(d, &moved, &bounds, 2048);
        assert_eq!(fitted.texel, shifted.texel, "a small move keeps the texel size");
        let p = DVec3::new(1.234, 0.0, -0.567);
        let texel_pos = |v: &LightView| (project(v, p).truncate() * 0.5 + glam::DVec2::splat(0.5)) * 2048.0;
        let (a, b) = (texel_pos(&fitted), texel_pos(&shifted));
        let fract = |x: f64| x - x.floor();
        let phase = (fract(a.x) - fract(b.x)).abs().min(1.0 - (fract(a.x) - fract(b.x)).abs());
        // f32 matrices: about 1e-3 of a texel.
        assert!(phase < 0.01, "{a} vs {b}");
        // Looking at the whole scene from afar gives the whole-scene view.
        let far_cam = frustum(DVec3::new(0.0, 2000.0, 2000.0), DVec3::ZERO);
        assert_eq!(directional_for(d, &far_cam, &bounds, 2048), whole);
    }
}
