//! builtin:ao: a scene where ambient occlusion matters, lit mostly by ambient light: a
//! sphere resting on the floor (the contact point), a thin crevice between two blocks, a box
//! open at the front (an interior with its corners), and a wall behind meeting the floor.
//!
//! Every mesh has UVs that map it one to one into the unit square (the blocks' faces are laid
//! out in a 3 x 2 atlas), so `blinn bake-ao` and `blinn study ao` bake textures, not vertex AO.

use super::shapes::{ground_plane, uv_sphere};
use super::tangents::generate_tangents;
use super::{Camera, Light, LightKind, LightShadow, Material, Mesh, MeshInstance, Scene};
use glam::{Mat4, Vec2, Vec3};

/// The gap between the two blocks, in scene units: thin against their 1.4 height.
pub const CREVICE_WIDTH: f32 = 0.08;

/// The cube [-1, 1]^3 with a normal per face and each face in its own cell of a 3 x 2 UV
/// atlas (a margin of 4% of a cell around each), so no two faces share a texel.
pub fn atlas_cube(name: &str) -> Mesh {
    let (mut positions, mut normals, mut uv0, mut indices) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut face = 0u32;
    for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
        for sign in [1.0f32, -1.0] {
            let n = axis * sign;
            let u = Vec3::new(axis.y, axis.z, axis.x) * sign;
            let v = n.cross(u);
            let cell = Vec2::new((face % 3) as f32, (face / 3) as f32);
            let first = positions.len() as u32;
            for (a, b) in [(-1.0f32, -1.0f32), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                positions.push(n + u * a + v * b);
                normals.push(n);
                let inside = Vec2::new(a + 1.0, 1.0 - b) * 0.5 * 0.92 + 0.04;
                uv0.push((cell + inside) / Vec2::new(3.0, 2.0));
            }
            indices.extend_from_slice(&[first, first + 1, first + 2, first, first + 2, first + 3]);
            face += 1;
        }
    }
    let tangents = generate_tangents(&positions, &normals, &uv0, &indices);
    Mesh { name: name.into(), positions, normals, uv0, tangents, indices, ..Mesh::default() }
}

/// A block of the atlas cube: `size` wide, tall and deep, standing on `base` (its bottom
/// centre).
fn block(size: Vec3, base: Vec3) -> Mat4 {
    Mat4::from_translation(base + Vec3::Y * size.y * 0.5) * Mat4::from_scale(size * 0.5)
}

pub fn ao_scene() -> Scene {
    let mut scene = Scene { name: "builtin:ao".into(), ambient: Vec3::splat(0.75), ..Default::default() };
    scene.meshes = vec![ground_plane("floor", 10.0, 8), uv_sphere("sphere", 64, 32), atlas_cube("block")];
    let matte = |name: &str, kd: Vec3| Material::blinn_phong(name, kd, kd, Vec3::splat(0.02), 8.0);
    scene.materials = vec![
        matte("floor", Vec3::splat(0.8)),
        matte("sphere", Vec3::new(0.85, 0.72, 0.6)),
        matte("blocks", Vec3::new(0.7, 0.75, 0.82)),
    ];
    let radius = 0.7;
    let mut instances = vec![
        MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY },
        MeshInstance {
            mesh: 1,
            material: 1,
            transform: Mat4::from_translation(Vec3::new(-2.4, radius, 0.6)) * Mat4::from_scale(Vec3::splat(radius)),
        },
    ];
    let mut add_block =
        |size: Vec3, base: Vec3| instances.push(MeshInstance { mesh: 2, material: 2, transform: block(size, base) });
    // The crevice: two blocks CREVICE_WIDTH apart.
    let half_gap = CREVICE_WIDTH * 0.5;
    add_block(Vec3::new(1.0, 1.4, 1.6), Vec3::new(-0.5 - half_gap, 0.0, -0.2));
    add_block(Vec3::new(1.0, 1.4, 1.6), Vec3::new(0.5 + half_gap, 0.0, -0.2));
    // The open box: floor, back, two sides and a roof of 0.06-thick slabs, 1.6 wide, 1.2
    // tall and 1.4 deep inside, open towards the camera.
    let (centre, w, h, d, t) = (Vec3::new(2.6, 0.0, 0.0), 1.6, 1.2, 1.4, 0.06);
    add_block(Vec3::new(w + 2.0 * t, t, d + t), centre + Vec3::new(0.0, 0.0, -t * 0.5));
    add_block(Vec3::new(w + 2.0 * t, h, t), centre + Vec3::new(0.0, t, -d * 0.5 - t * 0.5));
    for side in [-1.0, 1.0] {
        add_block(Vec3::new(t, h, d), centre + Vec3::new(side * (w + t) * 0.5, t, 0.0));
    }
    add_block(Vec3::new(w + 2.0 * t, t, d + t), centre + Vec3::new(0.0, t + h, -t * 0.5));
    // The wall behind everything, meeting the floor along a line.
    add_block(Vec3::new(10.0, 2.4, 0.2), Vec3::new(0.0, 0.0, -2.6));
    scene.instances = instances;
    scene.lights = vec![Light {
        name: "dim key".into(),
        kind: LightKind::Directional { direction: Vec3::new(-0.4, -0.85, -0.35).normalize() },
        color: Vec3::new(1.0, 0.96, 0.9),
        intensity: 0.35,
        range: None,
        shadow: LightShadow::default(),
        attenuation: Default::default(),
    }];
    scene.camera = Some(Camera::look_at(Vec3::new(0.3, 3.0, 6.2), Vec3::new(0.2, 0.5, -0.6), 45.0, 0.1));
    scene
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_atlas_cube_maps_every_face_into_its_own_cell() {
        let mesh = atlas_cube("c");
        let cells: std::collections::BTreeSet<(u32, u32)> = mesh
            .indices
            .chunks_exact(3)
            .map(|t| {
                let centre = (mesh.uv0[t[0] as usize] + mesh.uv0[t[1] as usize] + mesh.uv0[t[2] as usize]) / 3.0;
                ((centre.x * 3.0) as u32, (centre.y * 2.0) as u32)
            })
            .collect();
        assert_eq!(cells.len(), 6);
        assert!(mesh.uv0.iter().all(|u| (0.0..=1.0).contains(&u.x) && (0.0..=1.0).contains(&u.y)));
    }
}
