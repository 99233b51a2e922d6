//! Blinn-Phong in f64 with the same edge-case rules as shaders/include/blinn_phong.glsl:
//! zero-length vectors normalise to zero, n.l <= 0 adds nothing, |v+l|^2 <= 1e-8 has no
//! specular, p = 0 gives a specular factor of 1, r^2 is clamped below at 1e-8.

use crate::scene::{Light, LightKind, Material};
use glam::DVec3;

pub const R2_MIN: f64 = 1e-8;
pub const HALF_VECTOR_EPS2: f64 = 1e-8;

/// Blinn-Phong coefficients in f64.
#[derive(Clone, Copy, Debug)]
pub struct RefMaterial {
    pub ka: DVec3,
    pub kd: DVec3,
    pub ks: DVec3,
    pub p: f64,
}

impl From<&Material> for RefMaterial {
    fn from(m: &Material) -> Self {
        RefMaterial { ka: m.ka.as_dvec3(), kd: m.kd.as_dvec3(), ks: m.ks.as_dvec3(), p: f64::from(m.shininess) }
    }
}

#[derive(Clone, Copy, Debug)]
pub enum RefLight {
    /// Position and I.
    Point(DVec3, DVec3),
    /// Unit direction the light travels, and I.
    Directional(DVec3, DVec3),
}

impl From<&Light> for RefLight {
    fn from(l: &Light) -> Self {
        let i = l.color.as_dvec3() * f64::from(l.intensity);
        match l.kind {
            LightKind::Point { position } => RefLight::Point(position.as_dvec3(), i),
            LightKind::Directional { direction } => RefLight::Directional(direction.as_dvec3(), i),
        }
    }
}

pub fn safe_normalize(x: DVec3) -> DVec3 {
    let len2 = x.length_squared();
    if len2 > 1e-30 {
        x / len2.sqrt()
    } else {
        DVec3::ZERO
    }
}

/// Unit direction toward the light and I/r^2 at `p`.
pub fn incidence(light: &RefLight, p: DVec3) -> (DVec3, DVec3) {
    match *light {
        RefLight::Directional(dir, i) => (safe_normalize(-dir), i),
        RefLight::Point(pos, i) => {
            let d = pos - p;
            (safe_normalize(d), i / d.length_squared().max(R2_MIN))
        }
    }
}

/// One light's diffuse + specular at a point: n, v, l unit (or zero).
pub fn light_term(n: DVec3, v: DVec3, l: DVec3, irradiance: DVec3, m: &RefMaterial) -> DVec3 {
    let n_dot_l = n.dot(l);
    if n_dot_l <= 0.0 {
        return DVec3::ZERO;
    }
    let diffuse = m.kd * irradiance * n_dot_l;
    let s = v + l;
    let len2 = s.length_squared();
    let spec = if len2 <= HALF_VECTOR_EPS2 {
        0.0
    } else if m.p == 0.0 {
        1.0
    } else {
        n.dot(s / len2.sqrt()).max(0.0).powf(m.p)
    };
    diffuse + m.ks * irradiance * spec
}

/// L = ka*Ia + sum over lights at point `p` with normal `n`, seen from `eye`.
pub fn shade(p: DVec3, n: DVec3, eye: DVec3, m: &RefMaterial, ambient: DVec3, lights: &[RefLight]) -> DVec3 {
    let n = safe_normalize(n);
    let v = safe_normalize(eye - p);
    lights.iter().fold(m.ka * ambient, |sum, light| {
        let (l, irradiance) = incidence(light, p);
        sum + light_term(n, v, l, irradiance, m)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mat(p: f64) -> RefMaterial {
        RefMaterial { ka: DVec3::splat(0.1), kd: DVec3::splat(0.5), ks: DVec3::splat(0.25), p }
    }

    #[test]
    fn head_on_light_and_eye_give_diffuse_plus_full_specular() {
        // Light and eye straight above the point: n.l = n.h = 1, I/r^2 = 4/4 = 1.
        let lights = [RefLight::Point(DVec3::new(0.0, 2.0, 0.0), DVec3::splat(4.0))];
        let l = shade(DVec3::ZERO, DVec3::Y, DVec3::new(0.0, 5.0, 0.0), &mat(32.0), DVec3::ONE, &lights);
        assert!((l - DVec3::splat(0.1 + 0.5 + 0.25)).length() < 1e-12, "{l}");
    }

    #[test]
    fn light_behind_the_surface_adds_nothing() {
        let lights = [RefLight::Point(DVec3::new(0.0, -2.0, 0.0), DVec3::splat(4.0))];
        let l = shade(DVec3::ZERO, DVec3::Y, DVec3::new(0.0, -5.0, 0.0), &mat(32.0), DVec3::ZERO, &lights);
        assert_eq!(l, DVec3::ZERO);
    }

    #[test]
    fn zero_shininess_gives_a_specular_factor_of_one() {
        let m = mat(0.0);
        // n.h < 0 would make max(0, n.h)^0 ambiguous; the rule says 1 wherever n.l > 0.
        let n = DVec3::Y;
        let l = DVec3::new(1.0, 0.01, 0.0).normalize();
        let v = DVec3::new(-1.0, -0.5, 0.0).normalize();
        let t = light_term(n, v, l, DVec3::ONE, &m);
        assert!((t - (m.kd * n.dot(l) + m.ks)).length() < 1e-12);
    }

    #[test]
    fn opposite_view_and_light_have_no_specular_and_no_nan() {
        let l = DVec3::new(0.3, 0.9, 0.1).normalize();
        let t = light_term(DVec3::Y, -l, l, DVec3::ONE, &mat(16.0));
        assert!(t.is_finite());
        assert!((t - mat(16.0).kd * l.y).length() < 1e-12);
    }

    #[test]
    fn coincident_light_is_finite() {
        let lights =
            [RefLight::Point(DVec3::ZERO, DVec3::ONE), RefLight::Point(DVec3::new(0.0, 1e-6, 0.0), DVec3::ONE)];
        let l = shade(DVec3::ZERO, DVec3::Y, DVec3::Y, &mat(8.0), DVec3::ZERO, &lights);
        assert!(l.is_finite());
        // The second light is 1e-6 away: r^2 = 1e-12 is clamped to 1e-8.
        assert!((l - (mat(8.0).kd + mat(8.0).ks) / R2_MIN).length() < 1e-3 * l.length());
    }
}
