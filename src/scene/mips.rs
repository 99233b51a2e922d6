//! The CPU mip chain: the fallback for formats whose blits cannot filter linearly, and a
//! reference for the GPU's blit chain. Each level is a box filter of the level above, in
//! linear light for sRGB images (the notes' averaging is of light, not of encoded values).
//!
//! Level sizes follow Vulkan: level k is max(1, w >> k) x max(1, h >> k). When a side is
//! odd, a destination texel covers 2.5 or more source texels; the box then weighs the
//! partly covered texels by the fraction covered, so every source texel contributes
//! exactly its area and the level's mean equals the image's mean.

use super::srgb::SrgbThresholds;
use super::texture::{ImageData, MipLevel};

/// Every level after the base, down to 1x1. The base image itself is not repeated.
pub fn generate(image: &ImageData, srgb: bool) -> Vec<MipLevel> {
    let decode = decode_table(srgb);
    let linear =
        |p: &[u8; 4]| [decode[p[0] as usize], decode[p[1] as usize], decode[p[2] as usize], f32::from(p[3]) / 255.0];
    let base: &[[u8; 4]] = bytemuck::cast_slice(&image.rgba8);
    let table = SrgbThresholds::shared();
    let mut out = Vec::new();
    let (mut w, mut h) = (image.width, image.height);
    let mut level: Vec<[f32; 4]> = Vec::new();
    while w > 1 || h > 1 {
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        level = if !out.is_empty() {
            box_filter(&level, (w, h), (nw, nh))
        } else if halves(w, nw) && halves(h, nh) {
            // The first level straight from the 8-bit base, decoded as it is read: the same
            // values as decoding it first, without a linear copy four times its size.
            box_filter_halving(base, (w, h), (nw, nh), linear)
        } else {
            box_filter_weighted(&base.iter().map(linear).collect::<Vec<_>>(), (w, h), (nw, nh))
        };
        (w, h) = (nw, nh);
        let rgba8 = level.iter().flat_map(|p| encode(p, srgb, table)).collect();
        out.push(MipLevel { width: w, height: h, rgba8 });
    }
    out
}

fn decode_table(srgb: bool) -> [f32; 256] {
    if srgb {
        *super::srgb::srgb8_to_linear()
    } else {
        std::array::from_fn(|i| i as f32 / 255.0)
    }
}

fn encode(p: &[f32; 4], srgb: bool, table: &SrgbThresholds) -> [u8; 4] {
    let colour = |c: f32| if srgb { table.encode(c) } else { unorm8(c) };
    [colour(p[0]), colour(p[1]), colour(p[2]), unorm8(p[3])]
}

fn unorm8(c: f32) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// The weights of the source texels under destination texel `i` along one axis: the source
/// interval [i * src / dst, (i + 1) * src / dst), each texel weighted by its overlap.
pub(crate) fn axis_weights(i: u32, src: u32, dst: u32) -> Vec<(usize, f32)> {
    let scale = src as f64 / dst as f64;
    let (lo, hi) = (i as f64 * scale, (i + 1) as f64 * scale);
    let mut weights = Vec::with_capacity(3);
    let mut t = lo.floor() as u32;
    while (t as f64) < hi && t < src {
        let overlap = (hi.min(t as f64 + 1.0) - lo.max(t as f64)) / scale;
        if overlap > 0.0 {
            weights.push((t as usize, overlap as f32));
        }
        t += 1;
    }
    weights
}

fn box_filter(src: &[[f32; 4]], (sw, sh): (u32, u32), (dw, dh): (u32, u32)) -> Vec<[f32; 4]> {
    if halves(sw, dw) && halves(sh, dh) {
        return box_filter_halving(src, (sw, sh), (dw, dh), |p| *p);
    }
    box_filter_weighted(src, (sw, sh), (dw, dh))
}

/// Any sizes: each source texel weighted by its overlap (axis_weights).
fn box_filter_weighted(src: &[[f32; 4]], (sw, sh): (u32, u32), (dw, dh): (u32, u32)) -> Vec<[f32; 4]> {
    let columns: Vec<_> = (0..dw).map(|x| axis_weights(x, sw, dw)).collect();
    let mut out = Vec::with_capacity((dw * dh) as usize);
    for y in 0..dh {
        let rows = axis_weights(y, sh, dh);
        for column in &columns {
            let mut sum = [0.0f32; 4];
            for &(sy, wy) in &rows {
                for &(sx, wx) in column {
                    let p = src[sy * sw as usize + sx];
                    for c in 0..4 {
                        sum[c] += wx * wy * p[c];
                    }
                }
            }
            out.push(sum);
        }
    }
    out
}

/// Whether a side goes from `src` to `dst` texels by whole pairs (or stays 1), where every
/// weight of axis_weights is the same.
fn halves(src: u32, dst: u32) -> bool {
    src == 2 * dst || (src == 1 && dst == 1)
}

/// box_filter where both sides halve: each texel is the mean of its 2x2 (or 2x1, 1x2)
/// block, summed in box_filter's order with its weights, so the two give the same bits.
/// With it, the first level read straight from the 8-bit base and SrgbThresholds's bucket
/// lookup, builtin:wgpu-mipmap's 512x512 chain took 3.7-3.9 ms instead of 9-13 and its scene
/// upload 7.4-7.7 ms instead of 12.4-14.2 (`blinn render builtin:wgpu-mipmap --timings`,
/// four interleaved runs each).
/// `texel`: a source texel's linear RGBA.
fn box_filter_halving<T>(
    src: &[T],
    (sw, sh): (u32, u32),
    (dw, dh): (u32, u32),
    texel: impl Fn(&T) -> [f32; 4],
) -> Vec<[f32; 4]> {
    let (ax, ay) = ((sw / dw) as usize, (sh / dh) as usize);
    let weight = (1.0 / ax as f32) * (1.0 / ay as f32);
    let sw = sw as usize;
    let mut out = Vec::with_capacity((dw * dh) as usize);
    for y in 0..dh as usize {
        for x in 0..dw as usize {
            let mut sum = [0.0f32; 4];
            for sy in y * ay..(y + 1) * ay {
                for p in src[sy * sw + x * ax..sy * sw + (x + 1) * ax].iter().map(&texel) {
                    for c in 0..4 {
                        sum[c] += weight * p[c];
                    }
                }
            }
            out.push(sum);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(width: u32, height: u32, rgba8: Vec<u8>) -> ImageData {
        ImageData::new("t", width, height, rgba8)
    }

    #[test]
    fn level_sizes_follow_vulkan_down_to_one_by_one() {
        let levels = generate(&image(37, 4, vec![9; 37 * 4 * 4]), false);
        let sizes: Vec<_> = levels.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, [(18, 2), (9, 1), (4, 1), (2, 1), (1, 1)]);
        // A constant image stays constant at every level.
        assert!(levels.iter().all(|l| l.rgba8.iter().all(|&v| v == 9)));
        assert!(generate(&image(1, 1, vec![1, 2, 3, 4]), true).is_empty());
    }

    #[test]
    fn srgb_black_and_white_average_to_half_the_light() {
        // Half the light is sRGB 188 (0.5 linear), not the encoded midpoint 128.
        let levels = generate(&image(2, 1, vec![0, 0, 0, 255, 255, 255, 255, 255]), true);
        assert_eq!(levels[0].rgba8, [188, 188, 188, 255]);
        let levels = generate(&image(2, 1, vec![0, 0, 0, 0, 255, 255, 255, 255]), false);
        assert_eq!(levels[0].rgba8, [128, 128, 128, 128]);
    }

    #[test]
    fn odd_sides_weigh_every_source_texel_by_its_area() {
        // 3x1 -> 1x1: the plain mean of the three texels.
        let levels = generate(&image(3, 1, vec![0, 30, 90, 255, 30, 60, 120, 255, 60, 90, 150, 255]), false);
        assert_eq!(levels[0].rgba8, [30, 60, 120, 255]);
        // 5x1 -> 2x1: texel 2 is split between both halves.
        let row = [0u8, 100, 200, 100, 0];
        let levels = generate(&image(5, 1, row.iter().flat_map(|&v| [v, v, v, 255]).collect()), false);
        let left = (0.0 + 100.0 + 0.5 * 200.0) / 2.5;
        let right = (0.5 * 200.0 + 100.0 + 0.0) / 2.5;
        assert_eq!(levels[0].rgba8[0], (left as f32).round() as u8);
        assert_eq!(levels[0].rgba8[4], (right as f32).round() as u8);
    }

    #[test]
    fn the_halving_path_gives_the_weighted_paths_bits() {
        let mut seed = 12345u32;
        let mut next = || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1u32 << 24) as f32
        };
        for (src, dst) in [((8, 6), (4, 3)), ((2, 1), (1, 1)), ((1, 4), (1, 2)), ((16, 2), (8, 1))] {
            let texels: Vec<[f32; 4]> = (0..src.0 * src.1).map(|_| [next(), next(), next(), next()]).collect();
            assert!(halves(src.0, dst.0) && halves(src.1, dst.1));
            let fast = box_filter_halving(&texels, src, dst, |p| *p);
            let weighted = box_filter_weighted(&texels, src, dst);
            let bits = |v: &[[f32; 4]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&fast), bits(&weighted), "{src:?} -> {dst:?}");
        }
        assert!(!halves(5, 2) && !halves(3, 1));
    }

    #[test]
    fn weights_of_every_destination_texel_sum_to_one() {
        for (src, dst) in [(5, 2), (7, 3), (1000, 500), (13, 6), (1, 1)] {
            for i in 0..dst {
                let total: f32 = axis_weights(i, src, dst).iter().map(|w| w.1).sum();
                assert!((total - 1.0).abs() < 1e-5, "{src}->{dst} texel {i}: {total}");
            }
        }
    }
}
