//! The viewer's camera: an orbit around a target, driven by the mouse and keys. Yaw and
//! pitch are kept as angles (pitch short of the poles, so the view never flips), the
//! distance multiplies by a constant per zoom step, and panning moves the target in the
//! view plane by an amount that keeps the point under the cursor under it. No Vulkan.

use crate::scene::Camera;
use glam::Vec3;

/// Short of straight up or down, where yaw would be undefined.
const MAX_PITCH: f32 = 1.55;
/// Each zoom step scales the distance by this.
const ZOOM_STEP: f32 = 0.9;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    pub target: Vec3,
    pub distance: f32,
    /// Radians about +Y, 0 looking toward -Z.
    pub yaw: f32,
    /// Radians above the horizon.
    pub pitch: f32,
    /// The scene camera's lens and planes, kept as they are.
    pub base: Camera,
}

impl Orbit {
    pub fn from_camera(camera: &Camera) -> Orbit {
        let offset = camera.eye - camera.target;
        let distance = offset.length().max(1e-4);
        let dir = offset / distance;
        Orbit {
            target: camera.target,
            distance,
            yaw: dir.x.atan2(dir.z),
            pitch: dir.y.clamp(-1.0, 1.0).asin().clamp(-MAX_PITCH, MAX_PITCH),
            base: *camera,
        }
    }

    /// Unit vector from the target to the eye.
    fn offset_dir(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vec3::new(sy * cp, sp, cy * cp)
    }

    pub fn camera(&self) -> Camera {
        Camera { eye: self.target + self.offset_dir() * self.distance, target: self.target, up: Vec3::Y, ..self.base }
    }

    /// Turns by (dx, dy) radians: right and up.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx;
        self.pitch = (self.pitch + dy).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Zooms in by `steps` (negative: out).
    pub fn zoom(&mut self, steps: f32) {
        self.distance = (self.distance * ZOOM_STEP.powf(steps)).clamp(1e-4, 1e7);
    }

    /// Moves the target by (dx, dy) in units of the view's height at the target: dragging
    /// across the whole window height moves the scene by exactly that height.
    pub fn pan(&mut self, dx: f32, dy: f32) {
        let forward = -self.offset_dir();
        let right = forward.cross(Vec3::Y).normalize_or_zero();
        let up = right.cross(forward);
        let height = 2.0 * self.distance * (0.5 * self.base.yfov_degrees.to_radians()).tan();
        self.target += (right * -dx + up * dy) * height;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-4
    }

    #[test]
    fn the_scene_camera_round_trips() {
        let camera = Camera::look_at(Vec3::new(3.0, 2.0, 5.0), Vec3::new(0.0, 0.5, 0.0), 40.0, 0.1);
        let back = Orbit::from_camera(&camera).camera();
        assert!(close(back.eye, camera.eye) && close(back.target, camera.target), "{back:?}");
        assert_eq!(back.yfov_degrees, 40.0);
    }

    #[test]
    fn orbiting_keeps_the_distance_and_never_passes_the_pole() {
        let mut orbit = Orbit::from_camera(&Camera::look_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, 45.0, 0.1));
        orbit.orbit(1.0, 10.0);
        let eye = orbit.camera().eye;
        assert!((eye.length() - 4.0).abs() < 1e-4);
        assert!(orbit.pitch <= MAX_PITCH && eye.y > 3.9, "{eye}");
    }

    #[test]
    fn zoom_and_pan_move_as_documented() {
        let mut orbit = Orbit::from_camera(&Camera::look_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, 90.0, 0.1));
        orbit.zoom(1.0);
        assert!((orbit.distance - 3.6).abs() < 1e-5);
        orbit.zoom(-1.0);
        // Height at the target with a 90 degree view from 4 units: 8 units.
        orbit.pan(0.5, 0.0);
        assert!(close(orbit.target, Vec3::new(-4.0, 0.0, 0.0)), "{}", orbit.target);
    }
}
