//! A command's scene and settings from render's flags, shared by render, plan, capture, view
//! and bench: the scene loaded, --env applied, the settings built and checked.

use super::args::RenderArgs;
use blinn::scene::gltf::{self, LoadOptions, LoadTimings};
use blinn::scene::{builtin, Camera, Scene};
use blinn::settings::Settings;
use std::path::Path;

/// A command's scene and settings, with what loading the scene took.
pub struct Prepared {
    /// The scene as given on the command line (builtin:default when none was).
    pub scene_name: String,
    pub scene: Scene,
    pub settings: Settings,
    /// None for a built-in scene.
    pub load_timings: Option<LoadTimings>,
}

impl Prepared {
    /// For a frame that ends as 8-bit sRGB (a PNG, or a bench standing for one):
    /// `--hdr-format auto` then lets the plan pick srgb8 where nothing HDR follows the
    /// forward pass, so the target holds the PNG's codes at half RGBA16F's bytes.
    pub fn ending_as_8_bit(mut self) -> Prepared {
        self.settings.derived.eight_bit_output = true;
        self
    }
}

/// Loads the scene, applies --env and, if `force_all`, --force-all's effects; prints the
/// warnings.
pub fn prepare(args: &RenderArgs, force_all: bool) -> anyhow::Result<Prepared> {
    // --volume without a scene: the volume alone.
    let alone = args.scene.is_none() && args.volume.volume.is_some();
    let scene_name = match (&args.scene, &args.volume.volume) {
        (Some(s), _) => s.clone(),
        (None, Some(v)) => v.display().to_string(),
        (None, None) => "builtin:default".into(),
    };
    let LoadedScene { mut scene, mut warnings, load_timings } = if alone {
        LoadedScene {
            scene: Scene { name: scene_name.clone(), ..Scene::default() },
            warnings: Vec::new(),
            load_timings: None,
        }
    } else {
        load_scene(&scene_name, args)?
    };
    args.volume.add_to(&mut scene)?;
    args.volume.override_looks(&mut scene);
    warnings.extend(apply_env_arg(args, &mut scene)?);
    let mut settings = settings_from(args, &mut scene)?;
    if force_all && args.force_all {
        (scene, settings) = blinn::plan::force_all(&scene, &settings);
    }
    for warning in &warnings {
        eprintln!("blinn: warning: {scene_name}: {warning}");
    }
    Ok(Prepared { scene_name, scene, settings, load_timings })
}

/// A loaded scene, with what the user should be told and how long loading took.
struct LoadedScene {
    scene: Scene,
    warnings: Vec<String>,
    load_timings: Option<LoadTimings>,
}

fn load_scene(name: &str, args: &RenderArgs) -> blinn::Result<LoadedScene> {
    if let Some(builtin_name) = name.strip_prefix("builtin:") {
        if args.scene_index.is_some() {
            return Err(blinn::Error::Usage("--scene selects a scene of a glTF file, not of a built-in".into()));
        }
        let scene = builtin::load(builtin_name)?;
        return Ok(LoadedScene { scene, warnings: Vec::new(), load_timings: None });
    }
    let path = Path::new(name);
    if !path.exists() {
        return Err(blinn::Error::bad_input(path, "no such file"));
    }
    let options = LoadOptions { scene: args.scene_index, normals: args.normals };
    let loaded = gltf::load(path, &options)?;
    Ok(LoadedScene { scene: loaded.scene, warnings: loaded.warnings, load_timings: Some(loaded.timings) })
}

/// `--env`: replaces (or with `none` drops) the scene's environment; returns any warning.
fn apply_env_arg(args: &RenderArgs, scene: &mut Scene) -> blinn::Result<Option<String>> {
    match args.env.as_deref() {
        None => Ok(None),
        Some("none") => {
            scene.environment = None;
            Ok(None)
        }
        Some(file) => {
            let (env, warning) = blinn::scene::environment_files::load(Path::new(file))?;
            scene.environment = Some(env);
            Ok(warning)
        }
    }
}

fn settings_from(args: &RenderArgs, scene: &mut Scene) -> blinn::Result<Settings> {
    select_camera(args, scene)?;
    let mut settings = args.settings.clone();
    blinn::plan::features::apply_bump(settings.bump, &mut scene.materials);
    // A camera's aspect ratio sets the default width; the render size always sets the aspect.
    let aspect = scene.camera.and_then(|c| c.aspect_ratio).filter(|a| a.is_finite() && *a > 0.0);
    settings.height = args.height.unwrap_or(720);
    settings.width = args.width.unwrap_or_else(|| match aspect {
        Some(a) => ((settings.height as f32 * a).round() as u32).clamp(1, blinn::settings::MAX_DIMENSION),
        None => 1280,
    });
    settings.camera = camera_override(args, scene);
    settings.derived.free_camera = args.free_camera;
    Ok(settings)
}

/// `--camera N`: the file's camera N becomes the scene's.
fn select_camera(args: &RenderArgs, scene: &mut Scene) -> blinn::Result<()> {
    let Some(n) = args.camera else { return Ok(()) };
    let Some(camera) = scene.cameras.get(n) else {
        return Err(blinn::Error::Usage(format!(
            "--camera {n}: the scene has {} camera(s){}",
            scene.cameras.len(),
            if scene.cameras.is_empty() { "" } else { ", numbered from 0" }
        )));
    };
    scene.camera = Some(*camera);
    Ok(())
}

/// `--eye`, `--target`, `--up` and `--fov`: the scene's camera with those replaced.
fn camera_override(args: &RenderArgs, scene: &Scene) -> Option<Camera> {
    if args.eye.is_none() && args.target.is_none() && args.up.is_none() && args.fov.is_none() {
        return None;
    }
    let base = scene.camera_or_default();
    Some(Camera {
        eye: args.eye.unwrap_or(base.eye),
        target: args.target.unwrap_or(base.target),
        up: args.up.unwrap_or(base.up),
        yfov_degrees: args.fov.unwrap_or(base.yfov_degrees),
        ..base
    })
}
