//! The CPU mip chain (`--mips cpu`, and the fallback for formats without linear blits) gives
//! the same minified picture as the GPU's blit chain.

mod common;

use blinn::scene::builtin;
use blinn::settings::{FilterOverride, MipGeneration, Settings, TargetFormat};

/// builtin:checkerboard with its checker replaced by pseudo-random texels: a checker's levels
/// are exact averages of equal values, which any chain gets right.
fn noise_plane() -> blinn::scene::Scene {
    let mut scene = builtin::load("checkerboard").unwrap();
    let image = &mut scene.images[0];
    let mut state = 0x2545_f491u32;
    for v in image.rgba8.chunks_exact_mut(4) {
        for c in &mut v[..3] {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            *c = (state >> 24) as u8;
        }
    }
    scene
}

fn render(mips: MipGeneration) -> Vec<f32> {
    let scene = noise_plane();
    let settings = Settings {
        width: 160,
        height: 90,
        filter: Some(FilterOverride::Trilinear),
        mips,
        target_format: TargetFormat::Rgba32F,
        ..Settings::default()
    };
    common::render(&scene, &settings).rgba
}

/// The plane recedes through every level of its chain, so each CPU level is sampled.
/// Bound: lavapipe's linear blits round up by about half an 8-bit step per level (measured
/// in the texture tests), so the chains differ by up to a few steps deep down; the bound is
/// 4 steps per pixel and a mean under one step. Missing or misplaced levels (a wrong buffer
/// offset, a level left black) differ by tens of steps.
#[test]
fn cpu_mips_match_the_blit_chain_on_the_checkerboard() {
    let blit = render(MipGeneration::Blit);
    let cpu = render(MipGeneration::Cpu);
    let (mut worst, mut sum, mut n) = (0.0f32, 0.0f64, 0usize);
    for (a, b) in blit.chunks_exact(4).zip(cpu.chunks_exact(4)) {
        for c in 0..3 {
            // Compare in sRGB 8-bit steps, where the rounding happens.
            let d = (srgb(a[c]) - srgb(b[c])).abs() * 255.0;
            worst = worst.max(d);
            sum += f64::from(d);
            n += 1;
        }
    }
    let mean = sum / n as f64;
    println!("blit vs cpu mips: worst {worst:.2} steps, mean {mean:.3} steps");
    assert!(worst <= 4.0 && mean < 1.0, "blit vs cpu mips: worst {worst} steps, mean {mean} steps");
}

fn srgb(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}
