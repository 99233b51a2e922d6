//! The specialization constants of the forward and skybox pipelines, by name. Each struct
//! pairs its fields with the constant ids of src/shader_interface.rs (the shaders'
//! `layout(constant_id = SPEC_*)`), so that no list of values has to follow the ids' order.

use crate::gpu::pipeline::Specialization;
use crate::plan::shader_codes;
use crate::settings::{DebugView, PcssConstants, ReflectionBlur, Settings, Shading, ShadowFilter, Tessellation};
use crate::shader_interface::{
    SPEC_ALPHA_TEST, SPEC_ANISOTROPIC, SPEC_AO_PREPASS, SPEC_AO_SOURCE, SPEC_BUMP_MAP, SPEC_DEBUG,
    SPEC_DIRECTIONAL_LIGHTS, SPEC_DISPLACED, SPEC_LIGHT_COUNT, SPEC_LIGHT_KINDS, SPEC_MAGNIFIED, SPEC_MATERIAL_MODELS,
    SPEC_NOISE_AA, SPEC_NORMAL_MAP, SPEC_OCCLUSION_MAP, SPEC_PCSS_FILTER_GRID, SPEC_PCSS_MAX_TEXELS,
    SPEC_PCSS_SEARCH_GRID, SPEC_POINT_LIGHTS, SPEC_REFLECTION_BIAS, SPEC_REFLECTION_BLUR, SPEC_REFLECTS, SPEC_SHADING,
    SPEC_SHADOW_KERNEL, SPEC_SOLID, SPEC_SOLID_VOLUME_COUNT, SPEC_SPECULAR, SPEC_TESS_EDGE_PX, SPEC_TESS_LEVEL,
    SPEC_TESS_MAX, SPEC_TEXTURED, SPEC_TEXTURE_COUNT, SPEC_TEXTURE_SLOTS, SPEC_VERTEX_AO, SPEC_VERTEX_COLORS,
};

/// The constants of forward.vert and forward.frag (one set for both stages).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ForwardConstants {
    pub shading: Shading,
    /// Entries of the shader's texture array (1 when the scene has none, and no array).
    pub texture_count: u32,
    /// The pipeline's materials sample textures.
    pub textured: bool,
    /// Which slots have textures (plan::features::MaterialFeatures::texture_slots).
    pub texture_slots: u32,
    pub debug: DebugView,
    /// ShadowFilter::Off when the frame has no shadow map: the comparison code goes.
    pub shadow_kernel: ShadowFilter,
    pub reflects: bool,
    pub normal_map: bool,
    /// Has a height map that bumps the shading normal (Phong shading only).
    pub bump_map: bool,
    pub occlusion_map: bool,
    /// The scene's light kinds, LIGHT_*_BIT (plan::features::light_kinds).
    pub light_kinds: u32,
    pub specular: bool,
    pub light_count: u32,
    /// The point and directional lights among them, in the light buffer's first slots
    /// (gpu_scene::lights::LightSlots).
    pub point_lights: u32,
    pub directional_lights: u32,
    /// Some texture of the scene filters anisotropically.
    pub anisotropic: bool,
    /// Tessellation of displaced materials: every edge's level (0: auto), auto's target edge
    /// length on screen in pixels, and the device's largest level.
    pub tess_level: u32,
    pub tess_edge_px: u32,
    pub tess_max: u32,
    /// The geometry is displaced by tessellation (forward.frag's shadow offset).
    pub displaced: bool,
    /// A solid texture, and whether its octaves fade at the footprint (--noise-aa).
    pub solid: bool,
    pub noise_aa: bool,
    /// Entries of the baked solid volumes' array (1 when there is none, and no array).
    pub solid_volume_count: u32,
    /// AO_SOURCE_*: what scales the ambient term.
    pub ao_source: u32,
    /// The SSAO pre-pass's pipeline: it writes the geometric normal instead of shading.
    pub ao_prepass: bool,
    /// `--shadows pcss`'s grids and reach.
    pub pcss: PcssConstants,
    pub reflection_blur: ReflectionBlur,
    /// The pipeline's material models (MODEL_*_BIT) and whether they are alpha-tested
    /// (plan::features::MaterialFeatures).
    pub material_models: u32,
    pub alpha_test: bool,
    /// Some mesh of the scene has vertex colours, per-vertex AO (gpu_scene::SceneFacts).
    pub vertex_colors: bool,
    pub vertex_ao: bool,
}

impl ForwardConstants {
    /// (constant id, value) for every constant.
    pub fn pairs(&self) -> [(u32, u32); 34] {
        [
            (SPEC_SHADING, shader_codes::shading(self.shading)),
            (SPEC_TEXTURE_COUNT, self.texture_count),
            (SPEC_TEXTURED, u32::from(self.textured)),
            (SPEC_TEXTURE_SLOTS, self.texture_slots),
            (SPEC_DEBUG, shader_codes::debug_view(self.debug)),
            (SPEC_SHADOW_KERNEL, shader_codes::shadow_kernel(self.shadow_kernel)),
            (SPEC_REFLECTS, u32::from(self.reflects)),
            (SPEC_NORMAL_MAP, u32::from(self.normal_map)),
            (SPEC_OCCLUSION_MAP, u32::from(self.occlusion_map)),
            (SPEC_LIGHT_KINDS, self.light_kinds),
            (SPEC_SPECULAR, u32::from(self.specular)),
            (SPEC_LIGHT_COUNT, self.light_count),
            (SPEC_POINT_LIGHTS, self.point_lights),
            (SPEC_DIRECTIONAL_LIGHTS, self.directional_lights),
            (SPEC_ANISOTROPIC, u32::from(self.anisotropic)),
            (SPEC_BUMP_MAP, u32::from(self.bump_map)),
            (SPEC_TESS_LEVEL, self.tess_level),
            (SPEC_TESS_EDGE_PX, self.tess_edge_px),
            (SPEC_TESS_MAX, self.tess_max),
            (SPEC_DISPLACED, u32::from(self.displaced)),
            (SPEC_SOLID, u32::from(self.solid)),
            (SPEC_NOISE_AA, u32::from(self.noise_aa)),
            (SPEC_SOLID_VOLUME_COUNT, self.solid_volume_count.max(1)),
            (SPEC_AO_SOURCE, self.ao_source),
            (SPEC_AO_PREPASS, u32::from(self.ao_prepass)),
            (SPEC_PCSS_SEARCH_GRID, self.pcss.search_grid),
            (SPEC_PCSS_FILTER_GRID, self.pcss.filter_grid),
            (SPEC_PCSS_MAX_TEXELS, self.pcss.max_texels),
            (SPEC_REFLECTION_BLUR, shader_codes::blur_rule(self.reflection_blur.rule)),
            // The shader's `const int` reads the same 32 bits.
            (SPEC_REFLECTION_BIAS, self.reflection_blur.bias as u32),
            (SPEC_MATERIAL_MODELS, self.material_models),
            (SPEC_ALPHA_TEST, u32::from(self.alpha_test)),
            (SPEC_VERTEX_COLORS, u32::from(self.vertex_colors)),
            (SPEC_VERTEX_AO, u32::from(self.vertex_ao)),
        ]
    }

    pub fn specialization(&self) -> Specialization {
        Specialization::from_pairs(&self.pairs())
    }
}

/// The constants of the shadow pass's tessellated pipeline (forward.tesc and shadow.tese):
/// the same levels as the forward pass's, so that the displaced surface that casts is the one
/// that is seen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TessellationConstants {
    pub texture_count: u32,
    /// Every edge's level (0: auto), auto's target edge on screen in pixels, the device's
    /// largest level.
    pub level: u32,
    pub edge_px: u32,
    pub max: u32,
}

impl TessellationConstants {
    /// From --tessellation and --tess-edge, with a level clamped to the device's maximum.
    pub fn of(settings: &Settings, texture_count: u32, device_max: u32) -> TessellationConstants {
        TessellationConstants {
            texture_count,
            level: match settings.tessellation {
                Tessellation::Level(n) => n.min(device_max),
                Tessellation::Auto | Tessellation::Off => 0,
            },
            edge_px: settings.tess_edge.max(1),
            max: device_max.max(1),
        }
    }

    pub fn pairs(&self) -> [(u32, u32); 4] {
        [
            (SPEC_TEXTURE_COUNT, self.texture_count),
            (SPEC_TESS_LEVEL, self.level),
            (SPEC_TESS_EDGE_PX, self.edge_px),
            (SPEC_TESS_MAX, self.max),
        ]
    }

    pub fn specialization(&self) -> Specialization {
        Specialization::from_pairs(&self.pairs())
    }
}

/// The constant of skybox.frag.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SkyboxConstants {
    /// plan::minification::skybox_magnified: every pixel's footprint is under one texel of
    /// level 0, so the shader reads level 0 without working the level out.
    pub magnified: bool,
}

impl SkyboxConstants {
    pub fn pairs(&self) -> [(u32, u32); 1] {
        [(SPEC_MAGNIFIED, u32::from(self.magnified))]
    }

    pub fn specialization(&self) -> Specialization {
        Specialization::from_pairs(&self.pairs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shader_interface::{LIGHT_POINT_BIT, MODEL_METAL_ROUGH_BIT, SHADING_GOURAUD, SHADOW_PCF3};

    fn forward() -> ForwardConstants {
        ForwardConstants {
            shading: Shading::Gouraud,
            texture_count: 4,
            textured: true,
            texture_slots: crate::plan::features::TEXTURE_SLOTS_ALL,
            debug: DebugView::None,
            shadow_kernel: ShadowFilter::Pcf3,
            reflects: false,
            normal_map: true,
            bump_map: false,
            occlusion_map: false,
            light_kinds: LIGHT_POINT_BIT,
            specular: true,
            light_count: 2,
            point_lights: 2,
            directional_lights: 0,
            anisotropic: false,
            tess_level: 0,
            tess_edge_px: 8,
            tess_max: 64,
            displaced: false,
            solid: false,
            noise_aa: true,
            solid_volume_count: 1,
            ao_source: crate::shader_interface::AO_SOURCE_MAP,
            ao_prepass: false,
            pcss: PcssConstants::default(),
            reflection_blur: ReflectionBlur::default(),
            material_models: MODEL_METAL_ROUGH_BIT,
            alpha_test: true,
            vertex_colors: false,
            vertex_ao: true,
        }
    }

    #[test]
    fn the_forward_constants_have_ids_0_to_33_once_each() {
        let mut ids: Vec<u32> = forward().pairs().iter().map(|&(id, _)| id).collect();
        ids.sort_unstable();
        assert_eq!(ids, (0..34).collect::<Vec<_>>());
    }

    #[test]
    fn each_field_goes_to_its_own_constant() {
        let pairs = forward().pairs();
        let value = |id: u32| pairs.iter().find(|&&(i, _)| i == id).map(|&(_, v)| v);
        assert_eq!(value(SPEC_SHADING), Some(SHADING_GOURAUD));
        assert_eq!(value(SPEC_TEXTURE_COUNT), Some(4));
        assert_eq!(value(SPEC_SHADOW_KERNEL), Some(SHADOW_PCF3));
        assert_eq!(value(SPEC_LIGHT_KINDS), Some(LIGHT_POINT_BIT));
        assert_eq!(value(SPEC_LIGHT_COUNT), Some(2));
        assert_eq!((value(SPEC_POINT_LIGHTS), value(SPEC_DIRECTIONAL_LIGHTS)), (Some(2), Some(0)));
        assert_eq!((value(SPEC_NORMAL_MAP), value(SPEC_OCCLUSION_MAP)), (Some(1), Some(0)));
        assert_eq!((value(SPEC_MATERIAL_MODELS), value(SPEC_ALPHA_TEST)), (Some(MODEL_METAL_ROUGH_BIT), Some(1)));
        assert_eq!((value(SPEC_VERTEX_COLORS), value(SPEC_VERTEX_AO)), (Some(0), Some(1)));
        assert_eq!(SkyboxConstants { magnified: true }.pairs(), [(SPEC_MAGNIFIED, 1)]);
    }
}
