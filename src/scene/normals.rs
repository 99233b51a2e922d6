//! Face and vertex normals. The lecture notes define a vertex normal as the normalised sum of the
//! normals of the faces around it, N_v = sum(N_i) / |sum(N_i)|, and suggest a weighted average as
//! the refinement; [`NormalWeighting`] offers that sum (`Plain`) and two weighted ones.
//!
//! All arithmetic is done in f64 on edge vectors, so triangles with coordinates anywhere in the
//! finite f32 range (subnormals up to 3.4e38) give the same directions as unit-sized ones: an f32
//! cross product would overflow above about 1e19 and underflow below about 1e-19.

use glam::{DVec3, Vec3};

crate::choice! {
    /// `--normals`: how the faces around a vertex are weighted when their normals are summed.
    pub enum NormalWeighting for "--normals", default Angle {
        /// Every face counts once: the normalised sum of the unit face normals, as in the notes.
        Plain = "plain",
        /// Each face is weighted by its area: the sum of the unnormalised cross products
        /// (b - a) x (c - a), whose length is twice the area.
        Area = "area",
        /// Each face is weighted by its interior angle at the vertex. The result does not
        /// depend on how a surface is split into triangles, which makes it the usual default.
        Angle = "angle",
    }
}

/// A face whose doubled area |(b - a) x (c - a)| is at most this fraction of its longest edge
/// squared counts as zero-area. The limit sits far below what a visible sliver reaches and far
/// above the rounding noise of the f64 cross product (about 1e-16), so a triangle whose three
/// corners lie on a line is skipped even when rounding leaves a tiny, meaningless normal.
const DEGENERATE_RATIO: f64 = 1e-12;

/// The normal that a vertex without any usable face gets.
const NO_FACE_NORMAL: Vec3 = Vec3::Y;

/// The f64 edge vectors and the cross product of a triangle, or `None` when it is zero-area or
/// has a coordinate that is not finite.
struct Face {
    /// Edges leaving each corner toward the next one: b - a, c - b, a - c.
    edges: [DVec3; 3],
    /// (b - a) x (c - a): points along the counter-clockwise normal, length twice the area.
    cross: DVec3,
    /// |cross|.
    cross_len: f64,
}

impl Face {
    fn new(a: Vec3, b: Vec3, c: Vec3) -> Option<Face> {
        let [a, b, c] = [a, b, c].map(|p| p.as_dvec3());
        let edges = [b - a, c - b, a - c];
        let cross = edges[0].cross(c - a);
        let cross_len = cross.length();
        let longest_sq = edges.iter().map(|e| e.length_squared()).fold(0.0, f64::max);
        // Also false for NaN: a face with a non-finite corner is skipped.
        let usable = cross_len.is_finite() && cross_len > DEGENERATE_RATIO * longest_sq;
        usable.then_some(Face { edges, cross, cross_len })
    }

    fn unit_normal(&self) -> DVec3 {
        self.cross / self.cross_len
    }

    /// Interior angle at corner `k` (0 = a, 1 = b, 2 = c), in radians. atan2(|u x v|, u . v) is
    /// accurate for every angle, where acos of a normalised dot product loses all precision near
    /// 0 and pi; |u x v| is the same for every corner, twice the area.
    fn angle(&self, k: usize) -> f64 {
        let outgoing = self.edges[k];
        let incoming = self.edges[(k + 2) % 3];
        self.cross_len.atan2(-outgoing.dot(incoming))
    }
}

/// Unit normal of the counter-clockwise triangle (a, b, c); zero for a zero-area triangle.
pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    Face::new(a, b, c).map_or(Vec3::ZERO, |f| f.unit_normal().as_vec3())
}

/// One normal per vertex: the normalised sum of the unit normals of the adjacent faces.
/// Degenerate faces add nothing; a vertex with no usable face gets +Y rather than NaN.
pub fn vertex_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    vertex_normals_weighted(positions, indices, NormalWeighting::Plain)
}

/// One unit normal per vertex of the indexed triangle list, the faces around each vertex summed
/// with the given weighting (see [`NormalWeighting`]).
///
/// Faces with zero area, a non-finite corner or an index past the end of `positions` are
/// skipped, as is a trailing partial triangle. A vertex with no usable face (isolated, or only
/// on skipped faces), or whose face normals cancel exactly, gets +Y. The result is never NaN or
/// infinite.
pub fn vertex_normals_weighted(positions: &[Vec3], indices: &[u32], weighting: NormalWeighting) -> Vec<Vec3> {
    let mut sums = vec![DVec3::ZERO; positions.len()];
    for tri in indices.chunks_exact(3) {
        let corners = [tri[0], tri[1], tri[2]].map(|i| i as usize);
        if corners.iter().any(|&v| v >= positions.len()) {
            continue;
        }
        let Some(face) = Face::new(positions[corners[0]], positions[corners[1]], positions[corners[2]]) else {
            continue;
        };
        for (k, &v) in corners.iter().enumerate() {
            sums[v] += match weighting {
                NormalWeighting::Plain => face.unit_normal(),
                NormalWeighting::Area => face.cross,
                NormalWeighting::Angle => face.unit_normal() * face.angle(k),
            };
        }
    }
    sums.into_iter().map(unit_or_default).collect()
}

fn unit_or_default(sum: DVec3) -> Vec3 {
    // Each area term is below 1e78, so the sums stay far inside f64's range; checked anyway.
    let n = sum.try_normalize().map(|n| n.as_vec3()).filter(|n| n.is_finite());
    n.and_then(Vec3::try_normalize).unwrap_or(NO_FACE_NORMAL)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::shapes::uv_sphere;

    fn assert_unit_finite(normals: &[Vec3], what: &str) {
        for (i, n) in normals.iter().enumerate() {
            assert!(n.is_finite() && (n.length() - 1.0).abs() < 1e-6, "{what}: normal {i} is {n:?}");
        }
    }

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

    /// Worst angle between the computed and the analytic normal of a UV sphere, leaving out the
    /// seam (its first and last column duplicate vertices, so each copy sees only the faces on
    /// its side) and the pole rows (one vertex per segment, each on a single triangle).
    fn worst_sphere_error(segments: u32, rings: u32, weighting: NormalWeighting) -> f32 {
        let sphere = uv_sphere("s", segments, rings);
        let normals = vertex_normals_weighted(&sphere.positions, &sphere.indices, weighting);
        assert_unit_finite(&normals, weighting.name());
        let row = segments as usize + 1;
        let mut worst = 0.0f32;
        for (i, (p, n)) in sphere.positions.iter().zip(&normals).enumerate() {
            let (ring, seg) = (i / row, i % row);
            if seg == 0 || seg == row - 1 || ring == 0 || ring == rings as usize {
                continue;
            }
            worst = worst.max(p.angle_between(*n));
        }
        worst
    }

    #[test]
    fn every_weighting_approaches_the_sphere_normal() {
        for weighting in NormalWeighting::ALL {
            let coarse = worst_sphere_error(32, 16, weighting);
            let fine = worst_sphere_error(128, 64, weighting);
            // Measured: plain 0.021 -> 0.0049, area 0.034 -> 0.0082, angle 0.0060 -> 0.0006 rad.
            assert!(fine < 0.01, "{}: worst angle {fine} rad", weighting.name());
            assert!(fine < coarse / 2.0, "{}: {coarse} -> {fine} rad", weighting.name());
        }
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

    /// Vertex 0 at the origin is shared by one big face and two thin ones in other planes:
    ///
    /// - big   (0,0,0) (4,0,0) (0,4,0):     cross (0,0,16), angle at 0 = pi/2
    /// - thin1 (0,0,0) (0,16,0) (0,16,1):   cross (16,0,0), angle at 0 = atan2(16, 256)
    /// - thin2 (0,0,0) (0,0,2) (0.5,0,2):   cross (0,1,0),  angle at 0 = atan2(1, 4)
    ///
    /// (for thin1: (0,16,0) x (0,16,1) = (16*1 - 0*16, 0*0 - 0*1, 0*16 - 16*0) = (16,0,0), and the
    /// dot product of the two edges is 256; thin2 likewise, with dot product 4.) So the three sums
    /// at vertex 0 are plain (1,1,1), area (16,1,16), angle (atan2(16,256), atan2(1,4), pi/2):
    /// thin1 is as large as the big face but has a small angle at vertex 0.
    #[test]
    fn the_three_weightings_differ_where_face_sizes_differ() {
        let positions = [
            Vec3::ZERO,
            Vec3::new(4.0, 0.0, 0.0),
            Vec3::new(0.0, 4.0, 0.0),
            Vec3::new(0.0, 16.0, 0.0),
            Vec3::new(0.0, 16.0, 1.0),
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::new(0.5, 0.0, 2.0),
        ];
        let indices = [0, 1, 2, 0, 3, 4, 0, 5, 6];
        let expected = [
            (NormalWeighting::Plain, Vec3::new(1.0, 1.0, 1.0)),
            (NormalWeighting::Area, Vec3::new(16.0, 1.0, 16.0)),
            (NormalWeighting::Angle, Vec3::new(16f32.atan2(256.0), 1f32.atan2(4.0), std::f32::consts::FRAC_PI_2)),
        ];
        let mut got = Vec::new();
        for (weighting, sum) in expected {
            let n = vertex_normals_weighted(&positions, &indices, weighting)[0];
            let want = sum.normalize();
            assert!(n.angle_between(want) < 1e-5, "{}: got {n:?}, want {want:?}", weighting.name());
            got.push(n);
        }
        // Measurably different: more than 20 degrees between any two.
        for i in 0..3 {
            for j in i + 1..3 {
                let angle = got[i].angle_between(got[j]);
                assert!(angle > 20f32.to_radians(), "weightings {i} and {j} only {angle} rad apart");
            }
        }
        // A vertex on one face only gets that face's normal whatever the weighting.
        for weighting in NormalWeighting::ALL {
            let n = vertex_normals_weighted(&positions, &indices, weighting);
            assert!((n[1] - Vec3::Z).length() < 1e-6, "{}: {:?}", weighting.name(), n[1]);
            assert!((n[4] - Vec3::X).length() < 1e-6, "{}: {:?}", weighting.name(), n[4]);
            assert!((n[6] - Vec3::Y).length() < 1e-6, "{}: {:?}", weighting.name(), n[6]);
        }
    }

    #[test]
    fn angle_weighting_ignores_how_a_face_is_split() {
        // Two faces at a right angle meeting at vertex 0; then the same surface with the first
        // face split into two through vertex 0. Plain counts the split face twice, angle
        // weighting sees the same total angle.
        let positions = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(0.5, 0.5, 0.0), // midpoint of the hypotenuse (1,0,0)-(0,1,0)
        ];
        let whole = [0, 1, 2, 0, 2, 3];
        let split = [0, 1, 4, 0, 4, 2, 0, 2, 3];
        let angle_whole = vertex_normals_weighted(&positions, &whole, NormalWeighting::Angle)[0];
        let angle_split = vertex_normals_weighted(&positions, &split, NormalWeighting::Angle)[0];
        assert!(angle_whole.angle_between(angle_split) < 1e-6);
        let plain_whole = vertex_normals_weighted(&positions, &whole, NormalWeighting::Plain)[0];
        let plain_split = vertex_normals_weighted(&positions, &split, NormalWeighting::Plain)[0];
        assert!(plain_whole.angle_between(plain_split) > 0.1);
    }

    #[test]
    fn bad_input_never_gives_nan() {
        let big = 1e30;
        let tiny = 1e-30;
        let positions = [
            // 0..3: all three corners equal.
            Vec3::splat(2.0),
            Vec3::splat(2.0),
            Vec3::splat(2.0),
            // 3..6: collinear.
            Vec3::ZERO,
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(2.0, 4.0, 6.0),
            // 6: isolated.
            Vec3::new(5.0, 5.0, 5.0),
            // 7..10: huge, facing +Z.
            Vec3::new(-big, -big, big),
            Vec3::new(big, -big, big),
            Vec3::new(0.0, big, big),
            // 10..13: tiny, facing +Z.
            Vec3::new(0.0, 0.0, tiny),
            Vec3::new(tiny, 0.0, tiny),
            Vec3::new(0.0, tiny, tiny),
            // 13..16: near the ends of the f32 range, facing -Z (clockwise seen from +Z).
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.0, f32::MAX, 0.0),
            Vec3::new(f32::MAX, 0.0, 0.0),
            // 16..19: subnormal, facing +Z.
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1e-42, 0.0, 0.0),
            Vec3::new(0.0, 1e-42, 0.0),
            // 19..22: a NaN and an infinite corner.
            Vec3::new(f32::NAN, 0.0, 0.0),
            Vec3::new(1.0, f32::INFINITY, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            // 22..26: two faces on the same corners with opposite winding cancel.
            Vec3::new(0.0, 0.0, 9.0),
            Vec3::new(1.0, 0.0, 9.0),
            Vec3::new(0.0, 1.0, 9.0),
            Vec3::new(1.0, 1.0, 9.0),
        ];
        #[rustfmt::skip]
        let indices = [
            0, 1, 2,
            3, 4, 5,
            7, 8, 9,
            10, 11, 12,
            13, 14, 15,
            16, 17, 18,
            19, 20, 21,
            22, 23, 24, 22, 24, 23,
            0, 1, 99, // out of range
            25, 25, // trailing partial triangle
        ];
        for weighting in NormalWeighting::ALL {
            let n = vertex_normals_weighted(&positions, &indices, weighting);
            assert_eq!(n.len(), positions.len());
            assert_unit_finite(&n, weighting.name());
            for (v, &got) in n.iter().enumerate() {
                let want = match v {
                    7..=12 | 16..=18 => Vec3::Z,
                    13..=15 => -Vec3::Z,
                    _ => Vec3::Y, // no usable face, exactly +Y
                };
                let close = if want == Vec3::Y { got == want } else { (got - want).length() < 1e-6 };
                assert!(close, "{}: vertex {v} is {got:?}, want {want:?}", weighting.name());
            }
        }
        assert_eq!(face_normal(Vec3::ZERO, Vec3::new(1e-42, 0.0, 0.0), Vec3::new(0.0, 1e-42, 0.0)), Vec3::Z);
        assert_eq!(face_normal(Vec3::ZERO, Vec3::X, Vec3::NAN), Vec3::ZERO);
        assert!(vertex_normals_weighted(&[], &[0, 1, 2], NormalWeighting::Angle).is_empty());
    }

    #[test]
    fn weighting_names() {
        let names: Vec<_> = NormalWeighting::ALL.iter().map(|w| w.name()).collect();
        assert_eq!(names, ["plain", "area", "angle"]);
        assert_eq!(NormalWeighting::default(), NormalWeighting::Angle);
    }
}
