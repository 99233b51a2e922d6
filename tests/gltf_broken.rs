//! Broken glTF files are refused with exit code 2 and a message that names the file, the
//! element and what is wrong; none of them panics, writes an image or reaches Vulkan. Each
//! broken file is made at run time from one small valid scene (a textured quad: a .gltf with
//! a .bin and a .png next to it, or the same as a .glb), which is rendered first as the
//! positive control, so the table shows that the breakage, not the base file, is what fails.
//! NaN and Inf positions are not an error: their triangles are dropped with one warning.
//! Inputs the fuzzer (fuzz/) found are kept at the end as loader-level regression cases.

mod common;

use blinn::scene::gltf::{load, LoadOptions};
use common::{blinn, scratch_dir};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::Output;

// ---------------------------------------------------------------------------------------
// The valid base scene.

/// A quad of two triangles (0,1,2) and (0,2,3) with UVs and a 2x2 PNG texture.
#[derive(Clone)]
struct Base {
    json: Value,
    /// quad.bin: positions (48 bytes), UVs (32), u16 indices (12).
    bin: Vec<u8>,
    png: Vec<u8>,
}

const POSITIONS: [[f32; 3]; 4] = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]];
const UVS: [[f32; 2]; 4] = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
const INDICES: [u16; 6] = [0, 1, 2, 0, 2, 3];
/// Where each array starts in quad.bin.
const POSITIONS_AT: usize = 0;
const INDICES_AT: usize = 80;

impl Base {
    fn new() -> Base {
        let mut bin = Vec::new();
        bin.extend(POSITIONS.iter().flatten().flat_map(|v| v.to_le_bytes()));
        bin.extend(UVS.iter().flatten().flat_map(|v| v.to_le_bytes()));
        bin.extend(INDICES.iter().flat_map(|v| v.to_le_bytes()));
        assert_eq!(bin.len(), 92);
        let json = json!({
            "asset": {"version": "2.0"},
            "scene": 0,
            "scenes": [{"nodes": [0]}],
            "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
            "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0.0}}],
            "textures": [{"source": 0}],
            "images": [{"uri": "tex.png"}],
            "accessors": [
                {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                 "min": [-1.0, -1.0, 0.0], "max": [1.0, 1.0, 0.0]},
                {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}
            ],
            "bufferViews": [
                {"buffer": 0, "byteOffset": 0, "byteLength": 48},
                {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                {"buffer": 0, "byteOffset": INDICES_AT, "byteLength": 12}
            ],
            "buffers": [{"byteLength": 92, "uri": "quad.bin"}]
        });
        let mut png = Vec::new();
        let pixels = [[255, 0, 0, 255], [0, 255, 0, 255], [0, 0, 255, 255], [255, 255, 255, 255]];
        image::RgbaImage::from_fn(2, 2, |x, y| image::Rgba(pixels[(y * 2 + x) as usize]))
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .expect("encoding the base texture");
        Base { json, bin, png }
    }

    /// Writes quad.gltf, quad.bin and tex.png into `dir`.
    fn write_gltf(&self, dir: &Path) -> PathBuf {
        let path = dir.join("quad.gltf");
        std::fs::write(&path, serde_json::to_vec_pretty(&self.json).unwrap()).unwrap();
        std::fs::write(dir.join("quad.bin"), &self.bin).unwrap();
        std::fs::write(dir.join("tex.png"), &self.png).unwrap();
        path
    }

    /// The scene as a GLB: the buffer in the BIN chunk (the texture stays a file next to it).
    fn glb(&self) -> Glb {
        let mut json = self.json.clone();
        json["buffers"][0].as_object_mut().unwrap().remove("uri");
        glb_bytes(&json, &self.bin)
    }

    /// Writes quad.glb and tex.png into `dir`.
    fn write_glb(&self, dir: &Path, bytes: &[u8]) -> PathBuf {
        let path = dir.join("quad.glb");
        std::fs::write(&path, bytes).unwrap();
        std::fs::write(dir.join("tex.png"), &self.png).unwrap();
        path
    }

    /// Replaces the bytes of quad.bin at `at`.
    fn patch_bin(&mut self, at: usize, bytes: &[u8]) {
        self.bin[at..at + bytes.len()].copy_from_slice(bytes);
    }

    /// Appends `bytes` (4-aligned) to quad.bin as a new buffer view; returns its index.
    fn add_view(&mut self, bytes: &[u8]) -> usize {
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        self.json["buffers"][0]["byteLength"] = json!(self.bin.len());
        let views = self.json["bufferViews"].as_array_mut().unwrap();
        views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len()}));
        views.len() - 1
    }
}

/// A GLB and where its chunks' data start and end.
struct Glb {
    bytes: Vec<u8>,
    json_chunk: std::ops::Range<usize>,
    bin_chunk: std::ops::Range<usize>,
}

fn glb_bytes(json: &Value, bin: &[u8]) -> Glb {
    let mut js = serde_json::to_vec(json).unwrap();
    js.resize(js.len().next_multiple_of(4), b' ');
    let mut bin = bin.to_vec();
    bin.resize(bin.len().next_multiple_of(4), 0);
    let total = 12 + 8 + js.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((js.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    let json_chunk = out.len()..out.len() + js.len();
    out.extend(&js);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    let bin_chunk = out.len()..out.len() + bin.len();
    out.extend(&bin);
    Glb { bytes: out, json_chunk, bin_chunk }
}

// ---------------------------------------------------------------------------------------
// PNG pieces for the image cases.

/// CRC-32 (ISO 3309, the one PNG uses), bit by bit: small and plainly right.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

fn png_chunk(kind: &[u8; 4], data: &[u8]) -> Vec<u8> {
    let mut out = (data.len() as u32).to_be_bytes().to_vec();
    let mut body = kind.to_vec();
    body.extend_from_slice(data);
    out.extend(&body);
    out.extend(crc32(&body).to_be_bytes());
    out
}

const PNG_SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

/// A PNG signature and a valid IHDR (8-bit RGBA) claiming `width` x `height`, then an empty
/// IDAT and IEND: the header is all a decoder reads before it has to allocate.
fn png_claiming(width: u32, height: u32) -> Vec<u8> {
    let mut ihdr = Vec::new();
    ihdr.extend(width.to_be_bytes());
    ihdr.extend(height.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    let mut out = PNG_SIGNATURE.to_vec();
    out.extend(png_chunk(b"IHDR", &ihdr));
    out.extend(png_chunk(b"IDAT", &[]));
    out.extend(png_chunk(b"IEND", &[]));
    out
}

/// Deterministic pseudo-random bytes (64-bit LCG, high bytes).
fn noise(len: usize, seed: u64) -> Vec<u8> {
    let mut state = seed;
    (0..len)
        .map(|_| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 56) as u8
        })
        .collect()
}

#[test]
fn crc32_matches_the_known_value() {
    // The standard check value of CRC-32, and the CRC of the IEND chunk every PNG ends with.
    assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    assert_eq!(png_chunk(b"IEND", &[])[8..], [0xAE, 0x42, 0x60, 0x82]);
}

// ---------------------------------------------------------------------------------------
// Running blinn on a file.

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn render(file: &Path, out_png: &Path) -> Output {
    blinn(&["render", file.to_str().unwrap(), "-o", out_png.to_str().unwrap(), "--width", "32", "--height", "32"])
}

/// What a failed run must not leave behind: the image, or the temporary file it is written
/// through (output::write_atomically writes next to it, then renames).
fn leftover_images(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|name| name.starts_with("out") || name.contains(".tmp"))
        .collect()
}

// ---------------------------------------------------------------------------------------
// The positive controls.

#[test]
fn the_base_scene_renders_as_gltf_and_as_glb() {
    let base = Base::new();
    for as_glb in [false, true] {
        let dir = scratch_dir(if as_glb { "gltf-broken-base-glb" } else { "gltf-broken-base-gltf" });
        let file = if as_glb { base.write_glb(&dir, &base.glb().bytes) } else { base.write_gltf(&dir) };
        let out_png = dir.join("out.png");
        let out = render(&file, &out_png);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(0), "the valid base file {} must render; stderr:\n{err}", file.display());
        assert!(!err.contains("[vulkan"), "validation spoke while rendering the base file:\n{err}");
        let img = image::open(&out_png).expect("the base render wrote a readable PNG").to_rgba8();
        assert_eq!(img.dimensions(), (32, 32));
        // The textured quad covers the middle of the image with the texture's colours.
        let centre = img.get_pixel(16, 16).0;
        assert!(centre[..3].iter().any(|&c| c > 40), "the quad is not visible at the centre: {centre:?}");
    }
}

// ---------------------------------------------------------------------------------------
// The table of broken files.

struct Case {
    name: &'static str,
    /// Writes the broken file and what it refers to into the folder; returns the file.
    build: fn(&Path) -> PathBuf,
    /// stderr must contain each of these: the element, then the reason.
    element: &'static str,
    reason: &'static str,
}

fn with_json(dir: &Path, edit: impl FnOnce(&mut Value)) -> PathBuf {
    let mut base = Base::new();
    edit(&mut base.json);
    base.write_gltf(dir)
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "an EXT_meshopt_compression view reading past its buffer",
            build: |dir| {
                with_json(dir, |j| {
                    j["extensionsUsed"] = json!(["EXT_meshopt_compression"]);
                    j["extensionsRequired"] = json!(["EXT_meshopt_compression"]);
                    j["bufferViews"][0]["extensions"] = json!({"EXT_meshopt_compression": {
                        "buffer": 0, "byteOffset": 40, "byteLength": 1000, "byteStride": 12,
                        "count": 4, "mode": "ATTRIBUTES"}});
                })
            },
            element: "bufferViews[0].extensions.EXT_meshopt_compression",
            reason: "lie outside buffer 0",
        },
        Case {
            name: "POSITION as UNSIGNED_BYTE without KHR_mesh_quantization",
            build: |dir| {
                with_json(dir, |j| {
                    j["accessors"][0]["componentType"] = json!(5121);
                    j["accessors"][0]["min"] = json!([0, 0, 0]);
                    j["accessors"][0]["max"] = json!([255, 255, 255]);
                })
            },
            element: "meshes[0].primitives[0].attributes.POSITION",
            reason: "accessors[0] is UNSIGNED_BYTE, which glTF allows only with KHR_mesh_quantization",
        },
        Case {
            name: "NORMAL as UNSIGNED_INT even with KHR_mesh_quantization",
            build: |dir| {
                with_json(dir, |j| {
                    j["extensionsUsed"] = json!(["KHR_mesh_quantization"]);
                    j["extensionsRequired"] = json!(["KHR_mesh_quantization"]);
                    j["accessors"].as_array_mut().unwrap().push(json!(
                        {"bufferView": 0, "componentType": 5125, "count": 4, "type": "VEC3"}));
                    j["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = json!(3);
                })
            },
            element: "meshes[0].primitives[0].attributes.NORMAL",
            reason: "accessors[3] is UNSIGNED_INT, which glTF does not allow here",
        },
        Case {
            name: "glb cut in the middle of the JSON chunk",
            build: |dir| {
                let base = Base::new();
                let glb = base.glb();
                let cut = glb.json_chunk.start + glb.json_chunk.len() / 2;
                base.write_glb(dir, &glb.bytes[..cut])
            },
            element: "GLB JSON chunk",
            reason: "truncated",
        },
        Case {
            name: "glb cut in the middle of the BIN chunk",
            build: |dir| {
                let base = Base::new();
                let glb = base.glb();
                let cut = glb.bin_chunk.start + glb.bin_chunk.len() / 2;
                base.write_glb(dir, &glb.bytes[..cut])
            },
            element: "GLB BIN chunk",
            reason: "truncated",
        },
        Case {
            name: "glb whose header length is smaller than the header",
            build: |dir| {
                let base = Base::new();
                let mut bytes = base.glb().bytes;
                bytes[8..12].copy_from_slice(&4u32.to_le_bytes());
                base.write_glb(dir, &bytes)
            },
            element: "GLB header",
            reason: "length 4",
        },
        Case {
            name: "bad JSON",
            build: |dir| {
                let path = Base::new().write_gltf(dir);
                let text = std::fs::read_to_string(&path).unwrap();
                std::fs::write(&path, text.replacen("\"meshes\":", "\"meshes\" oops", 1)).unwrap();
                path
            },
            element: "line ",
            reason: "not valid glTF JSON",
        },
        Case {
            name: "accessor out of bounds of its buffer view",
            build: |dir| with_json(dir, |j| j["accessors"][1]["count"] = json!(40)),
            element: "accessors[1]",
            reason: "needs 320 bytes but bufferViews[1] has 32",
        },
        Case {
            name: "accessor offset out of bounds of its buffer view",
            build: |dir| with_json(dir, |j| j["accessors"][0]["byteOffset"] = json!(8)),
            element: "accessors[0]",
            reason: "needs 56 bytes but bufferViews[0] has 48",
        },
        Case {
            name: "buffer view out of bounds of its buffer",
            build: |dir| with_json(dir, |j| j["bufferViews"][2]["byteOffset"] = json!(88)),
            element: "bufferViews[2]",
            reason: "lies outside buffers[0], which has 92 bytes",
        },
        Case {
            name: "buffer view inside the .bin file but beyond the buffer's byteLength",
            build: |dir| {
                let mut base = Base::new();
                base.bin.extend([0u8; 8]); // the file is longer than byteLength (92) says
                base.json["bufferViews"][2]["byteOffset"] = json!(88);
                base.write_gltf(dir)
            },
            element: "bufferViews[2]",
            reason: "lies outside buffers[0], which has 92 bytes",
        },
        Case {
            name: "index >= vertex count",
            build: |dir| {
                let mut base = Base::new();
                base.patch_bin(INDICES_AT + 5 * 2, &7u16.to_le_bytes());
                base.write_gltf(dir)
            },
            element: "meshes[0].primitives[0].indices",
            reason: "index 7 (at 5) is not below the vertex count 4",
        },
        Case {
            name: "missing .bin file",
            build: |dir| {
                let path = Base::new().write_gltf(dir);
                std::fs::remove_file(dir.join("quad.bin")).unwrap();
                path
            },
            element: "buffers[0]",
            reason: "quad.bin': No such file",
        },
        Case {
            name: "missing image file",
            build: |dir| {
                let path = Base::new().write_gltf(dir);
                std::fs::remove_file(dir.join("tex.png")).unwrap();
                path
            },
            element: "images[0]",
            reason: "tex.png': No such file",
        },
        Case {
            name: "undecodable image: random bytes in a .png",
            build: |dir| {
                let mut base = Base::new();
                base.png = noise(256, 1);
                base.write_gltf(dir)
            },
            element: "images[0]",
            reason: "not a PNG, JPEG, WebP or KTX2 image",
        },
        Case {
            name: "undecodable image: a PNG signature, then random bytes",
            build: |dir| {
                let mut base = Base::new();
                base.png = [PNG_SIGNATURE, &noise(256, 2)].concat();
                base.write_gltf(dir)
            },
            element: "images[0]",
            reason: "cannot decode the image",
        },
        Case {
            name: "image whose PNG header claims 100000x100000",
            build: |dir| {
                let mut base = Base::new();
                base.png = png_claiming(100_000, 100_000);
                base.write_gltf(dir)
            },
            element: "images[0]",
            reason: "its header claims 100000x100000 pixels",
        },
        Case {
            name: "unsupported entry in extensionsRequired",
            build: |dir| {
                with_json(dir, |j| {
                    j["extensionsUsed"] = json!(["MSFT_texture_dds"]);
                    j["extensionsRequired"] = json!(["MSFT_texture_dds"]);
                })
            },
            element: "extensionsRequired",
            reason: "the file requires this extension, and blinn does not read it: MSFT_texture_dds",
        },
        Case {
            // As a compression extension blinn does not read would write it: the accessors
            // have no bufferView, the extension holds the data. The extension is the
            // problem, and is said first.
            name: "required extension whose accessors have no data without it",
            build: |dir| {
                with_json(dir, |j| {
                    j["extensionsUsed"] = json!(["EXT_texture_avif", "MSFT_texture_dds"]);
                    j["extensionsRequired"] = json!(["EXT_texture_avif", "MSFT_texture_dds"]);
                    for accessor in j["accessors"].as_array_mut().unwrap() {
                        accessor.as_object_mut().unwrap().remove("bufferView");
                    }
                })
            },
            element: "extensionsRequired",
            reason:
                "the file requires these extensions, and blinn does not read them: EXT_texture_avif, MSFT_texture_dds",
        },
        Case {
            name: "node hierarchy with a cycle below the scene's root",
            build: |dir| {
                with_json(dir, |j| {
                    j["nodes"] = json!([{"mesh": 0, "children": [1]}, {"children": [2]}, {"children": [1]}])
                })
            },
            element: "nodes[1]",
            reason: "cycle: nodes[1] -> nodes[2] -> nodes[1]",
        },
        Case {
            name: "node hierarchy with a cycle that no scene reaches",
            build: |dir| {
                with_json(dir, |j| {
                    let root = j.as_object_mut().unwrap();
                    root.remove("scene");
                    root.remove("scenes");
                    j["nodes"] = json!([{"mesh": 0}, {"children": [2]}, {"children": [1]}]);
                })
            },
            element: "nodes[1]",
            reason: "cycle: nodes[1] -> nodes[2] -> nodes[1]",
        },
        Case {
            name: "mesh with zero primitives",
            build: |dir| with_json(dir, |j| j["meshes"][0]["primitives"] = json!([])),
            element: "meshes[0]",
            reason: "has no primitives",
        },
        Case {
            name: "sparse accessor whose indices are out of range",
            build: |dir| {
                let mut base = Base::new();
                let indices = base.add_view(&[9, 0, 0, 0]);
                let values = base.add_view(&[0u8; 12]);
                base.json["accessors"][0]["sparse"] = json!({
                    "count": 1,
                    "indices": {"bufferView": indices, "componentType": 5121},
                    "values": {"bufferView": values}
                });
                base.write_gltf(dir)
            },
            element: "accessors[0].sparse.indices[0]",
            reason: "9 is not below the count 4",
        },
        // A valid file that would allocate gigabytes: positions from nothing but zeros.
        Case {
            name: "sparse accessor without a buffer view declaring 2^26 elements",
            build: |dir| {
                let mut base = Base::new();
                let indices = base.add_view(&[0, 0, 0, 0]);
                let values = base.add_view(&[0u8; 12]);
                base.json["accessors"][0] = json!({
                    "componentType": 5126, "count": 1 << 26, "type": "VEC3",
                    "min": [0, 0, 0], "max": [1, 1, 1],
                    "sparse": {
                        "count": 1,
                        "indices": {"bufferView": indices, "componentType": 5121},
                        "values": {"bufferView": values}
                    }
                });
                base.write_gltf(dir)
            },
            element: "accessors[0]",
            reason: "no bufferView and 67108864 elements",
        },
        // Found by fuzz/: gltf-json's own validation indexed the accessors with this unchecked.
        Case {
            name: "POSITION naming an accessor the file does not have",
            build: |dir| with_json(dir, |j| j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(9)),
            element: "meshes[0].primitives[0].attributes.POSITION",
            reason: "accessor 9 does not exist (the file has 3)",
        },
        // gltf's Image::source unwraps these (the second was found by fuzz/, the first by
        // reading the unwrap next to it).
        Case {
            name: "image in a buffer view without a mimeType",
            build: |dir| with_json(dir, |j| j["images"][0] = json!({"bufferView": 0})),
            element: "images[0]",
            reason: "has a bufferView but no mimeType",
        },
        Case {
            name: "image with neither uri nor bufferView",
            build: |dir| with_json(dir, |j| j["images"][0] = json!({"name": "nothing"})),
            element: "images[0]",
            reason: "has neither a uri nor a bufferView",
        },
        // gltf's Camera::projection unwraps the object the type names.
        Case {
            name: "orthographic camera with only a perspective object",
            build: |dir| {
                with_json(dir, |j| {
                    j["cameras"] = json!([{"type": "orthographic", "perspective": {"yfov": 0.8, "znear": 0.1}}]);
                    j["nodes"] = json!([{"mesh": 0}, {"camera": 0, "translation": [0.0, 0.0, 3.0]}]);
                    j["scenes"][0]["nodes"] = json!([0, 1]);
                })
            },
            element: "cameras[0]",
            reason: "its type is \"orthographic\" but it has no \"orthographic\" object",
        },
        #[cfg(unix)]
        Case {
            name: "buffer URI naming a device that never ends",
            build: |dir| with_json(dir, |j| j["buffers"][0]["uri"] = json!("/dev/zero")),
            element: "buffers[0]",
            reason: "is not a regular file",
        },
    ]
}

#[test]
fn broken_files_exit_2_and_name_the_file_the_element_and_the_reason() {
    let mut failures = Vec::new();
    for (k, case) in cases().iter().enumerate() {
        let dir = scratch_dir(&format!("gltf-broken-{k}"));
        let file = (case.build)(&dir);
        let out = render(&file, &dir.join("out.png"));
        let err = stderr(&out);
        println!("{}:\n  {}", case.name, err.trim()); // the messages, for `--nocapture`
        let mut wrong = Vec::new();
        if out.status.code() != Some(2) {
            wrong.push(format!("exit code {:?}, expected 2", out.status.code()));
        }
        for (what, needle) in
            [("the file", file.to_str().unwrap()), ("the element", case.element), ("the reason", case.reason)]
        {
            if !err.contains(needle) {
                wrong.push(format!("stderr does not name {what} ('{needle}')"));
            }
        }
        if case.element == "extensionsRequired" && err.contains("accessors") {
            wrong.push("the missing extension must be the whole message, before any accessor's".into());
        }
        if err.contains("panicked") {
            wrong.push("it panicked".into());
        }
        if err.contains("[vulkan") {
            wrong.push("a validation message was printed".into());
        }
        let left = leftover_images(&dir);
        if !left.is_empty() {
            wrong.push(format!("it left {left:?} behind"));
        }
        if !wrong.is_empty() {
            failures.push(format!("{}: {}\n  stderr: {}", case.name, wrong.join("; "), err.trim()));
        }
    }
    assert!(failures.is_empty(), "{} case(s) failed:\n{}", failures.len(), failures.join("\n"));
}

// ---------------------------------------------------------------------------------------
// NaN and Inf positions: dropped, not refused.

#[test]
fn nan_and_inf_positions_drop_their_triangles_with_one_warning() {
    for (name, bad) in [("nan", f32::NAN), ("inf", f32::INFINITY)] {
        let dir = scratch_dir(&format!("gltf-broken-nonfinite-{name}"));
        let mut base = Base::new();
        // Vertex 3 belongs only to the second triangle (0, 2, 3).
        base.patch_bin(POSITIONS_AT + 3 * 12 + 4, &bad.to_le_bytes());
        let file = base.write_gltf(&dir);
        let out_png = dir.join("out.png");
        let out = render(&file, &out_png);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(0), "{name}: a NaN/Inf position must not fail the render:\n{err}");
        let warning = "dropped 1 triangle(s) with NaN or Inf positions";
        assert_eq!(err.matches(warning).count(), 1, "{name}: expected the warning '{warning}' once:\n{err}");
        assert!(err.contains(file.to_str().unwrap()), "{name}: the warning should name the file:\n{err}");
        assert!(!err.contains("panicked") && !err.contains("[vulkan"), "{name}:\n{err}");
        let img = image::open(&out_png).expect("the render wrote a readable PNG").to_rgba8();
        assert_eq!(img.dimensions(), (32, 32));
    }
}

// ---------------------------------------------------------------------------------------
// Loader-level regression cases: inputs that once panicked or hung the loader (some found by
// the fuzz target fuzz/fuzz_targets/gltf_load.rs). Each must be an error, not a panic.

fn load_bytes(test: &str, name: &str, bytes: &[u8]) -> blinn::Result<blinn::scene::gltf::Loaded> {
    let dir = scratch_dir(test);
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    load(&path, &LoadOptions::default())
}

fn expect_bad_input(result: blinn::Result<blinn::scene::gltf::Loaded>, needle: &str) {
    match result {
        Err(blinn::Error::BadInput { reason, .. }) => {
            assert!(reason.contains(needle), "the reason should mention '{needle}': {reason}")
        }
        Err(e) => panic!("expected BadInput mentioning '{needle}', got {e}"),
        Ok(_) => panic!("expected BadInput mentioning '{needle}', the file loaded"),
    }
}

#[test]
fn glb_headers_shorter_than_twelve_bytes_are_errors() {
    // `gltf` subtracts the 12-byte header size from the declared length without a check.
    for declared in [0u32, 4, 11] {
        let mut bytes = b"glTF".to_vec();
        bytes.extend(2u32.to_le_bytes());
        bytes.extend(declared.to_le_bytes());
        expect_bad_input(load_bytes("gltf-broken-short-glb", "short.glb", &bytes), "GLB header");
    }
    expect_bad_input(load_bytes("gltf-broken-tiny-glb", "tiny.glb", b"glTF\x02\0"), "GLB header");
}

#[test]
fn the_fuzz_seeds_load() {
    // fuzz/corpus/gltf_load/seed-* (written by fuzz/make_seeds.py) must stay valid scenes, or
    // the fuzzer would start from nothing but errors.
    let seeds = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/gltf_load");
    let mut loaded = 0;
    for entry in std::fs::read_dir(&seeds).expect("reading the fuzz seeds") {
        let path = entry.unwrap().path();
        if !path.file_name().unwrap().to_string_lossy().starts_with("seed-") {
            continue;
        }
        let scene = load(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{}: {e}", path.display())).scene;
        assert!(!scene.meshes.is_empty(), "{}: no meshes", path.display());
        loaded += 1;
    }
    assert!(loaded >= 4, "expected the 4 seeds of fuzz/make_seeds.py, found {loaded}");
}

/// The same quad with KHR_mesh_quantization declared and its positions as normalized
/// UNSIGNED_BYTE (0 and 255 for -1 and 1, undone by the node's scale and translation)
/// renders, and like the float quad.
#[test]
fn quantized_positions_render_with_the_extension_declared() {
    let dir = common::scratch_dir("gltf-quantized-quad");
    let float = Base::new().write_gltf(&dir);
    let float_png = dir.join("float.png");
    let out = render(&float, &float_png);
    assert!(out.status.success(), "{}", stderr(&out));
    let quantized_dir = dir.join("q");
    std::fs::create_dir_all(&quantized_dir).unwrap();
    let mut base = Base::new();
    let bytes: Vec<u8> = POSITIONS.iter().flat_map(|p| p.map(|v| if v > 0.0 { 255u8 } else { 0 })).collect();
    base.patch_bin(POSITIONS_AT, &bytes);
    base.json["extensionsUsed"] = json!(["KHR_mesh_quantization"]);
    base.json["extensionsRequired"] = json!(["KHR_mesh_quantization"]);
    base.json["accessors"][0]["componentType"] = json!(5121);
    base.json["accessors"][0]["normalized"] = json!(true);
    base.json["accessors"][0]["min"] = json!([0, 0, 0]);
    base.json["accessors"][0]["max"] = json!([255, 255, 0]);
    // Normalized 0..1 to -1..1: x * 2 - 1.
    base.json["nodes"][0]["scale"] = json!([2.0, 2.0, 1.0]);
    base.json["nodes"][0]["translation"] = json!([-1.0, -1.0, 0.0]);
    let quantized = base.write_gltf(&quantized_dir);
    let quantized_png = dir.join("quantized.png");
    let out = render(&quantized, &quantized_png);
    assert!(out.status.success(), "{}", stderr(&out));
    let a = image::open(&float_png).unwrap().into_rgba8();
    let b = image::open(&quantized_png).unwrap().into_rgba8();
    assert_eq!(a.dimensions(), b.dimensions());
    let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    assert!(differing * 100 < (a.width() * a.height()) as usize, "{differing} pixels differ");
}
