use super::*;
use crate::plan::resources::Access;
use crate::scene::builtin;
use crate::settings::EnvMap;

fn plan(scene: &Scene, settings: &Settings) -> FramePlan {
    FramePlan::build(scene, settings, &DeviceLimits::UNLIMITED).unwrap()
}

fn once_kinds(plan: &FramePlan) -> Vec<PassKind> {
    plan.once.iter().map(|p| p.kind).collect()
}

#[test]
fn default_scene_plans_a_shadow_pass_for_each_light_then_forward() {
    let plan = plan(&builtin::default_scene(), &Settings::default());
    let kinds: Vec<PassKind> = plan.passes.iter().map(|p| p.kind).collect();
    // Lights 0 and 1 are point lights (six cube faces each), light 2 the directional fill.
    let shadow = |light, map| PassKind::Shadow { light, map };
    assert_eq!(kinds, [shadow(0, 0), shadow(1, 1), shadow(2, 2), PassKind::Forward]);
    assert!(plan.passes[0].reason.contains("six cube-face tiles"), "{}", plan.passes[0].reason);
    assert!(plan.passes[3].reason.contains("phong"), "{}", plan.passes[3].reason);
    // The first map clears the atlas, the others keep what is there.
    assert_eq!(plan.passes[0].uses[1], Use::new(Resource::SHADOW_ATLAS, Access::DepthTarget { keep: false }));
    assert_eq!(plan.passes[1].uses[1], Use::new(Resource::SHADOW_ATLAS, Access::DepthTarget { keep: true }));
    assert!(plan.passes[3].reads().contains(&"shadow atlas".to_string()));
    // Left out: screen-space AO (not asked for) and the environment, which the scene has
    // none of.
    let skipped: Vec<&str> = plan.skipped.iter().map(|s| s.effect).collect();
    assert_eq!(skipped, ["screen-space AO", "environment"], "{:?}", plan.skipped);
    assert!(plan.once.is_empty());
    assert_eq!(plan.shadow_lights(), [0, 1, 2]);
    assert!(plan.bindings.shadow_atlas && !plan.uses(Resource::ENV_CUBE));
}

#[test]
fn a_flat_ground_under_everything_is_left_out_and_alone_it_makes_no_shadow_pass() {
    // builtin:default's ground is under every object and every light.
    let plan_default = plan(&builtin::default_scene(), &Settings::default());
    assert!(plan_default.passes[0].reason.contains("leaves out 1 flat instance"), "{}", plan_default.passes[0].reason);
    // builtin:checkerboard is one flat quad under its light: nothing can cast.
    let scene = builtin::checkerboard_scene();
    let checker = plan(&scene, &Settings::default());
    assert!(checker.shadow_lights().is_empty());
    assert!(checker.skipped.iter().any(|s| s.reason.starts_with("nothing can shadow anything from light 0")));
    // --force-all draws it anyway.
    let forced = plan(
        &scene,
        &Settings {
            derived: crate::settings::Derived { force_all: true, ..Default::default() },
            ..Settings::default()
        },
    );
    assert_eq!(forced.shadow_lights(), [0]);
    assert!(!forced.passes[0].reason.contains("leaves out"));
}

#[test]
fn shadow_maps_beyond_the_largest_image_are_dropped_with_a_reason() {
    let scene = builtin::shadows_scene();
    let settings = Settings::default();
    assert_eq!(plan(&scene, &settings).shadow_lights(), [0, 1, 2, 3]);
    // Room for one tile and its guard ring: the sun's map alone.
    let drawn = settings.shadow_res + 2 * crate::shadow::atlas::GUARD;
    let one = DeviceLimits { max_image_dimension_2d: drawn, ..DeviceLimits::UNLIMITED };
    let limited = FramePlan::build(&scene, &settings, &one).unwrap();
    assert_eq!(limited.shadow_lights(), [0]);
    assert!(limited.warnings[0].starts_with("3 light(s) cast no shadow"), "{:?}", limited.warnings);
    assert_eq!(limited.skipped.iter().filter(|s| s.reason.contains("lower --shadow-res")).count(), 3);
    // No room at all: no shadow pass, and the forward pass reads no atlas.
    let none = DeviceLimits { max_image_dimension_2d: drawn - 1, ..DeviceLimits::UNLIMITED };
    let nothing = FramePlan::build(&scene, &settings, &none).unwrap();
    assert_eq!(nothing.passes.len(), 1);
    assert!(!nothing.passes[0].uses_resource(Resource::SHADOW_ATLAS));
    assert!(!nothing.bindings.shadow_atlas);
}

#[test]
fn more_textures_than_the_device_samples_is_an_unsupported_error() {
    let (scene, settings) = force_all(&builtin::mirror_scene(), &Settings::default());
    let few = DeviceLimits { sampled_images_per_stage: 2, ..DeviceLimits::UNLIMITED };
    let err = FramePlan::build(&scene, &settings, &few).unwrap_err();
    assert!(matches!(err, Error::Unsupported(_)) && err.to_string().contains("2 sampled images"), "{err}");
}

#[test]
fn shadows_off_or_no_caster_means_no_shadow_pass_and_says_why() {
    let scene = builtin::shadows_scene();
    let off = plan(&scene, &Settings { shadows: ShadowFilter::Off, ..Settings::default() });
    assert_eq!(off.passes.len(), 1);
    assert_eq!(off.skipped[0].reason, "--shadows off");
    let mut quiet = scene.clone();
    for l in &mut quiet.lights {
        l.shadow.cast = false;
    }
    let quiet_plan = plan(&quiet, &Settings::default());
    assert!(quiet_plan.shadow_lights().is_empty());
    assert_eq!(quiet_plan.skipped.iter().filter(|s| s.effect == "shadow").count(), quiet.lights.len());
    assert!(quiet_plan.skipped[0].reason.contains("cast_shadows = false"), "{:?}", quiet_plan.skipped);
}

#[test]
fn force_all_turns_every_effect_on() {
    let scene = builtin::mirror_scene();
    let (forced, settings) = force_all(&scene, &Settings { shadows: ShadowFilter::Off, ..Settings::default() });
    let forced_plan = plan(&forced, &settings);
    assert_eq!(forced_plan.shadow_lights(), [0]);
    assert!(forced_plan.has(PassKind::Skybox));
    assert!(!forced.textures.is_empty());
    let (forced, settings) = force_all(&builtin::sphere_scene(), &Settings::default());
    let forced_plan = plan(&forced, &settings);
    let env = [PassKind::Mips(MipTarget::EnvLatLong), PassKind::Environment, PassKind::Mips(MipTarget::EnvCube)];
    assert_eq!(once_kinds(&forced_plan), env);
    assert!(
        forced_plan.skipped.iter().all(|s| s.effect != "environment" && s.effect != "shadow"),
        "{:?}",
        forced_plan.skipped
    );
}

/// A pass whose output nothing reads is culled: the UV view shows no lighting, so no
/// shadow map is rendered and no material keeps its reflection; the shadow-factor view
/// reads the maps, so they stay, and so does the shadow-map view, which shows the atlas.
#[test]
fn debug_views_without_lighting_cull_the_shadow_passes() {
    let uv = Settings { debug: DebugView::Uv, ..Settings::default() };
    let uv_plan = plan(&builtin::shadows_scene(), &uv);
    assert!(uv_plan.shadow_lights().is_empty());
    assert!(!uv_plan.bindings.shadow_atlas);
    assert!(uv_plan.skipped[0].reason.contains("--debug uv shows no lighting"), "{:?}", uv_plan.skipped);
    let mirror = builtin::mirror_scene();
    assert!(plan(&mirror, &uv).variants.iter().all(|v| !v.features.reflects));
    for debug in [DebugView::ShadowFactor, DebugView::ShadowMap] {
        let settings = Settings { debug, ..Settings::default() };
        assert_eq!(plan(&builtin::shadows_scene(), &settings).shadow_lights(), [0, 1, 2, 3], "{debug:?}");
    }
}

/// The lat-long source is converted into the cube only when something reads the cube:
/// `--env-map spherical` culls the conversion and the cube's mips, with the reason.
#[test]
fn the_environment_passes_run_only_for_images_something_reads() {
    let mirror = builtin::mirror_scene();
    let full = plan(&mirror, &Settings::default());
    let env = [PassKind::Mips(MipTarget::EnvLatLong), PassKind::Environment, PassKind::Mips(MipTarget::EnvCube)];
    assert_eq!(once_kinds(&full), env);
    assert_eq!(full.once[1].writes(), ["environment cube (level 0)"]);
    let spherical = plan(&mirror, &Settings { env_map: EnvMap::Spherical, ..Settings::default() });
    assert_eq!(once_kinds(&spherical), [PassKind::Mips(MipTarget::EnvLatLong)]);
    let culled: Vec<&SkippedEffect> =
        spherical.skipped.iter().filter(|s| s.reason.contains("environment cube")).collect();
    assert_eq!(culled.len(), 2, "{:?}", spherical.skipped);
    assert!(culled[0].reason.contains("--env-map spherical"), "{:?}", culled);
    // The plan's images are the bindings' images, whatever the settings.
    for settings in [Settings::default(), Settings { env_map: EnvMap::Spherical, ..Settings::default() }] {
        for (name, _) in builtin::BUILTINS {
            let scene = builtin::load(name).unwrap();
            let p = plan(&scene, &settings);
            assert_eq!(p.uses(Resource::ENV_CUBE), p.bindings.env_cube, "{name}");
            assert_eq!(p.uses(Resource::ENV_LAT_LONG), p.bindings.env_lat_long_image, "{name}");
            assert_eq!(p.uses(Resource::SHADOW_ATLAS), p.bindings.shadow_atlas, "{name}");
        }
    }
}

#[test]
fn a_scene_without_lights_says_so() {
    let mut scene = builtin::sphere_scene();
    scene.lights.clear();
    let lightless = plan(&scene, &Settings::default());
    let skipped: Vec<&str> = lightless.skipped.iter().map(|s| s.effect).collect();
    assert_eq!(skipped, ["direct lighting", "screen-space AO", "environment"]);
}

#[test]
fn the_occlusion_map_is_sampled_only_under_ambient_light() {
    let mut scene = builtin::sphere_scene();
    scene.images.push(crate::scene::texture::ImageData::new("ao", 1, 1, vec![128, 0, 0, 255]));
    scene.textures.push(crate::scene::texture::Texture {
        name: "ao".into(),
        image: scene.images.len() - 1,
        srgb: false,
        sampler: Default::default(),
    });
    for m in &mut scene.materials {
        m.occlusion_texture = Some(crate::scene::texture::TextureRef {
            texture: scene.textures.len() - 1,
            texcoord: 0,
            transform: glam::Mat3::IDENTITY,
        });
    }
    let occlusion = |scene: &Scene, settings: &Settings| {
        scene.materials.iter().any(|m| features::material_features(m, scene, settings).occlusion_map)
    };
    scene.ambient = glam::Vec3::splat(0.1);
    assert!(occlusion(&scene, &Settings::default()));
    // --ambient 0 0 0 and a scene without ambient light both leave it out.
    assert!(!occlusion(&scene, &Settings { ambient: Some(glam::Vec3::ZERO), ..Settings::default() }));
    scene.ambient = glam::Vec3::ZERO;
    assert!(!occlusion(&scene, &Settings::default()));
    assert!(occlusion(&scene, &Settings { ambient: Some(glam::Vec3::ONE), ..Settings::default() }));
}

/// One flat instance needs no depth buffer (a plane cannot hide part of itself): the mipmap
/// quad and the checkerboard have none, nor does a scene without meshes; a second instance,
/// a non-flat mesh, SSAO or --force-all bring it back.
#[test]
fn only_scenes_that_can_hide_something_get_a_depth_buffer() {
    let has_depth = |scene: &Scene, settings: &Settings| {
        let plan = plan(scene, settings);
        let forward = plan.passes.iter().find(|p| p.kind == PassKind::Forward).unwrap();
        let writes_depth = forward.uses.iter().any(|u| u.resource == Resource::DEPTH);
        assert_eq!(writes_depth, plan.bindings.forward_depth);
        assert_eq!(writes_depth, plan.uses(Resource::DEPTH));
        writes_depth
    };
    let defaults = Settings::default();
    for name in ["wgpu-mipmap", "checkerboard"] {
        assert!(!has_depth(&builtin::load(name).unwrap(), &defaults), "builtin:{name}");
    }
    assert!(!has_depth(&Scene::default(), &defaults));
    let quad = builtin::load("checkerboard").unwrap();
    let forced =
        Settings { derived: crate::settings::Derived { force_all: true, ..Default::default() }, ..Default::default() };
    assert!(has_depth(&quad, &forced));
    // SSAO reads the depth, and a sky drawn after the geometry tests it.
    let bindings = plan(&quad, &defaults).bindings;
    let ssao = crate::plan::features::SceneBindings { ssao: true, ..bindings };
    assert!(crate::plan::features::forward_needs_depth(&quad, &defaults, &ssao, false));
    assert!(crate::plan::features::forward_needs_depth(&quad, &defaults, &bindings, true), "tessellated");
    let mut two = quad.clone();
    let mut second = two.instances[0].clone();
    second.transform = glam::Mat4::from_translation(glam::Vec3::Z) * second.transform;
    two.instances.push(second);
    assert!(has_depth(&two, &defaults), "two quads can hide each other");
    for name in ["default", "wgpu-shadow", "wgpu-skybox", "sphere"] {
        assert!(has_depth(&builtin::load(name).unwrap(), &defaults), "builtin:{name}");
    }
}
