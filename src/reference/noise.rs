//! Ken Perlin's improved noise (SIGGRAPH 2002, "Improving Noise") in f64, as
//! `../shared/reference/perlin-improved-noise.md` specifies it: the 256-entry permutation
//! table doubled, the quintic fade 6t^5 - 15t^4 + 10t^3, and twelve gradients (the edges of a
//! cube, chosen by the low four bits of the hash; four of the sixteen codes repeat). The
//! operations run in the published order, so the published values come out to the last digit.
//! Also the analytic gradient (for bump mapping by the noise), fBm and turbulence. The GLSL
//! version is shaders/include/noise.glsl.

use glam::DVec3;

pub use crate::scene::noise_table::PERMUTATION;

/// The doubled table: p[i] for i in 0..512, so that p[a + 1] with a up to 510 needs no wrap.
fn p(i: usize) -> usize {
    usize::from(PERMUTATION[i & 255])
}

/// 6t^5 - 15t^4 + 10t^3, in the published order of operations.
pub fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

/// d fade / dt = 30 t^2 (t - 1)^2.
fn fade_derivative(t: f64) -> f64 {
    30.0 * t * t * (t - 1.0) * (t - 1.0)
}

fn lerp(t: f64, a: f64, b: f64) -> f64 {
    a + t * (b - a)
}

/// The gradient the low four bits of `hash` pick: one of the twelve cube edges (1, 1, 0)
/// and its sign and axis permutations; codes 12 to 15 repeat (1, 1, 0), (-1, 1, 0),
/// (0, -1, 1) and (0, -1, -1).
pub fn gradient(hash: usize) -> DVec3 {
    let h = hash & 15;
    // The published grad(): u is x for h < 8, else y; v is y for h < 4, x for 12 and 14,
    // else z; bit 0 negates u and bit 1 negates v.
    let (u, v) = match h {
        0..=3 => (DVec3::X, DVec3::Y),
        4..=7 => (DVec3::X, DVec3::Z),
        12 | 14 => (DVec3::Y, DVec3::X),
        _ => (DVec3::Y, DVec3::Z),
    };
    let su = if h & 1 == 0 { 1.0 } else { -1.0 };
    let sv = if h & 2 == 0 { 1.0 } else { -1.0 };
    u * su + v * sv
}

/// grad(hash, x, y, z) of the published code: the gradient's dot product with the offset,
/// summed in its order (u term, then v term).
fn grad(hash: usize, x: f64, y: f64, z: f64) -> f64 {
    let h = hash & 15;
    let u = if h < 8 { x } else { y };
    let v = if h < 4 {
        y
    } else if h == 12 || h == 14 {
        x
    } else {
        z
    };
    (if h & 1 == 0 { u } else { -u }) + (if h & 2 == 0 { v } else { -v })
}

/// The hashes of the cell's eight corners, in the order (x, y, z) bits 000, 100, 010, 110,
/// 001, 101, 011, 111. `cell` is the lattice cell's integer corner, any value: only its low
/// eight bits matter.
fn corner_hashes(cell: [i64; 3]) -> [usize; 8] {
    let [x, y, z] = cell.map(|c| (c & 255) as usize);
    let a = p(x) + y;
    let aa = p(a) + z;
    let ab = p(a + 1) + z;
    let b = p(x + 1) + y;
    let ba = p(b) + z;
    let bb = p(b + 1) + z;
    [p(aa), p(ba), p(ab), p(bb), p(aa + 1), p(ba + 1), p(ab + 1), p(bb + 1)]
}

/// Improved noise at (x, y, z): in [-1, 1], 0 at every lattice point.
pub fn noise(x: f64, y: f64, z: f64) -> f64 {
    let (fx, fy, fz) = (x.floor(), y.floor(), z.floor());
    noise_in_cell([fx as i64, fy as i64, fz as i64], DVec3::new(x - fx, y - fy, z - fz))
}

/// Noise in the cell with integer corner `cell` at fraction `f` (each in [0, 1]): what noise()
/// computes after its floor. Callers with coordinates too large for their fraction (float32
/// past 2^23) split them themselves, in integers.
pub fn noise_in_cell(cell: [i64; 3], f: DVec3) -> f64 {
    let h = corner_hashes(cell);
    let (x, y, z) = (f.x, f.y, f.z);
    let (u, v, w) = (fade(x), fade(y), fade(z));
    lerp(
        w,
        lerp(
            v,
            lerp(u, grad(h[0], x, y, z), grad(h[1], x - 1.0, y, z)),
            lerp(u, grad(h[2], x, y - 1.0, z), grad(h[3], x - 1.0, y - 1.0, z)),
        ),
        lerp(
            v,
            lerp(u, grad(h[4], x, y, z - 1.0), grad(h[5], x - 1.0, y, z - 1.0)),
            lerp(u, grad(h[6], x, y - 1.0, z - 1.0), grad(h[7], x - 1.0, y - 1.0, z - 1.0)),
        ),
    )
}

/// Noise and its exact gradient (the derivative of the blend of the eight corner planes,
/// fades included) at p.
pub fn noise_and_gradient(p: DVec3) -> (f64, DVec3) {
    let c = p.floor();
    let h = corner_hashes([c.x as i64, c.y as i64, c.z as i64]);
    let f = p - c;
    let fade3 = DVec3::new(fade(f.x), fade(f.y), fade(f.z));
    let dfade = DVec3::new(fade_derivative(f.x), fade_derivative(f.y), fade_derivative(f.z));
    // Each corner contributes the plane g . (f - corner): value and gradient g.
    let corner = |i: usize| {
        let offset = DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64);
        let g = gradient(h[i]);
        (g.dot(f - offset), g)
    };
    // lerp(t, a, b) = a + t (b - a), with t depending on one axis: the product rule.
    let mix = |axis: usize, (a, da): (f64, DVec3), (b, db): (f64, DVec3)| {
        let t = fade3[axis];
        let mut d = da + (db - da) * t;
        d[axis] += (b - a) * dfade[axis];
        (a + t * (b - a), d)
    };
    let x00 = mix(0, corner(0), corner(1));
    let x10 = mix(0, corner(2), corner(3));
    let x01 = mix(0, corner(4), corner(5));
    let x11 = mix(0, corner(6), corner(7));
    mix(2, mix(1, x00, x10), mix(1, x01, x11))
}

/// How much of an octave is kept when one pixel spans `cycles` of its lattice cells: all of
/// it up to a quarter cell, none from half a cell (its Nyquist limit: the noise varies over
/// about a cell), linearly between.
pub fn octave_fade(cycles: f64) -> f64 {
    (2.0 - 4.0 * cycles).clamp(0.0, 1.0)
}

/// Fractal sums of octaves: octave i is noise at p lacunarity^i, weighted gain^i.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Octaves {
    pub count: u32,
    pub lacunarity: f64,
    pub gain: f64,
}

impl Octaves {
    fn sum(&self, p: DVec3, each: impl Fn(f64) -> f64) -> f64 {
        let (mut total, mut frequency, mut weight) = (0.0, 1.0, 1.0);
        for _ in 0..self.count {
            let q = p * frequency;
            total += weight * each(noise(q.x, q.y, q.z));
            frequency *= self.lacunarity;
            weight *= self.gain;
        }
        total
    }

    /// fBm or turbulence with its gradient: octave i adds gain^i lacunarity^i times the
    /// noise's gradient at its point (times the noise's sign for turbulence).
    pub fn with_gradient(&self, p: DVec3, turbulence: bool) -> (f64, DVec3) {
        self.filtered(p, turbulence, 0.0)
    }

    /// with_gradient with each octave faded by octave_fade at the pixel footprint
    /// `footprint` (in units of p; 0 keeps every octave).
    pub fn filtered(&self, p: DVec3, turbulence: bool, footprint: f64) -> (f64, DVec3) {
        let (mut total, mut gradient) = (0.0, DVec3::ZERO);
        let (mut frequency, mut weight) = (1.0, 1.0);
        for _ in 0..self.count {
            let (mut n, mut g) = noise_and_gradient(p * frequency);
            if turbulence && n < 0.0 {
                (n, g) = (-n, -g);
            }
            let w = weight * octave_fade(frequency * footprint);
            total += w * n;
            gradient += g * (w * frequency);
            frequency *= self.lacunarity;
            weight *= self.gain;
        }
        (total, gradient)
    }

    /// fBm: the plain sum.
    pub fn fbm(&self, p: DVec3) -> f64 {
        self.sum(p, |n| n)
    }

    /// Turbulence: the sum of |noise|.
    pub fn turbulence(&self, p: DVec3) -> f64 {
        self.sum(p, f64::abs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    // 3.14 is the published input, not an approximation of pi.
    #[allow(clippy::approx_constant)]
    fn the_published_values_to_the_last_digit() {
        assert_eq!(noise(3.14, 42.0, 7.0), 0.13691995878400012);
        assert_eq!(noise(-4.2, 10.0, 6.0), 0.14208000000000043);
        assert_eq!(noise(0.5, 0.5, 0.5), -0.25);
        assert_eq!(fade(0.75), 0.896484375);
    }

    #[test]
    fn noise_is_zero_at_every_lattice_point() {
        for x in -20..20 {
            for y in [-300, -1, 0, 7, 255, 256, 1000] {
                for z in [-5, 0, 3, 100_000] {
                    assert_eq!(noise(f64::from(x), f64::from(y), f64::from(z)), 0.0, "({x}, {y}, {z})");
                }
            }
        }
    }

    #[test]
    fn the_permutation_is_one_of_0_to_255() {
        let mut seen = [false; 256];
        for &v in &PERMUTATION {
            seen[usize::from(v)] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }

    #[test]
    fn the_twelve_gradients_agree_with_grad() {
        for h in 0..16 {
            let g = gradient(h);
            assert_eq!(g.length_squared(), 2.0, "{h}");
            let (x, y, z) = (0.3, -0.7, 0.45);
            assert!((grad(h, x, y, z) - g.dot(DVec3::new(x, y, z))).abs() < 1e-15, "{h}");
        }
        let distinct: std::collections::BTreeSet<[i8; 3]> =
            (0..16).map(|h| gradient(h).to_array().map(|c| c as i8)).collect();
        assert_eq!(distinct.len(), 12);
    }

    #[test]
    fn the_analytic_gradient_matches_central_differences() {
        let e = 1e-6;
        for i in 0..500 {
            let t = f64::from(i);
            let p = DVec3::new((t * 0.618).sin() * 9.0, (t * 0.331).cos() * 7.0 + 0.13, t * 0.071 - 17.0);
            let (n, g) = noise_and_gradient(p);
            assert_eq!(n, noise(p.x, p.y, p.z));
            let numeric = DVec3::new(
                noise(p.x + e, p.y, p.z) - noise(p.x - e, p.y, p.z),
                noise(p.x, p.y + e, p.z) - noise(p.x, p.y - e, p.z),
                noise(p.x, p.y, p.z + e) - noise(p.x, p.y, p.z - e),
            ) / (2.0 * e);
            assert!((g - numeric).length() < 1e-7, "{p}: {g} against {numeric}");
        }
    }

    #[test]
    fn fbm_and_turbulence_sum_weighted_octaves() {
        let p = DVec3::new(1.3, -2.7, 0.4);
        let o = Octaves { count: 3, lacunarity: 2.0, gain: 0.5 };
        let n = |s: f64| noise(p.x * s, p.y * s, p.z * s);
        assert_eq!(o.fbm(p), n(1.0) + 0.5 * n(2.0) + 0.25 * n(4.0));
        assert_eq!(o.turbulence(p), n(1.0).abs() + 0.5 * n(2.0).abs() + 0.25 * n(4.0).abs());
        assert_eq!(Octaves { count: 0, ..o }.fbm(p), 0.0);
    }
}
