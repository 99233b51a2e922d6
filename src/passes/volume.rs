//! The volume pass (shaders/volume.comp): after the opaque geometry, every scene volume's
//! box ray-marched per pixel and composited over the HDR target, stopping at the opaque
//! depth, its samples lit by the scene's lights where the volume's look asks for it. One
//! dispatch per volume, in scene order. Its parameters (the box, the look, the
//! march) are a uniform buffer per volume, written once; the camera comes from the frame
//! constants at the frame's dynamic offset, so a moving camera and jittered sub-frames see
//! their own rays.

use super::pass::{FrameResources, Pass};
use super::variants::{VariantKey, VolumeCompVariant};
use crate::error::{Error, Result};
use crate::gpu::descriptors::{BufferBinding, DescriptorSet, SampledImagesBinding};
use crate::gpu::pipeline::{Pipeline, PipelineLayout, Specialization};
use crate::gpu::recording::Recorder;
use crate::gpu::sampler::{Sampler, SamplerInfo};
use crate::gpu::shader::ShaderModule;
use crate::gpu::{Buffer, Context};
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::GpuScene;
use crate::plan::resources::Resource;
use crate::plan::volume::VolumePlan;
use crate::plan::{FramePlan, PassKind};
use crate::scene::volume_look::{SceneVolume, MAX_TRANSFER_POINTS};
use crate::shader_interface::{
    BINDING_COMPUTE_TARGET, BINDING_VOLUME_DATA, BINDING_VOLUME_DEPTH, BINDING_VOLUME_FRAME, BINDING_VOLUME_LIGHTS,
    BINDING_VOLUME_OCCUPANCY, BINDING_VOLUME_PARAMS, SET_COMPUTE, SPEC_LIGHT_COUNT, SPEC_LIGHT_KINDS,
    SPEC_VOLUME_SHADED,
};
use ash::vk;
use bytemuck::{Pod, Zeroable};
use glam::{DMat4, DVec3};

/// shaders/volume.comp's ParamsBlock.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct VolumeParams {
    world_to_box: [[f32; 4]; 4],
    look: [f32; 4],
    march: [f32; 4],
    counts: [u32; 4],
    transfer_x: [[f32; 4]; 4],
    transfer_rgba: [[f32; 4]; MAX_TRANSFER_POINTS],
    dims: [u32; 4],
    shading: [f32; 4],
}

/// Volume `index`'s parameters under the plan's march (plan::volume::VolumePlan).
fn params(volume: &SceneVolume, march: &VolumePlan, index: usize, origin: DVec3) -> Result<VolumeParams> {
    let look = &volume.look;
    if look.transfer.len() > MAX_TRANSFER_POINTS {
        return Err(Error::Unsupported(format!(
            "volume {}: {} transfer points, more than {MAX_TRANSFER_POINTS}",
            volume.name,
            look.transfer.len()
        )));
    }
    // Camera-relative, as every position on the GPU (GpuScene::origin).
    let world_to_box = (DMat4::from_translation(-origin) * volume.box_matrix).inverse().as_mat4();
    let (step, correction) = march.steps.get(index).copied().unwrap_or((1.0, None));
    let mut transfer_x = [[0.0f32; 4]; 4];
    let mut transfer_rgba = [[0.0f32; 4]; MAX_TRANSFER_POINTS];
    for (i, (x, rgba)) in look.transfer.iter().enumerate() {
        transfer_x[i / 4][i % 4] = *x;
        transfer_rgba[i] = rgba.to_array();
    }
    Ok(VolumeParams {
        world_to_box: world_to_box.to_cols_array_2d(),
        look: [look.density, look.brightness, look.offset, look.scale],
        march: [step as f32, march.cutoff, correction.map_or(0.0, |r| r as f32), if march.jitter { 1.0 } else { 0.0 }],
        counts: [
            march.max_steps,
            look.transfer.len() as u32,
            u32::from(march.back_to_front),
            u32::from(march.transfer_before),
        ],
        transfer_x,
        transfer_rgba,
        dims: [volume.data.width, volume.data.height, volume.data.depth, u32::from(march.skipping)],
        shading: look.shading.map_or([0.0; 4], |s| [s.specular, s.shininess, 0.0, 0.0]),
    })
}

/// Volume `index`'s parameters as a uniform buffer (the volume and occupancy passes' binding).
pub fn params_buffer(
    ctx: &Context,
    volume: &SceneVolume,
    (march, index): (&VolumePlan, usize),
    origin: DVec3,
) -> Result<Buffer> {
    let p = params(volume, march, index, origin)?;
    Buffer::upload(
        ctx,
        &format!("volume parameters: {}", volume.name),
        bytemuck::bytes_of(&p),
        vk::BufferUsageFlags::UNIFORM_BUFFER,
    )
}

/// One volume's dispatch: its parameters, the set binding them with its image, and which of
/// the pass's pipelines it uses.
struct Job {
    _params: Buffer,
    set: DescriptorSet,
    pipeline: usize,
}

pub struct VolumePass {
    /// lavapipe (Mesa 22.3.6) crashes in its worker thread when this dispatch runs inside a
    /// pipeline-statistics query and the rays march the whole box (builtin:volume's capture,
    /// no geometry in front): on a CPU device a capture lists the pass without statistics.
    statistics: bool,
    jobs: Vec<Job>,
    _samplers: [Sampler; 2],
    layout: PipelineLayout,
    /// Unlit and lit, each where some volume uses it.
    pipelines: [Option<Pipeline>; 2],
    extent: vk::Extent2D,
}

pub fn sampler(ctx: &Context, filter: vk::Filter, name: &str) -> Result<Sampler> {
    Sampler::new(ctx, name, &SamplerInfo::clamped(filter))
}

impl VolumePass {
    /// The pass over `volumes` (uploaded as the frame's VOLUMES images, in the same order),
    /// compositing into the colour target and reading the depth, as the plan marches them.
    pub fn new(
        ctx: &Context,
        volumes: &[SceneVolume],
        plan: &FramePlan,
        scene: &GpuScene,
        frame: &FrameImages,
    ) -> Result<VolumePass> {
        let Some(march) = &plan.volume else {
            return Err(Error::Unsupported("the volume pass needs the plan's march".into()));
        };
        let (images, grids) = (frame.of(Resource::VOLUMES), frame.of(Resource::VOLUME_OCCUPANCY));
        let (colour, depth) = (frame.colour(), frame.depth());
        let nearest = sampler(ctx, vk::Filter::NEAREST, "volume nearest")?;
        let linear = sampler(ctx, vk::Filter::LINEAR, "volume trilinear")?;
        let data_sampler = if march.nearest { nearest.raw } else { linear.raw };
        let compute = vk::ShaderStageFlags::COMPUTE;
        let mut jobs = Vec::with_capacity(volumes.len());
        for (i, (volume, image)) in volumes.iter().zip(images).enumerate() {
            let uniform = params_buffer(ctx, volume, (march, i), scene.origin)?;
            // Without skipping the shader never reads the grid; the volume stands in for it.
            let grid = grids.get(i).unwrap_or(image);
            let set = DescriptorSet::new(
                ctx,
                &format!("volume: {}", volume.name),
                &[
                    BufferBinding {
                        binding: BINDING_VOLUME_FRAME,
                        kind: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
                        stages: compute,
                        buffer: &scene.frame,
                        range: scene.frame_stride(),
                    },
                    BufferBinding {
                        binding: BINDING_VOLUME_PARAMS,
                        kind: vk::DescriptorType::UNIFORM_BUFFER,
                        stages: compute,
                        buffer: &uniform,
                        range: vk::WHOLE_SIZE,
                    },
                    BufferBinding {
                        binding: BINDING_VOLUME_LIGHTS,
                        kind: vk::DescriptorType::UNIFORM_BUFFER,
                        stages: compute,
                        buffer: &scene.lights,
                        range: vk::WHOLE_SIZE,
                    },
                ],
                &[
                    SampledImagesBinding {
                        binding: BINDING_VOLUME_DEPTH,
                        stages: compute,
                        images: vec![(depth.view(), nearest.raw)],
                        storage: false,
                    },
                    SampledImagesBinding {
                        binding: BINDING_VOLUME_DATA,
                        stages: compute,
                        images: vec![(image.view(), data_sampler)],
                        storage: false,
                    },
                    SampledImagesBinding {
                        binding: BINDING_COMPUTE_TARGET,
                        stages: compute,
                        images: vec![(colour.view(), vk::Sampler::null())],
                        storage: true,
                    },
                    SampledImagesBinding {
                        binding: BINDING_VOLUME_OCCUPANCY,
                        stages: compute,
                        images: vec![(grid.view(), nearest.raw)],
                        storage: false,
                    },
                ],
            )?;
            let lit = march.lit.get(i).copied().unwrap_or(false);
            jobs.push(Job { _params: uniform, set, pipeline: usize::from(lit) });
        }
        let Some(first) = jobs.first() else {
            return Err(Error::Unsupported("the volume pass needs a volume".into()));
        };
        let layout = PipelineLayout::new(ctx, "volume layout", &[first.set.layout], 0)?;
        let variant = VolumeCompVariant { rgba32f: colour.format() == vk::Format::R32G32B32A32_SFLOAT };
        let module = ShaderModule::new("volume.comp", variant.spirv())?;
        // The lightings the volumes use, each with the light array's size and loop bound, as
        // in the forward shaders.
        let mut pipelines = [None, None];
        for lit in [false, true] {
            if !jobs.iter().any(|j| j.pipeline == usize::from(lit)) {
                continue;
            }
            let constants = Specialization::from_pairs(&[
                (SPEC_VOLUME_SHADED, u32::from(lit)),
                (SPEC_LIGHT_COUNT, plan.facts.light_count),
                (SPEC_LIGHT_KINDS, plan.light_kinds),
            ]);
            let name = if lit { "volume (lit)" } else { "volume" };
            pipelines[usize::from(lit)] = Some(Pipeline::compute(ctx, name, &module, &layout, &constants)?);
        }
        let statistics = ctx.info().kind != crate::gpu::device_select::DeviceKind::Cpu;
        Ok(VolumePass { statistics, jobs, _samplers: [nearest, linear], layout, pipelines, extent: colour.extent() })
    }
}

impl Pass for VolumePass {
    fn kind(&self) -> PassKind {
        PassKind::Volume
    }

    fn takes_statistics(&self) -> bool {
        self.statistics
    }

    /// One step per volume: each composites over the one before, so the executor's barrier
    /// between steps (the plan's uses again: the colour target written once more) orders
    /// their writes.
    fn steps(&self, _frame: &FrameResources) -> u32 {
        self.jobs.len() as u32
    }

    fn record(&self, step: u32, rec: &Recorder, frame: &FrameResources) {
        let Some(job) = self.jobs.get(step as usize) else { return };
        let Some(pipeline) = &self.pipelines[job.pipeline] else { return };
        // The depth and the volume are sampled, the colour target composited in GENERAL.
        let groups = [self.extent.width.div_ceil(8), self.extent.height.div_ceil(8), 1];
        rec.compute((pipeline, &self.layout), (SET_COMPUTE, &job.set, &[frame.frame_offset]), &[], groups);
    }
}
