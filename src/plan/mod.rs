//! The frame plan: from a scene, settings and the device's limits to the passes that run,
//! each with the resources it uses and the reason it runs, and every decision the renderer,
//! `blinn plan`, the capture and the viewer need, made once here. Passes are culled by
//! reachability from the frame's outputs. The renderer executes whatever the plan says and
//! nothing else. No Vulkan in this module.

pub mod ao;
pub mod environment;
pub mod features;
pub mod minification;
pub mod reachability;
pub mod report;
pub mod resources;
pub mod shader_codes;
pub mod shadows;
pub mod textures;
pub mod view;
pub mod volume;

use crate::error::{Error, Result};
use crate::scene::Scene;
use crate::settings::{DebugView, Settings, ShadowFilter, TargetFormat, Tonemap};
use features::{EnvRead, ForwardVariant, SceneBindings};
use minification::MipNeed;
use resources::{Access, Resource, Use};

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
            MipTarget::Textures => Resource::Textures,
            MipTarget::EnvLatLong => Resource::EnvLatLong,
            MipTarget::EnvCube => Resource::EnvCube,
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

#[derive(Clone, Debug, PartialEq)]
pub struct PlannedPass {
    pub kind: PassKind,
    pub reason: String,
    /// Every resource the pass reads or writes, and how: the executor derives the barriers
    /// from these, and reachability culls by them.
    pub uses: Vec<Use>,
    /// Runs even when nothing reads what it writes.
    pub side_effect: bool,
}

impl PlannedPass {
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

/// The device limits that shape a plan, as plain numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DeviceLimits {
    /// maxPerStageDescriptorSampledImages (and samplers): textures, the shadow atlas and the
    /// environment share it.
    pub sampled_images_per_stage: u32,
    /// maxImageDimension2D: bounds the shadow atlas's tiles.
    pub max_image_dimension_2d: u32,
    /// The tessellationShader feature and maxTessellationGenerationLevel (0 without it).
    pub max_tessellation_level: u32,
}

impl DeviceLimits {
    /// No limit: what a plan looks like on a device that fits everything.
    pub const UNLIMITED: DeviceLimits = DeviceLimits {
        sampled_images_per_stage: u32::MAX,
        max_image_dimension_2d: 1 << 20,
        max_tessellation_level: 64,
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
    /// The scene descriptor set's optional bindings and the environment images made.
    pub bindings: SceneBindings,
    /// The forward pipelines, one per distinct set of material features.
    pub variants: Vec<ForwardVariant>,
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
    /// Per light: the instances its shadow pass draws (None without a shadow pass).
    casting: Vec<Option<Vec<bool>>>,
    /// Where each shadow pass's map lies in the shadow atlas, in map order (empty without).
    pub shadow_atlas: crate::shadow::atlas::Layout,
    /// `--solid baked N`: the materials whose solid textures are baked, in volume order, and N.
    pub baked: Vec<usize>,
    pub bake_size: u32,
    /// `--ao ssao` where it runs: its radius, rays and resolution.
    pub ao: Option<ao::AoPlan>,
    /// The colour target's format (`--hdr-format`, with auto decided: colour_format).
    pub colour: TargetFormat,
    /// The camera, the size and the aspect ratio of the frame.
    pub view: view::FrameView,
}

impl FramePlan {
    pub fn build(scene: &Scene, settings: &Settings, limits: &DeviceLimits) -> Result<FramePlan> {
        let view = view::resolve(scene, settings)?;
        shadows::check_pcss(settings)?;
        let (settings, tessellation_warning) = &features::tessellation_within_limits(scene, settings, limits);
        let (mut casters, mut skipped) = shadows::shadow_casters(scene, settings);
        let (shadow_atlas, limit_warning) =
            shadows::within_limits(scene, (settings, &view), limits, &mut casters, &mut skipped);
        let mut warnings: Vec<String> = limit_warning.into_iter().collect();
        warnings.extend(tessellation_warning.clone());
        let mip_needs = minification::mip_needs(scene, settings, &view);
        let mut bindings = SceneBindings::of(scene, settings, !casters.is_empty());
        let variants = features::forward_variants(scene, settings);
        let displaced: Vec<&str> = variants
            .iter()
            .filter(|v| v.features.displaced)
            .flat_map(|v| v.materials.iter().map(|&m| scene.materials[m].name.as_str()))
            .collect();
        let shadow_candidates: Vec<PlannedPass> = casters
            .iter()
            .enumerate()
            .zip(&shadow_atlas.maps)
            .map(|((map, (_, casting)), place)| shadows::shadow_pass(scene, settings, map, place, casting, &displaced))
            .collect();
        let mut once_candidates = once_candidates(scene, settings, &mip_needs);
        // Baked solid textures: the materials whose pipelines show one.
        let (baked, bake_size) = match settings.solid {
            crate::settings::SolidMode::Baked(n) => {
                let mut baked: Vec<usize> =
                    variants.iter().filter(|v| v.features.solid).flat_map(|v| v.materials.iter().copied()).collect();
                baked.sort_unstable();
                (baked, n)
            }
            crate::settings::SolidMode::Computed => (Vec::new(), 0),
        };
        bindings.solid_volumes = baked.len() as u32;
        if !baked.is_empty() {
            let names: Vec<&str> = baked.iter().map(|&m| scene.materials[m].name.as_str()).collect();
            once_candidates.push(PlannedPass {
                kind: PassKind::SolidBake,
                reason: format!(
                    "--solid baked {bake_size}: bakes the solid textures of {} into {bake_size}^3 volumes, once",
                    names.join(", ")
                ),
                uses: vec![Use::levels(Resource::SolidVolumes, Access::StorageWrite, resources::Levels::BASE)],
                side_effect: false,
            });
        }
        let mut frame_candidates = shadow_candidates;
        if scene.environment.is_some() && !bindings.sky_after_geometry {
            frame_candidates.push(skybox_pass(settings, &bindings));
        }
        let tessellated = !displaced.is_empty();
        let ao_plan = match ao::ssao(scene, settings, &bindings, tessellated) {
            Ok((plan, passes)) => {
                frame_candidates.extend(passes);
                bindings.ssao = true;
                Some(plan)
            }
            Err(why) => {
                skipped.push(why);
                None
            }
        };
        bindings.forward_depth = features::forward_needs_depth(scene, settings, &bindings, tessellated);
        frame_candidates.push(forward_pass(scene, settings, &bindings, !casters.is_empty(), tessellated));
        if scene.environment.is_some() && bindings.sky_after_geometry {
            frame_candidates.push(skybox_pass(settings, &bindings));
        }
        match volume::volume_pass(scene, settings) {
            Some(Ok(pass)) => {
                if settings.volume.skipping {
                    once_candidates.push(PlannedPass {
                        kind: PassKind::VolumeOccupancy,
                        reason: "empty-space skipping: per block of 8^3 voxels (and a one-voxel apron), whether the \
                                 transfer function shows any of its values; rays step over the empty ones, once"
                            .into(),
                        uses: vec![
                            Use::new(Resource::Volumes, Access::SampledCompute),
                            Use::new(Resource::VolumeOccupancy, Access::StorageWrite),
                        ],
                        side_effect: false,
                    });
                }
                frame_candidates.push(pass)
            }
            Some(Err(why)) => skipped.push(why),
            None => {}
        }
        let outputs = outputs(settings, !casters.is_empty(), bindings.env_cube);
        let (once, passes) = cull(once_candidates, frame_candidates, &outputs, settings, &mut skipped);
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
        let mut shadow_atlas = shadow_atlas;
        shadow_atlas.maps.retain(|m| shadow_lights.contains(&m.light));
        if shadow_atlas.maps.is_empty() {
            shadow_atlas = Default::default();
        }
        let mut casting = vec![None; scene.lights.len()];
        for (light, instances) in casters.into_iter().filter(|(l, _)| shadow_lights.contains(l)) {
            casting[light] = Some(instances);
        }
        Ok(FramePlan {
            once,
            passes,
            skipped,
            outputs,
            bindings,
            variants,
            mip_needs,
            light_kinds: features::light_kinds(scene),
            debug_light: settings.debug_light.or_else(|| shadow_lights.first().copied()).unwrap_or(0),
            skybox_magnified: skybox_magnified(scene, settings, &view, &bindings),
            warnings,
            casting,
            shadow_atlas,
            baked,
            bake_size,
            ao: ao_plan,
            colour: colour_format(scene, settings),
            view,
        })
    }

    /// The instances light `light`'s shadow pass draws: all but the flat ones that can shadow
    /// nothing from it (shadow::casters).
    pub fn casting_instances(&self, light: usize) -> &[bool] {
        self.casting.get(light).and_then(|c| c.as_deref()).unwrap_or(&[])
    }

    /// Per scene material (`count` of them): whether its geometry is displaced by
    /// tessellation, in the forward pass and in every shadow pass.
    pub fn displaced_materials(&self, count: usize) -> Vec<bool> {
        let mut displaced = vec![false; count];
        for variant in self.variants.iter().filter(|v| v.features.displaced) {
            for &m in &variant.materials {
                if let Some(d) = displaced.get_mut(m) {
                    *d = true;
                }
            }
        }
        displaced
    }

    /// The light each shadow map belongs to, in map order.
    pub fn shadow_lights(&self) -> Vec<usize> {
        self.passes
            .iter()
            .filter_map(|p| match p.kind {
                PassKind::Shadow { light, .. } => Some(light),
                _ => None,
            })
            .collect()
    }

    pub fn has(&self, kind: PassKind) -> bool {
        self.passes.iter().chain(&self.once).any(|p| p.kind == kind)
    }

    /// Whether some pass of the plan, or an output, uses `resource`: the renderer makes an
    /// image for exactly these.
    pub fn uses(&self, resource: Resource) -> bool {
        self.outputs.contains(&resource) || self.once.iter().chain(&self.passes).any(|p| p.uses_resource(resource))
    }

    /// Per scene texture: whether it gets a mip chain.
    pub fn texture_mips(&self) -> Vec<bool> {
        self.mip_needs.iter().map(|n| n.needs_chain()).collect()
    }
}

/// The candidates that the outputs need, once-passes and frame passes; the others go to
/// `skipped` with why nothing reads them.
fn cull(
    once: Vec<PlannedPass>,
    frame: Vec<PlannedPass>,
    outputs: &[Resource],
    settings: &Settings,
    skipped: &mut Vec<SkippedEffect>,
) -> (Vec<PlannedPass>, Vec<PlannedPass>) {
    let all: Vec<&PlannedPass> = once.iter().chain(&frame).collect();
    let live = reachability::live(&all, outputs);
    let once_count = once.len();
    let mut kept = (Vec::new(), Vec::new());
    for (i, (pass, live)) in once.into_iter().chain(frame).zip(live).enumerate() {
        let is_once = i < once_count;
        if live {
            if is_once {
                kept.0.push(pass)
            } else {
                kept.1.push(pass)
            }
            continue;
        }
        let reason = match pass.kind {
            PassKind::Shadow { .. } => shadows::unread_reason(settings),
            PassKind::Mips(MipTarget::Textures) => "nothing samples the textures".into(),
            PassKind::AoPrepass | PassKind::Ssao | PassKind::SsaoBlur => "nothing reads the AO".into(),
            PassKind::Volume | PassKind::VolumeOccupancy => "nothing shows the volumes".into(),
            kind => environment::unread_reason(kind, settings),
        };
        skipped.push(SkippedEffect { effect: pass.kind.name(), reason });
    }
    kept
}

/// The textures' mip chains, then the environment's passes.
fn once_candidates(scene: &Scene, settings: &Settings, needs: &[MipNeed]) -> Vec<PlannedPass> {
    let mut once = Vec::new();
    // A KTX2 brings its own levels: they are uploaded as they are, and nothing builds them.
    let own_levels = |t: usize| scene.images[scene.textures[t].image].own_levels();
    let chains = needs.iter().enumerate().filter(|&(t, n)| n.needs_chain() && own_levels(t) == 1).count();
    if chains > 0 {
        once.push(PlannedPass {
            kind: PassKind::Mips(MipTarget::Textures),
            reason: format!(
                "builds the mip chains of {chains} of {} texture(s) ({}), once",
                needs.len(),
                match settings.mips {
                    crate::settings::MipGeneration::Blit => "linear blits",
                    crate::settings::MipGeneration::Auto => "blits on a GPU, a box filter on a CPU device",
                    crate::settings::MipGeneration::Cpu => "box filter on the CPU",
                }
            ),
            uses: vec![Use::new(Resource::Textures, Access::MipBlits)],
            side_effect: false,
        });
    }
    if let Some(env) = &scene.environment {
        once.extend(environment::candidates(env, settings));
    }
    once
}

fn skybox_pass(settings: &Settings, bindings: &SceneBindings) -> PlannedPass {
    let env = if bindings.skybox_env == EnvRead::Cube { Resource::EnvCube } else { Resource::EnvLatLong };
    let after = bindings.sky_after_geometry;
    let mut uses = vec![
        Use::new(Resource::SceneBuffers, Access::BufferRead),
        Use::new(env, Access::SampledGraphics),
        Use::new(Resource::HdrColour, Access::ColourTarget { keep: after }),
    ];
    let reason = if after {
        // Tested against the depth the forward pass left: only the far plane's pixels.
        uses.push(Use::new(Resource::Depth, Access::DepthTarget { keep: true }));
        format!(
            "the background is the environment ({} map), drawn after the opaque geometry where the depth is the far \
             plane's",
            settings.env_map.name()
        )
    } else {
        format!(
            "the background is the environment ({} map), drawn first: blended surfaces blend over it",
            settings.env_map.name()
        )
    };
    PlannedPass { kind: PassKind::Skybox, reason, uses, side_effect: false }
}

/// The forward pass reads the shadow atlas only where its pixels show lighting (or the
/// shadow factor), and the environment only where a material reflects.
/// `tessellated`: some forward pipeline displaces, so the textures are read in the
/// tessellation-evaluation stage too.
fn forward_pass(
    scene: &Scene,
    settings: &Settings,
    bindings: &SceneBindings,
    shadow_maps: bool,
    tessellated: bool,
) -> PlannedPass {
    let reason = if scene.instances.is_empty() {
        "clears the colour target: the scene has no meshes".to_string()
    } else {
        format!(
            "shades {} mesh instance(s), {} triangles, under {} light(s) with {} shading",
            scene.instances.len(),
            scene.triangle_count(),
            scene.lights.len(),
            settings.shading.name()
        )
    };
    let mut uses = vec![Use::new(Resource::SceneBuffers, Access::BufferRead)];
    if shadow_maps && features::shows_lighting(settings.debug) {
        uses.push(Use::new(Resource::ShadowAtlas, Access::SampledGraphics));
    }
    if bindings.textures {
        let access = if tessellated { Access::SampledTessellation } else { Access::SampledFragment };
        uses.push(Use::new(Resource::Textures, access));
    }
    if bindings.solid_volumes > 0 {
        uses.push(Use::new(Resource::SolidVolumes, Access::SampledFragment));
    }
    if bindings.ssao {
        uses.push(Use::new(Resource::Ao, Access::SampledFragment));
    }
    match bindings.forward_env {
        EnvRead::Cube => uses.push(Use::new(Resource::EnvCube, Access::SampledGraphics)),
        EnvRead::LatLong => uses.push(Use::new(Resource::EnvLatLong, Access::SampledGraphics)),
        EnvRead::None => {}
    }
    let over_skybox = bindings.skybox_env != EnvRead::None && !bindings.sky_after_geometry;
    uses.push(Use::new(Resource::HdrColour, Access::ColourTarget { keep: over_skybox }));
    if bindings.forward_depth {
        uses.push(Use::new(Resource::Depth, Access::DepthTarget { keep: false }));
    }
    PlannedPass { kind: PassKind::Forward, reason, uses, side_effect: false }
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
    let mut outputs = vec![Resource::HdrColour];
    match settings.debug {
        DebugView::ShadowMap if shadow_maps => outputs.push(Resource::ShadowAtlas),
        DebugView::Env if env_cube => outputs.push(Resource::EnvCube),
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
