//! Host mirrors of the GLSL structs in shaders/include/bindings.glsl. Every field is a vec4 or
//! mat4 so that std140 and std430 agree with #[repr(C)]; the asserts below keep it that way.

use crate::scene::{Light, LightKind, Material};
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};
use std::mem::{offset_of, size_of};

pub const LIGHT_POINT: u32 = 0;
pub const LIGHT_DIRECTIONAL: u32 = 1;

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuLight {
    pub position: [f32; 4],
    pub radiance: [f32; 4],
    pub kind: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuMaterial {
    pub ka: [f32; 4],
    pub kd: [f32; 4],
    pub ks_shininess: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuDraw {
    pub model: [[f32; 4]; 4],
    pub normal_matrix: [[f32; 4]; 4],
    pub material: GpuMaterial,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuVertex {
    pub position: [f32; 4],
    pub normal: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuFrame {
    pub view_proj: [[f32; 4]; 4],
    pub eye: [f32; 4],
    pub ambient: [f32; 4],
    pub counts: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct PushConstants {
    pub draw_index: u32,
    pub first_index: u32,
    pub base_vertex: i32,
    pub pad: u32,
}

const _: () = {
    assert!(size_of::<GpuLight>() == 48);
    assert!(size_of::<GpuMaterial>() == 48);
    assert!(size_of::<GpuDraw>() == 176);
    assert!(offset_of!(GpuDraw, normal_matrix) == 64);
    assert!(offset_of!(GpuDraw, material) == 128);
    assert!(size_of::<GpuVertex>() == 32);
    assert!(size_of::<GpuFrame>() == 112);
    assert!(offset_of!(GpuFrame, eye) == 64);
    assert!(offset_of!(GpuFrame, counts) == 96);
    assert!(size_of::<PushConstants>() == 16);
};

fn v4(v: Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

impl GpuLight {
    pub fn new(light: &Light) -> GpuLight {
        let (position, kind) = match light.kind {
            LightKind::Point { position } => (position, LIGHT_POINT),
            // The shader wants the unit direction toward the light.
            LightKind::Directional { direction } => (-direction.normalize_or_zero(), LIGHT_DIRECTIONAL),
        };
        GpuLight { position: v4(position, 1.0), radiance: v4(light.radiance(), 0.0), kind: [kind, 0, 0, 0] }
    }
}

impl GpuMaterial {
    pub fn new(m: &Material) -> GpuMaterial {
        GpuMaterial { ka: v4(m.ka, 0.0), kd: v4(m.kd, 0.0), ks_shininess: v4(m.ks, m.shininess) }
    }
}

impl GpuDraw {
    pub fn new(model: Mat4, material: &Material) -> GpuDraw {
        // Normals transform by the inverse transpose; a singular transform (zero scale) would
        // give Inf, so it falls back to the identity and the draw is degenerate anyway.
        let normal = if model.determinant().abs() > 1e-30 { model.inverse().transpose() } else { Mat4::IDENTITY };
        GpuDraw {
            model: model.to_cols_array_2d(),
            normal_matrix: normal.to_cols_array_2d(),
            material: GpuMaterial::new(material),
        }
    }
}

impl GpuVertex {
    pub fn new(position: Vec3, normal: Vec3) -> GpuVertex {
        GpuVertex { position: v4(position, 1.0), normal: v4(normal, 0.0) }
    }
}
