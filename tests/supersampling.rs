//! `--spp N`: jittered sub-pixel samples averaged in f32. An axis-aligned quad whose edges
//! sit 0.3 px into a pixel column must give those columns the covered fraction of the pixel,
//! and interior pixels the same value as one centred sample.

mod common;

use blinn::scene::{Camera, Light, LightKind, LightShadow, Material, Mesh, MeshInstance, Scene};
use blinn::settings::{Settings, TargetFormat};
use glam::{Mat4, Vec2, Vec3};

const SIZE: u32 = 64;

fn quad_scene() -> Scene {
    let mesh = Mesh {
        name: "quad".into(),
        positions: vec![
            Vec3::new(-0.5, -0.5, 0.0),
            Vec3::new(0.5, -0.5, 0.0),
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::new(-0.5, 0.5, 0.0),
        ],
        normals: vec![Vec3::Z; 4],
        indices: vec![0, 1, 2, 0, 2, 3],
        ..Mesh::default()
    };
    // An orthographic view 2 units tall over 64 pixels: 32 pixels per unit, so the quad spans
    // pixels 16..48; shifted right by 0.3 px its columns 16 and 48 are 70% and 30% covered.
    let shift = 0.3 / 32.0;
    let camera =
        Camera { orthographic: Some(Vec2::new(1.0, 1.0)), ..Camera::look_at(Vec3::Z * 2.0, Vec3::ZERO, 45.0, 0.1) };
    Scene {
        name: "quad".into(),
        meshes: vec![mesh],
        materials: vec![Material::blinn_phong("flat white", Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1.0)],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::from_translation(Vec3::X * shift) }],
        lights: vec![Light {
            name: "unused".into(),
            kind: LightKind::Directional { direction: -Vec3::Z },
            color: Vec3::ZERO,
            intensity: 0.0,
            range: None,
            shadow: LightShadow::default(),
            attenuation: Default::default(),
        }],
        camera: Some(camera),
        ambient: Vec3::ONE,
        ..Scene::default()
    }
}

fn render(spp: u32) -> Vec<f32> {
    let settings =
        Settings { width: SIZE, height: SIZE, spp, target_format: TargetFormat::Rgba32F, ..Settings::default() };
    common::render(&quad_scene(), &settings).rgba
}

#[test]
fn edge_pixels_get_their_covered_fraction_and_interiors_stay_exact() {
    let one = render(1);
    let many = render(64);
    let alpha = |img: &[f32], x: u32, y: u32| img[((y * SIZE + x) * 4 + 3) as usize];
    let red = |img: &[f32], x: u32, y: u32| img[((y * SIZE + x) * 4) as usize];
    for y in 20..44 {
        // One sample: all or nothing.
        assert!(alpha(&one, 16, y) == 1.0 && alpha(&one, 48, y) == 0.0);
        // 64 stratified samples (8 per axis): the fraction within one column of cells.
        let (left, right) = (alpha(&many, 16, y), alpha(&many, 48, y));
        assert!((left - 0.7).abs() <= 0.126 && (right - 0.3).abs() <= 0.126, "row {y}: {left} {right}");
        assert_eq!(red(&many, 30, y), red(&one, 30, y), "an interior pixel changed");
    }
    // Averaged over the rows the fractions converge.
    let mean = |x| (20..44).map(|y| alpha(&many, x, y)).sum::<f32>() / 24.0;
    assert!((mean(16) - 0.7).abs() < 0.05 && (mean(48) - 0.3).abs() < 0.05, "{} {}", mean(16), mean(48));
}
