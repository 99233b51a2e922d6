//! Texture filtering on builtin:checkerboard against the notes' ground truth, a 512-sample
//! box-filtered render with bilinear magnification, and the hard cases of the filters.
//! Bounds are stated per test; no output may hold NaN or Inf (common::render checks).

mod common;

use blinn::scene::builtin;
use blinn::scene::texture::{Filter, ImageData, SamplerDesc, Texture, TextureRef, Wrap};
use blinn::scene::{Camera, Light, LightKind, LightShadow, Material, MeshInstance, Scene};
use blinn::settings::{FilterOverride, Settings, TargetFormat};
use glam::{Mat3, Mat4, Vec2, Vec3};

const W: u32 = 160;
const H: u32 = 90;

fn render(scene: &Scene, filter: FilterOverride, spp: u32) -> Vec<f32> {
    let settings = Settings {
        width: W,
        height: H,
        filter: Some(filter),
        spp,
        target_format: TargetFormat::Rgba32F,
        ..Settings::default()
    };
    common::render(scene, &settings).rgba
}

/// RMSE over RGB in linear light.
fn rmse(a: &[f32], b: &[f32]) -> f64 {
    let mut sum = 0.0;
    let mut n = 0.0;
    for (p, q) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        for c in 0..3 {
            sum += f64::from(p[c] - q[c]).powi(2);
            n += 1.0;
        }
    }
    (sum / n).sqrt()
}

/// The notes' claims on the moire picture: point sampling is worst, and both anisotropic
/// filtering and EWA beat trilinear, measured against `--spp 512 --filter bilinear`.
#[test]
fn on_the_checkerboard_nearest_is_worst_and_aniso16_and_ewa_beat_trilinear() {
    let scene = builtin::load("checkerboard").unwrap();
    let reference = render(&scene, FilterOverride::Bilinear, 512);
    let filters = [
        ("nearest", FilterOverride::Nearest),
        ("bilinear", FilterOverride::Bilinear),
        ("trilinear", FilterOverride::Trilinear),
        ("aniso16", FilterOverride::Aniso16),
        ("ewa", FilterOverride::Ewa),
    ];
    let errors: Vec<(&str, f64)> =
        filters.iter().map(|&(name, f)| (name, rmse(&render(&scene, f, 1), &reference))).collect();
    println!("RMSE against 512 spp bilinear: {errors:?}");
    let e = |name: &str| errors.iter().find(|(n, _)| *n == name).unwrap().1;
    for (name, err) in &errors {
        assert!(*name == "nearest" || *err < e("nearest"), "{name} ({err}) is not better than nearest");
    }
    assert!(e("aniso16") < e("trilinear"), "aniso16 {} vs trilinear {}", e("aniso16"), e("trilinear"));
    assert!(e("ewa") < e("trilinear"), "ewa {} vs trilinear {}", e("ewa"), e("trilinear"));
}

/// A screen-filling quad facing the camera with the given texture, UVs and transform.
fn quad(image: ImageData, uvs: [Vec2; 4], sampler: SamplerDesc, transform: Mat3, camera: Camera) -> Scene {
    let mesh = common::quad_mesh(uvs);
    // Emission only: a pixel is exactly the filtered (linear) texture value.
    let material = Material {
        emissive: Vec3::ONE,
        emissive_texture: Some(TextureRef { texture: 0, texcoord: 0, transform }),
        ..Material::blinn_phong("emissive", Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 1.0)
    };
    Scene {
        name: "quad".into(),
        meshes: vec![mesh],
        materials: vec![material],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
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
        images: vec![image],
        textures: vec![Texture { name: "t".into(), image: 0, srgb: false, sampler }],
        ..Scene::default()
    }
}

fn front_camera() -> Camera {
    Camera { orthographic: Some(Vec2::new(1.0, 1.0)), ..Camera::look_at(Vec3::Z * 2.0, Vec3::ZERO, 45.0, 0.1) }
}

fn solid(width: u32, height: u32, rgba: [u8; 4]) -> ImageData {
    ImageData::new("solid", width, height, rgba.repeat((width * height) as usize))
}

const ALL_FILTERS: [FilterOverride; 5] = [
    FilterOverride::Nearest,
    FilterOverride::Bilinear,
    FilterOverride::Trilinear,
    FilterOverride::Aniso16,
    FilterOverride::Ewa,
];

/// Every pixel the quad covers must be `want` within `bound`, for every filter.
fn assert_covered_pixels(scene: &Scene, want: [f32; 3], bound: f32, what: &str) {
    for f in ALL_FILTERS {
        let start = std::time::Instant::now();
        let rgba = render(scene, f, 1);
        println!("{what}, {f:?}: {:.2} s", start.elapsed().as_secs_f64());
        let mut covered = 0;
        for p in rgba.chunks_exact(4).filter(|p| p[3] > 0.0) {
            covered += 1;
            for c in 0..3 {
                assert!((p[c] - want[c]).abs() <= bound, "{what}, {f:?}: {:?} vs {want:?}", &p[..3]);
            }
        }
        assert!(covered > 1000, "{what}, {f:?}: the quad is missing");
    }
}

/// Constant UVs make every derivative exactly zero (log2 of 0 in the level of detail).
#[test]
fn zero_derivatives_give_the_texel() {
    let image = solid(16, 16, [40, 120, 200, 255]);
    let uvs = [Vec2::splat(0.3); 4];
    let scene = quad(image, uvs, SamplerDesc::default(), Mat3::IDENTITY, front_camera());
    assert_covered_pixels(&scene, [40.0 / 255.0, 120.0 / 255.0, 200.0 / 255.0], 1e-3, "zero derivatives");
}

/// UVs spanning 1e4 repeats across the quad ask for far more than the coarsest level; a
/// constant texture must come out as itself (bound: one 8-bit step).
#[test]
fn derivatives_beyond_the_coarsest_level_and_uvs_far_from_the_origin() {
    let image = solid(8, 8, [10, 200, 90, 255]);
    let want = [10.0 / 255.0, 200.0 / 255.0, 90.0 / 255.0];
    let huge = [Vec2::new(0.0, 0.0), Vec2::new(1e4, 0.0), Vec2::new(1e4, 1e4), Vec2::new(0.0, 1e4)];
    let scene = quad(image.clone(), huge, SamplerDesc::default(), Mat3::IDENTITY, front_camera());
    assert_covered_pixels(&scene, want, 1.0 / 255.0, "1e4 repeats across the quad");
    // |uv| around 1e4 but a normal footprint.
    let far =
        [Vec2::new(1e4, 1e4), Vec2::new(1e4 + 1.0, 1e4), Vec2::new(1e4 + 1.0, 1e4 + 1.0), Vec2::new(1e4, 1e4 + 1.0)];
    let scene = quad(image, far, SamplerDesc::default(), Mat3::IDENTITY, front_camera());
    assert_covered_pixels(&scene, want, 1.0 / 255.0, "uv near 1e4");
}

#[test]
fn one_by_one_and_non_power_of_two_textures() {
    let unit = [Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0)];
    let scene = quad(solid(1, 1, [255, 128, 0, 255]), unit, SamplerDesc::default(), Mat3::IDENTITY, front_camera());
    assert_covered_pixels(&scene, [1.0, 128.0 / 255.0, 0.0], 1e-3, "1x1 texture");
    let scene = quad(solid(37, 13, [60, 60, 60, 255]), unit, SamplerDesc::default(), Mat3::IDENTITY, front_camera());
    assert_covered_pixels(&scene, [60.0 / 255.0; 3], 1.0 / 255.0, "37x13 texture");
}

/// The checkerboard seen 0.05 degrees above the plane (89.95 degrees from its normal):
/// every filter gives finite values within the texture's range.
#[test]
fn grazing_views_stay_finite_and_in_range() {
    let mut scene = builtin::load("checkerboard").unwrap();
    let eye = Vec3::new(0.0, 0.01, 4.0);
    let target = eye + Vec3::new(0.0, -(0.05f32.to_radians()).tan(), -1.0);
    scene.camera = Some(Camera::look_at(eye, target, 60.0, 0.001));
    for f in ALL_FILTERS {
        let rgba = render(&scene, f, 1);
        let (lo, hi) = (blinn_srgb_to_linear(20), blinn_srgb_to_linear(235));
        for p in rgba.chunks_exact(4).filter(|p| p[3] > 0.0) {
            assert!(p[..3].iter().all(|&v| v >= lo - 1e-3 && v <= hi + 1e-3), "{f:?}: {:?}", &p[..3]);
        }
    }
}

fn blinn_srgb_to_linear(v: u8) -> f32 {
    let c = f32::from(v) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Each wrap mode at the texel borders: a 4x1 texture of distinct columns sampled with
/// nearest filtering at u = -1.5 .. 2.5 must follow repeat, mirrored repeat and clamp.
#[test]
fn every_wrap_mode_at_texel_borders() {
    let columns = [[0u8, 0, 0, 255], [80, 0, 0, 255], [160, 0, 0, 255], [240, 0, 0, 255]];
    let image = ImageData::new("columns", 4, 1, columns.concat());
    let uvs = [Vec2::new(-1.5, 0.5), Vec2::new(2.5, 0.5), Vec2::new(2.5, 0.5), Vec2::new(-1.5, 0.5)];
    for wrap in [Wrap::Repeat, Wrap::MirroredRepeat, Wrap::ClampToEdge] {
        let sampler = SamplerDesc {
            wrap_s: wrap,
            wrap_t: Wrap::ClampToEdge,
            mag: Filter::Nearest,
            min: Filter::Nearest,
            mipmap: None,
            max_anisotropy: 1,
        };
        let mut scene = quad(image.clone(), uvs, sampler, Mat3::IDENTITY, front_camera());
        // The view is 8 times wider than tall: stretch the quad across all 64 pixels.
        scene.instances[0].transform = Mat4::from_scale(Vec3::new(8.0, 1.0, 1.0));
        let settings = Settings { width: 64, height: 8, target_format: TargetFormat::Rgba32F, ..Settings::default() };
        let rgba = common::render(&scene, &settings).rgba;
        for x in 0..64u32 {
            // The pixel centre's u, away from texel borders by construction (4 px per texel).
            let u = -1.5 + 4.0 * (x as f64 + 0.5) / 64.0;
            let texel = (u * 4.0).floor() as i64;
            let t = match wrap {
                Wrap::Repeat => texel.rem_euclid(4),
                Wrap::MirroredRepeat => {
                    let m = texel.rem_euclid(8);
                    if m < 4 {
                        m
                    } else {
                        7 - m
                    }
                }
                Wrap::ClampToEdge => texel.clamp(0, 3),
            } as usize;
            let got = rgba[((4 * 64 + x) * 4) as usize];
            assert!((got - f32::from(columns[t][0]) / 255.0).abs() < 1e-3, "{wrap:?} x {x}: {got} vs texel {t}");
        }
    }
}

/// An sRGB texture is decoded to linear for shading and the PNG encodes back to sRGB: every
/// 8-bit value survives the round trip exactly.
#[test]
fn srgb_round_trip_is_exact() {
    let rgba8: Vec<u8> = (0..=255u8).flat_map(|v| [v, 255 - v, v / 2, 255]).collect();
    let image = ImageData::new("ramp", 256, 1, rgba8.clone());
    let uvs = [Vec2::new(0.0, 0.5), Vec2::new(1.0, 0.5), Vec2::new(1.0, 0.5), Vec2::new(0.0, 0.5)];
    let sampler = SamplerDesc { mag: Filter::Nearest, min: Filter::Nearest, mipmap: None, ..SamplerDesc::default() };
    let mut scene = quad(image, uvs, sampler, Mat3::IDENTITY, front_camera());
    scene.textures[0].srgb = true;
    // The view is 128 times wider than tall: stretch the quad across all 512 pixels.
    scene.instances[0].transform = Mat4::from_scale(Vec3::new(128.0, 1.0, 1.0));
    let settings = Settings { width: 512, height: 4, target_format: TargetFormat::Rgba32F, ..Settings::default() };
    let frame = common::render(&scene, &settings);
    let png =
        blinn::output::encode(&frame.rgba, 512, 4, blinn::output::OutputFormat::Png, 0.0, Default::default()).unwrap();
    let decoded = image::load_from_memory(&png).unwrap().into_rgb8();
    // Two pixels per texel: pixel 2k shows texel k.
    for k in 0..256u32 {
        let p = decoded.get_pixel(2 * k, 2).0;
        let want = &rgba8[(k * 4) as usize..(k * 4 + 3) as usize];
        assert_eq!(&p[..], want, "texel {k}");
    }
}
