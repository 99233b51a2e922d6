//! Small compute kernels that run the renderer's shader code on explicit inputs, for the tests
//! that need the GPU's exact answer for a given case. They live with the tests, not in the
//! library: nothing the program ships calls them. Their shaders are compiled by build.rs
//! with the others (`blinn::shaders`), since they include the renderer's GLSL.
#![allow(dead_code)] // each test binary uses one or two of the kernels

pub mod ewa;
pub mod noise_cases;
pub mod shading_cases;
pub mod shadow_cases;
pub mod volume_cases;

use ash::vk;
use blinn::gpu::descriptors::{BufferBinding, DescriptorSet};
use blinn::gpu::pipeline::{Pipeline, PipelineLayout, Specialization};
use blinn::gpu::recording::Recorder;
use blinn::gpu::shader::ShaderModule;
use blinn::gpu::Buffer;
use blinn::gpu::Context;
use blinn::shader_interface::{BINDING_CASES, BINDING_RESULTS, SET_COMPUTE};
use blinn::Result;

/// Workgroup size of every case kernel (`local_size_x` in their shaders).
const WORKGROUP: u32 = 64;

/// Runs compute shader `spirv` over `count` cases with descriptor set `set` and the push
/// constants `push` (x is the count by convention), then makes its storage writes visible to
/// the host; returns when the GPU is done.
fn dispatch_cases(ctx: &Context, name: &str, spirv: &[u8], set: &DescriptorSet, push: [u32; 4]) -> Result<()> {
    let layout = PipelineLayout::new(ctx, &format!("{name} layout"), &[set.layout], 16)?;
    let module = ShaderModule::new(name, spirv)?;
    let pipeline = Pipeline::compute(ctx, name, &module, &layout, &Specialization::none())?;
    ctx.submit_and_wait(name, |cmd| {
        let mut to_host = blinn::gpu::BarrierBatch::default();
        to_host.compute_to_host();
        // SAFETY: `cmd` is recording, and every object is alive until the submission
        // completes (it is waited on).
        let rec = unsafe { Recorder::new(ctx, cmd) };
        let groups = [push[0].div_ceil(WORKGROUP), 1, 1];
        rec.compute((&pipeline, &layout), (SET_COMPUTE, set, &[]), bytemuck::cast_slice(&push), groups);
        to_host.record(ctx, cmd);
        Ok(())
    })
}

/// The two storage buffers every case kernel binds: its cases and its results.
fn case_bindings<'a>(cases: &'a Buffer, results: &'a Buffer) -> [BufferBinding<'a>; 2] {
    let binding = |binding, buffer| BufferBinding {
        binding,
        kind: vk::DescriptorType::STORAGE_BUFFER,
        stages: vk::ShaderStageFlags::COMPUTE,
        buffer,
        range: vk::WHOLE_SIZE,
    };
    [binding(BINDING_CASES, cases), binding(BINDING_RESULTS, results)]
}
