//! `blinn plan`: the frame plan of a scene and settings, as text or as JSON. Everything it
//! prints is the plan's own: the passes with their reasons and uses, the pipelines each pass
//! lists with its specialization (the forward constants among it), the view, and the
//! resources of the plan's image table, which the renderer makes its images from.
//!
//! JSON schema `blinn-plan/1`:
//! `{schema, scene, settings: {width, height, shading, shadows, shadow_res, shadow_depth,
//! env_map}, view: {eye, target, up, yfov_degrees, aspect, framed}, environment_added: why
//! blinn added its neutral studio (null: it did not), draws: {instances, draws, instanced}
//! (the mesh instances, the draws they take, and how many of those are instanced), once:
//! [pass], passes: [pass],
//! skipped: [{effect, reason}], pipelines: [{name, pass, specialization}], resources: [{name,
//! kind, extent, format, bytes, used_by, usage}]}` with `pass = {name, kind, reason, inputs,
//! outputs}`. `once` runs when the renderer is made, `passes` every frame, in order. Only what
//! runs has resources: a scene without shadow casters has no shadow atlas, one without an
//! environment no cube map.

use crate::plan::resources::{ImageSpec, Resource, Shape};
use crate::plan::{FramePlan, PlannedPass};
use crate::scene::Scene;
use crate::settings::Settings;
use serde_json::{json, Value};

/// One pipeline the renderer builds, with the pass that builds it.
#[derive(Clone, Debug, PartialEq)]
pub struct ListedPipeline {
    pub name: String,
    pub pass: &'static str,
    pub specialization: Vec<(&'static str, String)>,
}

/// One image (or set of images) or buffer the renderer creates.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedResource {
    pub name: String,
    pub kind: &'static str,
    pub extent: String,
    pub format: String,
    pub bytes: u64,
    pub used_by: Vec<&'static str>,
    /// What its images are made for: the union of the plan's accesses to it.
    pub usage: Vec<&'static str>,
}

/// Every pass's pipelines, the once-passes' first.
pub fn pipelines(plan: &FramePlan) -> Vec<ListedPipeline> {
    plan.once
        .iter()
        .chain(&plan.passes)
        .flat_map(|p| {
            p.pipelines.iter().map(|pipeline| ListedPipeline {
                name: pipeline.name.clone(),
                pass: p.kind.name(),
                specialization: pipeline.specialization.clone(),
            })
        })
        .collect()
}

/// Every image of the plan's resource table, then the readback buffer and the scene's buffers.
pub fn resources(plan: &FramePlan, scene: &Scene) -> Vec<PlannedResource> {
    let mut out: Vec<PlannedResource> =
        plan.images.iter().filter(|(_, images)| !images.is_empty()).map(|(r, images)| entry(plan, r, images)).collect();
    if let Some(colour) = plan.images.images(Resource::HDR_COLOUR).first() {
        let targets = [Resource::HDR_COLOUR.name(), Resource::DEPTH.name()];
        let at = out.iter().rposition(|r| targets.contains(&r.name.as_str())).map_or(0, |i| i + 1);
        out.insert(
            at,
            PlannedResource {
                name: "readback".into(),
                kind: "buffer",
                extent: format!("{}x{}", colour.width, colour.height),
                format: colour.format.name().into(),
                bytes: colour.bytes(),
                used_by: vec!["readback"],
                usage: vec!["transfer destination"],
            },
        );
    }
    out.push(scene_buffers(scene));
    out
}

/// The passes that use `resource`, once-passes first, and the readback of an output.
fn users(plan: &FramePlan, resource: Resource) -> Vec<&'static str> {
    let mut users: Vec<&'static str> = Vec::new();
    for p in plan.once.iter().chain(&plan.passes).filter(|p| p.uses_resource(resource)) {
        if !users.contains(&p.kind.name()) {
            users.push(p.kind.name());
        }
    }
    if plan.outputs.contains(&resource) {
        users.push("readback");
    }
    users
}

/// One resource's entry: its image, or its images together.
fn entry(plan: &FramePlan, resource: Resource, images: &[ImageSpec]) -> PlannedResource {
    let extent = |i: &ImageSpec| {
        let size = match i.shape {
            Shape::Flat => format!("{}x{}", i.width, i.height),
            Shape::Cube => format!("6x{}x{}", i.width, i.height),
            Shape::Volume { depth } => format!("{}x{}x{depth}", i.width, i.height),
        };
        if i.levels > 1 {
            format!("{size} with mips")
        } else {
            size
        }
    };
    let first = &images[0];
    let same = |f: &dyn Fn(&ImageSpec) -> String| images.iter().all(|i| f(i) == f(first));
    let chains = images.iter().filter(|i| i.levels > 1).count();
    let name = match images.len() {
        1 => resource.name().to_string(),
        n => format!("{} ({n} images, {chains} with mip chains)", resource.name()),
    };
    PlannedResource {
        name,
        kind: if matches!(first.shape, Shape::Volume { .. }) { "3D image" } else { "image" },
        extent: if same(&extent) { extent(first) } else { "as decoded".into() },
        format: if same(&|i| i.format.name().to_string()) { first.format.name().into() } else { "mixed".into() },
        bytes: images.iter().map(ImageSpec::bytes).sum(),
        used_by: users(plan, resource),
        usage: first.usage.names(),
    }
}

/// The vertex and index storage buffers every mesh shares.
fn scene_buffers(scene: &Scene) -> PlannedResource {
    let vertices: u64 = scene.meshes.iter().map(|m| m.positions.len() as u64).sum();
    let indices: u64 = scene.meshes.iter().map(|m| m.indices.len() as u64).sum();
    PlannedResource {
        name: "scene buffers".into(),
        kind: "buffer",
        extent: format!("{vertices} vertices, {indices} indices"),
        format: "storage".into(),
        bytes: vertices * 80 + indices * 4,
        used_by: vec!["shadow", "forward"],
        usage: vec!["storage"],
    }
}

fn pass_json(p: &PlannedPass) -> Value {
    json!({
        "name": p.kind.label(),
        "kind": p.kind.name(),
        "reason": p.reason,
        "inputs": p.reads(),
        "outputs": p.writes(),
    })
}

pub fn to_json(plan: &FramePlan, scene: &Scene, settings: &Settings) -> Value {
    let draws = crate::scene::draw_batches::DrawCount::of(scene);
    json!({
        "schema": "blinn-plan/1",
        "scene": scene.name,
        "settings": {
            "width": settings.width,
            "height": settings.height,
            "shading": settings.shading.name(),
            "shadows": settings.shadows.name(),
            "shadow_res": settings.shadow_res,
            "shadow_depth": settings.shadow_depth.name(),
            "env_map": settings.env_map.name(),
        },
        "view": {
            "eye": plan.view.camera.eye.to_array(),
            "target": plan.view.camera.target.to_array(),
            "up": plan.view.camera.up.to_array(),
            "yfov_degrees": plan.view.camera.yfov_degrees,
            "aspect": plan.view.aspect,
            "framed": plan.view.framed,
        },
        "environment_added": scene.environment.as_ref().and_then(|e| e.added_because.clone()),
        "draws": {
            "instances": draws.instances,
            "draws": draws.draws,
            "instanced": draws.instanced,
        },
        "once": plan.once.iter().map(pass_json).collect::<Vec<_>>(),
        "passes": plan.passes.iter().map(pass_json).collect::<Vec<_>>(),
        "skipped": plan.skipped.iter().map(|s| json!({"effect": s.effect, "reason": s.reason})).collect::<Vec<_>>(),
        "pipelines": pipelines(plan).iter().map(|p| json!({
            "name": p.name,
            "pass": p.pass,
            "specialization": p.specialization.iter().map(|(k, v)| (k.to_string(), Value::from(v.clone()))).collect::<serde_json::Map<_, _>>(),
        })).collect::<Vec<_>>(),
        "resources": resources(plan, scene).iter().map(|r| json!({
            "name": r.name,
            "kind": r.kind,
            "extent": r.extent,
            "format": r.format,
            "bytes": r.bytes,
            "used_by": r.used_by,
            "usage": r.usage,
        })).collect::<Vec<_>>(),
    })
}

pub fn to_text(plan: &FramePlan, scene: &Scene, settings: &Settings) -> String {
    let mut out = format!(
        "plan for {} at {}x{} ({} shading, shadows {}, environment {})\n",
        scene.name,
        settings.width,
        settings.height,
        settings.shading.name(),
        settings.shadows.name(),
        if scene.environment.is_some() { settings.env_map.name() } else { "none" }
    );
    let c = &plan.view.camera;
    out.push_str(&format!(
        "view: eye {}, target {}, up {}, {} degrees high, aspect {}\n",
        c.eye, c.target, c.up, c.yfov_degrees, plan.view.aspect
    ));
    if plan.view.framed {
        out.push_str(&format!(
            "  the scene has no camera: this one frames its bounds from the front, {} degrees above\n",
            crate::scene::DEFAULT_VIEW_ELEVATION_DEGREES
        ));
    }
    if let Some(why) = scene.environment.as_ref().and_then(|e| e.added_because.as_ref()) {
        out.push_str(&format!("environment: blinn's neutral studio, added: {why}\n"));
    }
    let list = |out: &mut String, title: &str, passes: &[PlannedPass]| {
        out.push_str(&format!("{title}:\n"));
        if passes.is_empty() {
            out.push_str("  (none)\n");
        }
        for (i, p) in passes.iter().enumerate() {
            out.push_str(&format!("  {}. {}: {}\n", i + 1, p.kind.label(), p.reason));
            let reads = if p.reads().is_empty() { "nothing".to_string() } else { p.reads().join(", ") };
            out.push_str(&format!("     reads {reads}; writes {}\n", p.writes().join(", ")));
        }
    };
    list(&mut out, "once, when the renderer is made", &plan.once);
    list(&mut out, "every frame", &plan.passes);
    out.push_str("skipped:\n");
    if plan.skipped.is_empty() {
        out.push_str("  (nothing)\n");
    }
    for s in &plan.skipped {
        out.push_str(&format!("  {}: skipped, {}\n", s.effect, s.reason));
    }
    out.push_str("pipelines:\n");
    for p in pipelines(plan) {
        // The specialization constants, a long list, on a line of their own.
        let (constants, spec): (Vec<_>, Vec<_>) = p.specialization.iter().partition(|(k, _)| *k == "constants");
        let spec: Vec<String> = spec.iter().map(|(k, v)| format!("{k} {v}")).collect();
        if spec.is_empty() {
            out.push_str(&format!("  {}\n", p.name));
        } else {
            out.push_str(&format!("  {} ({})\n", p.name, spec.join(", ")));
        }
        for (_, values) in constants {
            out.push_str(&format!("     constants: {values}\n"));
        }
    }
    out.push_str("resources:\n");
    for r in resources(plan, scene) {
        out.push_str(&format!(
            "  {:<40} {:<28} {:<8} {:>10.2} MiB\n",
            r.name,
            r.extent,
            r.format,
            r.bytes as f64 / 1048576.0
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::builtin;

    /// The JSON keeps its documented shape, and agrees with the plan it describes.
    #[test]
    fn the_json_follows_the_schema_and_the_plan() {
        let scene = builtin::shadows_scene();
        let settings = Settings::default();
        let plan = FramePlan::build(&scene, &settings, &crate::plan::DeviceLimits::UNLIMITED).unwrap();
        let v = to_json(&plan, &scene, &settings);
        assert_eq!(v["schema"], "blinn-plan/1");
        let passes = v["passes"].as_array().unwrap();
        assert_eq!(passes.len(), plan.passes.len());
        for (p, want) in passes.iter().zip(&plan.passes) {
            for key in ["name", "kind", "reason", "inputs", "outputs"] {
                assert!(p.get(key).is_some(), "{key} missing in {p}");
            }
            assert_eq!(p["kind"], want.kind.name());
        }
        let names: Vec<&str> = v["pipelines"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
        assert_eq!(names, ["shadow depth", "forward phong [specular]"]);
        assert!(v["resources"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| !r["name"].as_str().unwrap().contains("environment")));
        // Nine tiles: three lights of 2048x2048 and the lamp's six faces, sized by what they
        // cover on screen, in an atlas no larger than the nine tiles' 3x3 grid of 2048^2 (with guard rings).
        let atlas = v["resources"].as_array().unwrap().iter().find(|r| r["name"] == "shadow atlas").unwrap();
        let layout = &plan.shadow.atlas;
        assert_eq!(layout.maps.iter().map(|m| m.tiles.len()).sum::<usize>(), 9);
        assert_eq!(atlas["usage"], json!(["depth target", "sampled", "transfer source"]));
        let lamp: Vec<u32> =
            layout.maps.iter().find(|m| m.tiles.len() == 6).unwrap().tiles.iter().map(|t| t.side).collect();
        assert!(lamp.iter().all(|&s| (64..=2048).contains(&s)) && lamp.iter().any(|&s| s < 2048), "{lamp:?}");
        assert_eq!(atlas["extent"], format!("{}x{}", layout.width, layout.height));
        assert_eq!(atlas["bytes"], u64::from(layout.width) * u64::from(layout.height) * 4);
        let grid = 3 * u64::from(2048 + 2 * crate::shadow::atlas::GUARD);
        assert!(atlas["bytes"].as_u64().unwrap() < grid * grid * 4, "{atlas}");
    }

    /// builtin:mirror: the environment runs once, the skybox every frame, and no shadow pass
    /// (its sun casts none); the text names what is skipped and why.
    #[test]
    fn the_mirror_plan_explains_itself() {
        let scene = builtin::mirror_scene();
        let settings = Settings::default();
        let plan = FramePlan::build(&scene, &settings, &crate::plan::DeviceLimits::UNLIMITED).unwrap();
        let text = to_text(&plan, &scene, &settings);
        assert!(text.contains("2. environment: converts the 1024x512 lat-long map"), "{text}");
        assert!(text.contains("1. forward:") && text.contains("2. skybox:"), "{text}");
        assert!(text.contains("shadow: skipped, light 0 'sun' has extras.cast_shadows = false"), "{text}");
        assert!(text.contains("environment conversion") && text.contains("skybox (environment cube)"), "{text}");
    }
}
