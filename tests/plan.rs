//! The frame plan against what the renderer does: for every built-in scene, with and
//! without --force-all, the passes recorded in a frame are the plan's, in order; `blinn plan` prints it as text and JSON.

mod common;

use blinn::plan::{FramePlan, PassKind};
use blinn::scene::builtin;
use blinn::settings::{DebugView, Settings, ShadowFilter};

#[test]
fn every_builtin_records_exactly_its_plan() {
    for (name, _) in builtin::BUILTINS {
        let scene = builtin::load(name).unwrap();
        let variants = [
            (ShadowFilter::Pcf3, DebugView::None),
            (ShadowFilter::Off, DebugView::None),
            (ShadowFilter::Pcf3, DebugView::Uv),
        ];
        for (shadows, debug) in variants {
            let settings = Settings { width: 64, height: 36, shadows, debug, ..Settings::default() };
            let plan = FramePlan::build(&scene, &settings, &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
            let frame = common::render(&scene, &settings);
            let planned: Vec<PassKind> = plan.passes.iter().map(|p| p.kind).collect();
            assert_eq!(
                frame.recorded,
                planned,
                "builtin:{name} with --shadows {} --debug {}",
                shadows.name(),
                debug.name()
            );
            if debug == DebugView::Uv {
                assert!(plan.shadow_lights().is_empty(), "the UV view reads no shadow map");
            }
        }
        // --force-all: every effect on. builtin:wgpu-mipmap's forced shaders once crashed
        // LLVM (a SIGSEGV in EarlyCSE) while the environment cube's binding followed the
        // texture array's; src/shader_interface.rs (BINDING_ENV_CUBE) says why it now comes first.
        let base = Settings { width: 64, height: 36, ..Settings::default() };
        let (scene, settings) = blinn::plan::force_all(&scene, &base);
        let plan = FramePlan::build(&scene, &settings, &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
        let frame = common::render(&scene, &settings);
        assert_eq!(frame.recorded, plan.passes.iter().map(|p| p.kind).collect::<Vec<_>>(), "builtin:{name} forced");
    }
}

#[test]
fn blinn_plan_prints_text_and_json() {
    let run = common::blinn(&["plan", "builtin:mirror", "--json"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).expect("blinn plan --json prints JSON");
    assert_eq!(v["schema"], "blinn-plan/1");
    let kinds: Vec<&str> = v["passes"].as_array().unwrap().iter().map(|p| p["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["forward", "skybox"]);
    let once: Vec<&str> = v["once"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(once, ["mip chains: environment lat-long", "environment", "mip chains: environment cube"]);
    let run = common::blinn(&["plan", "builtin:shadows", "--shadows", "off"]);
    let text = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success());
    assert!(text.contains("shadow: skipped, --shadows off"), "{text}");
    assert!(text.contains("1. forward:"), "{text}");
    // The plan is built for a device: naming none that exists is a usage error.
    let run = common::blinn(&["plan", "--device", "no such device"]);
    assert_eq!(run.status.code(), Some(2), "{}", String::from_utf8_lossy(&run.stderr));
}

/// Shadow maps are rendered in the first frame and reused while nothing changes: the second
/// frame records only the forward pass and shows the same picture; after invalidate_shadows
/// the shadow passes run again.
#[test]
fn shadow_maps_are_rendered_once_until_something_changes() {
    let ctx = common::validated_context();
    let scene = builtin::shadows_scene();
    let settings = Settings { width: 64, height: 36, ..Settings::default() };
    let (first, second, third) = {
        let mut renderer = blinn::renderer::Renderer::new(&ctx, &scene, &settings).unwrap();
        let first = renderer.render().unwrap();
        let second = renderer.render().unwrap();
        renderer.invalidate_shadows();
        let third = renderer.render().unwrap();
        (first, second, third)
    };
    common::assert_validation_clean(ctx);
    let shadow_passes =
        |f: &blinn::renderer::Frame| f.recorded.iter().filter(|k| matches!(k, PassKind::Shadow { .. })).count();
    assert_eq!(shadow_passes(&first), 4);
    assert_eq!(second.recorded, [PassKind::Forward]);
    assert_eq!(first.rgba, second.rgba, "the reused maps give the same picture");
    assert_eq!(shadow_passes(&third), 4);
    assert_eq!(third.rgba, first.rgba);
}

/// Names of the live device allocations (gpu-allocator's report): what the renderer made.
fn allocations(ctx: &blinn::gpu::Context) -> Vec<String> {
    ctx.memory_report().allocations.iter().map(|a| a.name.clone()).collect()
}

fn allocated_with(scene: &blinn::scene::Scene, settings: &Settings) -> (Vec<String>, blinn::plan::FramePlan) {
    let ctx = common::validated_context();
    let (names, plan) = {
        let mut renderer = blinn::renderer::Renderer::new(&ctx, scene, settings).unwrap();
        renderer.render().unwrap();
        (allocations(&ctx), renderer.plan().clone())
    };
    common::assert_validation_clean(ctx);
    (names, plan)
}

/// No shadow caster, no shadow image: builtin:mirror's sun casts none, and builtin:shadows
/// with --shadows off has none either; with its four casters it has the atlas.
#[test]
fn a_scene_without_shadow_casters_allocates_no_shadow_image() {
    let small = Settings { width: 64, height: 36, ..Settings::default() };
    let has_atlas = |names: &[String]| names.iter().any(|n| n.contains("shadow"));
    let (names, _) = allocated_with(&builtin::mirror_scene(), &small);
    assert!(!has_atlas(&names), "{names:?}");
    let off = Settings { shadows: ShadowFilter::Off, ..small.clone() };
    let (names, _) = allocated_with(&builtin::shadows_scene(), &off);
    assert!(!has_atlas(&names), "{names:?}");
    let (names, _) = allocated_with(&builtin::shadows_scene(), &small);
    assert!(has_atlas(&names), "the casting scene has its atlas: {names:?}");
}

/// No environment, no cube map and no environment pass; an environment read as a lat-long
/// map (--env-map spherical) gets no cube either, and a cube-mapped one gets its cube.
#[test]
fn no_environment_means_no_cube_map_and_no_environment_pass() {
    use blinn::settings::EnvMap;
    let small = Settings { width: 64, height: 36, ..Settings::default() };
    let env_images = |names: &[String]| names.iter().filter(|n| n.contains("environment")).cloned().collect::<Vec<_>>();
    let (names, plan) = allocated_with(&builtin::default_scene(), &small);
    assert!(env_images(&names).is_empty(), "{names:?}");
    assert!(plan.once.iter().all(|p| p.kind != PassKind::Environment));
    assert!(!plan.has(PassKind::Skybox));
    let (names, plan) = allocated_with(&builtin::mirror_scene(), &small);
    assert!(env_images(&names).iter().any(|n| n.contains("cube")), "{names:?}");
    assert!(plan.has(PassKind::Environment));
    let spherical = Settings { env_map: EnvMap::Spherical, ..small };
    let (names, plan) = allocated_with(&builtin::mirror_scene(), &spherical);
    let env = env_images(&names);
    assert!(!env.is_empty() && env.iter().all(|n| !n.contains("cube")), "{env:?}");
    assert!(!plan.has(PassKind::Environment), "nothing reads a cube, so nothing converts into one");
    assert!(
        plan.skipped.iter().any(|s| s.reason.starts_with("nothing reads the environment cube")),
        "{:?}",
        plan.skipped
    );
}

/// Two emissive quads: a 16x16 texture stretched over most of a 160x90 view (about 0.15
/// texels per pixel) and a 256x256 one on a small quad (about 6 texels per pixel). Only the
/// second gets a mip chain; the plan says why the first has none, and the picture equals
/// the one rendered with every chain built (--force-all's textures), since a magnified
/// texture is read at level 0 anyway.
#[test]
fn a_texture_that_is_never_minified_gets_no_mip_blits() {
    use blinn::scene::texture::{ImageData, SamplerDesc, Texture, TextureRef};
    use blinn::scene::{Camera, Material, MeshInstance, Scene};
    use glam::{Mat4, Vec3};
    let pattern = |name: &str, n: u32| {
        let rgba8 = (0..n * n)
            .flat_map(|i| if (i % n + i / n) % 2 == 0 { [230, 40, 40, 255] } else { [20, 20, 200, 255] })
            .collect();
        ImageData::new(name, n, n, rgba8)
    };
    let quad = common::quad_mesh(common::UPRIGHT_UVS);
    let emissive = |name: &str, texture: usize| Material {
        emissive: Vec3::ONE,
        emissive_texture: Some(TextureRef::new(texture, 0)),
        ..Material::blinn_phong(name, Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 1.0)
    };
    let texture =
        |name: &str, image: usize| Texture { name: name.into(), image, srgb: false, sampler: SamplerDesc::default() };
    let scene = Scene {
        name: "magnified and minified".into(),
        meshes: vec![quad],
        materials: vec![emissive("near", 0), emissive("far", 1)],
        images: vec![pattern("coarse", 16), pattern("fine", 256)],
        textures: vec![texture("coarse", 0), texture("fine", 1)],
        instances: vec![
            MeshInstance { mesh: 0, material: 0, transform: Mat4::from_translation(Vec3::new(-0.4, 0.0, 0.0)) },
            MeshInstance {
                mesh: 0,
                material: 1,
                transform: Mat4::from_translation(Vec3::new(1.1, 0.3, 0.1)) * Mat4::from_scale(Vec3::splat(0.2)),
            },
        ],
        camera: Some(Camera::look_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, 45.0, 0.1)),
        ..Scene::default()
    };
    let settings = Settings { width: 160, height: 90, shadows: ShadowFilter::Off, ..Settings::default() };
    let plan = FramePlan::build(&scene, &settings, &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
    assert_eq!(plan.once[0].kind, PassKind::Mips(blinn::plan::MipTarget::Textures));
    assert!(plan.once[0].reason.contains("1 of 2"), "{}", plan.once[0].reason);
    let why = plan.skipped.iter().find(|s| s.effect == "mip chain").expect("the coarse texture's chain is skipped");
    assert!(why.reason.contains("'coarse'") && why.reason.contains("never minified"), "{}", why.reason);

    let ctx = common::validated_context();
    let render_levels = |settings: &Settings| {
        let mut renderer = blinn::renderer::Renderer::new(&ctx, &scene, settings).unwrap();
        (renderer.render().unwrap().rgba, renderer.texture_levels())
    };
    let (derived, levels) = render_levels(&settings);
    assert_eq!(levels, [("coarse (linear)".to_string(), 1), ("fine (linear)".to_string(), 9)]);
    let forced =
        Settings { derived: blinn::settings::Derived { force_all: true, ..Default::default() }, ..settings.clone() };
    let (all_chains, levels) = render_levels(&forced);
    assert_eq!(levels[0].1, 5, "--force-all builds every chain");
    assert_eq!(derived, all_chains, "a chain the camera never reads changes no pixel");
    common::assert_validation_clean(ctx);
}

/// `blinn plan` cannot disagree with what runs: the renderer's plan is the one built from the
/// scene, the settings and the device's limits; `blinn plan --json` prints exactly it; and a
/// frame records exactly its passes.
#[test]
fn blinn_plan_prints_the_plan_that_runs() {
    use blinn::plan::DeviceLimits;
    let ctx = common::validated_context();
    let cases: [(&str, &[&str]); 4] = [
        ("shadows", &[]),
        ("shadows", &["--debug", "uv"]),
        ("mirror", &["--env-map", "spherical"]),
        ("checkerboard", &["--shading", "gouraud"]),
    ];
    for (name, flags) in cases {
        let scene = builtin::load(name).unwrap();
        let mut args = vec!["plan", "--json", "--width", "64", "--height", "36"];
        args.extend_from_slice(flags);
        let builtin_name = format!("builtin:{name}");
        args.insert(1, &builtin_name);
        // The CLI's plan is a PNG render's: the 8-bit target where nothing HDR follows.
        let settings = settings_of(flags);
        let limits = blinn::renderer::device_limits(&ctx);
        assert_ne!(limits, DeviceLimits::UNLIMITED);
        let (plan, recorded) = {
            let mut renderer = blinn::renderer::Renderer::new(&ctx, &scene, &settings).unwrap();
            let frame = renderer.render().unwrap();
            (renderer.plan().clone(), frame.recorded)
        };
        assert_eq!(plan, FramePlan::build(&scene, &settings, &limits).unwrap(), "{args:?}");
        assert_eq!(recorded, plan.passes.iter().map(|p| p.kind).collect::<Vec<_>>(), "{args:?}");
        let run = common::blinn(&args);
        assert!(run.status.success(), "{args:?}: {}", String::from_utf8_lossy(&run.stderr));
        let printed: serde_json::Value = serde_json::from_slice(&run.stdout).expect("blinn plan --json prints JSON");
        assert_eq!(printed, blinn::plan::report::to_json(&plan, &scene, &settings), "{args:?}");
    }
    common::assert_validation_clean(ctx);
}

/// The settings the CLI makes from `flags` (with --width 64 --height 36), for a PNG render.
fn settings_of(flags: &[&str]) -> Settings {
    let mut settings = blinn::flags::parse::<Settings>(flags).unwrap();
    (settings.width, settings.height) = (64, 36);
    settings.derived.eight_bit_output = true;
    settings
}

/// What one image is: name, format, size, slices or layers, levels and usage.
type ImageFacts = (String, ash::vk::Format, (u32, u32, u32, u32), u32, ash::vk::ImageUsageFlags);

/// The renderer makes its images from the plan's table and from nothing else: every image it
/// holds is an image of a resource of the plan, made as the plan describes it (name, format,
/// size, layers, levels, usage), and every image the plan describes exists; `blinn plan`
/// lists the same table.
#[test]
fn the_renderer_makes_exactly_the_images_the_plan_describes() {
    use blinn::gpu_scene::conv;
    use blinn::plan::resources::Shape;
    let ctx = common::validated_context();
    let cases: [(&str, &[&str]); 10] = [
        ("default", &[]),
        ("shadows", &["--shadows", "pcss"]),
        ("mirror", &[]),
        ("mirror", &["--env-map", "spherical"]),
        ("checkerboard", &["--filter", "trilinear", "--mips", "blit"]),
        ("marble", &["--solid", "baked", "8"]),
        ("volume", &[]),
        ("ao", &["--ao", "ssao", "--ao-resolution", "half"]),
        ("wgpu-skybox", &[]),
        ("default", &["--debug", "uv"]),
    ];
    for (name, flags) in cases {
        let scene = builtin::load(name).unwrap();
        let mut settings = blinn::flags::parse::<Settings>(flags).unwrap();
        (settings.width, settings.height) = (64, 36);
        let renderer = blinn::renderer::Renderer::new(&ctx, &scene, &settings).unwrap();
        let plan = renderer.plan();
        let mut made: Vec<(String, Vec<ImageFacts>)> = renderer
            .frame_images()
            .iter()
            .filter(|(_, images)| !images.is_empty())
            .map(|(r, images)| {
                let facts = images.iter().map(|i| {
                    let size = (i.extent().width, i.extent().height, i.depth(), i.layers());
                    (i.name().to_string(), i.format(), size, i.mip_levels(), i.usage())
                });
                (r.name().to_string(), facts.collect())
            })
            .collect();
        let mut planned: Vec<(String, Vec<ImageFacts>)> = plan
            .images
            .iter()
            .filter(|(_, specs)| !specs.is_empty())
            .map(|(r, specs)| {
                let facts = specs.iter().map(|s| {
                    let depth = if let Shape::Volume { depth } = s.shape { depth } else { 1 };
                    let format = conv::format(s.format);
                    (s.name.clone(), format, (s.width, s.height, depth, s.layers()), s.levels, conv::usage(s.usage))
                });
                (r.name().to_string(), facts.collect())
            })
            .collect();
        made.sort();
        planned.sort();
        assert_eq!(made, planned, "builtin:{name} {flags:?}");
        assert!(made.iter().any(|(r, _)| r == "hdr colour"), "builtin:{name}: the colour target");
        // Every image is read back by captures; uploaded ones are written from the host.
        for (_, images) in &made {
            assert!(images.iter().all(|i| i.4.contains(ash::vk::ImageUsageFlags::TRANSFER_SRC)), "{images:?}");
        }
        let listed = blinn::plan::report::resources(plan, &scene);
        for (resource, _) in &planned {
            assert!(listed.iter().any(|r| r.name.starts_with(resource.as_str())), "{resource}: {listed:?}");
        }
    }
    common::assert_validation_clean(ctx);
}

/// A file without a camera is framed from the front and above, and a file whose metals have
/// nothing to reflect gets blinn's neutral studio: `blinn plan` says both, with why, and
/// `--env none` leaves the studio out.
#[test]
fn blinn_plan_says_when_it_framed_the_view_and_added_the_studio() {
    let suzanne = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/gltf-samples/Suzanne/glTF/Suzanne.gltf");
    let run = common::blinn(&["plan", suzanne]);
    let text = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(
        text.contains("the scene has no camera: this one frames its bounds from the front, 25 degrees above"),
        "{text}"
    );
    assert!(text.contains("environment: blinn's neutral studio, added: 1 metallic material(s)"), "{text}");
    assert!(text.contains("skybox:"), "the studio is drawn as the sky: {text}");
    let run = common::blinn(&["plan", suzanne, "--env", "none", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).expect("JSON");
    assert_eq!(v["environment_added"], serde_json::Value::Null);
    assert_eq!(v["view"]["framed"], true);
    let kinds: Vec<&str> = v["passes"].as_array().unwrap().iter().map(|p| p["kind"].as_str().unwrap()).collect();
    assert!(!kinds.contains(&"skybox"), "{kinds:?}");
    // A dielectric file (the Duck, which has a camera) gets neither.
    let duck = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/gltf-samples/Duck/glTF/Duck.gltf");
    let v: serde_json::Value = serde_json::from_slice(&common::blinn(&["plan", duck, "--json"]).stdout).unwrap();
    assert_eq!((v["environment_added"].clone(), v["view"]["framed"].clone()), (serde_json::Value::Null, false.into()));
}
