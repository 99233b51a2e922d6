//! Solid textures in f64 (scene::solid has the patterns' definitions): the value t and its
//! gradient in object space at an object-space point, with the octaves faded at a footprint
//! as the shader's `--noise-aa clamp` does. What the GLSL patterns are judged against.

use super::noise::{noise_and_gradient, Octaves};
use crate::scene::solid::{SolidPattern, SolidTexture};
use glam::DVec3;

/// (t, dt/dp) at object-space point `p`; `footprint` is one pixel's extent in pattern units
/// (q = p scale), 0 for no fading.
pub fn pattern(solid: &SolidTexture, p: DVec3, footprint: f64) -> (f64, DVec3) {
    let s = f64::from(solid.scale);
    let q = p * s;
    let octaves =
        Octaves { count: solid.octaves, lacunarity: f64::from(solid.lacunarity), gain: f64::from(solid.gain) };
    let (f, a) = (f64::from(solid.frequency), f64::from(solid.amplitude));
    // (t, gradient in q), then the chain rule to p.
    let (t, g) = match solid.pattern {
        SolidPattern::Fbm => {
            let (n, g) = octaves.filtered(q, false, footprint);
            let t = 0.5 + 0.5 * n;
            if (0.0..=1.0).contains(&t) {
                (t, 0.5 * g)
            } else {
                (t.clamp(0.0, 1.0), DVec3::ZERO)
            }
        }
        SolidPattern::Marble => {
            let (turb, g) = octaves.filtered(q, true, footprint);
            let u = f * q.x + a * turb;
            (0.5 + 0.5 * u.sin(), 0.5 * u.cos() * (DVec3::X * f + g * a))
        }
        SolidPattern::Wood => {
            let (n, g) = octaves.filtered(q, false, footprint);
            let r = (q.x * q.x + q.z * q.z).sqrt();
            let radial = if r > 0.0 { DVec3::new(q.x, 0.0, q.z) / r } else { DVec3::ZERO };
            let ring = f * r + a * n;
            (ring - ring.floor(), radial * f + g * a)
        }
        SolidPattern::Granite => {
            let (turb, g) = octaves.filtered(q, true, footprint);
            let t = 2.0 * turb;
            if t < 1.0 {
                (t, 2.0 * g)
            } else {
                (1.0, DVec3::ZERO)
            }
        }
    };
    (t, g * s)
}

/// One octave of raw improved noise at q = p scale: what `--debug noise` shows.
pub fn raw_noise(solid: &SolidTexture, p: DVec3) -> f64 {
    noise_and_gradient(p * f64::from(solid.scale)).0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The analytic gradient against central differences. The patterns have kinks (wood's
    /// rings jump from 1 to 0, turbulence folds where a noise octave crosses 0, clamps cut
    /// flat), where a difference straddling one disagrees: at most 2% of the points may.
    #[test]
    fn gradients_match_central_differences_for_every_pattern() {
        let e = 1e-6;
        for pattern in SolidPattern::ALL {
            let solid = SolidTexture { scale: 1.7, ..SolidTexture::new(pattern) };
            let mut straddling = 0;
            for i in 0..200 {
                let k = f64::from(i);
                let p = DVec3::new((k * 0.37).sin() * 2.0, (k * 0.21).cos() * 1.5, k * 0.013 - 1.0);
                let (t, g) = pattern_value_and_gradient(&solid, p);
                assert!((0.0..=1.0).contains(&t), "{pattern:?} at {p}: {t}");
                let d = |axis: DVec3| {
                    (pattern_value_and_gradient(&solid, p + axis * e).0
                        - pattern_value_and_gradient(&solid, p - axis * e).0)
                        / (2.0 * e)
                };
                let numeric = DVec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z));
                if (numeric - g).length() > 1e-5 * (1.0 + g.length()) {
                    straddling += 1;
                }
            }
            assert!(straddling <= 4, "{pattern:?}: {straddling} of 200 gradients disagree");
        }
    }

    fn pattern_value_and_gradient(solid: &SolidTexture, p: DVec3) -> (f64, DVec3) {
        pattern(solid, p, 0.0)
    }

    #[test]
    fn a_footprint_past_every_octave_leaves_only_what_needs_no_noise() {
        let solid = SolidTexture::new(SolidPattern::Marble);
        let p = DVec3::new(0.3, 0.2, 0.1);
        // At a footprint of 1 pattern unit even the first octave is past Nyquist: marble is
        // then its plain sine.
        let (t, _) = pattern(&solid, p, 1.0);
        assert!((t - (0.5 + 0.5 * (4.0 * 0.3f64).sin())).abs() < 1e-12);
        assert_ne!(pattern(&solid, p, 0.0).0, t);
    }
}
