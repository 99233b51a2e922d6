//! The GPU copy of a scene: one vertex and one index buffer for all meshes, the draw, material,
//! light and frame buffers, the textures with their samplers, and the descriptor set that binds
//! them (layout in shaders/include/bindings.glsl).

use super::layout::{GpuDraw, GpuFrame, GpuLight, GpuMaterial, GpuVertex};
use super::shadow_maps::ShadowMaps;
use crate::error::{Error, Result};
use crate::gpu::descriptors::{BufferBinding, DescriptorSet, SampledImagesBinding, DYNAMIC_SLOTS};
use crate::gpu::sampler::Sampler;
use crate::gpu::texture::{upload_textures_timed, TextureUpload};
use crate::gpu::{Buffer, Context, Image};
use crate::projection::view_projection;
use crate::scene::texture::ImageData;
use crate::scene::{AlphaMode, Camera, Mesh, SamplerDesc, Scene};
use crate::settings::{FilterOverride, MipGeneration};
use ash::vk;
use glam::{Vec2, Vec3, Vec4};
use std::collections::HashMap;

/// Where one mesh instance lives in the shared buffers.
#[derive(Clone, Copy, Debug)]
pub struct DrawRange {
    pub draw_index: u32,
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
    /// How many lights the scene has (the shaders' LIGHT_COUNT).
    pub light_count: u32,
    pub frame: Buffer,
    /// The frame constants as uploaded without jitter; `set_jitter` rewrites `frame`.
    frame_constants: GpuFrame,
    /// Bytes between the frame-constant slots of `frame`.
    frame_stride: u64,
    pub textures: Vec<Image>,
    pub samplers: Vec<Sampler>,
    pub descriptors: DescriptorSet,
    pub ranges: Vec<DrawRange>,
    /// Entries of the shader's texture array (1 when the scene has none, and no array).
    pub texture_count: u32,
    /// Whether the scene has textures (and the descriptor set their array).
    pub textured: bool,
    /// Whether some texture filters anisotropically (the forward shader's ANISOTROPIC).
    pub anisotropic: bool,
    /// How many materials the scene has.
    pub material_count: usize,
    /// plan::features::light_kinds of the scene.
    pub light_kinds: u32,
    /// Names for captures, by scene index.
    pub mesh_names: Vec<String>,
    pub material_names: Vec<String>,
    /// Bytes uploaded, for timings.
    pub uploaded_bytes: u64,
    /// Things the user should know (textures downscaled to the device's limit).
    pub warnings: Vec<String>,
    /// GPU time of the texture uploads with their mip blits (the mip-chain pass).
    pub textures_gpu_ms: Option<f64>,
}

/// What the upload needs beyond the scene.
pub struct UploadParams<'a> {
    /// Whether each scene texture gets a mip chain (plan::minification).
    pub texture_mips: &'a [bool],
    pub camera: &'a Camera,
    pub ambient: Vec3,
    pub aspect: f32,
    pub filter: Option<FilterOverride>,
    pub mips: MipGeneration,
    pub shadows: &'a ShadowMaps,
    pub environment: &'a super::environment::EnvironmentMaps,
    /// --shadow-bias's normal offset, in shadow texels.
    pub shadow_normal_offset: f32,
    /// The light `--debug shadow-factor` shows (frame.counts.y).
    pub debug_light: u32,
}

fn mesh_vertices(mesh: &Mesh) -> impl Iterator<Item = GpuVertex> + '_ {
    let at = |v: &Vec<Vec2>, i: usize| v.get(i).copied().unwrap_or(Vec2::ZERO);
    (0..mesh.positions.len()).map(move |i| {
        GpuVertex::new(
            mesh.positions[i],
            mesh.normals.get(i).copied().unwrap_or(Vec3::ZERO),
            mesh.tangents.get(i).copied().unwrap_or(Vec4::ZERO),
            at(&mesh.uv0, i),
            at(&mesh.uv1, i),
            mesh.colors.get(i).copied().unwrap_or(Vec4::ONE),
        )
    })
}

impl GpuScene {
    pub fn upload(ctx: &Context, scene: &Scene, params: &UploadParams) -> Result<GpuScene> {
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        let mut mesh_ranges = Vec::new();
        for mesh in &scene.meshes {
            mesh_ranges.push((indices.len() as u32, mesh.indices.len() as u32, vertices.len() as i32));
            vertices.extend(mesh_vertices(mesh));
            indices.extend_from_slice(&mesh.indices);
        }
        let mut draws = Vec::new();
        let mut ranges = Vec::new();
        let camera = params.camera;
        let forward = (camera.target - camera.eye).normalize_or_zero();
        // Blended instances are sorted back to front by the depth of their bounds' centre.
        let mut depths = Vec::new();
        for (i, inst) in scene.instances.iter().enumerate() {
            draws.push(GpuDraw::new(inst.transform, inst.material as u32));
            let (first_index, index_count, base_vertex) = mesh_ranges[inst.mesh];
            let material = &scene.materials[inst.material];
            ranges.push(DrawRange {
                draw_index: i as u32,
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
        let ranges: Vec<DrawRange> = order.into_iter().map(|i| ranges[i]).collect();
        let mut materials: Vec<GpuMaterial> =
            scene.materials.iter().map(|m| GpuMaterial::new(m, &scene.textures)).collect();
        let mut lights: Vec<GpuLight> = scene.lights.iter().map(GpuLight::new).collect();
        for map in &params.shadows.maps {
            lights[map.light].set_shadow(map, params.shadows.columns, params.shadows.tile, params.shadow_normal_offset);
        }
        let light_count = lights.len() as u32;
        check_light_capacity(lights.len(), ctx.info().max_uniform_buffer_range)?;
        // Buffers cannot be empty: pad with one unused element.
        pad_one(&mut vertices);
        pad_one(&mut indices);
        pad_one(&mut draws);
        pad_one(&mut materials);
        pad_one(&mut lights);
        let view_proj = view_projection(camera, params.aspect);
        let frame = GpuFrame {
            view_proj: view_proj.to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            eye: [camera.eye.x, camera.eye.y, camera.eye.z, if camera.orthographic.is_some() { 0.0 } else { 1.0 }],
            ambient: [params.ambient.x, params.ambient.y, params.ambient.z, 0.0],
            counts: [light_count, params.debug_light, 0, 0],
            view_dir: [forward.x, forward.y, forward.z, 0.0],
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
        let uniform = vk::BufferUsageFlags::UNIFORM_BUFFER;
        let align = ctx.info().min_uniform_buffer_offset_alignment.max(1);
        let material_stride = (size_of::<GpuMaterial>() as u64).div_ceil(align) * align;
        let materials =
            Buffer::upload(ctx, "scene materials", &strided(&materials, material_stride as usize), uniform)?;
        let lights = Buffer::upload(ctx, "scene lights", bytemuck::cast_slice(&lights), uniform)?;
        let frame_constants = frame;
        // Host-visible: supersampling rewrites the projection's jitter between submissions,
        // and the viewer the camera. One slot per frame in flight, bound by dynamic offset.
        let frame_stride = (size_of::<GpuFrame>() as u64).div_ceil(align) * align;
        let mut frame = Buffer::new(
            ctx,
            "frame constants",
            frame_stride * DYNAMIC_SLOTS,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            gpu_allocator::MemoryLocation::CpuToGpu,
        )?;
        for slot in 0..DYNAMIC_SLOTS {
            frame.write_bytes_at((slot * frame_stride) as usize, bytemuck::bytes_of(&frame_constants))?;
        }
        let mut uploaded_bytes =
            vertices.size() + indices.size() + draws.size() + materials.size() + lights.size() + frame.size();

        let set = TextureSet::upload(ctx, scene, params)?;
        uploaded_bytes += set.bytes;
        let vertex = vk::ShaderStageFlags::VERTEX;
        let all = vertex | vk::ShaderStageFlags::FRAGMENT;
        let [env_cube, env_lat_long] = params.environment.bindings();
        let ssbo = vk::DescriptorType::STORAGE_BUFFER;
        // The image bindings that exist: a scene without textures, shadow maps or an
        // environment has no binding (and no image) for them, and its shaders are the
        // variants that declare none (plan::features).
        let optional = |binding: u32, stages, image: Option<(vk::ImageView, vk::Sampler)>| {
            image.map(|i| SampledImagesBinding { binding, stages, images: vec![i], storage: false })
        };
        let mut image_bindings = Vec::new();
        if !set.bindings.is_empty() {
            image_bindings.push(SampledImagesBinding {
                binding: 6,
                stages: vk::ShaderStageFlags::FRAGMENT,
                images: set.bindings.clone(),
                storage: false,
            });
        }
        // Gouraud and flat shading light per vertex, shadows included.
        image_bindings.extend(optional(7, all, params.shadows.binding()));
        // The environment: reflections per pixel, the skybox. The cube's binding comes
        // before the texture array's (bindings.glsl says why).
        image_bindings.extend(optional(5, all, env_cube));
        image_bindings.extend(optional(9, all, env_lat_long));
        let descriptors = DescriptorSet::new(
            ctx,
            "scene descriptors",
            &[
                BufferBinding {
                    binding: 0,
                    kind: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
                    stages: all,
                    buffer: &frame,
                    range: frame_stride,
                },
                BufferBinding {
                    binding: 1,
                    kind: vk::DescriptorType::UNIFORM_BUFFER,
                    stages: all,
                    buffer: &lights,
                    range: vk::WHOLE_SIZE,
                },
                BufferBinding { binding: 2, kind: ssbo, stages: all, buffer: &draws, range: vk::WHOLE_SIZE },
                BufferBinding { binding: 3, kind: ssbo, stages: vertex, buffer: &vertices, range: vk::WHOLE_SIZE },
                BufferBinding { binding: 4, kind: ssbo, stages: vertex, buffer: &indices, range: vk::WHOLE_SIZE },
            ],
            &image_bindings,
        )?;
        let material_set = DescriptorSet::new(
            ctx,
            "material descriptors",
            &[BufferBinding {
                binding: 0,
                kind: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
                stages: all,
                buffer: &materials,
                range: size_of::<GpuMaterial>() as u64,
            }],
            &[],
        )?;
        Ok(GpuScene {
            vertices,
            indices,
            draws,
            materials,
            material_stride,
            material_set,
            lights,
            light_count,
            frame,
            frame_constants,
            frame_stride,
            texture_count: set.bindings.len().max(1) as u32,
            textured: !scene.textures.is_empty(),
            anisotropic: set.anisotropic,
            material_count: scene.materials.len(),
            light_kinds: crate::plan::features::light_kinds(scene),
            mesh_names: scene.meshes.iter().map(|m| m.name.clone()).collect(),
            material_names: scene.materials.iter().map(|m| m.name.clone()).collect(),
            textures: set.images,
            samplers: set.samplers,
            descriptors,
            ranges,
            uploaded_bytes,
            warnings: set.warnings,
            textures_gpu_ms: set.gpu_ms,
        })
    }
}

/// The scene's textures on the GPU: one image per (scene image, colour space), one sampler per
/// distinct sampler description, and the (view, sampler) pair of each texture slot.
struct TextureSet {
    images: Vec<Image>,
    /// Whether some sampler filters anisotropically.
    anisotropic: bool,
    samplers: Vec<Sampler>,
    bindings: Vec<(vk::ImageView, vk::Sampler)>,
    bytes: u64,
    warnings: Vec<String>,
    /// GPU time of the uploads and mip blits.
    gpu_ms: Option<f64>,
}

impl TextureSet {
    fn upload(ctx: &Context, scene: &Scene, params: &UploadParams) -> Result<TextureSet> {
        let (filter, mips) = (params.filter, params.mips);
        let limit = ctx.info().max_image_dimension_2d;
        let mut warnings = Vec::new();
        // Images over the device's limit are downscaled once, up front.
        let fitted: Vec<std::borrow::Cow<ImageData>> = scene
            .images
            .iter()
            .map(|img| {
                if img.width <= limit && img.height <= limit {
                    return std::borrow::Cow::Borrowed(img);
                }
                let scaled = downscale_to(img, limit);
                warnings.push(format!(
                    "image '{}' is {}x{}, over this device's limit of {limit}: downscaled to {}x{}",
                    img.name, img.width, img.height, scaled.width, scaled.height
                ));
                std::borrow::Cow::Owned(scaled)
            })
            .collect();

        let mut image_keys: HashMap<(usize, bool), usize> = HashMap::new();
        let mut uploads = Vec::new();
        let mut sampler_keys: HashMap<SamplerDesc, usize> = HashMap::new();
        let mut sampler_descs = Vec::new();
        let mut slots = Vec::new();
        for (t, texture) in scene.textures.iter().enumerate() {
            let desc = filter.map_or(texture.sampler, |f| f.apply(texture.sampler));
            let image = *image_keys.entry((texture.image, texture.srgb)).or_insert_with(|| {
                uploads.push(TextureUpload {
                    name: format!("{} ({})", fitted[texture.image].name, if texture.srgb { "sRGB" } else { "linear" }),
                    data: &fitted[texture.image],
                    srgb: texture.srgb,
                    mipmapped: false,
                });
                uploads.len() - 1
            });
            // An image shared by several textures gets a chain if any of them needs one.
            uploads[image].mipmapped |= params.texture_mips.get(t).copied().unwrap_or(true);
            let sampler = *sampler_keys.entry(desc).or_insert_with(|| {
                sampler_descs.push(desc);
                sampler_descs.len() - 1
            });
            slots.push((image, sampler));
        }
        let bytes = uploads.iter().map(|u| u.data.rgba8.len() as u64).sum();
        let (images, gpu_ms) = upload_textures_timed(ctx, &uploads, mips)?;
        let anisotropic = sampler_descs.iter().any(|d| Sampler::is_anisotropic(ctx, d));
        let samplers = sampler_descs
            .iter()
            .enumerate()
            .map(|(i, d)| Sampler::new(ctx, &format!("sampler {i}"), d))
            .collect::<Result<Vec<_>>>()?;
        let bindings = slots.iter().map(|&(i, s)| (images[i].view(), samplers[s].raw)).collect();
        Ok(TextureSet { images, anisotropic, samplers, bindings, bytes, warnings, gpu_ms })
    }
}

/// The image scaled so that neither side exceeds `limit`, keeping the aspect ratio.
fn downscale_to(img: &ImageData, limit: u32) -> ImageData {
    let scale = f64::from(limit) / f64::from(img.width.max(img.height));
    let w = ((f64::from(img.width) * scale).floor() as u32).clamp(1, limit);
    let h = ((f64::from(img.height) * scale).floor() as u32).clamp(1, limit);
    let Some(source) = image::RgbaImage::from_raw(img.width, img.height, img.rgba8.clone()) else {
        return img.clone(); // malformed: upload_textures reports it
    };
    let scaled = image::imageops::resize(&source, w, h, image::imageops::FilterType::Triangle);
    ImageData { name: img.name.clone(), width: w, height: h, rgba8: scaled.into_raw() }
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
    pub fn frame_offset(&self, slot: u32) -> u32 {
        (u64::from(slot) * self.frame_stride) as u32
    }

    /// The dynamic offset of material `material`'s slot in `materials` (set 1).
    pub fn material_offset(&self, material: usize) -> u32 {
        (material as u64 * self.material_stride) as u32
    }

    /// Writes slot `slot` for `camera` (the viewer, between frames that use that slot).
    pub fn set_camera(&mut self, slot: u32, camera: &Camera, aspect: f32) -> Result<()> {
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

    /// Bytes of device memory the textures use, and what their base levels alone would need.
    pub fn texture_memory(&self) -> (u64, u64) {
        let with_mips = self.textures.iter().map(|t| t.memory_size()).sum();
        let base = self.textures.iter().map(|t| u64::from(t.extent().width) * u64::from(t.extent().height) * 4).sum();
        (with_mips, base)
    }
}

fn mesh_centre(mesh: &Mesh) -> Vec3 {
    let mut points = mesh.positions.iter();
    let Some(&first) = points.next() else { return Vec3::ZERO };
    let (lo, hi) = points.fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    (lo + hi) * 0.5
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
    fn images_over_the_device_limit_shrink_to_fit_keeping_their_aspect() {
        let img = ImageData { name: "wide".into(), width: 40, height: 20, rgba8: vec![200; 40 * 20 * 4] };
        let small = downscale_to(&img, 16);
        assert_eq!((small.width, small.height), (16, 8));
        assert_eq!(small.rgba8.len(), 16 * 8 * 4);
        assert!(small.rgba8.iter().all(|&v| v == 200), "a flat image stays flat");
    }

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
        assert!(check_light_capacity(372, 65536).is_ok());
        let message = check_light_capacity(373, 65536).unwrap_err().to_string();
        assert!(message.contains("373 lights") && message.contains("at most 372"), "{message}");
    }
}
