//! Faithful replicas of three of wgpu's example scenes (wgpu 22 at 64a61ee5: shadow, skybox,
//! mipmap), so that `blinn bench` compares like with like: the scene facts of
//! assets/peers/wgpu (camera, geometry, textures, lights, background), and where blinn's
//! Blinn-Phong has terms the examples lack, those terms off (ks = 0, no 1/r^2 falloff, no
//! spot cone), so the picture is the examples' (tests/peer_fidelity.rs compares each with
//! wgpu's own frame). A replica does at least the peer's per-pixel work.

use super::texture::{ImageData, SamplerDesc, Texture, TextureRef};
use super::{Attenuation, Camera, Light, LightKind, LightShadow, Material, Mesh, MeshInstance, Scene};
use glam::{Mat4, Quat, Vec2, Vec3};

/// The examples' clear colour, linear.
const WGPU_CLEAR: Vec3 = Vec3::new(0.1, 0.2, 0.3);

/// The skybox example's model (teslacyberv3.0.obj converted by scripts/obj-to-glb) and cube.
const CYBERTRUCK_GLB: &[u8] = include_bytes!("../../assets/peers/wgpu/skybox/cybertruck.glb");
const SKYBOX_KTX2: &[u8] = include_bytes!("../../assets/peers/wgpu/skybox/rgba8.ktx2");

fn camera(eye: Vec3, target: Vec3, up: Vec3, znear: f32, zfar: f32) -> Camera {
    Camera {
        eye,
        target,
        up,
        yfov_degrees: 45.0,
        znear,
        zfar: Some(zfar),
        orthographic: None,
        aspect_ratio: Some(1024.0 / 768.0),
    }
}

/// wgpu's shadow example, 1024x768: a 14x14 white plane and four green 2x2x2 cubes in a
/// Z-up frame, the camera at (3, -10, 6) looking at the origin (fov 45, near 1, far 20), and
/// two lights aimed at the origin whose shadow frusta are 60 and 45 degrees wide (512x512
/// D32 with `--shadow-res 512`). Shading as the example's: (0.05 + sum of shadow * max(0,
/// n.l) * colour) * the object's colour: ka = kd = the colour, ambient 0.05, no specular, and
/// the lights without falloff or cone (outside a shadow frustum a point counts as lit).
pub fn wgpu_shadow_scene() -> Scene {
    let mut scene = Scene {
        name: "builtin:wgpu-shadow".into(),
        ambient: Vec3::splat(0.05),
        background: Some(WGPU_CLEAR),
        ..Default::default()
    };
    // ground_plane lies in y = 0: turned so that +Y becomes +Z.
    scene.meshes.push(super::shapes::ground_plane("plane", 14.0, 1));
    scene.meshes.push(super::shapes::unit_cube("cube"));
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
    let light = |name: &str, position: Vec3, fov_degrees: f32, color: Vec3| {
        let half = 0.5 * fov_degrees.to_radians();
        Light {
            name: name.into(),
            // The cone bounds only the shadow map: the light has none.
            kind: LightKind::Spot { position, direction: (-position).normalize(), inner_cone: half, outer_cone: half },
            color,
            intensity: 1.0,
            range: None,
            shadow: LightShadow::default(),
            attenuation: Attenuation { inverse_square: false, cone: false },
        }
    };
    scene.lights = vec![
        light("green light", Vec3::new(7.0, -5.0, 10.0), 60.0, Vec3::new(0.5, 1.0, 0.5)),
        light("red light", Vec3::new(-5.0, 7.0, 10.0), 45.0, Vec3::new(1.0, 0.5, 0.5)),
    ];
    scene.camera = Some(camera(Vec3::new(3.0, -10.0, 6.0), Vec3::ZERO, Vec3::Z, 1.0, 20.0));
    scene
}

/// The skybox example's model: 3,616 triangles, not indexed, positions and normals as the
/// OBJ has them.
fn cybertruck() -> Mesh {
    let glb = gltf::Gltf::from_slice(CYBERTRUCK_GLB).expect("the compiled-in cybertruck.glb");
    let primitive = glb.document.meshes().next().and_then(|m| m.primitives().next()).expect("one primitive");
    // One buffer: the GLB's BIN chunk.
    let reader = primitive.reader(|_| glb.blob.as_deref());
    let positions: Vec<Vec3> = reader.read_positions().expect("positions").map(Vec3::from).collect();
    let normals: Vec<Vec3> = reader.read_normals().expect("normals").map(Vec3::from).collect();
    let indices = (0..positions.len() as u32).collect();
    Mesh { name: "teslacyberv3.0".into(), positions, normals, indices, ..Mesh::default() }
}

/// wgpu's skybox example, 1024x768: the Cybertruck model, Y up, seen from (3.894, 5.973,
/// 19.211) looking at (0, 2, 0) (fov 45, near 1, far 50), under the example's 256x256
/// sRGB cube map with its mips. The model's colour is 0.1 + 0.5 * cube(r), r the view
/// reflected about the normal: ka = 1 under ambient 0.1, no diffuse or specular term, and
/// reflectivity 0.5 at a mirror's exponent (level 0, or the pixel's footprint).
pub fn wgpu_skybox_scene() -> Scene {
    let mut scene = Scene { name: "builtin:wgpu-skybox".into(), ambient: Vec3::splat(0.1), ..Default::default() };
    scene.meshes.push(cybertruck());
    let mut mirror = Material::blinn_phong("half mirror", Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1e7);
    mirror.reflectivity = Some(Vec3::splat(0.5));
    scene.materials.push(mirror);
    scene.instances.push(MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY });
    let (environment, _) = super::environment_ktx2::load(std::path::Path::new("wgpu skybox rgba8.ktx2"), SKYBOX_KTX2)
        .expect("the compiled-in skybox cube");
    scene.environment = Some(environment);
    scene.camera = Some(camera(Vec3::new(3.894, 5.973, 19.211), Vec3::new(0.0, 2.0, 0.0), Vec3::Y, 1.0, 50.0));
    scene
}

/// The mipmap example's 512x512 texture, as its README computes it: for texel (i, j), column
/// and row, x = 4 i/511 - 2, y = 2 j/511 - 1; iterate (x, y) <- (x^2 - y^2 - 0.8, 2xy + 0.156)
/// while x^2 + y^2 < 4, at most 255 times; with that count, RGBA8 = (255 - 2 count, 255 - 5
/// count, 255 - 13 count, 255), each mod 256; row 0 first.
pub fn julia_texture(side: u32) -> ImageData {
    let mut rgba8 = Vec::with_capacity((side * side * 4) as usize);
    let last = (side - 1) as f32;
    for j in 0..side {
        for i in 0..side {
            let (mut x, mut y) = (4.0 * i as f32 / last - 2.0, 2.0 * j as f32 / last - 1.0);
            let mut count = 0u32;
            while count < 255 && x * x + y * y < 4.0 {
                (x, y) = (x * x - y * y - 0.8, 2.0 * x * y + 0.156);
                count += 1;
            }
            let code = |k: u32| 255 - ((k * count) % 256) as u8;
            rgba8.extend([code(2), code(5), code(13), 255]);
        }
    }
    ImageData::new("julia", side, side, rgba8)
}

/// wgpu's mipmap example, 1024x768: a quad in z = 0, x from -100 to 100 and y from 0 to 1000,
/// uv = 0.05 (x, y) + 0.5 repeating, seen from (0, 0, 10) looking at (0, 50, 0) with Z up
/// (fov 45, near 1, far 1000), drawn unlit (colour = the texture, trilinear) with the
/// 512x512 sRGB texture and its 10-level chain made at load.
pub fn wgpu_mipmap_scene() -> Scene {
    let mut scene = Scene {
        name: "builtin:wgpu-mipmap".into(),
        ambient: Vec3::ZERO,
        background: Some(WGPU_CLEAR),
        ..Default::default()
    };
    let corners = [Vec2::new(-100.0, 0.0), Vec2::new(100.0, 0.0), Vec2::new(100.0, 1000.0), Vec2::new(-100.0, 1000.0)];
    scene.meshes.push(Mesh {
        name: "quad".into(),
        positions: corners.iter().map(|c| c.extend(0.0)).collect(),
        normals: vec![Vec3::Z; 4],
        uv0: corners.iter().map(|c| 0.05 * *c + Vec2::splat(0.5)).collect(),
        indices: vec![0, 1, 2, 0, 2, 3],
        ..Mesh::default()
    });
    scene.images.push(julia_texture(512));
    // The default sampler is trilinear with repeat, as the example's.
    scene.textures.push(Texture { name: "julia".into(), image: 0, srgb: true, sampler: SamplerDesc::default() });
    // Unlit, as KHR_materials_unlit maps it: no Blinn-Phong term, the texture emitted.
    scene.materials.push(Material {
        emissive: Vec3::ONE,
        emissive_texture: Some(TextureRef::new(0, 0)),
        double_sided: true,
        ..Material::blinn_phong("unlit julia", Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 1.0)
    });
    scene.instances.push(MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY });
    scene.camera = Some(camera(Vec3::new(0.0, 0.0, 10.0), Vec3::new(0.0, 50.0, 0.0), Vec3::Z, 1.0, 1000.0));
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
        assert_eq!(skybox.meshes[0].indices.len() / 3, 3616);
        let env = skybox.environment.as_ref().unwrap();
        assert_eq!(env.own_mips.len(), 8, "the cube's levels below 256x256");
        let mipmap = wgpu_mipmap_scene();
        assert_eq!((mipmap.images[0].width, mipmap.images[0].height), (512, 512));
    }

    #[test]
    fn the_julia_texture_follows_the_readme() {
        let t = julia_texture(512);
        let texel = |i: usize, j: usize| &t.rgba8[(j * 512 + i) * 4..][..4];
        // (i, j) = (0, 0) is (x, y) = (-2, -1): |z|^2 = 5, no iteration: white.
        assert_eq!(texel(0, 0), [255, 255, 255, 255]);
        // Every texel encodes one count in all three channels; the centre (near (0, 0))
        // iterates for a while before it escapes.
        let count_of = |p: &[u8]| (0..=255u32).find(|&c| [2u32, 5, 13].map(|k| 255 - ((k * c) % 256) as u8) == p[..3]);
        assert!(t.rgba8.chunks_exact(4).all(|p| count_of(p).is_some()));
        let centre = count_of(texel(255, 255)).unwrap();
        assert!(centre > 10, "{centre}");
    }
}
