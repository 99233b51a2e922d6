//! The frame plan: from a scene, settings and the device's limits to the passes that run,
//! each with the resources it uses, the reason it runs and the pipelines it builds; the
//! images of those resources, described; and every decision the passes, `blinn plan`, the
//! capture and the viewer need, made once here and handed to them as plain values. Passes
//! are culled by reachability from the frame's outputs. The renderer executes whatever the
//! plan says and nothing else. No Vulkan in this module.
//!
//! Each technique is one file: its rule (whether its passes run, and why), its resources and
//! their images, and what its passes were decided to do. `FramePlan::build` calls them in
//! the order the frame runs.

pub mod ao;
pub mod constants;
pub mod environment;
pub mod features;
pub mod forward;
pub mod minification;
pub mod overdraw;
pub mod reachability;
pub mod report;
pub mod resources;
pub mod shader_codes;
pub mod shadows;
pub mod solid;
pub mod textures;
pub mod view;
pub mod volume;

use crate::error::{Error, Result};
use crate::scene::Scene;
use crate::settings::{DebugView, Settings, ShadowFilter, TargetFormat, Tonemap};
use features::{EnvRead, ForwardVariant, SceneBindings, SceneFacts};
use minification::MipNeed;
use resources::{Formats, Resource, ResourceTable, Use};

/// The images whose mip chains a once-pass builds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MipTarget {
    Textures,
    EnvLatLong,
    EnvCube,
}

impl MipTarget {
    pub fn resource(self) -> Resource {
        match self {
            MipTarget::Textures => Resource::TEXTURES,
            MipTarget::EnvLatLong => Resource::ENV_LAT_LONG,
            MipTarget::EnvCube => Resource::ENV_CUBE,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PassKind {
    /// Renders the depth of every casting instance from light `light` into its tiles of the
    /// shadow atlas (`map`, the index among the frame's shadow maps).
    Shadow { light: usize, map: usize },
    /// Once: the lat-long map into level 0 of the cube map (a compute dispatch).
    Environment,
    /// Once: mip levels 1.. of an image from its level 0, by successive linear blits.
    Mips(MipTarget),
    /// Once: the baked solid materials' patterns into their volumes (a compute dispatch each).
    SolidBake,
    /// Clears the HDR target and fills it with the environment seen along each view ray.
    Skybox,
    /// `--ao ssao`: depth and geometric normals of the opaque geometry.
    AoPrepass,
    /// Screen-space AO ray-marched against the pre-pass's depth (a compute dispatch).
    Ssao,
    /// The AO's bilateral blur (a compute dispatch).
    SsaoBlur,
    /// After the opaque geometry: every volume ray-marched and composited over the colour
    /// target (a compute dispatch each).
    Volume,
    /// Once: each volume's empty-space grid under its transfer function.
    VolumeOccupancy,
    /// Clears depth (and the HDR target unless a skybox filled it), draws every mesh
    /// instance with Blinn-Phong.
    Forward,
    /// `--debug overdraw`: every mesh instance adds 1 per fragment to the count image.
    Overdraw,
    /// `--debug overdraw`: the colour target filled with each pixel's count as a colour.
    OverdrawHeat,
}

impl PassKind {
    pub fn name(self) -> &'static str {
        match self {
            PassKind::Shadow { .. } => "shadow",
            PassKind::Environment => "environment",
            PassKind::Mips(_) => "mip chains",
            PassKind::SolidBake => "solid bake",
            PassKind::Skybox => "skybox",
            PassKind::AoPrepass => "ao pre-pass",
            PassKind::Ssao => "ssao",
            PassKind::SsaoBlur => "ssao blur",
            PassKind::Volume => "volume",
            PassKind::VolumeOccupancy => "volume occupancy",
            PassKind::Forward => "forward",
            PassKind::Overdraw => "overdraw",
            PassKind::OverdrawHeat => "overdraw heat map",
        }
    }

    /// The name with what tells passes of one kind apart: the debug label and timing name.
    pub fn label(self) -> String {
        match self {
            PassKind::Shadow { light, .. } => format!("shadow: light {light}"),
            PassKind::Mips(MipTarget::EnvLatLong) => "mip chains: environment lat-long".into(),
            PassKind::Mips(MipTarget::EnvCube) => "mip chains: environment cube".into(),
            other => other.name().into(),
        }
    }
}

/// One pipeline a pass builds, with what shapes its code, as `blinn plan` lists it.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedPipeline {
    pub name: String,
    pub specialization: Vec<(&'static str, String)>,
}

impl PlannedPipeline {
    pub fn new(name: impl Into<String>, specialization: Vec<(&'static str, String)>) -> PlannedPipeline {
        PlannedPipeline { name: name.into(), specialization }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct PlannedPass {
    pub kind: PassKind,
    pub reason: String,
    /// Every resource the pass reads or writes, and how: the executor derives the barriers
    /// from these, reachability culls by them, and the images' usages are their union.
    pub uses: Vec<Use>,
    /// Runs even when nothing reads what it writes.
    pub side_effect: bool,
    /// Why the pass is left out when nothing reads what it writes.
    pub unread: String,
    /// The pipelines it builds.
    pub pipelines: Vec<PlannedPipeline>,
}

impl PlannedPass {
    pub fn new(kind: PassKind, reason: impl Into<String>, uses: Vec<Use>) -> PlannedPass {
        PlannedPass {
            kind,
            reason: reason.into(),
            uses,
            side_effect: false,
            unread: "nothing reads what it writes".into(),
            pipelines: Vec::new(),
        }
    }

    pub fn unread(self, why: impl Into<String>) -> PlannedPass {
        PlannedPass { unread: why.into(), ..self }
    }

    pub fn pipelines(self, pipelines: Vec<PlannedPipeline>) -> PlannedPass {
        PlannedPass { pipelines, ..self }
    }

    /// The resources read, by name (for `blinn plan` and captures).
    pub fn reads(&self) -> Vec<String> {
        self.uses.iter().filter(|u| u.access.reads()).map(Use::describe).collect()
    }

    pub fn writes(&self) -> Vec<String> {
        self.uses.iter().filter(|u| u.access.writes()).map(Use::describe).collect()
    }

    pub fn uses_resource(&self, resource: Resource) -> bool {
        self.uses.iter().any(|u| u.resource == resource)
    }
}

/// An effect that the plan does not run, with why.
#[derive(Clone, Debug, PartialEq)]
pub struct SkippedEffect {
    pub effect: &'static str,
    pub reason: String,
}

/// The device limits and capabilities that shape a plan, as plain values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DeviceLimits {
    /// maxPerStageDescriptorSampledImages (and samplers): textures, the shadow atlas and the
    /// environment share it.
    pub sampled_images_per_stage: u32,
    /// maxImageDimension2D: bounds the shadow atlas's tiles and the textures.
    pub max_image_dimension_2d: u32,
    /// The tessellationShader feature and maxTessellationGenerationLevel (0 without it).
    pub max_tessellation_level: u32,
    /// The samplerAnisotropy feature and maxSamplerAnisotropy (1 without it).
    pub max_anisotropy: u32,
    /// A CPU device (lavapipe): `--mips auto` builds chains on the CPU there.
    pub cpu_device: bool,
    /// The formats the device blits with linear filtering, and samples with it.
    pub linear_blits: Formats,
    pub sampled_linear: Formats,
}

impl DeviceLimits {
    /// No limit: what a plan looks like on a device that fits everything.
    pub const UNLIMITED: DeviceLimits = DeviceLimits {
        sampled_images_per_stage: u32::MAX,
        max_image_dimension_2d: 1 << 20,
        max_tessellation_level: 64,
        max_anisotropy: 16,
        cpu_device: false,
        linear_blits: Formats::ALL,
        sampled_linear: Formats::ALL,
    };
}

#[derive(Clone, Debug, PartialEq)]
pub struct FramePlan {
    /// What runs once, when the renderer is made, in order.
    pub once: Vec<PlannedPass>,
    /// What every frame runs, in order.
    pub passes: Vec<PlannedPass>,
    pub skipped: Vec<SkippedEffect>,
    /// What the frame shows: the final image, and the image a debug view reads back.
    pub outputs: Vec<Resource>,
    /// Every image the frame has, described: the renderer makes exactly these.
    pub images: ResourceTable,
    /// The camera, the size and the aspect ratio of the frame.
    pub view: view::FrameView,
    /// The ambient light Ia: `--ambient`, else the scene's.
    pub ambient: glam::Vec3,
    /// The colour target's format (`--hdr-format`, with auto decided: colour_format).
    pub colour: TargetFormat,
    /// The scene descriptor set's optional bindings and the environment images made.
    pub bindings: SceneBindings,
    /// What the shaders are specialised on that comes from the scene.
    pub facts: SceneFacts,
    /// The forward pipelines, one per distinct set of material features.
    pub variants: Vec<ForwardVariant>,
    /// What the forward pass (and the AO pre-pass) build and draw.
    pub forward: forward::ForwardPlan,
    /// The shadow maps and what the shadow passes draw them with.
    pub shadow: shadows::ShadowPlan,
    /// The textures' images, samplers and chains.
    pub textures: textures::TexturePlan,
    /// The environment's image sizes (None without an environment).
    pub environment: Option<environment::EnvironmentPlan>,
    /// `--solid baked N`: the materials baked and N.
    pub solid: solid::SolidPlan,
    /// `--ao ssao` where it runs: its radius, rays and resolution.
    pub ao: Option<ao::AoPlan>,
    /// The volume pass's march, where it runs.
    pub volume: Option<volume::VolumePlan>,
    /// Per scene texture: whether and why it gets a mip chain.
    pub mip_needs: Vec<MipNeed>,
    /// plan::features::light_kinds of the scene.
    pub light_kinds: u32,
    /// The light `--debug shadow-factor` shows.
    pub debug_light: usize,
    /// The skybox's footprint never exceeds a texel of level 0 (its shader's MAGNIFIED).
    pub skybox_magnified: bool,
    /// Things the user should know (shadow maps dropped by the device's limits).
    pub warnings: Vec<String>,
}

impl FramePlan {
    pub fn build(scene: &Scene, settings: &Settings, limits: &DeviceLimits) -> Result<FramePlan> {
        let view = view::resolve(scene, settings)?;
        shadows::check_pcss(settings)?;
        if let Some(env) = &scene.environment {
            environment::check(env, settings)?;
        }
        let (settings, tessellation_warning) = &features::tessellation_within_limits(scene, settings, limits);
        let colour = colour_format(scene, settings);
        let mut images = ResourceTable::default();
        forward::declare_targets(&view, colour, &mut images);
        let (mut casters, mut skipped) = shadows::shadow_casters(scene, settings);
        let (shadow_atlas, limit_warning) =
            shadows::within_limits(scene, (settings, &view), limits, &mut casters, &mut skipped);
        let mut warnings: Vec<String> = limit_warning.into_iter().chain(tessellation_warning.clone()).collect();
        let mip_needs = minification::mip_needs(scene, settings, &view);
        let textures = textures::plan(scene, settings, &mip_needs, limits)?;
        warnings.extend(textures.warnings.iter().cloned());
        images.declare(Resource::TEXTURES, textures.specs());
        let mut bindings = SceneBindings::of(scene, settings, !casters.is_empty());
        let variants = features::forward_variants(scene, settings);
        let displaced = features::displaced_materials(&variants, scene.materials.len());
        let tessellated = displaced.contains(&true);

        let mut once = Vec::new();
        once.extend(textures::mips_pass(scene, settings, &mip_needs));
        let environment = scene.environment.as_ref().map(|env| environment::plan(env, settings));
        if let (Some(env), Some(sizes)) = (&scene.environment, &environment) {
            once.extend(environment::once_passes(env, settings, sizes));
            environment::declare(env, sizes, &mut images);
        }
        let solid = solid::plan(settings, &variants);
        bindings.solid_volumes = solid.materials.len() as u32;
        once.extend(solid::bake_pass(scene, &solid, &mut images));

        let mut frame: Vec<PlannedPass> =
            shadows::shadow_passes(scene, settings, (&casters, &shadow_atlas), &displaced);
        shadows::declare(settings, &shadow_atlas, &mut images);
        if scene.environment.is_some() && !bindings.sky_after_geometry {
            frame.push(environment::skybox_pass(settings, &bindings));
        }
        let ao_plan = match ao::ssao(scene, settings, &bindings, (tessellated, &view), &mut images) {
            Ok((plan, passes)) => {
                frame.extend(passes);
                bindings.ssao = true;
                Some(plan)
            }
            Err(why) => {
                skipped.push(why);
                None
            }
        };
        bindings.forward_depth = features::forward_needs_depth(scene, settings, &bindings, tessellated);
        frame.push(forward::forward_pass(scene, settings, &bindings, !casters.is_empty(), tessellated));
        if scene.environment.is_some() && bindings.sky_after_geometry {
            frame.push(environment::skybox_pass(settings, &bindings));
        }
        let volume = match volume::plan(scene, settings, colour, &mut images) {
            Some(Ok((plan, passes))) => {
                once.extend(passes.occupancy);
                frame.push(passes.march);
                Some(plan)
            }
            Some(Err(why)) => {
                skipped.push(why);
                None
            }
            None => None,
        };
        frame.extend(overdraw::passes(scene, settings, &view, &mut images));

        let outputs = outputs(settings, !casters.is_empty(), bindings.env_cube);
        let (once, passes) = cull(once, frame, &outputs, &mut skipped);
        let shadow_lights: Vec<usize> = passes
            .iter()
            .filter_map(|p| match p.kind {
                PassKind::Shadow { light, .. } => Some(light),
                _ => None,
            })
            .collect();
        bindings.shadow_atlas = !shadow_lights.is_empty();
        check_sampler_budget(scene, &bindings, limits)?;
        skipped.extend(effects_left_out(scene, settings, &bindings, &mip_needs, shadow_lights.is_empty()));
        skipped.sort_by_key(|s| effect_rank(s.effect));
        let facts = SceneFacts::of(scene);
        let tessellation = features::tessellation_constants(settings, &facts, limits);
        let shadow =
            shadows::ShadowPlan::of(settings, (shadow_atlas, casters), &shadow_lights, (&displaced, tessellation));
        let light_kinds = features::light_kinds(scene);
        let forward =
            forward::ForwardPlan::of(settings, (&variants, &bindings, &facts, light_kinds), (&textures, tessellation));
        let mut passes = passes;
        for pass in passes.iter_mut().filter(|p| matches!(p.kind, PassKind::Forward | PassKind::AoPrepass)) {
            pass.pipelines = forward.pipelines(pass.kind, settings, scene, (&variants, &bindings));
        }
        let all_uses: Vec<Use> = once.iter().chain(&passes).flat_map(|p| p.uses.iter().copied()).collect();
        let uses = |r: Resource| outputs.contains(&r) || all_uses.iter().any(|u| u.resource == r);
        images.finish(uses, &all_uses);
        // No pass samples the textures (a debug view that draws the frame itself): none are made.
        let mut textures = if images.images(Resource::TEXTURES).is_empty() { Default::default() } else { textures };
        textures.take_usages(images.images(Resource::TEXTURES));
        Ok(FramePlan {
            once,
            passes,
            skipped,
            outputs,
            images,
            colour,
            bindings,
            facts,
            forward,
            shadow,
            textures,
            skybox_magnified: skybox_magnified(scene, settings, &view, &bindings),
            environment,
            solid,
            variants,
            mip_needs,
            light_kinds,
            debug_light: settings.debug_light.or_else(|| shadow_lights.first().copied()).unwrap_or(0),
            warnings,
            ao: ao_plan,
            volume,
            view,
            ambient: settings.ambient.unwrap_or(scene.ambient),
        })
    }

    /// The instances light `light`'s shadow pass draws: all but the flat ones that can shadow
    /// nothing from it (shadow::casters).
    pub fn casting_instances(&self, light: usize) -> &[bool] {
        self.shadow.casting(light)
    }

    /// The light each shadow map belongs to, in map order.
    pub fn shadow_lights(&self) -> Vec<usize> {
        self.shadow.atlas.maps.iter().map(|m| m.light).collect()
    }

    pub fn has(&self, kind: PassKind) -> bool {
        self.passes.iter().chain(&self.once).any(|p| p.kind == kind)
    }

    /// Whether some pass of the plan, or an output, uses `resource`: the renderer makes an
    /// image for exactly these (and `images` describes them).
    pub fn uses(&self, resource: Resource) -> bool {
        self.outputs.contains(&resource) || self.once.iter().chain(&self.passes).any(|p| p.uses_resource(resource))
    }
}

/// The candidates that the outputs need, once-passes and frame passes; the others go to
/// `skipped` with why nothing reads them.
fn cull(
    once: Vec<PlannedPass>,
    frame: Vec<PlannedPass>,
    outputs: &[Resource],
    skipped: &mut Vec<SkippedEffect>,
) -> (Vec<PlannedPass>, Vec<PlannedPass>) {
    let all: Vec<&PlannedPass> = once.iter().chain(&frame).collect();
    let live = reachability::live(&all, outputs);
    let once_count = once.len();
    let mut kept = (Vec::new(), Vec::new());
    for (i, (pass, live)) in once.into_iter().chain(frame).zip(live).enumerate() {
        match (live, i < once_count) {
            (true, true) => kept.0.push(pass),
            (true, false) => kept.1.push(pass),
            (false, _) => skipped.push(SkippedEffect { effect: pass.kind.name(), reason: pass.unread }),
        }
    }
    kept
}

/// `--hdr-format`, with auto decided: 8-bit sRGB where the frame ends as 8-bit sRGB (a PNG,
/// not an EXR) and loses nothing for it (no tone mapping or exposure to apply to HDR values
/// afterwards, one sample per pixel, as more are averaged in linear float, no volume, which
/// composites into a float storage image, no debug view), else RGBA16F.
fn colour_format(scene: &Scene, settings: &Settings) -> TargetFormat {
    let eight_bit_suffices = settings.tonemap == Tonemap::None
        && settings.exposure == 0.0
        && settings.spp == 1
        && settings.debug == DebugView::None
        && scene.volumes.is_empty();
    match settings.target_format {
        TargetFormat::Auto if settings.derived.eight_bit_output && eight_bit_suffices => TargetFormat::Srgb8,
        TargetFormat::Auto => TargetFormat::Rgba16F,
        chosen => chosen,
    }
}

/// The final image, and what a debug view reads back besides it.
fn outputs(settings: &Settings, shadow_maps: bool, env_cube: bool) -> Vec<Resource> {
    let mut outputs = vec![Resource::HDR_COLOUR];
    match settings.debug {
        DebugView::ShadowMap if shadow_maps => outputs.push(Resource::SHADOW_ATLAS),
        DebugView::Env if env_cube => outputs.push(Resource::ENV_CUBE),
        _ => {}
    }
    outputs
}

/// Every shadow map is a tile of one depth image, read through one binding; the environment
/// has up to two (cube and lat-long). They share the per-stage sampler limit (32 on
/// lavapipe) with the textures.
fn check_sampler_budget(scene: &Scene, b: &SceneBindings, limits: &DeviceLimits) -> Result<()> {
    let samplers = limits.sampled_images_per_stage as usize;
    let textures = scene.textures.len();
    let others = [b.shadow_atlas, b.env_cube, b.env_lat_long_bound].iter().filter(|b| **b).count();
    if textures + others > samplers {
        return Err(Error::Unsupported(format!(
            "the scene has {textures} textures; this device allows {samplers} sampled images per shader stage, {others} of them for the shadow maps and the environment"
        )));
    }
    Ok(())
}

/// The effects a scene or its settings leave out that are no pass of their own.
fn effects_left_out(
    scene: &Scene,
    settings: &Settings,
    bindings: &SceneBindings,
    needs: &[MipNeed],
    no_shadow_map: bool,
) -> Vec<SkippedEffect> {
    let mut skipped = Vec::new();
    if settings.debug == DebugView::ShadowFactor && no_shadow_map {
        skipped.push(SkippedEffect {
            effect: "shadow-factor view",
            reason: "no shadow map: every pixel shows 1 (fully lit)".into(),
        });
    }
    if scene.lights.is_empty() {
        skipped.push(SkippedEffect {
            effect: "direct lighting",
            reason: "the scene has no lights: only the ambient term ka*Ia remains".into(),
        });
    }
    for (t, need) in needs.iter().enumerate() {
        let levels = scene.images[scene.textures[t].image].own_levels();
        let reason = match (need.needs_chain(), levels) {
            (false, _) => need.reason(),
            (true, 1) => continue,
            (true, n) => format!("its file carries its own {n} mip levels, which are used as they are"),
        };
        skipped.push(SkippedEffect {
            effect: "mip chain",
            reason: format!("texture {t} '{}': {reason}", scene.textures[t].name),
        });
    }
    if let Some(reason) = scene.environment.as_ref().and_then(environment::own_levels_note) {
        skipped.push(SkippedEffect { effect: "mip chain", reason });
    }
    match &scene.environment {
        Some(_) if bindings.forward_env == EnvRead::None => skipped.push(SkippedEffect {
            effect: "reflection",
            reason: if features::shows_lighting(settings.debug) {
                "no material reflects (extras.blinn_phong.reflectivity, or a metallic-roughness material, would)".into()
            } else {
                format!("--debug {} shows no lighting", settings.debug.name())
            },
        }),
        Some(_) => {}
        None => skipped.push(SkippedEffect {
            effect: "environment",
            reason: "the scene has none (--env FILE or scenes[i].extras.blinn.environment adds one)".into(),
        }),
    }
    skipped
}

/// The order `blinn plan` lists skipped effects in: the shadows first.
fn effect_rank(effect: &str) -> u32 {
    match effect {
        "shadow" => 0,
        "shadow-factor view" => 1,
        "direct lighting" => 2,
        "mip chain" => 3,
        _ => 4,
    }
}

fn skybox_magnified(scene: &Scene, settings: &Settings, view: &view::FrameView, bindings: &SceneBindings) -> bool {
    let Some(env) = &scene.environment else { return false };
    environment::face_size(env, settings, bindings.skybox_env)
        .is_some_and(|n| minification::skybox_magnified(&view.camera, view.height, f64::from(n)))
}

/// `--force-all`: the scene and settings as if the scene called for every effect, to measure
/// what the derived plan saves. Every light casts shadows (with pcf3 where `--shadows off`
/// said none), a scene without an environment gets a black 2x1 one (so the environment
/// pass, the skybox and the reflection code run), and a scene without textures gets an
/// unused 1x1 one (so the textured shader variant runs). Blended materials are not added:
/// the scene's own decide whether the blended pipeline exists.
pub fn force_all(scene: &Scene, settings: &Settings) -> (Scene, Settings) {
    let mut scene = scene.clone();
    let mut settings = settings.clone();
    settings.derived.force_all = true;
    for light in &mut scene.lights {
        light.shadow.cast = true;
    }
    if settings.shadows == ShadowFilter::Off {
        settings.shadows = ShadowFilter::Pcf3;
    }
    if scene.environment.is_none() {
        let (black, _) = crate::scene::environment::Environment::lat_long("forced (black)", 2, 1, vec![[0.0; 3]; 2])
            .expect("a 2x1 environment is valid");
        scene.environment = Some(black);
    }
    if scene.textures.is_empty() {
        use crate::scene::texture::{ImageData, SamplerDesc, Texture};
        scene.images.push(ImageData::new("forced (unused)", 1, 1, vec![255; 4]));
        scene.textures.push(Texture {
            name: "forced (unused)".into(),
            image: scene.images.len() - 1,
            srgb: false,
            sampler: SamplerDesc::default(),
        });
    }
    (scene, settings)
}

#[cfg(test)]
mod tests;
