//! Heckbert's elliptical weighted average (EWA) filter in f64, over a mip pyramid built here,
//! with the constants and rules that shaders/include/ewa.glsl states (Heckbert 1989,
//! "Fundamentals of Texture Mapping and Image Warping"; Greene & Heckbert 1986). Written from
//! the method, not from the shader: the ellipse's axes come from an explicit eigen-
//! decomposition, every texel of the bounding box is weighted, and coordinates are f64 and
//! i64 with no range reduction, so the shader's reductions and f32 shortcuts are checked too.
//! There is no cap on the taps here: if the shader's tap estimate were ever too low, its loops
//! would stop early and the difference would show in the comparison.

use crate::scene::texture::Wrap;
use glam::{DVec2, DVec4};
use std::f64::consts::PI;

/// The ellipse is the image of a screen-space circle of this radius, in pixels.
pub const EWA_RADIUS: f64 = 1.0;
/// Weight exp(-alpha q) - exp(-alpha) for q = d^T S^-1 d < 1: a Gaussian of standard
/// deviation 1 / sqrt(2 alpha) = 0.5 radius, truncated at the radius and shifted to 0 there.
pub const EWA_ALPHA: f64 = 2.0;
/// Largest major / minor semi-axis ratio; longer ellipses get a longer minor axis.
pub const EWA_MAX_ECCENTRICITY: f64 = 16.0;
/// Most texel fetches of one lookup (both levels' loops share MAX_EWA_TAPS - 2).
pub const MAX_EWA_TAPS: usize = 256;
/// Derivative components are clamped to this many level-0 texels (2^20).
pub const EWA_MAX_TEXELS: f64 = 1_048_576.0;
/// Squared minor semi-axis below which the footprint is a point.
pub const EWA_MIN_VARIANCE: f64 = 1e-30;
/// Total weight below which the nearest texel is used.
pub const EWA_MIN_WEIGHT: f64 = 1e-4;
/// Margin on the tap estimate of the two levels.
pub const EWA_TAP_MARGIN: f64 = 2.0;

/// One level: RGBA in [0, 1], row-major from the top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<DVec4>,
}

impl Level {
    pub fn texel(&self, x: usize, y: usize) -> DVec4 {
        self.texels[y * self.width + x]
    }

    /// Bilinear sample at continuous texel coordinates (texel centres at i + 0.5), clamped.
    fn bilinear(&self, x: f64, y: f64) -> DVec4 {
        let (fx, fy) = (x - 0.5, y - 0.5);
        let (x0, y0) = (fx.floor(), fy.floor());
        let (tx, ty) = (fx - x0, fy - y0);
        let cx = |i: f64| (i as i64).clamp(0, self.width as i64 - 1) as usize;
        let cy = |j: f64| (j as i64).clamp(0, self.height as i64 - 1) as usize;
        let (xa, xb, ya, yb) = (cx(x0), cx(x0 + 1.0), cy(y0), cy(y0 + 1.0));
        let top = self.texel(xa, ya) * (1.0 - tx) + self.texel(xb, ya) * tx;
        let bottom = self.texel(xa, yb) * (1.0 - tx) + self.texel(xb, yb) * tx;
        top * (1.0 - ty) + bottom * ty
    }

    /// The next level, max(1, size / 2) per axis: each texel is the bilinear sample of this
    /// level at its centre's position. That is a vkCmdBlitImage with a linear filter as the
    /// Vulkan specification defines it, and for an even size exactly the 2x2 box filter.
    fn downsampled(&self) -> Level {
        let (w, h) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let (sx, sy) = (self.width as f64 / w as f64, self.height as f64 / h as f64);
        let mut texels = Vec::with_capacity(w * h);
        for y in 0..h {
            for x in 0..w {
                texels.push(self.bilinear((x as f64 + 0.5) * sx, (y as f64 + 0.5) * sy));
            }
        }
        Level { width: w, height: h, texels }
    }
}

/// A full mip chain down to 1x1; level 0 first.
#[derive(Clone, Debug, PartialEq)]
pub struct Pyramid {
    pub levels: Vec<Level>,
}

impl Pyramid {
    /// From RGBA8 pixels taken as linear values (UNORM: byte / 255); the levels below are
    /// filtered in f64 (see `Level::downsampled`) and not rounded to 8 bits.
    pub fn from_rgba8(width: u32, height: u32, rgba8: &[u8]) -> Pyramid {
        let (w, h) = (width as usize, height as usize);
        assert!(w > 0 && h > 0 && rgba8.len() == w * h * 4, "{width}x{height} does not match {} bytes", rgba8.len());
        let texels = rgba8
            .chunks_exact(4)
            .map(|c| DVec4::new(c[0].into(), c[1].into(), c[2].into(), c[3].into()) / 255.0)
            .collect();
        let mut levels = vec![Level { width: w, height: h, texels }];
        while levels.last().is_some_and(|l| l.width > 1 || l.height > 1) {
            let next = levels[levels.len() - 1].downsampled();
            levels.push(next);
        }
        Pyramid { levels }
    }

    /// Given levels, for filtering exactly the texels a GPU stored (its blits need not be a
    /// box filter). Each level must be max(1, floor(size / 2)) of the one before, down to 1x1.
    pub fn from_levels(levels: Vec<Level>) -> Pyramid {
        assert!(!levels.is_empty(), "a pyramid needs level 0");
        for (k, pair) in levels.windows(2).enumerate() {
            let want = ((pair[0].width / 2).max(1), (pair[0].height / 2).max(1));
            assert_eq!((pair[1].width, pair[1].height), want, "level {} has the wrong size", k + 1);
        }
        let last = &levels[levels.len() - 1];
        assert_eq!((last.width, last.height), (1, 1), "the last level must be 1x1");
        for (k, l) in levels.iter().enumerate() {
            assert_eq!(l.texels.len(), l.width * l.height, "level {k} has the wrong number of texels");
        }
        Pyramid { levels }
    }
}

/// The reference's answer with what it did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EwaSample {
    pub color: DVec4,
    /// Texels visited (inside the ellipse, q < 1) plus single fetches, as the shader counts.
    pub taps: usize,
    /// The finer level filtered (the last level when only the 1x1 level is used).
    pub level: usize,
    /// Level position: `level` + the weight of the next coarser level.
    pub lod: f64,
}

/// The EWA-filtered colour at `uv` for screen-space derivatives `ddx`, `ddy` (normalized
/// texture coordinates, as for textureGrad), with the wrap modes of s and t.
pub fn ewa(pyramid: &Pyramid, uv: DVec2, ddx: DVec2, ddy: DVec2, wrap: [Wrap; 2]) -> DVec4 {
    ewa_detailed(pyramid, uv, ddx, ddy, wrap).color
}

/// An integer texel coordinate mapped into [0, n) by a wrap mode (Vulkan's definitions).
pub fn wrap_texel(i: i64, n: usize, wrap: Wrap) -> usize {
    let n = n as i64;
    let m = match wrap {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::MirroredRepeat => {
            let m = i.rem_euclid(2 * n);
            if m < n {
                m
            } else {
                2 * n - 1 - m
            }
        }
        Wrap::ClampToEdge => i.clamp(0, n - 1),
    };
    m as usize
}

/// A symmetric 2x2 matrix [[uu, uv], [uv, vv]].
#[derive(Clone, Copy, Debug)]
struct Sym {
    uu: f64,
    uv: f64,
    vv: f64,
}

impl Sym {
    fn det(self) -> f64 {
        self.uu * self.vv - self.uv * self.uv
    }
}

/// The ellipse's covariance at one level: D S0 D + I.
fn at_level(s0: Sym, scale: DVec2) -> Sym {
    Sym { uu: scale.x * scale.x * s0.uu + 1.0, uv: scale.x * scale.y * s0.uv, vv: scale.y * scale.y * s0.vv + 1.0 }
}

/// Upper bound on the texels the shader's row loop visits at one level.
fn tap_bound(s: Sym) -> f64 {
    let det = s.det();
    PI * det.sqrt() + 2.0 * (det / s.vv).sqrt() + 2.0 * s.vv.sqrt() + 1.0
}

fn derivative_texels(d: f64, size: f64) -> f64 {
    if d.is_nan() {
        0.0
    } else {
        (d * size).clamp(-EWA_MAX_TEXELS, EWA_MAX_TEXELS)
    }
}

/// Weighted average over one level's ellipse with covariance `s` (texels of this level),
/// centred at `uv`. Returns the colour and the texels counted.
fn filter_level(level: &Level, uv: DVec2, s: Sym, wrap: [Wrap; 2]) -> (DVec4, usize) {
    let reach = DVec2::new(s.uu.sqrt(), s.vv.sqrt());
    let centre = |x: f64, n: usize, reach: f64, wrap: Wrap| {
        let n = n as f64;
        match wrap {
            // Past the edge every tap reads the edge texel: moving the centre to just beyond
            // the ellipse's reach changes nothing, and keeps i64 texel coordinates in range.
            Wrap::ClampToEdge => (x * n).clamp(-reach - 2.0, n + reach + 2.0),
            // f64 and i64 hold |uv| * n exactly up to 2^40; beyond, reduce by the period (exact).
            Wrap::Repeat if x.abs() > 2f64.powi(40) => x.rem_euclid(1.0) * n,
            Wrap::MirroredRepeat if x.abs() > 2f64.powi(40) => x.rem_euclid(2.0) * n,
            _ => x * n,
        }
    };
    let c = DVec2::new(centre(uv.x, level.width, reach.x, wrap[0]), centre(uv.y, level.height, reach.y, wrap[1]));
    let det = s.det();
    let inverse = Sym { uu: s.vv / det, uv: -s.uv / det, vv: s.uu / det };
    let edge = (-EWA_ALPHA).exp();
    let (i0, i1) = ((c.x - reach.x - 1.0).floor() as i64, (c.x + reach.x + 1.0).ceil() as i64);
    let (j0, j1) = ((c.y - reach.y - 1.0).floor() as i64, (c.y + reach.y + 1.0).ceil() as i64);
    let mut sum = DVec4::ZERO;
    let mut total = 0.0;
    let mut taps = 0;
    for j in j0..=j1 {
        let dv = j as f64 + 0.5 - c.y;
        let y = wrap_texel(j, level.height, wrap[1]);
        for i in i0..=i1 {
            let du = i as f64 + 0.5 - c.x;
            let q = inverse.uu * du * du + 2.0 * inverse.uv * du * dv + inverse.vv * dv * dv;
            if q >= 1.0 {
                continue;
            }
            let w = (-EWA_ALPHA * q).exp() - edge;
            sum += level.texel(wrap_texel(i, level.width, wrap[0]), y) * w;
            total += w;
            taps += 1;
        }
    }
    if total < EWA_MIN_WEIGHT {
        let nearest = (
            wrap_texel(c.x.floor() as i64, level.width, wrap[0]),
            wrap_texel(c.y.floor() as i64, level.height, wrap[1]),
        );
        return (level.texel(nearest.0, nearest.1), taps + 1);
    }
    (sum / total, taps)
}

/// `ewa` with the tap count and the levels used.
pub fn ewa_detailed(pyramid: &Pyramid, uv: DVec2, ddx: DVec2, ddy: DVec2, wrap: [Wrap; 2]) -> EwaSample {
    let levels = &pyramid.levels;
    let last = levels.len() - 1;
    let coarsest = EwaSample { color: levels[last].texel(0, 0), taps: 1, level: last, lod: last as f64 };
    let size0 = DVec2::new(levels[0].width as f64, levels[0].height as f64);
    // Jacobian in level-0 texels: columns d(u, v)/dx and d(u, v)/dy.
    let jx = DVec2::new(derivative_texels(ddx.x, size0.x), derivative_texels(ddx.y, size0.y));
    let jy = DVec2::new(derivative_texels(ddy.x, size0.x), derivative_texels(ddy.y, size0.y));
    let r2 = EWA_RADIUS * EWA_RADIUS;
    let s0 = Sym {
        uu: r2 * (jx.x * jx.x + jy.x * jy.x),
        uv: r2 * (jx.x * jx.y + jy.x * jy.y),
        vv: r2 * (jx.y * jx.y + jy.y * jy.y),
    };
    // Principal axes: S0 = R(theta) diag(major, minor) R(theta)^T.
    let theta = 0.5 * (2.0 * s0.uv).atan2(s0.uu - s0.vv);
    let (sin, cos) = theta.sin_cos();
    let major = s0.uu * cos * cos + 2.0 * s0.uv * sin * cos + s0.vv * sin * sin;
    let minor = (s0.uu * sin * sin - 2.0 * s0.uv * sin * cos + s0.vv * cos * cos).max(0.0);
    let minor = minor.max(major / (EWA_MAX_ECCENTRICITY * EWA_MAX_ECCENTRICITY));
    let s0 = Sym {
        uu: major * cos * cos + minor * sin * sin,
        uv: (major - minor) * sin * cos,
        vv: major * sin * sin + minor * cos * cos,
    };
    let lod = (0.5 * minor.max(EWA_MIN_VARIANCE).log2()).max(0.0);
    if lod >= last as f64 {
        return coarsest;
    }
    let mut fine = lod.floor() as usize;
    let blend = lod - fine as f64;
    let scale = |k: usize| DVec2::new(levels[k].width as f64, levels[k].height as f64) / size0;
    loop {
        if fine >= last {
            return coarsest;
        }
        let need = tap_bound(at_level(s0, scale(fine)))
            + if fine + 1 < last { tap_bound(at_level(s0, scale(fine + 1))) } else { 0.0 };
        if need <= (MAX_EWA_TAPS - 2) as f64 - EWA_TAP_MARGIN {
            break;
        }
        fine += 1;
    }
    let uv = DVec2::new(if uv.x.is_finite() { uv.x } else { 0.0 }, if uv.y.is_finite() { uv.y } else { 0.0 });
    let (mut color, mut taps) = filter_level(&levels[fine], uv, at_level(s0, scale(fine)), wrap);
    if blend > 0.0 {
        let (coarse, more) = if fine + 1 >= last {
            (levels[last].texel(0, 0), 1)
        } else {
            filter_level(&levels[fine + 1], uv, at_level(s0, scale(fine + 1)), wrap)
        };
        color = color * (1.0 - blend) + coarse * blend;
        taps += more;
    }
    EwaSample { color, taps, level: fine, lod: fine as f64 + blend }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pyramid(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> Pyramid {
        let data: Vec<u8> = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).flat_map(|(x, y)| f(x, y)).collect();
        Pyramid::from_rgba8(w, h, &data)
    }

    #[test]
    fn power_of_two_levels_are_box_filtered() {
        let p = pyramid(4, 2, |x, y| [(x * 40 + y * 7) as u8, 0, 0, 255]);
        assert_eq!(p.levels.len(), 3);
        let box00 = (0.0 + 40.0 + 7.0 + 47.0) / 4.0 / 255.0;
        assert!((p.levels[1].texel(0, 0).x - box00).abs() < 1e-12);
        let mean = (0..4).flat_map(|x| (0..2).map(move |y| (x * 40 + y * 7) as f64)).sum::<f64>() / 8.0 / 255.0;
        assert!((p.levels[2].texel(0, 0).x - mean).abs() < 1e-12);
    }

    #[test]
    fn a_constant_texture_filters_to_itself() {
        let p = pyramid(16, 8, |_, _| [10, 20, 30, 40]);
        let want = DVec4::new(10.0, 20.0, 30.0, 40.0) / 255.0;
        let wraps = [[Wrap::Repeat, Wrap::MirroredRepeat], [Wrap::ClampToEdge, Wrap::Repeat]];
        for (ddx, ddy) in [
            (DVec2::ZERO, DVec2::ZERO),
            (DVec2::new(0.3, 0.1), DVec2::new(-0.01, 0.02)),
            (DVec2::new(1e9, 0.0), DVec2::ZERO),
        ] {
            for wrap in wraps {
                let got = ewa(&p, DVec2::new(-3.3, 7.9), ddx, ddy, wrap);
                assert!((got - want).abs().max_element() < 1e-12, "{ddx} {ddy}: {got}");
            }
        }
    }

    #[test]
    fn wrap_modes_follow_vulkan() {
        let mirrored: Vec<usize> = (-5..9).map(|i| wrap_texel(i, 3, Wrap::MirroredRepeat)).collect();
        assert_eq!(mirrored, [1, 2, 2, 1, 0, 0, 1, 2, 2, 1, 0, 0, 1, 2]);
        let repeat: Vec<usize> = (-4..4).map(|i| wrap_texel(i, 3, Wrap::Repeat)).collect();
        assert_eq!(repeat, [2, 0, 1, 2, 0, 1, 2, 0]);
        assert_eq!(wrap_texel(-7, 3, Wrap::ClampToEdge), 0);
        assert_eq!(wrap_texel(7, 3, Wrap::ClampToEdge), 2);
    }

    #[test]
    fn the_eccentricity_is_clamped() {
        // 1:64 along u: the minor semi-axis becomes 64 / 16 = 4 texels, lod 2.
        let p = pyramid(256, 256, |x, y| [(x ^ y) as u8, 0, 0, 255]);
        let s = ewa_detailed(
            &p,
            DVec2::splat(0.5),
            DVec2::new(64.0 / 256.0, 0.0),
            DVec2::new(0.0, 1.0 / 256.0),
            [Wrap::Repeat; 2],
        );
        assert!((s.lod - 2.0).abs() < 1e-9, "{s:?}");
        assert!(s.taps <= MAX_EWA_TAPS);
    }
}
