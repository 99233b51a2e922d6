//! The shadow passes a scene calls for: one per light that casts, whose map something could
//! show a shadow in, within the device's largest image. Whether anything reads the maps is
//! left to reachability (a debug view without lighting reads none).

use super::constants::TessellationConstants;
use super::resources::{Access, Format, ImageSpec, Resource, ResourceTable, Shape, Use};
use super::view::FrameView;
use super::{DeviceLimits, PassKind, PlannedPass, PlannedPipeline, SkippedEffect};
use crate::error::{Error, Result};
use crate::scene::{AlphaMode, LightKind, Scene};
use crate::settings::{PointFaces, Settings, ShadowDepth, ShadowFilter, PCSS_GRID_RANGE};
use crate::shadow::atlas::{self, Layout};
use crate::shadow::coverage;

impl Resource {
    /// Every light's shadow map, as tiles of one depth image.
    pub const SHADOW_ATLAS: Resource = Resource::named("shadow atlas");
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

/// `--shadows pcss`'s constants (which no flag sets: the studies do) are usable.
pub fn check_pcss(settings: &Settings) -> Result<()> {
    let (lo, hi) = PCSS_GRID_RANGE;
    let p = settings.pcss;
    if !(lo..=hi).contains(&p.search_grid) || !(lo..=hi).contains(&p.filter_grid) || p.max_texels == 0 {
        return Err(Error::Usage(format!(
            "PCSS grids must be {lo} to {hi} samples a side, and its reach positive: {p:?}"
        )));
    }
    Ok(())
}

/// Keeps the casters whose maps fit in the device's largest image (the first lights win);
/// the others go to `skipped`. Returns the atlas of those that fit and, when some did not, a
/// warning saying how many.
pub fn within_limits(
    scene: &Scene,
    (settings, view): (&Settings, &FrameView),
    limits: &DeviceLimits,
    casters: &mut Vec<(usize, Vec<bool>)>,
    skipped: &mut Vec<SkippedEffect>,
) -> (Layout, Option<String>) {
    let lights: Vec<usize> = casters.iter().map(|(l, _)| *l).collect();
    let max = limits.max_image_dimension_2d;
    // Each light's sides are worked out once; only the packing is tried per prefix.
    let maps = map_sides(scene, (settings, view), &lights);
    let (fitting, layout) =
        (0..=maps.len()).rev().find_map(|n| atlas::pack(&maps[..n], max).map(|layout| (n, layout))).unwrap_or_default();
    if lights.len() <= fitting {
        return (layout, None);
    }
    let why = format!(
        "their shadow maps (up to {r}x{r} a tile) would not fit in this device's largest image ({max}x{max}); lower --shadow-res",
        r = settings.shadow_res
    );
    for &light in &lights[fitting..] {
        skipped.push(SkippedEffect { effect: "shadow", reason: format!("light {light}: {why}") });
    }
    casters.truncate(fitting);
    (layout, Some(format!("{} light(s) cast no shadow: {why}", lights.len() - fitting)))
}

/// Each of `lights` (in map order) with its tiles' sides: a point light's six faces sized by
/// their coverage of the screen (or all at --shadow-res), one tile of --shadow-res otherwise.
fn map_sides(scene: &Scene, (settings, view): (&Settings, &FrameView), lights: &[usize]) -> Vec<(usize, Vec<u32>)> {
    let screen = coverage_screen(settings, view);
    let bounds = crate::shadow::views::scene_bounds(scene);
    lights
        .iter()
        .map(|&light| {
            let kind = &scene.lights[light].kind;
            let sides = match (kind, &screen) {
                (LightKind::Point { position }, Some(screen)) => {
                    coverage::point_face_sides(position.as_dvec3(), &bounds, screen, settings.shadow_res).to_vec()
                }
                // Point faces are powers of two (shadow.glsl unpacks their sides as such).
                (LightKind::Point { .. }, None) => vec![1 << settings.shadow_res.max(1).ilog2(); 6],
                _ => vec![settings.shadow_res],
            };
            (light, sides)
        })
        .collect()
}

/// The camera point lights' faces are sized for; None for --point-faces full and when the
/// camera will move (the viewer, --force-all), where every face gets --shadow-res (or the power
/// of two below it).
fn coverage_screen(settings: &Settings, view: &FrameView) -> Option<coverage::Screen> {
    if settings.point_faces == PointFaces::Full || settings.derived.free_camera || settings.derived.force_all {
        return None;
    }
    Some(coverage::Screen {
        view_proj: crate::projection::view_projection(&view.camera, view.aspect).as_dmat4(),
        width: view.width,
        height: view.height,
    })
}

/// The shadow passes of `casters` (in map order, each with the instances it draws), placed
/// in `atlas`. The first map clears the atlas; the others keep the tiles drawn before them.
/// The materials `displaced` says are displaced by tessellation are tessellated here too,
/// reading their height maps. The first pass lists the pipelines they all share.
pub fn shadow_passes(
    scene: &Scene,
    settings: &Settings,
    (casters, atlas): (&[(usize, Vec<bool>)], &Layout),
    displaced: &[bool],
) -> Vec<PlannedPass> {
    let displaced: Vec<&str> =
        displaced.iter().enumerate().filter(|(_, &d)| d).map(|(m, _)| scene.materials[m].name.as_str()).collect();
    casters
        .iter()
        .zip(&atlas.maps)
        .enumerate()
        .map(|(map, ((_, casting), place))| {
            let light = place.light;
            let mut uses = vec![
                Use::new(Resource::SCENE_BUFFERS, Access::BufferRead),
                Use::new(Resource::SHADOW_ATLAS, Access::DepthTarget { keep: map > 0 }),
            ];
            let tessellates = if displaced.is_empty() {
                String::new()
            } else {
                uses.push(Use::new(Resource::TEXTURES, Access::SampledTessellation));
                format!(
                    "; tessellates {} at the camera's levels, so the displaced surface that is seen is the one that casts",
                    displaced.join(", ")
                )
            };
            let reason = format!(
                "light {light} '{}' casts shadows ({}): {} {} depth, filtered {}; rendered in the first frame and again only when a light or caster changes{}{tessellates}",
                scene.lights[light].name,
                kind_name(&scene.lights[light].kind),
                tile_sizes(place),
                settings.shadow_depth.name().to_uppercase(),
                settings.shadows.name(),
                left_out_casters(casting),
            );
            let pass = PlannedPass::new(PassKind::Shadow { light, map }, reason, uses).unread(unread_reason(settings));
            if map == 0 {
                pass.pipelines(pipelines(settings, &displaced))
            } else {
                pass
            }
        })
        .collect()
}

/// The shadow passes' pipelines: every caster's depth, and the tessellated one of displaced
/// materials (passes::shadow builds them under these names).
fn pipelines(settings: &Settings, displaced: &[&str]) -> Vec<PlannedPipeline> {
    let depth = ("depth", settings.shadow_depth.name().to_uppercase());
    let b = settings.shadow_bias;
    let bias = ("bias", format!("{},{},{}", b.constant, b.slope, b.normal));
    let mut out = vec![PlannedPipeline::new(SHADOW_PIPELINE, vec![depth.clone(), bias.clone()])];
    if !displaced.is_empty() {
        out.push(PlannedPipeline::new(
            SHADOW_DISPLACED_PIPELINE,
            vec![
                depth,
                bias,
                ("tessellation", format!("{} at the camera's levels", settings.tessellation)),
                ("why", "these materials displace their geometry, and the displaced surface casts".into()),
                ("materials", displaced.join(", ")),
            ],
        ));
    }
    out
}

/// The shadow pass's pipelines' names.
pub const SHADOW_PIPELINE: &str = "shadow depth";
pub const SHADOW_DISPLACED_PIPELINE: &str = "shadow depth [displaced (tessellated)]";

/// What the shadow passes were decided to draw, and with what.
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowPlan {
    /// Where each shadow pass's map lies in the atlas, in map order (empty without).
    pub atlas: Layout,
    /// Per light: the instances its shadow pass draws (None without a shadow pass).
    casting: Vec<Option<Vec<bool>>>,
    pub depth: Format,
    /// vkCmdSetDepthBias's constant and slope factors, and the normal offset in texels.
    pub bias: (f32, f32, f32),
    /// A camera that will move: directional maps fit the whole scene, which holds from
    /// anywhere, rather than the view.
    pub whole_scene_fit: bool,
    /// Per material: displaced by tessellation, and drawn by the tessellated pipeline with
    /// these constants.
    pub displaced: Vec<bool>,
    pub tessellation: Option<TessellationConstants>,
}

impl ShadowPlan {
    /// The plan of the shadow passes that survived culling (`lights`, in map order).
    pub fn of(
        settings: &Settings,
        (atlas, casters): (Layout, Vec<(usize, Vec<bool>)>),
        lights: &[usize],
        (displaced, tessellation): (&[bool], TessellationConstants),
    ) -> ShadowPlan {
        let mut atlas = atlas;
        atlas.maps.retain(|m| lights.contains(&m.light));
        if atlas.maps.is_empty() {
            atlas = Layout::default();
        }
        let mut casting = vec![None; casters.iter().map(|(l, _)| l + 1).max().unwrap_or(0)];
        for (light, instances) in casters.into_iter().filter(|(l, _)| lights.contains(l)) {
            casting[light] = Some(instances);
        }
        let b = settings.shadow_bias;
        ShadowPlan {
            atlas,
            casting,
            depth: depth_format(settings),
            bias: (b.constant, b.slope, b.normal),
            whole_scene_fit: settings.derived.free_camera,
            displaced: displaced.to_vec(),
            tessellation: displaced.contains(&true).then_some(tessellation),
        }
    }

    /// The instances light `light`'s shadow pass draws: all but the flat ones that can shadow
    /// nothing from it (shadow::casters).
    pub fn casting(&self, light: usize) -> &[bool] {
        self.casting.get(light).and_then(|c| c.as_deref()).unwrap_or(&[])
    }
}

fn depth_format(settings: &Settings) -> Format {
    match settings.shadow_depth {
        ShadowDepth::D32 => Format::D32,
        ShadowDepth::D16 => Format::D16,
    }
}

/// The atlas: one depth image holding every map's tiles (none without a map).
pub fn declare(settings: &Settings, atlas: &Layout, images: &mut ResourceTable) {
    let tiles: usize = atlas.maps.iter().map(|m| m.tiles.len()).sum();
    if tiles > 0 {
        let spec = ImageSpec::new("shadow atlas", depth_format(settings), (atlas.width, atlas.height), Shape::Flat);
        images.declare(Resource::SHADOW_ATLAS, vec![spec]);
    }
}

/// "one tile of 2048x2048", or a point light's faces: "six cube-face tiles of 1024, 64, 64,
/// 1024, 64, 512 texels a side (sized by their coverage of the screen)".
pub fn tile_sizes(place: &atlas::MapPlace) -> String {
    match place.tiles.as_slice() {
        [one] => format!("one tile of {s}x{s}", s = one.side),
        tiles => {
            let sides: Vec<String> = tiles.iter().map(|t| t.side.to_string()).collect();
            format!("six cube-face tiles of {} texels a side", sides.join(", "))
        }
    }
}

/// Why a shadow pass that nothing reads is left out.
pub fn unread_reason(settings: &Settings) -> String {
    format!("--debug {} shows no lighting: nothing reads a shadow map", settings.debug.name())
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
        casts && scene.materials.get(inst.material).is_none_or(|m| m.alpha_mode != AlphaMode::Blend)
    })
}

/// shadow::casters::casting_instances, or every instance under --force-all.
fn casting_instances_for(scene: &Scene, settings: &Settings, light: usize) -> Vec<bool> {
    if settings.derived.force_all {
        return vec![true; scene.instances.len()];
    }
    crate::shadow::casters::casting_instances(scene, light)
}

pub fn kind_name(kind: &LightKind) -> &'static str {
    match kind {
        LightKind::Point { .. } => "point",
        LightKind::Directional { .. } => "directional",
        LightKind::Spot { .. } => "spot",
    }
}
