//! The glTF occlusion map, checked number by number: the ambient term ka*Ia is scaled by
//! 1 + strength*(ao - 1), with ao the red channel of the occlusion texture read through the
//! texture coordinate set the material names; environment reflections are not scaled
//! (docs/ambient-occlusion.md says why).

mod common;

use blinn::scene::environment::Environment;
use blinn::scene::texture::{Filter, ImageData, SamplerDesc, Texture, TextureRef, Wrap};
use blinn::scene::{Camera, Material, MeshInstance, Scene};
use blinn::settings::{Settings, TargetFormat};
use glam::{Mat3, Mat4, Vec2, Vec3};

const SIZE: u32 = 64;
/// The occlusion texture: 2x1 texels, ao = 51/255 (exactly 0.2) on the left, 1 on the right.
const AO_LEFT: f32 = 0.2;
const AMBIENT: Vec3 = Vec3::new(0.5, 0.25, 0.125);
const KA: Vec3 = Vec3::new(1.0, 0.8, 0.6);

fn occlusion_image() -> ImageData {
    ImageData::new("ao", 2, 1, vec![51, 0, 0, 255, 255, 0, 0, 255])
}

/// A quad facing the camera with only an ambient term: kd = ks = 0 and no lights. uv0 and
/// uv1 are given per corner; the occlusion texture is read through `texcoord`.
fn ambient_quad(uv0: [Vec2; 4], uv1: [Vec2; 4], texcoord: u32, strength: f32) -> Scene {
    let mut mesh = common::quad_mesh(uv0);
    mesh.uv1 = uv1.to_vec();
    let nearest = SamplerDesc {
        wrap_s: Wrap::ClampToEdge,
        wrap_t: Wrap::ClampToEdge,
        mag: Filter::Nearest,
        min: Filter::Nearest,
        mipmap: Some(Filter::Nearest),
        max_anisotropy: 1,
    };
    let material = Material {
        occlusion_texture: Some(TextureRef { texture: 0, texcoord, transform: Mat3::IDENTITY }),
        occlusion_strength: strength,
        ..Material::blinn_phong("ambient only", KA, Vec3::ZERO, Vec3::ZERO, 1.0)
    };
    Scene {
        name: "occlusion quad".into(),
        meshes: vec![mesh],
        materials: vec![material],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
        camera: Some(Camera::look_at(Vec3::new(0.0, 0.0, 2.6), Vec3::ZERO, 50.0, 0.1)),
        ambient: AMBIENT,
        images: vec![occlusion_image()],
        textures: vec![Texture { name: "ao".into(), image: 0, srgb: false, sampler: nearest }],
        ..Scene::default()
    }
}

fn settings() -> Settings {
    Settings { width: SIZE, height: SIZE, target_format: TargetFormat::Rgba32F, ..Settings::default() }
}

/// The pixels well inside the left and the right half of the quad (the quad spans about
/// +-0.82 of the view at this distance; the texel edge is at x = 0), as (left, right) lists
/// of linear RGB.
fn halves(rgba: &[f32]) -> (Vec<Vec3>, Vec<Vec3>) {
    let (mut left, mut right) = (Vec::new(), Vec::new());
    for y in 0..SIZE {
        for x in 0..SIZE {
            let ndc = |i: u32| (i as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0;
            let (nx, ny) = (ndc(x), ndc(y));
            if ny.abs() > 0.6 || nx.abs() < 0.15 || nx.abs() > 0.6 {
                continue;
            }
            let i = ((y * SIZE + x) * 4) as usize;
            let rgb = Vec3::new(rgba[i], rgba[i + 1], rgba[i + 2]);
            if nx < 0.0 {
                left.push(rgb)
            } else {
                right.push(rgb)
            }
        }
    }
    (left, right)
}

fn assert_all_near(pixels: &[Vec3], expected: Vec3, what: &str) {
    assert!(pixels.len() > 100, "{what}: only {} pixels compared", pixels.len());
    for p in pixels {
        assert!((*p - expected).abs().max_element() < 2e-4, "{what}: pixel {p} where ka*Ia*occlusion = {expected}");
    }
}

/// Full: uv set 0 spans the texture, so the left half reads ao = 0.2 and the right half 1.
fn spanning() -> [Vec2; 4] {
    common::UPRIGHT_UVS
}

/// Every corner at the right texel's centre: ao = 1 wherever this set is used.
fn constant_unoccluded() -> [Vec2; 4] {
    [Vec2::new(0.75, 0.5); 4]
}

#[test]
fn strength_scales_the_ambient_term_as_one_plus_strength_times_ao_minus_one() {
    for strength in [0.0f32, 0.5, 1.0] {
        let scene = ambient_quad(spanning(), constant_unoccluded(), 0, strength);
        let frame = common::render(&scene, &settings());
        let (left, right) = halves(&frame.rgba);
        let occlusion = 1.0 + strength * (AO_LEFT - 1.0);
        assert_all_near(&left, KA * AMBIENT * occlusion, &format!("strength {strength}, ao {AO_LEFT}"));
        assert_all_near(&right, KA * AMBIENT, &format!("strength {strength}, ao 1"));
    }
}

#[test]
fn the_occlusion_texture_is_read_through_the_texcoord_set_it_names() {
    // texCoord 1: uv1 spans the texture and uv0 is constant; reading uv0 would leave no
    // pixel occluded.
    let scene = ambient_quad(constant_unoccluded(), spanning(), 1, 1.0);
    let frame = common::render(&scene, &settings());
    let (left, right) = halves(&frame.rgba);
    assert_all_near(&left, KA * AMBIENT * AO_LEFT, "texCoord 1, left");
    assert_all_near(&right, KA * AMBIENT, "texCoord 1, right");
    // And the other way round: texCoord 0 with uv1 spanning reads the constant set.
    let scene = ambient_quad(constant_unoccluded(), spanning(), 0, 1.0);
    let (left, _) = halves(&common::render(&scene, &settings()).rgba);
    assert_all_near(&left, KA * AMBIENT, "texCoord 0 ignores uv1");
}

#[test]
fn occlusion_scales_the_ambient_term_but_not_the_environment_reflection() {
    // A constant environment reflected at half strength, with and without the occlusion
    // texture: the difference must be exactly the occluded part of the ambient term.
    let sky = [0.3f32, 0.6, 0.9];
    let (env, _) = Environment::faces("constant", 1, vec![vec![sky]; 6]).expect("a 1x1 cube");
    let with_env = |occluded: bool| {
        let mut scene = ambient_quad(spanning(), spanning(), 0, 1.0);
        scene.environment = Some(env.clone());
        scene.materials[0].reflectivity = Some(Vec3::splat(0.5));
        if !occluded {
            scene.materials[0].occlusion_texture = None;
        }
        common::render(&scene, &settings())
    };
    let (occluded_left, occluded_right) = halves(&with_env(true).rgba);
    let (open_left, open_right) = halves(&with_env(false).rgba);
    let reflection = Vec3::from(sky) * 0.5;
    assert_all_near(&open_left, KA * AMBIENT + reflection, "no occlusion map");
    assert_all_near(&open_right, KA * AMBIENT + reflection, "no occlusion map");
    assert_all_near(&occluded_left, KA * AMBIENT * AO_LEFT + reflection, "ao 0.2: only ka*Ia scaled");
    assert_all_near(&occluded_right, KA * AMBIENT + reflection, "ao 1");
}

#[test]
fn baked_vertex_ao_multiplies_the_ambient_term_and_the_occlusion_map() {
    // _AO = 0.5 at every vertex: 0.5 * ka * Ia where the map is open, 0.5 * 0.2 where not.
    let mut scene = ambient_quad(spanning(), spanning(), 0, 1.0);
    scene.meshes[0].ao = vec![0.5; 4];
    let (left, right) = halves(&common::render(&scene, &settings()).rgba);
    assert_all_near(&left, KA * AMBIENT * AO_LEFT * 0.5, "vertex AO times the map");
    assert_all_near(&right, KA * AMBIENT * 0.5, "vertex AO alone");
    // Interpolated: 0 at the left corners, 1 at the right ones.
    scene.meshes[0].ao = vec![0.0, 1.0, 1.0, 0.0];
    scene.materials[0].occlusion_texture = None;
    let frame = common::render(&scene, &settings());
    let row = SIZE / 2;
    let at = |x: u32| frame.rgba[((row * SIZE + x) * 4) as usize];
    // Left of centre is darker than right of it, and the centre is half way.
    let centre = (at(SIZE / 2 - 1) + at(SIZE / 2)) * 0.5;
    assert!((centre - KA.x * AMBIENT.x * 0.5).abs() < 0.01, "centre {centre}");
    assert!(at(SIZE / 4) < at(3 * SIZE / 4));
}
