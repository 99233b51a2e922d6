//! The forward pipeline keeps only the code its materials and meshes use
//! (plan::features::MaterialFeatures::{models, alpha_test}, gpu_scene::SceneFacts'
//! vertex_colors and vertex_ao). These check that what it leaves out is only what the scene
//! lacks: vertex colours, per-vertex AO and the alpha test act where a scene has them, and
//! a scene without them renders as if they were 1 and opaque.

mod common;

use blinn::scene::{AlphaMode, Attenuation, Camera, Light, LightKind, LightShadow, Material, MeshInstance, Scene};
use blinn::settings::{Settings, TargetFormat};
use glam::{Mat4, Vec3, Vec4};

const SIZE: u32 = 32;

/// The 2x2 quad facing the camera, filling the middle of the view.
fn quad_scene(material: Material, colors: Option<Vec4>, ao: Option<f32>, lit: bool) -> Scene {
    let mut mesh = common::quad_mesh(common::UPRIGHT_UVS);
    if let Some(c) = colors {
        mesh.colors = vec![c; 4];
    }
    if let Some(a) = ao {
        mesh.ao = vec![a; 4];
    }
    let sun = Light {
        name: "sun".into(),
        // Straight at the quad: N.L = 1.
        kind: LightKind::Directional { direction: Vec3::NEG_Z },
        color: Vec3::ONE,
        intensity: 0.5,
        range: None,
        shadow: LightShadow::default(),
        attenuation: Attenuation::default(),
    };
    Scene {
        name: "quad".into(),
        meshes: vec![mesh],
        materials: vec![material],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
        lights: if lit { vec![sun] } else { Vec::new() },
        camera: Some(Camera::look_at(Vec3::new(0.0, 0.0, 2.6), Vec3::ZERO, 50.0, 0.1)),
        ambient: Vec3::splat(0.5),
        ..Scene::default()
    }
}

/// The centre pixel, linear RGBA.
fn centre(scene: &Scene) -> Vec4 {
    let settings = Settings { width: SIZE, height: SIZE, target_format: TargetFormat::Rgba32F, ..Settings::default() };
    let frame = common::render(scene, &settings);
    let i = (((SIZE / 2) * SIZE + SIZE / 2) * 4) as usize;
    Vec4::from_slice(&frame.rgba[i..i + 4])
}

fn close(a: Vec4, b: Vec4) -> bool {
    (a - b).abs().max_element() < 1e-3
}

#[test]
fn vertex_colours_tint_the_diffuse_term_and_their_absence_is_white() {
    let matte = Material::blinn_phong("matte", Vec3::ZERO, Vec3::ONE, Vec3::ZERO, 1.0);
    let plain = centre(&quad_scene(matte.clone(), None, None, true));
    let tinted = centre(&quad_scene(matte, Some(Vec4::new(1.0, 0.25, 0.0, 1.0)), None, true));
    // kd * I * N.L = 0.5 per channel without colours.
    assert!(close(plain, Vec4::new(0.5, 0.5, 0.5, 1.0)), "without vertex colours: {plain}");
    assert!(close(tinted, Vec4::new(0.5, 0.125, 0.0, 1.0)), "with vertex colours: {tinted}");
}

#[test]
fn per_vertex_ao_scales_the_ambient_term_and_its_absence_is_one() {
    let ambient_only = Material::blinn_phong("ambient", Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1.0);
    let open = centre(&quad_scene(ambient_only.clone(), None, None, false));
    let occluded = centre(&quad_scene(ambient_only, None, Some(0.25), false));
    // ka * Ia * ao.
    assert!(close(open, Vec4::new(0.5, 0.5, 0.5, 1.0)), "without per-vertex AO: {open}");
    assert!(close(occluded, Vec4::new(0.125, 0.125, 0.125, 1.0)), "with per-vertex AO 0.25: {occluded}");
}

#[test]
fn an_alpha_tested_material_cuts_out_below_its_cutoff_only() {
    let translucent = |mode: AlphaMode| Material {
        base_color: Vec4::new(1.0, 1.0, 1.0, 0.3),
        alpha_mode: mode,
        ..Material::blinn_phong("masked", Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1.0)
    };
    // The background is alpha 0; the quad, opaque or kept by the test, alpha 1.
    let cut = centre(&quad_scene(translucent(AlphaMode::Mask { cutoff: 0.5 }), None, None, false));
    let kept = centre(&quad_scene(translucent(AlphaMode::Mask { cutoff: 0.2 }), None, None, false));
    let opaque = centre(&quad_scene(translucent(AlphaMode::Opaque), None, None, false));
    assert_eq!(cut.w, 0.0, "alpha 0.3 under a cutoff of 0.5 is cut out: {cut}");
    assert!(close(kept, Vec4::new(0.5, 0.5, 0.5, 1.0)), "alpha 0.3 over a cutoff of 0.2 is kept: {kept}");
    assert!(close(opaque, kept), "an opaque material ignores alpha: {opaque}");
}

#[test]
fn a_metallic_roughness_material_keeps_its_model_beside_a_blinn_phong_one() {
    // Two quads side by side, one of each model: each pipeline has one model's code.
    let matte = Material::blinn_phong("matte", Vec3::ZERO, Vec3::ONE, Vec3::ZERO, 1.0);
    let mut scene = quad_scene(matte, None, None, true);
    // Dielectric and fully rough: ka = kd = the base colour, ks = 0.04, p = 1 (the rule of
    // scene::material::blinn_phong_from_metal_rough).
    let base = Vec3::new(1.0, 0.5, 0.25);
    let (ka, kd, ks, p) = blinn::scene::material::blinn_phong_from_metal_rough(base, 0.0, 1.0);
    assert_eq!((ka, kd, ks, p), (base, base, Vec3::splat(0.04), 1.0));
    scene.materials.push(Material {
        metal_rough: Some(blinn::scene::material::MetalRough { metallic: 0.0, roughness: 1.0, texture: None }),
        base_color: base.extend(1.0),
        ..Material::default()
    });
    let beside = |x: f32| Mat4::from_translation(Vec3::new(x, 0.0, 0.0)) * Mat4::from_scale(Vec3::splat(0.5));
    scene.instances[0].transform = beside(-0.6);
    scene.instances.push(MeshInstance { mesh: 0, material: 1, transform: beside(0.6) });
    let settings = Settings { width: SIZE, height: SIZE, target_format: TargetFormat::Rgba32F, ..Settings::default() };
    let frame = common::render(&scene, &settings);
    let at = |x: u32| {
        let i = (((SIZE / 2) * SIZE + x) * 4) as usize;
        Vec4::from_slice(&frame.rgba[i..i + 4])
    };
    let (left, right) = (at(SIZE / 4), at(3 * SIZE / 4));
    // Blinn-Phong kd = 1 under I = 0.5: grey.
    assert!(close(left, Vec4::new(0.5, 0.5, 0.5, 1.0)), "the Blinn-Phong quad: {left}");
    // ka Ia + kd I = base (Ia = I = 0.5), and a specular ks I (n.h)^1 of at most 0.02, the
    // same in every channel (Material::default()'s own ka, kd and ks, read as Blinn-Phong,
    // would give 0.82 grey).
    let specular = right - ((ka + kd) * 0.5).extend(1.0);
    assert!(right.w == 1.0 && (0.0..=0.021).contains(&specular.x), "the metal-rough quad: {right}");
    assert!((specular.x - specular.y).abs() < 1e-3 && (specular.y - specular.z).abs() < 1e-3, "{right}");
}
