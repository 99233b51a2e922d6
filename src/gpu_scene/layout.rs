//! Host mirrors of the GLSL structs in shaders/include/bindings.glsl. Every field is a vec4 or
//! mat4 so that std140 and std430 agree with #[repr(C)]; the asserts below keep it that way.

use crate::scene::material::HeightDifference;
use crate::scene::solid::{SolidPattern, MAX_OCTAVES, MAX_RAMP};
use crate::scene::texture::Wrap;
use crate::scene::{AlphaMode, Light, LightKind, Material, Texture, TextureRef};
use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Mat4, Vec2, Vec3, Vec4};
use std::mem::{offset_of, size_of};

pub use crate::shader_interface::{
    ALPHA_BLEND, ALPHA_MASK, ALPHA_OPAQUE, LIGHT_DIRECTIONAL, LIGHT_POINT, LIGHT_SPOT, MODEL_EXPLICIT,
    MODEL_METAL_ROUGH, NO_SHADOW_MAP, NO_TEXTURE,
};
use crate::shader_interface::{EWA_WRAP_CLAMP_TO_EDGE, EWA_WRAP_MIRRORED_REPEAT, EWA_WRAP_REPEAT};

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuLight {
    pub position: [f32; 4],
    pub direction: [f32; 4],
    pub radiance: [f32; 4],
    pub spot: [f32; 4],
    /// x: LIGHT_*; y: the light's shadow map (index among the frame's) or NO_SHADOW_MAP; z, w:
    /// unused (a shadow view is perspective unless the light is directional).
    pub kind: [u32; 4],
    /// World position to shadow-map clip space (see shadow::views).
    pub shadow_view_proj: [[f32; 4]; 4],
    /// x: the size of one shadow texel in world units, at distance 1 for perspective views;
    /// y: LightView::depth_scale; z: ShadowMap::light_size; w: normal offset in texels.
    pub shadow: [f32; 4],
    /// xy: where the light's first tile starts in the atlas, in texels; z: a tile's side in
    /// texels. A point light's faces follow three to a row (shadow::atlas::MapPlace).
    pub tile: [i32; 4],
    /// A point light's six cube-face tiles: origin x | y << 14 | log2(side) << 28 (the atlas
    /// is at most shadow::atlas::MAX_ATLAS_SIDE a side; point faces are powers of two).
    pub point_faces: [u32; 8],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuBlinnPhong {
    pub ka: [f32; 4],
    pub kd: [f32; 4],
    pub ks_shininess: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuTextureSlot {
    pub index_uv: [u32; 4],
    pub row0: [f32; 4],
    pub row1: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuMaterial {
    pub coefficients: GpuBlinnPhong,
    pub base_color: [f32; 4],
    pub emissive_normal_scale: [f32; 4],
    pub params: [f32; 4],
    pub flags: [u32; 4],
    pub base_color_tex: GpuTextureSlot,
    pub metal_rough_tex: GpuTextureSlot,
    pub normal_tex: GpuTextureSlot,
    pub occlusion_tex: GpuTextureSlot,
    pub emissive_tex: GpuTextureSlot,
    /// rgb: environment reflectivity; w: 1 when given, 0 to derive it (ks for metal-rough).
    pub reflectivity: [f32; 4],
    pub height_tex: GpuTextureSlot,
    /// x: world units per unit of h; y: 1 to bump the shading normal; z: 1 for the central
    /// difference, 0 for the forward one.
    pub height: [f32; 4],
    /// The solid texture (scene::solid): x: 1 when there is one; y: the pattern's code; z:
    /// octaves; w: 1 when ks follows the pattern.
    pub solid_info: [u32; 4],
    /// x: scale, y: lacunarity, z: gain, w: frequency.
    pub solid_noise: [f32; 4],
    /// x: amplitude, y: bump (world units per unit of t), z: the ramp's colour count.
    pub solid_shape: [f32; 4],
    /// The colour ramp, linear RGB.
    pub solid_ramp: [[f32; 4]; MAX_RAMP],
    /// `--solid baked`: xyz the object-space box's corner, w the volume's index + 1 (0: the
    /// pattern is computed); and the box's size.
    pub solid_box_min: [f32; 4],
    pub solid_box_size: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuDraw {
    pub model: [[f32; 4]; 4],
    pub normal_matrix: [[f32; 4]; 4],
    pub info: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuVertex {
    pub position: [f32; 4],
    pub normal: [f32; 4],
    pub tangent: [f32; 4],
    pub uv: [f32; 4],
    pub color: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuFrame {
    pub view_proj: [[f32; 4]; 4],
    pub eye: [f32; 4],
    pub ambient: [f32; 4],
    pub counts: [u32; 4],
    pub view_dir: [f32; 4],
    /// Clip space back to world space (the skybox's view rays).
    pub inv_view_proj: [[f32; 4]; 4],
    /// Improved noise's permutation, packed (scene::noise_table::packed_words).
    pub noise_permutation: [[u32; 4]; 16],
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
    assert!(size_of::<GpuLight>() == 208);
    assert!(offset_of!(GpuLight, point_faces) == 176);
    assert!(offset_of!(GpuLight, shadow_view_proj) == 80);
    assert!(size_of::<GpuBlinnPhong>() == 48);
    assert!(size_of::<GpuTextureSlot>() == 48);
    assert!(size_of::<GpuMaterial>() == 576);
    assert!(offset_of!(GpuMaterial, height_tex) == 368);
    assert!(offset_of!(GpuMaterial, solid_ramp) == 480);
    assert!(offset_of!(GpuMaterial, flags) == 96);
    assert!(offset_of!(GpuMaterial, emissive_tex) == 304);
    assert!(size_of::<GpuDraw>() == 144);
    assert!(offset_of!(GpuDraw, info) == 128);
    assert!(size_of::<GpuVertex>() == 80);
    assert!(size_of::<GpuFrame>() == 448);
    assert!(offset_of!(GpuFrame, noise_permutation) == 192);
    assert!(offset_of!(GpuFrame, eye) == 64);
    assert!(offset_of!(GpuFrame, counts) == 96);
    assert!(size_of::<PushConstants>() == 16);
};

fn v4(v: Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

impl GpuLight {
    /// The light with its position relative to `origin` (the render origin), in f64.
    pub fn new(light: &Light, origin: DVec3) -> GpuLight {
        let mut gpu = GpuLight {
            position: [0.0; 4],
            direction: [0.0; 4],
            // w: 1 where the light does not fall off with distance (shaders' light_incidence).
            radiance: v4(light.radiance(), if light.attenuation.inverse_square { 0.0 } else { 1.0 }),
            spot: [0.0; 4],
            kind: [LIGHT_POINT, NO_SHADOW_MAP, 0, 0],
            shadow_view_proj: [[0.0; 4]; 4],
            shadow: [0.0; 4],
            tile: [0; 4],
            point_faces: [0; 8],
        };
        let range = light.range.filter(|r| *r > 0.0).unwrap_or(0.0);
        match light.kind {
            LightKind::Point { position } => gpu.position = v4(super::relative_to(position, origin), range),
            LightKind::Directional { direction } => {
                // The shader wants the unit direction toward the light.
                gpu.direction = v4(-direction.normalize_or_zero(), 0.0);
                gpu.kind[0] = LIGHT_DIRECTIONAL;
            }
            LightKind::Spot { position, direction, inner_cone, outer_cone } => {
                gpu.position = v4(super::relative_to(position, origin), range);
                gpu.direction = v4(direction.normalize_or_zero(), 0.0);
                // KHR_lights_punctual: t = cos_angle * scale + offset, the difference of the
                // cosines at least 1e-3.
                let (cos_inner, cos_outer) = (inner_cone.cos(), outer_cone.cos());
                let scale = 1.0 / (cos_inner - cos_outer).max(1e-3);
                // Without a cone, t = 1 in every direction.
                gpu.spot =
                    if light.attenuation.cone { [scale, -cos_outer * scale, 0.0, 0.0] } else { [0.0, 1.0, 0.0, 0.0] };
                gpu.kind[0] = LIGHT_SPOT;
            }
        }
        gpu
    }
}

impl GpuLight {
    /// Gives the light its shadow map, map `index` of the frame. A point light's six faces
    /// are found in the shader from the direction (shadow.glsl); the matrix is that of its
    /// first view.
    pub fn set_shadow(&mut self, map: &crate::gpu_scene::shadow_maps::ShadowMap, index: u32, normal_offset: f32) {
        let view = &map.views[0];
        self.kind[1] = index;
        self.kind[3] = 0;
        let first = map.place.tiles[0];
        self.tile = [first.origin[0] as i32, first.origin[1] as i32, first.side as i32, 0];
        let mut faces = [0u32; 8];
        if map.place.tiles.len() == 6 {
            for (packed, t) in faces.iter_mut().zip(&map.place.tiles) {
                *packed = t.origin[0] | (t.origin[1] << 14) | (t.side.ilog2() << 28);
            }
        }
        self.point_faces = faces;
        self.shadow_view_proj = view.view_proj.to_cols_array_2d();
        self.shadow = [view.texel, view.depth_scale, map.light_size, normal_offset];
    }
}

impl GpuBlinnPhong {
    pub fn new(ka: Vec3, kd: Vec3, ks: Vec3, shininess: f32) -> GpuBlinnPhong {
        GpuBlinnPhong { ka: v4(ka, 0.0), kd: v4(kd, 0.0), ks_shininess: v4(ks, shininess) }
    }

    pub fn of(m: &Material) -> GpuBlinnPhong {
        GpuBlinnPhong::new(m.ka, m.kd, m.ks, m.shininess)
    }
}

/// The shader's code for a wrap mode (the EWA filter wraps texel coordinates itself).
pub fn wrap_code(w: Wrap) -> u32 {
    match w {
        Wrap::Repeat => EWA_WRAP_REPEAT,
        Wrap::MirroredRepeat => EWA_WRAP_MIRRORED_REPEAT,
        Wrap::ClampToEdge => EWA_WRAP_CLAMP_TO_EDGE,
    }
}

impl GpuTextureSlot {
    /// `textures` gives the wrap modes, which the EWA filter applies itself.
    pub fn new(slot: Option<&TextureRef>, textures: &[Texture]) -> GpuTextureSlot {
        match slot {
            None => GpuTextureSlot {
                index_uv: [NO_TEXTURE, 0, 0, 0],
                row0: [1.0, 0.0, 0.0, 0.0],
                row1: [0.0, 1.0, 0.0, 0.0],
            },
            Some(t) => {
                // Rows of the 3x3 UV transform (glam stores columns).
                let m = t.transform;
                let sampler = textures.get(t.texture).map(|t| t.sampler).unwrap_or_default();
                GpuTextureSlot {
                    index_uv: [
                        t.texture as u32,
                        t.texcoord.min(1),
                        wrap_code(sampler.wrap_s),
                        wrap_code(sampler.wrap_t),
                    ],
                    row0: [m.x_axis.x, m.y_axis.x, m.z_axis.x, 0.0],
                    row1: [m.x_axis.y, m.y_axis.y, m.z_axis.y, 0.0],
                }
            }
        }
    }
}

impl GpuMaterial {
    pub fn new(m: &Material, textures: &[Texture]) -> GpuMaterial {
        let (model, metallic, roughness, mr_texture) = match &m.metal_rough {
            Some(mr) => (MODEL_METAL_ROUGH, mr.metallic, mr.roughness, mr.texture.as_ref()),
            None => (MODEL_EXPLICIT, 0.0, 1.0, None),
        };
        let (alpha, cutoff) = match m.alpha_mode {
            AlphaMode::Opaque => (ALPHA_OPAQUE, 0.0),
            AlphaMode::Mask { cutoff } => (ALPHA_MASK, cutoff),
            AlphaMode::Blend => (ALPHA_BLEND, 0.0),
        };
        GpuMaterial {
            coefficients: GpuBlinnPhong::of(m),
            base_color: m.base_color.to_array(),
            emissive_normal_scale: v4(m.emissive, m.normal_scale),
            params: [metallic, roughness, m.occlusion_strength, cutoff],
            flags: [model, alpha, u32::from(m.double_sided), 0],
            base_color_tex: GpuTextureSlot::new(m.base_color_texture.as_ref(), textures),
            metal_rough_tex: GpuTextureSlot::new(mr_texture, textures),
            normal_tex: GpuTextureSlot::new(m.normal_texture.as_ref(), textures),
            occlusion_tex: GpuTextureSlot::new(m.occlusion_texture.as_ref(), textures),
            emissive_tex: GpuTextureSlot::new(m.emissive_texture.as_ref(), textures),
            reflectivity: match m.reflectivity {
                Some(r) => v4(r, 1.0),
                None => [0.0; 4],
            },
            height_tex: GpuTextureSlot::new(m.height.as_ref().map(|h| &h.texture), textures),
            height: match &m.height {
                Some(h) => [
                    h.scale,
                    if h.bumps() { 1.0 } else { 0.0 },
                    if h.difference == HeightDifference::Central { 1.0 } else { 0.0 },
                    0.0,
                ],
                None => [0.0; 4],
            },
            solid_info: m.solid.as_ref().map_or([0; 4], |s| {
                [1, solid_code(s.pattern), s.octaves.min(MAX_OCTAVES), u32::from(s.specular_from_pattern)]
            }),
            solid_noise: m.solid.as_ref().map_or([0.0; 4], |s| [s.scale, s.lacunarity, s.gain, s.frequency]),
            solid_shape: m
                .solid
                .as_ref()
                .map_or([0.0; 4], |s| [s.amplitude, s.bump, s.colors.len().min(MAX_RAMP) as f32, 0.0]),
            solid_ramp: std::array::from_fn(|i| {
                m.solid.as_ref().and_then(|s| s.colors.get(i)).map_or([0.0; 4], |c| v4(*c, 1.0))
            }),
            solid_box_min: [0.0; 4],
            solid_box_size: [0.0; 4],
        }
    }
}

/// The shader's code for a solid pattern (SOLID_* in shader_interface).
fn solid_code(pattern: SolidPattern) -> u32 {
    use crate::shader_interface as gl;
    match pattern {
        SolidPattern::Fbm => gl::SOLID_FBM,
        SolidPattern::Marble => gl::SOLID_MARBLE,
        SolidPattern::Wood => gl::SOLID_WOOD,
        SolidPattern::Granite => gl::SOLID_GRANITE,
    }
}

impl GpuDraw {
    pub fn new(model: Mat4, material_index: u32) -> GpuDraw {
        // Normals transform by the inverse transpose; a singular transform (zero scale) would
        // give Inf, so it falls back to the identity and the draw is degenerate anyway.
        let det = model.determinant();
        let normal = if det.abs() > 1e-30 { model.inverse().transpose() } else { Mat4::IDENTITY };
        GpuDraw {
            model: model.to_cols_array_2d(),
            normal_matrix: normal.to_cols_array_2d(),
            info: [material_index, u32::from(det < 0.0), 0, 0],
        }
    }
}

impl GpuVertex {
    /// `ao`: the baked vertex AO, carried in the normal's w.
    pub fn new(position: Vec3, normal: Vec3, tangent: Vec4, uvs: [Vec2; 2], color: Vec4, ao: f32) -> GpuVertex {
        let [uv0, uv1] = uvs;
        GpuVertex {
            position: v4(position, 1.0),
            normal: v4(normal, ao),
            tangent: tangent.to_array(),
            uv: [uv0.x, uv0.y, uv1.x, uv1.y],
            color: color.to_array(),
        }
    }
}
