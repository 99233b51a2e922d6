//! `blinn bench`: the report has every number the README's performance section quotes,
//! they are consistent with each other, and bad arguments are usage errors. (No timing is
//! asserted: these machines are too noisy for that.)

mod common;

use serde_json::Value;

fn bench(args: &[&str]) -> Value {
    let mut all = vec!["bench"];
    all.extend(args);
    all.extend(["--json", "--width", "96", "--height", "54", "--shadow-res", "256"]);
    let run = common::blinn(&all);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert!(!stderr.contains("[vulkan"), "validation spoke:\n{stderr}");
    serde_json::from_slice(&run.stdout).expect("blinn bench --json prints JSON")
}

#[test]
fn the_report_has_every_number_and_they_agree() {
    let report = bench(&["builtin:wgpu-shadow", "--frames", "4", "--warmup", "1", "--redraw-shadows"]);
    assert_eq!(report["schema"], "blinn-bench/1");
    assert_eq!(report["frames"], 4);
    let names: Vec<&str> = report["passes"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["shadow: light 0", "shadow: light 1", "forward"], "--redraw-shadows times every pass");
    let median = |v: &Value| v["median"].as_f64().unwrap();
    for pass in report["passes"].as_array().unwrap() {
        let s = &pass["gpu_ms"];
        assert!(s["min"].as_f64().unwrap() <= median(s) && median(s) <= s["max"].as_f64().unwrap(), "{pass}");
    }
    // The whole frame's span holds every pass's.
    let passes: f64 = report["passes"].as_array().unwrap().iter().map(|p| p["gpu_ms"]["min"].as_f64().unwrap()).sum();
    assert!(report["frame_gpu_ms"]["max"].as_f64().unwrap() >= passes * 0.99, "{report}");
    assert!(median(&report["wall_ms"]) >= median(&report["record_ms"]));
    assert!(
        report["first_frame_ms"].as_f64().unwrap() > median(&report["wall_ms"]),
        "the first frame makes the pipelines"
    );
    // Start-up: the steps to the first picture on the host fit inside the process's time,
    // and the first frame's GPU time inside its wall time.
    let st = &report["startup"];
    let part = |key: &str| st[key].as_f64().unwrap_or_else(|| panic!("startup.{key} missing in {st}"));
    let steps = ["instance_device_ms", "renderer_ms", "first_frame_ms", "readback_ms"];
    assert!(steps.iter().all(|k| part(k) >= 0.0), "{st}");
    assert!(steps.iter().map(|k| part(k)).sum::<f64>() <= part("process_ms"), "{st}");
    assert!(part("first_frame_gpu_ms") <= part("first_frame_ms") * 1.01, "{st}");
    assert!(part("renderer_ms") + part("first_frame_ms") <= report["first_frame_ms"].as_f64().unwrap() + 0.01, "{st}");
    assert!(["hit", "miss", "off"].contains(&st["pipeline_cache"].as_str().unwrap()), "{st}");
    let memory = report["memory"].as_array().unwrap();
    let shadow = memory.iter().find(|m| m["category"] == "shadow maps").unwrap();
    // Two 256x256 D32 tiles in a 2x1 atlas, each with its guard ring: what the plan says, and
    // at least that allocated.
    let drawn = 256 + 2 * blinn::shadow::atlas::GUARD;
    assert_eq!(shadow["planned"], 2 * drawn * drawn * 4);
    assert!(shadow["allocated"].as_u64().unwrap() >= shadow["planned"].as_u64().unwrap());

    // Without --redraw-shadows the maps are reused: only the forward pass is timed.
    let reused = bench(&["builtin:wgpu-shadow", "--frames", "2", "--warmup", "0"]);
    let names: Vec<&str> = reused["passes"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["forward"]);
}

#[test]
fn bad_bench_arguments_are_usage_errors() {
    for args in [vec!["bench", "--frames", "0"], vec!["bench", "--sweep", "colours"]] {
        let run = common::blinn(&args);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&run.stderr));
    }
}

#[test]
fn a_sweep_writes_its_table_and_plot() {
    let dir = common::scratch_dir("bench-sweep");
    let run =
        common::blinn(&["bench", "--sweep", "draws", "--frames", "2", "--warmup", "0", "-o", dir.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let table: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("bench-draws.json")).unwrap()).unwrap();
    let rows = table["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 5, "1 to 10,000 draws");
    for ext in ["md", "csv", "svg", "png"] {
        assert!(dir.join(format!("bench-draws.{ext}")).is_file(), "{ext}");
    }
}

#[test]
fn the_setup_says_where_the_mip_chain_was_built_and_what_it_took() {
    let setup =
        |mips: &str| bench(&["builtin:wgpu-mipmap", "--frames", "1", "--warmup", "0", "--mips", mips])["setup"].clone();
    let cpu = setup("cpu");
    let filter = cpu["mips_cpu_ms"].as_f64().expect("--mips cpu times its box filter");
    // The CPU chain is built inside the scene's upload, whose wall time holds it.
    assert!(filter > 0.0 && filter <= cpu["upload_ms"].as_f64().unwrap(), "{cpu}");
    assert!(cpu["textures_gpu_ms"].as_f64().is_some(), "the levels' copies are timed: {cpu}");
    let blit = setup("blit");
    assert!(blit["mips_cpu_ms"].is_null(), "blits build no chain on the CPU: {blit}");
    assert!(blit["textures_gpu_ms"].as_f64().is_some(), "the upload and the blits are timed: {blit}");
}
