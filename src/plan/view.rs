//! The frame's view, decided once: the camera it is seen from (the settings' override, else
//! the scene's, else one that frames the scene), the image size and its aspect ratio, each
//! checked. Everything that depends on where the camera is (shadow fits, point faces, mip
//! needs, the skybox, the frame constants) reads it from here.

use crate::error::{Error, Result};
use crate::scene::{Camera, Scene};
use crate::settings::{Settings, MAX_DIMENSION};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameView {
    pub camera: Camera,
    pub width: u32,
    pub height: u32,
    /// Width over height: the projection's aspect ratio.
    pub aspect: f32,
    /// Neither the flags nor the scene give a camera: it frames the scene's bounds
    /// (Scene::camera_or_default).
    pub framed: bool,
}

impl FrameView {
    /// The aspect ratio in f64, for the shadow maps' fit to the view.
    pub fn aspect_f64(&self) -> f64 {
        f64::from(self.width) / f64::from(self.height)
    }
}

/// The view of `scene` under `settings`, or a usage error naming the flag at fault.
pub fn resolve(scene: &Scene, settings: &Settings) -> Result<FrameView> {
    for (name, v) in [("--width", settings.width), ("--height", settings.height)] {
        if v == 0 || v > MAX_DIMENSION {
            return Err(Error::Usage(format!("{name} must be between 1 and {MAX_DIMENSION}, got {v}")));
        }
    }
    let camera = settings.camera.unwrap_or_else(|| scene.camera_or_default());
    check_camera(&camera)?;
    let (width, height) = (settings.width, settings.height);
    let framed = settings.camera.is_none() && scene.camera.is_none();
    Ok(FrameView { camera, width, height, aspect: width as f32 / height as f32, framed })
}

/// A camera the projection can use.
fn check_camera(c: &Camera) -> Result<()> {
    if !(c.eye.is_finite() && c.target.is_finite() && c.up.is_finite()) {
        return Err(Error::Usage("camera eye, target and up must be finite".into()));
    }
    if (c.target - c.eye).length_squared() < 1e-12 {
        return Err(Error::Usage("camera eye and target must differ".into()));
    }
    if !(c.yfov_degrees > 0.0 && c.yfov_degrees < 180.0) {
        return Err(Error::Usage(format!("--fov must be between 0 and 180 degrees, got {}", c.yfov_degrees)));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_view_is_the_override_else_the_scenes_camera_and_bad_ones_are_refused() {
        let scene = crate::scene::builtin::load("default").unwrap();
        let view = resolve(&scene, &Settings { width: 640, height: 320, ..Settings::default() }).unwrap();
        assert_eq!((view.camera, view.aspect), (scene.camera_or_default(), 2.0));
        let eye = glam::Vec3::new(1.0, 2.0, 3.0);
        let camera = Camera::look_at(eye, glam::Vec3::ZERO, 40.0, 0.1);
        assert_eq!(resolve(&scene, &Settings { camera: Some(camera), ..Settings::default() }).unwrap().camera.eye, eye);
        let flat = Camera { target: eye, ..camera };
        assert!(resolve(&scene, &Settings { camera: Some(flat), ..Settings::default() }).is_err());
        assert!(resolve(&scene, &Settings { width: 0, ..Settings::default() }).is_err());
    }
}
