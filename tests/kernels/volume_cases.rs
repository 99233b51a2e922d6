//! Runs shaders/volume_cases.comp: a 3D image sampled through a given sampler at explicit
//! coordinates and levels, or read texel by texel, for tests of the volume path (upload,
//! mips, address modes).

use ash::vk;
use blinn::gpu::descriptors::{DescriptorSet, SampledImagesBinding};
use blinn::gpu::sampler::Sampler;
use blinn::gpu::{Buffer, Context, Image};
use blinn::shader_interface::BINDING_CASES_TEXTURE;
use blinn::shaders;
use blinn::Result;
use glam::{Vec3, Vec4};
use gpu_allocator::MemoryLocation;

/// Where to read: coordinates and level.
#[derive(Clone, Copy, Debug)]
pub enum VolumeRead {
    /// textureLod at texture coordinates `at` (0..1 across the volume) and level `lod`.
    Sample { at: Vec3, lod: f32 },
    /// texelFetch of texel (x, y, z) of level `level`.
    Fetch { texel: [u32; 3], level: u32 },
}

/// Each read of `image` (which must be in use SampledByCompute) through `sampler`. Samples and
/// fetches run in separate dispatches.
pub fn read(ctx: &Context, image: &Image, sampler: &Sampler, reads: &[VolumeRead]) -> Result<Vec<Vec4>> {
    let mut out = vec![Vec4::ZERO; reads.len()];
    for fetch in [false, true] {
        let picked: Vec<(usize, [f32; 4])> = reads
            .iter()
            .enumerate()
            .filter_map(|(i, r)| match (*r, fetch) {
                (VolumeRead::Sample { at, lod }, false) => Some((i, [at.x, at.y, at.z, lod])),
                (VolumeRead::Fetch { texel: [x, y, z], level }, true) => {
                    Some((i, [x as f32, y as f32, z as f32, level as f32]))
                }
                _ => None,
            })
            .collect();
        if picked.is_empty() {
            continue;
        }
        let cases: Vec<[f32; 4]> = picked.iter().map(|(_, c)| *c).collect();
        let input =
            Buffer::upload(ctx, "volume cases", bytemuck::cast_slice(&cases), vk::BufferUsageFlags::STORAGE_BUFFER)?;
        let output = Buffer::new(
            ctx,
            "volume results",
            (cases.len() * 16) as u64,
            vk::BufferUsageFlags::STORAGE_BUFFER,
            MemoryLocation::GpuToCpu,
        )?;
        let set = DescriptorSet::new(
            ctx,
            "volume cases",
            &super::case_bindings(&input, &output),
            &[SampledImagesBinding {
                binding: BINDING_CASES_TEXTURE,
                stages: vk::ShaderStageFlags::COMPUTE,
                images: vec![(image.view(), sampler.raw)],
                storage: false,
            }],
        )?;
        let push = [cases.len() as u32, u32::from(fetch), 0, 0];
        super::dispatch_cases(ctx, "volume cases", shaders::VOLUME_CASES_COMP, &set, push)?;
        let floats: &[f32] = bytemuck::cast_slice(output.read_bytes()?);
        for ((i, _), v) in picked.iter().zip(floats.chunks_exact(4)) {
            out[*i] = Vec4::from_slice(v);
        }
    }
    Ok(out)
}
