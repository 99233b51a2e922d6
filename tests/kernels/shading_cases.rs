//! Runs shaders/shading_cases.comp: the Blinn-Phong code of the forward pass, one light term
//! per case, on inputs chosen by the caller (hard cases included).

use ash::vk;
use blinn::gpu::descriptors::DescriptorSet;
use blinn::gpu::{Buffer, Context};
use blinn::gpu_scene::layout::{GpuBlinnPhong, GpuLight};
use blinn::scene::{Light, Material};
use blinn::shaders;
use blinn::Result;
use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use gpu_allocator::MemoryLocation;

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ShadingCase {
    pub position: [f32; 4],
    pub normal: [f32; 4],
    pub eye: [f32; 4],
    pub light: GpuLight,
    pub material: GpuBlinnPhong,
}

const _: () = assert!(size_of::<ShadingCase>() == 304);

impl ShadingCase {
    pub fn new(position: Vec3, normal: Vec3, eye: Vec3, light: &Light, material: &Material) -> ShadingCase {
        let v = |v: Vec3| [v.x, v.y, v.z, 0.0];
        ShadingCase {
            position: v(position),
            normal: v(normal),
            eye: v(eye),
            light: GpuLight::new(light, glam::DVec3::ZERO),
            material: GpuBlinnPhong::of(material),
        }
    }
}

/// The diffuse + specular term of each case as the GPU computes it.
pub fn evaluate(ctx: &Context, cases: &[ShadingCase]) -> Result<Vec<Vec3>> {
    if cases.is_empty() {
        return Ok(Vec::new());
    }
    let input =
        Buffer::upload(ctx, "shading cases", bytemuck::cast_slice(cases), vk::BufferUsageFlags::STORAGE_BUFFER)?;
    let output = Buffer::new(
        ctx,
        "shading results",
        (cases.len() * 16) as u64,
        vk::BufferUsageFlags::STORAGE_BUFFER,
        MemoryLocation::GpuToCpu,
    )?;
    let set = DescriptorSet::new(ctx, "shading cases", &super::case_bindings(&input, &output), &[])?;
    let count = cases.len() as u32;
    super::dispatch_cases(ctx, "shading cases", shaders::SHADING_CASES_COMP, &set, [count, 0, 0, 0])?;
    let floats: &[f32] = bytemuck::cast_slice(output.read_bytes()?);
    Ok(floats.chunks_exact(4).map(|c| Vec3::new(c[0], c[1], c[2])).collect())
}
