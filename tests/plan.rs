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
