//! Bump mapping as the notes derive it, against the f64 bump normal of an analytic height
//! field (reference::bump): `--debug normals` shows the shading normal the forward pass
//! lights with, read back as float and compared per pixel with the exact normal at the
//! pixel's ray hit. Also the hard cases: a flat field, a 1x1 map, scale 0 and 1e3, UV
//! triangles of zero area, mirrored UVs.

mod common;

use blinn::reference::bump::bump_normal;
use blinn::reference::raycast::pixel_ray;
use blinn::scene::gltf::packed::PackedGltf;
use blinn::scene::material::{HeightDifference, HeightMap, HeightMode};
use blinn::scene::texture::{ImageData, SamplerDesc, Texture, TextureRef};
use blinn::scene::{shapes, Camera, Material, MeshInstance, Scene};
use blinn::settings::{DebugView, Settings, Shading, ShadowFilter};
use glam::{DVec3, Mat4, Vec3};
use std::f64::consts::TAU;

/// The analytic field h(u, v) = 0.5 + 0.4 sin(2 pi 2 u) sin(2 pi 1.5 v) (in 0.1..0.9) and its
/// derivatives by u and v.
fn field(u: f64, v: f64) -> (f64, f64, f64) {
    let (a, fu, fv) = (0.4, 2.0, 1.5);
    let h = 0.5 + a * (TAU * fu * u).sin() * (TAU * fv * v).sin();
    let h_u = a * TAU * fu * (TAU * fu * u).cos() * (TAU * fv * v).sin();
    let h_v = a * TAU * fv * (TAU * fu * u).sin() * (TAU * fv * v).cos();
    (h, h_u, h_v)
}

/// The field sampled at texel centres into the red channel, 8 bits.
fn height_image(side: u32, f: impl Fn(f64, f64) -> f64) -> ImageData {
    let rgba8 = (0..side * side)
        .flat_map(|i| {
            let (x, y) = (i % side, i / side);
            let h = f((f64::from(x) + 0.5) / f64::from(side), (f64::from(y) + 0.5) / f64::from(side));
            let r = (h.clamp(0.0, 1.0) * 255.0).round() as u8;
            [r, r, r, 255]
        })
        .collect();
    ImageData::new("height", side, side, rgba8)
}

/// builtin's 2x2 ground plane (u along +X, v along +Z) with the height map, seen from above
/// at an angle.
fn plane_scene(image: ImageData, scale: f32, difference: HeightDifference) -> Scene {
    let height = HeightMap { texture: TextureRef::new(0, 0), scale, mode: HeightMode::Bump, difference };
    let material = Material {
        height: Some(height),
        ..Material::blinn_phong("bumped", Vec3::splat(0.1), Vec3::splat(0.7), Vec3::splat(0.2), 32.0)
    };
    Scene {
        name: "bumped plane".into(),
        meshes: vec![shapes::ground_plane("plane", 2.0, 1)],
        materials: vec![material],
        images: vec![image],
        textures: vec![Texture { name: "height".into(), image: 0, srgb: false, sampler: SamplerDesc::default() }],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
        camera: Some(Camera::look_at(Vec3::new(0.0, 2.2, 1.4), Vec3::ZERO, 50.0, 0.1)),
        ..Scene::default()
    }
}

const SIZE: u32 = 128;

fn settings(debug: DebugView) -> Settings {
    Settings { width: SIZE, height: SIZE, debug, shadows: ShadowFilter::Off, ..Settings::default() }
}

/// The normal `--debug normals` shows at each pixel (decoded from n * 0.5 + 0.5).
fn shown_normals(scene: &Scene, debug: DebugView) -> Vec<DVec3> {
    let frame = common::render(scene, &settings(debug));
    frame.rgba.chunks_exact(4).map(|p| DVec3::new(p[0].into(), p[1].into(), p[2].into()) * 2.0 - 1.0).collect()
}

/// Angles in degrees between the shown normals and the f64 bump normal, over the pixels whose
/// centre ray hits the plane at least 0.05 from its edge.
fn angle_errors(scene: &Scene, shown: &[DVec3], c: f64) -> Vec<f64> {
    angle_errors_at(scene, shown, c, 0.0)
}

/// angle_errors with the plane at height y0 (where displacement moved it).
fn angle_errors_at(scene: &Scene, shown: &[DVec3], c: f64, y0: f64) -> Vec<f64> {
    let camera = scene.camera.unwrap();
    let mut errors = Vec::new();
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (origin, dir) = pixel_ray(&camera, SIZE, SIZE, x, y);
            let t = (y0 - origin.y) / dir.y;
            let hit = origin + dir * t;
            if t.is_nan() || t <= 0.0 || hit.x.abs() > 0.95 || hit.z.abs() > 0.95 {
                continue;
            }
            let (u, v) = ((hit.x + 1.0) / 2.0, (hit.z + 1.0) / 2.0);
            let (_, h_u, h_v) = field(u, v);
            let want = bump_normal(DVec3::X * 2.0, DVec3::Z * 2.0, DVec3::Y, c, h_u, h_v);
            let got = shown[(y * SIZE + x) as usize].normalize();
            errors.push(got.dot(want).clamp(-1.0, 1.0).acos().to_degrees());
        }
    }
    errors
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// The shading normal of a bump-mapped plane against the f64 bump normal of the analytic
/// field, forward and central differences. The bumped normals tilt up to 7 degrees from the
/// plane's (4.3 on average). Differences of an 8-bit, bilinearly filtered map one texel of
/// the footprint's level apart measured a mean of 0.44 degrees (max 1.49) forward and 0.20
/// (max 0.78) central on llvmpipe; the bound is mean 0.6, max 2.5 degrees, and the central
/// difference, second order, must beat the forward one.
#[test]
fn bump_mapped_normals_match_the_f64_bump_normal() {
    let c = 0.05;
    let mut means = Vec::new();
    for difference in [HeightDifference::Forward, HeightDifference::Central] {
        let scene = plane_scene(height_image(256, |u, v| field(u, v).0), c as f32, difference);
        let shown = shown_normals(&scene, DebugView::Normals);
        let errors = angle_errors(&scene, &shown, c);
        assert!(errors.len() > 5000, "{} pixels on the plane", errors.len());
        let (mean_error, worst) = (mean(&errors), errors.iter().copied().fold(0.0, f64::max));
        let tilt = mean(&angle_errors(&scene, &vec![DVec3::Y; shown.len()], c));
        println!("{difference:?}: mean {mean_error:.3} deg, max {worst:.3} deg over {} pixels; the flat normal is off by {tilt:.2} deg on average", errors.len());
        assert!(mean_error < 0.6 && worst < 2.5, "{difference:?}: mean {mean_error} deg, max {worst} deg");
        assert!(tilt > 5.0 * mean_error, "the test must be able to tell a bump from none");
        means.push(mean_error);
    }
    assert!(means[1] < means[0], "central {} deg should beat forward {} deg", means[1], means[0]);
}

/// Hard cases give the geometric normal exactly, and stay finite: a constant field (zero
/// gradient), a 1x1 map, scale 0, UV triangles of zero area (no UV frame); scale 1e3 is
/// finite and unit. Mirrored UVs (u running along -X, tangent w = -1) still match f64.
#[test]
fn hard_cases_of_bump_mapping() {
    let geometric = shown_normals(
        &plane_scene(height_image(4, |_, _| 0.5), 0.05, HeightDifference::Forward),
        DebugView::NormalsGeometric,
    );
    let cases: [(&str, Scene); 3] = [
        ("constant field", plane_scene(height_image(64, |_, _| 0.7), 0.05, HeightDifference::Forward)),
        ("1x1 map", plane_scene(height_image(1, |_, _| 0.3), 0.05, HeightDifference::Central)),
        ("scale 0", plane_scene(height_image(256, |u, v| field(u, v).0), 0.0, HeightDifference::Forward)),
    ];
    for (what, scene) in cases {
        let shown = shown_normals(&scene, DebugView::Normals);
        assert_eq!(shown, geometric, "{what}: the bumped normal must be the geometric one");
    }
    // Every UV the same: no frame, so no bump.
    let mut collapsed = plane_scene(height_image(256, |u, v| field(u, v).0), 0.05, HeightDifference::Forward);
    collapsed.meshes[0].uv0.iter_mut().for_each(|uv| *uv = glam::Vec2::splat(0.3));
    assert_eq!(shown_normals(&collapsed, DebugView::Normals), geometric, "zero-area UV triangles");

    let steep = plane_scene(height_image(256, |u, v| field(u, v).0), 1e3, HeightDifference::Forward);
    for (n, g) in shown_normals(&steep, DebugView::Normals).iter().zip(&geometric) {
        // On the plane (where the geometric normal is +Y) a unit normal; the background as it was.
        let on_plane = (*g - DVec3::Y).length() < 1e-3;
        assert!(if on_plane { (n.length() - 1.0).abs() < 0.02 } else { n == g }, "scale 1e3: {n}");
    }

    let c = 0.05;
    let mut mirrored = plane_scene(height_image(256, |u, v| field(1.0 - u, v).0), c as f32, HeightDifference::Central);
    let mesh = &mut mirrored.meshes[0];
    mesh.uv0.iter_mut().for_each(|uv| uv.x = 1.0 - uv.x);
    mesh.tangents = blinn::scene::tangents::generate_tangents(&mesh.positions, &mesh.normals, &mesh.uv0, &mesh.indices);
    assert!(mesh.tangents.iter().all(|t| t.w == 1.0 || t.w == -1.0));
    assert_ne!(mesh.tangents[0].w, shapes::ground_plane("p", 2.0, 1).tangents[0].w, "the mirror flips w");
    let shown = shown_normals(&mirrored, DebugView::Normals);
    // The texture is mirrored too, so the field on the plane is the same one.
    let errors = angle_errors(&mirrored, &shown, c);
    assert!(mean(&errors) < 0.5, "mirrored UVs: mean {} deg", mean(&errors));
}

/// A height map costs only where it is used: the plan's forward pipeline has the bump map
/// feature with Phong shading, and none without a height map or under Gouraud (which has
/// no per-pixel normal to bump).
#[test]
fn bump_mapping_is_planned_only_where_it_shades() {
    use blinn::plan::{DeviceLimits, FramePlan};
    let bumped = plane_scene(height_image(64, |u, v| field(u, v).0), 0.05, HeightDifference::Forward);
    let names = |scene: &Scene, shading: Shading| {
        let settings = Settings { shading, ..settings(DebugView::None) };
        let plan = FramePlan::build(scene, &settings, &DeviceLimits::UNLIMITED).unwrap();
        plan.variants.iter().map(|v| v.name(shading)).collect::<Vec<_>>().join("; ")
    };
    assert!(names(&bumped, Shading::Phong).contains("bump map"), "{}", names(&bumped, Shading::Phong));
    assert!(!names(&bumped, Shading::Gouraud).contains("bump map"));
    let mut plain = bumped.clone();
    plain.materials[0].height = None;
    assert!(!names(&plain, Shading::Phong).contains("bump map"));
}

/// The unit sphere's parametrisation as shapes::uv_sphere lays out its UVs: u = phi / 2 pi
/// around from +Z towards +X, v = theta / pi from +Y. Returns (P_u, P_v) at a point of it.
fn sphere_frame(p: DVec3) -> (DVec3, DVec3, f64, f64) {
    let theta = p.y.clamp(-1.0, 1.0).acos();
    let phi = p.x.atan2(p.z).rem_euclid(TAU);
    let p_u = TAU * DVec3::new(theta.sin() * phi.cos(), 0.0, -theta.sin() * phi.sin());
    let p_v = std::f64::consts::PI * DVec3::new(theta.cos() * phi.sin(), -theta.sin(), theta.cos() * phi.cos());
    (p_u, p_v, phi / TAU, theta / std::f64::consts::PI)
}

/// A 128x64 UV sphere with one material, seen from +Z (the UV seam, u = 0, runs down the
/// middle of the view).
fn sphere_scene(image: ImageData, material: Material) -> Scene {
    Scene {
        name: "sphere".into(),
        meshes: vec![shapes::uv_sphere("sphere", 128, 64)],
        materials: vec![material],
        images: vec![image],
        textures: vec![Texture { name: "map".into(), image: 0, srgb: false, sampler: SamplerDesc::default() }],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
        camera: Some(Camera::look_at(Vec3::new(0.0, 0.0, 3.2), Vec3::ZERO, 45.0, 0.1)),
        ..Scene::default()
    }
}

/// Angle errors over the sphere's pixels away from the poles (|y| < 0.8) and the silhouette
/// (n.v > 0.3), against `want(hit)`.
fn sphere_errors(scene: &Scene, shown: &[DVec3], want: impl Fn(DVec3) -> DVec3) -> Vec<f64> {
    let camera = scene.camera.unwrap();
    let mut errors = Vec::new();
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (origin, dir) = pixel_ray(&camera, SIZE, SIZE, x, y);
            let Some(t) = blinn::reference::raycast::intersect_sphere(origin, dir, DVec3::ZERO, 1.0) else { continue };
            let hit = origin + dir * t;
            if hit.y.abs() > 0.8 || hit.dot(-dir) < 0.3 {
                continue;
            }
            let got = shown[(y * SIZE + x) as usize].normalize();
            errors.push(got.dot(want(hit)).clamp(-1.0, 1.0).acos().to_degrees());
        }
    }
    errors
}

/// The f64 bump normal of the field at a point of the unit sphere.
fn sphere_bump(hit: DVec3, c: f64) -> DVec3 {
    let (p_u, p_v, u, v) = sphere_frame(hit);
    let (_, h_u, h_v) = field(u, v);
    bump_normal(p_u, p_v, hit, c, h_u, h_v)
}

/// Bump mapping on a sphere, where |dP/du| shrinks towards the poles and the UV seam runs
/// through the view, against the f64 bump normal (central differences, c = 0.02, a 512x512
/// map). Measured on llvmpipe: mean 0.080, max 0.252 degrees against 0.80 unbumped; the
/// bound is about twice that, mean 0.2 and max 0.8.
#[test]
fn bump_mapping_on_a_sphere_matches_f64() {
    let c = 0.02;
    let height = HeightMap {
        texture: TextureRef::new(0, 0),
        scale: c as f32,
        mode: HeightMode::Bump,
        difference: HeightDifference::Central,
    };
    let material = Material {
        height: Some(height),
        ..Material::blinn_phong("bumped", Vec3::splat(0.1), Vec3::splat(0.7), Vec3::splat(0.2), 32.0)
    };
    let scene = sphere_scene(height_image(512, |u, v| field(u, v).0), material);
    let shown = shown_normals(&scene, DebugView::Normals);
    let errors = sphere_errors(&scene, &shown, |hit| sphere_bump(hit, c));
    let tilt =
        mean(&sphere_errors(&scene, &shown_normals(&scene, DebugView::NormalsGeometric), |hit| sphere_bump(hit, c)));
    let (mean_error, worst) = (mean(&errors), errors.iter().copied().fold(0.0, f64::max));
    println!(
        "sphere: mean {mean_error:.3} deg, max {worst:.3} deg over {} pixels; unbumped {tilt:.2} deg",
        errors.len()
    );
    assert!(errors.len() > 4000, "{} pixels", errors.len());
    assert!(mean_error < 0.2 && worst < 0.8, "sphere: mean {mean_error} deg, max {worst} deg");
    assert!(tilt > 5.0 * mean_error, "the test must be able to tell a bump from none");
}

/// A normal map that encodes the field's bump normal in glTF tangent space (+X along u, +Y
/// image up, that is along decreasing v), on the plane, on the plane with mirrored UVs and
/// on the sphere across its seam, shows the f64 normal of the field: the normal-map TBN
/// checked by numbers, not by eye. The 8-bit, filtered normal map leaves, on llvmpipe, mean
/// 0.23 degrees (max 0.68) on the plane, 0.23 mirrored and 0.18 (max 0.42) on the sphere;
/// the bound is mean 0.4 and max 1.2.
#[test]
fn normal_maps_match_the_f64_normal_they_encode() {
    let c = 0.05;
    let encode = |t: DVec3| {
        let t = t.normalize();
        [t.x, t.y, t.z].map(|x| ((x * 0.5 + 0.5) * 255.0).round() as u8)
    };
    let normal_image = |side: u32, tangent_normal: &dyn Fn(f64, f64) -> DVec3| {
        let rgba8 = (0..side * side)
            .flat_map(|i| {
                let (u, v) =
                    ((f64::from(i % side) + 0.5) / f64::from(side), (f64::from(i / side) + 0.5) / f64::from(side));
                let [r, g, b] = encode(tangent_normal(u, v));
                [r, g, b, 255]
            })
            .collect();
        ImageData::new("normals", side, side, rgba8)
    };
    let mapped = |name: &str| Material {
        normal_texture: Some(TextureRef::new(0, 0)),
        ..Material::blinn_phong(name, Vec3::splat(0.1), Vec3::splat(0.7), Vec3::splat(0.2), 32.0)
    };
    // On the plane |P_u| = |P_v| = 2.
    let plane_field = |u: f64, v: f64| {
        let (_, h_u, h_v) = field(u, v);
        DVec3::new(-c * h_u / 2.0, c * h_v / 2.0, 1.0)
    };
    let mut plane = plane_scene(normal_image(256, &plane_field), 0.0, HeightDifference::Forward);
    plane.materials = vec![mapped("normal-mapped plane")];
    let errors = angle_errors(&plane, &shown_normals(&plane, DebugView::Normals), c);
    println!("plane: mean {:.3} deg, max {:.3} deg", mean(&errors), errors.iter().copied().fold(0.0, f64::max));
    assert!(mean(&errors) < 0.4 && errors.iter().all(|&e| e < 1.2), "plane: mean {} deg", mean(&errors));

    // Mirrored UVs: u runs along -X, the tangent flips (w = -1), and the map is mirrored too.
    let mut mirrored = plane.clone();
    mirrored.images = vec![normal_image(256, &|u, v| {
        let t = plane_field(1.0 - u, v);
        DVec3::new(-t.x, t.y, t.z)
    })];
    let mesh = &mut mirrored.meshes[0];
    mesh.uv0.iter_mut().for_each(|uv| uv.x = 1.0 - uv.x);
    mesh.tangents = blinn::scene::tangents::generate_tangents(&mesh.positions, &mesh.normals, &mesh.uv0, &mesh.indices);
    let errors = angle_errors(&mirrored, &shown_normals(&mirrored, DebugView::Normals), c);
    println!("mirrored plane: mean {:.3} deg", mean(&errors));
    assert!(mean(&errors) < 0.4, "mirrored UVs: mean {} deg", mean(&errors));

    // The sphere: |P_u| = 2 pi sin(theta), |P_v| = pi.
    let c = 0.02;
    let sphere_field = |u: f64, v: f64| {
        let (_, h_u, h_v) = field(u, v);
        let sin_theta = (std::f64::consts::PI * v).sin().max(1e-3);
        DVec3::new(-c * h_u / (TAU * sin_theta), c * h_v / std::f64::consts::PI, 1.0)
    };
    let scene = sphere_scene(normal_image(512, &sphere_field), mapped("normal-mapped sphere"));
    let errors = sphere_errors(&scene, &shown_normals(&scene, DebugView::Normals), |hit| sphere_bump(hit, c));
    let (mean_error, worst) = (mean(&errors), errors.iter().copied().fold(0.0, f64::max));
    println!("sphere: mean {mean_error:.3} deg, max {worst:.3} deg over {} pixels", errors.len());
    assert!(mean_error < 0.4 && worst < 1.2, "sphere: mean {mean_error} deg, max {worst} deg");
}

/// builtin:bumps: `--bump off` takes the bump away from the left pair only (the right pair
/// is displaced, which `--bump off` leaves as it is); the planned forward pipelines lose
/// their bump code with it.
#[test]
fn builtin_bumps_bumps_its_left_pair_and_bump_off_removes_it() {
    use blinn::settings::BumpOverride;
    let (w, h) = (160u32, 90u32);
    let render = |bump: BumpOverride| {
        let mut scene = blinn::scene::builtin::load("bumps").unwrap();
        blinn::plan::features::apply_bump(bump, &mut scene.materials);
        let settings = Settings { width: w, height: h, ..Settings::default() };
        let plan = blinn::plan::FramePlan::build(&scene, &settings, &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
        let bumped = plan.variants.iter().any(|v| v.features.bump_map);
        (common::render(&scene, &settings).rgba, bumped)
    };
    let (with, planned) = render(BumpOverride::Material);
    let (without, planned_off) = render(BumpOverride::Off);
    assert!(planned && !planned_off, "the bump code is planned only while some material bumps");
    let half_difference = |left: bool| {
        let mut sum = 0.0f64;
        for y in 0..h {
            for x in 0..w {
                if (x < w / 2) == left {
                    let i = ((y * w + x) * 4) as usize;
                    sum += (0..3).map(|c| f64::from((with[i + c] - without[i + c]).abs())).sum::<f64>();
                }
            }
        }
        sum / f64::from(w * h / 2)
    };
    let (left, right) = (half_difference(true), half_difference(false));
    println!("mean channel difference with and without bump: left {left:.4}, right {right:.6}");
    assert!(left > 0.01, "the left pair must change: {left}");
    assert!(right < 1e-6, "the right pair must not: {right}");
}

/// "both" bumps the shading normal per pixel on top of the displaced geometry, which keeps
/// the detail finer than the tessellation: on the two-triangle plane at level 1, displacement
/// alone has only the four corners' normals to interpolate, and shades the plane nearly flat;
/// both shows the f64 bump normal as bump mapping does. The field is 0.5 at the corners, so
/// the displaced quad lies at y = c / 2, where the reference rays meet it. Measured on
/// llvmpipe: mean 4.3 degrees displaced, 0.45 with both; the bounds are those of bump mapping
/// (mean 0.6) and five times that for displacement alone.
#[test]
fn both_keeps_the_detail_finer_than_the_tessellation() {
    use blinn::settings::Tessellation;
    let c = 0.05;
    let shaded = |mode: HeightMode| {
        let mut scene = plane_scene(height_image(256, |u, v| field(u, v).0), c as f32, HeightDifference::Forward);
        scene.materials[0].height.as_mut().unwrap().mode = mode;
        let settings = Settings { tessellation: Tessellation::Level(1), ..settings(DebugView::Normals) };
        let frame = common::render(&scene, &settings);
        let shown: Vec<DVec3> =
            frame.rgba.chunks_exact(4).map(|p| DVec3::new(p[0].into(), p[1].into(), p[2].into()) * 2.0 - 1.0).collect();
        mean(&angle_errors_at(&scene, &shown, c, c * 0.5))
    };
    let (displaced, both) = (shaded(HeightMode::Displacement), shaded(HeightMode::Both));
    println!("level 1: mean {displaced:.3} deg displaced, {both:.3} deg both");
    assert!(both < 0.6, "both: mean {both} deg");
    assert!(displaced > 5.0 * 0.6, "displacement alone at level 1 should miss the detail: {displaced} deg");
}

/// `plane_scene`'s plane and height map as a .glb: POSITION, NORMAL and TEXCOORD_0 but no
/// TANGENT, the map a PNG in the binary chunk, the height in `extras.blinn_phong.height`
/// with `mode`; valid by the Khronos glTF-Validator.
fn plane_glb_without_tangents(image: &ImageData, c: f32, mode: &str) -> Vec<u8> {
    let plane = shapes::ground_plane("plane", 2.0, 1);
    let floats = |v: &[f32]| v.iter().flat_map(|f| f.to_le_bytes()).collect::<Vec<u8>>();
    let mut png = Vec::new();
    let rgba = image::RgbaImage::from_raw(image.width, image.height, image.rgba8.clone()).unwrap();
    rgba.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).unwrap();
    let parts: Vec<Vec<u8>> = vec![
        floats(&plane.positions.iter().flat_map(|p| p.to_array()).collect::<Vec<_>>()),
        floats(&plane.normals.iter().flat_map(|n| n.to_array()).collect::<Vec<_>>()),
        floats(&plane.uv0.iter().flat_map(|t| t.to_array()).collect::<Vec<_>>()),
        plane.indices.iter().flat_map(|i| i.to_le_bytes()).collect(),
        png,
    ];
    let n = plane.positions.len();
    let (lo, hi) = plane.positions.iter().fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let doc = serde_json::json!({
        "asset": { "version": "2.0" },
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3", "min": lo.to_array(), "max": hi.to_array() },
            { "bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3" },
            { "bufferView": 2, "componentType": 5126, "count": n, "type": "VEC2" },
            { "bufferView": 3, "componentType": 5125, "count": plane.indices.len(), "type": "SCALAR" }
        ],
        "images": [{ "bufferView": 4, "mimeType": "image/png" }],
        "textures": [{ "source": 0 }],
        "materials": [{ "name": "bumped", "pbrMetallicRoughness": { "metallicFactor": 0.0 }, "extras": { "blinn_phong": {
            "height": { "texture": { "index": 0 }, "scale": c, "mode": mode, "difference": "central" }
        } } }],
        "meshes": [{ "primitives": [{
            "attributes": { "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2 }, "indices": 3, "material": 0
        }] }],
        "nodes": [{ "mesh": 0 }],
        "scenes": [{ "nodes": [0] }],
        "scene": 0
    });
    // The project's own GLB writer: the parts become buffer views 0..4, in order.
    let mut glb = PackedGltf { json: doc, bin: Vec::new() };
    for part in &parts {
        glb.push_view(part, None);
    }
    glb.to_glb()
}

/// A glTF mesh without TANGENT still bumps: the importer generates the tangent frame for a
/// height map in every mode, not only for a normal map. Bump and "both" (at level 1, where
/// the bump carries the detail) against the f64 bump normal with the bounds above; the
/// displaced plane's normals equal those of the same plane built with its tangents.
#[test]
fn a_gltf_mesh_without_tangents_bumps_in_every_mode() {
    use blinn::scene::gltf::{load, LoadOptions};
    use blinn::settings::Tessellation;
    let c = 0.05;
    let image = height_image(256, |u, v| field(u, v).0);
    let dir = common::scratch_dir("bump-gltf");
    let reference = plane_scene(image.clone(), c as f32, HeightDifference::Central);
    for (mode, height_mode) in
        [("bump", HeightMode::Bump), ("both", HeightMode::Both), ("displacement", HeightMode::Displacement)]
    {
        let path = dir.join(format!("plane-{mode}.glb"));
        std::fs::write(&path, plane_glb_without_tangents(&image, c as f32, mode)).unwrap();
        let (errors, warnings, report) = common::gltf_validate(&path);
        assert_eq!((errors, warnings), (0, 0), "{mode}: {report}");
        let loaded = load(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        let mut scene = loaded.scene;
        assert!(!scene.meshes[0].tangents.is_empty(), "{mode}: the importer generated no tangents");
        scene.camera = reference.camera;
        let settings = Settings { tessellation: Tessellation::Level(1), ..settings(DebugView::Normals) };
        let shown = |scene: &Scene| -> Vec<DVec3> {
            let frame = common::render(scene, &settings);
            frame.rgba.chunks_exact(4).map(|p| DVec3::new(p[0].into(), p[1].into(), p[2].into()) * 2.0 - 1.0).collect()
        };
        let from_file = shown(&scene);
        if height_mode == HeightMode::Displacement {
            let mut built = reference.clone();
            built.materials[0].height.as_mut().unwrap().mode = height_mode;
            let from_code = shown(&built);
            let worst = from_file.iter().zip(&from_code).map(|(a, b)| (*a - *b).length()).fold(0.0, f64::max);
            assert!(worst < 1e-2, "{mode}: the file's normals differ from the built plane's by {worst}");
            continue;
        }
        let y0 = if height_mode == HeightMode::Both { c * 0.5 } else { 0.0 };
        let errors = angle_errors_at(&scene, &from_file, c, y0);
        let tilt = mean(&angle_errors_at(&scene, &vec![DVec3::Y; from_file.len()], c, y0));
        println!("{mode}: mean {:.3} deg over {} pixels (flat: {tilt:.2})", mean(&errors), errors.len());
        assert!(errors.len() > 5000, "{mode}: {} pixels on the plane", errors.len());
        assert!(mean(&errors) < 0.6, "{mode}: mean {} deg against the f64 bump normal", mean(&errors));
    }
}
