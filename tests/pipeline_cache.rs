//! The persistent pipeline cache through the CLI: a first run writes the file, a second
//! reads it, and a corrupt file is ignored (the run still succeeds) and replaced by a whole
//! one. The file format's checks have unit tests in src/gpu/pipeline_cache.rs.

mod common;

use std::path::Path;
use std::process::Command;

fn render_with_cache(cache: &Path, out: &Path) -> String {
    let run = Command::new(env!("CARGO_BIN_EXE_blinn"))
        .args(["render", "builtin:sphere", "--width", "32", "--height", "18", "--timings", "-o"])
        .arg(out)
        .env("XDG_CACHE_HOME", cache)
        .env("BLINN_VALIDATION", "1")
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("running blinn");
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stdout}\n{stderr}");
    assert!(!stderr.contains("[vulkan"), "validation spoke:\n{stderr}");
    stdout
}

fn cache_files(cache: &Path) -> Vec<std::path::PathBuf> {
    match std::fs::read_dir(cache.join("blinn")) {
        Ok(entries) => {
            entries.flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|e| e == "bin")).collect()
        }
        Err(_) => Vec::new(),
    }
}

#[test]
fn the_cache_is_written_read_and_a_corrupt_one_replaced() {
    let dir = common::scratch_dir("pipeline-cache");
    let cache = dir.join("cache");
    let out = dir.join("x.png");
    let cold = render_with_cache(&cache, &out);
    assert!(cold.contains("pipeline cache: cold"), "{cold}");
    let files = cache_files(&cache);
    assert_eq!(files.len(), 1, "one file for this device and driver: {files:?}");
    let warm = render_with_cache(&cache, &out);
    assert!(warm.contains("pipeline cache: warm"), "{warm}");

    std::fs::write(&files[0], b"BLNNPC01 but then nothing that makes sense").unwrap();
    let after_corruption = render_with_cache(&cache, &out);
    assert!(after_corruption.contains("pipeline cache ignored"), "{after_corruption}");
    let again = render_with_cache(&cache, &out);
    assert!(again.contains("pipeline cache: warm"), "the corrupt file was replaced: {again}");
}
