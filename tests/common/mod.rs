//! Shared by the integration tests: a validated Vulkan context that fails loudly when there is
//! no device, the check that validation stayed silent, and comparison with the f64 reference.
#![allow(dead_code)] // each test binary uses a different part of this module

use blinn::gpu::{Context, ContextOptions};
use blinn::reference::blinn_phong::{shade, RefLight, RefMaterial};
use blinn::reference::raycast::{intersect_sphere, pixel_ray};
use blinn::renderer::{Frame, Renderer};
use blinn::scene::{Camera, Scene};
use blinn::settings::Settings;
use glam::DVec3;
use std::path::PathBuf;
use std::process::{Command, Output};

/// A context with Khronos validation and synchronization validation. A machine without a
/// Vulkan device or without the validation layer fails the test with what to install.
pub fn validated_context() -> Context {
    std::env::set_var("XDG_RUNTIME_DIR", runtime_dir());
    let options = ContextOptions { validation: true, device: std::env::var("BLINN_DEVICE").ok(), ..Default::default() };
    match Context::new(&options) {
        Ok(ctx) => ctx,
        Err(e) => panic!(
            "the integration tests need a Vulkan device and the Khronos validation layer: {e}\n\
             install them with `scripts/install-deps` (mesa-vulkan-drivers, vulkan-validationlayers)"
        ),
    }
}

/// Destroys the context (and so every object it owns) and fails if validation reported any
/// error or warning at any point, destruction included.
pub fn assert_validation_clean(ctx: Context) {
    let log = ctx.validation_log().expect("validated_context() always enables validation");
    drop(ctx);
    let counts = log.counts();
    assert!(
        counts.is_clean(),
        "validation reported {} error(s) and {} warning(s); first messages:\n{}",
        counts.errors,
        counts.warnings,
        counts.first_messages.join("\n")
    );
}

fn runtime_dir() -> PathBuf {
    let dir = std::env::temp_dir().join("blinn-tests-xdg");
    std::fs::create_dir_all(&dir).expect("creating XDG_RUNTIME_DIR for the tests");
    dir
}

/// Renders `scene` with a fresh validated context and checks validation afterwards.
pub fn render(scene: &Scene, settings: &Settings) -> Frame {
    let ctx = validated_context();
    let frame = {
        let mut renderer = Renderer::new(&ctx, scene, settings).expect("creating the renderer");
        renderer.render().expect("rendering")
    };
    assert_validation_clean(ctx);
    assert_all_finite(&frame.rgba, &scene.name);
    frame
}

/// Mean FLIP between two PNG files of one size (study::metrics::flip_mean_srgb8).
pub fn png_flip(reference: &std::path::Path, test: &std::path::Path) -> f64 {
    let open = |p: &std::path::Path| image::open(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())).into_rgb8();
    let (a, b) = (open(reference), open(test));
    assert_eq!(a.dimensions(), b.dimensions(), "{} and {} differ in size", reference.display(), test.display());
    blinn::study::metrics::flip_mean_srgb8(b.as_raw(), a.as_raw(), a.width(), a.height())
}

/// The 2x2 quad at z = 0 facing +Z, corners (-1,-1), (1,-1), (1,1), (-1,1) with `uv0` in that
/// order, as two counter-clockwise triangles.
pub fn quad_mesh(uv0: [glam::Vec2; 4]) -> blinn::scene::Mesh {
    use glam::Vec3;
    blinn::scene::Mesh {
        name: "quad".into(),
        positions: vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ],
        normals: vec![Vec3::Z; 4],
        uv0: uv0.to_vec(),
        indices: vec![0, 1, 2, 0, 2, 3],
        ..blinn::scene::Mesh::default()
    }
}

/// glTF's UVs for quad_mesh with the texture upright: v grows downward in the image.
pub const UPRIGHT_UVS: [glam::Vec2; 4] =
    [glam::Vec2::new(0.0, 1.0), glam::Vec2::new(1.0, 1.0), glam::Vec2::new(1.0, 0.0), glam::Vec2::new(0.0, 0.0)];

/// No test output may contain NaN or Inf.
pub fn assert_all_finite(values: &[f32], what: &str) {
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        panic!("{what}: value {i} is {} (NaN and Inf are never acceptable output)", values[i]);
    }
}

/// Runs the blinn binary with validation on.
pub fn blinn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_blinn"))
        .args(args)
        .env("BLINN_VALIDATION", "1")
        .env("XDG_RUNTIME_DIR", runtime_dir())
        .output()
        .expect("running the blinn binary")
}

/// A fresh, empty folder for one test's files.
pub fn scratch_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("blinn-test-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("creating a scratch folder");
    dir
}

/// How a render of a sphere compares with the f64 reference at the exact ray-sphere hits.
#[derive(Debug)]
pub struct SphereComparison {
    /// Pixels compared (centre ray hits the sphere with n.v above the silhouette cut-off).
    pub pixels: usize,
    pub max_relative: f64,
    pub median_relative: f64,
    /// Pixel (x, y) of the largest error, with the rendered and reference colours.
    pub worst: (u32, u32, [f64; 3], [f64; 3]),
}

/// Compares linear RGBA pixels of a sphere (centre, radius) render with the f64 shading of
/// the analytic sphere. Relative error per channel is |gpu - ref| / max(ref, floor), so that
/// dark channels are judged on an absolute scale of `floor` instead of dividing by ~0.
/// Pixels with n.v < `min_cos_view` are skipped: there the pixel centre may land on a
/// facet whose silhouette differs from the exact sphere's.
#[allow(clippy::too_many_arguments)]
pub fn compare_sphere(
    rgba: &[f32],
    width: u32,
    height: u32,
    camera: &Camera,
    center: DVec3,
    radius: f64,
    material: &RefMaterial,
    ambient: DVec3,
    lights: &[RefLight],
    min_cos_view: f64,
    floor: f64,
) -> SphereComparison {
    let mut errors = Vec::new();
    let mut worst = (0, 0, [0.0; 3], [0.0; 3]);
    let mut max_relative = 0.0f64;
    for y in 0..height {
        for x in 0..width {
            let (origin, dir) = pixel_ray(camera, width, height, x, y);
            let Some(t) = intersect_sphere(origin, dir, center, radius) else {
                continue;
            };
            let p = origin + dir * t;
            let n = (p - center) / radius;
            if n.dot(-dir) < min_cos_view {
                continue;
            }
            let expected = shade(p, n, origin, material, ambient, lights);
            let i = ((y * width + x) * 4) as usize;
            let got = [f64::from(rgba[i]), f64::from(rgba[i + 1]), f64::from(rgba[i + 2])];
            let want = expected.to_array();
            let err = (0..3).map(|c| (got[c] - want[c]).abs() / want[c].max(floor)).fold(0.0, f64::max);
            if err > max_relative {
                max_relative = err;
                worst = (x, y, got, want);
            }
            errors.push(err);
        }
    }
    assert!(!errors.is_empty(), "no pixel of the image hits the sphere: the camera or the test is wrong");
    errors.sort_by(f64::total_cmp);
    SphereComparison { pixels: errors.len(), max_relative, median_relative: errors[errors.len() / 2], worst }
}

/// Runs the Khronos glTF-Validator on `file`: (errors, warnings, the report).
pub fn gltf_validate(file: &std::path::Path) -> (u64, u64, String) {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/gltf-validate");
    let out = std::process::Command::new(script)
        .arg(file)
        .output()
        .unwrap_or_else(|e| panic!("running {script} (node, installed by `scripts/install-deps test`): {e}"));
    let report = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(out.status.success(), "{script} failed: {}{report}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_str(&report).expect("the validator's report is JSON");
    (json["numErrors"].as_u64().unwrap(), json["numWarnings"].as_u64().unwrap(), report)
}

/// A copy of sample `name`'s glTF folder (assets/gltf-samples/NAME/glTF) in `dir`, so that
/// a tool can write beside it and the images stay where its output names them; the path of
/// the copied NAME.gltf.
pub fn copy_sample(name: &str, dir: &std::path::Path) -> PathBuf {
    let from = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/gltf-samples").join(name).join("glTF");
    let to = dir.join(name);
    std::fs::create_dir_all(&to).unwrap();
    for entry in std::fs::read_dir(&from).unwrap().flatten() {
        std::fs::copy(entry.path(), to.join(entry.file_name())).unwrap();
    }
    to.join(format!("{name}.gltf"))
}
