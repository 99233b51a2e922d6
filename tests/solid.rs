//! Solid textures on the GPU against reference::solid and reference::noise in f64:
//! `--debug noise` shows the raw noise at the object-space point, the pattern moves with its
//! object, each pattern's kd matches the f64 ramp under a head-on light, `--noise-aa clamp`
//! removes the aliasing that `off` shows against a supersampled truth, the plan compiles the
//! code only for solid materials, and the hard cases stay finite.

mod common;
mod kernels;

use blinn::plan::{DeviceLimits, FramePlan};
use blinn::reference::blinn_phong::{shade, RefLight, RefMaterial};
use blinn::reference::raycast::pixel_ray;
use blinn::reference::solid::{pattern, raw_noise};
use blinn::scene::solid::{SolidPattern, SolidTexture};
use blinn::scene::{shapes, Camera, Light, LightKind, LightShadow, Material, MeshInstance, Scene};
use blinn::settings::{DebugView, NoiseAa, Settings, ShadowFilter, TargetFormat};
use glam::{DVec3, Mat4, Quat, Vec3};

const SIZE: u32 = 128;

/// A 4x4 plane at y = 0 under a light straight down, seen from above at an angle, carrying
/// `solid`; no ambient, no specular, so a pixel is kd I (n.l = 1).
fn plane(solid: SolidTexture) -> Scene {
    let material = Material {
        solid: Some(solid),
        ..Material::blinn_phong("solid", Vec3::ZERO, Vec3::splat(0.8), Vec3::ZERO, 1.0)
    };
    Scene {
        name: "solid plane".into(),
        meshes: vec![shapes::ground_plane("plane", 4.0, 1)],
        materials: vec![material],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
        lights: vec![Light {
            name: "down".into(),
            kind: LightKind::Directional { direction: Vec3::NEG_Y },
            color: Vec3::ONE,
            intensity: 1.0,
            range: None,
            shadow: LightShadow { cast: false, ..LightShadow::default() },
            attenuation: Default::default(),
        }],
        ambient: Vec3::ZERO,
        camera: Some(Camera::look_at(Vec3::new(0.3, 3.0, 2.0), Vec3::new(0.0, 0.0, 0.2), 50.0, 0.1)),
        ..Scene::default()
    }
}

fn settings(debug: DebugView, noise_aa: NoiseAa) -> Settings {
    Settings {
        width: SIZE,
        height: SIZE,
        debug,
        noise_aa,
        shadows: ShadowFilter::Off,
        target_format: TargetFormat::Rgba32F,
        ..Settings::default()
    }
}

/// Per pixel: the object-space point (the world point, for an identity transform) where the
/// centre ray meets the plane, inside it.
fn plane_hits(scene: &Scene) -> Vec<Option<DVec3>> {
    let camera = scene.camera.unwrap();
    (0..SIZE * SIZE)
        .map(|i| {
            let (origin, dir) = pixel_ray(&camera, SIZE, SIZE, i % SIZE, i / SIZE);
            let t = -origin.y / dir.y;
            let hit = origin + dir * t;
            (t > 0.0 && hit.x.abs() < 1.95 && hit.z.abs() < 1.95).then_some(hit)
        })
        .collect()
}

/// `--debug noise` against f64 improved noise at q = p scale. The float32 object position
/// interpolated across the triangle carries about 1e-7 of |q| (up to 6 here), which the noise's
/// gradient (up to about 3) turns into a few 1e-6; measured on llvmpipe: max 4.6e-6. Bound 2e-5.
#[test]
fn debug_noise_shows_f64_improved_noise_at_the_object_point() {
    let solid = SolidTexture { scale: 3.0, ..SolidTexture::new(SolidPattern::Fbm) };
    let scene = plane(solid.clone());
    let frame = common::render(&scene, &settings(DebugView::Noise, NoiseAa::Clamp));
    let (mut worst, mut spread, mut count) = (0.0f64, 0.0f64, 0);
    for (hit, px) in plane_hits(&scene).iter().zip(frame.rgba.chunks_exact(4)) {
        let Some(p) = hit else { continue };
        let want = raw_noise(&solid, *p);
        worst = worst.max((f64::from(px[0]) - want).abs());
        spread = spread.max(want.abs());
        count += 1;
        assert!(px[0] == px[1] && px[1] == px[2], "the raw value goes to all three channels");
    }
    println!("--debug noise: {count} pixels, worst error {worst:.3e}, |noise| up to {spread:.2}");
    assert!(count > 8000 && spread > 0.3, "{count} pixels, noise up to {spread}");
    assert!(worst < 2e-5, "worst {worst:e}");
}

/// Translated, rotated and scaled, with the camera moved the same way, the object shows the
/// same pattern: it is evaluated in object space, so it moves with the object and does not
/// swim. The two frames differ only by float rounding of the transformed positions: 1.2e-5
/// at most on llvmpipe; bound 1e-4.
#[test]
fn the_pattern_moves_with_its_object() {
    let scene = plane(SolidTexture { scale: 3.0, ..SolidTexture::new(SolidPattern::Marble) });
    let moved_by =
        Mat4::from_scale_rotation_translation(Vec3::splat(1.7), Quat::from_rotation_y(0.9), Vec3::new(40.0, -3.0, 7.0));
    let mut moved = scene.clone();
    moved.instances[0].transform = moved_by;
    let mut camera = scene.camera.unwrap();
    camera.eye = moved_by.transform_point3(camera.eye);
    camera.target = moved_by.transform_point3(camera.target);
    camera.znear *= 1.7;
    moved.camera = Some(camera);
    let s = settings(DebugView::Noise, NoiseAa::Clamp);
    let (a, b) = (common::render(&scene, &s), common::render(&moved, &s));
    let worst = a.rgba.iter().zip(&b.rgba).map(|(x, y)| (x - y).abs()).fold(0.0f32, f32::max);
    let covered = a.rgba.chunks_exact(4).filter(|p| p[3] > 0.0).count();
    println!("moved object: worst difference {worst:.3e} over {covered} pixels");
    assert!(covered > 8000 && worst < 1e-4, "worst {worst}");
    // The world-space pattern would not follow: the moved object's noise at its world point
    // differs by far more.
    let solid = scene.materials[0].solid.clone().unwrap();
    let world_noise = raw_noise(&solid, moved_by.transform_point3(Vec3::new(0.3, 0.0, 0.2)).as_dvec3());
    assert!((world_noise - raw_noise(&solid, DVec3::new(0.3, 0.0, 0.2))).abs() > 1e-2);
}

/// Each pattern's colour under the head-on light (kd I, I = 1) against the f64 pattern
/// through the same ramp, with every octave (`--noise-aa off`, so that the reference needs no
/// footprint). Wood's rings jump from the last colour to the first; the pixels within 1e-3 of
/// a jump are left out. Measured on llvmpipe: max error 2.1e-6 (fbm) to 5.8e-6 (granite);
/// bound 1e-4.
#[test]
fn every_pattern_colours_kd_as_the_f64_pattern_does() {
    for p in SolidPattern::ALL {
        let solid = SolidTexture { scale: 1.5, ..SolidTexture::new(p) };
        let scene = plane(solid.clone());
        let frame = common::render(&scene, &settings(DebugView::None, NoiseAa::Off));
        let lights: Vec<RefLight> = scene.lights.iter().map(RefLight::from).collect();
        let eye = scene.camera.unwrap().eye.as_dvec3();
        let (mut worst, mut count) = (0.0f64, 0);
        let mut colours = std::collections::BTreeSet::new();
        for (hit, px) in plane_hits(&scene).iter().zip(frame.rgba.chunks_exact(4)) {
            let Some(point) = hit else { continue };
            let (t, _) = pattern(&solid, *point, 0.0);
            if p == SolidPattern::Wood && !(1e-3..=1.0 - 1e-3).contains(&t) {
                continue;
            }
            let material = RefMaterial { ka: DVec3::ZERO, kd: solid.ramp(t), ks: DVec3::ZERO, p: 1.0 };
            let want = shade(*point, DVec3::Y, eye, &material, DVec3::ZERO, &lights);
            let got = DVec3::new(px[0].into(), px[1].into(), px[2].into());
            worst = worst.max((got - want).abs().max_element());
            colours.insert((got.x * 20.0) as i32);
            count += 1;
        }
        println!("{}: {count} pixels, worst error {worst:.3e}, {} distinct shades", p.name(), colours.len());
        assert!(count > 8000 && colours.len() > 5, "{}: the pattern must vary", p.name());
        assert!(worst < 1e-4, "{}: worst {worst:e}", p.name());
    }
}

/// The plane seen towards the horizon with 8 octaves of fBm at scale 8: far away one pixel
/// spans many cells of the fine octaves, and `--noise-aa off` aliases there. Against 64
/// jittered samples a pixel of the same pattern (the truth), `clamp` has a lower error than
/// `off`. Measured on llvmpipe: RMSE 0.051 clamped against 0.082 off (0.073 with the
/// footprint's longer side instead of its geometric mean; forward_main.glsl says why); the
/// bound asks clamp to cut off's error by a quarter at least.
#[test]
fn noise_aa_clamp_removes_the_aliasing_off_shows() {
    let solid = SolidTexture { scale: 8.0, octaves: 8, ..SolidTexture::new(SolidPattern::Fbm) };
    let mut scene = plane(solid);
    scene.meshes = vec![shapes::ground_plane("plane", 60.0, 1)];
    scene.camera = Some(Camera::look_at(Vec3::new(0.0, 0.6, 4.0), Vec3::new(0.0, 0.2, -4.0), 50.0, 0.1));
    let render = |aa: NoiseAa, spp: u32| {
        let s = Settings { spp, ..settings(DebugView::None, aa) };
        common::render(&scene, &s).rgba
    };
    let truth = render(NoiseAa::Off, 64);
    let rmse = |img: &[f32]| {
        let (sum, n) = img
            .chunks_exact(4)
            .zip(truth.chunks_exact(4))
            .filter(|(_, t)| t[3] > 0.0)
            .fold((0.0f64, 0usize), |(s, n), (a, b)| {
                (s + (0..3).map(|c| f64::from(a[c] - b[c]).powi(2)).sum::<f64>(), n + 3)
            });
        (sum / n.max(1) as f64).sqrt()
    };
    let (off, clamp) = (rmse(&render(NoiseAa::Off, 1)), rmse(&render(NoiseAa::Clamp, 1)));
    println!("against 64 spp: RMSE off {off:.4}, clamp {clamp:.4}");
    assert!(clamp < 0.75 * off, "clamp {clamp} against off {off}");
}

/// Only materials with a solid texture compile the code, in the views that show it.
#[test]
fn solid_code_is_planned_only_where_a_pattern_shows() {
    let plan = |scene: &Scene, debug: DebugView| {
        let settings = Settings { debug, ..Settings::default() };
        FramePlan::build(scene, &settings, &DeviceLimits::UNLIMITED).unwrap()
    };
    let solid = |p: &FramePlan| p.variants.iter().any(|v| v.features.solid);
    let marble = blinn::scene::builtin::load("marble").unwrap();
    assert!(solid(&plan(&marble, DebugView::None)));
    assert!(solid(&plan(&marble, DebugView::Noise)));
    assert!(!solid(&plan(&marble, DebugView::Uv)));
    assert!(!solid(&plan(&blinn::scene::builtin::load("default").unwrap(), DebugView::None)));
}

/// Scale 0 (one constant value) and 1e6, 0 and 32 octaves, object coordinates near 1e4 and
/// past 2^23 and 1e9 (float32 has no fraction there: the noise is 0, documented), and a
/// sphere's silhouette, where the footprint is unbounded: every pixel finite
/// (common::render checks), and the constant cases constant.
#[test]
fn hard_cases_stay_finite() {
    let constant = |frame: &blinn::renderer::Frame| {
        let covered: Vec<&[f32]> = frame.rgba.chunks_exact(4).filter(|p| p[3] > 0.0).collect();
        covered.iter().all(|p| p[..3] == covered[0][..3])
    };
    let s = settings(DebugView::None, NoiseAa::Clamp);
    let zero = common::render(&plane(SolidTexture { scale: 0.0, ..SolidTexture::new(SolidPattern::Marble) }), &s);
    assert!(constant(&zero), "scale 0 is one value everywhere");
    common::render(&plane(SolidTexture { scale: 1e6, ..SolidTexture::new(SolidPattern::Granite) }), &s);
    let none = common::render(&plane(SolidTexture { octaves: 0, ..SolidTexture::new(SolidPattern::Fbm) }), &s);
    assert!(constant(&none), "0 octaves of fBm is t = 0.5 everywhere");
    common::render(&plane(SolidTexture { octaves: 32, ..SolidTexture::new(SolidPattern::Wood) }), &s);
    for offset in [1e4f32, 2f32.powi(23), 1e9] {
        let mut scene = plane(SolidTexture::new(SolidPattern::Marble));
        for p in &mut scene.meshes[0].positions {
            p.x += offset;
        }
        scene.instances[0].transform = Mat4::from_translation(Vec3::new(-offset, 0.0, 0.0));
        common::render(&scene, &s);
    }
    let mut sphere = plane(SolidTexture { octaves: 8, ..SolidTexture::new(SolidPattern::Fbm) });
    sphere.meshes = vec![shapes::uv_sphere("sphere", 64, 32)];
    sphere.camera = Some(Camera::look_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, 45.0, 0.1));
    common::render(&sphere, &s);
}

/// Baking on the GPU (passes::solid_bake): every texel of an 8^3 volume over [-1, 1]^3 holds
/// the f64 pattern and its gradient at its centre, to half-float precision (t within 1e-3,
/// the gradient within 1e-3 of its size); a 1^3 bake holds the value at the box's centre.
/// Measured on llvmpipe: t within 4.9e-4, the gradient within 9e-4 relative.
#[test]
fn baking_stores_the_f64_pattern_at_every_texel_centre() {
    use blinn::gpu::sampler::{Sampler, SamplerInfo};
    use blinn::passes::solid_bake::bake_now;
    use kernels::volume_cases::{read, VolumeRead};
    let ctx = common::validated_context();
    let nearest = SamplerInfo {
        mag: ash::vk::Filter::NEAREST,
        min: ash::vk::Filter::NEAREST,
        mipmap: None,
        address_u: ash::vk::SamplerAddressMode::CLAMP_TO_EDGE,
        address_v: ash::vk::SamplerAddressMode::CLAMP_TO_EDGE,
        address_w: ash::vk::SamplerAddressMode::CLAMP_TO_EDGE,
        border: ash::vk::BorderColor::FLOAT_TRANSPARENT_BLACK,
        max_anisotropy: 1,
    };
    let sampler = Sampler::new(&ctx, "bake test", &nearest).unwrap();
    let (lo, hi) = (Vec3::splat(-1.0), Vec3::splat(1.0));
    for p in SolidPattern::ALL {
        let solid = SolidTexture { scale: 1.3, ..SolidTexture::new(p) };
        let material = Material { solid: Some(solid.clone()), ..Material::default() };
        for n in [1u32, 8] {
            let baked = bake_now(&ctx, &material, (lo, hi), n, blinn::gpu::ImageUse::SampledByCompute).unwrap();
            let texels: Vec<[u32; 3]> = (0..n * n * n).map(|i| [i % n, (i / n) % n, i / (n * n)]).collect();
            let reads: Vec<VolumeRead> = texels.iter().map(|&t| VolumeRead::Fetch { texel: t, level: 0 }).collect();
            let got = read(&ctx, &baked.image, &sampler, &reads).unwrap();
            let (mut worst_t, mut worst_g) = (0.0f64, 0.0f64);
            for (t, g) in texels.iter().zip(&got) {
                let centre =
                    lo.as_dvec3() + (DVec3::new(t[0].into(), t[1].into(), t[2].into()) + 0.5) / f64::from(n) * 2.0;
                let (want, grad) = pattern(&solid, centre, 0.0);
                worst_t = worst_t.max((f64::from(g.x) - want).abs());
                let got_grad = DVec3::new(g.y.into(), g.z.into(), g.w.into());
                // Turbulence sums |noise|, whose gradient flips where an octave crosses 0: where
                // one is within float rounding of 0 (texel centres on the half-lattice of the
                // finest octave hit -2.8e-7), the sign is a coin toss and only t is compared.
                let q = centre * f64::from(solid.scale);
                let octave_near_zero = (0..solid.octaves).any(|i| {
                    let s = f64::from(solid.lacunarity).powi(i as i32);
                    blinn::reference::noise::noise(q.x * s, q.y * s, q.z * s).abs() < 1e-5
                });
                let turbulent = matches!(p, SolidPattern::Marble | SolidPattern::Granite);
                let e = if turbulent && octave_near_zero {
                    0.0
                } else {
                    (got_grad - grad).length() / grad.length().max(1.0)
                };
                worst_g = worst_g.max(e);
            }
            println!("{} baked at {n}^3: t within {worst_t:.2e}, gradient within {worst_g:.2e}", p.name());
            assert!(worst_t < 1e-3 && worst_g < 1e-3, "{} at {n}^3: t {worst_t:e}, gradient {worst_g:e}", p.name());
        }
    }
    common::assert_validation_clean(ctx);
}

/// `--solid baked N` draws the pattern from its baked volume: against the computed pattern
/// (both with every octave), the error falls as N rises, and at 128^3 it is small. The
/// plane's box is 4 x 0.004 x 4 object units (a flat mesh, grown by a thousandth), so N
/// texels span 4 / N units of a pattern with 1.5 cells a unit. Measured on llvmpipe: RMSE
/// 0.058 at 16^3, 0.012 at 64^3, 0.0039 at 128^3; bounds: falling, and under 0.01 at 128^3.
#[test]
fn baked_solid_textures_converge_to_the_computed_pattern() {
    use blinn::settings::SolidMode;
    let scene = plane(SolidTexture { scale: 1.5, ..SolidTexture::new(SolidPattern::Fbm) });
    let frame = |solid: SolidMode| {
        let s = Settings { solid, ..settings(DebugView::None, NoiseAa::Off) };
        common::render(&scene, &s).rgba
    };
    let computed = frame(SolidMode::Computed);
    let rmse: Vec<f64> =
        [16, 64, 128].map(|n| blinn::study::metrics::rmse(&frame(SolidMode::Baked(n)), &computed).unwrap()).to_vec();
    println!("baked against computed: RMSE {rmse:?} at 16^3, 64^3, 128^3");
    assert!(rmse[0] > rmse[1] && rmse[1] > rmse[2], "{rmse:?}");
    assert!(rmse[2] < 0.01, "{rmse:?}");
}

/// Baking is planned only with `--solid baked N` and a solid material that a view shows: one
/// once pass, one volume a material; otherwise no pass and no 3D image.
#[test]
fn baking_is_planned_only_where_a_baked_pattern_shows() {
    use blinn::plan::PassKind;
    use blinn::settings::SolidMode;
    let marble = blinn::scene::builtin::load("marble").unwrap();
    let plan = |scene: &Scene, solid: SolidMode, debug: DebugView| {
        let settings = Settings { solid, debug, ..Settings::default() };
        FramePlan::build(scene, &settings, &DeviceLimits::UNLIMITED).unwrap()
    };
    let bakes = |p: &FramePlan| p.once.iter().filter(|q| q.kind == PassKind::SolidBake).count();
    let baked = plan(&marble, SolidMode::Baked(32), DebugView::None);
    assert_eq!((bakes(&baked), baked.solid.materials.len(), baked.bindings.solid_volumes), (1, 3, 3));
    let computed = plan(&marble, SolidMode::Computed, DebugView::None);
    assert_eq!((bakes(&computed), computed.solid.materials.len(), computed.bindings.solid_volumes), (0, 0, 0));
    let hidden = plan(&marble, SolidMode::Baked(32), DebugView::Uv);
    assert_eq!((bakes(&hidden), hidden.solid.materials.len()), (0, 0));
    let plain = plan(&blinn::scene::builtin::load("default").unwrap(), SolidMode::Baked(32), DebugView::None);
    assert_eq!((bakes(&plain), plain.solid.materials.len()), (0, 0));
    assert!(SolidMode::parse(&["baked".into(), "0".into()]).is_err());
    assert!(SolidMode::parse(&["baked".into(), "257".into()]).is_err());
    assert!(SolidMode::parse(&["baked".into()]).is_err());
    assert_eq!(SolidMode::parse(&["baked".into(), "64".into()]).unwrap(), SolidMode::Baked(64));
}
