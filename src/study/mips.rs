//! `blinn study mips`: the texture mip chain built on the GPU by successive linear blits
//! (`--mips blit`) against the CPU's box filter (`--mips cpu`), on sRGB noise textures (a
//! checker's levels are averages of equal values, which any chain gets right) of a
//! power-of-two size and of one whose levels have odd sides. Every level below the base is
//! read back and compared with the f64 box filter of the base itself (area-weighted in linear
//! light, each level texel the mean of exactly the base texels under it), in 8-bit sRGB steps;
//! the truth rounded to 8 bits is a row too, the floor that any 8-bit chain stands on.
//!
//! Time: the chain's build. For blit that is GPU time (the texture's upload and its blits, by
//! timestamps); for cpu, the CPU time of the box filter plus the GPU time of uploading every
//! level. The frame itself does not depend on where the chain was made.

use super::report::{Column, PlotSpec, Row, Table};
use super::timing;
use crate::error::{Error, Result};
use crate::gpu::readback::Readback;
use crate::gpu::Context;
use crate::renderer::Renderer;
use crate::scene::texture::ImageData;
use crate::scene::{builtin, mips, Scene};
use crate::settings::{Derived, FilterOverride, MipGeneration, Settings};
use std::time::Instant;

/// Texture sizes: the 512² chain, and one whose levels have odd sides (300x200 gives
/// 75x50, then 37x25), where a blit's bilinear tap no longer covers its texels' footprint.
pub const SIZES: [(u32, u32); 2] = [(512, 512), (300, 200)];

/// Renderers built (blit) or chains computed (cpu) per row; the median is reported.
const RUNS: usize = 5;

/// An opaque sRGB image of pseudo-random texels (a fixed linear congruential sequence).
pub fn noise_image(width: u32, height: u32) -> ImageData {
    let mut state = 0x2545_f491u32;
    let mut rgba8 = vec![255u8; width as usize * height as usize * 4];
    for texel in rgba8.chunks_exact_mut(4) {
        for c in &mut texel[..3] {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            *c = (state >> 24) as u8;
        }
    }
    ImageData::new("noise", width, height, rgba8)
}

/// builtin:checkerboard's receding plane with its texture replaced by `image`: the plane
/// minifies the texture, so the plan gives it a full chain.
fn noise_plane(image: ImageData) -> Scene {
    let mut scene = builtin::checkerboard_scene();
    scene.images[0] = image;
    scene
}

/// The f64 truth of level `level`: every texel the area-weighted mean, in linear light, of
/// the base texels under it, then sRGB-encoded as a fraction of 255 steps (not rounded).
pub fn truth_level(image: &ImageData, level: u32) -> (u32, u32, Vec<[f64; 3]>) {
    let (w, h) = ((image.width >> level).max(1), (image.height >> level).max(1));
    let linear: Vec<[f64; 3]> =
        image.rgba8.chunks_exact(4).map(|t| [0, 1, 2].map(|k| srgb_to_linear(f64::from(t[k]) / 255.0))).collect();
    let columns: Vec<_> = (0..w).map(|x| axis_weights(x, image.width, w)).collect();
    let rows: Vec<_> = (0..h).map(|y| axis_weights(y, image.height, h)).collect();
    let mut out = Vec::with_capacity((w * h) as usize);
    for row in &rows {
        for column in &columns {
            let mut sum = [0.0; 3];
            for &(sy, wy) in row {
                for &(sx, wx) in column {
                    let t = linear[sy * image.width as usize + sx];
                    for k in 0..3 {
                        sum[k] += t[k] * wx * wy;
                    }
                }
            }
            out.push(sum.map(|c| 255.0 * linear_to_srgb(c)));
        }
    }
    (w, h, out)
}

/// The base texels under destination texel `i` of `dst` along an axis of `src`, each with the
/// fraction of the destination texel it covers (the weights sum to 1).
fn axis_weights(i: u32, src: u32, dst: u32) -> Vec<(usize, f64)> {
    let scale = f64::from(src) / f64::from(dst);
    let (lo, hi) = (f64::from(i) * scale, f64::from(i + 1) * scale);
    (lo.floor() as u32..(hi.ceil() as u32).min(src))
        .map(|t| (t as usize, (hi.min(f64::from(t) + 1.0) - lo.max(f64::from(t))) / scale))
        .filter(|&(_, w)| w > 0.0)
        .collect()
}

fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_to_srgb(c: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Errors of a chain's levels 1.. (RGBA8, sRGB) against the truth, in 8-bit steps: the RMSE
/// of level 1, the mean over the levels of each level's RMSE (so the small levels count as
/// much as the large), and the largest error of any texel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainErrors {
    pub level1_rmse: f64,
    pub mean_level_rmse: f64,
    pub max: f64,
}

pub fn chain_errors(levels: &[Vec<u8>], truth: &[Vec<[f64; 3]>]) -> ChainErrors {
    let mut rmses = Vec::new();
    let mut max = 0.0f64;
    for (got, want) in levels.iter().zip(truth) {
        let mut sum = 0.0;
        for (texel, t) in got.chunks_exact(4).zip(want) {
            for k in 0..3 {
                let d = f64::from(texel[k]) - t[k];
                sum += d * d;
                max = max.max(d.abs());
            }
        }
        rmses.push((sum / (3 * want.len().max(1)) as f64).sqrt());
    }
    let mean = rmses.iter().sum::<f64>() / rmses.len().max(1) as f64;
    ChainErrors { level1_rmse: rmses.first().copied().unwrap_or(f64::NAN), mean_level_rmse: mean, max }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The levels below the base of the scene's one texture as the renderer holds them, and the
/// GPU time of its upload and blits.
fn gpu_chain(ctx: &Context, scene: &Scene, mips: MipGeneration) -> Result<(Vec<Vec<u8>>, f64)> {
    let settings = Settings {
        width: 64,
        height: 36,
        filter: Some(FilterOverride::Trilinear),
        mips,
        // Every texture gets its whole chain, whatever the camera minifies.
        derived: Derived { free_camera: true, ..Derived::default() },
        ..Settings::default()
    };
    let renderer = Renderer::new(ctx, scene, &settings)?;
    let gpu_ms = renderer.setup.textures_gpu_ms.unwrap_or(f64::NAN);
    let texture = renderer.texture_images().first().ok_or_else(|| Error::Unsupported("no texture".into()))?;
    let mut levels = Vec::new();
    for level in 1..texture.mip_levels() {
        levels.push(Readback::read_level_now(ctx, texture, level)?.rgba8()?);
    }
    Ok((levels, gpu_ms))
}

fn row(label: String, errors: ChainErrors, gpu_ms: f64, cpu_ms: f64) -> Row {
    Row { label, values: vec![gpu_ms, cpu_ms, gpu_ms + cpu_ms, errors.level1_rmse, errors.mean_level_rmse, errors.max] }
}

pub fn study(ctx: &Context) -> Result<Table> {
    let mut rows = Vec::new();
    for (w, h) in SIZES {
        let image = noise_image(w, h);
        let size = format!("{w}x{h}");
        timing::step(&format!("mips {size}: f64 truth"));
        let levels = crate::gpu::image::mip_count(w, h);
        let truth: Vec<Vec<[f64; 3]>> = (1..levels).map(|l| truth_level(&image, l).2).collect();
        let rounded: Vec<Vec<u8>> = truth
            .iter()
            .map(|level| {
                level.iter().flat_map(|t| [0, 1, 2].map(|k| t[k].round() as u8).into_iter().chain([255])).collect()
            })
            .collect();
        rows.push(row(format!("rounded truth {size}"), chain_errors(&rounded, &truth), f64::NAN, f64::NAN));
        let scene = noise_plane(image.clone());
        for mips in [MipGeneration::Blit, MipGeneration::Cpu] {
            let label = format!("{mips} {size}");
            let (mut gpu, mut cpu, mut chain) = (Vec::new(), Vec::new(), Vec::new());
            for run in 0..RUNS {
                timing::step(&format!("{label}: run {}/{RUNS}", run + 1));
                let (levels, gpu_ms) = gpu_chain(ctx, &scene, mips)?;
                gpu.push(gpu_ms);
                chain = levels;
                // The CPU's share: the box filter the renderer runs for --mips cpu.
                if mips == MipGeneration::Cpu {
                    let start = Instant::now();
                    std::hint::black_box(mips::generate(&image, true));
                    cpu.push(start.elapsed().as_secs_f64() * 1e3);
                }
            }
            let cpu_ms = if cpu.is_empty() { 0.0 } else { median(cpu) };
            rows.push(row(label, chain_errors(&chain, &truth), median(gpu), cpu_ms));
        }
    }
    timing::progress_done();
    let column = |name: &str, unit: &str| Column { name: name.into(), unit: unit.into() };
    Ok(Table {
        title: "Mip chains (--mips blit|cpu) of sRGB noise, against the f64 box filter of the base".into(),
        columns: vec![
            column("GPU time", "ms"),
            column("CPU time", "ms"),
            column("chain time", "ms"),
            column("level 1 RMSE", "8-bit steps"),
            column("mean level RMSE", "8-bit steps"),
            column("max error", "8-bit steps"),
        ],
        rows,
    })
}

/// Against the chain's whole build time, GPU and CPU: the frame's GPU time is the same for
/// both.
pub fn plot() -> PlotSpec {
    PlotSpec {
        x_column: 2,
        y_column: 4,
        log_x: true,
        log_y: true,
        title: "Mip chains: mean level RMSE against the chain's build time (GPU + CPU)".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_truth_of_a_flat_image_is_flat_and_of_every_level() {
        let mut image = noise_image(6, 3);
        image.rgba8.chunks_exact_mut(4).for_each(|t| t.copy_from_slice(&[200, 100, 50, 255]));
        for level in 1..3 {
            let (w, h, texels) = truth_level(&image, level);
            assert_eq!((w, h), ((6 >> level).max(1), (3 >> level).max(1)));
            for t in texels {
                for (k, want) in [200.0, 100.0, 50.0].iter().enumerate() {
                    assert!((t[k] - want).abs() < 1e-6, "level {level}: {t:?}");
                }
            }
        }
    }

    #[test]
    fn odd_sides_weigh_partly_covered_texels_by_their_share() {
        // 3 texels onto 1: each a third.
        let w = axis_weights(0, 3, 1);
        assert_eq!(w.len(), 3);
        assert!(w.iter().all(|&(_, f)| (f - 1.0 / 3.0).abs() < 1e-12), "{w:?}");
        // 5 onto 2: the middle texel is split between the two.
        let left = axis_weights(0, 5, 2);
        assert_eq!(left.iter().map(|&(t, _)| t).collect::<Vec<_>>(), [0, 1, 2]);
        assert!((left[2].1 - 0.2).abs() < 1e-12, "{left:?}");
    }

    /// The CPU's successive box filters, kept in f32 between levels, are the true box
    /// filter when every side halves exactly: each level within rounding (half a step, and
    /// 0.29 RMS for uniform rounding). At odd sides they are not: a level-2 texel split by a
    /// level-3 texel is spread evenly over its four base texels, two of them outside the
    /// level-3 texel (measured: 3 steps RMS, 18 at worst, at 37x25 from 300x200; printed).
    #[test]
    fn the_cpu_chain_is_the_box_filter_at_powers_of_two() {
        for (w, h) in [(64, 64), (300, 200)] {
            let image = noise_image(w, h);
            let truth: Vec<_> = (1..crate::gpu::image::mip_count(w, h)).map(|l| truth_level(&image, l).2).collect();
            let cpu: Vec<Vec<u8>> = mips::generate(&image, true).into_iter().map(|l| l.rgba8).collect();
            let e = chain_errors(&cpu, &truth);
            println!("{w}x{h}: {e:?}");
            if w == 64 {
                assert!(e.max < 0.51 && e.mean_level_rmse < 0.35, "{w}x{h}: {e:?}");
            } else {
                assert!(e.max > 1.0, "odd sides: {e:?}");
            }
        }
    }
}
