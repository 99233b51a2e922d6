//! The environment against the f64 lookup of its source (reference::environment): the
//! skybox along each pixel's view ray at a size where pixels are smaller than texels, and a
//! perfect mirror sphere averaged over 4x4 reflected rays per pixel (the renders filter over
//! each pixel's footprint, and the sphere shrinks the environment),
//! with the cube map and with `--env-map spherical`; the hard cases of the input. Bounds are
//! stated per test with the values measured when it was written.

mod common;

use blinn::plan::{FramePlan, PassKind};
use blinn::reference::environment::{pixel_average, radiance};
use blinn::reference::raycast::intersect_sphere;
use blinn::scene::environment::{self, Environment};
use blinn::scene::environment_files;
use blinn::scene::{builtin, Camera, Scene};
use blinn::settings::{EnvMap, Settings, TargetFormat};
use glam::{DVec3, Vec3};

const W: u32 = 640;
const H: u32 = 360;

/// Mean absolute error of the rendered pixels against `truth` (None: pixel left out),
/// relative to the mean of the truth, and the number of pixels compared.
fn relative_error(rgba: &[f32], truth: &[Option<DVec3>]) -> (f64, usize) {
    let (mut err, mut sum, mut n) = (0.0, 0.0, 0usize);
    for (p, t) in rgba.chunks_exact(4).zip(truth) {
        let Some(t) = t else { continue };
        let got = DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
        err += (got - *t).abs().element_sum();
        sum += t.element_sum();
        n += 1;
    }
    (err / sum.max(1e-30), n)
}

fn settings(env_map: EnvMap, camera: Option<Camera>) -> Settings {
    Settings { width: W, height: H, env_map, camera, target_format: TargetFormat::Rgba32F, ..Settings::default() }
}

/// The sky of `scene` (its meshes removed) seen by `camera`, against E(view ray) in f64.
fn sky_error(scene: &Scene, camera: Camera, env_map: EnvMap) -> f64 {
    sky_error_against(scene, scene.environment.as_ref().unwrap(), camera, env_map)
}

/// As sky_error, against the f64 lookup of `env`.
fn sky_error_against(scene: &Scene, env: &Environment, camera: Camera, env_map: EnvMap) -> f64 {
    let mut sky = scene.clone();
    sky.instances.clear();
    let frame = common::render(&sky, &settings(env_map, Some(camera)));
    // Magnified (a pixel is smaller than a texel at this size): the pixel's centre.
    let truth = pixel_average(&camera, (W, H), 1, |_, d| Some(radiance(env, d)));
    let (e, n) = relative_error(&frame.rgba, &truth);
    assert_eq!(n, (W * H) as usize);
    e
}

/// Three views of builtin:mirror's sky: the scene's own, straight up at the pole (where
/// atan2(0, 0) decides u), and toward a cube corner (1, 1, 1), where three faces meet.
fn views() -> [(&'static str, Camera); 3] {
    let up = Camera { up: Vec3::Z, ..Camera::look_at(Vec3::ZERO, Vec3::Y, 60.0, 0.1) };
    [
        ("scene view", builtin::mirror_scene().camera.unwrap()),
        ("the pole", up),
        ("a cube corner", Camera::look_at(Vec3::ZERO, Vec3::ONE, 60.0, 0.1)),
    ]
}

/// The skybox against the f64 lookup of the lat-long source, per pixel. Bounds: mean
/// relative error under 3% with the 256-texel cube (measured 1.0%, 0.03%, 0.13% in the three
/// views: the cube resamples the source once, so the checker band's edges blur by about a
/// cube texel) and under 0.2% when sampling the lat-long map itself (measured 0.05%, 0.01%,
/// 0.02%: half floats and bilinear weights).
#[test]
fn the_skybox_matches_the_source_along_every_view_ray() {
    let scene = builtin::mirror_scene();
    for (name, camera) in views() {
        let cube = sky_error(&scene, camera, EnvMap::Cube);
        let spherical = sky_error(&scene, camera, EnvMap::Spherical);
        println!("sky, {name}: cube {cube:.5}, spherical {spherical:.5}");
        assert!(cube < 0.03, "{name}: cube {cube}");
        assert!(spherical < 0.002, "{name}: spherical {spherical}");
    }
}

/// The perfect mirror (ka = kd = ks = 0, reflectivity 1, level 0) against E(reflect(d, n))
/// with n the analytic sphere's normal, over the pixels whose centre ray hits the sphere at
/// least 2% of its radius inside the silhouette (the tessellation's edge differs from the
/// sphere's). Bound: mean relative error under 3% with the cube (measured 1.6%; against
/// the pixel centres' rays alone it was 0.24% before reflections filtered over the pixel's
/// footprint, which a curved mirror needs to avoid aliasing).
#[test]
fn a_perfect_mirror_reflects_the_source() {
    let mut scene = builtin::mirror_scene();
    scene.instances.truncate(1); // the mirror, at (-2.2, 0, 0)
    scene.lights.clear();
    scene.ambient = Vec3::ZERO;
    let camera = Camera::look_at(Vec3::new(-2.2, 0.5, 3.5), Vec3::new(-2.2, 0.0, 0.0), 40.0, 0.1);
    let frame = common::render(&scene, &settings(EnvMap::Cube, Some(camera)));
    let env = scene.environment.as_ref().unwrap();
    let centre = DVec3::new(-2.2, 0.0, 0.0);
    // The sphere shrinks the environment: each pixel averages 4x4 rays, as it filters.
    let truth = pixel_average(&camera, (W, H), 4, |o, d| {
        let t = intersect_sphere(o, d, centre, 1.0)?;
        let n = (o + d * t - centre).normalize();
        // Far enough inside the silhouette: the ray meets the surface at more than a grazing
        // angle.
        (n.dot(-d) > 0.2).then(|| radiance(env, d - n * (2.0 * d.dot(n))))
    });
    let (e, n) = relative_error(&frame.rgba, &truth);
    println!("mirror: {e:.5} over {n} pixels");
    assert!(n > 2000, "{n} pixels");
    assert!(e < 0.03, "{e}");
}

/// Six faces (Yokohama3) used as they are: the skybox against the f64 lookup of the faces.
/// Bound: mean relative error under 0.5% in all three views (measured 0.02%, 0.03%, 0.04%);
/// with two faces swapped it is over 5%.
#[test]
fn six_faces_are_used_in_vulkan_s_order() {
    let (env, warning) = environment_files::load(std::path::Path::new("assets/cubemaps/Yokohama3")).unwrap();
    assert!(warning.is_none());
    let scene = Scene { name: "Yokohama3".into(), environment: Some(env), ..Scene::default() };
    for (name, camera) in views() {
        let e = sky_error(&scene, camera, EnvMap::Cube);
        println!("Yokohama3, {name}: {e:.5}");
        assert!(e < 0.005, "{name}: {e}");
    }
    // Swapping two faces breaks it: the test can fail.
    let mut swapped = scene.clone();
    if let Some(Environment { source: environment::EnvSource::Faces { faces, .. }, .. }) = &mut swapped.environment {
        faces.swap(4, 5); // +Z and -Z: the first view looks down -Z
    }
    let original = scene.environment.as_ref().unwrap();
    assert!(sky_error_against(&swapped, original, views()[0].1, EnvMap::Cube) > 0.05);
}

/// Hard case: 1x1 faces. Every texel lies on a face's edge, so the GPU's seamless filtering
/// blends neighbouring faces everywhere except at the faces' centres: the sky is validated,
/// finite, within the faces' colours, and looking down each axis shows that face's colour
/// (within 1e-3: half floats).
#[test]
fn one_texel_faces_render() {
    let colours: Vec<[f32; 3]> = (0..6).map(|i| [i as f32 * 0.15 + 0.05, 0.5 - i as f32 * 0.05, 0.2]).collect();
    let (env, _) = Environment::faces("1x1", 1, colours.iter().map(|c| vec![*c]).collect()).unwrap();
    let scene = Scene { name: "1x1 faces".into(), environment: Some(env), ..Scene::default() };
    let axes = [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z];
    for (face, axis) in axes.into_iter().enumerate() {
        let up = if axis.y.abs() > 0.5 { Vec3::Z } else { Vec3::Y };
        let camera = Camera { up, ..Camera::look_at(Vec3::ZERO, axis, 60.0, 0.1) };
        // An odd size puts a pixel centre exactly on the axis.
        let s = Settings { width: 33, height: 33, ..settings(EnvMap::Cube, Some(camera)) };
        let frame = common::render(&scene, &s);
        for p in frame.rgba.chunks_exact(4) {
            for k in 0..3 {
                let (lo, hi) = colours.iter().fold((f32::MAX, f32::MIN), |(lo, hi), c| (lo.min(c[k]), hi.max(c[k])));
                assert!(p[k] >= lo - 1e-3 && p[k] <= hi + 1e-3, "face {face}: {p:?}");
            }
        }
        let centre = &frame.rgba[(16 * 33 + 16) * 4..][..3];
        for k in 0..3 {
            assert!((centre[k] - colours[face][k]).abs() < 1e-3, "face {face}: {centre:?} vs {:?}", colours[face]);
        }
    }
}

/// Hard cases of the input file: NaN, Inf and negative texels are repaired and counted in one
/// warning (the render is finite and validated); an image that is not 2:1 is refused with
/// exit code 2, naming the file. `--env-map spherical` with six faces reads the lat-long map
/// made from them.
#[test]
fn broken_and_misshapen_inputs_are_handled() {
    let dir = common::scratch_dir("env-inputs");
    let (w, h) = (64u32, 32u32);
    let mut pixels: Vec<f32> = (0..w * h).flat_map(|_| [0.5, 0.6, 0.7, 1.0]).collect();
    pixels[0] = f32::NAN;
    pixels[5] = f32::INFINITY;
    pixels[10] = -3.0;
    let broken = dir.join("broken.exr");
    image::Rgba32FImage::from_raw(w, h, pixels.clone()).unwrap().save(&broken).unwrap();
    let out = dir.join("out.exr");
    let run = common::blinn(&[
        "render",
        "builtin:sphere",
        "--shadows",
        "off",
        "--width",
        "32",
        "--height",
        "18",
        "--env",
        broken.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert_eq!(stderr.matches("1 NaN, 1 infinite and 1 negative").count(), 1, "{stderr}");
    let rendered = image::open(&out).unwrap().to_rgba32f();
    common::assert_all_finite(rendered.as_raw(), "render with a repaired environment");

    let wide = dir.join("wide.exr");
    image::Rgba32FImage::from_raw(w, w, vec![1.0; (w * w * 4) as usize]).unwrap().save(&wide).unwrap();
    let run = common::blinn(&["render", "--env", wide.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("wide.exr") && stderr.contains("must be 2:1"), "{stderr}");

    let faces_png = dir.join("faces.png");
    let run = common::blinn(&[
        "render",
        "builtin:mirror",
        "--width",
        "32",
        "--height",
        "18",
        "--env",
        "assets/cubemaps/Yokohama3",
        "--env-map",
        "spherical",
        "-o",
        faces_png.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
}

/// Without an environment, the plan has no environment or skybox pass and says why; with
/// one, the environment's passes run once (plan.once: the lat-long map's chain, the
/// conversion into the cube and the cube's chain) and the skybox every frame, after the
/// forward pass (before it where a material blends), and those are the passes recorded.
#[test]
fn the_environment_runs_only_when_the_scene_has_one() {
    let plain = builtin::sphere_scene();
    let plan = FramePlan::build(&plain, &Settings::default(), &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
    assert!(plan.once.is_empty());
    assert!(!plan.has(PassKind::Skybox));
    assert!(plan.skipped.iter().any(|s| s.effect == "environment"), "{:?}", plan.skipped);
    let mirror = builtin::mirror_scene();
    let s = settings(EnvMap::Cube, None);
    let plan = FramePlan::build(&mirror, &s, &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
    let env_once = [
        PassKind::Mips(blinn::plan::MipTarget::EnvLatLong),
        PassKind::Environment,
        PassKind::Mips(blinn::plan::MipTarget::EnvCube),
    ];
    assert_eq!(plan.once.iter().map(|p| p.kind).collect::<Vec<_>>(), env_once);
    let frame = common::render(&mirror, &s);
    assert_eq!(frame.recorded, [PassKind::Forward, PassKind::Skybox]);
    assert_eq!(frame.recorded, plan.passes.iter().map(|p| p.kind).collect::<Vec<_>>());
    // A blended material, even one out of sight (behind the camera), puts the sky first;
    // the picture is the same either way, to the last bit.
    let mut blended = mirror.clone();
    let mut glass = blended.materials[0].clone();
    glass.alpha_mode = blinn::scene::AlphaMode::Blend;
    blended.materials.push(glass);
    let behind =
        blended.camera_or_default().eye + (blended.camera_or_default().eye - blended.camera_or_default().target);
    blended.instances.push(blinn::scene::MeshInstance {
        mesh: 0,
        material: blended.materials.len() - 1,
        transform: glam::Mat4::from_scale_rotation_translation(glam::Vec3::splat(0.01), glam::Quat::IDENTITY, behind),
    });
    let first = common::render(&blended, &s);
    assert_eq!(first.recorded, [PassKind::Skybox, PassKind::Forward]);
    let differing = frame.rgba.iter().zip(&first.rgba).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "values that differ between the sky drawn first and after");
}

/// The mirror sphere's pixels (its centre ray hits it well inside the silhouette), as RGB.
fn sphere_pixels(rgba: &[f32], camera: &Camera, size: (u32, u32)) -> Vec<(u32, u32, DVec3)> {
    let centre = DVec3::new(-2.2, 0.0, 0.0);
    (0..size.1)
        .flat_map(|y| (0..size.0).map(move |x| (x, y)))
        .filter_map(|(x, y)| {
            let (o, d) = blinn::reference::raycast::pixel_ray(camera, size.0, size.1, x, y);
            let t = intersect_sphere(o, d, centre, 1.0)?;
            let n = (o + d * t - centre).normalize();
            let p = &rgba[((y * size.0 + x) * 4) as usize..][..3];
            (n.dot(-d) > 0.3).then(|| (x, y, DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]))))
        })
        .collect()
}

fn mirror_alone(material: blinn::scene::Material) -> (Scene, Camera) {
    let mut scene = builtin::mirror_scene();
    scene.instances.truncate(1);
    scene.materials[0] = material;
    scene.lights.clear();
    scene.ambient = Vec3::ZERO;
    // A narrow view: the sphere fills it, so each pixel's footprint stays small.
    (scene, Camera::look_at(Vec3::new(-2.2, 0.5, 3.5), Vec3::new(-2.2, 0.0, 0.0), 18.0, 0.1))
}

/// Rougher materials read blurrier levels (lod = log2(4 N / (pi sqrt(p)))): the gradient
/// energy of the reflection (mean squared difference between horizontal neighbours; total
/// variation would not do, a blurred step has the same) falls with the shininess, from the
/// mirror (p = 1e7) to p = 1000 and p = 30, each at least 20% below the one before
/// (measured 4.2e-3, 7.3e-4, 6.6e-5).
#[test]
fn rougher_reflections_are_blurrier() {
    let size = (480, 270);
    let mut variation = Vec::new();
    for p in [1e7, 1e3, 30.0] {
        let mut m = blinn::scene::Material::blinn_phong("m", Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, p);
        m.reflectivity = Some(Vec3::ONE);
        let (scene, camera) = mirror_alone(m);
        let s = Settings { width: size.0, height: size.1, ..settings(EnvMap::Cube, Some(camera)) };
        let frame = common::render(&scene, &s);
        let pixels = sphere_pixels(&frame.rgba, &camera, size);
        let at: std::collections::HashMap<(u32, u32), DVec3> = pixels.iter().map(|&(x, y, c)| ((x, y), c)).collect();
        let tv: f64 =
            pixels.iter().filter_map(|&(x, y, c)| at.get(&(x + 1, y)).map(|r| (*r - c).length_squared())).sum::<f64>()
                / pixels.len() as f64;
        variation.push(tv);
    }
    println!("gradient energy per pixel: {variation:?}");
    assert!(variation[1] < 0.8 * variation[0] && variation[2] < 0.8 * variation[1], "{variation:?}");
}

/// Metallic-roughness materials reflect with ks = mix(0.04, base, metallic): a polished
/// white metal sphere under the sky is brighter with the environment than without it, by
/// more than 0.165 in mean radiance (measured 0.43 against 0: the test has no lights).
#[test]
fn metallic_roughness_materials_derive_their_reflectivity() {
    let mut m = blinn::scene::Material::blinn_phong("metal", Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 1.0);
    m.metal_rough = Some(blinn::scene::material::MetalRough { metallic: 1.0, roughness: 0.05, texture: None });
    m.base_color = glam::Vec4::ONE;
    let (scene, camera) = mirror_alone(m);
    let size = (160, 90);
    let s = Settings { width: size.0, height: size.1, ..settings(EnvMap::Cube, Some(camera)) };
    let lit = sphere_pixels(&common::render(&scene, &s).rgba, &camera, size);
    let mut dark_scene = scene.clone();
    dark_scene.environment = None;
    let dark = sphere_pixels(&common::render(&dark_scene, &s).rgba, &camera, size);
    let mean = |p: &[(u32, u32, DVec3)]| p.iter().map(|(_, _, c)| c.element_sum() / 3.0).sum::<f64>() / p.len() as f64;
    let (with, without) = (mean(&lit), mean(&dark));
    println!("metal sphere: {with} with the environment, {without} without");
    assert!(with - without > 0.33 * 0.5, "{with} vs {without}");
}

/// A glTF scene names its environment in `scenes[i].extras.blinn.environment`, relative to
/// the file; a value that is not a path is refused naming the scene, exit code 2.
#[test]
fn a_gltf_scene_brings_its_own_environment() {
    let dir = common::scratch_dir("env-gltf");
    let sky: Vec<f32> = (0..16 * 8).flat_map(|_| [0.2, 0.4, 0.8, 1.0]).collect();
    image::Rgba32FImage::from_raw(16, 8, sky).unwrap().save(dir.join("sky.exr")).unwrap();
    let gltf = |environment: &str| {
        format!(
            r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[],"extras":{{"blinn":{{"environment":{environment}}}}}}}]}}"#
        )
    };
    let file = dir.join("scene.gltf");
    std::fs::write(&file, gltf("\"sky.exr\"")).unwrap();
    let loaded = blinn::scene::gltf::load(&file, &Default::default()).unwrap();
    let env = loaded.scene.environment.expect("the scene's environment");
    assert!(matches!(env.source, environment::EnvSource::LatLong { width: 16, height: 8, .. }));
    std::fs::write(&file, gltf("42")).unwrap();
    let out = dir.join("out.png");
    let run = common::blinn(&["render", file.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("scenes[0]") && stderr.contains("extras.blinn.environment"), "{stderr}");
}

/// Textured scenes read the environment from the lat-long map (forward_lat_long.frag: with
/// a cube sampler beside the dynamically indexed texture array, lavapipe's LLVM crashed).
/// DamagedHelmet, metallic-roughness with textures, under the garden: validated, finite,
/// and its metal reflects: brighter than without the environment, by more than 0.1 in mean
/// over the helmet's pixels, bound 0.1 (measured 0.22).
#[test]
fn textured_scenes_reflect_the_environment() {
    use blinn::scene::gltf::{load, LoadOptions};
    let path = std::path::Path::new("assets/gltf-samples/DamagedHelmet/glTF/DamagedHelmet.gltf");
    let mut helmet = load(path, &LoadOptions::default()).unwrap().scene;
    // Without any environment: the import gives this metal the neutral studio.
    assert!(helmet.environment.take().is_some_and(|e| e.added_because.is_some()));
    let (garden, _) = environment_files::load(std::path::Path::new("assets/env/chinese_garden_1k.hdr")).unwrap();
    let s = Settings { width: 96, height: 96, target_format: TargetFormat::Rgba32F, ..Settings::default() };
    let without = common::render(&helmet, &s);
    let mut lit = helmet.clone();
    lit.environment = Some(garden);
    let with = common::render(&lit, &s);
    // The helmet's pixels: those the render without an environment covers (alpha 1).
    let (mut sum_with, mut sum_without, mut n) = (0.0, 0.0, 0);
    for (a, b) in with.rgba.chunks_exact(4).zip(without.rgba.chunks_exact(4)) {
        if b[3] > 0.5 {
            sum_with += f64::from(a[0] + a[1] + a[2]) / 3.0;
            sum_without += f64::from(b[0] + b[1] + b[2]) / 3.0;
            n += 1;
        }
    }
    let gain = (sum_with - sum_without) / n as f64;
    println!("helmet: {n} pixels, mean gain {gain}");
    assert!(n > 1000 && gain > 0.1, "{n} pixels, gain {gain}");
}
