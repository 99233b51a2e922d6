//! builtin:marble: a marble sphere, a wooden box and a granite floor, three solid textures
//! (scene::solid) cut from the objects' own coordinates, under a warm key light that casts
//! shadows and a cool fill.

use super::shapes::{ground_plane, unit_cube, uv_sphere};
use super::solid::{SolidPattern, SolidTexture};
use super::{Camera, Light, LightKind, LightShadow, Material, MeshInstance, Scene};
use glam::{Mat4, Quat, Vec3};

fn solid(name: &str, ks: f32, shininess: f32, texture: SolidTexture) -> Material {
    Material {
        solid: Some(texture),
        ..Material::blinn_phong(name, Vec3::splat(0.12), Vec3::splat(0.8), Vec3::splat(ks), shininess)
    }
}

pub fn marble_scene() -> Scene {
    let mut scene = Scene { name: "builtin:marble".into(), ambient: Vec3::new(0.05, 0.05, 0.06), ..Default::default() };
    scene.meshes = vec![uv_sphere("sphere", 96, 48), unit_cube("box"), ground_plane("floor", 8.0, 1)];
    let marble = SolidTexture { scale: 1.2, octaves: 5, ..SolidTexture::new(SolidPattern::Marble) };
    let wood = SolidTexture { scale: 2.0, octaves: 3, bump: 0.004, ..SolidTexture::new(SolidPattern::Wood) };
    let granite = SolidTexture {
        scale: 5.0,
        octaves: 6,
        lacunarity: 2.6,
        specular_from_pattern: true,
        ..SolidTexture::new(SolidPattern::Granite)
    };
    scene.materials =
        vec![solid("marble", 0.35, 90.0, marble), solid("wood", 0.1, 20.0, wood), solid("granite", 0.3, 60.0, granite)];
    scene.instances = vec![
        MeshInstance {
            mesh: 0,
            material: 0,
            transform: Mat4::from_translation(Vec3::new(-0.8, 0.8, 0.0)) * Mat4::from_scale(Vec3::splat(0.8)),
        },
        MeshInstance {
            mesh: 1,
            material: 1,
            transform: Mat4::from_scale_rotation_translation(
                Vec3::new(1.1, 0.9, 1.1),
                Quat::from_rotation_y(0.5),
                Vec3::new(1.1, 0.45, 0.2),
            ),
        },
        MeshInstance { mesh: 2, material: 2, transform: Mat4::IDENTITY },
    ];
    scene.lights = vec![
        Light {
            name: "key".into(),
            kind: LightKind::Directional { direction: Vec3::new(-0.5, -0.8, -0.45).normalize() },
            color: Vec3::new(1.0, 0.95, 0.86),
            intensity: 2.2,
            range: None,
            shadow: LightShadow::default(),
            attenuation: Default::default(),
        },
        Light {
            name: "fill".into(),
            kind: LightKind::Directional { direction: Vec3::new(0.7, -0.4, 0.5).normalize() },
            color: Vec3::new(0.6, 0.7, 1.0),
            intensity: 0.5,
            range: None,
            shadow: LightShadow { cast: false, ..LightShadow::default() },
            attenuation: Default::default(),
        },
    ];
    scene.camera = Some(Camera::look_at(Vec3::new(0.3, 2.2, 4.6), Vec3::new(0.1, 0.5, 0.0), 42.0, 0.1));
    scene
}
