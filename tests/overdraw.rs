//! `--debug overdraw`: the count in each pixel's alpha equals the number of front faces (or
//! double-sided faces) its centre ray crosses, found by an f64 ray cast; the colour is the
//! ramp's; the plan runs the overdraw passes and culls what the heat map hides.

mod common;

use blinn::plan::resources::Resource;
use blinn::plan::{DeviceLimits, FramePlan, PassKind};
use blinn::reference::raycast::image_ray;
use blinn::scene::{builtin, Camera, Material, MeshInstance, Scene};
use blinn::settings::{DebugView, Settings};
use glam::{DVec3, Mat4, Vec2, Vec3};

const SIZE: u32 = 64;

fn settings() -> Settings {
    Settings { width: SIZE, height: SIZE, debug: DebugView::Overdraw, ..Settings::default() }
}

/// Quads (common::quad_mesh, 2x2 facing +Z) placed by `transforms`, seen from +Z; the
/// material of quad i is double-sided where `double_sided[i]`.
fn quads(transforms: &[Mat4], double_sided: &[bool]) -> Scene {
    let materials = double_sided
        .iter()
        .map(|&d| Material { double_sided: d, ..Material::blinn_phong("quad", Vec3::ONE, Vec3::ONE, Vec3::ZERO, 1.0) })
        .collect();
    Scene {
        name: "quads".into(),
        meshes: vec![common::quad_mesh([Vec2::ZERO; 4])],
        materials,
        instances: transforms
            .iter()
            .enumerate()
            .map(|(i, &transform)| MeshInstance { mesh: 0, material: i, transform })
            .collect(),
        camera: Some(Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 50.0, 0.1)),
        ..Scene::default()
    }
}

/// How many of the scene's quads the ray through image position (x, y) crosses on a face
/// that is drawn: its front, or either face of a double-sided one.
fn crossings(scene: &Scene, x: f64, y: f64) -> u32 {
    let camera = scene.camera.unwrap();
    let (origin, dir) = image_ray(&camera, SIZE, SIZE, x, y);
    let mut count = 0;
    for instance in &scene.instances {
        let m = instance.transform.as_dmat4();
        let centre = m.transform_point3(DVec3::ZERO);
        let (u, v) = (m.transform_vector3(DVec3::X), m.transform_vector3(DVec3::Y));
        let normal = u.cross(v);
        let facing = dir.dot(normal);
        if facing == 0.0 || (facing > 0.0 && !scene.materials[instance.material].double_sided) {
            continue;
        }
        let t = (centre - origin).dot(normal) / facing;
        let p = origin + dir * t - centre;
        let (a, b) = (p.dot(u) / u.length_squared(), p.dot(v) / v.length_squared());
        if t > 0.0 && a.abs() < 1.0 && b.abs() < 1.0 {
            count += 1;
        }
    }
    count
}

/// Per pixel: the count its centre ray gives, where its corners agree (None on an edge).
fn expected(scene: &Scene) -> Vec<Option<u32>> {
    let mut out = Vec::new();
    for py in 0..SIZE {
        for px in 0..SIZE {
            let (x, y) = (f64::from(px), f64::from(py));
            let centre = crossings(scene, x + 0.5, y + 0.5);
            let corners =
                [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)].map(|(dx, dy)| crossings(scene, x + dx, y + dy));
            out.push(corners.iter().all(|&c| c == centre).then_some(centre));
        }
    }
    out
}

/// The frame's counts (alpha) against `expected`, and how many pixels had each count.
fn check_counts(scene: &Scene, rgba: &[f32]) -> [usize; 9] {
    let mut histogram = [0; 9];
    for (i, want) in expected(scene).into_iter().enumerate() {
        let Some(want) = want else { continue };
        let got = rgba[i * 4 + 3];
        assert_eq!(got, want as f32, "pixel ({}, {}) of {}", i as u32 % SIZE, i as u32 / SIZE, scene.name);
        histogram[(want as usize).min(8)] += 1;
    }
    histogram
}

fn rgb(rgba: &[f32], i: usize) -> [f32; 3] {
    [rgba[i * 4], rgba[i * 4 + 1], rgba[i * 4 + 2]]
}

#[test]
fn a_quad_behind_a_quad_counts_two_where_they_overlap() {
    // The front quad shifted left, the back one right and 1 farther: they overlap in the middle.
    let scene = quads(
        &[Mat4::from_translation(Vec3::new(-0.5, 0.0, 0.0)), Mat4::from_translation(Vec3::new(0.5, 0.0, -1.0))],
        &[false, false],
    );
    let frame = common::render(&scene, &settings());
    let histogram = check_counts(&scene, &frame.rgba);
    for (count, pixels) in histogram.iter().enumerate().take(3) {
        assert!(*pixels > 100, "{pixels} pixels of count {count}: {histogram:?}");
    }
    // The ramp: 0 black, 1 blue, 2 cyan, in every pixel of that count.
    let ramp = [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 1.0]];
    for (i, want) in expected(&scene).into_iter().enumerate() {
        if let Some(count) = want {
            assert_eq!(rgb(&frame.rgba, i), ramp[count as usize], "pixel {i}, count {count}");
        }
    }
}

#[test]
fn back_faces_count_only_when_double_sided_and_eight_layers_are_yellow() {
    // A quad turned away from the camera is culled as the forward pass culls it, unless its
    // material is double-sided.
    let turned = Mat4::from_rotation_y(std::f32::consts::PI);
    for double_sided in [false, true] {
        let scene = quads(&[turned], &[double_sided]);
        let frame = common::render(&scene, &settings());
        let histogram = check_counts(&scene, &frame.rgba);
        assert_eq!(histogram[1] > 100, double_sided, "{histogram:?}");
    }
    // Eight quads one behind another: 8 where all overlap, the ramp's yellow.
    let stack: Vec<Mat4> = (0..8).map(|i| Mat4::from_translation(Vec3::new(0.0, 0.0, -0.25 * i as f32))).collect();
    let scene = quads(&stack, &[false; 8]);
    let frame = common::render(&scene, &settings());
    let histogram = check_counts(&scene, &frame.rgba);
    assert!(histogram[8] > 100, "{histogram:?}");
    let centre = (SIZE / 2 * SIZE + SIZE / 2) as usize;
    assert_eq!(rgb(&frame.rgba, centre), [1.0, 1.0, 0.0]);
}

#[test]
fn the_plan_counts_and_colours_and_culls_what_the_heat_map_hides() {
    // builtin:checkerboard has textures, builtin:volume a volume, builtin:shadows shadow maps:
    // none of them is read, so none is made, and the frame renders clean under validation.
    for name in ["checkerboard", "volume", "shadows", "wgpu-skybox"] {
        let scene = builtin::load(name).unwrap();
        let settings = settings();
        let plan = FramePlan::build(&scene, &settings, &DeviceLimits::UNLIMITED).unwrap();
        let kinds: Vec<PassKind> = plan.passes.iter().map(|p| p.kind).collect();
        assert_eq!(kinds, [PassKind::Overdraw, PassKind::OverdrawHeat], "{name}");
        assert!(plan.once.is_empty(), "{name}: {:?}", plan.once);
        let made: Vec<Resource> = plan.images.iter().map(|(r, _)| r).collect();
        assert_eq!(made, [Resource::HDR_COLOUR, Resource::OVERDRAW_COUNT], "{name}");
        let frame = common::render(&scene, &settings);
        assert_eq!(frame.recorded, kinds, "{name}");
        // builtin:volume has no meshes, and a volume is ray-marched, not rasterized: all 0.
        let drawn = frame.rgba.chunks_exact(4).any(|p| p[3] >= 1.0);
        assert_eq!(drawn, !scene.instances.is_empty(), "{name}");
    }
    // Without the view, no overdraw pass.
    let scene = builtin::load("default").unwrap();
    let plan = FramePlan::build(&scene, &Settings::default(), &DeviceLimits::UNLIMITED).unwrap();
    assert!(!plan.has(PassKind::Overdraw) && !plan.has(PassKind::OverdrawHeat));
    assert!(!plan.images.iter().any(|(r, _)| r == Resource::OVERDRAW_COUNT));
}

#[test]
fn blinn_render_writes_the_count_to_exr_alpha() {
    let dir = common::scratch_dir("overdraw");
    let exr = dir.join("overdraw.exr");
    let run = common::blinn(&[
        "render",
        "builtin:default",
        "--debug",
        "overdraw",
        "--width",
        "96",
        "--height",
        "54",
        "-o",
        exr.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let image = image::open(&exr).unwrap().into_rgba32f();
    let counts: Vec<f32> = image.pixels().map(|p| p[3]).collect();
    // The ground behind the spheres: 1 alone, 2 under a sphere (its front faces), nothing above the horizon.
    for count in [0.0, 1.0, 2.0] {
        assert!(counts.contains(&count), "no pixel counts {count}");
    }
    assert!(counts.iter().all(|c| c.fract() == 0.0 && *c <= 4.0), "{:?}", counts.iter().fold(0.0f32, |a, &b| a.max(b)));
}
