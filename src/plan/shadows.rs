//! The shadow passes a scene calls for: one per light that casts, whose map something could
//! show a shadow in, within the device's largest image. Whether anything reads the maps is
//! left to reachability (a debug view without lighting reads none).

use super::resources::{Access, Resource, Use};
use super::view::FrameView;
use super::{DeviceLimits, PassKind, PlannedPass, SkippedEffect};
use crate::error::{Error, Result};
use crate::scene::{AlphaMode, LightKind, Scene};
use crate::settings::{PointFaces, Settings, ShadowFilter, PCSS_GRID_RANGE};
use crate::shadow::atlas::{self, Layout};
use crate::shadow::coverage;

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

/// The shadow pass of map `map`, for `light`. The first map clears the atlas; the others keep
/// the tiles drawn before them.
/// `displaced`: the materials whose geometry is displaced by tessellation; the pass
/// tessellates them too, reading their height maps.
pub fn shadow_pass(
    scene: &Scene,
    settings: &Settings,
    map: usize,
    place: &atlas::MapPlace,
    casting: &[bool],
    displaced: &[&str],
) -> PlannedPass {
    let light = place.light;
    let mut uses = vec![
        Use::new(Resource::SceneBuffers, Access::BufferRead),
        Use::new(Resource::ShadowAtlas, Access::DepthTarget { keep: map > 0 }),
    ];
    let tessellates = if displaced.is_empty() {
        String::new()
    } else {
        uses.push(Use::new(Resource::Textures, Access::SampledTessellation));
        format!(
            "; tessellates {} at the camera's levels, so the displaced surface that is seen is the one that casts",
            displaced.join(", ")
        )
    };
    PlannedPass {
        kind: PassKind::Shadow { light, map },
        reason: format!(
            "light {light} '{}' casts shadows ({}): {} {} depth, filtered {}; rendered in the first frame and again only when a light or caster changes{}{tessellates}",
            scene.lights[light].name,
            kind_name(&scene.lights[light].kind),
            tile_sizes(place),
            settings.shadow_depth.name().to_uppercase(),
            settings.shadows.name(),
            left_out_casters(casting),
        ),
        uses,
        side_effect: false,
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
