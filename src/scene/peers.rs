//! Replicas of three of wgpu's example scenes (wgpu 22: shadow, skybox, mipmap), so that
//! `blinn bench` compares like with like against the numbers measured for them on a machine
//! like ours (README, Performance). Geometry, lights, camera and texture sizes follow the
//! examples; the shading is blinn's Blinn-Phong where the examples use Lambert and ambient.

use super::environment::Environment;
use super::shapes::{ground_plane, unit_cube, uv_sphere};
use super::texture::{ImageData, SamplerDesc, Texture, TextureRef};
use super::{Camera, Light, LightKind, LightShadow, Material, Mesh, MeshInstance, Scene};
use glam::{Mat4, Quat, Vec2, Vec3};

fn light(name: &str, kind: LightKind, color: Vec3, intensity: f32) -> Light {
    Light { name: name.into(), kind, color, intensity, range: None, shadow: LightShadow::default() }
}

/// wgpu's shadow example, 1024x768: a 14x14 plane and four 2x2x2 cubes in a Z-up frame, two
/// lights that look at the origin (fov 60 and 45 degrees, shadow maps 512x512 D32 with
/// `--shadow-res 512`), the camera at (3, -10, 6) looking at the origin, fov 45, near 1,
/// far 20.
pub fn wgpu_shadow_scene() -> Scene {
    let mut scene = Scene { name: "builtin:wgpu-shadow".into(), ambient: Vec3::splat(0.05), ..Default::default() };
    // ground_plane lies in y = 0: turned so that +Y becomes +Z.
    scene.meshes.push(ground_plane("plane", 14.0, 1));
    scene.meshes.push(unit_cube("cube"));
    let plain = |name: &str, kd: Vec3| Material::blinn_phong(name, kd, kd, Vec3::ZERO, 1.0);
    scene.materials.push(plain("plane", Vec3::ONE));
    scene.materials.push(plain("cube", Vec3::new(0.0, 1.0, 0.0)));
    scene.instances.push(MeshInstance {
        mesh: 0,
        material: 0,
        transform: Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2),
    });
    let cubes = [
        (Vec3::new(-2.0, -2.0, 2.0), 10.0f32, 0.7f32),
        (Vec3::new(2.0, -2.0, 2.0), 50.0, 1.3),
        (Vec3::new(-2.0, 2.0, 2.0), 140.0, 1.1),
        (Vec3::new(2.0, 2.0, 2.0), 210.0, 0.9),
    ];
    for (offset, degrees, scale) in cubes {
        let rotation = Quat::from_axis_angle(offset.normalize(), degrees.to_radians());
        scene.instances.push(MeshInstance {
            mesh: 1,
            material: 1,
            transform: Mat4::from_scale_rotation_translation(Vec3::splat(scale), rotation, offset),
        });
    }
    let spot = |name: &str, position: Vec3, fov_degrees: f32, color: Vec3| {
        let half = 0.5 * fov_degrees.to_radians();
        light(
            name,
            LightKind::Spot {
                position,
                direction: (-position).normalize(),
                inner_cone: half * 0.999,
                outer_cone: half,
            },
            color,
            // The examples' lights do not fall off; at the lights' ~13-unit distance a point
            // intensity of about 170 gives the same irradiance as theirs.
            170.0,
        )
    };
    scene.lights = vec![
        spot("green light", Vec3::new(7.0, -5.0, 10.0), 60.0, Vec3::new(0.5, 1.0, 0.5)),
        spot("red light", Vec3::new(-5.0, 7.0, 10.0), 45.0, Vec3::new(1.0, 0.5, 0.5)),
    ];
    scene.camera = Some(Camera {
        eye: Vec3::new(3.0, -10.0, 6.0),
        target: Vec3::ZERO,
        up: Vec3::Z,
        yfov_degrees: 45.0,
        znear: 1.0,
        zfar: Some(20.0),
        orthographic: None,
        aspect_ratio: Some(1024.0 / 768.0),
    });
    scene
}

/// The direction of texel centre (u, v) in [0, 1]^2 of Vulkan cube face `face` (+X, -X,
/// +Y, -Y, +Z, -Z): the spec's (sc, tc, ma) table read backwards.
fn face_direction(face: usize, u: f32, v: f32) -> Vec3 {
    let (s, t) = (2.0 * u - 1.0, 2.0 * v - 1.0);
    let d = match face {
        0 => Vec3::new(1.0, -t, -s),
        1 => Vec3::new(-1.0, -t, s),
        2 => Vec3::new(s, 1.0, t),
        3 => Vec3::new(s, -1.0, -t),
        4 => Vec3::new(s, -t, 1.0),
        _ => Vec3::new(-s, -t, -1.0),
    };
    d.normalize()
}

/// wgpu's skybox example, 1024x768: a mirror model of about 3,600 triangles under a 256x256
/// cube map (9 levels) with the skybox. The example's cube map is RGBA8 sRGB; blinn's
/// environment cubes are RGBA16F, twice the bytes per texel.
pub fn wgpu_skybox_scene() -> Scene {
    let mut scene = Scene { name: "builtin:wgpu-skybox".into(), ambient: Vec3::ZERO, ..Default::default() };
    scene.meshes.push(uv_sphere("model", 60, 31));
    let mut mirror = Material::blinn_phong("mirror", Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 1e7);
    mirror.reflectivity = Some(Vec3::ONE);
    scene.materials.push(mirror);
    scene.instances.push(MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY });
    let n = 256;
    let faces = (0..6)
        .map(|face| {
            (0..n * n)
                .map(|i| {
                    let (x, y) = (i % n, i / n);
                    let d = face_direction(face, (x as f32 + 0.5) / n as f32, (y as f32 + 0.5) / n as f32);
                    super::builtin::mirror_sky(d.as_dvec3().to_array())
                })
                .collect()
        })
        .collect();
    scene.environment =
        Some(Environment::faces("builtin sky (256 cube)", n as u32, faces).expect("six square faces").0);
    scene.camera = Some(Camera {
        aspect_ratio: Some(1024.0 / 768.0),
        ..Camera::look_at(Vec3::new(0.0, 0.6, 3.2), Vec3::ZERO, 45.0, 0.1)
    });
    scene
}

/// The 512x512 texture of builtin:wgpu-mipmap: rings of colour, so that every mip level
/// differs from the next.
fn rings(side: u32) -> ImageData {
    let mut rgba8 = Vec::with_capacity((side * side * 4) as usize);
    for y in 0..side {
        for x in 0..side {
            let (fx, fy) = (x as f32 / side as f32 - 0.5, y as f32 / side as f32 - 0.5);
            let r = (fx * fx + fy * fy).sqrt() * 32.0;
            let band = r.floor() as u32 % 3;
            let c = [[220u8, 60, 40], [40, 160, 220], [240, 220, 200]][band as usize];
            rgba8.extend([c[0], c[1], c[2], 255]);
        }
    }
    ImageData::new("rings", side, side, rgba8)
}

/// wgpu's mipmap example: a 512x512 sRGB texture whose 10-level chain is generated at load,
/// on a long quad receding from the camera, sampled trilinearly.
pub fn wgpu_mipmap_scene() -> Scene {
    let mut scene = Scene { name: "builtin:wgpu-mipmap".into(), ambient: Vec3::ONE, ..Default::default() };
    let (half_width, length, repeats) = (1.0f32, 200.0f32, 100.0f32);
    scene.meshes.push(Mesh {
        name: "receding quad".into(),
        positions: vec![
            Vec3::new(-half_width, 0.0, 0.0),
            Vec3::new(half_width, 0.0, 0.0),
            Vec3::new(half_width, 0.0, -length),
            Vec3::new(-half_width, 0.0, -length),
        ],
        normals: vec![Vec3::Y; 4],
        uv0: vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, repeats), Vec2::new(0.0, repeats)],
        indices: vec![0, 1, 2, 0, 2, 3],
        ..Mesh::default()
    });
    scene.images.push(rings(512));
    // The default sampler is trilinear with repeat, as the example's.
    scene.textures.push(Texture { name: "rings".into(), image: 0, srgb: true, sampler: SamplerDesc::default() });
    // Lit by the ambient term alone: the pixel is the filtered texture, as in the example.
    scene.materials.push(Material {
        base_color_texture: Some(TextureRef::new(0, 0)),
        ..Material::blinn_phong("texture", Vec3::ONE, Vec3::ONE, Vec3::ZERO, 1.0)
    });
    scene.instances.push(MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY });
    scene.camera = Some(Camera::look_at(Vec3::new(0.0, 0.4, 1.0), Vec3::new(0.0, 0.0, -6.0), 45.0, 0.05));
    scene
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_replicas_have_the_examples_sizes() {
        let shadow = wgpu_shadow_scene();
        assert_eq!((shadow.instances.len(), shadow.lights.len()), (5, 2));
        let skybox = wgpu_skybox_scene();
        let triangles = skybox.meshes[0].indices.len() / 3;
        assert!((3400..3800).contains(&triangles), "{triangles} triangles");
        let mipmap = wgpu_mipmap_scene();
        assert_eq!((mipmap.images[0].width, mipmap.images[0].height), (512, 512));
    }

    #[test]
    fn face_directions_point_along_each_face_axis() {
        let axes = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        for (face, axis) in axes.iter().enumerate() {
            assert!((face_direction(face, 0.5, 0.5) - *axis).length() < 1e-6);
        }
        // +Z's texel row 0 is up (+Y), column 0 is -X, as Vulkan's table says.
        assert!(face_direction(4, 0.0, 0.5).x < 0.0 && face_direction(4, 0.5, 0.0).y > 0.0);
    }
}
