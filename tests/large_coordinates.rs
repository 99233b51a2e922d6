//! Large coordinates: a unit sphere 1e5, 1e6 and 1e7 from the origin, with its light and
//! camera moved with it, shades as the same sphere at the origin does, against Blinn-Phong in
//! f64 at the exact ray-sphere hit. The GPU sees positions relative to the camera
//! (gpu_scene::render_origin), subtracted in f64 on the CPU; in f32 world
//! coordinates a position 1e7 out is quantised to a whole unit. Every offset and position
//! here is a whole number, so the scene itself is exact in f32 and only the renderer's
//! precision is tested. The sphere casts a shadow map (its point light's six faces) onto
//! itself, so acne on its lit side would show up as error too. With f32 world positions on
//! the GPU the sphere at 1e5 had a max relative error of 0.99, and the narrow view at 1e6
//! one of 2.3; camera-relative, both are 4.6e-4 and 7.2e-4, as at the origin.

mod common;

use blinn::reference::blinn_phong::{RefLight, RefMaterial};
use blinn::scene::{builtin, Camera, LightKind, Scene};
use blinn::settings::{Settings, TargetFormat};
use common::compare_sphere;
use glam::{Mat4, Vec3};

const SIZE: u32 = 160;
const MIN_COS_VIEW: f64 = 0.2;
const FLOOR: f64 = 1e-2;
/// The bound reference_sphere holds builtin:sphere to at the origin (RGBA32F).
const BOUND: f64 = 1e-3;

/// builtin:sphere with everything moved by `offset`, seen from `distance` along +Z with a
/// field of view that frames the sphere.
fn moved_sphere(offset: Vec3, distance: f32) -> Scene {
    let mut scene = builtin::sphere_scene();
    scene.instances[0].transform = Mat4::from_translation(offset);
    for light in &mut scene.lights {
        if let LightKind::Point { position } = &mut light.kind {
            *position += offset;
        }
    }
    let fov = 2.0 * (1.25 / distance).atan().to_degrees();
    scene.camera = Some(Camera {
        eye: offset + Vec3::new(0.0, 0.0, distance),
        target: offset,
        yfov_degrees: fov,
        znear: 0.1,
        ..scene.camera.unwrap()
    });
    scene
}

fn max_error(scene: &Scene) -> (f64, usize) {
    let settings = Settings { width: SIZE, height: SIZE, target_format: TargetFormat::Rgba32F, ..Settings::default() };
    let frame = common::render(scene, &settings);
    let material = RefMaterial::from(&scene.materials[0]);
    let lights: Vec<RefLight> = scene.lights.iter().map(RefLight::from).collect();
    let centre = scene.instances[0].transform.w_axis.truncate().as_dvec3();
    let camera = scene.camera.unwrap();
    let result = compare_sphere(
        &frame.rgba,
        SIZE,
        SIZE,
        &camera,
        centre,
        1.0,
        &material,
        scene.ambient.as_dvec3(),
        &lights,
        MIN_COS_VIEW,
        FLOOR,
    );
    (result.max_relative, result.pixels)
}

#[test]
fn a_sphere_far_from_the_origin_shades_as_at_the_origin() {
    for d in [0.0f32, 1e5, 1e6, 1e7] {
        // A diagonal, so that every axis is large.
        let (error, pixels) = max_error(&moved_sphere(Vec3::new(d, d, -d), 4.0));
        println!("sphere at {d:e}: max relative error {error:.2e} over {pixels} pixels");
        assert!(pixels > 3000, "at {d:e}: only {pixels} pixels compared");
        assert!(error < BOUND, "at {d:e}: max relative error {error:.3e}, more than {BOUND:e}");
    }
}

/// A camera 1000 units from the sphere that reaches it with a 0.14-degree field of view, at
/// the origin and 1e6 out: the same bound.
#[test]
fn a_distant_camera_with_a_narrow_field_of_view_shades_within_the_bound() {
    for d in [0.0f32, 1e6] {
        let (error, pixels) = max_error(&moved_sphere(Vec3::new(d, 0.0, d), 1000.0));
        println!("narrow view at {d:e}: max relative error {error:.2e} over {pixels} pixels");
        assert!(pixels > 3000, "at {d:e}: only {pixels} pixels compared");
        assert!(error < BOUND, "at {d:e}: max relative error {error:.3e}, more than {BOUND:e}");
    }
}
