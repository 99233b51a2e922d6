//! The scene's descriptor sets: set 0 binds the frame constants, the lights, the draws, the
//! vertices and indices, and the images that exist (textures, shadow atlas, environment);
//! set 1 the draw's material at a dynamic offset. Numbers from src/shader_interface.rs.

use super::images::FrameImages;
use super::layout::GpuMaterial;
use super::UploadParams;
use crate::error::Result;
use crate::gpu::descriptors::{BufferBinding, DescriptorSet, SampledImagesBinding};
use crate::gpu::{Buffer, Context};
use crate::plan::resources::Resource;
use crate::shader_interface::{
    BINDING_DRAWS, BINDING_ENV_CUBE, BINDING_ENV_LAT_LONG, BINDING_FRAME, BINDING_INDICES, BINDING_LIGHTS,
    BINDING_MATERIAL, BINDING_SHADOW_ATLAS, BINDING_TEXTURES, BINDING_VERTICES,
};
use ash::vk;

/// The scene's buffers, as uploaded.
pub struct SceneBuffers {
    pub vertices: Buffer,
    pub indices: Buffer,
    pub draws: Buffer,
    pub materials: Buffer,
    pub lights: Buffer,
    pub frame: Buffer,
    /// Bytes between the frame-constant slots of `frame`.
    pub frame_stride: u64,
}

impl SceneBuffers {
    pub fn bytes(&self) -> u64 {
        [&self.vertices, &self.indices, &self.draws, &self.materials, &self.lights, &self.frame]
            .iter()
            .map(|b| b.size())
            .sum()
    }
}

const VERTEX: vk::ShaderStageFlags = vk::ShaderStageFlags::VERTEX;
const GRAPHICS: vk::ShaderStageFlags =
    vk::ShaderStageFlags::from_raw(vk::ShaderStageFlags::VERTEX.as_raw() | vk::ShaderStageFlags::FRAGMENT.as_raw());
/// The frame and the material are read by the tessellation stages of displaced materials too
/// (forward.tesc and forward.tese), and the textures by the evaluation stage (the height).
const WITH_TESSELLATION: vk::ShaderStageFlags = vk::ShaderStageFlags::from_raw(
    GRAPHICS.as_raw()
        | vk::ShaderStageFlags::TESSELLATION_CONTROL.as_raw()
        | vk::ShaderStageFlags::TESSELLATION_EVALUATION.as_raw(),
);

/// The image bindings that exist: a scene without textures, shadow maps or an environment
/// has no binding (and no image) for them, and its shaders are the variants that declare
/// none (plan::features).
pub fn image_bindings(
    params: &UploadParams,
    images: &FrameImages,
    textures: &[(vk::ImageView, vk::Sampler)],
) -> Vec<SampledImagesBinding> {
    let optional = |binding: u32, image: Option<(vk::ImageView, vk::Sampler)>| {
        image.map(|i| SampledImagesBinding { binding, stages: GRAPHICS, images: vec![i], storage: false })
    };
    let mut bindings = Vec::new();
    if !textures.is_empty() {
        bindings.push(SampledImagesBinding {
            binding: BINDING_TEXTURES,
            stages: vk::ShaderStageFlags::FRAGMENT | vk::ShaderStageFlags::TESSELLATION_EVALUATION,
            images: textures.to_vec(),
            storage: false,
        });
    }
    // Gouraud and flat shading light per vertex, shadows included.
    bindings.extend(optional(BINDING_SHADOW_ATLAS, params.shadows.binding(images.one(Resource::SHADOW_ATLAS))));
    // The environment: reflections per pixel, the skybox. The cube's binding comes before
    // the texture array's (shader_interface.rs says why).
    let [env_cube, env_lat_long] = params.environment.bindings(images);
    bindings.extend(optional(BINDING_ENV_CUBE, env_cube));
    bindings.extend(optional(BINDING_ENV_LAT_LONG, env_lat_long));
    bindings
}

/// Set 0: the frame constants (one slot per frame in flight, dynamic offset), lights, draws,
/// vertices, indices, and `images`.
pub fn scene_set(ctx: &Context, b: &SceneBuffers, images: &[SampledImagesBinding]) -> Result<DescriptorSet> {
    let ssbo = vk::DescriptorType::STORAGE_BUFFER;
    let whole = |binding, kind, stages, buffer| BufferBinding { binding, kind, stages, buffer, range: vk::WHOLE_SIZE };
    DescriptorSet::new(
        ctx,
        "scene descriptors",
        &[
            BufferBinding {
                binding: BINDING_FRAME,
                kind: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
                stages: WITH_TESSELLATION,
                buffer: &b.frame,
                range: b.frame_stride,
            },
            whole(BINDING_LIGHTS, vk::DescriptorType::UNIFORM_BUFFER, GRAPHICS, &b.lights),
            whole(BINDING_DRAWS, ssbo, GRAPHICS, &b.draws),
            whole(BINDING_VERTICES, ssbo, VERTEX, &b.vertices),
            whole(BINDING_INDICES, ssbo, VERTEX, &b.indices),
        ],
        images,
    )
}

/// Set 1: the draw's material, rebound at a dynamic offset when the material changes.
pub fn material_set(ctx: &Context, materials: &Buffer) -> Result<DescriptorSet> {
    DescriptorSet::new(
        ctx,
        "material descriptors",
        &[BufferBinding {
            binding: BINDING_MATERIAL,
            kind: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
            stages: WITH_TESSELLATION,
            buffer: materials,
            range: size_of::<GpuMaterial>() as u64,
        }],
        &[],
    )
}
