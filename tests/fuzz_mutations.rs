//! A bounded fuzz run on stable Rust, part of `scripts/test`: mutations of the vendored glTF
//! samples and of the broken-file corpus's base (byte flips, truncations, JSON edits that
//! change numbers, indices, types and counts, damaged buffers). Every case must load or be
//! refused as bad input (exit code 2), never panic; a sample of the cases that load is
//! rendered under validation, which must stay silent. The seed is fixed and printed:
//! `BLINN_FUZZ_SEED=N cargo test --test fuzz_mutations -- --nocapture` replays a run, and
//! `BLINN_FUZZ_CASES` changes its length. The cargo-fuzz target (fuzz/) is for longer runs.

mod common;

use blinn::scene::gltf::{load, LoadOptions};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Samples small enough to load many times a second (their images are small).
const SAMPLES: &[(&str, &str)] = &[
    ("Box", "Box.gltf"),
    ("BoxTextured", "BoxTextured.gltf"),
    ("Duck", "Duck.gltf"),
    ("MultiUVTest", "MultiUVTest.gltf"),
    ("NegativeScaleTest", "NegativeScaleTest.gltf"),
    ("OrientationTest", "OrientationTest.gltf"),
    ("TextureTransformTest", "TextureTransformTest.gltf"),
    ("VertexColorTest", "VertexColorTest.gltf"),
    ("LightsPunctualLamp", "one.gltf"),
];

const DEFAULT_SEED: u64 = 0x5eed_b1ee_2026;
const DEFAULT_CASES: usize = 3000;
/// Every RENDER_EVERY-th case that loads is also rendered (pipelines take lavapipe tens of
/// milliseconds to compile, so rendering every one would not fit CI's two minutes).
const RENDER_EVERY: usize = 4;
/// The first CLI_CASES refused cases also go through `blinn render`: exit 2, no image left.
const CLI_CASES: usize = 16;

/// xorshift64*: small, deterministic, good enough to pick mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// One sample, copied once into the scratch folder: its JSON and its buffer's bytes.
struct Sample {
    dir: PathBuf,
    json: String,
    /// (uri, bytes) of buffer 0 when it is a file.
    bin: Option<(String, Vec<u8>)>,
}

fn copy_samples(root: &Path) -> Vec<Sample> {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/gltf-samples");
    SAMPLES
        .iter()
        .map(|(name, file)| {
            let dir = root.join(name);
            std::fs::create_dir_all(&dir).unwrap();
            for entry in std::fs::read_dir(assets.join(name).join("glTF")).unwrap().flatten() {
                std::fs::copy(entry.path(), dir.join(entry.file_name())).unwrap();
            }
            let json = std::fs::read_to_string(dir.join(file)).unwrap();
            let v: Value = serde_json::from_str(&json).unwrap();
            let bin = v["buffers"][0]["uri"]
                .as_str()
                .filter(|u| !u.starts_with("data:"))
                .map(|u| (u.to_string(), std::fs::read(dir.join(u)).unwrap()));
            Sample { dir, json, bin }
        })
        .collect()
}

/// Replaces a random leaf of `v` (a number, or any value) or removes a key, as a file
/// writer with a bug would.
fn edit_json(v: &mut Value, rng: &mut Rng) {
    let mut leaves = Vec::new();
    collect_paths(v, &mut Vec::new(), &mut leaves);
    if leaves.is_empty() {
        return;
    }
    let path = &leaves[rng.below(leaves.len())];
    let replacements = [
        Value::from(0),
        Value::from(-1),
        Value::from(1),
        Value::from(3),
        Value::from(255),
        Value::from(65536),
        Value::from(2_147_483_648u64),
        Value::from(4_294_967_301u64),
        Value::from(-1.0e12),
        Value::from(1.0e300),
        Value::from(0.5),
        Value::from("x"),
        Value::Null,
        Value::Bool(true),
        Value::Array(Vec::new()),
        serde_json::json!({}),
    ];
    let Some((last, parents)) = path.split_last() else { return };
    let mut parent = &mut *v;
    for key in parents {
        parent = match key {
            Key::Field(k) => &mut parent[k.as_str()],
            Key::Index(i) => &mut parent[*i],
        };
    }
    match (last, rng.below(8)) {
        (Key::Field(k), 0) => {
            if let Some(object) = parent.as_object_mut() {
                object.remove(k);
            }
        }
        (Key::Index(i), 0) => {
            if let Some(array) = parent.as_array_mut() {
                let copy = array[*i].clone();
                array.push(copy);
            }
        }
        (Key::Field(k), _) => parent[k.as_str()] = replacements[rng.below(replacements.len())].clone(),
        (Key::Index(i), _) => parent[*i] = replacements[rng.below(replacements.len())].clone(),
    }
}

#[derive(Clone)]
enum Key {
    Field(String),
    Index(usize),
}

fn collect_paths(v: &Value, path: &mut Vec<Key>, out: &mut Vec<Vec<Key>>) {
    match v {
        Value::Object(map) => {
            for (k, child) in map {
                path.push(Key::Field(k.clone()));
                out.push(path.clone());
                collect_paths(child, path, out);
                path.pop();
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                path.push(Key::Index(i));
                out.push(path.clone());
                collect_paths(child, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn flip_bytes(bytes: &mut [u8], rng: &mut Rng) {
    for _ in 0..1 + rng.below(4) {
        if bytes.is_empty() {
            return;
        }
        let at = rng.below(bytes.len());
        bytes[at] ^= 1 << rng.below(8);
    }
}

/// Writes case `n` into its sample's folder: the mutated JSON as case.gltf, and a mutated
/// buffer as case.bin where the mutation is the buffer's. Returns the file and what was done.
fn write_case(sample: &Sample, rng: &mut Rng) -> (PathBuf, &'static str) {
    let mut json = sample.json.clone().into_bytes();
    let kind = rng.below(6);
    let what = match kind {
        0 => {
            flip_bytes(&mut json, rng);
            "JSON bytes flipped"
        }
        1 => {
            json.truncate(rng.below(json.len()));
            "JSON truncated"
        }
        2 | 3 => {
            let mut v: Value = serde_json::from_slice(&json).unwrap();
            for _ in 0..1 + rng.below(3) {
                edit_json(&mut v, rng);
            }
            json = serde_json::to_vec(&v).unwrap();
            "JSON values edited"
        }
        _ => match &sample.bin {
            Some((uri, bytes)) => {
                let mut bin = bytes.clone();
                if kind == 4 {
                    flip_bytes(&mut bin, rng);
                } else {
                    bin.truncate(rng.below(bin.len()));
                }
                std::fs::write(sample.dir.join("case.bin"), &bin).unwrap();
                let text = String::from_utf8(json).unwrap().replacen(&format!("\"{uri}\""), "\"case.bin\"", 1);
                json = text.into_bytes();
                if kind == 4 {
                    "buffer bytes flipped"
                } else {
                    "buffer truncated"
                }
            }
            None => {
                flip_bytes(&mut json, rng);
                "JSON bytes flipped"
            }
        },
    };
    let path = sample.dir.join("case.gltf");
    std::fs::write(&path, json).unwrap();
    (path, what)
}

/// `blinn render` of a refused case exits 2 with a message, and leaves no image.
fn refused_by_the_cli(path: &Path, case: usize, what: &str) {
    let png = path.with_file_name("case.png");
    let run = common::blinn(&[
        "render",
        path.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--width",
        "16",
        "--height",
        "16",
    ]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "case {case} ({what}): {stderr}");
    assert!(!stderr.contains("panicked") && !png.exists(), "case {case} ({what}): {stderr}");
}

#[test]
fn mutated_samples_load_or_are_refused_and_never_panic() {
    let seed = std::env::var("BLINN_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(DEFAULT_SEED);
    let cases = std::env::var("BLINN_FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(DEFAULT_CASES);
    println!("fuzz_mutations: seed {seed}, {cases} cases (replay with BLINN_FUZZ_SEED={seed})");
    let root = common::scratch_dir("fuzz-mutations");
    let samples = copy_samples(&root);
    let ctx = common::validated_context();
    let mut rng = Rng(seed | 1);
    let (mut loaded, mut refused, mut rendered) = (0, 0, 0);
    let start = std::time::Instant::now();
    for case in 0..cases {
        let sample = &samples[case % samples.len()];
        let (path, what) = write_case(sample, &mut rng);
        let result = std::panic::catch_unwind(|| load(&path, &LoadOptions::default()));
        let scene = match result {
            Err(_) => panic!("case {case} ({what}, {}) panicked in the loader; seed {seed}", sample.dir.display()),
            Ok(Err(e)) => {
                assert_eq!(e.exit_code(), 2, "case {case} ({what}): refused with exit {}: {e}", e.exit_code());
                refused += 1;
                if refused <= CLI_CASES {
                    refused_by_the_cli(&path, case, what);
                }
                continue;
            }
            Ok(Ok(l)) => l.scene,
        };
        loaded += 1;
        if loaded % RENDER_EVERY != 0 {
            continue;
        }
        let settings = blinn::settings::Settings { width: 16, height: 16, shadow_res: 64, ..Default::default() };
        let rendered_ok = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            blinn::renderer::Renderer::new(&ctx, &scene, &settings).and_then(|mut r| r.render().map(|_| ()))
        }));
        match rendered_ok {
            Err(_) => panic!("case {case} ({what}, {}) panicked in the renderer; seed {seed}", sample.dir.display()),
            Ok(Err(e)) => assert!(e.exit_code() <= 2, "case {case} ({what}): {e}"),
            Ok(Ok(())) => {}
        }
        rendered += 1;
    }
    println!(
        "fuzz_mutations: {loaded} loaded ({rendered} rendered), {refused} refused, in {:.1} s",
        start.elapsed().as_secs_f64()
    );
    assert!(loaded > 0 && refused > 0, "the mutations should both keep and break files");
    common::assert_validation_clean(ctx);
}
