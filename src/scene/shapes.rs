//! Procedural meshes for the built-in scenes, with analytic normals, texture coordinates and
//! MikkTSpace tangents (which normal and height maps need).

use super::tangents::generate_tangents;
use super::Mesh;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// A mesh with its tangents generated from its UVs.
fn with_tangents(name: &str, positions: Vec<Vec3>, normals: Vec<Vec3>, uv0: Vec<Vec2>, indices: Vec<u32>) -> Mesh {
    let tangents = generate_tangents(&positions, &normals, &uv0, &indices);
    Mesh { name: name.to_string(), positions, normals, uv0, tangents, indices, ..Mesh::default() }
}

/// A unit UV sphere centred at the origin: `segments` around, `rings` from pole to pole.
/// Counter-clockwise triangles seen from outside. u runs once around with phi (the seam at
/// phi = 0, +Z, has its own column of vertices), v from 0 at +Y to 1 at -Y.
pub fn uv_sphere(name: &str, segments: u32, rings: u32) -> Mesh {
    let segments = segments.max(3);
    let rings = rings.max(2);
    let mut positions = Vec::new();
    let mut uv0 = Vec::new();
    for ring in 0..=rings {
        let theta = PI * ring as f32 / rings as f32; // 0 at +Y
        for seg in 0..=segments {
            let phi = 2.0 * PI * seg as f32 / segments as f32;
            positions.push(Vec3::new(theta.sin() * phi.sin(), theta.cos(), theta.sin() * phi.cos()));
            uv0.push(Vec2::new(seg as f32 / segments as f32, ring as f32 / rings as f32));
        }
    }
    let row = segments + 1;
    let mut indices = Vec::new();
    for ring in 0..rings {
        for seg in 0..segments {
            let a = ring * row + seg;
            let b = a + row;
            // Skip the zero-area triangles at the poles.
            if ring != 0 {
                indices.extend_from_slice(&[a, b, a + 1]);
            }
            if ring != rings - 1 {
                indices.extend_from_slice(&[a + 1, b, b + 1]);
            }
        }
    }
    let normals = positions.clone();
    with_tangents(name, positions, normals, uv0, indices)
}

/// A square in the XZ plane, facing +Y, `size` wide, split into `cells` x `cells` quads so that
/// per-vertex (Gouraud) lighting has vertices to work with. UV (0, 0) at (-x, -z), u along +X
/// and v along +Z, once across the square.
pub fn ground_plane(name: &str, size: f32, cells: u32) -> Mesh {
    let cells = cells.max(1);
    let mut positions = Vec::new();
    let mut uv0 = Vec::new();
    for z in 0..=cells {
        for x in 0..=cells {
            let u = x as f32 / cells as f32 - 0.5;
            let v = z as f32 / cells as f32 - 0.5;
            positions.push(Vec3::new(u * size, 0.0, v * size));
            uv0.push(Vec2::new(u + 0.5, v + 0.5));
        }
    }
    let row = cells + 1;
    let mut indices = Vec::new();
    for z in 0..cells {
        for x in 0..cells {
            let a = z * row + x;
            let b = a + row;
            indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    let normals = vec![Vec3::Y; positions.len()];
    with_tangents(name, positions, normals, uv0, indices)
}

/// The cube [-1, 1]^3 with a normal per face (24 vertices, so the edges stay sharp).
pub fn unit_cube(name: &str) -> Mesh {
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut uv0 = Vec::new();
    let mut indices = Vec::new();
    for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
        for sign in [1.0f32, -1.0] {
            let n = axis * sign;
            // Two axes in the face, ordered so that (u, v, n) is right-handed: corners go
            // counter-clockwise seen from outside.
            let u = Vec3::new(axis.y, axis.z, axis.x) * sign;
            let v = n.cross(u);
            let first = positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                positions.push(n + u * a + v * b);
                normals.push(n);
                // Each face maps the whole texture, u along the face's u axis.
                uv0.push(Vec2::new((a + 1.0) / 2.0, (1.0 - b) / 2.0));
            }
            indices.extend_from_slice(&[first, first + 1, first + 2, first, first + 2, first + 3]);
        }
    }
    with_tangents(name, positions, normals, uv0, indices)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::normals::face_normal;

    #[test]
    fn sphere_triangles_face_outward() {
        let mesh = uv_sphere("s", 16, 8);
        for tri in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[tri[k] as usize]);
            let n = face_normal(a, b, c);
            assert!(n.dot((a + b + c) / 3.0) > 0.0, "inward triangle {tri:?}");
        }
        assert!(mesh.positions.iter().all(|p| (p.length() - 1.0).abs() < 1e-6));
    }

    #[test]
    fn cube_triangles_face_outward_along_their_normals() {
        let mesh = unit_cube("c");
        assert_eq!(mesh.triangle_count(), 12);
        for tri in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[tri[k] as usize]);
            let n = face_normal(a, b, c);
            assert!((n - mesh.normals[tri[0] as usize]).length() < 1e-6, "{tri:?}: {n}");
            assert!(n.dot((a + b + c) / 3.0) > 0.0, "inward triangle {tri:?}");
        }
        assert!(mesh.positions.iter().all(|p| p.abs().max_element() == 1.0 && p.abs().min_element() == 1.0));
    }

    #[test]
    fn plane_faces_up() {
        let mesh = ground_plane("g", 4.0, 3);
        assert_eq!(mesh.triangle_count(), 18);
        for tri in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[tri[k] as usize]);
            assert!(face_normal(a, b, c).y > 0.99);
        }
    }
}
