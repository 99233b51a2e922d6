//! Built-in scenes, generated in code so that no file is needed at run time.

use super::shapes::{ground_plane, uv_sphere};
use super::texture::{ImageData, SamplerDesc, Texture, TextureRef};
use super::{Camera, Light, LightKind, LightShadow, Material, Mesh, MeshInstance, Scene};
use crate::error::{Error, Result};
use glam::{Mat4, Vec2, Vec3};

/// Name and one-line description of every built-in scene.
pub const BUILTINS: &[(&str, &str)] = &[
    ("default", "five spheres of rising shininess on a ground plane under a warm and a cool light"),
    ("sphere", "one finely tessellated unit sphere and one point light, for analytic tests"),
    ("checkerboard", "a checkered plane receding to the horizon: the moire picture of texture filtering"),
];

/// Loads `builtin:NAME` (the prefix already removed).
pub fn load(name: &str) -> Result<Scene> {
    match name {
        "default" => Ok(default_scene()),
        "sphere" => Ok(sphere_scene()),
        "checkerboard" => Ok(checkerboard_scene()),
        _ => Err(Error::Usage(format!(
            "unknown built-in scene 'builtin:{name}'; available: {}",
            BUILTINS.iter().map(|(n, _)| format!("builtin:{n}")).collect::<Vec<_>>().join(", ")
        ))),
    }
}

fn material(name: &str, kd: Vec3, ks: f32, shininess: f32) -> Material {
    Material::blinn_phong(name, kd, kd, Vec3::splat(ks), shininess)
}

fn add_mesh(scene: &mut Scene, mesh: Mesh) -> usize {
    scene.meshes.push(mesh);
    scene.meshes.len() - 1
}

fn add_material(scene: &mut Scene, m: Material) -> usize {
    scene.materials.push(m);
    scene.materials.len() - 1
}

/// The first picture a newcomer sees: spheres whose highlights tighten from left to right.
pub fn default_scene() -> Scene {
    let mut scene =
        Scene { name: "builtin:default".into(), ambient: Vec3::new(0.05, 0.055, 0.07), ..Default::default() };
    let ground = add_mesh(&mut scene, ground_plane("ground", 40.0, 80));
    let sphere = add_mesh(&mut scene, uv_sphere("sphere", 64, 32));
    let floor = add_material(&mut scene, material("floor", Vec3::new(0.30, 0.30, 0.32), 0.05, 8.0));
    scene.instances.push(MeshInstance { mesh: ground, material: floor, transform: Mat4::IDENTITY });

    let colours = [
        ("matte red", Vec3::new(0.75, 0.12, 0.10), 0.10, 4.0),
        ("satin amber", Vec3::new(0.80, 0.50, 0.10), 0.25, 16.0),
        ("glossy green", Vec3::new(0.15, 0.60, 0.25), 0.45, 64.0),
        ("polished blue", Vec3::new(0.12, 0.28, 0.80), 0.60, 256.0),
        ("lacquered violet", Vec3::new(0.50, 0.18, 0.65), 0.80, 1024.0),
    ];
    let radius = 0.62;
    for (i, (name, kd, ks, p)) in colours.into_iter().enumerate() {
        let m = add_material(&mut scene, material(name, kd, ks, p));
        let x = (i as f32 - 2.0) * 1.55;
        let z = -0.35 * (i as f32 - 2.0).powi(2);
        let transform = Mat4::from_translation(Vec3::new(x, radius, z)) * Mat4::from_scale(Vec3::splat(radius));
        scene.instances.push(MeshInstance { mesh: sphere, material: m, transform });
    }

    scene.lights = vec![
        Light {
            name: "warm key".into(),
            kind: LightKind::Point { position: Vec3::new(-4.0, 6.0, 3.5) },
            color: Vec3::new(1.0, 0.82, 0.62),
            intensity: 50.0,
            range: None,
            shadow: LightShadow::default(),
        },
        Light {
            name: "cool rim".into(),
            kind: LightKind::Point { position: Vec3::new(4.5, 3.0, -2.5) },
            color: Vec3::new(0.45, 0.65, 1.0),
            intensity: 22.0,
            range: None,
            shadow: LightShadow::default(),
        },
        Light {
            name: "sky fill".into(),
            kind: LightKind::Directional { direction: Vec3::new(0.2, -1.0, -0.3).normalize() },
            color: Vec3::new(0.8, 0.9, 1.0),
            intensity: 0.12,
            range: None,
            shadow: LightShadow::default(),
        },
    ];
    scene.camera = Some(Camera {
        eye: Vec3::new(0.0, 2.4, 7.2),
        target: Vec3::new(0.0, 0.45, 0.0),
        up: Vec3::Y,
        yfov_degrees: 40.0,
        znear: 0.1,
        zfar: None,
        orthographic: None,
        aspect_ratio: None,
    });
    scene
}

/// The unit sphere for analytic tests: the reference intersects the exact sphere, so the mesh
/// is fine enough that its flat facets stay well below the test's tolerance.
pub fn sphere_scene() -> Scene {
    let mut scene = Scene { name: "builtin:sphere".into(), ambient: Vec3::splat(0.03), ..Default::default() };
    let mesh = add_mesh(&mut scene, uv_sphere("unit sphere", 1024, 512));
    let m = add_material(
        &mut scene,
        Material::blinn_phong("clay", Vec3::new(0.7, 0.45, 0.3), Vec3::new(0.7, 0.45, 0.3), Vec3::splat(0.5), 32.0),
    );
    scene.instances.push(MeshInstance { mesh, material: m, transform: Mat4::IDENTITY });
    scene.lights.push(Light {
        name: "key".into(),
        kind: LightKind::Point { position: Vec3::new(2.0, 3.0, 4.0) },
        color: Vec3::ONE,
        intensity: 25.0,
        range: None,
        shadow: LightShadow::default(),
    });
    scene.camera = Some(Camera {
        eye: Vec3::new(0.0, 0.0, 3.5),
        target: Vec3::ZERO,
        up: Vec3::Y,
        yfov_degrees: 40.0,
        znear: 0.1,
        zfar: None,
        orthographic: None,
        aspect_ratio: None,
    });
    scene
}

/// Texels per checker square and squares per texture side of builtin:checkerboard.
pub const CHECKER_SQUARE: u32 = 8;
pub const CHECKER_SQUARES: u32 = 64;
/// Texture repeats across the plane (so 64 * 64 = 4096 squares per side).
pub const CHECKER_REPEATS: f32 = 64.0;

/// A black-and-white checker texture, sRGB.
fn checker_image() -> ImageData {
    let side = CHECKER_SQUARE * CHECKER_SQUARES;
    let mut rgba8 = Vec::with_capacity((side * side * 4) as usize);
    for y in 0..side {
        for x in 0..side {
            let white = (x / CHECKER_SQUARE + y / CHECKER_SQUARE) % 2 == 0;
            let v = if white { 235 } else { 20 };
            rgba8.extend([v, v, v, 255]);
        }
    }
    ImageData { name: "checker".into(), width: side, height: side, rgba8 }
}

/// The notes' moire picture: a plane textured with a fine checker, seen at a grazing angle
/// so that the squares shrink toward the horizon far below a pixel. Lit straight from above
/// with no ambient, so that a pixel's value is exactly the filtered texture.
pub fn checkerboard_scene() -> Scene {
    let mut scene = Scene { name: "builtin:checkerboard".into(), ambient: Vec3::ZERO, ..Default::default() };
    let half = 500.0;
    let plane = Mesh {
        name: "checkered plane".into(),
        positions: vec![
            Vec3::new(-half, 0.0, half),
            Vec3::new(half, 0.0, half),
            Vec3::new(half, 0.0, -half),
            Vec3::new(-half, 0.0, -half),
        ],
        normals: vec![Vec3::Y; 4],
        uv0: vec![
            Vec2::new(0.0, CHECKER_REPEATS),
            Vec2::new(CHECKER_REPEATS, CHECKER_REPEATS),
            Vec2::new(CHECKER_REPEATS, 0.0),
            Vec2::new(0.0, 0.0),
        ],
        indices: vec![0, 1, 2, 0, 2, 3],
        ..Mesh::default()
    };
    let mesh = add_mesh(&mut scene, plane);
    scene.images.push(checker_image());
    scene.textures.push(Texture { name: "checker".into(), image: 0, srgb: true, sampler: SamplerDesc::default() });
    let material = Material {
        base_color_texture: Some(TextureRef::new(0, 0)),
        ..Material::blinn_phong("checker", Vec3::ZERO, Vec3::ONE, Vec3::ZERO, 1.0)
    };
    let m = add_material(&mut scene, material);
    scene.instances.push(MeshInstance { mesh, material: m, transform: Mat4::IDENTITY });
    scene.lights.push(Light {
        name: "overhead".into(),
        kind: LightKind::Directional { direction: -Vec3::Y },
        color: Vec3::ONE,
        intensity: 1.0,
        range: None,
        shadow: LightShadow::default(),
    });
    scene.camera = Some(Camera::look_at(Vec3::new(0.0, 1.0, 4.0), Vec3::new(0.0, 0.0, -6.0), 60.0, 0.05));
    scene
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_loads_and_is_well_formed() {
        for (name, _) in BUILTINS {
            let scene = load(name).unwrap();
            assert!(!scene.instances.is_empty() && !scene.lights.is_empty(), "{name}");
            for mesh in &scene.meshes {
                assert_eq!(mesh.positions.len(), mesh.normals.len());
                assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.positions.len()));
            }
        }
        assert!(load("nope").is_err());
    }
}
