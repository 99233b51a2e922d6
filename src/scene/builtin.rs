//! Built-in scenes, generated in code so that no file is needed at run time.

use super::shapes::{ground_plane, unit_cube, uv_sphere};
use super::texture::{ImageData, SamplerDesc, Texture, TextureRef};
use super::{Camera, Light, LightKind, LightShadow, Material, Mesh, MeshInstance, Scene};
use crate::error::{Error, Result};
use glam::{Mat4, Vec2, Vec3};

/// Name and one-line description of every built-in scene.
pub const BUILTINS: &[(&str, &str)] = &[
    ("default", "five spheres of rising shininess on a ground plane under a warm and a cool light"),
    ("sphere", "one finely tessellated unit sphere and one point light, for analytic tests"),
    ("checkerboard", "a checkered plane receding to the horizon: the moire picture of texture filtering"),
    ("shadows", "a sphere, cubes and a thin pole on a plane under a sun, a spot, a point lamp and a grazing light"),
    ("mirror", "a mirror, a glossy and a rough sphere under a generated sky environment"),
    (
        "bumps",
        "one height field on two planes and two spheres under a low sun: bump-mapped (left) and displaced (right)",
    ),
    ("marble", "solid textures: a marble sphere, a wooden box and a granite floor, from 3D improved noise"),
    ("volume", "volume rendering: NVIDIA's 32^3 Bucky as CUDA's volumeRender sample draws it"),
    (
        "ao",
        "ambient occlusion: a sphere on a floor, a thin crevice, an open box and a wall, lit mostly by ambient light",
    ),
    (
        "wgpu-shadow",
        "wgpu's shadow example: four cubes on a plane under two shadowing lights without falloff (1024x768)",
    ),
    (
        "wgpu-skybox",
        "wgpu's skybox example: the 3,616-triangle Cybertruck half-mirror under its 256 cube map (1024x768)",
    ),
    ("wgpu-mipmap", "wgpu's mipmap example: its 512x512 Julia texture and chain, unlit, on a receding quad (1024x768)"),
];

/// Loads `builtin:NAME` (the prefix already removed).
pub fn load(name: &str) -> Result<Scene> {
    match name {
        "default" => Ok(default_scene()),
        "sphere" => Ok(sphere_scene()),
        "checkerboard" => Ok(checkerboard_scene()),
        "shadows" => Ok(shadows_scene()),
        "mirror" => Ok(mirror_scene()),
        "bumps" => Ok(super::bumps::bumps_scene()),
        "marble" => Ok(super::marble::marble_scene()),
        "ao" => Ok(super::ao_scene::ao_scene()),
        "volume" => Ok(super::volume_builtin::volume_scene()),
        "wgpu-shadow" => Ok(super::peers::wgpu_shadow_scene()),
        "wgpu-skybox" => Ok(super::peers::wgpu_skybox_scene()),
        "wgpu-mipmap" => Ok(super::peers::wgpu_mipmap_scene()),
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
            attenuation: Default::default(),
        },
        Light {
            name: "cool rim".into(),
            kind: LightKind::Point { position: Vec3::new(4.5, 3.0, -2.5) },
            color: Vec3::new(0.45, 0.65, 1.0),
            intensity: 22.0,
            range: None,
            shadow: LightShadow::default(),
            attenuation: Default::default(),
        },
        Light {
            name: "sky fill".into(),
            kind: LightKind::Directional { direction: Vec3::new(0.2, -1.0, -0.3).normalize() },
            color: Vec3::new(0.8, 0.9, 1.0),
            intensity: 0.12,
            range: None,
            shadow: LightShadow::default(),
            attenuation: Default::default(),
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

/// The shadow-mapping scene: every kind of light, and the objects that show each artifact.
/// The pole's contact with the ground shows peter-panning (a gap between an object and its
/// shadow), the wide flat ground and the cube's faces show acne, the floating cube casts a
/// shadow detached from it on purpose, and the grazing light (3 degrees above the horizon)
/// stretches every shadow across the plane.
pub fn shadows_scene() -> Scene {
    let mut scene =
        Scene { name: "builtin:shadows".into(), ambient: Vec3::new(0.04, 0.045, 0.05), ..Default::default() };
    let ground = add_mesh(&mut scene, ground_plane("ground", 12.0, 24));
    let sphere = add_mesh(&mut scene, uv_sphere("sphere", 64, 32));
    let cube = add_mesh(&mut scene, unit_cube("cube"));
    let floor = add_material(&mut scene, material("floor", Vec3::new(0.42, 0.42, 0.40), 0.05, 8.0));
    let clay = add_material(&mut scene, material("clay", Vec3::new(0.70, 0.42, 0.30), 0.30, 32.0));
    let slate = add_material(&mut scene, material("slate", Vec3::new(0.25, 0.35, 0.55), 0.20, 16.0));
    let brass = add_material(&mut scene, material("brass", Vec3::new(0.70, 0.60, 0.25), 0.60, 128.0));
    let place = |t: Vec3, r: f32, s: Vec3| Mat4::from_translation(t) * Mat4::from_rotation_y(r) * Mat4::from_scale(s);
    scene.instances.extend([
        MeshInstance { mesh: ground, material: floor, transform: Mat4::IDENTITY },
        MeshInstance {
            mesh: sphere,
            material: clay,
            transform: place(Vec3::new(-1.2, 0.7, 0.0), 0.0, Vec3::splat(0.7)),
        },
        MeshInstance {
            mesh: cube,
            material: slate,
            transform: place(Vec3::new(1.0, 0.5, -0.6), 0.6, Vec3::splat(0.5)),
        },
        // A thin pole: its shadow must start right at its foot.
        MeshInstance {
            mesh: cube,
            material: brass,
            transform: place(Vec3::new(0.3, 1.2, 1.3), 0.0, Vec3::new(0.06, 1.2, 0.06)),
        },
        // A cube floating 0.3 above the ground: its shadow is detached from it by geometry.
        MeshInstance {
            mesh: cube,
            material: brass,
            transform: place(Vec3::new(2.4, 0.55, 1.2), 0.3, Vec3::splat(0.25)),
        },
    ]);
    let light = |name: &str, kind: LightKind, color: Vec3, intensity: f32| Light {
        name: name.into(),
        kind,
        color,
        intensity,
        range: None,
        shadow: LightShadow::default(),
        attenuation: Default::default(),
    };
    let spot_position = Vec3::new(-3.0, 4.0, 2.5);
    scene.lights = vec![
        light(
            "sun",
            LightKind::Directional { direction: Vec3::new(0.45, -1.0, -0.35).normalize() },
            Vec3::new(1.0, 0.93, 0.82),
            0.9,
        ),
        light(
            "spot",
            LightKind::Spot {
                position: spot_position,
                direction: (Vec3::new(-0.5, 0.0, 0.2) - spot_position).normalize(),
                inner_cone: 0.30,
                outer_cone: 0.45,
            },
            Vec3::new(1.0, 0.85, 0.7),
            14.0,
        ),
        light("lamp", LightKind::Point { position: Vec3::new(1.9, 1.4, 1.9) }, Vec3::new(0.9, 0.95, 1.0), 1.2),
        // 3 degrees above the horizon, from the left.
        light(
            "grazing",
            LightKind::Directional { direction: Vec3::new(1.0, -(3f32.to_radians().tan()), 0.15).normalize() },
            Vec3::new(0.6, 0.7, 1.0),
            0.5,
        ),
    ];
    scene.camera = Some(Camera::look_at(Vec3::new(0.6, 4.2, 7.8), Vec3::new(0.4, 0.5, 0.0), 40.0, 0.1));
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
        attenuation: Default::default(),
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
    ImageData::new("checker", side, side, rgba8)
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
        attenuation: Default::default(),
    });
    scene.camera = Some(Camera::look_at(Vec3::new(0.0, 1.0, 4.0), Vec3::new(0.0, 0.0, -6.0), 60.0, 0.05));
    scene
}

/// The lat-long size of builtin:mirror's generated sky.
pub const MIRROR_SKY: (u32, u32) = (1024, 512);

/// The radiance of builtin:mirror's sky toward unit direction d: a blue gradient above the
/// horizon, a checkered band around it (12 columns of longitude, 30 degrees each, one row
/// of 10 degrees above and one below the horizon) so that reflections show their
/// distortion, a dim brown ground, and a small bright sun. Analytic, so the tests need no
/// file; the environment is this function sampled at the texel centres.
pub fn mirror_sky(d: [f64; 3]) -> [f32; 3] {
    let elevation = d[1].clamp(-1.0, 1.0).asin().to_degrees();
    let azimuth = d[0].atan2(-d[2]).to_degrees();
    let sun = [0.5f64, 0.6, -0.62];
    let sun_len = (sun[0] * sun[0] + sun[1] * sun[1] + sun[2] * sun[2]).sqrt();
    let cos_sun = (d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2]) / sun_len;
    if cos_sun > 3f64.to_radians().cos() {
        return [40.0, 36.0, 30.0];
    }
    if elevation.abs() < 10.0 {
        let column = ((azimuth + 180.0) / 30.0).floor() as i64;
        let row = i64::from(elevation >= 0.0);
        return if (column + row) % 2 == 0 { [0.9, 0.9, 0.85] } else { [0.08, 0.1, 0.14] };
    }
    if elevation > 0.0 {
        let t = (elevation / 90.0) as f32;
        [0.55 - 0.35 * t, 0.7 - 0.3 * t, 0.95 - 0.1 * t]
    } else {
        [0.18, 0.13, 0.09]
    }
}

/// builtin:mirror's environment: mirror_sky at the centre of each lat-long texel.
pub fn mirror_environment() -> super::environment::Environment {
    let (w, h) = MIRROR_SKY;
    let texels = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let u = (f64::from(x) + 0.5) / f64::from(w);
            let v = (f64::from(y) + 0.5) / f64::from(h);
            mirror_sky(super::environment::lat_long_direction(u, v))
        })
        .collect();
    super::environment::Environment::lat_long("builtin sky", w, h, texels).expect("a 2:1 sky").0
}

/// Three spheres under the generated sky: a perfect mirror (ka = kd = ks = 0, reflectivity
/// 1, a shininess high enough for level 0), a glossy one and a rough one, and a sun that
/// casts no shadow (nothing here receives one).
pub fn mirror_scene() -> Scene {
    let mut scene = Scene { name: "builtin:mirror".into(), ambient: Vec3::splat(0.05), ..Default::default() };
    let sphere = add_mesh(&mut scene, uv_sphere("sphere", 256, 128));
    let spheres = [
        (-2.2, Vec3::ZERO, Vec3::ZERO, 1e7, Vec3::ONE, "mirror"),
        (0.0, Vec3::new(0.1, 0.12, 0.3), Vec3::splat(0.3), 200.0, Vec3::splat(0.6), "glossy"),
        (2.2, Vec3::new(0.5, 0.3, 0.2), Vec3::splat(0.1), 12.0, Vec3::splat(0.3), "rough"),
    ];
    for (x, kd, ks, p, reflectivity, name) in spheres {
        let mut material = Material::blinn_phong(name, kd, kd, ks, p);
        material.reflectivity = Some(reflectivity);
        let m = add_material(&mut scene, material);
        scene.instances.push(MeshInstance {
            mesh: sphere,
            material: m,
            transform: Mat4::from_translation(Vec3::new(x, 0.0, 0.0)),
        });
    }
    scene.lights.push(Light {
        name: "sun".into(),
        kind: LightKind::Directional { direction: -Vec3::new(0.5, 0.6, -0.62).normalize() },
        color: Vec3::ONE,
        intensity: 2.0,
        range: None,
        shadow: LightShadow { cast: false, size: None },
        attenuation: Default::default(),
    });
    scene.camera = Some(Camera::look_at(Vec3::new(0.0, 0.8, 6.5), Vec3::ZERO, 40.0, 0.1));
    scene.environment = Some(mirror_environment());
    scene
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_loads_and_is_well_formed() {
        for (name, _) in BUILTINS {
            let scene = load(name).unwrap();
            // Something to draw: meshes, or volumes.
            assert!(!scene.instances.is_empty() || !scene.volumes.is_empty(), "{name}");
            // Lit by something: lights, the environment, or ambient; a volume emits its
            // transfer function's colour and an emissive material (the mipmap replica's
            // unlit quad) its own, and those need no light.
            let lit = !scene.lights.is_empty()
                || scene.environment.is_some()
                || scene.ambient != Vec3::ZERO
                || !scene.volumes.is_empty()
                || scene.materials.iter().any(|m| m.emissive != Vec3::ZERO);
            assert!(lit, "{name}");
            for mesh in &scene.meshes {
                assert_eq!(mesh.positions.len(), mesh.normals.len());
                assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.positions.len()));
            }
        }
        assert!(load("nope").is_err());
    }
}
