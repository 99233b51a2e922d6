//! Face and vertex normals as the lecture notes define them: the face normal of a triangle, and
//! a vertex normal as the normalised sum of the normals of the faces around it,
//! N_v = sum(N_i) / |sum(N_i)|.

use glam::Vec3;

/// Unit normal of the counter-clockwise triangle (a, b, c); zero for a degenerate triangle.
pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    (b - a).cross(c - a).normalize_or_zero()
}

/// One normal per vertex: the normalised sum of the unit normals of the adjacent faces.
/// Degenerate faces add nothing; a vertex with no usable face gets +Y rather than NaN.
pub fn vertex_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut sums = vec![Vec3::ZERO; positions.len()];
    for tri in indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
        if a >= positions.len() || b >= positions.len() || c >= positions.len() {
            continue;
        }
        let n = face_normal(positions[a], positions[b], positions[c]);
        for v in [a, b, c] {
            sums[v] += n;
        }
    }
    sums.into_iter().map(|s| s.try_normalize().unwrap_or(Vec3::Y)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::shapes::uv_sphere;

    #[test]
    fn averaged_normals_approach_the_sphere_normal() {
        let sphere = uv_sphere("s", 64, 32);
        let normals = vertex_normals(&sphere.positions, &sphere.indices);
        // Away from the seam, where the UV sphere duplicates vertices, the average of the face
        // normals is close to the analytic normal (the position on a unit sphere).
        let mut worst = 0.0f32;
        for (i, (p, n)) in sphere.positions.iter().zip(&normals).enumerate() {
            let seg = i % 65;
            if seg == 0 || seg == 64 || p.y.abs() > 0.99 {
                continue;
            }
            worst = worst.max(p.angle_between(*n));
        }
        assert!(worst < 0.01, "worst angle {worst} rad");
    }

    #[test]
    fn shared_vertex_of_two_faces_gets_their_bisector() {
        // Two faces at a right angle, sharing the edge (0,0,0)-(1,0,0).
        let positions = [Vec3::ZERO, Vec3::X, Vec3::new(0.0, 0.0, -1.0), Vec3::new(0.0, -1.0, 0.0)];
        let indices = [0, 1, 2, 0, 3, 1];
        let n = vertex_normals(&positions, &indices);
        let expected = Vec3::new(0.0, 1.0, 1.0).normalize();
        assert!((n[0] - expected).length() < 1e-6, "{:?}", n[0]);
        assert!((n[2] - Vec3::Y).length() < 1e-6);
    }

    #[test]
    fn degenerate_faces_give_no_nan() {
        let positions = [Vec3::ZERO, Vec3::ZERO, Vec3::ZERO];
        let n = vertex_normals(&positions, &[0, 1, 2]);
        assert!(n.iter().all(|v| v.is_finite() && (v.length() - 1.0).abs() < 1e-6));
        assert_eq!(face_normal(Vec3::ZERO, Vec3::X, Vec3::X * 2.0), Vec3::ZERO);
    }
}
