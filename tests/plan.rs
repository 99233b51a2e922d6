//! The frame plan against what the renderer does: for every built-in scene, the passes
//! recorded in a frame are the plan's, in order; `blinn plan` prints it as text and JSON.

mod common;

use blinn::plan::{FramePlan, PassKind};
use blinn::scene::builtin;
use blinn::settings::{Settings, ShadowFilter};

#[test]
fn every_builtin_records_exactly_its_plan() {
    for (name, _) in builtin::BUILTINS {
        let scene = builtin::load(name).unwrap();
        for shadows in [ShadowFilter::Pcf3, ShadowFilter::Off] {
            let settings = Settings { width: 64, height: 36, shadows, ..Settings::default() };
            let plan = FramePlan::build(&scene, &settings);
            let frame = common::render(&scene, &settings);
            let planned: Vec<PassKind> = plan.passes.iter().map(|p| p.kind).collect();
            assert_eq!(frame.recorded, planned, "builtin:{name} with --shadows {}", shadows.name());
        }
    }
}

#[test]
fn blinn_plan_prints_text_and_json() {
    let run = common::blinn(&["plan", "builtin:mirror", "--json"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).expect("blinn plan --json prints JSON");
    assert_eq!(v["schema"], "blinn-plan/1");
    let kinds: Vec<&str> = v["passes"].as_array().unwrap().iter().map(|p| p["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["skybox", "forward"]);
    assert_eq!(v["once"][0]["kind"], "environment");
    let run = common::blinn(&["plan", "builtin:shadows", "--shadows", "off"]);
    let text = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success());
    assert!(text.contains("shadow: skipped, --shadows off"), "{text}");
    assert!(text.contains("1. forward:"), "{text}");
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
