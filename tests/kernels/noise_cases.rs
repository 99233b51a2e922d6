//! Runs shaders/noise_cases.comp: the GLSL improved noise (shaders/include/noise.glsl) and its
//! gradient at points chosen by the caller, through the float path or with the cell split off
//! in integers.

use ash::vk;
use blinn::gpu::descriptors::{BufferBinding, DescriptorSet};
use blinn::gpu::{Buffer, Context};
use blinn::shader_interface::BINDING_CASES_TABLE;
use blinn::shaders;
use blinn::Result;
use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Vec3, Vec4};
use gpu_allocator::MemoryLocation;

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct NoiseCase {
    point: [f32; 4],
    cell: [u32; 4],
    octave: [f32; 4],
}

const _: () = assert!(size_of::<NoiseCase>() == 48);

/// NoiseCase.point.w: the shader's PATH_* codes.
const PATH_SPLIT: f32 = 1.0;
const PATH_FBM: f32 = 2.0;
const PATH_TURBULENCE: f32 = 3.0;

impl NoiseCase {
    /// The float path: noise at `p` as the shader sees it (rounded to float32).
    pub fn at(p: Vec3) -> NoiseCase {
        NoiseCase { point: [p.x, p.y, p.z, 0.0], cell: [0; 4], octave: [0.0; 4] }
    }

    /// The split path: the cell floor(p) in integers (its low eight bits, as two's complement)
    /// and the fraction p - floor(p), both taken in f64, so that p may be far past what float32
    /// resolves.
    pub fn split(p: DVec3) -> NoiseCase {
        let c = p.floor();
        let f = (p - c).as_vec3();
        let low = |v: f64| (v.rem_euclid(256.0)) as u32;
        NoiseCase { point: [f.x, f.y, f.z, PATH_SPLIT], cell: [low(c.x), low(c.y), low(c.z), 0], octave: [0.0; 4] }
    }

    /// fBm, or turbulence, of `count` octaves at `p` (float path): octave i at p lacunarity^i,
    /// weighted gain^i and faded at `footprint` (0: not at all).
    pub fn octaves(p: Vec3, (count, lacunarity, gain): (u32, f32, f32), turbulence: bool, footprint: f32) -> NoiseCase {
        let path = if turbulence { PATH_TURBULENCE } else { PATH_FBM };
        NoiseCase { point: [p.x, p.y, p.z, path], cell: [0, 0, 0, count], octave: [lacunarity, gain, footprint, 0.0] }
    }
}

/// (noise, gradient) of each case as the GPU computes it: x the value, yzw the gradient.
pub fn evaluate(ctx: &Context, cases: &[NoiseCase]) -> Result<Vec<Vec4>> {
    if cases.is_empty() {
        return Ok(Vec::new());
    }
    let input = Buffer::upload(ctx, "noise cases", bytemuck::cast_slice(cases), vk::BufferUsageFlags::STORAGE_BUFFER)?;
    let output = Buffer::new(
        ctx,
        "noise results",
        (cases.len() * 16) as u64,
        vk::BufferUsageFlags::STORAGE_BUFFER,
        MemoryLocation::GpuToCpu,
    )?;
    let words = blinn::scene::noise_table::packed_words();
    let table =
        Buffer::upload(ctx, "noise permutation", bytemuck::cast_slice(&words), vk::BufferUsageFlags::UNIFORM_BUFFER)?;
    let [cases_binding, results_binding] = super::case_bindings(&input, &output);
    let table_binding = BufferBinding {
        binding: BINDING_CASES_TABLE,
        kind: vk::DescriptorType::UNIFORM_BUFFER,
        stages: vk::ShaderStageFlags::COMPUTE,
        buffer: &table,
        range: vk::WHOLE_SIZE,
    };
    let set = DescriptorSet::new(ctx, "noise cases", &[cases_binding, results_binding, table_binding], &[])?;
    let count = cases.len() as u32;
    super::dispatch_cases(ctx, "noise cases", shaders::NOISE_CASES_COMP, &set, [count, 0, 0, 0])?;
    let floats: &[f32] = bytemuck::cast_slice(output.read_bytes()?);
    Ok(floats.chunks_exact(4).map(Vec4::from_slice).collect())
}
