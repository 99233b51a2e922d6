//! The f64 displaced sphere: a sphere of radius r about a centre, each point moved along its
//! normal by c h(u, v), in shapes::uv_sphere's parametrisation (u = phi / 2 pi around from +Z
//! towards +X, v = theta / pi down from +Y). The surface itself, its exact normal (the cross
//! product of its own derivatives, with the c h dN terms bump mapping drops), and a fine
//! triangle mesh of it for ray casting. What displacement mapping is judged against; written
//! from the parametrisation alone, not from the shaders.

use glam::DVec3;
use std::f64::consts::{PI, TAU};

pub struct DisplacedSphere<F: Fn(f64, f64) -> f64> {
    pub centre: DVec3,
    pub radius: f64,
    /// World units per unit of h.
    pub c: f64,
    pub field: F,
}

/// The unit normal of the undisplaced sphere at (u, v).
fn direction(u: f64, v: f64) -> DVec3 {
    let (theta, phi) = (PI * v, TAU * u);
    DVec3::new(theta.sin() * phi.sin(), theta.cos(), theta.sin() * phi.cos())
}

impl<F: Fn(f64, f64) -> f64> DisplacedSphere<F> {
    pub fn point(&self, u: f64, v: f64) -> DVec3 {
        self.centre + direction(u, v) * (self.radius + self.c * (self.field)(u, v))
    }

    /// (u, v) of a point of the surface (or of any point, by its direction from the centre).
    pub fn uv_of(&self, p: DVec3) -> (f64, f64) {
        let d = (p - self.centre).normalize_or(DVec3::Y);
        let theta = d.y.clamp(-1.0, 1.0).acos();
        let phi = d.x.atan2(d.z).rem_euclid(TAU);
        (phi / TAU, theta / PI)
    }

    /// The displaced surface's outward unit normal at (u, v): P_u x P_v by central
    /// differences of `point` 1e-6 apart (second order: errors near 1e-12 for a smooth field).
    /// Undefined at the poles, where P_u vanishes.
    pub fn normal(&self, u: f64, v: f64) -> DVec3 {
        let e = 1e-6;
        let p_u = (self.point(u + e, v) - self.point(u - e, v)) / (2.0 * e);
        let p_v = (self.point(u, v + e) - self.point(u, v - e)) / (2.0 * e);
        let n = p_u.cross(p_v).normalize_or_zero();
        if n.dot(direction(u, v)) < 0.0 {
            -n
        } else {
            n
        }
    }

    /// The surface as `segments` x `rings` quads of two triangles each, their corners on it.
    pub fn triangles(&self, segments: u32, rings: u32) -> Vec<[DVec3; 3]> {
        let at =
            |seg: u32, ring: u32| self.point(f64::from(seg) / f64::from(segments), f64::from(ring) / f64::from(rings));
        let mut triangles = Vec::with_capacity((2 * segments * rings) as usize);
        for ring in 0..rings {
            for seg in 0..segments {
                let (a, b, c, d) = (at(seg, ring), at(seg, ring + 1), at(seg + 1, ring), at(seg + 1, ring + 1));
                triangles.push([a, b, c]);
                triangles.push([c, b, d]);
            }
        }
        triangles
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_field_is_a_larger_sphere_with_radial_normals() {
        let s = DisplacedSphere { centre: DVec3::new(1.0, 2.0, 3.0), radius: 0.5, c: 0.2, field: |_, _| 1.0 };
        for (u, v) in [(0.1, 0.3), (0.7, 0.55), (0.95, 0.8)] {
            let p = s.point(u, v);
            assert!(((p - s.centre).length() - 0.7).abs() < 1e-12);
            assert!((s.normal(u, v) - (p - s.centre) / 0.7).length() < 1e-8);
            let (pu, pv) = s.uv_of(p);
            assert!((pu - u).abs() < 1e-12 && (pv - v).abs() < 1e-12);
        }
    }

    #[test]
    fn a_ridge_tilts_the_normal_against_its_slope() {
        // h rises with u: the normal leans back towards decreasing u (against P_u).
        let s = DisplacedSphere { centre: DVec3::ZERO, radius: 1.0, c: 0.1, field: |u: f64, _| u };
        let (u, v) = (0.25, 0.5); // at +X, P_u points along -Z
        let n = s.normal(u, v);
        let p_u = DVec3::NEG_Z;
        assert!(n.dot(p_u) < -0.01, "{n}");
        // The exact tilt: tan = c h_u / |P_u| = 0.1 / (2 pi (1 + 0.1 u)).
        let want = (0.1 / (TAU * 1.025)).atan();
        assert!((n.dot(DVec3::X).acos() - want).abs() < 1e-7, "{n}");
    }
}
