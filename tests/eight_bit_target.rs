//! The 8-bit sRGB colour target (`--hdr-format srgb8`, the default for a PNG whose frame
//! has nothing HDR after the forward pass): the same picture as the RGBA16F target written
//! to a PNG, to within the rounding of one code.

mod common;

use blinn::scene::srgb::linear_to_srgb8;
use blinn::settings::{Settings, TargetFormat};

/// Whether the plan of a frame that ends as 8-bit sRGB (a PNG) takes the 8-bit target under
/// `--hdr-format auto`.
fn plans_eight_bits(scene: &blinn::scene::Scene, settings: &Settings) -> bool {
    let mut settings = settings.clone();
    settings.derived.eight_bit_output = true;
    let plan = blinn::plan::FramePlan::build(scene, &settings, &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
    plan.colour == TargetFormat::Srgb8
}

fn png_codes(scene: &blinn::scene::Scene, target_format: TargetFormat) -> Vec<u8> {
    let settings = Settings { width: 320, height: 180, target_format, ..Settings::default() };
    let frame = common::render(scene, &settings);
    frame.rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]].map(linear_to_srgb8)).collect()
}

#[test]
fn the_srgb8_target_gives_the_rgba16f_targets_png_to_one_code() {
    for name in ["default", "wgpu-skybox", "wgpu-mipmap", "shadows"] {
        let scene = blinn::scene::builtin::load(name).unwrap();
        assert!(plans_eight_bits(&scene, &Settings::default()), "{name}");
        let (eight, half) = (png_codes(&scene, TargetFormat::Srgb8), png_codes(&scene, TargetFormat::Rgba16F));
        let worst = eight.iter().zip(&half).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
        let off = eight.iter().zip(&half).filter(|(a, b)| a != b).count();
        println!("builtin:{name}: {off} of {} codes differ, by at most {worst}", eight.len());
        // The two round once each: f16 then the encode, or the encode alone.
        assert!(worst <= 1, "builtin:{name}: codes differ by {worst}");
    }
}

#[test]
fn what_needs_hdr_keeps_a_float_target() {
    let volume = blinn::scene::builtin::load("volume").unwrap();
    assert!(!plans_eight_bits(&volume, &Settings::default()));
    // An EXR (a frame that does not end as 8 bits) keeps RGBA16F.
    let scene = blinn::scene::builtin::load("default").unwrap();
    let plan =
        blinn::plan::FramePlan::build(&scene, &Settings::default(), &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
    assert_eq!(plan.colour, TargetFormat::Rgba16F);
    for settings in [
        Settings { exposure: 1.0, ..Settings::default() },
        Settings { tonemap: blinn::settings::Tonemap::Aces, ..Settings::default() },
        Settings { spp: 4, ..Settings::default() },
        Settings { debug: blinn::settings::DebugView::Uv, ..Settings::default() },
    ] {
        assert!(!plans_eight_bits(&scene, &settings), "{settings:?}");
    }
    // The CLI's plan of a PNG render says which target it takes.
    let plan = |extra: &[&str]| {
        let run = common::blinn(&[&["plan", "builtin:default"], extra].concat());
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        String::from_utf8_lossy(&run.stdout).to_string()
    };
    assert!(plan(&[]).contains("RGBA8 sRGB"), "{}", plan(&[]));
    assert!(plan(&["--tonemap", "aces"]).contains("RGBA16F"));
    assert!(plan(&["--hdr-format", "rgba32f"]).contains("RGBA32F"));
}

/// An 8-bit frame keeps the target's bytes, and they are its pixels: encoding the decoded
/// frame gives them back exactly. `blinn render` writes a PNG from those bytes, and that PNG
/// matches one written from an RGBA16F target to one code.
#[test]
fn a_png_is_written_from_the_targets_own_bytes() {
    let scene = blinn::scene::builtin::load("wgpu-mipmap").unwrap();
    let settings = Settings { width: 96, height: 72, target_format: TargetFormat::Srgb8, ..Settings::default() };
    let frame = common::render(&scene, &settings);
    let bytes = frame.srgb8.as_ref().expect("an 8-bit frame keeps its bytes");
    let encoded: Vec<u8> = frame.rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]].map(linear_to_srgb8)).collect();
    let rgb: Vec<u8> = bytes.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
    assert_eq!(rgb, encoded);
    let half = Settings { target_format: TargetFormat::Rgba16F, ..settings };
    assert!(common::render(&scene, &half).srgb8.is_none(), "a float target has no bytes to keep");

    let dir = common::scratch_dir("eight-bit-png");
    let write = |name: &str, format: &str| {
        let path = dir.join(name);
        let p = path.to_str().unwrap();
        let run = common::blinn(&[
            "render",
            "builtin:wgpu-mipmap",
            "--width",
            "96",
            "--height",
            "72",
            "--hdr-format",
            format,
            "-o",
            p,
        ]);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        image::open(&path).unwrap().into_rgb8().into_raw()
    };
    let (direct, float) = (write("srgb8.png", "srgb8"), write("rgba16f.png", "rgba16f"));
    assert_eq!(direct, rgb, "the PNG holds the target's bytes");
    assert!(direct.iter().zip(&float).all(|(a, b)| a.abs_diff(*b) <= 1));
}
