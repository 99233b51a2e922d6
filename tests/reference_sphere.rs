//! builtin:sphere rendered on the GPU against Blinn-Phong evaluated in f64 at the exact
//! ray-sphere hit of every pixel centre.
//!
//! Tolerances (relative per channel, floor 1e-2 for dark channels), Phong shading:
//! - RGBA32F target, through `blinn render -o x.exr`: 1e-3 (the aim).
//! - RGBA16F target: 2e-3, since half floats round to 2^-11 = 4.9e-4 relative.
//!   The values reached are printed; run with `--nocapture` to see them.

mod common;

use blinn::reference::blinn_phong::{RefLight, RefMaterial};
use blinn::scene::builtin;
use blinn::settings::{Settings, TargetFormat};
use common::{compare_sphere, SphereComparison};
use glam::DVec3;

const SIZE: u32 = 192;
/// Skip pixels whose surface is within ~78 degrees of grazing; see compare_sphere.
const MIN_COS_VIEW: f64 = 0.2;
const FLOOR: f64 = 1e-2;

fn compare_with_reference(rgba: &[f32]) -> SphereComparison {
    let scene = builtin::load("sphere").unwrap();
    let camera = scene.camera.unwrap();
    let material = RefMaterial::from(&scene.materials[0]);
    let lights: Vec<RefLight> = scene.lights.iter().map(RefLight::from).collect();
    compare_sphere(
        rgba,
        SIZE,
        SIZE,
        &camera,
        DVec3::ZERO,
        1.0,
        &material,
        scene.ambient.as_dvec3(),
        &lights,
        MIN_COS_VIEW,
        FLOOR,
    )
}

#[test]
fn rgba32f_exr_matches_the_f64_reference_within_1e_3() {
    let dir = common::scratch_dir("reference-sphere");
    let exr = dir.join("sphere.exr");
    let size = SIZE.to_string();
    let out = common::blinn(&[
        "render",
        "builtin:sphere",
        "--hdr-format",
        "rgba32f",
        "--width",
        &size,
        "--height",
        &size,
        "-o",
        exr.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "blinn render failed: {}", String::from_utf8_lossy(&out.stderr));
    let image = image::open(&exr).expect("reading the EXR back").into_rgba32f();
    assert_eq!(image.dimensions(), (SIZE, SIZE));
    common::assert_all_finite(image.as_raw(), "sphere.exr");
    let result = compare_with_reference(image.as_raw());
    println!("rgba32f vs f64 reference: {result:?}");
    assert!(result.pixels > 5000, "too few pixels compared: {result:?}");
    assert!(result.max_relative < 1e-3, "{result:?}");
}

#[test]
fn rgba16f_target_matches_the_f64_reference_within_2e_3() {
    let scene = builtin::load("sphere").unwrap();
    let settings = Settings { width: SIZE, height: SIZE, target_format: TargetFormat::Rgba16F, ..Settings::default() };
    let frame = common::render(&scene, &settings);
    let result = compare_with_reference(&frame.rgba);
    println!("rgba16f vs f64 reference: {result:?}");
    assert!(result.max_relative < 2e-3, "{result:?}");
}
