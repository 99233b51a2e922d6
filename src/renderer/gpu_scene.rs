//! The GPU copy of a scene: one vertex and one index buffer for all meshes, the draw, light and
//! frame buffers, and the descriptor set that binds them (layout in bindings.glsl).

use super::layout::{GpuDraw, GpuFrame, GpuLight, GpuVertex};
use crate::error::Result;
use crate::gpu::descriptors::{BufferBinding, DescriptorSet};
use crate::gpu::{Buffer, Context};
use crate::projection::view_projection;
use crate::scene::{Camera, Scene};
use ash::vk;
use glam::Vec3;

/// Where one mesh instance lives in the shared buffers.
#[derive(Clone, Copy, Debug)]
pub struct DrawRange {
    pub draw_index: u32,
    pub first_index: u32,
    pub index_count: u32,
    pub base_vertex: i32,
}

pub struct GpuScene {
    pub vertices: Buffer,
    pub indices: Buffer,
    pub draws: Buffer,
    pub lights: Buffer,
    pub frame: Buffer,
    pub descriptors: DescriptorSet,
    pub ranges: Vec<DrawRange>,
    /// Bytes uploaded, for timings.
    pub uploaded_bytes: u64,
}

impl GpuScene {
    pub fn upload(ctx: &Context, scene: &Scene, camera: &Camera, ambient: Vec3, aspect: f32) -> Result<GpuScene> {
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        let mut mesh_ranges = Vec::new();
        for mesh in &scene.meshes {
            mesh_ranges.push((indices.len() as u32, mesh.indices.len() as u32, vertices.len() as i32));
            vertices.extend(mesh.positions.iter().zip(&mesh.normals).map(|(p, n)| GpuVertex::new(*p, *n)));
            indices.extend_from_slice(&mesh.indices);
        }
        let mut draws = Vec::new();
        let mut ranges = Vec::new();
        for (i, inst) in scene.instances.iter().enumerate() {
            draws.push(GpuDraw::new(inst.transform, &scene.materials[inst.material]));
            let (first_index, index_count, base_vertex) = mesh_ranges[inst.mesh];
            ranges.push(DrawRange { draw_index: i as u32, first_index, index_count, base_vertex });
        }
        let mut lights: Vec<GpuLight> = scene.lights.iter().map(GpuLight::new).collect();
        let light_count = lights.len() as u32;
        // Storage buffers cannot be empty: pad with one unused element.
        pad_one(&mut vertices);
        pad_one(&mut indices);
        pad_one(&mut draws);
        pad_one(&mut lights);
        let frame = GpuFrame {
            view_proj: view_projection(camera, aspect).to_cols_array_2d(),
            eye: [camera.eye.x, camera.eye.y, camera.eye.z, 1.0],
            ambient: [ambient.x, ambient.y, ambient.z, 0.0],
            counts: [light_count, 0, 0, 0],
        };

        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let vertices = Buffer::upload(ctx, "scene vertices", bytemuck::cast_slice(&vertices), storage)?;
        let indices = Buffer::upload(
            ctx,
            "scene indices",
            bytemuck::cast_slice(&indices),
            storage | vk::BufferUsageFlags::INDEX_BUFFER,
        )?;
        let draws = Buffer::upload(ctx, "scene draws", bytemuck::cast_slice(&draws), storage)?;
        let lights = Buffer::upload(ctx, "scene lights", bytemuck::cast_slice(&lights), storage)?;
        let frame =
            Buffer::upload(ctx, "frame constants", bytemuck::bytes_of(&frame), vk::BufferUsageFlags::UNIFORM_BUFFER)?;
        let uploaded_bytes = vertices.size() + indices.size() + draws.size() + lights.size() + frame.size();

        let all = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
        let ssbo = vk::DescriptorType::STORAGE_BUFFER;
        let descriptors = DescriptorSet::new(
            ctx,
            "scene descriptors",
            &[
                BufferBinding { binding: 0, kind: vk::DescriptorType::UNIFORM_BUFFER, stages: all, buffer: &frame },
                BufferBinding { binding: 1, kind: ssbo, stages: all, buffer: &lights },
                BufferBinding { binding: 2, kind: ssbo, stages: all, buffer: &draws },
                BufferBinding { binding: 3, kind: ssbo, stages: vk::ShaderStageFlags::VERTEX, buffer: &vertices },
                BufferBinding { binding: 4, kind: ssbo, stages: vk::ShaderStageFlags::VERTEX, buffer: &indices },
            ],
        )?;
        Ok(GpuScene { vertices, indices, draws, lights, frame, descriptors, ranges, uploaded_bytes })
    }
}

fn pad_one<T: bytemuck::Zeroable>(v: &mut Vec<T>) {
    if v.is_empty() {
        v.push(T::zeroed());
    }
}
