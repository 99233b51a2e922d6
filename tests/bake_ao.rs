//! `blinn bake-ao` and bake::bake: AO by ray casting converges to the closed form under a
//! ceiling as rays increase, lands in a texture where a UV set maps the mesh one to one and
//! in `_AO` where none does (no UVs, overlapping UVs), is bit-identical for one seed on any
//! number of threads, round-trips through the file blinn reads back, and the file passes the
//! Khronos glTF-Validator. Hard cases: 1 ray (every value 0 or 1), distance 0 (all 1).

mod common;

use blinn::bake::{self, BakeOptions, InstanceAo};
use blinn::scene::{Camera, Material, MeshInstance, Scene};
use glam::{Mat4, Vec3};
use std::path::{Path, PathBuf};

const SAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/gltf-samples");

fn sample(model: &str) -> PathBuf {
    Path::new(SAMPLES).join(model).join("glTF").join(format!("{model}.gltf"))
}

/// A 2x2 floor (UVs spanning the map) under a 6x6 ceiling at height `h` facing down: for
/// d > h every floor point's AO is (h / d)^2, since the ceiling reaches further than any
/// ray that can hit it within d.
fn floor_under_ceiling(h: f32) -> Scene {
    let quad = common::quad_mesh(common::UPRIGHT_UVS);
    let ceiling = Mat4::from_translation(Vec3::new(0.0, 0.0, h))
        * Mat4::from_rotation_x(std::f32::consts::PI)
        * Mat4::from_scale(Vec3::splat(3.0));
    Scene {
        name: "floor under a ceiling".into(),
        meshes: vec![quad],
        materials: vec![Material::default()],
        instances: vec![
            MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY },
            MeshInstance { mesh: 0, material: 0, transform: ceiling },
        ],
        camera: Some(Camera::look_at(Vec3::new(0.0, -3.0, 1.0), Vec3::ZERO, 50.0, 0.1)),
        ambient: Vec3::splat(1.0),
        ..Scene::default()
    }
}

fn floor_texels(bake: &bake::Bake) -> &[f32] {
    match &bake.instances[0].ao {
        InstanceAo::Texture { uv_set: 0, texels, .. } => texels,
        other => panic!("the floor's UVs span the map once: expected a texture through TEXCOORD_0, got {other:?}"),
    }
}

fn rmse(values: &[f32], truth: f64) -> f64 {
    (values.iter().map(|&v| (f64::from(v) - truth).powi(2)).sum::<f64>() / values.len() as f64).sqrt()
}

#[test]
fn baked_ao_converges_to_h_over_d_squared_under_a_ceiling() {
    let (h, d) = (0.6f32, 1.5f64);
    let truth = (f64::from(h) / d).powi(2);
    let scene = floor_under_ceiling(h);
    let mut errors = Vec::new();
    for rays in [1u32, 4, 16, 64, 256] {
        let options = BakeOptions { rays, distance: Some(d), size: 32, ..BakeOptions::default() };
        let baked = bake::bake(&scene, &options, &mut |_, _| {});
        let texels = floor_texels(&baked);
        if rays == 1 {
            // One ray: each texel escapes or not.
            assert!(texels.iter().all(|&v| v == 0.0 || v == 1.0));
        }
        let mean = texels.iter().map(|&v| f64::from(v)).sum::<f64>() / texels.len() as f64;
        errors.push((rays, rmse(texels, truth), mean));
    }
    println!("rays, RMSE per texel, mean (truth {truth}): {errors:?}");
    for pair in errors.windows(2) {
        assert!(pair[1].1 < pair[0].1, "the error must fall as rays increase: {errors:?}");
    }
    // 1 ray is a coin with p = 0.16: RMSE sqrt(p (1 - p)) = 0.367.
    assert!((errors[0].1 - (truth * (1.0 - truth)).sqrt()).abs() < 0.05, "{errors:?}");
    assert!(errors[4].1 < 0.02 && (errors[4].2 - truth).abs() < 0.003, "{errors:?}");
}

#[test]
fn distance_zero_sees_nothing_and_the_seed_alone_decides_the_numbers() {
    let scene = floor_under_ceiling(0.6);
    let options = |seed, threads, distance| BakeOptions { rays: 8, distance: Some(distance), size: 16, seed, threads };
    let open = bake::bake(&scene, &options(0, 0, 0.0), &mut |_, _| {});
    assert!(floor_texels(&open).iter().all(|&v| v == 1.0));
    let one = bake::bake(&scene, &options(7, 1, 1.5), &mut |_, _| {});
    let two = bake::bake(&scene, &options(7, 2, 1.5), &mut |_, _| {});
    let other_seed = bake::bake(&scene, &options(8, 2, 1.5), &mut |_, _| {});
    assert_eq!(one.instances[0].ao, two.instances[0].ao, "threads must not change a value");
    assert_ne!(one.instances[0].ao, other_seed.instances[0].ao);
}

fn bake_cli(input: &Path, output: &Path, extra: &[&str]) -> String {
    let mut args = vec!["bake-ao", input.to_str().unwrap(), "-o", output.to_str().unwrap()];
    args.extend(extra);
    let out = common::blinn(&args);
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(out.status.success(), "blinn {args:?}: {}{stdout}", String::from_utf8_lossy(&out.stderr));
    stdout
}

#[test]
fn the_copy_validates_and_holds_a_texture_or_vertex_ao_as_the_uvs_allow() {
    let dir = common::scratch_dir("bake-ao-validates");
    // MultiUVTest's TEXCOORD_0 maps its cube one to one; Box has no UVs; the Duck's UVs
    // overlap (refused for the texture: vertex AO).
    for (model, expect) in [
        ("MultiUVTest", "occlusion texture 64x64 through TEXCOORD_0"),
        ("Box", "_AO on 24 vertices"),
        ("Duck", "it overlaps"),
    ] {
        let output = dir.join(format!("{model}-ao.glb"));
        let report = bake_cli(&sample(model), &output, &["--rays", "8", "--size", "64"]);
        assert!(report.contains(expect), "{model}: {report}");
        let (errors, warnings, issues) = common::gltf_validate(&output);
        assert_eq!((errors, warnings), (0, 0), "{model}: {issues}");
    }
}

#[test]
fn a_fixed_seed_gives_a_bit_identical_file_and_blinn_reads_back_what_it_baked() {
    let dir = common::scratch_dir("bake-ao-reproducible");
    let [a, b, c] = ["a", "b", "c"].map(|n| dir.join(format!("{n}.glb")));
    // The Duck: its UVs overlap, so its AO is per vertex, and it is concave enough to
    // occlude itself.
    let duck = sample("Duck");
    bake_cli(&duck, &a, &["--rays", "16", "--seed", "3", "--threads", "1"]);
    bake_cli(&duck, &b, &["--rays", "16", "--seed", "3", "--threads", "2"]);
    bake_cli(&duck, &c, &["--rays", "16", "--seed", "4"]);
    let read = |p: &Path| std::fs::read(p).unwrap();
    assert!(read(&a) == read(&b), "same seed, different threads: the files differ");
    assert!(read(&a) != read(&c), "another seed: the files are the same");
    // The file's _AO is the bake of the scene loaded from the input, value for value.
    let original = blinn::scene::gltf::load(&duck, &Default::default()).unwrap().scene;
    let options = BakeOptions { rays: 16, seed: 3, ..BakeOptions::default() };
    let baked = bake::bake(&original, &options, &mut |_, _| {});
    let InstanceAo::Vertex { values, .. } = &baked.instances[0].ao else { panic!("the Duck's UVs overlap") };
    let copy = blinn::scene::gltf::load(&a, &Default::default()).unwrap().scene;
    assert_eq!(&copy.meshes[0].ao, values);
    let occluded = values.iter().filter(|&&v| v < 1.0).count();
    assert!(values.iter().all(|&v| (0.0..=1.0).contains(&v)) && occluded > 100, "{occluded} occluded vertices");
    // And it renders, validated.
    common::render(&copy, &blinn::settings::Settings { width: 64, height: 64, ..Default::default() });
}

#[test]
fn bad_requests_exit_2_naming_the_problem_and_write_nothing() {
    let dir = common::scratch_dir("bake-ao-refusals");
    let input = sample("Box");
    let out = dir.join("out.glb");
    let cases: [(Vec<String>, &str); 5] = [
        (vec!["builtin:default".into(), "-o".into(), out.display().to_string()], "has none"),
        (vec![dir.join("missing.gltf").display().to_string(), "-o".into(), out.display().to_string()], "no such file"),
        (vec![input.display().to_string(), "-o".into(), dir.join("out.png").display().to_string()], "name it .glb"),
        (
            vec![input.display().to_string(), "-o".into(), out.display().to_string(), "--distance=-1".into()],
            "--distance",
        ),
        (
            vec![input.display().to_string(), "-o".into(), out.display().to_string(), "--rays".into(), "0".into()],
            "--rays",
        ),
    ];
    for (args, expect) in cases {
        let mut full = vec!["bake-ao"];
        full.extend(args.iter().map(String::as_str));
        let result = common::blinn(&full);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{full:?}: {stderr}");
        assert!(stderr.contains(expect), "{full:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    assert!(!out.exists() && std::fs::read_dir(&dir).unwrap().next().is_none(), "nothing written");
    // -o naming the input is refused and leaves it as it was.
    let other = common::scratch_dir("bake-ao-same-file");
    let glb = other.join("box.glb");
    bake_cli(&input, &glb, &["--rays", "1"]);
    let before = std::fs::read(&glb).unwrap();
    let result = common::blinn(&["bake-ao", glb.to_str().unwrap(), "-o", glb.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("is the input"), "{stderr}");
    assert!(std::fs::read(&glb).unwrap() == before, "the input changed");
}
