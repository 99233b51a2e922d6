//! Real files as glTF tools write them: the vendored samples passed through Debian's
//! gltfpack (0.18) render like the originals, by FLIP: quantized (KHR_mesh_quantization),
//! meshopt-compressed (`-c`, EXT_meshopt_compression) and compressed with filters (`-cc`:
//! octahedral normals and tangents, exponential positions).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn gltfpack() -> PathBuf {
    let path = PathBuf::from("/usr/bin/gltfpack");
    assert!(path.is_file(), "this test needs gltfpack: install it with `scripts/install-deps test`");
    path
}

fn pack(input: &Path, output: &Path, flags: &[&str]) {
    let run = Command::new(gltfpack()).arg("-i").arg(input).arg("-o").arg(output).args(flags).output().unwrap();
    assert!(run.status.success(), "gltfpack {flags:?}: {}", String::from_utf8_lossy(&run.stderr));
}

fn render(file: &Path, png: &Path) -> std::process::Output {
    common::blinn(&["render", file.to_str().unwrap(), "-o", png.to_str().unwrap(), "--width", "240", "--height", "180"])
}

/// Positions, normals, tangents and texture coordinates quantized to 8 to 16 bits move each
/// vertex by up to about 1/16000 of the mesh's extent, and normals by up to 1/127. Mean FLIP
/// between the renders at 240x180 measured 0.0005 (Duck) to 0.0017 (BoxTextured) for each
/// of the three packings; the bound is three times the largest.
#[test]
fn packed_samples_render_like_the_originals() {
    let dir = common::scratch_dir("gltf-packed");
    for name in ["Duck", "BoxTextured", "NormalTangentMirrorTest", "DamagedHelmet"] {
        let original = common::copy_sample(name, &dir);
        let a = dir.join(format!("{name}.png"));
        let run = render(&original, &a);
        assert!(run.status.success(), "{name}: {}", String::from_utf8_lossy(&run.stderr));
        for (flags, suffix, extension) in [
            (&[][..], "quantized.gltf", "KHR_mesh_quantization"),
            (&["-c"][..], "compressed.glb", "EXT_meshopt_compression"),
            (&["-cc"][..], "filtered.glb", "EXT_meshopt_compression"),
        ] {
            let packed = original.with_file_name(format!("{name}-{suffix}"));
            pack(&original, &packed, flags);
            let bytes = std::fs::read(&packed).unwrap();
            let needle = extension.as_bytes();
            assert!(
                bytes.windows(needle.len()).any(|w| w == needle),
                "{name} {flags:?}: gltfpack wrote no {extension}"
            );
            let b = dir.join(format!("{name}-{suffix}.png"));
            let run = render(&packed, &b);
            assert!(run.status.success(), "{}: {}", packed.display(), String::from_utf8_lossy(&run.stderr));
            let error = common::png_flip(&a, &b);
            println!("{name} {flags:?}: FLIP {error:.5}");
            assert!(error < 0.005, "{name} {flags:?}: FLIP {error} between the original and the packed file");
        }
    }
}
