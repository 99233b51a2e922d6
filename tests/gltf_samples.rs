//! The Khronos sample models in assets/gltf-samples: each renders with validation clean, no
//! NaN and a picture that is not blank; the orientation-, UV- and winding-sensitive ones are
//! compared with their reference screenshots by colour layout, and must match our render
//! better than they match our render mirrored left-right or upside down. A flipped axis, a
//! mirrored texture coordinate or a wrong winding (faces missing) fails that.

mod common;

use blinn::output::linear_to_srgb8;
use blinn::scene::gltf::{load, LoadOptions};
use blinn::scene::Camera;
use blinn::settings::{Settings, ShadowFilter};
use glam::Vec3;
use std::path::PathBuf;

struct Model {
    name: &'static str,
    /// View direction from the bounds' centre toward the camera, to match the screenshot;
    /// `None`: the file's camera or the automatic front view.
    eye_direction: Option<Vec3>,
    /// Compared with screenshot/ (the screenshot's view must match ours).
    layout_check: bool,
}

const fn model(name: &'static str, eye_direction: Option<Vec3>, layout_check: bool) -> Model {
    Model { name, eye_direction, layout_check }
}

/// The test boards' screenshots are taken face-on, from +Z; the default view is from above
/// (Scene::camera_or_default).
const FACE_ON: Option<Vec3> = Some(Vec3::Z);

const MODELS: &[Model] = &[
    model("Box", None, false),
    model("BoxTextured", None, false),
    model("BoxTexturedNonPowerOfTwo", None, false),
    model("Duck", None, false),
    model("OrientationTest", Some(Vec3::new(1.0, 0.8, 1.0)), false),
    model("TextureCoordinateTest", FACE_ON, true),
    model("NegativeScaleTest", FACE_ON, true),
    model("NormalTangentTest", None, false),
    model("NormalTangentMirrorTest", None, false),
    model("VertexColorTest", FACE_ON, true),
    model("TextureSettingsTest", FACE_ON, true),
    model("MultiUVTest", None, false),
    model("AlphaBlendModeTest", None, false),
    model("TextureTransformTest", FACE_ON, true),
    model("LightsPunctualLamp", None, false),
    model("DamagedHelmet", None, false),
    model("Avocado", None, false),
    model("BoxVertexColors", None, false),
    model("Cube", None, false),
    model("MetalRoughSpheresNoTextures", None, false),
    model("SimpleMeshes", None, false),
    model("Suzanne", None, false),
    model("TextureEncodingTest", None, false),
    model("TextureLinearInterpolationTest", None, false),
    model("TwoSidedPlane", None, false),
    model("WaterBottle", None, false),
];

fn gltf_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("assets/gltf-samples/{name}/glTF/{name}.gltf"))
}

fn screenshot(name: &str) -> image::RgbImage {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("assets/gltf-samples/{name}/screenshot"));
    let path = ["screenshot.png", "screenshot.jpg"].iter().map(|f| dir.join(f)).find(|p| p.exists()).unwrap();
    image::open(&path).unwrap().into_rgb8()
}

/// sRGB pixels in [0, 1] with a mask of what is the model (not background).
struct Picture {
    width: usize,
    height: usize,
    rgb: Vec<[f32; 3]>,
    mask: Vec<bool>,
}

impl Picture {
    fn from_screenshot(img: &image::RgbImage) -> Picture {
        let rgb: Vec<[f32; 3]> = img.pixels().map(|p| p.0.map(|c| f32::from(c) / 255.0)).collect();
        let (w, h) = (img.width() as usize, img.height() as usize);
        // The background is the colour of the corners.
        let corners = [0, w - 1, (h - 1) * w, h * w - 1];
        let bg: [f32; 3] =
            std::array::from_fn(|c| corners.iter().map(|&i| rgb[i][c]).sum::<f32>() / corners.len() as f32);
        let mask = rgb.iter().map(|p| (0..3).map(|c| (p[c] - bg[c]).abs()).sum::<f32>() > 0.25).collect();
        Picture { width: w, height: h, rgb, mask }
    }

    fn from_frame(rgba: &[f32], width: u32, height: u32) -> Picture {
        let rgb = rgba.chunks_exact(4).map(|p| [0, 1, 2].map(|c| f32::from(linear_to_srgb8(p[c])) / 255.0)).collect();
        let mask = rgba.chunks_exact(4).map(|p| p[3] > 0.0).collect();
        Picture { width: width as usize, height: height as usize, rgb, mask }
    }

    /// The mean of the three sRGB channels over the pixels of `mask`.
    fn mean_over_mask(&self, mask: &[bool]) -> f32 {
        let values: Vec<f32> =
            self.rgb.iter().zip(mask).filter(|(_, &c)| c).map(|(p, _)| (p[0] + p[1] + p[2]) / 3.0).collect();
        values.iter().sum::<f32>() / values.len().max(1) as f32
    }

    /// The masked region's bounding box, resampled to N x N cells (mean colour per cell).
    fn layout(&self, mirror_x: bool, mirror_y: bool) -> Vec<f32> {
        const N: usize = 12;
        let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
        for y in 0..self.height {
            for x in 0..self.width {
                if self.mask[y * self.width + x] {
                    (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
                }
            }
        }
        assert!(x0 <= x1, "nothing in the picture");
        let mut cells = vec![[0.0f32; 4]; N * N];
        for y in y0..=y1 {
            for x in x0..=x1 {
                let mut cx = (x - x0) * N / (x1 - x0 + 1);
                let mut cy = (y - y0) * N / (y1 - y0 + 1);
                if mirror_x {
                    cx = N - 1 - cx;
                }
                if mirror_y {
                    cy = N - 1 - cy;
                }
                let p = self.rgb[y * self.width + x];
                let cell = &mut cells[cy * N + cx];
                for c in 0..3 {
                    cell[c] += p[c];
                }
                cell[3] += 1.0;
            }
        }
        cells.iter().flat_map(|c| (0..3).map(move |k| c[k] / c[3].max(1.0))).collect()
    }
}

fn correlation(a: &[f32], b: &[f32]) -> f32 {
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    let (ma, mb) = (mean(a), mean(b));
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        ab += (x - ma) * (y - mb);
        aa += (x - ma) * (x - ma);
        bb += (y - mb) * (y - mb);
    }
    ab / (aa * bb).sqrt().max(1e-12)
}

fn render_model(m: &Model, width: u32, height: u32) -> Picture {
    render_model_with(m, width, height, ShadowFilter::Pcf3)
}

fn render_model_with(m: &Model, width: u32, height: u32, shadows: ShadowFilter) -> Picture {
    let loaded = load(&gltf_path(m.name), &LoadOptions::default()).unwrap_or_else(|e| panic!("{}: {e}", m.name));
    let mut scene = loaded.scene;
    if let Some(dir) = m.eye_direction {
        let (lo, hi) = scene.bounds().unwrap();
        let centre = (lo + hi) * 0.5;
        let radius = (hi - lo).length() * 0.5;
        let distance = radius / 20f32.to_radians().sin();
        scene.camera = Some(Camera::look_at(centre + dir.normalize() * distance, centre, 40.0, distance * 0.01));
    }
    let settings = Settings { width, height, shadows, ..Settings::default() };
    let frame = common::render(&scene, &settings);
    let mut picture = Picture::from_frame(&frame.rgba, width, height);
    // The sky of the studio a metal scene gets covers the background: the model is what a
    // render without it covers.
    let mut without_studio = None;
    if scene.environment.as_ref().is_some_and(|e| e.added_because.is_some()) {
        scene.environment = None;
        let bare = Picture::from_frame(&common::render(&scene, &settings).rgba, width, height);
        picture.mask = bare.mask.clone();
        without_studio = Some(bare);
    }
    let covered = picture.mask.iter().filter(|&&c| c).count();
    assert!(covered * 50 > picture.mask.len(), "{}: the model covers only {covered} pixels", m.name);
    let mean = picture.mean_over_mask(&picture.mask);
    // Not black: every model measures 0.27 or more in sRGB units (cargo test --test
    // gltf_samples -- --nocapture prints them).
    println!("{}: mean {mean:.3}", m.name);
    assert!(mean > 0.1, "{}: the model is black (mean {mean})", m.name);
    if let Some(bare) = without_studio.filter(|_| m.name == "Suzanne") {
        // Suzanne is all metal: the studio is what lights it, and without it the same pixels
        // are far darker (the issue that added the studio measured it almost black).
        let bare_mean = bare.mean_over_mask(&picture.mask);
        println!("{}: mean {bare_mean:.3} without the studio", m.name);
        assert!(mean > 2.0 * bare_mean, "{}: {mean} with the studio, {bare_mean} without", m.name);
    }
    picture
}

#[test]
fn every_sample_model_renders_validated_and_not_blank() {
    for m in MODELS {
        render_model(m, 96, 96);
    }
}

#[test]
fn orientation_sensitive_models_match_their_screenshots_and_not_their_mirror_images() {
    let mut failures = Vec::new();
    for m in MODELS.iter().filter(|m| m.layout_check) {
        let shot = screenshot(m.name);
        let height = 160;
        let width = (height as f32 * shot.width() as f32 / shot.height() as f32).round() as u32;
        let ours = render_model(m, width, height);
        let reference = Picture::from_screenshot(&shot).layout(false, false);
        let straight = correlation(&ours.layout(false, false), &reference);
        let mirrored_x = correlation(&ours.layout(true, false), &reference);
        let mirrored_y = correlation(&ours.layout(false, true), &reference);
        println!(
            "{}: correlation {straight:.3}, mirrored left-right {mirrored_x:.3}, upside down {mirrored_y:.3}",
            m.name
        );
        if !(straight > 0.5 && straight > mirrored_x + 0.1 && straight > mirrored_y + 0.1) {
            failures.push(m.name);
        }
    }
    assert!(failures.is_empty(), "layout does not match the screenshot: {failures:?}");
}

/// Centre of the pixels that are clearly one primary colour (0 red, 1 green, 2 blue).
fn centroid(p: &Picture, channel: usize) -> Option<(f32, f32)> {
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
    for y in 0..p.height {
        for x in 0..p.width {
            let c = p.rgb[y * p.width + x];
            let others = (0..3).filter(|&k| k != channel).map(|k| c[k]).fold(0.0f32, f32::max);
            if c[channel] > 0.35 && c[channel] > 2.5 * others {
                (sx, sy, n) = (sx + x as f32, sy + y as f32, n + 1.0);
            }
        }
    }
    (n > 20.0).then(|| (sx / n / p.width as f32, sy / n / p.height as f32))
}

/// OrientationTest's arrows point along +X (red), +Y (green) and +Z (blue). Seen from
/// (1, 0.8, 1) as in its screenshot, red is right of blue and green above both; a mirrored
/// axis moves an arrow to the wrong side. The screenshot is checked with the same rule.
#[test]
fn orientation_test_arrows_sit_where_the_screenshot_has_them() {
    let m = MODELS.iter().find(|m| m.name == "OrientationTest").unwrap();
    let shot = Picture::from_screenshot(&screenshot(m.name));
    // Without shadows: the file has no lights, and the default one (above the camera's left)
    // puts the red arrow in the cube's shadow, correctly, where the colour finder cannot see
    // it; the screenshot is lit by an environment and has none.
    let ours = render_model_with(m, 200, 200, ShadowFilter::Off);
    for (what, p) in [("screenshot", &shot), ("our render", &ours)] {
        let [red, green, blue] =
            [0, 1, 2].map(|c| centroid(p, c).unwrap_or_else(|| panic!("{what}: arrow {c} not found")));
        println!("{what}: red {red:?}, green {green:?}, blue {blue:?}");
        assert!(red.0 > blue.0 + 0.2, "{what}: the red (+X) arrow should be right of the blue (+Z) one");
        assert!(green.1 + 0.1 < red.1 && green.1 + 0.1 < blue.1, "{what}: the green (+Y) arrow should be on top");
    }
}
