//! `--ao ssao` against the f64 AO of every pixel (study::ao::truth): its error on builtin:ao
//! is bounded, an open plane stays open, the background beside a silhouette is not darkened
//! (the halo), a camera inside a closed box sees it closed, and one ray a pixel still gives
//! AO in [0, 1]. The pass exists only when the scene has ambient light and `--ao ssao` asks,
//! and a capture holds its images. Bounds are the values measured when the tests were
//! written, with headroom stated per test.

mod common;

use blinn::plan::{FramePlan, PassKind};
use blinn::scene::ao_scene::ao_scene;
use blinn::scene::{shapes, Camera, Material, MeshInstance, Scene};
use blinn::settings::{AoMode, AoResolution, Settings};
use blinn::study::ao::{ao_only, distance, hit_rmse, settings, truth};
use glam::{Mat4, Vec3};

const W: u32 = 160;
const H: u32 = 90;

fn ssao(radius: f32, samples: u32) -> Settings {
    Settings { ao_radius: Some(radius), ao_samples: samples, ..settings(W, H, AoMode::Ssao) }
}

/// The red channel (the AO, in an ao_only scene) of the pixels the truth says show geometry.
fn hit_values(rgba: &[f32], truth: &[Option<f64>]) -> Vec<(usize, f64, f64)> {
    rgba.chunks_exact(4).zip(truth).enumerate().filter_map(|(i, (p, t))| t.map(|t| (i, f64::from(p[0]), t))).collect()
}

#[test]
fn ssao_error_on_builtin_ao_is_bounded_and_below_no_ao() {
    let base = ao_scene();
    let camera = base.camera_or_default();
    let scene = ao_only(&base);
    let d = distance(&scene);
    let truth = truth(&scene, &camera, (W, H), 256, d);
    let off = common::render(&scene, &settings(W, H, AoMode::Off));
    let full = common::render(&scene, &ssao(d as f32, 16));
    let half = common::render(&scene, &Settings { ao_resolution: AoResolution::Half, ..ssao(d as f32, 16) });
    let (e_off, n) = hit_rmse(&off.rgba, &truth);
    let (e_full, _) = hit_rmse(&full.rgba, &truth);
    let (e_half, _) = hit_rmse(&half.rgba, &truth);
    println!("RMSE against the truth over {n} pixels: off {e_off:.4}, ssao full {e_full:.4}, half {e_half:.4}");
    assert!(n > (W * H / 2) as usize);
    // Measured: off 0.2455, full 0.0769, half 0.0950 (llvmpipe); about 30% headroom.
    assert!(e_full < 0.45 * e_off && e_half < 0.5 * e_off, "off {e_off}, full {e_full}, half {e_half}");
    assert!(e_full < 0.1, "full-resolution SSAO RMSE {e_full}");
}

/// One ground plane seen from above, and what else a test adds.
fn plane_scene(extra: Vec<(Scene, Mat4)>) -> Scene {
    let mut scene = Scene {
        name: "plane".into(),
        meshes: vec![shapes::ground_plane("floor", 20.0, 4)],
        materials: vec![Material::default()],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
        camera: Some(Camera::look_at(Vec3::new(0.0, 6.0, 6.0), Vec3::ZERO, 50.0, 0.1)),
        ambient: Vec3::ONE,
        ..Scene::default()
    };
    for (part, transform) in extra {
        scene.meshes.push(part.meshes[0].clone());
        scene.instances.push(MeshInstance { mesh: scene.meshes.len() - 1, material: 0, transform });
    }
    ao_only(&scene)
}

#[test]
fn an_open_plane_stays_open() {
    let scene = plane_scene(Vec::new());
    let frame = common::render(&scene, &ssao(1.0, 16));
    let truth = truth(&scene, &scene.camera.unwrap(), (W, H), 16, 1.0);
    let values = hit_values(&frame.rgba, &truth);
    let lowest = values.iter().map(|v| v.1).fold(1.0, f64::min);
    assert!(values.len() > 1000 && lowest > 0.99, "an open plane's lowest AO {lowest}");
}

#[test]
fn the_background_beside_a_silhouette_gets_no_halo() {
    // A sphere of radius 0.5 floating 3 above the floor: with an AO radius of 1 the floor
    // under it (3 away) is open in truth, though on screen the sphere's edge borders it.
    let sphere = Scene { meshes: vec![shapes::uv_sphere("sphere", 48, 24)], ..Scene::default() };
    let lifted = Mat4::from_translation(Vec3::new(0.0, 3.0, 0.0)) * Mat4::from_scale(Vec3::splat(0.5));
    let scene = plane_scene(vec![(sphere, lifted)]);
    let camera = scene.camera.unwrap();
    let frame = common::render(&scene, &ssao(1.0, 16));
    let truth = truth(&scene, &camera, (W, H), 64, 1.0);
    // The floor pixels (truth 1) next to a sphere pixel (truth-hit nearer than the floor).
    let bvh = blinn::reference::visibility::TriangleBvh::from_scene(&scene);
    let on_sphere: Vec<bool> = (0..W * H)
        .map(|i| {
            let (o, dir) = blinn::reference::raycast::pixel_ray(&camera, W, H, i % W, i / W);
            bvh.closest_hit(o, dir).is_some_and(|(_, _, owner)| owner == 1)
        })
        .collect();
    let mut worst = 1.0f64;
    let mut halo = 0;
    for y in 1..H - 1 {
        for x in 1..W - 1 {
            let i = (y * W + x) as usize;
            let beside = [i - 1, i + 1, i - W as usize, i + W as usize].iter().any(|&j| on_sphere[j]);
            if on_sphere[i] || !beside || truth[i].is_none() {
                continue;
            }
            assert!(truth[i].unwrap() > 0.999, "the floor is open here in truth");
            worst = worst.min(f64::from(frame.rgba[i * 4]));
            halo += 1;
        }
    }
    println!("{halo} floor pixels beside the silhouette, lowest SSAO {worst:.4}");
    assert!(halo > 20, "{halo}");
    // Bound: the blur may mix a little of the sphere's own AO across (its weights fall with
    // the distance off the plane); no ray of a floor pixel is blocked by the sphere.
    assert!(worst > 0.95, "the halo darkens the background to {worst}");
}

#[test]
fn a_camera_inside_a_closed_box_sees_it_closed_and_one_ray_stays_in_range() {
    // Inside a 2x2x2 box (faces turned inwards by the camera's side): with distance 4, more
    // than the box's diagonal (3.46), every ray from a wall meets another wall, AO 0.
    let mut cube = shapes::unit_cube("box");
    cube.indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
    cube.normals.iter_mut().for_each(|n| *n = -*n);
    let scene = ao_only(&Scene {
        name: "inside a box".into(),
        meshes: vec![cube],
        materials: vec![Material::default()],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
        camera: Some(Camera::look_at(Vec3::new(0.2, 0.1, 0.5), Vec3::new(0.0, 0.0, -1.0), 70.0, 0.05)),
        ambient: Vec3::ONE,
        ..Scene::default()
    });
    let truth = truth(&scene, &scene.camera.unwrap(), (W, H), 16, 4.0);
    assert!(truth.iter().all(|t| t.is_some_and(|t| t == 0.0)), "the truth inside a closed box is 0");
    for samples in [16, 1] {
        let frame = common::render(&scene, &ssao(4.0, samples));
        let values: Vec<f32> = frame.rgba.chunks_exact(4).map(|p| p[0]).collect();
        let mean = values.iter().map(|&v| f64::from(v)).sum::<f64>() / values.len() as f64;
        println!("{samples} ray(s): mean SSAO inside the box {mean:.4}");
        assert!(values.iter().all(|v| (0.0..=1.0).contains(v)), "{samples} rays: AO outside [0, 1]");
        // The truth is 0, but a screen holds only what is in view: a ray towards the walls
        // behind the camera leaves the screen and counts open (docs/ambient-occlusion.md).
        // Measured: a mean of 0.74 at 16 rays; the bound keeps it from getting worse.
        assert!(mean < 0.8, "{samples} rays: mean AO {mean} inside a closed box");
    }
}

#[test]
fn the_ssao_passes_exist_only_with_ambient_light_and_ao_ssao_and_say_why_not() {
    let scene = ao_scene();
    let plan = |s: &Settings| FramePlan::build(&scene, s, &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
    let kinds = |p: &FramePlan| p.passes.iter().map(|p| p.kind).collect::<Vec<_>>();
    let with = plan(&Settings { ao: AoMode::Ssao, ..Settings::default() });
    let ao_kinds = [PassKind::AoPrepass, PassKind::Ssao, PassKind::SsaoBlur];
    assert!(ao_kinds.iter().all(|k| kinds(&with).contains(k)), "{:?}", kinds(&with));
    assert!(with.passes.iter().find(|p| p.kind == PassKind::Forward).unwrap().reads().contains(&"ao".to_string()));
    let reason = |p: &FramePlan| {
        p.skipped.iter().find(|s| s.effect == "screen-space AO").map(|s| s.reason.clone()).unwrap_or_default()
    };
    for (settings, why) in [
        (Settings::default(), "--ao map"),
        (Settings { ao: AoMode::Off, ..Settings::default() }, "--ao off"),
        (Settings { ao: AoMode::Ssao, ambient: Some(Vec3::ZERO), ..Settings::default() }, "no ambient light"),
        (
            Settings { ao: AoMode::Ssao, debug: blinn::settings::DebugView::Uv, ..Settings::default() },
            "shows no lighting",
        ),
    ] {
        let p = plan(&settings);
        assert!(ao_kinds.iter().all(|k| !kinds(&p).contains(k)), "{why}: {:?}", kinds(&p));
        assert!(reason(&p).contains(why), "{why}: {}", reason(&p));
    }
    // And the capture lists the passes with their images.
    let dir = common::scratch_dir("ssao-capture");
    let out = dir.join("cap");
    let result = common::blinn(&[
        "capture",
        "builtin:ao",
        "--ao",
        "ssao",
        "-o",
        out.to_str().unwrap(),
        "--width",
        "96",
        "--height",
        "54",
    ]);
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    for image in ["02-ao-pre-pass/ao-normals.png", "03-ssao/ao-unblurred.png", "04-ssao-blur/ao.png"] {
        assert!(out.join("passes").join(image).exists(), "the capture lacks {image}");
    }
}
