//! The f64 bump-mapped normal (Blinn 1978, as the lecture notes take it): the surface
//! P(u, v) moved along its unit normal N by c h(u, v) has, to first order in c (dropping the
//! c h dN/du terms, as bump mapping does), the tangents P_u + c h_u N and P_v + c h_v N; the
//! bumped normal is their cross product, normalised. For orthogonal P_u and P_v this is
//! N - c (h_u / |P_u|) T - c (h_v / |P_v|) B, what the shader computes through the TBN.

use glam::DVec3;

/// The bumped unit normal of the surface moved by c h along `n`, its unit normal (either
/// orientation of the UVs: the result is on `n`'s side). `p_u`, `p_v`: the surface's
/// derivatives by u and v; `c`: world units per unit of h; `h_u`, `h_v`: the height field's
/// derivatives by u and v.
pub fn bump_normal(p_u: DVec3, p_v: DVec3, n: DVec3, c: f64, h_u: f64, h_v: f64) -> DVec3 {
    let bumped = (p_u + c * h_u * n).cross(p_v + c * h_v * n).normalize_or_zero();
    if bumped.dot(n) < 0.0 {
        -bumped
    } else {
        bumped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_field_leaves_the_normal_and_a_slope_tilts_it_against_the_gradient() {
        let (p_u, p_v, n) = (DVec3::X * 2.0, DVec3::NEG_Z * 2.0, DVec3::Y);
        assert_eq!(bump_normal(p_u, p_v, n, 0.3, 0.0, 0.0), n);
        // h rises along +u (+X): the surface y = c h(x / 2) has slope c h_u / 2, normal
        // (-c h_u / 2, 1, 0) normalised.
        let b = bump_normal(p_u, p_v, n, 0.5, 1.0, 0.0);
        let want = DVec3::new(-0.25, 1.0, 0.0).normalize();
        assert!((b - want).length() < 1e-12, "{b}");
        // Mirrored UVs (p_v flipped) move the same surface the same way.
        assert!((bump_normal(p_u, -p_v, n, 0.5, 1.0, 0.0) - want).length() < 1e-12);
    }
}
