//! Feeds arbitrary bytes to the glTF loader as a file on disk. The loader must refuse a broken
//! file with an error, never panic, hang or allocate without bound. Inputs that start with the
//! GLB magic are written as `input.glb`, the rest as `input.gltf`, the way a user would name
//! them (the loader itself decides by the magic, not by the extension).
#![no_main]

use blinn::scene::gltf::{load, LoadOptions};
use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use std::sync::OnceLock;

/// One scratch folder per fuzzing process; a URI in the input can only name files in it (or
/// absolute paths, which the loader must also survive).
fn scratch() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("blinn-fuzz-gltf-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("creating the fuzz scratch folder");
        dir
    })
}

fuzz_target!(|data: &[u8]| {
    let name = if data.starts_with(b"glTF") { "input.glb" } else { "input.gltf" };
    let path = scratch().join(name);
    std::fs::write(&path, data).expect("writing the fuzz input");
    // Errors are the expected outcome for almost every input; only a panic is a finding.
    let _ = load(&path, &LoadOptions::default());
});
