//! The GPU copy of a scene: one vertex and one index buffer for all meshes, the draw, material,
//! light and frame buffers, the textures with their samplers, and the descriptor set that binds
//! them (numbers in src/shader_interface.rs, layouts in shaders/include/bindings.glsl).

pub mod conv;
pub mod descriptors;
pub mod draws;
pub mod environment;
pub mod images;
pub mod layout;
pub mod lights;
pub mod shadow_maps;
pub mod texture_set;
pub mod textures;
pub mod volumes;

use crate::error::{Error, Result};
use crate::gpu::descriptors::{DescriptorSet, DYNAMIC_SLOTS};
use crate::gpu::{Buffer, Context};
use crate::plan::resources::Resource;
use crate::plan::FramePlan;
use crate::projection::view_projection;
use crate::scene::{Camera, Scene};
use ash::vk;
pub use draws::DrawRange;
use glam::{DVec3, Vec3};
use images::FrameImages;
use layout::{GpuFrame, GpuLight, GpuMaterial};
use shadow_maps::ShadowMaps;
use texture_set::TextureSet;

/// The scene's buffers and the descriptor sets that bind them with the frame's images.
pub struct GpuScene {
    pub vertices: Buffer,
    pub indices: Buffer,
    pub draws: Buffer,
    /// One material per slot of `material_stride` bytes, bound by dynamic offset.
    pub materials: Buffer,
    material_stride: u64,
    /// Set 1: the draw's material (`material_offset`).
    pub material_set: DescriptorSet,
    pub lights: Buffer,
    pub frame: Buffer,
    /// The frame constants as uploaded without jitter; `set_jitter` rewrites `frame`.
    frame_constants: GpuFrame,
    /// Bytes between the frame-constant slots of `frame`.
    frame_stride: u64,
    pub descriptors: DescriptorSet,
    /// The draws, opaque first, then blended back to front.
    pub ranges: Vec<DrawRange>,
    /// Names for captures, by scene index.
    pub names: SceneNames,
    /// Bytes uploaded, for timings.
    pub uploaded_bytes: u64,
    /// What every position on the GPU is relative to (render_origin).
    pub origin: DVec3,
    /// The forward pass's clear colour (Scene::background, else scene::DEFAULT_BACKGROUND).
    pub clear_colour: [f32; 4],
    /// The baked solid volumes' sampler (trilinear within level 0, clamped to the box).
    pub solid_sampler: Option<crate::gpu::sampler::Sampler>,
    /// The SSAO image's sampler (bilinear, clamped): a half-resolution AO is upsampled.
    pub ao_sampler: Option<crate::gpu::sampler::Sampler>,
}

/// Mesh and material names, by scene index, for captures.
#[derive(Clone, Debug, Default)]
pub struct SceneNames {
    pub meshes: Vec<String>,
    pub materials: Vec<String>,
}

impl SceneNames {
    pub fn mesh(&self, i: usize) -> String {
        self.meshes.get(i).cloned().unwrap_or_default()
    }

    pub fn material(&self, i: usize) -> String {
        self.materials.get(i).cloned().unwrap_or_default()
    }
}

/// What the upload needs beyond the scene: the plan (its view, ambient light, shadow bias,
/// debug light) and the GPU objects made before it.
pub struct UploadParams<'a> {
    pub plan: &'a FramePlan,
    pub shadows: &'a ShadowMaps,
    pub environment: &'a environment::EnvironmentMaps,
    pub textures: &'a TextureSet,
    /// `--solid baked`: per baked volume, its material and object-space box (corner, size).
    pub baked: &'a [(usize, Vec3, Vec3)],
}

impl GpuScene {
    /// Uploads the buffers and binds them, with `images`, in the scene's descriptor set.
    pub fn upload(ctx: &Context, scene: &Scene, params: &UploadParams, images: &FrameImages) -> Result<GpuScene> {
        let camera = &params.plan.view.camera;
        let origin = render_origin(camera);
        let draws::Geometry { mut vertices, mut indices, meshes } = draws::geometry(scene);
        let (mut draw_constants, ranges) = draws::draws(scene, &meshes, camera, origin);
        let mut materials: Vec<GpuMaterial> =
            scene.materials.iter().map(|m| GpuMaterial::new(m, &scene.textures)).collect();
        for (volume, &(m, corner, size)) in params.baked.iter().enumerate() {
            materials[m].solid_box_min = [corner.x, corner.y, corner.z, (volume + 1) as f32];
            materials[m].solid_box_size = [size.x, size.y, size.z, 0.0];
        }
        let mut lights: Vec<GpuLight> = scene.lights.iter().map(|l| GpuLight::new(l, origin)).collect();
        let shadows = params.shadows;
        for (index, map) in shadows.maps.iter().enumerate() {
            lights[map.light].set_shadow(map, index as u32, params.plan.shadow.bias.2);
        }
        let light_count = lights.len() as u32;
        let slots = lights::LightSlots::of(&lights);
        let mut lights = slots.arrange(&lights);
        check_light_capacity(lights.len(), ctx.info().max_uniform_buffer_range)?;
        // Buffers cannot be empty: pad with one unused element.
        pad_one(&mut vertices);
        pad_one(&mut indices);
        pad_one(&mut draw_constants);
        pad_one(&mut materials);
        pad_one(&mut lights);
        let frame_constants =
            frame_constants(params.plan, light_count, slots.slot_of(params.plan.debug_light) as u32, origin);

        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let index_usage = storage | vk::BufferUsageFlags::INDEX_BUFFER;
        let uniform = vk::BufferUsageFlags::UNIFORM_BUFFER;
        let align = ctx.info().min_uniform_buffer_offset_alignment.max(1);
        let material_stride = (size_of::<GpuMaterial>() as u64).div_ceil(align) * align;
        let frame_stride = (size_of::<GpuFrame>() as u64).div_ceil(align) * align;
        let buffers = descriptors::SceneBuffers {
            vertices: Buffer::upload(ctx, "scene vertices", bytemuck::cast_slice(&vertices), storage)?,
            indices: Buffer::upload(ctx, "scene indices", bytemuck::cast_slice(&indices), index_usage)?,
            draws: Buffer::upload(ctx, "scene draws", bytemuck::cast_slice(&draw_constants), storage)?,
            materials: Buffer::upload(ctx, "scene materials", &strided(&materials, material_stride as usize), uniform)?,
            lights: Buffer::upload(ctx, "scene lights", bytemuck::cast_slice(&lights), uniform)?,
            frame: frame_buffer(ctx, &frame_constants, frame_stride)?,
            frame_stride,
        };
        let texture_bindings = params.textures.bindings(images.of(Resource::TEXTURES));
        let linear = crate::gpu::sampler::SamplerInfo::clamped(vk::Filter::LINEAR);
        let solid_volumes = images.of(Resource::SOLID_VOLUMES);
        let solid_sampler = if solid_volumes.is_empty() {
            None
        } else {
            Some(crate::gpu::sampler::Sampler::new(ctx, "baked solid sampler", &linear)?)
        };
        // Bilinear: a half-resolution AO is upsampled.
        let ao = images.one(Resource::AO);
        let ao_sampler = match ao {
            None => None,
            Some(_) => Some(crate::gpu::sampler::Sampler::new(ctx, "ssao sampler", &linear)?),
        };
        let mut image_bindings = descriptors::image_bindings(params, images, &texture_bindings);
        if let (Some(ao), Some(sampler)) = (ao, &ao_sampler) {
            image_bindings.push(crate::gpu::descriptors::SampledImagesBinding {
                binding: crate::shader_interface::BINDING_SSAO,
                stages: vk::ShaderStageFlags::FRAGMENT,
                images: vec![(ao.view(), sampler.raw)],
                storage: false,
            });
        }
        if let Some(sampler) = &solid_sampler {
            image_bindings.push(crate::gpu::descriptors::SampledImagesBinding {
                binding: crate::shader_interface::BINDING_SOLID_VOLUMES,
                stages: vk::ShaderStageFlags::FRAGMENT,
                images: solid_volumes.iter().map(|v| (v.view(), sampler.raw)).collect(),
                storage: false,
            });
        }
        let descriptors = descriptors::scene_set(ctx, &buffers, &image_bindings)?;
        let material_set = descriptors::material_set(ctx, &buffers.materials)?;
        let uploaded_bytes = buffers.bytes() + params.textures.bytes;
        let descriptors::SceneBuffers { vertices, indices, draws, materials, lights, frame, .. } = buffers;
        Ok(GpuScene {
            vertices,
            indices,
            draws,
            materials,
            material_stride,
            material_set,
            lights,
            frame,
            frame_constants,
            frame_stride,
            descriptors,
            solid_sampler,
            ao_sampler,
            ranges,
            names: SceneNames {
                meshes: scene.meshes.iter().map(|m| m.name.clone()).collect(),
                materials: scene.materials.iter().map(|m| m.name.clone()).collect(),
            },
            uploaded_bytes,
            origin,
            clear_colour: scene.background.map_or(crate::scene::DEFAULT_BACKGROUND, |b| b.extend(0.0).to_array()),
        })
    }
}

/// The point the GPU's positions are relative to: the camera's eye as the renderer is made,
/// in f64. The GPU never sees a large coordinate, so a scene 1e7 from the origin shades as
/// one at the origin; the viewer moves the camera near it, and the origin stays.
pub fn render_origin(camera: &Camera) -> DVec3 {
    camera.eye.as_dvec3()
}

/// `p` relative to `origin`, subtracted in f64.
pub fn relative_to(p: Vec3, origin: DVec3) -> Vec3 {
    (p.as_dvec3() - origin).as_vec3()
}

/// `camera` with its eye and target relative to `origin`.
fn relative_camera(camera: &Camera, origin: DVec3) -> Camera {
    Camera { eye: relative_to(camera.eye, origin), target: relative_to(camera.target, origin), ..*camera }
}

/// The frame constants for the plan's camera, without jitter, relative to `origin`.
fn frame_constants(plan: &FramePlan, light_count: u32, debug_slot: u32, origin: DVec3) -> GpuFrame {
    let camera = &relative_camera(&plan.view.camera, origin);
    let forward = (camera.target - camera.eye).normalize_or_zero();
    let view_proj = view_projection(camera, plan.view.aspect);
    let ambient = plan.ambient;
    GpuFrame {
        view_proj: view_proj.to_cols_array_2d(),
        inv_view_proj: view_proj.inverse().to_cols_array_2d(),
        eye: [camera.eye.x, camera.eye.y, camera.eye.z, if camera.orthographic.is_some() { 0.0 } else { 1.0 }],
        ambient: [ambient.x, ambient.y, ambient.z, 0.0],
        // z, w: the target's height and width in pixels, for auto tessellation's edge lengths.
        counts: [light_count, debug_slot, plan.view.height, plan.view.width],
        view_dir: [forward.x, forward.y, forward.z, 0.0],
        noise_permutation: crate::scene::noise_table::packed_words(),
    }
}

/// Host-visible: supersampling rewrites the projection's jitter between submissions, and the
/// viewer the camera. One slot per frame in flight, bound by dynamic offset.
fn frame_buffer(ctx: &Context, constants: &GpuFrame, stride: u64) -> Result<Buffer> {
    let mut frame = Buffer::new(
        ctx,
        "frame constants",
        stride * DYNAMIC_SLOTS,
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        gpu_allocator::MemoryLocation::CpuToGpu,
    )?;
    for slot in 0..DYNAMIC_SLOTS {
        frame.write_bytes_at((slot * stride) as usize, bytemuck::bytes_of(constants))?;
    }
    Ok(frame)
}

impl GpuScene {
    /// Shifts the image by (dx, dy) pixels for one supersample. Only call between
    /// submissions (the renderer waits for each frame).
    pub fn set_jitter(&mut self, dx: f32, dy: f32, width: u32, height: u32) -> Result<()> {
        let mut constants = self.frame_constants;
        // Clip space spans 2 units over the image; x right and y down, as pixels go.
        let shift = glam::Mat4::from_translation(Vec3::new(2.0 * dx / width as f32, 2.0 * dy / height as f32, 0.0));
        let jittered = shift * glam::Mat4::from_cols_array_2d(&constants.view_proj);
        constants.view_proj = jittered.to_cols_array_2d();
        constants.inv_view_proj = jittered.inverse().to_cols_array_2d();
        self.frame.write_bytes(bytemuck::bytes_of(&constants))
    }

    /// The dynamic offset of frame-constant slot `slot` (0 for offscreen renders).
    /// Bytes between the frame-constant slots of `frame` (a dynamic binding's range).
    pub fn frame_stride(&self) -> u64 {
        self.frame_stride
    }

    pub fn frame_offset(&self, slot: u32) -> u32 {
        (u64::from(slot) * self.frame_stride) as u32
    }

    /// The dynamic offset of material `material`'s slot in `materials` (set 1).
    pub fn material_offset(&self, material: usize) -> u32 {
        (material as u64 * self.material_stride) as u32
    }

    /// Writes slot `slot` for `camera` (the viewer, between frames that use that slot).
    pub fn set_camera(&mut self, slot: u32, camera: &Camera, aspect: f32) -> Result<()> {
        let camera = &relative_camera(camera, self.origin);
        let view_proj = view_projection(camera, aspect);
        let forward = (camera.target - camera.eye).normalize_or_zero();
        let constants = GpuFrame {
            view_proj: view_proj.to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            eye: [camera.eye.x, camera.eye.y, camera.eye.z, if camera.orthographic.is_some() { 0.0 } else { 1.0 }],
            view_dir: [forward.x, forward.y, forward.z, 0.0],
            ..self.frame_constants
        };
        self.frame.write_bytes_at(self.frame_offset(slot) as usize, bytemuck::bytes_of(&constants))
    }
}

/// The lights are one uniform buffer: the device's maxUniformBufferRange bounds their number
/// (372 on lavapipe; at least 93 on any Vulkan device).
fn check_light_capacity(lights: usize, max_uniform_buffer_range: u32) -> Result<()> {
    let capacity = max_uniform_buffer_range as usize / size_of::<GpuLight>();
    if lights > capacity {
        return Err(Error::Unsupported(format!(
            "the scene has {lights} lights, and this device's uniform buffers hold at most {capacity} ({} bytes each)",
            size_of::<GpuLight>()
        )));
    }
    Ok(())
}

/// The items one after another, each at the start of a slot of `stride` bytes.
fn strided<T: bytemuck::Pod>(items: &[T], stride: usize) -> Vec<u8> {
    let mut bytes = vec![0; items.len() * stride];
    for (slot, item) in bytes.chunks_exact_mut(stride).zip(items) {
        slot[..size_of::<T>()].copy_from_slice(bytemuck::bytes_of(item));
    }
    bytes
}

fn pad_one<T: bytemuck::Zeroable>(v: &mut Vec<T>) {
    if v.is_empty() {
        v.push(T::zeroed());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn materials_start_at_their_slot_and_the_padding_is_zero() {
        let bytes = strided(&[1u32, 2, 3], 16);
        assert_eq!(bytes.len(), 48);
        for (i, slot) in bytes.chunks(16).enumerate() {
            assert_eq!(slot[..4], (i as u32 + 1).to_ne_bytes());
            assert!(slot[4..].iter().all(|&b| b == 0));
        }
    }

    #[test]
    fn more_lights_than_a_uniform_buffer_holds_is_an_error_naming_both_numbers() {
        assert!(check_light_capacity(315, 65536).is_ok());
        let message = check_light_capacity(316, 65536).unwrap_err().to_string();
        assert!(message.contains("316 lights") && message.contains("at most 315"), "{message}");
    }
}
