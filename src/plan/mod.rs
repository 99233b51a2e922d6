//! The frame plan: from a scene and settings to the ordered list of passes that run, each with
//! the reason it runs. The renderer executes whatever the plan says and nothing else; new
//! effects add passes here rather than special cases in the renderer. No Vulkan in this file.

pub mod features;
pub mod minification;

use crate::scene::environment::EnvSource;
use crate::scene::{LightKind, Scene};
use crate::settings::{DebugView, Settings, ShadowFilter};
use features::SceneBindings;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PassKind {
    /// Renders the depth of every mesh instance from light `light` into its shadow map
    /// (`map`, the index among the frame's shadow maps).
    Shadow { light: usize, map: usize },
    /// Once per environment, when the renderer is made: the lat-long map into a cube map
    /// and its mip chain (or six faces uploaded as they are).
    Environment,
    /// Once, when the textures are uploaded: the mip chains of the textures that the camera
    /// minifies (plan::minification).
    MipChains,
    /// Clears the HDR target and fills it with the environment seen along each view ray.
    Skybox,
    /// Clears depth (and the HDR target unless a skybox filled it), draws every mesh
    /// instance with Blinn-Phong.
    Forward,
}

impl PassKind {
    pub fn name(self) -> &'static str {
        match self {
            PassKind::Shadow { .. } => "shadow",
            PassKind::Environment => "environment",
            PassKind::MipChains => "mip chains",
            PassKind::Skybox => "skybox",
            PassKind::Forward => "forward",
        }
    }

    /// The name with what tells passes of one kind apart: the debug label and timing name.
    pub fn label(self) -> String {
        match self {
            PassKind::Shadow { light, .. } => format!("shadow: light {light}"),
            other => other.name().into(),
        }
    }
}

/// The lights that get a shadow map, in map order, each with the instances its pass draws
/// (shadow::casters), and the effects left out with why.
pub fn shadow_casters(scene: &Scene, settings: &Settings) -> (Vec<(usize, Vec<bool>)>, Vec<SkippedEffect>) {
    let mut skipped = Vec::new();
    let mut casters = Vec::new();
    if settings.shadows == ShadowFilter::Off {
        if !scene.lights.is_empty() {
            skipped.push(SkippedEffect { effect: "shadow", reason: "--shadows off".into() });
        }
        return (casters, skipped);
    }
    if scene.instances.is_empty() {
        return (casters, skipped);
    }
    if !settings.debug.shows_lighting() && !scene.lights.is_empty() {
        skipped.push(SkippedEffect {
            effect: "shadow",
            reason: format!("--debug {} shows no lighting: nothing reads a shadow map", settings.debug.name()),
        });
        return (casters, skipped);
    }
    for (i, light) in scene.lights.iter().enumerate() {
        if !light.shadow.cast {
            skipped.push(SkippedEffect {
                effect: "shadow",
                reason: format!("light {i} '{}' has extras.cast_shadows = false", light.name),
            });
            continue;
        }
        let casting = casting_instances_for(scene, settings, i);
        if !casts_anything(scene, &casting) {
            skipped.push(SkippedEffect {
                effect: "shadow",
                reason: format!(
                    "nothing can shadow anything from light {i} '{}': every instance is blended, or flat with the light and everything else on one side of its plane",
                    light.name
                ),
            });
        } else {
            casters.push((i, casting));
        }
    }
    (casters, skipped)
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
    settings.force_all = true;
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
        scene.images.push(ImageData { name: "forced (unused)".into(), width: 1, height: 1, rgba8: vec![255; 4] });
        scene.textures.push(Texture {
            name: "forced (unused)".into(),
            image: scene.images.len() - 1,
            srgb: false,
            sampler: SamplerDesc::default(),
        });
    }
    (scene, settings)
}

#[derive(Clone, Debug, PartialEq)]
pub struct PlannedPass {
    pub kind: PassKind,
    pub reason: String,
    /// Resources the pass reads and writes, by name (for `blinn plan` and captures).
    pub reads: Vec<&'static str>,
    pub writes: Vec<&'static str>,
}

/// An effect that the plan does not run, with why.
#[derive(Clone, Debug, PartialEq)]
pub struct SkippedEffect {
    pub effect: &'static str,
    pub reason: String,
}

#[derive(Clone, Debug, PartialEq)]
pub struct FramePlan {
    /// What runs once, when the renderer is made (the environment pass).
    pub once: Vec<PlannedPass>,
    /// What every frame runs, in order.
    pub passes: Vec<PlannedPass>,
    pub skipped: Vec<SkippedEffect>,
    /// Per light: the instances its shadow pass draws (None without a shadow pass).
    casting: Vec<Option<Vec<bool>>>,
}

impl FramePlan {
    /// The instances light `light`'s shadow pass draws: all but the flat ones that can shadow
    /// nothing from it (shadow::casters).
    pub fn casting_instances(&self, light: usize) -> &[bool] {
        self.casting.get(light).and_then(|c| c.as_deref()).unwrap_or(&[])
    }

    pub fn build(scene: &Scene, settings: &Settings) -> FramePlan {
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
        let forward_pass = PlannedPass {
            kind: PassKind::Forward,
            reason,
            reads: vec!["scene buffers"],
            writes: vec!["hdr colour", "depth"],
        };
        let (casters, mut skipped) = shadow_casters(scene, settings);
        let mut passes: Vec<PlannedPass> = casters
            .iter()
            .enumerate()
            .map(|(map, &(light, ref casting))| PlannedPass {
                kind: PassKind::Shadow { light, map },
                reason: format!(
                    "light {light} '{}' casts shadows ({}): {} of {r}x{r} {} depth, filtered {}; rendered in the first frame and again only when a light or caster changes{}",
                    scene.lights[light].name,
                    kind_name(&scene.lights[light].kind),
                    if matches!(scene.lights[light].kind, LightKind::Point { .. }) {
                        "six cube-face tiles"
                    } else {
                        "one tile"
                    },
                    settings.shadow_depth.name().to_uppercase(),
                    settings.shadows.name(),
                    left_out_casters(casting),
                    r = settings.shadow_res
                ),
                reads: vec!["scene buffers"],
                writes: vec!["shadow map"],
            })
            .collect();
        let mut casting = vec![None; scene.lights.len()];
        for (light, instances) in &casters {
            casting[*light] = Some(instances.clone());
        }
        let mut forward = forward_pass;
        if !casters.is_empty() {
            forward.reads.push("shadow maps");
        }
        if settings.debug == DebugView::ShadowFactor && casters.is_empty() {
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
        let mut once = Vec::new();
        let needs = minification::mip_needs(scene, settings);
        let chains = needs.iter().filter(|n| n.needs_chain()).count();
        if chains > 0 {
            once.push(PlannedPass {
                kind: PassKind::MipChains,
                reason: format!(
                    "builds the mip chains of {chains} of {} texture(s) ({}), once",
                    needs.len(),
                    match settings.mips {
                        crate::settings::MipGeneration::Blit => "linear blits",
                        crate::settings::MipGeneration::Auto => "blits on a GPU, a box filter on a CPU device",
                        crate::settings::MipGeneration::Cpu => "box filter on the CPU",
                    }
                ),
                reads: vec!["textures"],
                writes: vec!["texture mips"],
            });
        }
        for (t, need) in needs.iter().enumerate().filter(|(_, n)| !n.needs_chain()) {
            skipped.push(SkippedEffect {
                effect: "mip chain",
                reason: format!("texture {t} '{}': {}", scene.textures[t].name, need.reason()),
            });
        }
        let bindings = SceneBindings::of(scene, settings, !casters.is_empty());
        match &scene.environment {
            Some(env) => {
                once.push(PlannedPass {
                    kind: PassKind::Environment,
                    reason: environment_reason(env, &bindings),
                    reads: vec!["environment source"],
                    writes: if bindings.env_cube { vec!["environment cube"] } else { vec!["environment lat-long"] },
                });
                let image = if bindings.skybox_env == features::EnvRead::Cube {
                    "environment cube"
                } else {
                    "environment lat-long"
                };
                passes.push(PlannedPass {
                    kind: PassKind::Skybox,
                    reason: format!("the background is the environment ({} map)", settings.env_map.name()),
                    reads: vec![image],
                    writes: vec!["hdr colour"],
                });
                match bindings.forward_env {
                    features::EnvRead::Cube => forward.reads.push("environment cube"),
                    features::EnvRead::LatLong => forward.reads.push("environment lat-long"),
                    features::EnvRead::None => skipped.push(SkippedEffect {
                        effect: "reflection",
                        reason: if settings.debug.shows_lighting() {
                            "no material reflects (extras.blinn_phong.reflectivity, or a metallic-roughness material, would)".into()
                        } else {
                            format!("--debug {} shows no lighting", settings.debug.name())
                        },
                    }),
                }
            }
            None => skipped.push(SkippedEffect {
                effect: "environment",
                reason: "the scene has none (--env FILE or scenes[i].extras.blinn.environment adds one)".into(),
            }),
        }
        passes.push(forward);
        FramePlan { once, passes, skipped, casting }
    }

    /// Keeps at most `maps` shadow passes (the first lights win), moving the others to the
    /// skipped effects with `why`; returns a warning when any was dropped.
    pub fn limit_shadow_maps(&mut self, maps: usize, why: &str) -> Option<String> {
        let lights = self.shadow_lights();
        if lights.len() <= maps {
            return None;
        }
        let dropped = &lights[maps..];
        self.passes.retain(|p| !matches!(p.kind, PassKind::Shadow { light, .. } if dropped.contains(&light)));
        // Maps are numbered in light order, so the kept ones keep their numbers.
        if self.shadow_lights().is_empty() {
            if let Some(forward) = self.passes.iter_mut().find(|p| p.kind == PassKind::Forward) {
                forward.reads.retain(|r| *r != "shadow maps");
            }
        }
        for &light in dropped {
            self.skipped.push(SkippedEffect { effect: "shadow", reason: format!("light {light}: {why}") });
        }
        Some(format!("{} light(s) cast no shadow: {why}", dropped.len()))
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
        self.passes.iter().any(|p| p.kind == kind)
    }
}

/// For a shadow pass's reason: how many flat instances the light's map leaves out
/// (shadow::casters), or nothing.
fn left_out_casters(casting: &[bool]) -> String {
    let left_out = casting.iter().filter(|c| !**c).count();
    if left_out == 0 {
        return String::new();
    }
    format!("; leaves out {left_out} flat instance(s) that can shadow nothing from it (the light and everything else on one side of their plane)")
}

/// Whether a shadow pass drawing the instances `casting` says would draw anything: one that
/// is not blended (the pass draws no blended instance).
fn casts_anything(scene: &Scene, casting: &[bool]) -> bool {
    scene.instances.iter().zip(casting).any(|(inst, &casts)| {
        casts && scene.materials.get(inst.material).is_none_or(|m| m.alpha_mode != crate::scene::AlphaMode::Blend)
    })
}

/// shadow::casters::casting_instances, or every instance under --force-all.
fn casting_instances_for(scene: &Scene, settings: &Settings, light: usize) -> Vec<bool> {
    if settings.force_all {
        return vec![true; scene.instances.len()];
    }
    crate::shadow::casters::casting_instances(scene, light)
}

/// What the environment pass does: only the images something reads are made.
fn environment_reason(env: &crate::scene::environment::Environment, b: &SceneBindings) -> String {
    let name = &env.name;
    match (&env.source, b.env_cube, b.env_lat_long_bound) {
        (EnvSource::LatLong { width, height, .. }, true, _) => {
            format!("converts the {width}x{height} lat-long map '{name}' into a cube map with mips, once")
        }
        (EnvSource::LatLong { width, height, .. }, false, _) => format!(
            "uploads the {width}x{height} lat-long map '{name}' with mips, once; no cube map: nothing reads one"
        ),
        (EnvSource::Faces { size, .. }, true, false) => {
            format!("uploads the six {size}x{size} faces '{name}' with mips, once")
        }
        (EnvSource::Faces { size, .. }, true, true) => format!(
            "uploads the six {size}x{size} faces '{name}' with mips, and resamples them into a lat-long map on the CPU, once"
        ),
        (EnvSource::Faces { size, .. }, false, _) => format!(
            "resamples the six {size}x{size} faces '{name}' into a lat-long map on the CPU, once; no cube map: nothing reads one"
        ),
    }
}

fn kind_name(kind: &LightKind) -> &'static str {
    match kind {
        LightKind::Point { .. } => "point",
        LightKind::Directional { .. } => "directional",
        LightKind::Spot { .. } => "spot",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::builtin;

    #[test]
    fn default_scene_plans_a_shadow_pass_for_its_directional_light_then_forward() {
        let plan = FramePlan::build(&builtin::default_scene(), &Settings::default());
        let kinds: Vec<PassKind> = plan.passes.iter().map(|p| p.kind).collect();
        // Lights 0 and 1 are point lights (six cube faces each), light 2 the directional fill.
        let shadow = |light, map| PassKind::Shadow { light, map };
        assert_eq!(kinds, [shadow(0, 0), shadow(1, 1), shadow(2, 2), PassKind::Forward]);
        assert!(plan.passes[0].reason.contains("six cube-face tiles"), "{}", plan.passes[0].reason);
        assert!(plan.passes[3].reason.contains("phong"), "{}", plan.passes[3].reason);
        // The only thing left out is the environment, which the scene has none of.
        let skipped: Vec<&str> = plan.skipped.iter().map(|s| s.effect).collect();
        assert_eq!(skipped, ["environment"], "{:?}", plan.skipped);
        assert!(plan.once.is_empty());
        assert_eq!(plan.shadow_lights(), [0, 1, 2]);
    }

    #[test]
    fn a_flat_ground_under_everything_is_left_out_and_alone_it_makes_no_shadow_pass() {
        // builtin:default's ground is under every object and every light.
        let plan = FramePlan::build(&builtin::default_scene(), &Settings::default());
        assert!(plan.passes[0].reason.contains("leaves out 1 flat instance"), "{}", plan.passes[0].reason);
        // builtin:checkerboard is one flat quad under its light: nothing can cast.
        let scene = builtin::checkerboard_scene();
        let plan = FramePlan::build(&scene, &Settings::default());
        assert!(plan.shadow_lights().is_empty());
        assert!(plan.skipped.iter().any(|s| s.reason.starts_with("nothing can shadow anything from light 0")));
        // --force-all draws it anyway.
        let forced = FramePlan::build(&scene, &Settings { force_all: true, ..Settings::default() });
        assert_eq!(forced.shadow_lights(), [0]);
        assert!(!forced.passes[0].reason.contains("leaves out"));
    }

    #[test]
    fn shadow_maps_beyond_a_budget_are_dropped_with_a_reason() {
        let scene = builtin::shadows_scene();
        let mut plan = FramePlan::build(&scene, &Settings::default());
        assert_eq!(plan.shadow_lights(), [0, 1, 2, 3]);
        assert!(plan.limit_shadow_maps(4, "over budget").is_none());
        let warning = plan.limit_shadow_maps(1, "over budget").unwrap();
        assert_eq!(plan.shadow_lights(), [0]);
        assert!(warning.starts_with("3 light(s)"), "{warning}");
        assert_eq!(plan.skipped.iter().filter(|s| s.reason.ends_with("over budget")).count(), 3);
        plan.limit_shadow_maps(0, "none left").unwrap();
        assert_eq!(plan.passes.len(), 1);
        assert!(!plan.passes[0].reads.contains(&"shadow maps"));
    }

    #[test]
    fn shadows_off_or_no_caster_means_no_shadow_pass_and_says_why() {
        let scene = builtin::shadows_scene();
        let off = FramePlan::build(&scene, &Settings { shadows: ShadowFilter::Off, ..Settings::default() });
        assert_eq!(off.passes.len(), 1);
        assert_eq!(off.skipped[0].reason, "--shadows off");
        let mut quiet = scene.clone();
        for l in &mut quiet.lights {
            l.shadow.cast = false;
        }
        let plan = FramePlan::build(&quiet, &Settings::default());
        assert!(plan.shadow_lights().is_empty());
        assert_eq!(plan.skipped.iter().filter(|s| s.effect == "shadow").count(), quiet.lights.len());
        assert!(plan.skipped[0].reason.contains("cast_shadows = false"), "{:?}", plan.skipped);
        // builtin:shadows: all four lights cast, the point lamp too.
        assert_eq!(FramePlan::build(&scene, &Settings::default()).shadow_lights(), [0, 1, 2, 3]);
    }

    #[test]
    fn force_all_turns_every_effect_on() {
        let scene = builtin::mirror_scene();
        let (forced, settings) = force_all(&scene, &Settings { shadows: ShadowFilter::Off, ..Settings::default() });
        let plan = FramePlan::build(&forced, &settings);
        assert_eq!(plan.shadow_lights(), [0]);
        assert!(plan.has(PassKind::Skybox));
        assert!(!forced.textures.is_empty());
        let (forced, _) = force_all(&builtin::sphere_scene(), &Settings::default());
        let plan = FramePlan::build(&forced, &Settings::default());
        assert_eq!(plan.once.len(), 1);
        assert!(plan.skipped.iter().all(|s| s.effect != "environment" && s.effect != "shadow"), "{:?}", plan.skipped);
    }

    /// A pass whose output nothing reads is culled: the UV view shows no lighting, so no
    /// shadow map is rendered and no material keeps its reflection; the shadow-factor view
    /// reads the maps, so they stay.
    #[test]
    fn debug_views_without_lighting_cull_the_shadow_passes() {
        let uv = Settings { debug: DebugView::Uv, ..Settings::default() };
        let plan = FramePlan::build(&builtin::shadows_scene(), &uv);
        assert!(plan.shadow_lights().is_empty());
        assert!(plan.skipped[0].reason.contains("--debug uv shows no lighting"), "{:?}", plan.skipped);
        let mirror = builtin::mirror_scene();
        assert!(features::forward_variants(&mirror, &uv).iter().all(|v| !v.features.reflects));
        let factor = Settings { debug: DebugView::ShadowFactor, ..Settings::default() };
        assert_eq!(FramePlan::build(&builtin::shadows_scene(), &factor).shadow_lights(), [0, 1, 2, 3]);
    }

    #[test]
    fn a_scene_without_lights_says_so() {
        let mut scene = builtin::sphere_scene();
        scene.lights.clear();
        let plan = FramePlan::build(&scene, &Settings::default());
        let skipped: Vec<&str> = plan.skipped.iter().map(|s| s.effect).collect();
        assert_eq!(skipped, ["direct lighting", "environment"]);
    }
}
