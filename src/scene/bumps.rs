//! builtin:bumps: one analytic height field on two planes and two spheres under a low sun that
//! casts shadows. The left pair is bump-mapped and the right pair is displaced by
//! tessellation, so the notes' point is visible side by side: a bump changes the shading
//! only, not the silhouette or the shadow; the displaced pair's outline and shadow are bumpy
//! (the shadow pass tessellates it as the forward pass does).

use super::material::{HeightDifference, HeightMap, HeightMode};
use super::shapes::{ground_plane, uv_sphere};
use super::texture::{ImageData, SamplerDesc, Texture, TextureRef};
use super::{Camera, Light, LightKind, LightShadow, Material, MeshInstance, Scene};
use glam::{Mat4, Vec3};
use std::f64::consts::TAU;

/// The field: h(u, v) = 0.5 + 0.4 sin(2 pi 6 u) sin(2 pi 3 v) sin(pi v), in 0.1..0.9. It is
/// periodic in u, so the sphere's seam is smooth, and the factor sin(pi v) flattens it
/// towards the poles, where a unit of u shrinks to nothing: without it the bumps pinch there.
pub fn bumps_height(u: f64, v: f64) -> f64 {
    0.5 + 0.4 * (TAU * 6.0 * u).sin() * (TAU * 3.0 * v).sin() * (std::f64::consts::PI * v).sin()
}

/// The field at texel centres, 8 bits, in every channel.
fn height_image(side: u32) -> ImageData {
    let rgba8 = (0..side * side)
        .flat_map(|i| {
            let u = (f64::from(i % side) + 0.5) / f64::from(side);
            let v = (f64::from(i / side) + 0.5) / f64::from(side);
            let h = (bumps_height(u, v) * 255.0).round() as u8;
            [h, h, h, 255]
        })
        .collect();
    ImageData::new("bumps height", side, side, rgba8)
}

fn surface(name: &str, mode: HeightMode) -> Material {
    let height = HeightMap { texture: TextureRef::new(0, 0), scale: 0.06, mode, difference: HeightDifference::Forward };
    let kd = Vec3::new(0.62, 0.58, 0.52);
    Material { height: Some(height), ..Material::blinn_phong(name, kd, kd, Vec3::splat(0.25), 48.0) }
}

pub fn bumps_scene() -> Scene {
    let mut scene = Scene { name: "builtin:bumps".into(), ambient: Vec3::new(0.04, 0.045, 0.06), ..Default::default() };
    scene.meshes = vec![ground_plane("tile", 2.8, 8), uv_sphere("sphere", 96, 48)];
    scene.materials = vec![surface("bump-mapped", HeightMode::Bump), surface("displaced", HeightMode::Displacement)];
    scene.images = vec![height_image(512)];
    scene.textures =
        vec![Texture { name: "bumps height".into(), image: 0, srgb: false, sampler: SamplerDesc::default() }];
    for (material, x) in [(0, -1.6f32), (1, 1.6)] {
        let tile = Mat4::from_translation(Vec3::new(x, 0.0, 0.0));
        scene.instances.push(MeshInstance { mesh: 0, material, transform: tile });
        let sphere = Mat4::from_translation(Vec3::new(x, 0.75, 0.0)) * Mat4::from_scale(Vec3::splat(0.7));
        scene.instances.push(MeshInstance { mesh: 1, material, transform: sphere });
    }
    scene.lights = vec![Light {
        name: "low sun".into(),
        kind: LightKind::Directional { direction: Vec3::new(-0.85, -0.35, -0.4).normalize() },
        color: Vec3::new(1.0, 0.93, 0.82),
        intensity: 2.4,
        range: None,
        shadow: LightShadow::default(),
        attenuation: Default::default(),
    }];
    scene.camera = Some(Camera::look_at(Vec3::new(0.0, 2.6, 4.6), Vec3::new(0.0, 0.35, 0.0), 45.0, 0.1));
    scene
}
