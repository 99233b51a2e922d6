//! The scene's geometry in the shared buffers: every mesh's vertices and indices one after
//! another, and the draw ranges in drawing order: opaque instances in the scene's order, then
//! blended ones back to front. A batch of instances (scene::draw_batches) is one
//! instanced draw: instance k reads its constants at `draw_index + k` (gl_InstanceIndex).

use super::layout::{GpuDraw, GpuVertex};
use crate::scene::draw_batches::draw_batches;
use crate::scene::{AlphaMode, Camera, Mesh, Scene};
use ash::vk;
use glam::{DMat4, DVec3, Vec2, Vec3, Vec4};

/// One draw: where its mesh lives in the shared buffers, and its instances' constants.
#[derive(Clone, Copy, Debug)]
pub struct DrawRange {
    /// The first instance's draw constants; instance k's are at `draw_index + k`.
    pub draw_index: u32,
    /// How many instances the draw makes, at least 1.
    pub instance_count: u32,
    pub first_index: u32,
    pub index_count: u32,
    pub base_vertex: i32,
    /// The scene's material index (which forward pipeline draws it).
    pub material: usize,
    /// The scene's mesh index.
    pub mesh: usize,
    /// Drawn without culling, back faces shaded with the normal flipped.
    pub double_sided: bool,
    /// The transform's determinant is negative: front faces are clockwise.
    pub mirrored: bool,
    /// Alpha-blended: drawn after the opaque ranges, back to front.
    pub blend: bool,
}

impl DrawRange {
    /// The cull mode and front face the range is drawn with. glTF: a transform with a
    /// negative determinant makes the front faces clockwise. Counter-clockwise stays
    /// counter-clockwise in Vulkan's framebuffer because the projection flips Y.
    pub fn faces(&self) -> (vk::CullModeFlags, vk::FrontFace) {
        let cull = if self.double_sided { vk::CullModeFlags::NONE } else { vk::CullModeFlags::BACK };
        let front = if self.mirrored { vk::FrontFace::CLOCKWISE } else { vk::FrontFace::COUNTER_CLOCKWISE };
        (cull, front)
    }
}

/// Where one mesh lies in the shared buffers.
#[derive(Clone, Copy, Debug)]
pub struct MeshRange {
    pub first_index: u32,
    pub index_count: u32,
    pub base_vertex: i32,
}

/// Every mesh's vertices and indices, one mesh after another.
pub struct Geometry {
    pub vertices: Vec<GpuVertex>,
    pub indices: Vec<u32>,
    /// Per scene mesh.
    pub meshes: Vec<MeshRange>,
}

pub fn geometry(scene: &Scene) -> Geometry {
    let mut g = Geometry { vertices: Vec::new(), indices: Vec::new(), meshes: Vec::new() };
    for mesh in &scene.meshes {
        g.meshes.push(MeshRange {
            first_index: g.indices.len() as u32,
            index_count: mesh.indices.len() as u32,
            base_vertex: g.vertices.len() as i32,
        });
        g.vertices.extend(mesh_vertices(mesh));
        g.indices.extend_from_slice(&mesh.indices);
    }
    g
}

/// Each instance's draw constants (in scene order, indexed by `draw_index`), its model
/// matrix taking it to positions relative to `origin` (composed in f64), and the draw ranges
/// in drawing order: one per batch of scene::draw_batches. Blended instances are
/// sorted back to front by the depth of their bounds' centre along the camera's view
/// direction.
pub fn draws(scene: &Scene, meshes: &[MeshRange], camera: &Camera, origin: DVec3) -> (Vec<GpuDraw>, Vec<DrawRange>) {
    let draws = scene
        .instances
        .iter()
        .map(|inst| {
            let relative = DMat4::from_translation(-origin) * inst.transform.as_dmat4();
            GpuDraw::new(relative.as_mat4(), inst.material as u32)
        })
        .collect();
    let mut ranges = Vec::new();
    let forward = (camera.target - camera.eye).normalize_or_zero();
    let mut depths = Vec::new();
    for batch in draw_batches(scene) {
        let i = batch.start;
        let inst = &scene.instances[i];
        let MeshRange { first_index, index_count, base_vertex } = meshes[inst.mesh];
        let material = &scene.materials[inst.material];
        ranges.push(DrawRange {
            draw_index: i as u32,
            instance_count: batch.len() as u32,
            first_index,
            index_count,
            base_vertex,
            material: inst.material,
            mesh: inst.mesh,
            double_sided: material.double_sided,
            mirrored: inst.transform.determinant() < 0.0,
            blend: material.alpha_mode == AlphaMode::Blend,
        });
        let centre = inst.transform.transform_point3(mesh_centre(&scene.meshes[inst.mesh]));
        depths.push((centre - camera.eye).dot(forward));
    }
    let mut order: Vec<usize> = (0..ranges.len()).collect();
    // Stable: opaque ranges keep the scene's order; blended go last, farthest first.
    order.sort_by(|&a, &b| match (ranges[a].blend, ranges[b].blend) {
        (true, true) => depths[b].total_cmp(&depths[a]),
        (x, y) => x.cmp(&y),
    });
    (draws, order.into_iter().map(|i| ranges[i]).collect())
}

fn mesh_vertices(mesh: &Mesh) -> impl Iterator<Item = GpuVertex> + '_ {
    let at = |v: &Vec<Vec2>, i: usize| v.get(i).copied().unwrap_or(Vec2::ZERO);
    (0..mesh.positions.len()).map(move |i| {
        GpuVertex::new(
            mesh.positions[i],
            mesh.normals.get(i).copied().unwrap_or(Vec3::ZERO),
            mesh.tangents.get(i).copied().unwrap_or(Vec4::ZERO),
            [at(&mesh.uv0, i), at(&mesh.uv1, i)],
            mesh.colors.get(i).copied().unwrap_or(Vec4::ONE),
            mesh.ao.get(i).copied().unwrap_or(1.0),
        )
    })
}

fn mesh_centre(mesh: &Mesh) -> Vec3 {
    let mut points = mesh.positions.iter();
    let Some(&first) = points.next() else { return Vec3::ZERO };
    let (lo, hi) = points.fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    (lo + hi) * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mesh(colors: usize, ao: usize) -> Mesh {
        Mesh { positions: vec![Vec3::ZERO; 3], colors: vec![Vec4::ONE; colors], ao: vec![0.5; ao], ..Mesh::default() }
    }

    #[test]
    fn a_mesh_without_a_stream_gets_ones() {
        // What the forward shader assumes where VERTEX_COLORS or VERTEX_AO is off.
        let without = mesh(0, 0);
        let with = mesh(3, 3);
        for v in mesh_vertices(&without) {
            assert_eq!((v.color, v.normal[3]), ([1.0; 4], 1.0));
        }
        for v in mesh_vertices(&with) {
            assert_eq!((v.color, v.normal[3]), ([1.0; 4], 0.5));
        }
    }
}
