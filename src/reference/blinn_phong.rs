//! Blinn-Phong in f64 with the same edge-case rules as shaders/include/blinn_phong.glsl:
//! zero-length vectors normalise to zero, n.l <= 0 adds nothing, |v+l|^2 <= 1e-8 has no
//! specular, p = 0 gives a specular factor of 1, r^2 is clamped below at 1e-8.

use crate::scene::{Attenuation, Light, LightKind, Material};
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
pub enum RefLightKind {
    Point(DVec3),
    /// Unit direction the light travels.
    Directional(DVec3),
    /// Position, unit direction it shines, cos of the inner and outer half-angles.
    Spot {
        position: DVec3,
        direction: DVec3,
        cos_inner: f64,
        cos_outer: f64,
    },
}

#[derive(Clone, Copy, Debug)]
pub struct RefLight {
    pub kind: RefLightKind,
    /// I = colour * intensity.
    pub radiance: DVec3,
    pub range: Option<f64>,
    pub attenuation: Attenuation,
}

impl RefLight {
    pub fn point(position: DVec3, radiance: DVec3) -> RefLight {
        RefLight { kind: RefLightKind::Point(position), radiance, range: None, attenuation: Attenuation::default() }
    }
}

impl From<&Light> for RefLight {
    fn from(l: &Light) -> Self {
        let kind = match l.kind {
            LightKind::Point { position } => RefLightKind::Point(position.as_dvec3()),
            LightKind::Directional { direction } => RefLightKind::Directional(direction.as_dvec3()),
            LightKind::Spot { position, direction, inner_cone, outer_cone } => RefLightKind::Spot {
                position: position.as_dvec3(),
                direction: direction.as_dvec3(),
                cos_inner: f64::from(inner_cone).cos(),
                cos_outer: f64::from(outer_cone).cos(),
            },
        };
        RefLight {
            kind,
            radiance: l.color.as_dvec3() * f64::from(l.intensity),
            range: l.range.map(f64::from),
            attenuation: l.attenuation,
        }
    }
}

/// KHR_lights_punctual's range window: 1 - (r / range)^4, clamped to [0, 1].
pub fn range_window(r: f64, range: Option<f64>) -> f64 {
    match range {
        Some(range) if range > 0.0 => (1.0 - (r / range).powi(4)).clamp(0.0, 1.0),
        _ => 1.0,
    }
}

/// KHR_lights_punctual's spot cone: t = (cos_angle - cos_outer) / (cos_inner - cos_outer)
/// clamped to [0, 1], squared; the difference of cosines is at least 1e-3.
pub fn spot_attenuation(cos_angle: f64, cos_inner: f64, cos_outer: f64) -> f64 {
    let t = (cos_angle - cos_outer) / (cos_inner - cos_outer).max(1e-3);
    t.clamp(0.0, 1.0).powi(2)
}

pub fn safe_normalize(x: DVec3) -> DVec3 {
    let len2 = x.length_squared();
    if len2 > 1e-30 {
        x / len2.sqrt()
    } else {
        DVec3::ZERO
    }
}

/// Unit direction toward the light and I/r^2 at `p` (times the range window and spot cone;
/// I alone, or no cone, where the light's attenuation says so).
pub fn incidence(light: &RefLight, p: DVec3) -> (DVec3, DVec3) {
    let toward = |position: DVec3| {
        let d = position - p;
        let r2 = d.length_squared();
        let distance = if light.attenuation.inverse_square { 1.0 / r2.max(R2_MIN) } else { 1.0 };
        let falloff = range_window(r2.sqrt(), light.range) * distance;
        (safe_normalize(d), light.radiance * falloff)
    };
    match light.kind {
        RefLightKind::Directional(dir) => (safe_normalize(-dir), light.radiance),
        RefLightKind::Point(position) => toward(position),
        RefLightKind::Spot { position, direction, cos_inner, cos_outer } => {
            let (l, e) = toward(position);
            if !light.attenuation.cone {
                return (l, e);
            }
            (l, e * spot_attenuation(safe_normalize(direction).dot(-l), cos_inner, cos_outer))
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
        let lights = [RefLight::point(DVec3::new(0.0, 2.0, 0.0), DVec3::splat(4.0))];
        let l = shade(DVec3::ZERO, DVec3::Y, DVec3::new(0.0, 5.0, 0.0), &mat(32.0), DVec3::ONE, &lights);
        assert!((l - DVec3::splat(0.1 + 0.5 + 0.25)).length() < 1e-12, "{l}");
    }

    #[test]
    fn light_behind_the_surface_adds_nothing() {
        let lights = [RefLight::point(DVec3::new(0.0, -2.0, 0.0), DVec3::splat(4.0))];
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
            [RefLight::point(DVec3::ZERO, DVec3::ONE), RefLight::point(DVec3::new(0.0, 1e-6, 0.0), DVec3::ONE)];
        let l = shade(DVec3::ZERO, DVec3::Y, DVec3::Y, &mat(8.0), DVec3::ZERO, &lights);
        assert!(l.is_finite());
        // The second light is 1e-6 away: r^2 = 1e-12 is clamped to 1e-8.
        assert!((l - (mat(8.0).kd + mat(8.0).ks) / R2_MIN).length() < 1e-3 * l.length());
    }
}
