//! MikkTSpace tangents for meshes that arrive without a glTF `TANGENT` attribute, as the glTF 2.0
//! specification asks (section 3.7.2.1: "When tangents are not specified, client implementations
//! SHOULD calculate tangents using default MikkTSpace algorithms with the specified vertex
//! positions, normals, and texture coordinates associated with the normal texture").
//!
//! # Sign convention (verified against the glTF 2.0 specification)
//!
//! - `TANGENT` is "XYZW vertex tangents where the XYZ portion is normalized, and the W component
//!   is a sign value (-1 or +1) indicating handedness of the tangent basis", and "the bitangent
//!   vectors MUST be computed by taking the cross product of the normal and tangent XYZ vectors
//!   and multiplying it against the W component of the tangent: `bitangent = cross(normal.xyz,
//!   tangent.xyz) * tangent.w`" (section 3.7.2.1).
//! - Texture coordinate (0, 0) "points to the beginning of the first (upper-left) image pixel" and
//!   (1, 1) to the end of the last (lower-right) one (Samplers, Wrapping): u grows to the right,
//!   v grows *down* the image.
//! - The normal texture stores tangent-space vectors with "+X is right and +Y is up" in the image
//!   (`material.normalTexture`, section 5.19.5).
//!
//! So the tangent (tangent-space +X) points along increasing u, and the bitangent (tangent-space
//! +Y, image up) points along *decreasing* v. For the flat quad in the XY plane facing +Z with u
//! increasing along +X and v increasing along -Y (the texture upright when seen from +Z), T = +X,
//! cross(N, T) = cross(+Z, +X) = +Y, image up is +Y, so **w = +1**.
//!
//! MikkTSpace itself (Blender's convention, texture origin bottom-left, v up) returns a sign such
//! that `sign * cross(N, T)` points along increasing v of the coordinates it is given. Fed glTF's
//! v-down coordinates as they are, it would give w = -1 for that quad: the known pitfall discussed
//! in KhronosGroup/glTF-Sample-Models#174 and KhronosGroup/glTF#2046 (NormalTangentTest renders
//! with the green channel inverted), and the reason Bevy and three.js negate MikkTSpace's sign for
//! glTF. Here MikkTSpace is given (u, -v) instead, the v-up coordinates that Blender's exporter
//! (which writes v_gltf = 1 - v_blender) computed its tangents in; the offset 1 does not change
//! any derivative and -v is exact in floating point. The tests below pin the quad (w = +1) and the
//! mirrored-U quad (T = -X, w = -1, bitangent still +Y).

use glam::{Vec2, Vec3, Vec4};

/// MikkTSpace tangents (xyz unit, w = ±1 bitangent sign, glTF convention: bitangent =
/// cross(normal, tangent.xyz) * w) for an indexed triangle mesh.
///
/// Returns one tangent per vertex (`positions.len()`), always finite, unit and orthogonal to the
/// vertex's unit normal.
///
/// MikkTSpace works per face corner, and the corners of one vertex can get different tangents
/// even when every vertex is unique per attribute set: where triangles with opposite UV
/// orientation share a vertex (the mirror line of mirrored UVs, which has the same UVs on both
/// sides), or where the triangles around a vertex are not connected through its edges (a
/// bow-tie). The vertex then keeps the tangent of its corner in the earliest triangle of
/// `indices` that has a usable one; the triangles on the other side see that tangent at the
/// shared vertex.
///
/// A vertex gets a fallback tangent, a unit vector orthogonal to its normal (the first vector of
/// the Duff et al. 2017 orthonormal basis, +X for a +Z normal) with w = +1, when no triangle
/// around it has a usable parametrisation: zero UV area, zero-length or non-finite normal,
/// non-finite position or UV, a missing attribute (`normals` or `uvs` shorter than `positions`),
/// an isolated vertex, or MikkTSpace output that is not finite. A vertex whose normal is unusable
/// gets (1, 0, 0, 1). A triangle with an unusable corner, or with an index past the end of
/// `positions`, is left out for all three of its corners.
pub fn generate_tangents(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> Vec<Vec4> {
    let count = positions.len();
    let unit_normals: Vec<Option<Vec3>> =
        (0..count).map(|v| normals.get(v).copied().and_then(Vec3::try_normalize)).collect();
    let usable_vertex = |v: usize| {
        v < count
            && unit_normals[v].is_some()
            && positions[v].is_finite()
            && uvs.get(v).is_some_and(|uv| uv.is_finite())
    };
    let usable_faces: Vec<[usize; 3]> = indices
        .chunks_exact(3)
        .map(|tri| [tri[0], tri[1], tri[2]].map(|i| i as usize))
        .filter(|face| face.iter().all(|&v| usable_vertex(v)))
        .collect();
    // Scaling by a power of two is exact and leaves every direction and sign unchanged; it keeps
    // MikkTSpace's f32 lengths and areas from overflowing or underflowing for meshes far from
    // unit size.
    let scale = power_of_two_scale(usable_faces.iter().flatten().map(|&v| positions[v]));
    let scaled: Vec<[f32; 3]> = positions.iter().map(|&p| (p.as_dvec3() * scale).as_vec3().to_array()).collect();
    // MikkTSpace only gets triangles with three distinct corners. It would drop the others
    // itself, but mikktspace 0.3 has out-of-bounds accesses when none is left (an unsigned
    // `count - 1` that wraps, a segfault; an index past its vertex hash table, a panic), and a
    // dropped triangle's corners only ever receive copies of other corners' tangents.
    let faces: Vec<[usize; 3]> = usable_faces
        .into_iter()
        .filter(|&[a, b, c]| scaled[a] != scaled[b] && scaled[a] != scaled[c] && scaled[b] != scaled[c])
        .collect();

    let mut tangents: Vec<Option<Vec4>> = vec![None; count];
    if !faces.is_empty() {
        let mut geometry = MikkGeometry {
            faces: &faces,
            positions: scaled,
            normals: unit_normals.iter().map(|n| n.unwrap_or(Vec3::ZERO).to_array()).collect(),
            // v-up coordinates for MikkTSpace; see the module documentation.
            uvs: uvs.iter().take(count).map(|uv| [uv.x, -uv.y]).collect(),
            corners: vec![[None; 3]; faces.len()],
        };
        if mikktspace::generate_tangents(&mut geometry) {
            // First usable corner wins, in triangle order.
            for (f, face) in faces.iter().enumerate() {
                if !geometry.face_is_parametrised(f) {
                    continue;
                }
                for (k, &v) in face.iter().enumerate() {
                    if tangents[v].is_none() {
                        tangents[v] = geometry.corners[f][k].and_then(|t| usable_tangent(t, unit_normals[v]?));
                    }
                }
            }
        }
    }
    tangents.into_iter().zip(&unit_normals).map(|(t, n)| t.unwrap_or_else(|| fallback_tangent(*n))).collect()
}

/// A unit tangent orthogonal to `normal` with w = +1: +X for a +Z normal, and for any unit
/// normal the first vector of the branchless orthonormal basis of Duff et al., "Building an
/// Orthonormal Basis, Revisited" (JCGT 2017), which stays accurate all the way round the sphere.
fn fallback_tangent(normal: Option<Vec3>) -> Vec4 {
    let tangent = normal
        // Adding +0 turns a -0 z into +0, so that the basis (which branches on the sign of z)
        // depends only on the normal's value.
        .map(|n| (n + Vec3::ZERO).any_orthonormal_pair().0)
        .and_then(Vec3::try_normalize)
        .unwrap_or(Vec3::X);
    tangent.extend(1.0)
}

/// MikkTSpace's tangent for one corner, made exactly orthogonal to the corner's unit normal, or
/// `None` when it is not finite or (nearly) parallel to the normal.
fn usable_tangent(t: [f32; 4], normal: Vec3) -> Option<Vec4> {
    let xyz = Vec3::new(t[0], t[1], t[2]);
    let w = if t[3] < 0.0 { -1.0 } else { 1.0 };
    let projected = xyz - normal * normal.dot(xyz);
    // MikkTSpace returns unit vectors already orthogonal to the normal; anything much shorter
    // after projection did not come from a real parametrisation.
    (xyz.is_finite() && projected.length_squared() > 0.25).then(|| projected.normalize().extend(w))
}

/// 2^-e with 2^e the largest power of two at most the largest coordinate magnitude, so that the
/// scaled positions lie within [-2, 2]; 1 for an empty or all-zero set.
fn power_of_two_scale(points: impl Iterator<Item = Vec3>) -> f64 {
    let largest = points.map(|p| p.abs().max_element()).fold(0.0f32, f32::max);
    if largest > 0.0 {
        2f64.powi(-(largest as f64).log2().floor() as i32)
    } else {
        1.0
    }
}

/// The mesh as MikkTSpace sees it: only the usable triangles, with scaled positions, unit
/// normals and v-up texture coordinates, indexed by vertex.
struct MikkGeometry<'a> {
    faces: &'a [[usize; 3]],
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    /// The tangent MikkTSpace set for each corner of each face.
    corners: Vec<[Option<[f32; 4]>; 3]>,
}

impl MikkGeometry<'_> {
    /// Whether MikkTSpace computed a tangent frame from this face's own UVs rather than leaving
    /// its corners at its default or borrowing a neighbour's: distinct corner positions, and
    /// non-zero UV area and derivatives, checked with the same f32 arithmetic MikkTSpace uses
    /// (its own threshold is the smallest normal f32, 1.2e-38; this one is far above it, so the
    /// two can never disagree the other way).
    fn face_is_parametrised(&self, f: usize) -> bool {
        const MIN: f32 = 1e-30;
        let [p1, p2, p3] = self.faces[f].map(|v| Vec3::from_array(self.positions[v]));
        let [t1, t2, t3] = self.faces[f].map(|v| Vec2::from_array(self.uvs[v]));
        if p1 == p2 || p1 == p3 || p2 == p3 {
            return false;
        }
        let (t21, t31) = (t2 - t1, t3 - t1);
        let (d1, d2) = (p2 - p1, p3 - p1);
        let area = t21.x * t31.y - t21.y * t31.x;
        let os = t31.y * d1 - t21.y * d2;
        let ot = -t31.x * d1 + t21.x * d2;
        let (mag_s, mag_t) = (os.length() / area.abs(), ot.length() / area.abs());
        area.is_finite() && area.abs() > MIN && mag_s.is_finite() && mag_s > MIN && mag_t.is_finite() && mag_t > MIN
    }
}

impl mikktspace::Geometry for MikkGeometry<'_> {
    fn num_faces(&self) -> usize {
        self.faces.len()
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.positions[self.faces[face][vert]]
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.faces[face][vert]]
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.uvs[self.faces[face][vert]]
    }

    fn set_tangent_encoded(&mut self, tangent: [f32; 4], face: usize, vert: usize) {
        self.corners[face][vert] = Some(tangent);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::shapes::uv_sphere;

    fn bitangent(normal: Vec3, tangent: Vec4) -> Vec3 {
        normal.cross(tangent.truncate()) * tangent.w
    }

    fn assert_valid(tangents: &[Vec4], normals: &[Vec3]) {
        for (i, (t, n)) in tangents.iter().zip(normals).enumerate() {
            assert!(t.is_finite(), "tangent {i} is {t:?}");
            assert!((t.truncate().length() - 1.0).abs() < 1e-5, "tangent {i} is {t:?}");
            assert!(t.w == 1.0 || t.w == -1.0, "tangent {i} is {t:?}");
            if let Some(n) = n.try_normalize() {
                assert!(t.truncate().dot(n).abs() < 1e-5, "tangent {i} {t:?} not orthogonal to {n:?}");
            }
        }
    }

    /// The unit quad in the XY plane facing +Z, corners (0,0) (1,0) (1,1) (0,1), counter-clockwise
    /// from +Z. glTF UVs with the texture upright seen from +Z: u = x, v = 1 - y (v grows down the
    /// image, which is -Y here).
    fn quad() -> ([Vec3; 4], [Vec3; 4], [Vec2; 4], [u32; 6]) {
        let positions =
            [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
        let uvs = positions.map(|p| Vec2::new(p.x, 1.0 - p.y));
        (positions, [Vec3::Z; 4], uvs, [0, 1, 2, 0, 2, 3])
    }

    #[test]
    fn gltf_quad_has_tangent_plus_x_and_w_plus_one() {
        let (positions, normals, uvs, indices) = quad();
        let tangents = generate_tangents(&positions, &normals, &uvs, &indices);
        assert_eq!(tangents.len(), 4);
        for (i, t) in tangents.iter().enumerate() {
            // T along increasing u (+X); w = +1 so that the bitangent, cross(+Z, +X) * w = +Y,
            // points up the image, toward decreasing glTF v.
            assert!((*t - Vec4::new(1.0, 0.0, 0.0, 1.0)).length() < 1e-6, "vertex {i}: {t:?}");
            assert!((bitangent(normals[i], *t) - Vec3::Y).length() < 1e-6);
        }
    }

    #[test]
    fn mirrored_u_quad_flips_tangent_and_w() {
        let (positions, normals, mut uvs, indices) = quad();
        for uv in &mut uvs {
            uv.x = 1.0 - uv.x; // u now grows along -X
        }
        let tangents = generate_tangents(&positions, &normals, &uvs, &indices);
        for (i, t) in tangents.iter().enumerate() {
            // T along increasing u is -X; cross(+Z, -X) = -Y, but image up is still +Y (v is
            // unchanged), so w = -1.
            assert!((*t - Vec4::new(-1.0, 0.0, 0.0, -1.0)).length() < 1e-6, "vertex {i}: {t:?}");
            assert!((bitangent(normals[i], *t) - Vec3::Y).length() < 1e-6);
        }
    }

    #[test]
    fn mirrored_v_quad_keeps_tangent_and_flips_w() {
        let (positions, normals, mut uvs, indices) = quad();
        for uv in &mut uvs {
            uv.y = 1.0 - uv.y; // v now grows along +Y: image up is -Y
        }
        let tangents = generate_tangents(&positions, &normals, &uvs, &indices);
        for (i, t) in tangents.iter().enumerate() {
            assert!((*t - Vec4::new(1.0, 0.0, 0.0, -1.0)).length() < 1e-6, "vertex {i}: {t:?}");
            assert!((bitangent(normals[i], *t) + Vec3::Y).length() < 1e-6);
        }
    }

    #[test]
    fn bitangent_points_up_the_image_on_a_tilted_sheared_triangle() {
        // An arbitrary triangle: tangent and bitangent follow d(position)/du and -d(position)/dv
        // (up the image), computed here by solving the 2x2 system by hand.
        let positions = [Vec3::new(0.3, -0.2, 0.5), Vec3::new(1.4, 0.1, -0.2), Vec3::new(0.1, 0.9, 0.4)];
        let uvs = [Vec2::new(0.2, 0.7), Vec2::new(0.9, 0.6), Vec2::new(0.3, 0.1)];
        let normal = (positions[1] - positions[0]).cross(positions[2] - positions[0]).normalize();
        let tangents = generate_tangents(&positions, &[normal; 3], &uvs, &[0, 1, 2]);
        let (e1, e2) = (positions[1] - positions[0], positions[2] - positions[0]);
        let (d1, d2) = (uvs[1] - uvs[0], uvs[2] - uvs[0]);
        let det = d1.x * d2.y - d1.y * d2.x;
        let dp_du = (e1 * d2.y - e2 * d1.y) / det;
        let dp_dv = (e2 * d1.x - e1 * d2.x) / det;
        for t in &tangents {
            assert!(t.truncate().angle_between(dp_du) < 1e-4, "{t:?} vs {dp_du:?}");
            let b = bitangent(normal, *t);
            assert!(b.dot(-dp_dv) > 0.0, "bitangent {b:?} should point along {:?}", -dp_dv);
        }
    }

    #[test]
    fn degenerate_uvs_give_a_unit_tangent_orthogonal_to_the_normal() {
        let (positions, _, _, indices) = quad();
        for normal in [Vec3::Z, Vec3::new(0.3, -0.4, 0.866).normalize(), -Vec3::X, Vec3::new(0.0, 0.0, -1.0)] {
            let normals = [normal; 4];
            for uvs in [[Vec2::splat(0.5); 4], [Vec2::ZERO, Vec2::X, Vec2::X * 2.0, Vec2::X * 3.0]] {
                let tangents = generate_tangents(&positions, &normals, &uvs, &indices);
                assert_valid(&tangents, &normals);
                assert!(tangents.iter().all(|t| t.w == 1.0 && *t == tangents[0]), "{tangents:?}");
            }
        }
        // For the +Z normal the fallback is +X.
        let tangents = generate_tangents(&positions, &[Vec3::Z; 4], &[Vec2::ZERO; 4], &indices);
        assert_eq!(tangents[0], Vec4::new(1.0, 0.0, 0.0, 1.0));
    }

    #[test]
    fn bad_input_never_gives_nan() {
        let (positions, normals, uvs, indices) = quad();
        // Zero, NaN and unnormalised normals; a NaN UV; an infinite position.
        let mut bad_normals = normals;
        bad_normals[1] = Vec3::ZERO;
        bad_normals[3] = Vec3::new(0.0, 0.0, 5.0);
        let t = generate_tangents(&positions, &bad_normals, &uvs, &indices);
        assert_valid(&t, &bad_normals);
        assert_eq!(t[1], Vec4::new(1.0, 0.0, 0.0, 1.0));
        let mut nan_normals = normals;
        nan_normals[0] = Vec3::NAN;
        assert_valid(&generate_tangents(&positions, &nan_normals, &uvs, &indices), &normals);
        let mut nan_uvs = uvs;
        nan_uvs[2] = Vec2::new(f32::NAN, 0.0);
        assert_valid(&generate_tangents(&positions, &normals, &nan_uvs, &indices), &normals);
        let mut inf_positions = positions;
        inf_positions[2].x = f32::INFINITY;
        assert_valid(&generate_tangents(&inf_positions, &normals, &uvs, &indices), &normals);
        // Missing attributes, out-of-range indices, an isolated vertex, no triangles at all.
        assert_valid(&generate_tangents(&positions, &normals[..2], &uvs, &indices), &normals);
        assert_valid(&generate_tangents(&positions, &normals, &[], &indices), &normals);
        assert_valid(&generate_tangents(&positions, &normals, &uvs, &[0, 1, 7, 0, 2, 3]), &normals);
        assert_valid(&generate_tangents(&positions, &normals, &uvs, &[0, 1, 2]), &normals);
        assert_valid(&generate_tangents(&positions, &normals, &uvs, &[]), &normals);
        assert!(generate_tangents(&[], &[], &[], &[0, 1, 2]).is_empty());
        // All corners in one place; only triangles that repeat a vertex (mikktspace 0.3 on its
        // own reads out of bounds for both); a degenerate triangle next to a good one.
        assert_valid(&generate_tangents(&[Vec3::ONE; 4], &normals, &uvs, &indices), &normals);
        assert_valid(&generate_tangents(&positions, &normals, &uvs, &[0, 0, 1, 2, 3, 3]), &normals);
        let t = generate_tangents(&positions, &normals, &uvs, &[0, 0, 1, 0, 1, 2]);
        assert!((t[1] - Vec4::new(1.0, 0.0, 0.0, 1.0)).length() < 1e-6, "{t:?}");
    }

    /// Small random meshes full of repeated corners, shared positions with different normals or
    /// UVs, zero normals and out-of-range indices: every result is a valid tangent, and nothing
    /// crashes inside MikkTSpace.
    #[test]
    fn random_degenerate_meshes_give_valid_tangents() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move |n: u64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state % n
        };
        for _ in 0..3000 {
            let count = 1 + next(12) as usize;
            let pool: Vec<Vec3> =
                (0..1 + next(5)).map(|_| Vec3::new(next(3) as f32, next(3) as f32, next(2) as f32)).collect();
            let positions: Vec<Vec3> = (0..count).map(|_| pool[next(pool.len() as u64) as usize]).collect();
            let normals: Vec<Vec3> = (0..count)
                .map(|_| [Vec3::Z, -Vec3::Z, Vec3::ZERO, Vec3::new(1.0, 2.0, 2.0)][next(4) as usize])
                .collect();
            let uvs: Vec<Vec2> = (0..count).map(|_| Vec2::new(next(3) as f32, next(3) as f32) * 0.5).collect();
            let indices: Vec<u32> = (0..3 * next(10)).map(|_| next(count as u64 + 1) as u32).collect();
            let tangents = generate_tangents(&positions, &normals, &uvs, &indices);
            assert_eq!(tangents.len(), count);
            assert_valid(&tangents, &normals);
        }
    }

    #[test]
    fn huge_and_tiny_meshes_get_the_unit_quad_tangents() {
        let (positions, normals, uvs, indices) = quad();
        for scale in [1e30f32, 3e38, 1e-30, 1e-40] {
            let scaled = positions.map(|p| p * scale);
            let tangents = generate_tangents(&scaled, &normals, &uvs, &indices);
            for t in &tangents {
                assert!((*t - Vec4::new(1.0, 0.0, 0.0, 1.0)).length() < 1e-5, "scale {scale}: {t:?}");
            }
        }
    }

    #[test]
    fn shared_vertex_keeps_the_first_triangles_tangent() {
        // Two triangles share the edge 0-2, the second one's UVs mirrored in u: MikkTSpace gives
        // the shared corners different tangents (+X, w = +1 and -X, w = -1). The vertices keep
        // the first triangle's.
        let positions =
            [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
        let uvs = [Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(2.0, 0.0)];
        let normals = [Vec3::Z; 4];
        let first = generate_tangents(&positions, &normals, &uvs, &[0, 1, 2, 0, 2, 3]);
        assert!((first[0] - Vec4::new(1.0, 0.0, 0.0, 1.0)).length() < 1e-6, "{first:?}");
        assert!((first[2] - Vec4::new(1.0, 0.0, 0.0, 1.0)).length() < 1e-6, "{first:?}");
        assert!((first[3] - Vec4::new(-1.0, 0.0, 0.0, -1.0)).length() < 1e-6, "{first:?}");
        // Listing the mirrored triangle first hands the shared vertices its tangent.
        let swapped = generate_tangents(&positions, &normals, &uvs, &[0, 2, 3, 0, 1, 2]);
        assert!((swapped[0] - Vec4::new(-1.0, 0.0, 0.0, -1.0)).length() < 1e-6, "{swapped:?}");
        assert!((swapped[2] - Vec4::new(-1.0, 0.0, 0.0, -1.0)).length() < 1e-6, "{swapped:?}");
    }

    #[test]
    fn sphere_tangents_follow_increasing_u() {
        let mut sphere = uv_sphere("s", 32, 16);
        // u = phi / 2pi around, v = theta / pi from the north pole down: upright equirectangular.
        let (segments, rings) = (32, 16);
        sphere.uv0 = (0..=rings)
            .flat_map(|ring| {
                (0..=segments).map(move |seg| Vec2::new(seg as f32 / segments as f32, ring as f32 / rings as f32))
            })
            .collect();
        let tangents = generate_tangents(&sphere.positions, &sphere.normals, &sphere.uv0, &sphere.indices);
        assert_valid(&tangents, &sphere.normals);
        let row = segments + 1;
        for (i, t) in tangents.iter().enumerate() {
            let (ring, seg) = (i as u32 / row, i as u32 % row);
            // The seam columns see the faces on one side only, which turns their tangent by half
            // a segment; the pole rows are single triangles with a pinched parametrisation.
            if seg == 0 || seg == segments || ring == 0 || ring == rings {
                continue;
            }
            // Increasing phi moves along (cos phi, 0, -sin phi); up the image is toward +Y.
            let phi = 2.0 * std::f32::consts::PI * seg as f32 / segments as f32;
            let along_u = Vec3::new(phi.cos(), 0.0, -phi.sin());
            assert!(t.truncate().angle_between(along_u) < 1e-3, "vertex {i}: {t:?} vs {along_u:?}");
            assert_eq!(t.w, 1.0, "vertex {i}");
            assert!(bitangent(sphere.normals[i], *t).y > 0.0, "vertex {i}");
        }
    }
}
