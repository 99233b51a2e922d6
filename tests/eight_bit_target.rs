//! The 8-bit sRGB colour target (`--hdr-format srgb8`, the default for a PNG whose frame
//! has nothing HDR after the forward pass): the same picture as the RGBA16F target written
//! to a PNG, to within the rounding of one code.

mod common;

use blinn::scene::texture::linear_to_srgb8;
use blinn::settings::{Settings, TargetFormat};

fn png_codes(scene: &blinn::scene::Scene, target_format: TargetFormat) -> Vec<u8> {
    let settings = Settings { width: 320, height: 180, target_format, ..Settings::default() };
    let frame = common::render(scene, &settings);
    frame.rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]].map(linear_to_srgb8)).collect()
}

#[test]
fn the_srgb8_target_gives_the_rgba16f_targets_png_to_one_code() {
    for name in ["default", "wgpu-skybox", "wgpu-mipmap", "shadows"] {
        let scene = blinn::scene::builtin::load(name).unwrap();
        assert!(Settings::default().eight_bit_suffices(&scene), "{name}");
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
    assert!(!Settings::default().eight_bit_suffices(&volume));
    let scene = blinn::scene::builtin::load("default").unwrap();
    for settings in [
        Settings { exposure: 1.0, ..Settings::default() },
        Settings { tonemap: blinn::settings::Tonemap::Aces, ..Settings::default() },
        Settings { spp: 4, ..Settings::default() },
        Settings { debug: blinn::settings::DebugView::Uv, ..Settings::default() },
    ] {
        assert!(!settings.eight_bit_suffices(&scene), "{settings:?}");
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
