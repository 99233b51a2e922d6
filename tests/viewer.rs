//! `blinn view` under Xvfb on lavapipe, with validation: it opens a window, presents N
//! frames, survives a resize in the middle, saves the last presented image and exits 0 with
//! no validation message; the screenshot matches `blinn render` of the same view by FLIP.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn xvfb_run() -> PathBuf {
    let path = PathBuf::from("/usr/bin/xvfb-run");
    assert!(path.is_file(), "this test needs xvfb-run: install xvfb (scripts/install-deps does)");
    path
}

fn view(args: &[&str]) -> Output {
    view_in(&std::env::temp_dir(), args)
}

/// Runs in `dir`, where a capture key writes its folder.
fn view_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(xvfb_run())
        .current_dir(dir)
        .args(["-a", "-s", "-screen 0 1280x1024x24"])
        .arg(env!("CARGO_BIN_EXE_blinn"))
        .arg("view")
        .args(args)
        .env("BLINN_VALIDATION", "1")
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("running xvfb-run")
}

/// The run's stdout, after checking that it succeeded with no validation message.
fn ran_clean(run: &Output, what: &str) -> String {
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{what} failed:\n{stdout}\n{stderr}");
    assert!(!stderr.contains("[vulkan"), "{what}: validation spoke:\n{stderr}");
    stdout
}

fn rgb8(path: &Path) -> (u32, u32, Vec<u8>) {
    let image = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).into_rgb8();
    (image.width(), image.height(), image.into_raw())
}

/// `blinn render SCENE --free-camera` at `size` with 512 shadow maps and `extra` flags, as
/// the viewer renders it; fails the test if the render fails.
fn render_as_the_viewer(scene: &str, size: (u32, u32), extra: &[&str], out: &Path) {
    let (w, h) = (size.0.to_string(), size.1.to_string());
    let mut args = vec!["render", scene, "--free-camera", "--width", &w, "--height", &h, "--shadow-res", "512"];
    args.extend(extra);
    args.extend(["-o", out.to_str().unwrap()]);
    let run = common::blinn(&args);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
}

#[test]
fn the_viewer_presents_survives_a_resize_and_matches_render() {
    let dir = common::scratch_dir("viewer");
    for scene in ["builtin:shadows", "builtin:mirror"] {
        let shot = dir.join(format!("{}-view.png", scene.replace(':', "-")));
        let run = view(&[
            scene,
            "--frames",
            "8",
            "--screenshot",
            shot.to_str().unwrap(),
            "--width",
            "320",
            "--height",
            "180",
            "--shadow-res",
            "512",
            "--resize-at",
            "3:400x240",
        ]);
        let stdout = ran_clean(&run, &format!("blinn view {scene}"));
        assert!(stdout.contains("8 frames"), "{stdout}");
        // The requested size is what the last frame was drawn at.
        let (w, h, _) = rgb8(&shot);
        assert_eq!((w, h), (400, 240), "{stdout}");
        let resizes: u32 = stdout
            .lines()
            .find_map(|l| l.split(" frames, ").nth(1).and_then(|r| r.split(' ').next()?.parse().ok()))
            .unwrap_or_else(|| panic!("no summary line: {stdout}"));
        assert!(resizes >= 1, "{stdout}");

        let rendered = dir.join(format!("{}-render.png", scene.replace(':', "-")));
        render_as_the_viewer(scene, (400, 240), &[], &rendered);
        // The blit's float-to-sRGB conversion and the PNG encoder's round differently: up
        // to one step in about half the pixels (measured), which is most of the FLIP left.
        let (_, _, a) = rgb8(&rendered);
        let (_, _, b) = rgb8(&shot);
        let steps = a.iter().zip(&b).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
        assert!(steps <= 2, "{scene}: {steps} sRGB steps apart");
        let error = common::png_flip(&rendered, &shot);
        // Measured: 0.012 (shadows) and 0.003 (mirror) from those one-step differences. The
        // same view a quarter stop brighter, a just visible difference, scores above 0.02
        // (the control below, measured 0.18 and 0.20), so 0.02 separates the two.
        assert!(error < 0.02, "{scene}: mean FLIP {error} between the screenshot and blinn render");
        let control = dir.join(format!("{}-brighter.png", scene.replace(':', "-")));
        render_as_the_viewer(scene, (400, 240), &["--exposure", "0.25"], &control);
        let visible = common::png_flip(&control, &shot);
        assert!(visible > 0.02, "{scene}: the control differs by only {visible}");
        eprintln!("{scene}: FLIP {error:.4}, control {visible:.4}, {steps} steps");
    }
}

#[test]
fn the_help_lists_the_key_map_and_bad_arguments_exit_2() {
    let run = common::blinn(&["view", "--help"]);
    let help = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success());
    for key in ["Escape", "orbit left", "cycle shading", "toggle shadows", "capture", "RenderDoc"] {
        assert!(help.contains(key), "--help lacks {key}:\n{help}");
    }
    let run = common::blinn(&["view", "--present-mode", "sometimes", "--frames", "1"]);
    assert_eq!(run.status.code(), Some(2), "{}", String::from_utf8_lossy(&run.stderr));
    let run = common::blinn(&["view", "--frames", "1", "--screenshot", "/no/such/folder/x.png"]);
    assert_eq!(run.status.code(), Some(2), "{}", String::from_utf8_lossy(&run.stderr));
}

/// A key that turns an effect off rebuilds the renderer from a new plan: after "toggle
/// shadows" the shadow passes stop and the picture is `blinn render --shadows off`'s. The
/// capture key writes a capture of the frame on screen, without shadow passes.
#[test]
fn a_toggled_effect_stops_its_passes_and_the_capture_key_captures() {
    let dir = common::scratch_dir("viewer-toggle");
    let shot = dir.join("view.png");
    let run = view_in(
        &dir,
        &[
            "builtin:shadows",
            "--frames",
            "5",
            "--press",
            "2:Digit5",
            "--press",
            "3:KeyC",
            "--screenshot",
            shot.to_str().unwrap(),
            "--width",
            "320",
            "--height",
            "180",
            "--shadow-res",
            "512",
        ],
    );
    let stdout = ran_clean(&run, "blinn view builtin:shadows with key presses");
    assert!(stdout.contains("shadows off"), "the new modes are announced: {stdout}");
    assert!(stdout.contains("2 renderer build(s)"), "{stdout}");
    let off = dir.join("off.png");
    let on = dir.join("on.png");
    for (path, shadows) in [(&off, "off"), (&on, "pcf3")] {
        render_as_the_viewer("builtin:shadows", (320, 180), &["--shadows", shadows], path);
    }
    let (against_off, against_on) = (common::png_flip(&off, &shot), common::png_flip(&on, &shot));
    assert!(
        against_off < 0.02 && against_on > against_off * 2.0,
        "FLIP {against_off} against off, {against_on} against on"
    );
}

/// A library that winit opens at run time and cannot load (here libxkbcommon-x11, hidden
/// behind an empty stub on LD_LIBRARY_PATH) is an error naming it and its package, exit 1,
/// never a panic.
#[test]
fn a_missing_window_library_is_an_error_not_a_panic() {
    let stubs = common::scratch_dir("viewer-stub-libs");
    std::fs::write(stubs.join("libxkbcommon-x11.so.0"), b"").unwrap();
    let run = Command::new(xvfb_run())
        .args(["-a", "-s", "-screen 0 640x480x24"])
        .arg(env!("CARGO_BIN_EXE_blinn"))
        .args(["view", "builtin:sphere", "--frames", "1"])
        .env("LD_LIBRARY_PATH", &stubs)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("running xvfb-run");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("libxkbcommon-x11.so.0 (Debian: libxkbcommon-x11-0)"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// Without a display (no DISPLAY, no WAYLAND_DISPLAY) `blinn view` says so and exits 1.
#[test]
fn no_display_is_an_error_not_a_panic() {
    let run = Command::new(env!("CARGO_BIN_EXE_blinn"))
        .args(["view", "builtin:sphere", "--frames", "1"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("running blinn");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("cannot open a window") && stderr.contains("DISPLAY"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
