//! `blinn capture` and RenderDoc: the manifest agrees with the plan, every image it names
//! exists and decodes at its size, the page shows every pass with its images loaded in
//! headless Chromium, and a frame captured by RenderDoc replays in RenderDoc's own Python API
//! with the labelled passes, their draws, and the final target blinn itself wrote.

mod common;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const SMALL: [&str; 6] = ["--width", "96", "--height", "54", "--shadow-res", "256"];

fn capture(scene: &str, dir: &Path, extra: &[&str]) -> Value {
    let mut args = vec!["capture", scene, "-o", dir.to_str().unwrap()];
    args.extend(SMALL);
    args.extend(extra);
    let run = common::blinn(&args);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "blinn capture {scene} failed:\n{stderr}");
    assert!(!stderr.contains("[vulkan"), "validation spoke:\n{stderr}");
    let text = std::fs::read_to_string(dir.join("manifest.json")).expect("manifest.json");
    serde_json::from_str(&text).expect("manifest.json is JSON")
}

fn plan_json(scene: &str) -> Value {
    let mut args = vec!["plan", scene, "--json"];
    args.extend(SMALL);
    let run = common::blinn(&args);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    serde_json::from_slice(&run.stdout).unwrap()
}

fn names(list: &Value) -> Vec<String> {
    list.as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap().to_string()).collect()
}

/// Every image of the manifest (frame, once, passes).
fn images(manifest: &Value) -> Vec<Value> {
    let mut all = vec![manifest["frame"].clone()];
    for section in ["once", "passes"] {
        for pass in manifest[section].as_array().unwrap() {
            all.extend(pass["images"].as_array().unwrap().iter().cloned());
        }
    }
    all
}

fn assert_decodes(dir: &Path, relative: &str, width: u64, height: u64) {
    let path = dir.join(relative);
    let image = image::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!((u64::from(image.width()), u64::from(image.height())), (width, height), "{}", path.display());
}

#[test]
fn the_manifest_agrees_with_the_plan_and_every_image_it_names_decodes() {
    let root = common::scratch_dir("capture-manifest");
    for scene in ["builtin:mirror", "builtin:shadows", "builtin:checkerboard"] {
        let dir = root.join(scene.replace(':', "-"));
        let manifest = capture(scene, &dir, &[]);
        let plan = plan_json(scene);
        assert_eq!(manifest["schema"], "blinn-capture/1");
        assert_eq!(names(&manifest["passes"]), names(&plan["passes"]), "{scene}: passes in the plan's order");
        assert_eq!(names(&manifest["once"]), names(&plan["once"]), "{scene}: the work done once");
        assert_eq!(manifest["plan"], plan, "{scene}: the manifest embeds the plan");
        for image in images(&manifest) {
            let (w, h) = (image["width"].as_u64().unwrap(), image["height"].as_u64().unwrap());
            assert_decodes(&dir, image["png"].as_str().unwrap(), w, h);
            if let Some(exr) = image["exr"].as_str() {
                assert_decodes(&dir, exr, w, h);
            }
        }
        for pass in manifest["passes"].as_array().unwrap() {
            let what = format!("{scene}: {}", pass["name"]);
            assert!(pass["gpu_ms"].as_f64().unwrap() > 0.0, "{what}: timed");
            assert!(!pass["images"].as_array().unwrap().is_empty(), "{what}: has its outputs");
            assert!(!pass["draws"].as_array().unwrap().is_empty(), "{what}: lists its draws");
            let stats = &pass["statistics"];
            assert!(stats["vertex_invocations"].as_u64().unwrap() > 0, "{what}: {stats}");
        }
        let forward = manifest["passes"].as_array().unwrap().iter().find(|p| p["kind"] == "forward").unwrap();
        assert!(forward["statistics"]["fragment_invocations"].as_u64().unwrap() > 0);
        let barriers: Vec<&str> =
            forward["barriers"].as_array().unwrap().iter().map(|b| b["image"].as_str().unwrap()).collect();
        // A depth buffer's transition is listed where the plan gives the forward pass one
        // (not for the checkerboard's one flat quad).
        let plan_forward = plan["passes"].as_array().unwrap().iter().find(|p| p["kind"] == "forward").unwrap();
        let writes_depth = plan_forward["outputs"].as_array().unwrap().iter().any(|o| o == "depth");
        assert_eq!(writes_depth, !scene.contains("checkerboard"), "{scene}: {plan_forward}");
        assert_eq!(barriers.contains(&"depth"), writes_depth, "{scene}: depth transitions: {barriers:?}");
        assert!(manifest["allocations"]["total_bytes"].as_u64().unwrap() > 0);
    }
    // The details that tell the scenes apart: the mirror's cube has every level as six
    // faces and a cross; the lamp's shadow pass draws each instance once per cube face; the
    // checkerboard's texture has its whole chain.
    let mirror: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("builtin-mirror/manifest.json")).unwrap()).unwrap();
    let cube_chain = mirror["once"].as_array().unwrap().iter().find(|o| o["name"] == "mip chains: environment cube");
    let env = &cube_chain.expect("the mirror's cube gets its chain once")["images"];
    let crosses = env.as_array().unwrap().iter().filter(|i| i["role"] == "cube cross").count();
    let faces = env.as_array().unwrap().iter().filter(|i| i["role"] == "cube face").count();
    assert_eq!((crosses, faces), (9, 54), "a 256 cube has 9 levels");
    let shadows: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("builtin-shadows/manifest.json")).unwrap()).unwrap();
    let lamp = shadows["passes"].as_array().unwrap().iter().find(|p| p["name"] == "shadow: light 2").unwrap();
    // Four casters (not the ground) on each of six faces, in three draws a face: two of
    // them are copies of one mesh and material, one instanced draw.
    let draws = lamp["draws"].as_array().unwrap();
    assert_eq!(draws.len(), 6 * 3, "three draws on each of six faces");
    let instances: u64 = draws.iter().map(|d| d["instances"].as_u64().unwrap()).sum();
    assert_eq!(instances, 6 * 4, "four casters (not the ground) on each of six faces");
    let checker: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("builtin-checkerboard/manifest.json")).unwrap())
            .unwrap();
    let levels = checker["once"][0]["images"].as_array().unwrap().len();
    assert!(levels >= 9, "the checkerboard's texture with its chain: {levels} levels");
}

#[test]
fn an_existing_folder_is_replaced_only_with_force() {
    let root = common::scratch_dir("capture-force");
    let dir = root.join("cap");
    capture("builtin:sphere", &dir, &[]);
    let before = std::fs::read(dir.join("manifest.json")).unwrap();
    let mut args = vec!["capture", "builtin:mirror", "-o", dir.to_str().unwrap()];
    args.extend(SMALL);
    let refused = common::blinn(&args);
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&refused.stderr).contains("--force"),
        "{}",
        String::from_utf8_lossy(&refused.stderr)
    );
    assert_eq!(std::fs::read(dir.join("manifest.json")).unwrap(), before, "the old capture is untouched");
    let replaced = capture("builtin:mirror", &dir, &["--force"]);
    assert_eq!(replaced["scene"], "builtin:mirror");
    let leftovers: Vec<PathBuf> =
        std::fs::read_dir(&root).unwrap().flatten().map(|e| e.path()).filter(|p| p != &dir).collect();
    assert!(leftovers.is_empty(), "no temporary folder is left: {leftovers:?}");
}

fn tool(name: &str, package: &str) -> PathBuf {
    let found = std::env::var_os("PATH")
        .and_then(|paths| std::env::split_paths(&paths).map(|p| p.join(name)).find(|p| p.is_file()));
    found.unwrap_or_else(|| panic!("this test needs {name}: install {package} (scripts/install-deps does)"))
}

#[test]
fn the_page_shows_every_pass_with_its_images_in_headless_chromium() {
    let chromium = tool("chromium", "chromium");
    let root = common::scratch_dir("capture-html");
    let dir = root.join("cap");
    let manifest = capture("builtin:mirror", &dir, &[]);
    let profile = root.join("chromium-profile");
    let page = format!("file://{}", dir.join("index.html").display());
    let run = Command::new(chromium)
        .args(["--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--v=0"])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(["--virtual-time-budget=10000", "--dump-dom", &page])
        .output()
        .expect("running chromium");
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let dom = String::from_utf8_lossy(&run.stdout);
    let log = String::from_utf8_lossy(&run.stderr);
    assert!(dom.contains(r#"data-ready="yes""#), "the page's load handler ran");
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    assert!(console.is_empty(), "the page logged to the console: {console:?}");
    for pass in names(&manifest["passes"]).iter().chain(&names(&manifest["once"])) {
        assert!(dom.contains(&format!(r#"data-pass="{pass}""#)), "{pass} is listed");
    }
    let loaded = dom.matches(r#"data-loaded="yes""#).count();
    assert_eq!(loaded, images(&manifest).len(), "every image shown has loaded");
    assert!(!dom.contains(r#"data-loaded="no""#));
}

#[test]
fn renderdoc_replays_the_frame_with_its_labelled_passes_and_blinn_s_pixels() {
    let renderdoccmd = tool("renderdoccmd", "renderdoccmd");
    let python = PathBuf::from("/usr/bin/python3");
    let module = Command::new(&python).args(["-c", "import renderdoc"]).output().expect("running /usr/bin/python3");
    assert!(
        module.status.success(),
        "this test needs RenderDoc's Python module: install python3-renderdoc (scripts/install-deps does)"
    );
    let dir = common::scratch_dir("renderdoc");
    let out = dir.join("frame.exr");
    let run = Command::new(renderdoccmd)
        .args(["capture", "-w", "-c"])
        .arg(dir.join("frame"))
        .arg(env!("CARGO_BIN_EXE_blinn"))
        .args(["render", "builtin:shadows", "--renderdoc", "-o", out.to_str().unwrap()])
        .args(SMALL)
        .env("BLINN_VALIDATION", "1")
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("running renderdoccmd");
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    // renderdoccmd does not pass blinn's exit status on: read what blinn printed.
    assert!(
        !stderr.contains("validation reported")
            && !stderr.contains("[vulkan error]")
            && !stderr.contains("[vulkan warning]"),
        "validation spoke under RenderDoc:\n{stderr}"
    );
    let rdc = stdout
        .lines()
        .find_map(|l| l.strip_prefix("renderdoc: wrote "))
        .unwrap_or_else(|| panic!("blinn printed no capture path:\n{stdout}\n{stderr}"))
        .to_string();
    let target = dir.join("target.exr");
    let inspect = Command::new(&python)
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/renderdoc/inspect_capture.py"))
        .args([&rdc, target.to_str().unwrap(), "forward"])
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("running the replay script");
    assert!(inspect.status.success(), "{}", String::from_utf8_lossy(&inspect.stderr));
    let report: Value = serde_json::from_slice(&inspect.stdout).unwrap();
    let markers: Vec<(String, u64)> = report["markers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| (m["name"].as_str().unwrap().to_string(), m["draws"].as_u64().unwrap()))
        .collect();
    // builtin:shadows: four shadow passes (the lamp's six faces) of the four instances that
    // can cast (the flat ground under everything is left out), the forward pass with all
    // five instances, then the readback copy. Two of the casters are copies of one mesh
    // and material, one instanced draw: three draws per shadow tile, four in the forward pass.
    let want = [
        ("shadow: light 0", 3),
        ("shadow: light 1", 3),
        ("shadow: light 2", 18),
        ("shadow: light 3", 3),
        ("forward", 4),
        ("readback", 0),
    ];
    let want: Vec<(String, u64)> = want.iter().map(|(n, d)| (n.to_string(), *d)).collect();
    assert_eq!(markers, want);
    let theirs = image::open(&target).expect("RenderDoc's EXR").into_rgba32f();
    let ours = image::open(&out).expect("blinn's EXR").into_rgba32f();
    assert_eq!(theirs.dimensions(), ours.dimensions());
    let worst = theirs
        .pixels()
        .zip(ours.pixels())
        .flat_map(|(a, b)| (0..3).map(move |c| (a[c] - b[c]).abs()))
        .fold(0.0f32, f32::max);
    assert!(worst < 1e-3, "RenderDoc's forward target differs from blinn's output by {worst}");
}

#[test]
fn renderdoc_without_renderdoc_says_how_to_attach_it() {
    let dir = common::scratch_dir("renderdoc-missing");
    let out = dir.join("x.png");
    let run = common::blinn(&[
        "render",
        "builtin:sphere",
        "--renderdoc",
        "-o",
        out.to_str().unwrap(),
        "--width",
        "32",
        "--height",
        "18",
    ]);
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("RenderDoc is not attached") && stderr.contains("renderdoccmd capture"), "{stderr}");
    assert!(!out.exists(), "nothing is rendered");
}

/// `--solid baked N` volumes appear in the capture: the solid bake pass lists, per baked
/// material, each slice of its level 0 (t as grey PNG, the raw values as EXR; all N of them
/// at N = 8, under the 16-slice cap) and a strip of them, and every file decodes at its
/// size; the page folds the single slices away and shows the strip.
#[test]
fn baked_volumes_appear_in_captures_as_slices_and_a_strip() {
    let dir = common::scratch_dir("capture-volumes").join("marble");
    let manifest = capture("builtin:marble", &dir, &["--solid", "baked", "8"]);
    let bake = manifest["once"].as_array().unwrap().iter().find(|p| p["name"] == "solid bake").expect("the bake pass");
    let images = bake["images"].as_array().unwrap();
    let role = |r: &str| images.iter().filter(|i| i["role"] == r).count();
    assert_eq!((role("volume slice"), role("volume strip")), (3 * 8, 3), "{images:#?}");
    for image in images {
        let (w, h) = (image["width"].as_u64().unwrap(), image["height"].as_u64().unwrap());
        assert_decodes(&dir, image["png"].as_str().unwrap(), w, h);
        assert_decodes(&dir, image["exr"].as_str().unwrap(), w, h);
        let expected = if image["role"] == "volume strip" { (64, 8) } else { (8, 8) };
        assert_eq!((w, h), expected, "{image}");
    }
    let page = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(page.contains("volume slices") && page.contains("slices 0, 1, 2"), "the page shows the strips");
}
