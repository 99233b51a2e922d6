//! Shadow maps against the f64 reference: `--debug shadow-factor` of builtin:shadows for each
//! casting light, compared pixel by pixel with ray-cast visibility (reference::shadow_factor)
//! by the shadow study's metrics. Bounds are stated per light, with the measured values.
//! The renders are small (192x108), where --point-faces coverage would give point lights
//! its 256-texel floor; the tests of bias and filters pin every map at --shadow-res
//! (`--point-faces full`, FULL below), and coverage sizing has its own test at a larger size.

mod common;

use blinn::gpu_scene::shadow_maps::{light_size_param, scene_bounds};
use blinn::plan::{FramePlan, PassKind};
use blinn::reference::shadow_factor::{shadow_factors_of, Emitter};
use blinn::reference::visibility::TriangleBvh;
use blinn::scene::{builtin, Camera, Light, LightKind, LightShadow, Mesh, MeshInstance, Scene};
use blinn::settings::{DebugView, PointFaces, Settings, ShadowDepth, ShadowFilter, TargetFormat};
use blinn::study::shadow_metrics::{compare, ShadowErrors};
use glam::{Mat4, Vec3};

const W: u32 = 192;
const H: u32 = 108;
/// Point lights' faces at --shadow-res, as the bounds below were measured.
const FULL: PointFaces = PointFaces::Full;

fn errors(light: usize, shadows: ShadowFilter) -> ShadowErrors {
    errors_of(&builtin::shadows_scene(), light, shadows).0
}

/// Renders `scene`'s shadow-factor view for `light` at W x H, checks that the passes run are
/// the plan's, and compares the view with the f64 reference. Also returns how many pixels
/// the reference shadows.
fn errors_of(scene: &Scene, light: usize, shadows: ShadowFilter) -> (ShadowErrors, usize) {
    errors_against(scene, light, shadows, Emitter::Point)
}

/// As errors_of, against the reference for `emitter`.
fn errors_against(scene: &Scene, light: usize, shadows: ShadowFilter, emitter: Emitter) -> (ShadowErrors, usize) {
    errors_with(
        scene,
        light,
        Settings { shadows, width: W, height: H, point_faces: FULL, ..Settings::default() },
        emitter,
    )
}

/// As errors_against, with the other settings (view and light aside) from `base`.
fn errors_with(scene: &Scene, light: usize, base: Settings, emitter: Emitter) -> (ShadowErrors, usize) {
    let shadows = base.shadows;
    let (w, h) = (base.width, base.height);
    let settings = Settings {
        debug: DebugView::ShadowFactor,
        debug_light: Some(light),
        target_format: TargetFormat::Rgba32F,
        ..base
    };
    let frame = common::render(scene, &settings); // checks validation and NaN/Inf
    let plan = FramePlan::build(scene, &settings, &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
    assert_eq!(frame.recorded, plan.passes.iter().map(|p| p.kind).collect::<Vec<_>>());
    // Background pixels (alpha 0) are left out; the reference has None there too.
    let test: Vec<f32> = frame.rgba.chunks_exact(4).map(|p| if p[3] > 0.0 { p[0] } else { f32::NAN }).collect();
    let bvh = TriangleBvh::from_scene(scene);
    let reference = shadow_factors_of(scene, &bvh, &scene.camera.unwrap(), (w, h), light, emitter).unwrap();
    let e = compare(&test, &reference, w, h).unwrap();
    println!("{}, light {light}, {shadows:?}: {e:?}", scene.name);
    (e, reference.iter().filter(|p| p.is_some_and(|p| p.factor == 0.0)).count())
}

/// Hard shadows of the sun, the spot and the grazing light at the default 2048 texels, over
/// the pixels each light reaches. Bounds, with the values measured when the test was
/// written: misclassified pixels (shadow edges, where a texel covers several pixels, and what
/// bias and normal offset move) under 0.5% (0.04%, 0.18%, 0.29%); acne, lit pixels
/// shadowed, under 0.5% (0.01%, 0.14%, 0.29%); peter-panning under 15% of the shadowed
/// pixels within 3 px of a contact (1.4%, 0.5%, 0.3%).
#[test]
fn hard_shadows_match_ray_cast_visibility() {
    for (light, bound) in [(0, 0.005), (1, 0.005), (3, 0.005)] {
        let e = errors(light, ShadowFilter::Hard);
        assert!(e.pixels > 3_000, "light {light}: only {} pixels compared", e.pixels);
        assert!(e.misclassified < bound, "light {light}: {e:?}");
        assert!(e.acne < 0.005, "light {light}: acne {e:?}");
        assert!(e.peter_panning < 0.15, "light {light}: peter-panning {e:?}");
    }
}

/// The point lamp's cube map (six faces in the atlas) against ray-cast visibility. Bounds,
/// with the values measured when the test was written: misclassified under 1% (0.03%),
/// acne under 0.5% (0.01%).
#[test]
fn point_light_cube_shadows_match_ray_cast_visibility() {
    let e = errors(2, ShadowFilter::Hard);
    assert!(e.pixels > 10_000, "only {} pixels compared", e.pixels);
    assert!(e.misclassified < 0.01 && e.acne < 0.005, "{e:?}");
}

/// PCSS against the soft reference: each light an extended emitter of the size the renderer
/// gives it (light_size_param), 8x8 stratified samples per pixel. In the penumbrae (where
/// the reference is strictly between 0 and 1), PCSS's mean absolute error is lower than hard
/// shadows' for the sun, the spot and the lamp (measured 0.17 against 0.27, 0.15 against
/// 0.25, 0.17 against 0.24); over every pixel the light reaches it stays under 2% (0.06%,
/// 1.0%, 1.6%), with acne under 1% (0.02%, 0.14%, 0.6%).
#[test]
fn pcss_approaches_the_area_light_reference() {
    let scene = builtin::shadows_scene();
    let bounds = scene_bounds(&scene);
    let mut results = Vec::new();
    for light in [0, 1, 2] {
        let l = &scene.lights[light];
        let emitter =
            Emitter::Area { size: light_size_param(&l.kind, l.shadow.size.map(f64::from), &bounds), samples: 8 };
        let (soft, _) = errors_against(&scene, light, ShadowFilter::Pcss, emitter);
        let (hard, _) = errors_against(&scene, light, ShadowFilter::Hard, emitter);
        results.push((light, soft, hard));
    }
    for (light, soft, hard) in results {
        assert!(soft.penumbra_pixels > 10, "light {light}: {soft:?}");
        assert!(soft.penumbra_mae < hard.penumbra_mae, "light {light}: pcss {soft:?}, hard {hard:?}");
        assert!(soft.mean_abs_error < 0.02 && soft.acne < 0.01, "light {light}: {soft:?}");
    }
}

/// Hard case: a point light inside a closed box. Its cube map sees only the box's inside,
/// so everything outside is in shadow: the reference shadows the whole ground in view (87%
/// of the pixels; the rest are the box's own faces, which see the light through their back),
/// and the renderer agrees on over 99% of the pixels (measured: all of them), with no NaN or
/// Inf (common::render).
#[test]
fn a_point_light_inside_an_object_shadows_everything_outside() {
    let at = Vec3::new(0.0, 1.0, 0.0);
    let mut scene = ground_and_cube("box", 0, Mat4::from_translation(at));
    scene.lights = vec![Light { kind: LightKind::Point { position: at }, ..sun(Vec3::NEG_Y) }];
    let (e, shadowed) = errors_of(&scene, 0, ShadowFilter::Hard);
    assert!(shadowed as f64 > 0.8 * e.pixels as f64, "{shadowed} of {} shadowed", e.pixels);
    assert!(e.misclassified < 0.01, "{e:?}");
}

/// `--shadow-depth d16`: 16-bit depth with the same bias factors (vkCmdSetDepthBias scales
/// the constant by the format's resolution). Bounds as for D32's hard shadows: misclassified
/// and acne under 0.5% for the sun, the spot and the lamp (measured 0.04%, 0.23%, 0.03%;
/// acne 0.01%, 0.02%, 0.01%). The spot's peter-panning grows from 0.5% to 3.6%: a unit of
/// D16 depth bias is a longer distance than one of D32's.
#[test]
fn d16_shadow_maps_match_ray_cast_visibility() {
    let scene = builtin::shadows_scene();
    let d16 = Settings {
        width: W,
        height: H,
        shadows: ShadowFilter::Hard,
        shadow_depth: ShadowDepth::D16,
        point_faces: FULL,
        ..Settings::default()
    };
    for light in [0, 1, 2] {
        let (e, _) = errors_with(&scene, light, d16.clone(), Emitter::Point);
        assert!(e.misclassified < 0.005 && e.acne < 0.005, "light {light}: {e:?}");
    }
}

/// PCF only blurs the edges: thresholded it classifies as the hard shadow does, and its mean
/// absolute error stays under 1% (measured 0.23% for pcf5 on the sun).
#[test]
fn pcf_stays_close_to_the_reference() {
    let e = errors(0, ShadowFilter::Pcf5);
    assert!(e.mean_abs_error < 0.01 && e.misclassified < 0.005, "{e:?}");
}

/// The bilinear filter (a comparison sampler's) blurs edges over one texel only: it too
/// classifies as the hard shadow does, and its mean absolute error stays under 1% (measured
/// 0.05% on the sun, against pcf5's 0.23%).
#[test]
fn bilinear_comparisons_stay_close_to_the_reference() {
    let e = errors(0, ShadowFilter::Bilinear);
    assert!(e.mean_abs_error < 0.01 && e.misclassified < 0.005, "{e:?}");
}

/// `--shadows off`: no shadow pass, and the shadow-factor view is 1 everywhere.
#[test]
fn shadows_off_runs_no_shadow_pass_and_lights_everything() {
    let scene = builtin::shadows_scene();
    let settings = Settings {
        width: 64,
        height: 36,
        shadows: ShadowFilter::Off,
        debug: DebugView::ShadowFactor,
        target_format: TargetFormat::Rgba32F,
        ..Settings::default()
    };
    let frame = common::render(&scene, &settings);
    assert_eq!(frame.recorded, [PassKind::Forward]);
    assert!(frame.rgba.chunks_exact(4).filter(|p| p[3] > 0.0).all(|p| p[0] == 1.0));
}

/// builtin:shadows' ground alone, plus a unit cube with `material` placed by `transform`.
fn ground_and_cube(name: &str, material: usize, transform: Mat4) -> Scene {
    let mut scene = builtin::shadows_scene();
    scene.instances.truncate(1); // the ground only
    scene.meshes.push(blinn::scene::shapes::unit_cube(name));
    scene.instances.push(MeshInstance { mesh: scene.meshes.len() - 1, material, transform });
    scene
}

fn sun(direction: Vec3) -> Light {
    Light {
        name: "sun".into(),
        kind: LightKind::Directional { direction },
        color: Vec3::ONE,
        intensity: 1.0,
        range: None,
        shadow: LightShadow::default(),
        attenuation: Default::default(),
    }
}

/// Hard case: the sun exactly parallel to +Y, the up vector a look-at would use. Bound as
/// for the sun above (0.5% misclassified, 0.5% acne).
#[test]
fn a_light_straight_down_is_an_ordinary_case() {
    let mut scene = builtin::shadows_scene();
    scene.lights = vec![sun(Vec3::NEG_Y)];
    let (e, _) = errors_of(&scene, 0, ShadowFilter::Hard);
    assert!(e.misclassified < 0.005 && e.acne < 0.005, "{e:?}");
}

/// Hard case: a caster outside the camera's view (a cube floating above it) still shadows
/// the ground in view: the directional map is fitted to what the camera sees, but its depth
/// spans the whole scene, so casters above the view are in it. Bound: 0.5%
/// misclassified, and the shadow is really there (over 200 shadowed pixels by the reference).
#[test]
fn casters_outside_the_view_still_cast() {
    let above = Mat4::from_translation(Vec3::new(0.0, 3.0, 0.0)) * Mat4::from_scale(Vec3::splat(0.5));
    let mut scene = ground_and_cube("overhead", 1, above);
    scene.lights = vec![sun(Vec3::NEG_Y)];
    // Looking down 20.6 degrees with a 30-degree field: the cube is 41 degrees above the axis.
    scene.camera = Some(Camera::look_at(Vec3::new(0.0, 1.5, 4.0), Vec3::ZERO, 30.0, 0.05));
    let (e, shadowed) = errors_of(&scene, 0, ShadowFilter::Hard);
    assert!(e.misclassified < 0.005, "{e:?}");
    assert!(shadowed > 200, "the overhead cube's shadow is not in view ({shadowed} pixels)");
}

/// Hard case: scene bounds of 1e5 with a unit cube. The camera sees the ground up to its
/// edge, 1e5 away, so even the map fitted to the view spends about 100 world units per texel
/// and the cube's shadow (under one texel) is lost: one map cannot serve both ends of such a
/// view (cascades could; blinn has none). Bound: finite output, no acne on the lit ground
/// (under 0.5%; measured 0.01%), and no more misclassified pixels than the shadow itself
/// covers (the reference's shadowed fraction plus 0.5%).
#[test]
fn huge_bounds_with_a_small_object_stay_finite_and_free_of_acne() {
    let mut scene = builtin::shadows_scene();
    scene.meshes[0] = blinn::scene::shapes::ground_plane("huge ground", 2e5, 4);
    scene.instances.truncate(3); // ground, sphere, cube
    scene.lights = vec![sun(Vec3::new(0.45, -1.0, -0.35).normalize())];
    let (e, shadowed) = errors_of(&scene, 0, ShadowFilter::Hard);
    let shadow = shadowed as f64 / e.pixels as f64;
    assert!(e.acne < 0.005, "{e:?}");
    assert!(e.misclassified <= shadow + 0.005, "{e:?} with {shadow} of the pixels in shadow");
}

/// Hard case: a scene of zero extent (every vertex at one point) renders, validated and
/// finite, with its shadow pass.
#[test]
fn a_scene_of_zero_extent_renders() {
    let mut scene = builtin::shadows_scene();
    let p = Vec3::new(0.5, 0.5, 0.5);
    scene.meshes = vec![Mesh {
        name: "point".into(),
        positions: vec![p; 3],
        normals: vec![Vec3::Y; 3],
        indices: vec![0, 1, 2],
        ..Mesh::default()
    }];
    scene.instances = vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }];
    let settings = Settings { width: 32, height: 18, ..Settings::default() };
    let frame = common::render(&scene, &settings);
    assert!(frame.recorded.iter().any(|k| matches!(k, PassKind::Shadow { .. })));
}

/// Textures, the shadow atlas and the environment's maps share the per-stage sampler limit
/// (32 on lavapipe). builtin:shadows has no environment, so the atlas is its only other
/// binding: with limit - 1 textures every casting light (the point lamp's six faces
/// included) keeps its shadow and validation stays silent; with limit textures the renderer
/// refuses the scene with a clear error instead of breaking the limit.
#[test]
fn the_shadow_atlas_and_textures_share_the_sampler_limit() {
    use blinn::scene::texture::{ImageData, SamplerDesc, Texture};
    let ctx = common::validated_context();
    let limit = ctx.info().max_per_stage_samplers as usize;
    let with_textures = |textures: usize| {
        let mut scene = builtin::shadows_scene();
        for i in 0..textures {
            scene.images.push(ImageData::new(format!("t{i}"), 1, 1, vec![200; 4]));
            scene.textures.push(Texture {
                name: format!("t{i}"),
                image: i,
                srgb: false,
                sampler: SamplerDesc::default(),
            });
        }
        scene
    };
    let settings = Settings { width: 64, height: 36, ..Settings::default() };
    let frame = {
        let mut renderer = blinn::renderer::Renderer::new(&ctx, &with_textures(limit - 1), &settings).unwrap();
        assert!(renderer.warnings().is_empty(), "{:?}", renderer.warnings());
        renderer.render().unwrap()
    };
    let shadow_passes = frame.recorded.iter().filter(|k| matches!(k, PassKind::Shadow { .. })).count();
    assert_eq!(shadow_passes, 4);
    let refused = blinn::renderer::Renderer::new(&ctx, &with_textures(limit), &settings).err().expect("over the limit");
    assert!(refused.to_string().contains("sampled images per shader stage"), "{refused}");
    common::assert_validation_clean(ctx);
}

/// `--debug shadow-map`: the sun's map is one tile, the lamp's six cube faces a 3x2 grid;
/// depths are normalised into [0.1, 1] where something was drawn and 0 elsewhere. The four
/// objects cover some of the sun's map (measured 1.2%: the flat ground under everything is
/// left out); with `--force-all`, which draws the ground too, much of it (over 30%,
/// measured 40%: the map is the square around the scene's bounding sphere). A light
/// without a map is a clear error.
#[test]
fn the_shadow_map_view_shows_each_light_s_tiles() {
    let ctx = common::validated_context();
    let mut scene = builtin::shadows_scene();
    scene.lights[3].shadow.cast = false;
    let settings = Settings { width: 32, height: 18, shadow_res: 64, ..Settings::default() };
    let covered = |settings: &Settings| {
        let mut renderer = blinn::renderer::Renderer::new(&ctx, &scene, settings).unwrap();
        renderer.render().unwrap();
        let (sun, w, h) = renderer.shadow_map_view(Some(0)).unwrap();
        assert_eq!((w, h), (64, 64));
        assert!(sun.chunks_exact(4).all(|p| p[0] == 0.0 || (0.1..=1.0).contains(&p[0])));
        sun.chunks_exact(4).filter(|p| p[0] > 0.0).count()
    };
    let objects = covered(&settings);
    assert!(objects > 64 * 64 / 100, "{objects} texels covered");
    let with_ground = covered(&Settings {
        derived: blinn::settings::Derived { force_all: true, ..Default::default() },
        ..settings.clone()
    });
    assert!(with_ground > 64 * 64 * 3 / 10, "{with_ground} texels covered");
    let mut renderer = blinn::renderer::Renderer::new(&ctx, &scene, &settings).unwrap();
    renderer.render().unwrap();
    let (_, w, h) = renderer.shadow_map_view(Some(2)).unwrap();
    assert_eq!((w, h), (192, 128));
    let err = renderer.shadow_map_view(Some(3)).expect_err("light 3 casts no shadow");
    assert!(err.to_string().contains("light 3 has no shadow map"), "{err}");
    drop(renderer);
    common::assert_validation_clean(ctx);
}

/// The default bias on the other scenes with shadows, hard shadows against ray casting for
/// each light. builtin:default (two point lights and a directional sky fill): misclassified
/// and acne under 0.5% (measured 0.23%, 0.37%, 0.19%; acne 0.20%, 0.24%, 0.18%). The
/// LightsPunctualLamp sample, at four times the pixels because the lamp is small in view:
/// its five point lights sit in and around the lamp, and the errors are where they light
/// its thin, curved stem at grazing angles, where shadow maps are weakest and n.l (the
/// light's weight in the shading) is small. Bounds: misclassified under 12%, acne under 10%
/// (measured 2.0%, 0%, 4.7%, 10.5%, 1.3%; acne 2.1%, 0%, 3.0%, 8.8%, 0.7%; the worst is
/// light 3, behind the lamp, which reaches only the stem's edges).
#[test]
fn default_bias_holds_on_the_default_scene_and_the_lamp_sample() {
    use blinn::scene::gltf::{load, LoadOptions};
    let lamp = "assets/gltf-samples/LightsPunctualLamp/glTF/LightsPunctualLamp.gltf";
    let mut lamp = load(std::path::Path::new(lamp), &LoadOptions::default()).unwrap().scene;
    // Seen from the front, level with the lamp's centre, as these bounds were measured (the
    // default view now looks from 25 degrees above).
    let (lo, hi) = lamp.bounds().unwrap();
    let (centre, radius) = ((lo + hi) * 0.5, (hi - lo).length() * 0.5);
    let distance = radius / 22.5f32.to_radians().sin();
    lamp.camera = Some(Camera::look_at(centre + Vec3::Z * distance, centre, 45.0, distance - radius));
    // The lamp fills little of that view: four times the pixels.
    for (scene, (w, h)) in [(builtin::default_scene(), (W, H)), (lamp, (4 * W, 4 * H))] {
        for light in 0..scene.lights.len() {
            let settings =
                Settings { width: w, height: h, shadows: ShadowFilter::Hard, point_faces: FULL, ..Settings::default() };
            let (e, _) = errors_with(&scene, light, settings, Emitter::Point);
            let (wrong, acne) = if scene.name.starts_with("builtin") { (0.005, 0.005) } else { (0.12, 0.10) };
            assert!(e.pixels > 1000, "{} light {light}: {e:?}", scene.name);
            assert!(e.misclassified < wrong && e.acne < acne, "{} light {light}: {e:?}", scene.name);
        }
    }
}

/// `scene` with every instance, light and the camera moved by `offset`.
fn moved(scene: &Scene, offset: Vec3) -> Scene {
    let mut moved = scene.clone();
    for inst in &mut moved.instances {
        inst.transform = Mat4::from_translation(offset) * inst.transform;
    }
    for light in &mut moved.lights {
        match &mut light.kind {
            LightKind::Point { position } | LightKind::Spot { position, .. } => *position += offset,
            LightKind::Directional { .. } => {}
        }
    }
    let camera = moved.camera.as_mut().expect("builtin:shadows has a camera");
    camera.eye += offset;
    camera.target += offset;
    moved
}

/// builtin:shadows moved 1e5 and 1e6 out along a diagonal keeps its hard shadows within the
/// bounds it has at the origin (hard_shadows_match_ray_cast_visibility and the lamp's): the
/// shadow views are rebased onto the render origin in f64 like everything else. The moved
/// scene is its own reference, since f32 rounds its positions (by up to 1/16 unit at 1e6).
#[test]
fn shadows_far_from_the_origin_hold_the_same_bounds() {
    for d in [1e5f32, 1e6] {
        let scene = moved(&builtin::shadows_scene(), Vec3::new(d, d, -d));
        for (light, bound) in [(0, 0.005), (1, 0.005), (2, 0.01), (3, 0.005)] {
            let (e, _) = errors_of(&scene, light, ShadowFilter::Hard);
            println!("at {d:e}, light {light}: {e:?}");
            assert!(e.pixels > 3_000, "at {d:e}, light {light}: only {} pixels compared", e.pixels);
            assert!(e.misclassified < bound, "at {d:e}, light {light}: {e:?}");
            assert!(e.acne < 0.005, "at {d:e}, light {light}: acne {e:?}");
        }
    }
}

/// `--point-faces coverage` (the default) on builtin:default at 640x360: its two point
/// lights' faces are sized by what they cover on screen (1.41-2.83 texels per pixel, at
/// least 256), and their hard shadows stay within twice the error of faces at --shadow-res
/// 2048 plus 0.3% of the pixels (measured: misclassified 0.33% and 0.66% against 0.23% and
/// 0.33%; acne 0.25% and 0.24% against 0.18% and 0.14%), from an atlas of a quarter the
/// texels or fewer (measured: 5.7 times fewer).
#[test]
fn coverage_sized_point_faces_stay_close_to_full_ones() {
    let scene = builtin::default_scene();
    let base = Settings { width: 640, height: 360, shadows: ShadowFilter::Hard, ..Settings::default() };
    let limits = blinn::plan::DeviceLimits::UNLIMITED;
    let texels = |s: &Settings| FramePlan::build(&scene, s, &limits).unwrap().shadow.atlas.used_texels();
    let full = Settings { point_faces: FULL, ..base.clone() };
    assert!(texels(&base) * 4 <= texels(&full), "{} against {}", texels(&base), texels(&full));
    for light in [0, 1] {
        let (sized, _) = errors_with(&scene, light, base.clone(), Emitter::Point);
        let (fixed, _) = errors_with(&scene, light, full.clone(), Emitter::Point);
        println!("light {light}: coverage {sized:?}, full {fixed:?}");
        assert!(sized.pixels > 50_000, "light {light}: {sized:?}");
        assert!(sized.misclassified < 2.0 * fixed.misclassified + 0.003, "light {light}: {sized:?} against {fixed:?}");
        assert!(sized.acne < 2.0 * fixed.acne + 0.003, "light {light}: {sized:?} against {fixed:?}");
    }
}
