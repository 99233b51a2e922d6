//! Texture mapping checked texel by texel: a tilted textured quad (two triangles) whose every
//! pixel must show the texel that the f64 ray-triangle hit's perspective-correct UV (through
//! the KHR_texture_transform matrix) selects, with nearest filtering and a full mip chain.
//! A wrong level of detail along the diagonal (the helper-invocation bug fixed in
//! surface.glsl), a UV flip or an affine (non-perspective) interpolation all fail it.

mod common;

use blinn::reference::raycast::{intersect_triangle, pixel_ray};
use blinn::scene::texture::{texture_transform, Filter, ImageData, SamplerDesc, Texture, TextureRef, Wrap};
use blinn::scene::{Camera, Light, LightKind, LightShadow, Material, MeshInstance, Scene};
use blinn::settings::{Settings, TargetFormat};
use glam::{DVec2, DVec3, Mat3, Mat4, Vec2, Vec3};

const TEXELS: u32 = 8;
const SIZE: u32 = 160;

/// Texel (x, y) has red x/7, green y/7 and blue 1 - (x + y)/14, all distinct.
fn checker() -> ImageData {
    let mut rgba8 = Vec::new();
    for y in 0..TEXELS {
        for x in 0..TEXELS {
            let r = (x * 255 / (TEXELS - 1)) as u8;
            let g = (y * 255 / (TEXELS - 1)) as u8;
            let b = (255 - (x + y) * 255 / (2 * (TEXELS - 1))) as u8;
            rgba8.extend([r, g, b, 255]);
        }
    }
    ImageData::new("checker", TEXELS, TEXELS, rgba8)
}

fn quad_scene(transform: Mat3) -> Scene {
    let mesh = common::quad_mesh(common::UPRIGHT_UVS);
    let nearest = SamplerDesc {
        wrap_s: Wrap::Repeat,
        wrap_t: Wrap::Repeat,
        mag: Filter::Nearest,
        min: Filter::Nearest,
        mipmap: Some(Filter::Nearest),
        max_anisotropy: 1,
    };
    // Only emission, so that a pixel's colour is exactly its texel.
    let material = Material {
        emissive: Vec3::ONE,
        emissive_texture: Some(TextureRef { texture: 0, texcoord: 0, transform }),
        ..Material::blinn_phong("emissive checker", Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 1.0)
    };
    Scene {
        name: "textured quad".into(),
        meshes: vec![mesh],
        materials: vec![material],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::from_rotation_x(-0.9) }],
        lights: vec![Light {
            name: "unused".into(),
            kind: LightKind::Directional { direction: -Vec3::Z },
            color: Vec3::ONE,
            intensity: 1.0,
            range: None,
            shadow: LightShadow::default(),
            attenuation: Default::default(),
        }],
        camera: Some(Camera::look_at(Vec3::new(0.0, 0.0, 2.6), Vec3::ZERO, 50.0, 0.1)),
        images: vec![checker()],
        textures: vec![Texture { name: "checker".into(), image: 0, srgb: false, sampler: nearest }],
        ..Scene::default()
    }
}

/// (pixels checked, pixels wrong) for the quad with UV transform `m`.
fn check(m: Mat3) -> (usize, usize) {
    let scene = quad_scene(m);
    let settings = Settings { width: SIZE, height: SIZE, target_format: TargetFormat::Rgba32F, ..Settings::default() };
    let frame = common::render(&scene, &settings);
    let model = scene.instances[0].transform.as_dmat4();
    let mesh = &scene.meshes[0];
    let world: Vec<DVec3> = mesh.positions.iter().map(|p| model.transform_point3(p.as_dvec3())).collect();
    let uvs: Vec<DVec2> = mesh.uv0.iter().map(|u| u.as_dvec2()).collect();
    let m = m.as_dmat3();
    let image = checker();
    let (mut checked, mut wrong) = (0, 0);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (origin, dir) = pixel_ray(&scene.camera.unwrap(), SIZE, SIZE, x, y);
            for tri in mesh.indices.chunks_exact(3) {
                let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
                let Some(hit) = intersect_triangle(origin, dir, [world[a], world[b], world[c]]) else { continue };
                if hit.barycentric.iter().any(|&w| w < 0.002) {
                    continue; // on the shared edge or the border: either triangle may own it
                }
                let [wa, wb, wc] = hit.barycentric;
                let uv = uvs[a] * wa + uvs[b] * wb + uvs[c] * wc;
                let uv = (m * uv.extend(1.0)).truncate();
                let texel = uv * f64::from(TEXELS);
                // Skip pixels within 0.05 texel of a texel boundary: f32 rounding may go either way.
                let frac = texel - texel.floor();
                if frac.min_element() < 0.05 || frac.max_element() > 0.95 {
                    continue;
                }
                let tx = texel.x.floor().rem_euclid(f64::from(TEXELS)) as usize;
                let ty = texel.y.floor().rem_euclid(f64::from(TEXELS)) as usize;
                let want = &image.rgba8[(ty * TEXELS as usize + tx) * 4..][..3];
                let i = ((y * SIZE + x) * 4) as usize;
                let got = &frame.rgba[i..i + 3];
                let ok = got.iter().zip(want).all(|(g, w)| (g - f32::from(*w) / 255.0).abs() < 1e-3);
                checked += 1;
                if !ok {
                    wrong += 1;
                    if wrong <= 5 {
                        println!("pixel ({x}, {y}): got {got:?}, want texel ({tx}, {ty}) = {want:?}");
                    }
                }
            }
        }
    }
    (checked, wrong)
}

#[test]
fn every_pixel_shows_the_texel_its_perspective_correct_uv_selects() {
    let (checked, wrong) = check(Mat3::IDENTITY);
    println!("{checked} pixels checked, {wrong} wrong");
    assert!(checked > 5000, "only {checked} pixels checked");
    assert_eq!(wrong, 0);
}

#[test]
fn texture_transform_offset_rotation_and_scale_are_applied() {
    let m = texture_transform(Vec2::new(0.25, -0.125), 0.4, Vec2::new(1.5, 0.75));
    let (checked, wrong) = check(m);
    println!("{checked} pixels checked, {wrong} wrong");
    assert!(checked > 3000, "only {checked} pixels checked");
    assert_eq!(wrong, 0);
}
