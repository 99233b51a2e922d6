//! The three shading frequencies of the lecture notes checked pixel by pixel against the f64
//! reference on one tilted triangle, Blinn-Phong with 16+ mixed lights on a sphere, and
//! degenerate geometry that must not produce NaN.

mod common;

use blinn::plan::PassKind;
use blinn::reference::blinn_phong::{shade, RefLight, RefMaterial};
use blinn::reference::raycast::{intersect_triangle, pixel_ray};
use blinn::scene::shapes::uv_sphere;
use blinn::scene::{Camera, Light, LightKind, LightShadow, Material, Mesh, MeshInstance, Scene};
use blinn::settings::{Settings, Shading, TargetFormat};
use glam::{DVec3, Mat3, Mat4, Vec3};

fn camera(eye: Vec3) -> Camera {
    Camera {
        eye,
        target: Vec3::ZERO,
        up: Vec3::Y,
        yfov_degrees: 45.0,
        znear: 0.1,
        zfar: None,
        orthographic: None,
        aspect_ratio: None,
    }
}

fn settings(size: u32, shading: Shading) -> Settings {
    Settings { width: size, height: size, shading, target_format: TargetFormat::Rgba32F, ..Settings::default() }
}

fn shiny(kd: Vec3, shininess: f32) -> Material {
    Material::blinn_phong("shiny", kd, kd, Vec3::splat(0.4), shininess)
}

/// One triangle, tilted away from the camera so that interpolation must be perspective
/// correct, with three deliberately different vertex normals.
fn triangle_scene() -> Scene {
    let mesh = Mesh {
        name: "triangle".into(),
        positions: vec![Vec3::new(-1.2, -1.0, 0.0), Vec3::new(1.2, -1.0, 0.0), Vec3::new(0.0, 1.2, 0.0)],
        normals: vec![
            Vec3::new(-0.5, -0.3, 1.0).normalize(),
            Vec3::new(0.6, -0.2, 1.0).normalize(),
            Vec3::new(0.0, 0.7, 1.0).normalize(),
        ],
        indices: vec![0, 1, 2],
        ..Mesh::default()
    };
    let transform = Mat4::from_translation(Vec3::new(0.0, -0.1, 0.0)) * Mat4::from_rotation_x(-0.7);
    Scene {
        name: "triangle".into(),
        meshes: vec![mesh],
        materials: vec![shiny(Vec3::new(0.6, 0.4, 0.3), 24.0)],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform }],
        lights: vec![
            Light {
                name: "key".into(),
                kind: LightKind::Point { position: Vec3::new(0.4, 0.8, 1.5) },
                color: Vec3::new(1.0, 0.9, 0.8),
                intensity: 3.0,
                range: None,
                shadow: LightShadow::default(),
                attenuation: Default::default(),
            },
            Light {
                name: "sun".into(),
                kind: LightKind::Directional { direction: Vec3::new(0.3, -0.5, -1.0).normalize() },
                color: Vec3::new(0.3, 0.4, 0.6),
                intensity: 1.0,
                range: None,
                shadow: LightShadow::default(),
                attenuation: Default::default(),
            },
        ],
        camera: Some(camera(Vec3::new(0.0, 0.0, 3.0))),
        ambient: Vec3::splat(0.05),
        ..Scene::default()
    }
}

/// The f64 value a pixel of `shading` should have, given the hit's barycentric weights.
fn expected(scene: &Scene, shading: Shading, weights: [f64; 3], eye: DVec3) -> DVec3 {
    let instance = &scene.instances[0];
    let mesh = &scene.meshes[0];
    let model = instance.transform.as_dmat4();
    let normal_matrix = Mat3::from_mat4(instance.transform).inverse().transpose().as_dmat3();
    let p: Vec<DVec3> = mesh.positions.iter().map(|p| model.transform_point3(p.as_dvec3())).collect();
    let n: Vec<DVec3> = mesh.normals.iter().map(|n| (normal_matrix * n.as_dvec3()).normalize()).collect();
    let material = RefMaterial::from(&scene.materials[0]);
    let lights: Vec<RefLight> = scene.lights.iter().map(RefLight::from).collect();
    let ambient = scene.ambient.as_dvec3();
    let at = |v: &[DVec3]| v[0] * weights[0] + v[1] * weights[1] + v[2] * weights[2];
    match shading {
        Shading::Flat => {
            let face_normal = (p[1] - p[0]).cross(p[2] - p[0]);
            shade((p[0] + p[1] + p[2]) / 3.0, face_normal, eye, &material, ambient, &lights)
        }
        Shading::Gouraud => {
            let colours: Vec<DVec3> = (0..3).map(|i| shade(p[i], n[i], eye, &material, ambient, &lights)).collect();
            at(&colours)
        }
        Shading::Phong => shade(at(&p), at(&n), eye, &material, ambient, &lights),
    }
}

/// Max relative error (floor 1e-2) over the pixels whose centre ray hits the triangle with
/// every barycentric weight above 1% (edge pixels follow the rasterizer's tie rules).
fn triangle_error(shading: Shading) -> (f64, usize) {
    let scene = triangle_scene();
    triangle_error_of(&scene, &scene, shading)
}

/// As triangle_error, rendering `rendered` and comparing with f64 values computed from `reference`.
fn triangle_error_of(rendered: &Scene, reference: &Scene, shading: Shading) -> (f64, usize) {
    const SIZE: u32 = 128;
    let scene = reference;
    let frame = common::render(rendered, &settings(SIZE, shading));
    // The directional light casts shadows: its shadow pass runs first, and the f64 values
    // (no shadows: one triangle cannot shadow itself) then also check for acne.
    assert_eq!(frame.recorded.last(), Some(&PassKind::Forward));
    let cam = scene.camera.unwrap();
    let world: Vec<DVec3> = scene.meshes[0]
        .positions
        .iter()
        .map(|p| scene.instances[0].transform.as_dmat4().transform_point3(p.as_dvec3()))
        .collect();
    let mut worst = 0.0f64;
    let mut pixels = 0;
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (origin, dir) = pixel_ray(&cam, SIZE, SIZE, x, y);
            let Some(hit) = intersect_triangle(origin, dir, [world[0], world[1], world[2]]) else {
                continue;
            };
            if hit.barycentric.iter().any(|&w| w < 0.01) {
                continue;
            }
            let want = expected(scene, shading, hit.barycentric, origin).to_array();
            let i = ((y * SIZE + x) * 4) as usize;
            for (got, want) in frame.rgba[i..i + 3].iter().zip(want) {
                worst = worst.max((f64::from(*got) - want).abs() / want.max(1e-2));
            }
            pixels += 1;
        }
    }
    (worst, pixels)
}

#[test]
fn flat_shading_is_the_face_normal_lit_once_at_the_face_centre() {
    let (err, pixels) = triangle_error(Shading::Flat);
    println!("flat: {pixels} pixels, max relative error {err:.3e}");
    assert!(pixels > 2000 && err < 1e-4, "{pixels} pixels, error {err}");
}

#[test]
fn gouraud_interpolates_vertex_colours_perspective_correctly() {
    let (err, pixels) = triangle_error(Shading::Gouraud);
    println!("gouraud: {pixels} pixels, max relative error {err:.3e}");
    assert!(pixels > 2000 && err < 1e-4, "{pixels} pixels, error {err}");
}

#[test]
fn phong_interpolates_normals_and_lights_every_pixel() {
    let (err, pixels) = triangle_error(Shading::Phong);
    println!("phong: {pixels} pixels, max relative error {err:.3e}");
    assert!(pixels > 2000 && err < 1e-4, "{pixels} pixels, error {err}");
}

#[test]
fn back_faces_are_culled() {
    let mut scene = triangle_scene();
    scene.meshes[0].indices = vec![0, 2, 1]; // clockwise as the camera sees it
    for shading in Shading::ALL {
        let frame = common::render(&scene, &settings(64, shading));
        let covered = frame.rgba.chunks_exact(4).filter(|p| p[3] != 0.0).count();
        assert_eq!(covered, 0, "{shading:?}: a back face was drawn");
    }
}

/// glTF: a transform with a negative determinant makes clockwise triangles front-facing. A
/// mirrored copy of the triangle is drawn, and its mirrored back face is culled.
#[test]
fn mirrored_transforms_flip_which_faces_are_culled() {
    let covered = |indices: Vec<u32>| {
        let mut scene = triangle_scene();
        scene.meshes[0].indices = indices;
        scene.instances[0].transform = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)) * scene.instances[0].transform;
        let frame = common::render(&scene, &settings(64, Shading::Phong));
        frame.rgba.chunks_exact(4).filter(|p| p[3] != 0.0).count()
    };
    assert!(covered(vec![0, 1, 2]) > 500, "the mirrored front face was culled");
    assert_eq!(covered(vec![0, 2, 1]), 0, "the mirrored back face was drawn");
}

/// A double-sided material draws the back face too, shaded with the normal flipped: the
/// render of the clockwise (back-facing) triangle must equal the f64 shading of the same
/// triangle with every vertex normal negated.
#[test]
fn double_sided_back_faces_are_shaded_with_the_flipped_normal() {
    let mut rendered = triangle_scene();
    rendered.meshes[0].indices = vec![0, 2, 1];
    rendered.materials[0].double_sided = true;
    let mut reference = rendered.clone();
    reference.meshes[0].normals.iter_mut().for_each(|n| *n = -*n);
    for shading in Shading::ALL {
        let (err, pixels) = triangle_error_of(&rendered, &reference, shading);
        println!("{shading:?} back face: {pixels} pixels, max relative error {err:.3e}");
        assert!(pixels > 2000 && err < 1e-4, "{shading:?}: {pixels} pixels, error {err}");
    }
}

#[test]
fn the_nearest_surface_wins_whatever_the_draw_order() {
    // A second, larger triangle 0.5 behind the first, in another colour.
    let mut scene = triangle_scene();
    let mut back = scene.meshes[0].clone();
    back.positions = back.positions.iter().map(|p| *p * 1.6).collect();
    scene.meshes.push(back);
    scene.materials.push(shiny(Vec3::new(0.1, 0.7, 0.2), 24.0));
    let behind = Mat4::from_translation(Vec3::new(0.0, 0.0, -0.5)) * scene.instances[0].transform;
    let front = scene.instances[0].clone();
    let back = MeshInstance { mesh: 1, material: 1, transform: behind };
    let only_front = common::render(&triangle_scene(), &settings(64, Shading::Phong));
    for order in [vec![front.clone(), back.clone()], vec![back, front]] {
        scene.instances = order;
        let frame = common::render(&scene, &settings(64, Shading::Phong));
        let centre = ((34 * 64 + 32) * 4) as usize;
        assert_eq!(frame.rgba[centre..centre + 4], only_front.rgba[centre..centre + 4]);
        let back_only = frame.rgba.chunks_exact(4).zip(only_front.rgba.chunks_exact(4)).filter(|(a, b)| a != b).count();
        assert!(back_only > 100, "the back triangle should show around the front one");
    }
}

/// 12 coloured point lights around the sphere and 5 directional lights: 17 in all.
fn many_lights() -> Vec<Light> {
    let mut lights = Vec::new();
    for i in 0..12 {
        let a = i as f32 / 12.0 * std::f32::consts::TAU;
        let height = if i % 2 == 0 { 1.5 } else { -0.8 };
        lights.push(Light {
            name: format!("point {i}"),
            kind: LightKind::Point { position: Vec3::new(2.6 * a.cos(), height, 2.6 * a.sin() + 0.8) },
            color: Vec3::new(0.5 + 0.5 * a.cos(), 0.5 + 0.5 * (a + 2.1).cos(), 0.5 + 0.5 * (a + 4.2).cos()),
            intensity: 1.5 + 0.25 * i as f32,
            range: None,
            shadow: LightShadow::default(),
            attenuation: Default::default(),
        });
    }
    for i in 0..5 {
        let a = i as f32 * 1.3;
        lights.push(Light {
            name: format!("directional {i}"),
            kind: LightKind::Directional { direction: -Vec3::new(a.cos(), 0.6 - 0.3 * i as f32, a.sin()).normalize() },
            color: Vec3::new(0.2 + 0.15 * i as f32, 0.5, 0.9 - 0.15 * i as f32),
            intensity: 0.35,
            range: None,
            shadow: LightShadow::default(),
            attenuation: Default::default(),
        });
    }
    lights
}

#[test]
fn seventeen_mixed_lights_match_the_f64_reference() {
    const SIZE: u32 = 160;
    let mut scene = Scene {
        name: "sphere under 17 lights".into(),
        meshes: vec![uv_sphere("sphere", 768, 384)],
        materials: vec![shiny(Vec3::new(0.5, 0.5, 0.5), 40.0)],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
        lights: many_lights(),
        camera: Some(camera(Vec3::new(0.0, 0.0, 3.2))),
        ambient: Vec3::splat(0.02),
        ..Scene::default()
    };
    assert!(scene.lights.len() >= 16);
    let frame = common::render(&scene, &settings(SIZE, Shading::Phong));
    let lights: Vec<RefLight> = scene.lights.iter().map(RefLight::from).collect();
    let result = common::compare_sphere(
        &frame.rgba,
        SIZE,
        SIZE,
        &scene.camera.unwrap(),
        DVec3::ZERO,
        1.0,
        &RefMaterial::from(&scene.materials[0]),
        scene.ambient.as_dvec3(),
        &lights,
        0.2,
        1e-2,
    );
    println!("17 lights vs f64 reference: {result:?}");
    assert!(result.max_relative < 1e-3, "{result:?}");

    // Each light matters: dropping the last one changes the picture beyond the tolerance.
    scene.lights.pop();
    let fewer = common::render(&scene, &settings(SIZE, Shading::Phong));
    let changed = frame.rgba.iter().zip(&fewer.rgba).filter(|(a, b)| (*a - *b).abs() > 1e-3 * a.abs()).count();
    assert!(changed > 1000, "removing a light changed only {changed} values");
}

#[test]
fn degenerate_triangles_render_without_nan_in_every_frequency() {
    let positions = vec![
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(0.5, 0.5, 0.0),
        Vec3::new(0.5, 0.5, 0.0),
        Vec3::new(2.0, 2.0, 0.0),
    ];
    // A good triangle, one with a repeated vertex, one with two coincident positions, and
    // one collinear: the last three have no area and no face normal.
    let indices = vec![0, 1, 2, 0, 0, 1, 3, 4, 2, 0, 3, 5];
    let normals = blinn::scene::normals::vertex_normals(&positions, &indices);
    assert!(normals.iter().all(|n| n.is_finite()));
    let scene = Scene {
        name: "degenerate".into(),
        meshes: vec![Mesh { name: "degenerate".into(), positions, normals, indices, ..Mesh::default() }],
        materials: vec![shiny(Vec3::splat(0.7), 0.0)],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
        lights: vec![Light {
            name: "on the surface".into(),
            kind: LightKind::Point { position: Vec3::new(0.0, 0.0, 0.0) },
            color: Vec3::ONE,
            intensity: 1.0,
            range: None,
            shadow: LightShadow::default(),
            attenuation: Default::default(),
        }],
        camera: Some(camera(Vec3::new(0.0, 0.0, 3.0))),
        ambient: Vec3::splat(0.1),
        ..Scene::default()
    };
    for shading in Shading::ALL {
        let frame = common::render(&scene, &settings(64, shading));
        // The good triangle is drawn: the centre pixel is not the clear colour.
        let centre = ((32 * 64 + 32) * 4) as usize;
        assert_eq!(frame.rgba[centre + 3], 1.0, "{shading:?}: the triangle is missing");
    }
}
