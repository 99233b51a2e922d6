//! builtin:default in each shading frequency against a reviewed golden PNG, compared with
//! FLIP (nv-flip). Threshold: mean FLIP error below 0.003. On lavapipe the renders are
//! deterministic (measured mean 0); the margin is for other drivers' rounding, where one
//! sRGB code of difference here and there costs about 0.001. The sensitivity test shows the
//! threshold catches a real change: the Gouraud golden differs from the Phong one only in
//! the highlights and scores 0.0065, twice the threshold; flat scores 0.022.
//!
//! The goldens test shading, so the shadow maps are pinned at --shadow-res (`--point-faces
//! full`): at this small size coverage sizing would give the point lights' faces 256 texels,
//! whose shadow edges tests/shadows.rs measures against f64 ray casting instead.
//!
//! Goldens are regenerated only on purpose, by `scripts/update-goldens` (which sets
//! BLINN_UPDATE_GOLDENS=1), and reviewed by eye before they are committed.

mod common;

use blinn::output::{encode, OutputFormat};
use blinn::scene::builtin;
use blinn::settings::{PointFaces, Settings, Shading, Tonemap};
use std::path::PathBuf;

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;
const THRESHOLD: f32 = 0.003;

fn golden_path(shading: Shading) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden").join(format!("default-{}.png", shading.name()))
}

/// builtin:default as the PNG `blinn render` would write, decoded to RGB8.
fn render_rgb8(shading: Shading) -> Vec<u8> {
    let scene = builtin::load("default").unwrap();
    let settings =
        Settings { width: WIDTH, height: HEIGHT, shading, point_faces: PointFaces::Full, ..Settings::default() };
    let frame = common::render(&scene, &settings);
    let png = encode(&frame.rgba, WIDTH, HEIGHT, OutputFormat::Png, 0.0, Tonemap::None).unwrap();
    image::load_from_memory(&png).unwrap().into_rgb8().into_raw()
}

fn load_golden(shading: Shading) -> Vec<u8> {
    let path = golden_path(shading);
    let image = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e}; generate goldens with scripts/update-goldens", path.display()))
        .into_rgb8();
    assert_eq!(image.dimensions(), (WIDTH, HEIGHT), "{}: wrong size", path.display());
    image.into_raw()
}

fn mean_flip(reference: &[u8], test: &[u8]) -> f32 {
    let reference = nv_flip::FlipImageRgb8::with_data(WIDTH, HEIGHT, reference);
    let test = nv_flip::FlipImageRgb8::with_data(WIDTH, HEIGHT, test);
    let error = nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    nv_flip::FlipPool::from_image(&error).mean()
}

fn check_golden(shading: Shading) {
    let rendered = render_rgb8(shading);
    if std::env::var("BLINN_UPDATE_GOLDENS").is_ok_and(|v| v == "1") {
        image::RgbImage::from_raw(WIDTH, HEIGHT, rendered.clone()).unwrap().save(golden_path(shading)).unwrap();
        println!("updated {}", golden_path(shading).display());
    }
    let error = mean_flip(&load_golden(shading), &rendered);
    println!("{}: mean FLIP {error:.5} (threshold {THRESHOLD})", shading.name());
    assert!(error < THRESHOLD, "{}: mean FLIP {error} >= {THRESHOLD}", shading.name());
}

#[test]
fn flat_matches_its_golden() {
    check_golden(Shading::Flat);
}

#[test]
fn gouraud_matches_its_golden() {
    check_golden(Shading::Gouraud);
}

#[test]
fn phong_matches_its_golden() {
    check_golden(Shading::Phong);
}

#[test]
fn the_threshold_tells_the_frequencies_apart() {
    let phong = load_golden(Shading::Phong);
    for other in [Shading::Flat, Shading::Gouraud] {
        let error = mean_flip(&phong, &load_golden(other));
        println!("{} golden vs phong golden: mean FLIP {error:.5}", other.name());
        assert!(error > THRESHOLD, "{} vs phong: {error} is within the threshold", other.name());
    }
}
