//! Real files as glTF-Transform (`@gltf-transform/cli` 4.5.1, the optimiser most glTF
//! pipelines use; `scripts/install-deps test` installs it) writes them: every command that
//! rewrites geometry or textures, on the vendored samples, renders like the original; its
//! GPU instancing is drawn as instanced draws; Draco keeps two UV sets and vertex colours;
//! and damaged Draco streams and instance accessors are refused, never a panic.

mod common;

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn gltf_transform() -> PathBuf {
    // install-deps's launcher: the CLI with a Node.js new enough for it.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(".cache/npm-gltf-transform/gltf-transform");
    assert!(path.is_file(), "this test needs glTF-Transform's CLI: install it with `scripts/install-deps test`");
    path
}

/// Runs `gltf-transform COMMAND input output ARGS...`.
fn transform(command: &str, input: &Path, output: &Path, args: &[&str]) {
    let run = Command::new(gltf_transform()).arg(command).arg(input).arg(output).args(args).output().unwrap();
    assert!(
        run.status.success(),
        "gltf-transform {command} {args:?} {}: {}{}",
        input.display(),
        String::from_utf8_lossy(&run.stdout),
        String::from_utf8_lossy(&run.stderr)
    );
}

/// The file is valid glTF by the Khronos validator (warnings allowed: the tools' outputs
/// carry some, such as unused objects).
fn assert_valid(file: &Path) {
    let (errors, _, report) = common::gltf_validate(file);
    assert_eq!(errors, 0, "{} is not valid glTF: {report}", file.display());
}

fn render(file: &Path, png: &Path) {
    let run = common::blinn(&[
        "render",
        file.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--width",
        "240",
        "--height",
        "180",
    ]);
    assert!(run.status.success(), "{}: {}", file.display(), String::from_utf8_lossy(&run.stderr));
}

/// `file`'s stem with `suffix` (say `-draco`), as a .gltf in a folder of that name beside
/// `file`: gltf-transform writes a .gltf's buffers under their old names next to it, which
/// would overwrite the input's, or another output's.
fn output_beside(file: &Path, suffix: &str) -> PathBuf {
    let stem = format!("{}{suffix}", file.file_stem().unwrap().to_str().unwrap());
    let dir = file.parent().unwrap().join(&stem);
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(format!("{stem}.gltf"))
}

fn names_extension(file: &Path, extension: &str) -> bool {
    let bytes = std::fs::read(file).unwrap();
    bytes.windows(extension.len()).any(|w| w == extension.as_bytes())
}

/// Each command's output against the original, by mean FLIP at 240x180
/// (`cargo test --test gltf_transform -- --nocapture` prints them). Lossless rewrites (weld,
/// unweld, flatten, dedup) measured 0 to 0.0001; the quantizing ones (draco, meshopt,
/// quantize: positions to 14 bits, normals to 10, texture coordinates to 12) up to 0.0033
/// (Avocado meshopt, BoxTextured draco); lossy WebP textures up to 0.0108 (BoxTextured);
/// optimize with Draco and WebP, which also welds and simplifies to 1/10000 of the extent,
/// up to 0.0121 (BoxTextured). The bound is about three times the largest; a mesh read
/// wrongly (a lost attribute, a wrong index) measures 0.1 and more.
const FLIP_BOUND: f64 = 0.035;

#[test]
fn every_gltf_transform_command_renders_like_the_original() {
    let dir = common::scratch_dir("gltf-transform");
    let commands: &[(&str, &[&str], Option<&str>)] = &[
        ("draco", &[], Some("KHR_draco_mesh_compression")),
        ("meshopt", &[], Some("EXT_meshopt_compression")),
        ("quantize", &[], Some("KHR_mesh_quantization")),
        ("webp", &[], Some("EXT_texture_webp")),
        ("weld", &[], None),
        ("unweld", &[], None),
        ("flatten", &[], None),
        ("dedup", &[], None),
        ("optimize", &["--compress", "draco", "--texture-compress", "webp"], Some("KHR_draco_mesh_compression")),
        ("optimize", &[], Some("EXT_meshopt_compression")),
    ];
    let mut worst = (0.0f64, String::new());
    for sample in ["Duck", "BoxTextured", "DamagedHelmet", "WaterBottle", "Avocado"] {
        let original = common::copy_sample(sample, &dir);
        let reference = dir.join(format!("{sample}.png"));
        render(&original, &reference);
        for (k, (command, args, extension)) in commands.iter().enumerate() {
            let output = original.with_file_name(format!("{sample}-{command}-{k}.glb"));
            transform(command, &original, &output, args);
            assert_valid(&output);
            if let Some(extension) = extension {
                assert!(names_extension(&output, extension), "{sample}: gltf-transform {command} wrote no {extension}");
            }
            let png = output.with_extension("png");
            render(&output, &png);
            let error = common::png_flip(&reference, &png);
            println!("{sample} {command} {args:?}: FLIP {error:.5}");
            if error > worst.0 {
                worst = (error, format!("{sample} {command} {args:?}"));
            }
            assert!(error < FLIP_BOUND, "{sample} {command} {args:?}: FLIP {error} against the original");
        }
    }
    // Draco with TANGENT among its attributes (the samples above have none).
    let original = common::copy_sample("NormalTangentMirrorTest", &dir);
    let (reference, png) = (dir.join("NormalTangentMirrorTest.png"), dir.join("NormalTangentMirrorTest-draco.png"));
    let output = original.with_file_name("NormalTangentMirrorTest-draco.glb");
    transform("draco", &original, &output, &[]);
    assert_valid(&output);
    render(&original, &reference);
    render(&output, &png);
    let error = common::png_flip(&reference, &png);
    println!("NormalTangentMirrorTest draco (tangents): FLIP {error:.5}");
    assert!(error < FLIP_BOUND, "NormalTangentMirrorTest draco: FLIP {error} against the original");
    println!("worst: {} FLIP {:.5}", worst.1, worst.0);
}

/// How the 25 ducks of duck_grid are written.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Grid {
    /// One mesh drawn by 25 nodes.
    Shared,
    /// The same, duck 12 mirrored (a negative x scale).
    Mirrored,
    /// 25 meshes, each with its own copy of the material: nothing to draw instanced.
    Separate,
}

/// A copy of the Duck drawn by 25 nodes on a 5x5 grid, each rotated about a tilted axis and
/// scaled unevenly, and no camera (blinn frames the grid).
fn duck_grid(dir: &Path, grid: Grid) -> PathBuf {
    let mirror = (grid == Grid::Mirrored).then_some(12);
    let duck = common::copy_sample("Duck", dir);
    let mut json: Value = serde_json::from_slice(&std::fs::read(&duck).unwrap()).unwrap();
    let root = json!({"matrix": json["nodes"][0]["matrix"].clone(), "children": (1..=25).collect::<Vec<_>>()});
    let mut nodes = vec![root];
    let axis = glam::Vec3::new(0.3, 1.0, 0.2).normalize();
    for k in 0..25 {
        let (x, z) = ((k % 5) as f32 - 2.0, (k / 5) as f32 - 2.0);
        let rotation = glam::Quat::from_axis_angle(axis, 0.4 * k as f32);
        let kf = k as f32;
        let mut scale = [1.0 + 0.02 * kf, 1.0 - 0.01 * kf, 1.0 + 0.015 * kf];
        if mirror == Some(k) {
            scale[0] = -scale[0];
        }
        nodes.push(json!({
            "mesh": if grid == Grid::Separate { k } else { 0 },
            "translation": [x * 260.0, 0.0, z * 260.0],
            "rotation": rotation.to_array(),
            "scale": scale,
        }));
    }
    json["nodes"] = Value::Array(nodes);
    json.as_object_mut().unwrap().remove("cameras");
    if grid == Grid::Separate {
        let (mesh, material) = (json["meshes"][0].clone(), json["materials"][0].clone());
        json["meshes"] = (0..25)
            .map(|k| {
                let mut m = mesh.clone();
                m["primitives"][0]["material"] = json!(k);
                m
            })
            .collect();
        json["materials"] = vec![material; 25].into();
    }
    let name = format!("DuckGrid{grid:?}.gltf");
    let out = duck.with_file_name(name);
    std::fs::write(&out, serde_json::to_vec(&json).unwrap()).unwrap();
    assert_valid(&out);
    out
}

fn plan_json(file: &Path) -> Value {
    let run = common::blinn(&["plan", file.to_str().unwrap(), "--json"]);
    assert!(run.status.success(), "{}: {}", file.display(), String::from_utf8_lossy(&run.stderr));
    serde_json::from_slice(&run.stdout).unwrap()
}

/// gltf-transform instance turns the 25 nodes into one node with EXT_mesh_gpu_instancing:
/// it renders as 25 separate meshes do, drawn one by one, in one instanced draw (the plan
/// counts it, the capture records it), its shadow included. One mirrored copy is a draw of
/// its own: its front faces wind the other way.
#[test]
fn instanced_ducks_render_as_their_nodes_in_one_instanced_draw() {
    let dir = common::scratch_dir("gltf-transform-instances");
    let separate = duck_grid(&dir, Grid::Separate);
    assert_eq!(plan_json(&separate)["draws"], json!({"instances": 25, "draws": 25, "instanced": 0}));
    let one_by_one = separate.with_extension("png");
    render(&separate, &one_by_one);
    for (grid, draws) in [
        (Grid::Shared, json!({"instances": 25, "draws": 1, "instanced": 1})),
        (Grid::Mirrored, json!({"instances": 25, "draws": 3, "instanced": 2})),
    ] {
        let nodes = duck_grid(&dir, grid);
        let instanced = output_beside(&nodes, "-instanced");
        transform("instance", &nodes, &instanced, &[]);
        assert_valid(&instanced);
        let json: Value = serde_json::from_slice(&std::fs::read(&instanced).unwrap()).unwrap();
        let with_extension: Vec<&Value> = json["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|n| n["extensions"]["EXT_mesh_gpu_instancing"].is_object())
            .collect();
        assert_eq!(with_extension.len(), 1, "gltf-transform instance made one instancing node: {}", json["nodes"]);

        let png = instanced.with_extension("png");
        render(&instanced, &png);
        // Against the separate meshes drawn one by one, or the mirrored nodes so drawn.
        let reference = match grid {
            Grid::Mirrored => {
                // Duck 12 is node 13, after the root.
                let mut json: Value = serde_json::from_slice(&std::fs::read(&separate).unwrap()).unwrap();
                json["nodes"][13]["scale"][0] = json!(-json["nodes"][13]["scale"][0].as_f64().unwrap());
                let file = separate.with_file_name("DuckGridSeparateMirrored.gltf");
                std::fs::write(&file, serde_json::to_vec(&json).unwrap()).unwrap();
                let png = file.with_extension("png");
                render(&file, &png);
                png
            }
            _ => one_by_one.clone(),
        };
        let error = common::png_flip(&reference, &png);
        println!("{grid:?}: FLIP {error:.5} between 25 instances and 25 meshes drawn one by one");
        // The same 25 transforms, composed in another order (the tool folds the parent in):
        // measured 0.
        assert!(error < 0.002, "{grid:?}: the instanced file renders unlike the separate meshes: FLIP {error}");
        assert_eq!(plan_json(&instanced)["draws"], draws, "{grid:?}");
    }
    // What the GPU was asked: the capture's draw list of the forward and shadow passes.
    let instanced = dir.join("Duck/DuckGridShared-instanced/DuckGridShared-instanced.gltf");
    let capture = dir.join("capture");
    let run = common::blinn(&[
        "capture",
        instanced.to_str().unwrap(),
        "-o",
        capture.to_str().unwrap(),
        "--width",
        "160",
        "--height",
        "120",
    ]);
    assert!(run.status.success(), "capture: {}", String::from_utf8_lossy(&run.stderr));
    let manifest: Value = serde_json::from_slice(&std::fs::read(capture.join("manifest.json")).unwrap()).unwrap();
    let passes = manifest["passes"].as_array().expect("manifest.passes");
    for kind in ["forward", "shadow"] {
        let pass = passes
            .iter()
            .find(|p| p["name"].as_str().is_some_and(|n| n.starts_with(kind)))
            .unwrap_or_else(|| panic!("no {kind} pass in the capture"));
        let draws = pass["draws"].as_array().expect("draws");
        assert_eq!(draws.len(), 1, "{kind}: {draws:?}");
        assert_eq!(draws[0]["instances"], 25, "{kind}: {draws:?}");
    }
}

/// A 17x17 grid on y = 0 with two UV sets (the second turned and doubled), a colour per
/// vertex, and a checker texture read through TEXCOORD_1.
fn two_uv_grid(dir: &Path) -> PathBuf {
    let n = 17usize;
    let mut bin: Vec<u8> = Vec::new();
    let mut push = |values: &[f32]| values.iter().for_each(|v| bin.extend_from_slice(&v.to_le_bytes()));
    let at = |i: usize, j: usize| (i as f32 / (n - 1) as f32, j as f32 / (n - 1) as f32);
    let vertices: Vec<(usize, usize)> = (0..n).flat_map(|j| (0..n).map(move |i| (i, j))).collect();
    for &(i, j) in &vertices {
        let (u, v) = at(i, j);
        push(&[u * 2.0 - 1.0, 0.0, v * 2.0 - 1.0]);
    }
    for _ in &vertices {
        push(&[0.0, 1.0, 0.0]);
    }
    for &(i, j) in &vertices {
        let (u, v) = at(i, j);
        push(&[u, v]);
    }
    for &(i, j) in &vertices {
        let (u, v) = at(i, j);
        push(&[2.0 * v, 2.0 * (1.0 - u)]);
    }
    for &(i, j) in &vertices {
        let (u, v) = at(i, j);
        push(&[0.3 + 0.7 * u, 0.3 + 0.7 * v, 1.0 - 0.7 * u, 1.0]);
    }
    let mut indices: Vec<u16> = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let k = (j * n + i) as u16;
            let n16 = n as u16;
            // Counter-clockwise seen from +Y.
            indices.extend_from_slice(&[k, k + n16, k + 1, k + 1, k + n16, k + n16 + 1]);
        }
    }
    indices.iter().for_each(|i| bin.extend_from_slice(&i.to_le_bytes()));
    let count = vertices.len();
    let views = [12, 12, 8, 8, 16].map(|size| size * count);
    let mut offset = 0;
    let mut buffer_views = Vec::new();
    for size in views {
        buffer_views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": size, "target": 34962}));
        offset += size;
    }
    buffer_views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": indices.len() * 2, "target": 34963}));
    let checker = image::RgbaImage::from_fn(64, 64, |x, y| {
        if (x / 8 + y / 8) % 2 == 0 {
            image::Rgba([230, 230, 230, 255])
        } else {
            image::Rgba([40, 40, 40, 255])
        }
    });
    let folder = dir.join("grid");
    std::fs::create_dir_all(&folder).unwrap();
    checker.save(folder.join("checker.png")).unwrap();
    std::fs::write(folder.join("grid.bin"), &bin).unwrap();
    let accessor = |view: usize, kind: &str, extra: Value| {
        let mut a = json!({"bufferView": view, "componentType": 5126, "count": count, "type": kind});
        if let Value::Object(more) = extra {
            a.as_object_mut().unwrap().extend(more);
        }
        a
    };
    let gltf = json!({
        "asset": {"version": "2.0", "generator": "blinn tests/gltf_transform.rs"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "TEXCOORD_1": 3, "COLOR_0": 4},
            "indices": 5,
            "material": 0,
        }]}],
        "materials": [{
            "pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": 1}, "metallicFactor": 0.0},
            "doubleSided": true,
        }],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"magFilter": 9729, "minFilter": 9987}],
        "images": [{"uri": "checker.png"}],
        "accessors": [
            accessor(0, "VEC3", json!({"min": [-1.0, 0.0, -1.0], "max": [1.0, 0.0, 1.0]})),
            accessor(1, "VEC3", json!({})),
            accessor(2, "VEC2", json!({})),
            accessor(3, "VEC2", json!({})),
            accessor(4, "VEC4", json!({})),
            json!({"bufferView": 5, "componentType": 5123, "count": indices.len(), "type": "SCALAR"}),
        ],
        "bufferViews": buffer_views,
        "buffers": [{"uri": "grid.bin", "byteLength": bin.len()}],
    });
    let file = folder.join("grid.gltf");
    std::fs::write(&file, serde_json::to_vec_pretty(&gltf).unwrap()).unwrap();
    assert_valid(&file);
    file
}

/// Draco carries every attribute through: each decoded vertex has the original's two UV sets
/// and colour at its position, to the tool's quantization (12 bits for texture coordinates
/// over their range of 2: 0.0005; 8 bits for colours: 0.004), and the render matches.
#[test]
fn draco_keeps_two_uv_sets_and_vertex_colours() {
    let dir = common::scratch_dir("gltf-transform-draco");
    let original = two_uv_grid(&dir);
    let compressed = original.with_file_name("grid-draco.glb");
    transform("draco", &original, &compressed, &[]);
    assert_valid(&compressed);
    assert!(names_extension(&compressed, "KHR_draco_mesh_compression"));

    let load = |file: &Path| blinn::scene::gltf::load(file, &Default::default()).unwrap().scene;
    let (a, b) = (load(&original), load(&compressed));
    let (a, b) = (&a.meshes[0], &b.meshes[0]);
    assert_eq!(b.indices.len(), a.indices.len(), "the triangle count");
    assert_eq!((b.uv1.len(), b.colors.len()), (b.positions.len(), b.positions.len()), "TEXCOORD_1 and COLOR_0 decoded");
    let mut worst = [0.0f32; 4];
    for (k, p) in b.positions.iter().enumerate() {
        let nearest = (0..a.positions.len())
            .min_by(|&x, &y| a.positions[x].distance(*p).total_cmp(&a.positions[y].distance(*p)))
            .unwrap();
        let errors = [
            a.positions[nearest].distance(*p),
            a.uv0[nearest].distance(b.uv0[k]),
            a.uv1[nearest].distance(b.uv1[k]),
            (a.colors[nearest] - b.colors[k]).abs().max_element(),
        ];
        for (w, e) in worst.iter_mut().zip(errors) {
            *w = w.max(e);
        }
    }
    println!(
        "largest differences: position {:.6}, uv0 {:.6}, uv1 {:.6}, colour {:.6}",
        worst[0], worst[1], worst[2], worst[3]
    );
    assert!(worst[0] < 1e-3, "positions moved by {}", worst[0]);
    assert!(worst[1] < 2e-3 && worst[2] < 2e-3, "texture coordinates moved by {} and {}", worst[1], worst[2]);
    assert!(worst[3] < 0.006, "colours moved by {}", worst[3]);

    let (pa, pb) = (dir.join("grid.png"), dir.join("grid-draco.png"));
    render(&original, &pa);
    render(&compressed, &pb);
    let error = common::png_flip(&pa, &pb);
    println!("grid draco: FLIP {error:.5}");
    assert!(error < 0.01, "the Draco grid renders unlike the original: FLIP {error}");
}

/// Runs `blinn plan` on `file` (it loads the scene as render does, without drawing).
fn plan(file: &Path) -> Output {
    common::blinn(&["plan", file.to_str().unwrap()])
}

fn assert_refused(file: &Path, words: &[&str]) {
    let run = plan(file);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{}: expected a refusal, got: {stderr}", file.display());
    for w in words {
        assert!(stderr.contains(w), "{}: the message should say {w:?}: {stderr}", file.display());
    }
}

/// A Draco stream cut short is refused naming the primitive; bytes changed anywhere in it
/// are refused or decoded, never a panic.
#[test]
fn damaged_draco_streams_are_refused_by_primitive() {
    let dir = common::scratch_dir("gltf-transform-draco-damaged");
    let original = two_uv_grid(&dir);
    let compressed = output_beside(&original, "-draco");
    transform("draco", &original, &compressed, &[]);
    let json: Value = serde_json::from_slice(&std::fs::read(&compressed).unwrap()).unwrap();
    let view = json["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"]
        .as_u64()
        .expect("a Draco bufferView") as usize;
    let (offset, length) = (
        json["bufferViews"][view]["byteOffset"].as_u64().unwrap_or(0) as usize,
        json["bufferViews"][view]["byteLength"].as_u64().unwrap() as usize,
    );
    let bin_name = json["buffers"][0]["uri"].as_str().unwrap().to_string();
    let bin = std::fs::read(compressed.with_file_name(&bin_name)).unwrap();

    let mut short = json.clone();
    short["bufferViews"][view]["byteLength"] = json!(length / 2);
    let cut = compressed.with_file_name("grid-draco-cut.gltf");
    std::fs::write(&cut, serde_json::to_vec(&short).unwrap()).unwrap();
    assert_refused(&cut, &["meshes[0].primitives[0].extensions.KHR_draco_mesh_compression", "does not decode"]);

    // Changed bytes: the decoder may notice (exit 2) or decode something else (exit 0).
    let mut state = 0x2545_f491u32;
    let mut refused = 0;
    for case in 0..24 {
        let mut damaged = bin.clone();
        for _ in 0..4 {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            let at = offset + (state as usize) % length;
            damaged[at] ^= (state >> 24) as u8 | 1;
        }
        let name = format!("damaged-{case}.bin");
        std::fs::write(compressed.with_file_name(&name), &damaged).unwrap();
        let mut case_json = json.clone();
        case_json["buffers"][0]["uri"] = json!(name);
        let file = compressed.with_file_name(format!("damaged-{case}.gltf"));
        std::fs::write(&file, serde_json::to_vec(&case_json).unwrap()).unwrap();
        let run = plan(&file);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!stderr.contains("panicked"), "case {case}: {stderr}");
        match run.status.code() {
            Some(0) => {}
            Some(2) => refused += 1,
            other => panic!("case {case}: exit {other:?}: {stderr}"),
        }
    }
    println!("{refused} of 24 damaged streams refused (the others decoded to something)");
}

/// Instance accessors of the wrong count or type are refused naming the node and the attribute.
#[test]
fn broken_instance_accessors_are_refused() {
    let dir = common::scratch_dir("gltf-transform-instances-broken");
    let nodes = duck_grid(&dir, Grid::Shared);
    let instanced = output_beside(&nodes, "-instanced");
    transform("instance", &nodes, &instanced, &[]);
    let json: Value = serde_json::from_slice(&std::fs::read(&instanced).unwrap()).unwrap();
    let (node, ext) = json["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .find_map(|(i, n)| n["extensions"]["EXT_mesh_gpu_instancing"].as_object().map(|e| (i, e.clone())))
        .expect("an instancing node");
    let accessor = |name: &str| ext["attributes"][name].as_u64().unwrap() as usize;
    let element = format!("nodes[{node}].extensions.EXT_mesh_gpu_instancing");
    /// A name, the change to the file, and what the refusal must say.
    type Case<'a> = (&'a str, Box<dyn Fn(&mut Value) + 'a>, Vec<String>);
    let cases: Vec<Case> = vec![
        (
            "short-rotation",
            Box::new(|j| j["accessors"][accessor("ROTATION")]["count"] = json!(24)),
            vec![element.clone(), "ROTATION has 24 elements but TRANSLATION has 25".into()],
        ),
        (
            "vec2-translation",
            Box::new(|j| j["accessors"][accessor("TRANSLATION")]["type"] = json!("VEC2")),
            vec![format!("{element}.attributes.TRANSLATION"), "must be Vec3".into()],
        ),
        (
            "byte-rotation",
            Box::new(|j| {
                j["accessors"][accessor("ROTATION")]["componentType"] = json!(5121);
            }),
            vec![format!("{element}.attributes.ROTATION"), "normalized BYTE or SHORT".into()],
        ),
        (
            "missing-accessor",
            Box::new(|j| j["nodes"][node]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["SCALE"] = json!(999)),
            vec![format!("{element}.attributes.SCALE"), "not an accessor".into()],
        ),
    ];
    for (name, change, words) in cases {
        let mut broken = json.clone();
        change(&mut broken);
        let file = instanced.with_file_name(format!("{name}.gltf"));
        std::fs::write(&file, serde_json::to_vec(&broken).unwrap()).unwrap();
        let words: Vec<&str> = words.iter().map(String::as_str).collect();
        assert_refused(&file, &words);
    }
}

/// The instanced Duck grid (a .gltf with its buffer beside it), its JSON, and its PNG.
fn instanced_grid(test: &str) -> (PathBuf, Value, PathBuf) {
    let dir = common::scratch_dir(test);
    let nodes = duck_grid(&dir, Grid::Shared);
    let instanced = output_beside(&nodes, "-instanced");
    transform("instance", &nodes, &instanced, &[]);
    let reference = instanced.with_extension("png");
    render(&instanced, &reference);
    let json: Value = serde_json::from_slice(&std::fs::read(&instanced).unwrap()).unwrap();
    (instanced, json, reference)
}

/// The FLOAT values of instance attribute `name` of `file` (as instanced_grid wrote it), and
/// the index of its accessor.
fn instance_floats(file: &Path, json: &Value, name: &str) -> (usize, Vec<f32>) {
    let node =
        json["nodes"].as_array().unwrap().iter().find(|n| n["extensions"]["EXT_mesh_gpu_instancing"].is_object());
    let index = node.unwrap()["extensions"]["EXT_mesh_gpu_instancing"]["attributes"][name].as_u64().unwrap() as usize;
    let accessor = &json["accessors"][index];
    assert_eq!(accessor["componentType"].as_u64(), Some(5126), "glTF-Transform writes FLOAT {name}");
    let components = if accessor["type"] == "VEC4" { 4 } else { 3 };
    let view = &json["bufferViews"][accessor["bufferView"].as_u64().unwrap() as usize];
    let start =
        view["byteOffset"].as_u64().unwrap_or(0) as usize + accessor["byteOffset"].as_u64().unwrap_or(0) as usize;
    let bin = std::fs::read(file.with_file_name(json["buffers"][0]["uri"].as_str().unwrap())).unwrap();
    let count = accessor["count"].as_u64().unwrap() as usize;
    let floats = (0..count * components)
        .map(|k| f32::from_le_bytes(bin[start + 4 * k..start + 4 * k + 4].try_into().unwrap()))
        .collect();
    (index, floats)
}

/// A copy of `json` (beside `file`, as `stem`.gltf) whose accessor `index` is replaced by
/// `bytes` in a buffer of their own, as `component_type` (normalized or not) of `kind`.
fn with_accessor(
    file: &Path,
    json: &Value,
    stem: &str,
    index: usize,
    bytes: &[u8],
    (component_type, normalized, kind): (u32, bool, &str),
) -> PathBuf {
    let count = json["accessors"][index]["count"].clone();
    let mut changed = json.clone();
    let buffer = changed["buffers"].as_array().unwrap().len();
    let bin_name = format!("{stem}.bin");
    std::fs::write(file.with_file_name(&bin_name), bytes).unwrap();
    changed["buffers"].as_array_mut().unwrap().push(json!({"uri": bin_name, "byteLength": bytes.len()}));
    let view = changed["bufferViews"].as_array().unwrap().len();
    changed["bufferViews"].as_array_mut().unwrap().push(json!({"buffer": buffer, "byteLength": bytes.len()}));
    let mut accessor = json!({"bufferView": view, "componentType": component_type, "count": count, "type": kind});
    if normalized {
        accessor["normalized"] = json!(true);
    }
    changed["accessors"][index] = accessor;
    let out = file.with_file_name(format!("{stem}.gltf"));
    std::fs::write(&out, serde_json::to_vec(&changed).unwrap()).unwrap();
    out
}

/// ROTATION as the extension also allows it, normalized SHORT and BYTE (glTF-Transform
/// writes FLOAT): the quaternions are read back to their integers' precision and normalized,
/// and the ducks render as with FLOAT rotations. Mean FLIP measured: SHORT 0.00023, BYTE
/// 0.0087 (a byte's 1/127 steps turn each duck by up to about half a degree, a pixel at
/// its edges); the bounds are about three times those. A sign or scale read wrongly turns
/// the ducks by tens of degrees.
#[test]
fn normalized_integer_instance_rotations_render_like_float_ones() {
    let (instanced, json, reference) = instanced_grid("gltf-transform-instance-rotations");
    let (rotation, floats) = instance_floats(&instanced, &json, "ROTATION");
    for (name, component_type, size, max, bound) in
        [("short", 5122, 2usize, 32767.0f32, 0.001), ("byte", 5120, 1, 127.0, 0.025)]
    {
        let mut ints = Vec::new();
        for q in &floats {
            let v = (q * max).round() as i32;
            if size == 2 {
                ints.extend_from_slice(&(v as i16).to_le_bytes());
            } else {
                ints.push(v as i8 as u8);
            }
        }
        let file = with_accessor(
            &instanced,
            &json,
            &format!("rotations-{name}"),
            rotation,
            &ints,
            (component_type, true, "VEC4"),
        );
        assert_valid(&file);
        let png = file.with_extension("png");
        render(&file, &png);
        let error = common::png_flip(&reference, &png);
        println!("normalized {name} rotations: FLIP {error:.5} against FLOAT");
        assert!(error < bound, "normalized {name} rotations render unlike FLOAT ones: FLIP {error}");
    }
}

/// TRANSLATION as SHORT, which the extension allows with KHR_mesh_quantization: the same
/// whole numbers as FLOAT render the same (measured FLIP 0); without the quantization
/// extension declared, the file is refused naming the attribute.
#[test]
fn short_instance_translations_need_and_follow_mesh_quantization() {
    let (instanced, json, _) = instanced_grid("gltf-transform-instance-translations");
    let (translation, floats) = instance_floats(&instanced, &json, "TRANSLATION");
    let whole: Vec<f32> = floats.iter().map(|t| t.round()).collect();
    let float_bytes: Vec<u8> = whole.iter().flat_map(|t| t.to_le_bytes()).collect();
    let short_bytes: Vec<u8> = whole.iter().flat_map(|&t| (t as i16).to_le_bytes()).collect();
    let rounded =
        with_accessor(&instanced, &json, "translations-float", translation, &float_bytes, (5126, false, "VEC3"));
    let mut quantized_json = json.clone();
    quantized_json["extensionsUsed"].as_array_mut().unwrap().push(json!("KHR_mesh_quantization"));
    quantized_json["extensionsRequired"] = json!(["KHR_mesh_quantization"]);
    let short = with_accessor(
        &instanced,
        &quantized_json,
        "translations-short",
        translation,
        &short_bytes,
        (5122, false, "VEC3"),
    );
    assert_valid(&short);
    let (a, b) = (rounded.with_extension("png"), short.with_extension("png"));
    render(&rounded, &a);
    render(&short, &b);
    let error = common::png_flip(&a, &b);
    println!("SHORT translations: FLIP {error:.5} against the same values as FLOAT");
    assert!(error < 0.001, "SHORT translations render unlike FLOAT ones: FLIP {error}");

    let undeclared =
        with_accessor(&instanced, &json, "translations-undeclared", translation, &short_bytes, (5122, false, "VEC3"));
    assert_refused(&undeclared, &["EXT_mesh_gpu_instancing.attributes.TRANSLATION", "KHR_mesh_quantization"]);
}
