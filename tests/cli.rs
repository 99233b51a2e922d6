//! The command line contract: help with examples, built-in scenes, clear errors with exit
//! code 2 for bad input, and images written atomically.

mod common;

use common::{blinn, scratch_dir};
use std::process::Output;

const BOX: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/gltf-samples/Box/glTF/Box.gltf");

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn help_lists_every_subcommand_with_examples() {
    let out = blinn(&["--help"]);
    assert!(out.status.success());
    let text = stdout(&out);
    for needle in ["render", "info", "Examples:", "BLINN_VALIDATION"] {
        assert!(text.contains(needle), "--help lacks '{needle}':\n{text}");
    }
    let out = blinn(&["render", "--help"]);
    assert!(out.status.success());
    let text = stdout(&out);
    for needle in ["--shading", "--timings", "--exposure", "--tonemap", "--list-builtins", "Examples:"] {
        assert!(text.contains(needle), "render --help lacks '{needle}':\n{text}");
    }
}

#[test]
fn list_builtins_names_every_builtin_scene() {
    let out = blinn(&["render", "--list-builtins"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    for (name, _) in blinn::scene::builtin::BUILTINS {
        assert!(text.contains(&format!("builtin:{name}")), "{name} missing:\n{text}");
    }
}

#[test]
fn bad_arguments_exit_with_code_2_and_say_what_is_wrong() {
    let dir = scratch_dir("cli-bad-args");
    let out_png = dir.join("out.png");
    let out_png = out_png.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["render", "--shading", "smooth", "-o", out_png], "smooth"),
        (&["render", "--width", "0", "-o", out_png], "--width"),
        (&["render", "--height", "100000", "-o", out_png], "--height"),
        (&["render", "--width", "abc", "-o", out_png], "abc"),
        (&["render", "--eye", "1,2", "-o", out_png], "three"),
        (&["render", "--eye", "0,0,0", "--target", "0,0,0", "-o", out_png], "differ"),
        (&["render", "--fov", "0", "-o", out_png], "fov"),
        (&["render", "--fov", "180", "-o", out_png], "fov"),
        (&["render", "--exposure", "nan", "-o", out_png], "exposure"),
        (&["render", "--ambient", "-1,0,0", "-o", out_png], "ambient"),
        (&["render", "--ao", "hbao", "-o", out_png], "hbao"),
        (&["render", "--ao-radius", "0", "-o", out_png], "--ao-radius"),
        (&["render", "--ao-samples", "0", "-o", out_png], "--ao-samples"),
        (&["render", "-o", "picture.jpg"], "jpg"),
        (&["render", "-o", "/no/such/folder/out.png"], "does not exist"),
        (&["render", "builtin:nope", "-o", out_png], "builtin:default"),
        (&["render", "/no/such/scene.gltf", "-o", out_png], "no such file"),
        (&["render", "--device", "no-such-gpu", "-o", out_png], "no-such-gpu"),
        (&["render", "--frobnicate"], "frobnicate"),
        (&["render", BOX, "--camera", "2", "-o", out_png], "--camera 2"),
        (&["render", BOX, "--scene", "3", "-o", out_png], "--scene 3"),
        (&["render", "builtin:sphere", "--scene", "0", "-o", out_png], "--scene"),
        (&["render", BOX, "--filter", "blurry", "-o", out_png], "--filter"),
        (&["render", BOX, "--normals", "magic", "-o", out_png], "magic"),
        (&["render", "--spp", "0", "-o", out_png], "--spp"),
        (&["render", "--spp", "5000", "-o", out_png], "--spp"),
        (&["render", "--debug", "wireframe", "-o", out_png], "wireframe"),
        (&["render", "--shadows", "soft", "-o", out_png], "--shadows must be off, hard, bilinear, pcf3, pcf5 or pcss"),
        (&["render", "--shadow-depth", "d24", "-o", out_png], "--shadow-depth must be d32 or d16"),
        (&["render", "builtin:mirror", "--env-map", "sphere", "-o", out_png], "--env-map must be cube or spherical"),
        (&["render", "builtin:mirror", "--env-res", "0", "-o", out_png], "--env-res must be between 1 and 4096"),
        (&["render", "--env", "no-such-sky.hdr", "-o", out_png], "no-such-sky.hdr"),
        (&["render", "--debug", "env", "-o", out_png], "the scene has no environment"),
        (
            &["render", "builtin:sphere", "--shadows", "off", "--debug", "shadow-map", "-o", out_png],
            "no light casts a shadow map",
        ),
        (&["render", "--shadow-bias", "1,2", "-o", out_png], "--shadow-bias takes CONSTANT,SLOPE,NORMAL"),
        (&["render", "--shadow-bias", "1,2,-3", "-o", out_png], "--shadow-bias takes CONSTANT,SLOPE,NORMAL"),
        (&["render", "--shadow-res", "8", "-o", out_png], "--shadow-res must be between 16 and 8192"),
        (&["render", "--debug", "shadow-factor", "--light", "9", "-o", out_png], "--light 9"),
        (&["study", "filtering", "--gltf", "/no/such/scene.gltf", "-o", out_png], "no such file"),
        (&["study", "shading", "-o", BOX], "not a folder"),
        (&["study", "shading", "--width", "0"], "--width"),
    ];
    for (args, needle) in cases {
        let out = blinn(args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "blinn {args:?} should exit 2; stderr:\n{err}");
        assert!(err.contains(needle), "blinn {args:?}: the message should mention '{needle}':\n{err}");
        assert!(!err.contains("panicked"), "blinn {args:?} panicked:\n{err}");
    }
    assert!(!dir.join("out.png").exists(), "a failed run wrote an image");
}

#[test]
fn vector_flags_accept_negative_components() {
    let dir = scratch_dir("cli-negative");
    let path = dir.join("side.png");
    let out = blinn(&["render", "--width", "32", "--height", "32", "--eye", "-6,2.5,-3", "-o", path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn render_writes_a_png_atomically_and_keeps_the_old_file_on_failure() {
    let dir = scratch_dir("cli-atomic");
    let path = dir.join("frame.png");
    let p = path.to_str().unwrap();
    let out = blinn(&["render", "--width", "96", "--height", "64", "-o", p, "--timings"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    for needle in ["device setup", "scene upload", "pipeline creation", "gpu: forward pass", "readback", "encode"] {
        assert!(text.contains(needle), "--timings lacks '{needle}':\n{text}");
    }
    let image = image::open(&path).expect("the PNG decodes");
    assert_eq!((image.width(), image.height()), (96, 64));
    let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(leftovers.len(), 1, "temporary files left behind: {leftovers:?}");

    // A run that fails keeps the earlier image as it was.
    let before = std::fs::read(&path).unwrap();
    let out = blinn(&["render", "--width", "0", "-o", p]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read(&path).unwrap(), before);
}

#[test]
fn exr_output_is_linear_and_exposure_scales_it() {
    let dir = scratch_dir("cli-exr");
    let plain = dir.join("plain.exr");
    let brighter = dir.join("brighter.exr");
    let args = |path: &std::path::Path, ev: &'static str| {
        let out = blinn(&[
            "render",
            "builtin:sphere",
            "--width",
            "48",
            "--height",
            "48",
            "--hdr-format",
            "rgba32f",
            "--exposure",
            ev,
            "-o",
            path.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        image::open(path).unwrap().into_rgba32f().into_raw()
    };
    let a = args(&plain, "0");
    let b = args(&brighter, "1");
    common::assert_all_finite(&a, "plain.exr");
    let centre = (24 * 48 + 24) * 4;
    assert!(a[centre] > 0.0);
    for c in 0..3 {
        assert!((b[centre + c] - 2.0 * a[centre + c]).abs() <= 1e-6 * b[centre + c], "EV +1 must double");
    }
}

#[test]
fn info_names_the_chosen_device() {
    let out = blinn(&["info"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("chosen:") && text.contains("VK_LAYER_KHRONOS_validation available"), "{text}");
}

#[test]
fn a_machine_without_a_vulkan_driver_gets_install_help() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_blinn"))
        .args(["render", "-o", "never-written.png"])
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.contains("no Vulkan device") && err.contains("scripts/install-deps"), "{err}");
    assert!(!std::path::Path::new("never-written.png").exists());
}

#[test]
fn gltf_flags_render_and_the_default_light_is_announced() {
    let dir = scratch_dir("cli-gltf");
    let path = dir.join("box.png");
    let p = path.to_str().unwrap();
    let out =
        blinn(&["render", BOX, "--width", "48", "--height", "48", "--filter", "aniso4", "--normals", "area", "-o", p]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains("no lights"), "the default light must be announced: {}", stderr(&out));
    let duck = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/gltf-samples/Duck/glTF/Duck.gltf");
    // The Duck's camera has aspect ratio 1.5: it sets the default width for the given height.
    let out = blinn(&["render", duck, "--camera", "0", "--height", "40", "-o", p]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(image::open(&path).unwrap().width(), 60);
}

#[test]
fn a_closed_stdout_is_not_a_panic() {
    // As in `blinn render --timings | head -1`: the reader goes away before blinn prints.
    let dir = scratch_dir("cli-closed-stdout");
    let path = dir.join("x.png");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_blinn"))
        .args(["render", "--width", "16", "--height", "16", "--timings", "-o", path.to_str().unwrap()])
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(!stderr(&out).contains("panicked"), "{}", stderr(&out));
    assert!(out.status.success());
}

/// Every enum a flag takes prints the name that parses back to it, no two alike, and any
/// other name is a usage error (exit code 2) that lists them all.
#[test]
fn library_enums_parse_the_names_they_print() {
    use blinn::flags::Named;
    use std::str::FromStr;
    fn check<T: Named + FromStr<Err = blinn::Error> + std::fmt::Debug>() {
        let names = blinn::flags::names::<T>();
        for (value, name) in T::ALL.iter().zip(&names) {
            assert_eq!(name.parse::<T>().unwrap(), *value, "{name}");
            assert_eq!(names.iter().filter(|n| *n == name).count(), 1, "{name} is not unique");
        }
        let err = "no-such-name".parse::<T>().unwrap_err();
        assert_eq!(err.exit_code(), 2);
        for name in &names {
            assert!(err.to_string().contains(name.as_str()), "'{err}' lacks {name}");
        }
    }
    check::<blinn::settings::Shading>();
    check::<blinn::settings::DebugView>();
    check::<blinn::settings::MipGeneration>();
    check::<blinn::settings::Tonemap>();
    check::<blinn::settings::TargetFormat>();
    check::<blinn::settings::ShadowFilter>();
    check::<blinn::settings::ShadowDepth>();
    check::<blinn::settings::EnvMap>();
    check::<blinn::settings::FilterOverride>();
    check::<blinn::scene::normals::NormalWeighting>();
    check::<blinn::bench_sweep::Sweep>();
    check::<blinn::viewer::swapchain::PresentMode>();
    // The spellings the command line has always taken.
    assert_eq!(blinn::settings::TargetFormat::Rgba16F.to_string(), "rgba16f");
    assert_eq!(blinn::settings::DebugView::ShadowFactor.to_string(), "shadow-factor");
    assert_eq!(blinn::settings::DebugView::MipLevel.to_string(), "mip-level");
    assert_eq!(blinn::settings::FilterOverride::Aniso8.to_string(), "aniso8");
}

#[test]
fn a_bad_enum_value_exits_2_before_any_work_and_lists_the_accepted_names() {
    let cases: &[(&[&str], &[&str])] = &[
        (&["render", "--shading", "x"], &["flat", "gouraud", "phong"]),
        (
            &["render", "--debug", "x"],
            &["mip-level", "uv", "normals", "barycentric", "shadow-factor", "shadow-map", "env"],
        ),
        (&["render", "--mips", "x"], &["auto", "blit", "cpu"]),
        (&["render", "--normals", "x"], &["plain", "area", "angle"]),
        (&["render", "--tonemap", "x"], &["none", "reinhard", "aces"]),
        (&["render", "--hdr-format", "x"], &["rgba16f", "rgba32f", "srgb8"]),
        (&["plan", "--shadows", "x"], &["off", "hard", "bilinear", "pcf3", "pcf5", "pcss"]),
        (&["plan", "--shadow-depth", "x"], &["d32", "d16"]),
        (&["plan", "--env-map", "x"], &["cube", "spherical"]),
        (&["plan", "--filter", "x"], &["nearest", "trilinear", "aniso16", "ewa"]),
        (&["bench", "--sweep", "x"], &["pixels", "triangles", "lights", "draws"]),
        (&["view", "--present-mode", "x"], &["fifo", "mailbox", "immediate"]),
    ];
    for (args, names) in cases {
        // A scene that does not exist: the flag is refused before the scene is looked for.
        let args = [*args, &["/no/such/scene.gltf"]].concat();
        let out = blinn(&args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "blinn {args:?}:\n{err}");
        assert!(!err.contains("no such file"), "blinn {args:?} read the scene first:\n{err}");
        for name in *names {
            assert!(err.contains(name), "blinn {args:?}: the message should list '{name}':\n{err}");
        }
    }
}

#[test]
fn help_lists_possible_values_defaults_docs_and_examples() {
    let help = |args: &[&str]| {
        let out = blinn(args);
        assert!(out.status.success(), "{}", stderr(&out));
        stdout(&out)
    };
    let render = help(&["render", "--help"]);
    for needle in [
        "auto is srgb8 where the frame ends as 8-bit sRGB",
        "[default: auto]",
        "[default: pcf3]",
        "[default: phong]",
        "possible values: none, mip-level, uv, normals, normals-geometric, barycentric, shadow-factor, shadow-map, env",
        "possible values: off, hard, bilinear, pcf3, pcf5, pcss",
    ] {
        assert!(render.contains(needle), "render --help lacks '{needle}':\n{render}");
    }
    for (command, needle) in [
        ("capture", "docs/capture.md"),
        ("bench", "docs/performance.md"),
        ("plan", "docs/plan.md"),
        ("study", "[default: assets/env/chinese_garden_1k.hdr]"),
        ("view", "[default: fifo]"),
    ] {
        let text = help(&[command, "--help"]);
        assert!(text.contains(needle), "{command} --help lacks '{needle}':\n{text}");
    }
    for command in ["render", "capture", "view", "bench", "plan", "study", "info"] {
        let text = help(&[command, "--help"]);
        assert!(text.contains("Example"), "{command} --help has no example:\n{text}");
        assert!(!text.contains("README"), "{command} --help still points into the README:\n{text}");
    }
}

#[test]
fn the_environment_study_takes_its_map_from_env() {
    let dir = scratch_dir("cli-study-env");
    let out = blinn(&["study", "environment", "--env", "/no/such/sky.hdr", "-o", dir.join("s").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("/no/such/sky.hdr") && stderr(&out).contains("--env"), "{}", stderr(&out));
    assert!(!dir.join("s").exists(), "a bad --env created the folder");
}
