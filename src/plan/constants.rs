//! The specialization constants the plan decides for each pipeline, as the plain values the
//! shaders receive, each named and paired with its id from src/shader_interface.rs (the
//! shaders' `layout(constant_id = SPEC_*)`). A pass turns `pairs()` into its pipeline's
//! specialization; `blinn plan` prints `named()`: the two are one list.

use crate::shader_interface::*;

/// The constants of forward.vert and forward.frag (one set for both stages).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ForwardConstants {
    /// SHADING_*.
    pub shading: u32,
    /// The pipeline's materials sample textures.
    pub textured: bool,
    /// Which slots have textures (plan::features::MaterialFeatures::texture_slots).
    pub texture_slots: u32,
    /// DEBUG_*.
    pub debug: u32,
    /// SHADOW_*: SHADOW_OFF when the frame has no shadow map, and the comparison code goes.
    pub shadow_kernel: u32,
    pub reflects: bool,
    pub normal_map: bool,
    /// Has a height map that bumps the shading normal (Phong shading only).
    pub bump_map: bool,
    pub occlusion_map: bool,
    /// The scene's light kinds, LIGHT_*_BIT (plan::features::light_kinds).
    pub light_kinds: u32,
    pub specular: bool,
    pub light_count: u32,
    /// The point and directional lights among them, in the light buffer's first slots.
    pub point_lights: u32,
    pub directional_lights: u32,
    /// Some texture of the scene filters anisotropically.
    pub anisotropic: bool,
    /// The tessellation's constants, and the texture array's size (TessellationConstants).
    pub tessellation: TessellationConstants,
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
    /// `--shadows pcss`'s grid sides and reach, in texels.
    pub pcss_search_grid: u32,
    pub pcss_filter_grid: u32,
    pub pcss_max_texels: u32,
    /// BLUR_*, and the levels added to the level it picks.
    pub reflection_blur: u32,
    pub reflection_bias: i32,
    /// The pipeline's material models (MODEL_*_BIT) and whether they are alpha-tested.
    pub material_models: u32,
    pub alpha_test: bool,
    /// Some mesh of the scene has vertex colours, per-vertex AO.
    pub vertex_colors: bool,
    pub vertex_ao: bool,
}

impl ForwardConstants {
    /// (name, constant id, value) of every constant.
    pub fn named(&self) -> Vec<(&'static str, u32, u32)> {
        let t = self.tessellation;
        vec![
            ("shading", SPEC_SHADING, self.shading),
            ("texture count", SPEC_TEXTURE_COUNT, t.texture_count),
            ("textured", SPEC_TEXTURED, u32::from(self.textured)),
            ("texture slots", SPEC_TEXTURE_SLOTS, self.texture_slots),
            ("debug", SPEC_DEBUG, self.debug),
            ("shadow kernel", SPEC_SHADOW_KERNEL, self.shadow_kernel),
            ("reflects", SPEC_REFLECTS, u32::from(self.reflects)),
            ("normal map", SPEC_NORMAL_MAP, u32::from(self.normal_map)),
            ("occlusion map", SPEC_OCCLUSION_MAP, u32::from(self.occlusion_map)),
            ("light kinds", SPEC_LIGHT_KINDS, self.light_kinds),
            ("specular", SPEC_SPECULAR, u32::from(self.specular)),
            ("light count", SPEC_LIGHT_COUNT, self.light_count),
            ("point lights", SPEC_POINT_LIGHTS, self.point_lights),
            ("directional lights", SPEC_DIRECTIONAL_LIGHTS, self.directional_lights),
            ("anisotropic", SPEC_ANISOTROPIC, u32::from(self.anisotropic)),
            ("bump map", SPEC_BUMP_MAP, u32::from(self.bump_map)),
            ("tessellation level", SPEC_TESS_LEVEL, t.level),
            ("tessellation edge px", SPEC_TESS_EDGE_PX, t.edge_px),
            ("tessellation max", SPEC_TESS_MAX, t.max),
            ("displaced", SPEC_DISPLACED, u32::from(self.displaced)),
            ("solid", SPEC_SOLID, u32::from(self.solid)),
            ("noise aa", SPEC_NOISE_AA, u32::from(self.noise_aa)),
            ("solid volume count", SPEC_SOLID_VOLUME_COUNT, self.solid_volume_count.max(1)),
            ("ao source", SPEC_AO_SOURCE, self.ao_source),
            ("ao pre-pass", SPEC_AO_PREPASS, u32::from(self.ao_prepass)),
            ("pcss search grid", SPEC_PCSS_SEARCH_GRID, self.pcss_search_grid),
            ("pcss filter grid", SPEC_PCSS_FILTER_GRID, self.pcss_filter_grid),
            ("pcss max texels", SPEC_PCSS_MAX_TEXELS, self.pcss_max_texels),
            ("reflection blur", SPEC_REFLECTION_BLUR, self.reflection_blur),
            // The shader's `const int` reads the same 32 bits.
            ("reflection bias", SPEC_REFLECTION_BIAS, self.reflection_bias as u32),
            ("material models", SPEC_MATERIAL_MODELS, self.material_models),
            ("alpha test", SPEC_ALPHA_TEST, u32::from(self.alpha_test)),
            ("vertex colours", SPEC_VERTEX_COLORS, u32::from(self.vertex_colors)),
            ("vertex ao", SPEC_VERTEX_AO, u32::from(self.vertex_ao)),
        ]
    }

    /// (constant id, value) for every constant.
    pub fn pairs(&self) -> Vec<(u32, u32)> {
        self.named().into_iter().map(|(_, id, value)| (id, value)).collect()
    }

    /// These constants as the SSAO pre-pass needs them: no lighting, shadows, reflection or
    /// solid texture (it writes the normal and stops), the geometry as forward draws it
    /// (displacement and its levels kept).
    pub fn for_ao_prepass(self) -> ForwardConstants {
        ForwardConstants {
            debug: DEBUG_NONE,
            shadow_kernel: SHADOW_OFF,
            reflects: false,
            solid: false,
            solid_volume_count: 1,
            ao_source: AO_SOURCE_OFF,
            ao_prepass: true,
            ..self
        }
    }
}

/// The constants of displacement's tessellation stages (forward.tesc, forward.tese and
/// shadow.tese): the shadow passes tessellate at the forward pass's levels, so that the
/// displaced surface that casts is the one that is seen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TessellationConstants {
    /// Entries of the shader's texture array (1 when the scene has none, and no array).
    pub texture_count: u32,
    /// Every edge's level (0: auto, the level already within the device's maximum), auto's
    /// target edge on screen in pixels, the device's largest level.
    pub level: u32,
    pub edge_px: u32,
    pub max: u32,
}

impl TessellationConstants {
    pub fn named(&self) -> Vec<(&'static str, u32, u32)> {
        vec![
            ("texture count", SPEC_TEXTURE_COUNT, self.texture_count),
            ("tessellation level", SPEC_TESS_LEVEL, self.level),
            ("tessellation edge px", SPEC_TESS_EDGE_PX, self.edge_px),
            ("tessellation max", SPEC_TESS_MAX, self.max),
        ]
    }

    pub fn pairs(&self) -> Vec<(u32, u32)> {
        self.named().into_iter().map(|(_, id, value)| (id, value)).collect()
    }
}

/// The constant of skybox.frag: every pixel's footprint is under one texel of level 0
/// (plan::minification::skybox_magnified), so the shader reads level 0 without working the
/// level out.
pub fn skybox_pairs(magnified: bool) -> Vec<(u32, u32)> {
    vec![(SPEC_MAGNIFIED, u32::from(magnified))]
}

/// The names `blinn plan` prints for a pipeline's constants: "name value, ...".
pub fn describe(named: &[(&'static str, u32, u32)]) -> String {
    named.iter().map(|(name, _, value)| format!("{name} {value}")).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn forward() -> ForwardConstants {
        ForwardConstants {
            shading: SHADING_GOURAUD,
            textured: true,
            texture_slots: 0xff,
            debug: DEBUG_NONE,
            shadow_kernel: SHADOW_PCF3,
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
            tessellation: TessellationConstants { texture_count: 4, level: 0, edge_px: 8, max: 64 },
            displaced: false,
            solid: false,
            noise_aa: true,
            solid_volume_count: 1,
            ao_source: AO_SOURCE_MAP,
            ao_prepass: false,
            pcss_search_grid: 8,
            pcss_filter_grid: 5,
            pcss_max_texels: 24,
            reflection_blur: BLUR_LOBE_AND_FOOTPRINT,
            reflection_bias: -1,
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
        assert_eq!(value(SPEC_REFLECTION_BIAS), Some(u32::MAX));
        assert_eq!(skybox_pairs(true), [(SPEC_MAGNIFIED, 1)]);
        let prepass = forward().for_ao_prepass().pairs();
        assert!(prepass.contains(&(SPEC_AO_PREPASS, 1)) && prepass.contains(&(SPEC_SHADOW_KERNEL, SHADOW_OFF)));
    }
}
