//! View and projection matrices. Vulkan clip space has Y down and depth in [0, 1]; blinn uses
//! reverse-Z (near -> 1, far -> 0) for precision, with an infinite far plane unless the camera
//! has one. The Y flip happens here, once.

use crate::scene::Camera;
use glam::{Mat4, Vec3, Vec4};

/// World-to-view: right-handed, looking down -Z.
pub fn view_matrix(camera: &Camera) -> Mat4 {
    Mat4::look_at_rh(camera.eye, camera.target, safe_up(camera))
}

/// An `up` that is not parallel to the view direction (else the basis would be NaN).
fn safe_up(camera: &Camera) -> Vec3 {
    let forward = (camera.target - camera.eye).normalize_or_zero();
    let up = camera.up.normalize_or_zero();
    if up == Vec3::ZERO || forward.cross(up).length_squared() < 1e-12 {
        if forward.cross(Vec3::Y).length_squared() > 1e-12 {
            Vec3::Y
        } else {
            Vec3::Z
        }
    } else {
        up
    }
}

/// Reverse-Z projection into Vulkan clip space (Y down): perspective, or orthographic when the
/// camera has half-extents (the height is ymag; the width follows the render's aspect).
pub fn projection_matrix(camera: &Camera, aspect: f32) -> Mat4 {
    if let Some(mag) = camera.orthographic {
        let n = camera.znear;
        let far = camera.zfar.filter(|f| *f > n).unwrap_or(n + 1000.0);
        let half_height = mag.y.abs().max(1e-6);
        // depth = (z_view + far) / (far - near): 1 at the near plane, 0 at the far plane.
        return Mat4::from_cols(
            Vec4::new(1.0 / (half_height * aspect), 0.0, 0.0, 0.0),
            Vec4::new(0.0, -1.0 / half_height, 0.0, 0.0),
            Vec4::new(0.0, 0.0, 1.0 / (far - n), 0.0),
            Vec4::new(0.0, 0.0, far / (far - n), 1.0),
        );
    }
    let f = 1.0 / (camera.yfov_degrees.to_radians() * 0.5).tan();
    let n = camera.znear;
    // depth = z_clip / w_clip with w_clip = -z_view: 1 at the near plane, 0 at the far plane.
    let (a, b) = match camera.zfar {
        Some(far) if far > n => (n / (far - n), n * far / (far - n)),
        _ => (0.0, n),
    };
    Mat4::from_cols(
        Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        Vec4::new(0.0, -f, 0.0, 0.0),
        Vec4::new(0.0, 0.0, a, -1.0),
        Vec4::new(0.0, 0.0, b, 0.0),
    )
}

pub fn view_projection(camera: &Camera, aspect: f32) -> Mat4 {
    projection_matrix(camera, aspect) * view_matrix(camera)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(zfar: Option<f32>) -> Camera {
        Camera {
            eye: Vec3::ZERO,
            target: -Vec3::Z,
            up: Vec3::Y,
            yfov_degrees: 90.0,
            znear: 0.5,
            zfar,
            orthographic: None,
            aspect_ratio: None,
        }
    }

    fn depth(m: Mat4, z: f32) -> f32 {
        let c = m * Vec4::new(0.0, 0.0, z, 1.0);
        c.z / c.w
    }

    #[test]
    fn reverse_z_maps_near_to_one_and_far_to_zero() {
        let inf = projection_matrix(&camera(None), 1.0);
        assert!((depth(inf, -0.5) - 1.0).abs() < 1e-6);
        assert!(depth(inf, -1e9) < 1e-8);
        let finite = projection_matrix(&camera(Some(100.0)), 1.0);
        assert!((depth(finite, -0.5) - 1.0).abs() < 1e-6);
        assert!(depth(finite, -100.0).abs() < 1e-6);
    }

    #[test]
    fn world_up_is_screen_up_after_the_flip() {
        let m = view_projection(&camera(None), 1.0);
        let c = m * Vec4::new(0.0, 1.0, -2.0, 1.0);
        assert!(c.y / c.w < 0.0, "Vulkan NDC y is down, so world up must map to negative y");
    }

    #[test]
    fn degenerate_up_gives_a_finite_view() {
        let mut cam = camera(None);
        cam.up = -Vec3::Z; // parallel to the view direction
        assert!(view_matrix(&cam).is_finite());
    }

    #[test]
    fn orthographic_maps_near_to_one_and_far_to_zero() {
        let mut c = camera(Some(10.0));
        c.orthographic = Some(glam::Vec2::new(2.0, 1.0));
        let p = projection_matrix(&c, 2.0);
        let near = p * Vec4::new(2.0, 1.0, -0.5, 1.0);
        let far = p * Vec4::new(0.0, 0.0, -10.0, 1.0);
        assert!((near.z - 1.0).abs() < 1e-6 && far.z.abs() < 1e-6);
        // x = 2 at aspect 2 and ymag 1 is the right edge; y = 1 the top (clip y = -1).
        assert!((near.x - 1.0).abs() < 1e-6 && (near.y + 1.0).abs() < 1e-6);
    }
}
