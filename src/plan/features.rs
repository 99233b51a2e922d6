//! What a scene's shaders need, derived from the scene, the settings and the frame plan: the
//! optional bindings of the scene's descriptor set (an image exists only when something reads
//! it, and the shader variant declaring the binding is picked to match), and per material the
//! code its forward pipeline keeps. The renderer builds exactly this and `blinn plan` lists
//! it, so the two cannot disagree. No Vulkan in this file.
//!
//! Two mechanisms, for two reasons. A binding that may be missing needs a compile-time
//! variant (build.rs's `// variants:`): code behind a specialization constant still counts as
//! a static use of its binding, and lavapipe has no descriptorBindingPartiallyBound. Code
//! that only costs time (normal and occlusion maps, reflections, the shadow filter) is cut
//! by specialization constants, one pipeline per distinct set of them.

use crate::scene::environment::EnvSource;
use crate::scene::material::HeightMode;
use crate::scene::{AlphaMode, Material, Scene};
use crate::settings::{BumpOverride, DebugView, EnvMap, Settings, Shading, Tessellation};
use crate::shader_interface::{ENV_CUBE, ENV_LAT_LONG, ENV_NONE, MODEL_EXPLICIT_BIT, MODEL_METAL_ROUGH_BIT};

/// Where a shader reads the environment (ENV_SOURCE in shaders/include/env_lookup.glsl);
/// `as u32` gives its value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum EnvRead {
    None = ENV_NONE,
    Cube = ENV_CUBE,
    LatLong = ENV_LAT_LONG,
}

impl EnvRead {
    pub fn name(self) -> &'static str {
        match self {
            EnvRead::None => "none",
            EnvRead::Cube => "cube",
            EnvRead::LatLong => "lat-long",
        }
    }
}

/// The scene descriptor set's optional bindings, and the environment images made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SceneBindings {
    /// The texture array (BINDING_TEXTURES): the scene has textures.
    pub textures: bool,
    /// The shadow atlas (BINDING_SHADOW_ATLAS): the plan has a shadow pass.
    pub shadow_atlas: bool,
    pub forward_env: EnvRead,
    /// None without an environment (then no skybox pass runs).
    pub skybox_env: EnvRead,
    /// The skybox is drawn after the forward pass, depth-tested against the far plane, so
    /// only the pixels geometry leaves open look up the sky: when no drawn material blends
    /// (blended surfaces need the sky under them first, and then it is drawn before).
    pub sky_after_geometry: bool,
    /// The cube map exists (BINDING_ENV_CUBE): the forward shader or the skybox reads it.
    pub env_cube: bool,
    /// The lat-long map is bound (BINDING_ENV_LAT_LONG): the forward shader or the skybox reads it.
    pub env_lat_long_bound: bool,
    /// The lat-long image exists: bound, or a lat-long source converted into the cube.
    pub env_lat_long_image: bool,
    /// How many baked solid textures the forward shader samples (BINDING_SOLID_VOLUMES, one
    /// volume each); 0 for none, and no binding.
    pub solid_volumes: u32,
    /// The blurred SSAO image (BINDING_SSAO): the plan has the SSAO passes.
    pub ssao: bool,
    /// The forward pass has a depth buffer (forward_needs_depth).
    pub forward_depth: bool,
}

/// Whether the forward pass needs a depth buffer. Not when the scene is one flat instance
/// (a plane cannot hide part of itself from any view) and no other pass reads or tests
/// depth: no SSAO, no volume, no sky drawn after the geometry, no tessellation, and not
/// --force-all. wgpu's mipmap example, one textured quad, has none either.
pub fn forward_needs_depth(scene: &Scene, settings: &Settings, bindings: &SceneBindings, tessellated: bool) -> bool {
    let sky_tests_depth = bindings.skybox_env != EnvRead::None && bindings.sky_after_geometry;
    if settings.derived.force_all || bindings.ssao || sky_tests_depth || tessellated || !scene.volumes.is_empty() {
        return true;
    }
    match scene.instances.len() {
        0 => false,
        1 => !crate::shadow::casters::is_flat(scene, 0),
        _ => true,
    }
}

impl SceneBindings {
    /// `shadow_maps`: whether the frame plan (after the device's limits) has a shadow pass.
    pub fn of(scene: &Scene, settings: &Settings, shadow_maps: bool) -> SceneBindings {
        let has_env = scene.environment.is_some();
        let textures = !scene.textures.is_empty();
        let reflects = has_env && scene.materials.iter().any(|m| material_features(m, scene, settings).reflects);
        let spherical = settings.env_map == EnvMap::Spherical;
        let forward_env = match (reflects, spherical || textures) {
            (false, _) => EnvRead::None,
            // Textured scenes: see ENV_SOURCE in env_lookup.glsl for why not the cube.
            (true, true) => EnvRead::LatLong,
            (true, false) => EnvRead::Cube,
        };
        let skybox_env = match (has_env, spherical) {
            (false, _) => EnvRead::None,
            (true, true) => EnvRead::LatLong,
            (true, false) => EnvRead::Cube,
        };
        // --debug env shows the cube itself.
        let env_cube = forward_env == EnvRead::Cube
            || skybox_env == EnvRead::Cube
            || (has_env && settings.debug == crate::settings::DebugView::Env);
        let env_lat_long_bound = forward_env == EnvRead::LatLong || skybox_env == EnvRead::LatLong;
        let lat_long_source = matches!(scene.environment.as_ref().map(|e| &e.source), Some(EnvSource::LatLong { .. }));
        let blends = scene
            .instances
            .iter()
            .any(|i| scene.materials.get(i.material).is_some_and(|m| m.alpha_mode == AlphaMode::Blend));
        SceneBindings {
            textures,
            shadow_atlas: shadow_maps,
            forward_env,
            skybox_env,
            sky_after_geometry: skybox_env != EnvRead::None && !blends,
            env_cube,
            env_lat_long_bound,
            env_lat_long_image: env_lat_long_bound || (env_cube && lat_long_source),
            solid_volumes: 0,
            ssao: false,
            // Decided once the other passes are known (forward_needs_depth).
            forward_depth: true,
        }
    }
}

/// The light kinds a scene has, one bit each (LIGHT_*_BIT of shader_interface.rs): the
/// forward shaders' LIGHT_KINDS, which then drop the code of the absent kinds.
pub fn light_kinds(scene: &Scene) -> u32 {
    use crate::shader_interface::{LIGHT_DIRECTIONAL_BIT, LIGHT_POINT_BIT, LIGHT_SPOT_BIT};
    scene.lights.iter().fold(0, |bits, l| {
        bits | match l.kind {
            crate::scene::LightKind::Point { .. } => LIGHT_POINT_BIT,
            crate::scene::LightKind::Directional { .. } => LIGHT_DIRECTIONAL_BIT,
            crate::scene::LightKind::Spot { .. } => LIGHT_SPOT_BIT,
        }
    })
}

/// The code a material's forward pipeline keeps (the specialization constants TEXTURED,
/// NORMAL_MAP, OCCLUSION_MAP, REFLECTS, SPECULAR).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MaterialFeatures {
    /// Samples at least one texture.
    pub textured: bool,
    /// Which of the base colour, metal-rough and emissive slots have a texture
    /// (TEXTURE_SLOT_* bits; the other slots have constants of their own). The shader's
    /// TEXTURE_SLOTS: an empty slot's sampling code goes, which matters on llvmpipe, where
    /// the code of an untaken branch still runs.
    pub texture_slots: u32,
    /// Has a normal texture and is shaded per pixel (Phong): flat and Gouraud cannot use one.
    pub normal_map: bool,
    /// Has a height map that bumps the normal, and is shaded per pixel (Phong).
    pub bump_map: bool,
    /// Has a height map that displaces the geometry: the pipeline tessellates (Phong, and
    /// --tessellation not off).
    pub displaced: bool,
    /// Has a solid texture (procedural noise pattern) that the view shows.
    pub solid: bool,
    pub occlusion_map: bool,
    /// Adds reflectivity * E(r) (the scene has an environment).
    pub reflects: bool,
    /// Has a specular term (ks > 0, or metallic-roughness, whose ks is never 0).
    pub specular: bool,
    /// The material model: MODEL_EXPLICIT_BIT or MODEL_METAL_ROUGH_BIT (both with
    /// --force-all, which then reads the model from the material).
    pub models: u32,
    /// Alpha-tested (glTF alphaMode MASK): the shader keeps its discard.
    pub alpha_test: bool,
}

impl MaterialFeatures {
    /// The names of the features on, for pipeline names and `blinn plan`.
    pub fn names(self) -> Vec<&'static str> {
        [
            (self.textured, "textured"),
            (self.texture_slots & TEXTURE_SLOT_EMISSIVE != 0, "emissive texture"),
            (self.texture_slots & TEXTURE_SLOT_METAL_ROUGH != 0, "metal-rough texture"),
            (self.normal_map, "normal map"),
            (self.bump_map, "bump map"),
            (self.displaced, "displaced (tessellated)"),
            (self.solid, "solid texture"),
            (self.occlusion_map, "occlusion map"),
            (self.reflects, "reflection"),
            (self.specular, "specular"),
            (self.models & MODEL_METAL_ROUGH_BIT != 0, "metal-rough"),
            (self.alpha_test, "alpha-tested"),
        ]
        .into_iter()
        .filter_map(|(on, name)| on.then_some(name))
        .collect()
    }
}

/// MaterialFeatures::texture_slots's bits: shaders/include/surface.glsl's SLOT_* numbers.
pub const TEXTURE_SLOT_BASE: u32 = 1 << 0;
pub const TEXTURE_SLOT_METAL_ROUGH: u32 = 1 << 1;
pub const TEXTURE_SLOT_EMISSIVE: u32 = 1 << 3;
/// Every slot: what --force-all keeps.
pub const TEXTURE_SLOTS_ALL: u32 = 0xff;
/// The normal, occlusion and height slots (2, 4, 5), which NORMAL_MAP, OCCLUSION_MAP and
/// BUMP_MAP/DISPLACED gate: always on in the shader's TEXTURE_SLOTS.
pub const TEXTURE_SLOTS_GATED_ELSEWHERE: u32 = (1 << 2) | (1 << 4) | (1 << 5);

/// What material `m` of `scene` needs; `--force-all` (settings.derived.force_all) turns every
/// feature on.
pub fn material_features(m: &Material, scene: &Scene, settings: &Settings) -> MaterialFeatures {
    let has_env = scene.environment.is_some();
    if settings.derived.force_all {
        return MaterialFeatures {
            textured: !scene.textures.is_empty(),
            texture_slots: TEXTURE_SLOTS_ALL,
            normal_map: !scene.textures.is_empty() && settings.shading == Shading::Phong,
            bump_map: !scene.textures.is_empty() && settings.shading == Shading::Phong,
            displaced: false,
            solid: true,
            occlusion_map: !scene.textures.is_empty(),
            reflects: has_env,
            specular: true,
            models: MODEL_EXPLICIT_BIT | MODEL_METAL_ROUGH_BIT,
            alpha_test: true,
        };
    }
    let textured = !scene.textures.is_empty()
        && (m.base_color_texture.is_some()
            || m.normal_texture.is_some()
            || m.occlusion_texture.is_some()
            || m.emissive_texture.is_some()
            || m.height.is_some()
            || m.metal_rough.as_ref().is_some_and(|mr| mr.texture.is_some()));
    // Metallic-roughness materials reflect with their ks, which is never zero (F0 >= 0.04).
    let reflective = m.metal_rough.is_some() || m.reflectivity.is_some_and(|r| r.max_element() > 0.0);
    // The debug views without lighting colour pixels from the vertex data and the base
    // texture's size alone.
    let lit = shows_lighting(settings.debug);
    // Occlusion scales only the ambient term: without ambient light it changes nothing.
    let ambient_light = settings.ambient.unwrap_or(scene.ambient).max_element() > 0.0;
    let maps = settings.ao == crate::settings::AoMode::Map;
    // The shading normal is what --debug normals shows, so the maps that bend it stay.
    let bent = (lit || settings.debug == DebugView::Normals) && textured && settings.shading == Shading::Phong;
    // Displaced geometry is drawn in every view under Phong shading. "displacement" shades
    // with the displaced surface's normal at the generated vertices; "both" bumps the
    // undisplaced normal per pixel on top, which keeps the detail finer than the tessellation.
    let displaced = textured
        && settings.shading == Shading::Phong
        && settings.tessellation != Tessellation::Off
        && m.height.as_ref().is_some_and(|h| h.mode != HeightMode::Bump);
    let slot = |on: bool, bit: u32| if textured && on { bit } else { 0 };
    let texture_slots = slot(m.base_color_texture.is_some(), TEXTURE_SLOT_BASE)
        | slot(m.metal_rough.as_ref().is_some_and(|mr| mr.texture.is_some()), TEXTURE_SLOT_METAL_ROUGH)
        | slot(m.emissive_texture.is_some(), TEXTURE_SLOT_EMISSIVE);
    MaterialFeatures {
        textured,
        texture_slots,
        normal_map: bent && m.normal_texture.is_some(),
        bump_map: bent && m.height.as_ref().is_some_and(|h| h.bumps()),
        displaced,
        // The pattern colours the lit views, bumps the normal --debug normals shows, and is
        // what --debug noise shows.
        solid: m.solid.is_some() && (lit || matches!(settings.debug, DebugView::Normals | DebugView::Noise)),
        occlusion_map: lit && ambient_light && maps && textured && m.occlusion_texture.is_some(),
        reflects: lit && has_env && reflective,
        specular: lit && (m.metal_rough.is_some() || m.ks.max_element() > 0.0),
        models: if m.metal_rough.is_some() { MODEL_METAL_ROUGH_BIT } else { MODEL_EXPLICIT_BIT },
        alpha_test: matches!(m.alpha_mode, AlphaMode::Mask { .. }),
    }
}

/// Whether the picture `view` shows still shows lighting: the mip-level, UV, normal,
/// barycentric and noise views colour each pixel from one quantity, so nothing reads the
/// shadow maps or the environment's reflection (the plan culls them).
pub fn shows_lighting(view: DebugView) -> bool {
    !matches!(
        view,
        DebugView::MipLevel
            | DebugView::Uv
            | DebugView::Normals
            | DebugView::NormalsGeometric
            | DebugView::Barycentric
            | DebugView::Noise
    )
}

/// `--bump` applied to the scene's materials, before planning and upload: `off` drops height
/// maps that only bump and turns "both" into "displacement"; forward and central set every
/// height map's difference.
pub fn apply_bump(bump: BumpOverride, materials: &mut [Material]) {
    use crate::scene::material::HeightDifference;
    for m in materials.iter_mut() {
        let Some(height) = m.height.as_mut() else { continue };
        match (bump, height.mode) {
            (BumpOverride::Material, _) | (BumpOverride::Off, HeightMode::Displacement) => {}
            (BumpOverride::Off, HeightMode::Bump) => m.height = None,
            (BumpOverride::Off, HeightMode::Both) => height.mode = HeightMode::Displacement,
            (BumpOverride::Forward, _) => height.difference = HeightDifference::Forward,
            (BumpOverride::Central, _) => height.difference = HeightDifference::Central,
        }
    }
}

/// The settings the plan works with: `--tessellation` off where the device has no
/// tessellation shaders and some material asks for displacement, and a level over the
/// device's maximum clamped to it, each with a warning.
pub fn tessellation_within_limits(
    scene: &Scene,
    settings: &Settings,
    limits: &super::DeviceLimits,
) -> (Settings, Option<String>) {
    let displaces = scene.materials.iter().any(|m| m.height.as_ref().is_some_and(|h| h.mode != HeightMode::Bump));
    let mut settings = settings.clone();
    let warning = match settings.tessellation {
        Tessellation::Off => None,
        _ if limits.max_tessellation_level == 0 => {
            settings.tessellation = Tessellation::Off;
            displaces.then(|| "this device has no tessellation shaders: displacement is not drawn".to_string())
        }
        Tessellation::Level(n) if n > limits.max_tessellation_level => {
            settings.tessellation = Tessellation::Level(limits.max_tessellation_level);
            Some(format!(
                "--tessellation {n}: this device tessellates up to level {}, which is used",
                limits.max_tessellation_level
            ))
        }
        _ => None,
    };
    (settings, warning)
}

/// Displacement's tessellation constants, for the forward and the shadow pipelines alike:
/// the level of `--tessellation N` (already within the device's maximum), auto's target edge,
/// and the device's largest level.
pub fn tessellation_constants(
    settings: &Settings,
    facts: &SceneFacts,
    limits: &super::DeviceLimits,
) -> super::constants::TessellationConstants {
    super::constants::TessellationConstants {
        texture_count: facts.texture_count,
        level: match settings.tessellation {
            Tessellation::Level(n) => n,
            Tessellation::Auto | Tessellation::Off => 0,
        },
        edge_px: settings.tess_edge.max(1),
        max: limits.max_tessellation_level.max(1),
    }
}

/// One forward pipeline: a set of features, opaque or blended, and the materials drawn with it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ForwardVariant {
    pub features: MaterialFeatures,
    pub blend: bool,
    pub materials: Vec<usize>,
}

impl ForwardVariant {
    /// "forward phong [textured, normal map] blended".
    pub fn name(&self, shading: Shading) -> String {
        let names = self.features.names();
        let features = if names.is_empty() { String::new() } else { format!(" [{}]", names.join(", ")) };
        format!("forward {}{features}{}", shading.name(), if self.blend { " blended" } else { "" })
    }
}

/// The forward pipelines a scene needs: one per distinct (features, blended) among the
/// materials its instances use, in a fixed order.
pub fn forward_variants(scene: &Scene, settings: &Settings) -> Vec<ForwardVariant> {
    let mut used: Vec<usize> = scene.instances.iter().map(|i| i.material).collect();
    used.sort_unstable();
    used.dedup();
    let mut variants: Vec<ForwardVariant> = Vec::new();
    for m in used {
        let material = &scene.materials[m];
        let features = material_features(material, scene, settings);
        let blend = material.alpha_mode == AlphaMode::Blend;
        match variants.iter_mut().find(|v| v.features == features && v.blend == blend) {
            Some(v) => v.materials.push(m),
            None => variants.push(ForwardVariant { features, blend, materials: vec![m] }),
        }
    }
    variants.sort_by_key(|v| (v.blend, v.features));
    variants
}

/// Per scene material (`count` of them): whether its geometry is displaced by tessellation,
/// in the forward pass and in every shadow pass.
pub fn displaced_materials(variants: &[ForwardVariant], count: usize) -> Vec<bool> {
    let mut displaced = vec![false; count];
    for variant in variants.iter().filter(|v| v.features.displaced) {
        for &m in &variant.materials {
            if let Some(d) = displaced.get_mut(m) {
                *d = true;
            }
        }
    }
    displaced
}

/// What the shaders are specialised on that comes from the scene's content.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SceneFacts {
    /// Entries of the shaders' texture array (1 when the scene has none, and no array).
    pub texture_count: u32,
    /// How many materials the scene has.
    pub material_count: usize,
    /// How many lights the scene has (the shaders' LIGHT_COUNT), and how many of them are
    /// point and directional lights, which fill the light buffer's first slots in that order
    /// (gpu_scene::lights::LightSlots; the shaders' POINT_LIGHTS and DIRECTIONAL_LIGHTS).
    pub light_count: u32,
    pub point_lights: u32,
    pub directional_lights: u32,
    /// Whether some mesh has vertex colours, per-vertex AO: the forward shader reads them
    /// only then.
    pub vertex_colors: bool,
    pub vertex_ao: bool,
}

impl SceneFacts {
    pub fn of(scene: &Scene) -> SceneFacts {
        use crate::scene::LightKind;
        let count = |kind: fn(&LightKind) -> bool| scene.lights.iter().filter(|l| kind(&l.kind)).count() as u32;
        SceneFacts {
            texture_count: scene.textures.len().max(1) as u32,
            material_count: scene.materials.len(),
            light_count: scene.lights.len() as u32,
            point_lights: count(|k| matches!(k, LightKind::Point { .. })),
            directional_lights: count(|k| matches!(k, LightKind::Directional { .. })),
            vertex_colors: scene.meshes.iter().any(|m| !m.colors.is_empty()),
            vertex_ao: scene.meshes.iter().any(|m| !m.ao.is_empty()),
        }
    }
}

/// The variant that draws material `m`.
pub fn variant_of(variants: &[ForwardVariant], m: usize) -> Option<usize> {
    variants.iter().position(|v| v.materials.contains(&m))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::builtin;

    #[test]
    fn a_vertex_stream_is_on_when_some_mesh_has_it() {
        use crate::scene::Mesh;
        use glam::{Vec3, Vec4};
        let mesh = |colors, ao| Mesh {
            positions: vec![Vec3::ZERO; 3],
            colors: vec![Vec4::ONE; colors],
            ao: vec![0.5; ao],
            ..Mesh::default()
        };
        let mut scene = Scene { meshes: vec![mesh(0, 0), mesh(0, 0)], ..Scene::default() };
        let streams = |s: &Scene| (SceneFacts::of(s).vertex_colors, SceneFacts::of(s).vertex_ao);
        assert_eq!(streams(&scene), (false, false));
        scene.meshes[1] = mesh(3, 0);
        assert_eq!(streams(&scene), (true, false));
        scene.meshes[0] = mesh(0, 3);
        assert_eq!(streams(&scene), (true, true));
    }

    #[test]
    fn untextured_scenes_without_environment_need_one_plain_pipeline() {
        let scene = builtin::default_scene();
        let settings = Settings::default();
        let variants = forward_variants(&scene, &settings);
        // Every material of builtin:default has a specular term, and nothing else.
        assert_eq!(variants.len(), 1, "{variants:?}");
        assert_eq!(variants[0].features.names(), ["specular"]);
        assert_eq!(variants[0].name(Shading::Phong), "forward phong [specular]");
        // Two point lights and a directional one.
        assert_eq!(light_kinds(&scene), 0b011);
        let b = SceneBindings::of(&scene, &settings, true);
        assert!(!b.textures && b.shadow_atlas && !b.env_cube && !b.env_lat_long_image);
    }

    #[test]
    fn the_mirror_reflects_and_spherical_mode_makes_no_cube() {
        let scene = builtin::mirror_scene();
        let settings = Settings::default();
        let b = SceneBindings::of(&scene, &settings, false);
        assert_eq!((b.forward_env, b.skybox_env), (EnvRead::Cube, EnvRead::Cube));
        assert!(b.env_cube);
        assert!(forward_variants(&scene, &settings).iter().any(|v| v.features.reflects));
        let spherical = Settings { env_map: EnvMap::Spherical, ..Settings::default() };
        let b = SceneBindings::of(&scene, &spherical, false);
        assert!(!b.env_cube && b.env_lat_long_bound, "{b:?}");
    }

    #[test]
    fn force_all_turns_every_feature_on() {
        let (scene, settings) = super::super::force_all(&builtin::sphere_scene(), &Settings::default());
        let variants = forward_variants(&scene, &settings);
        // Every feature but displacement, which only a displacing material asks for, every
        // texture slot, both material models and the alpha test.
        assert!(variants.iter().all(|v| v.features.names().len() == 11), "{variants:?}");
        assert!(variants.iter().all(|v| v.features.models == MODEL_EXPLICIT_BIT | MODEL_METAL_ROUGH_BIT));
    }

    #[test]
    fn the_model_and_the_alpha_test_are_the_materials_own() {
        let mut scene = builtin::default_scene();
        let settings = Settings::default();
        // Blinn-Phong materials, none alpha-tested: one pipeline without either's code.
        let variants = forward_variants(&scene, &settings);
        assert_eq!(
            (variants.len(), variants[0].features.models, variants[0].features.alpha_test),
            (1, MODEL_EXPLICIT_BIT, false)
        );
        // One material made metallic-roughness and another alpha-tested: each gets its own.
        scene.materials[0].metal_rough =
            Some(crate::scene::material::MetalRough { metallic: 0.0, roughness: 0.5, texture: None });
        scene.materials[1].alpha_mode = AlphaMode::Mask { cutoff: 0.5 };
        let variants = forward_variants(&scene, &settings);
        let of = |m: usize| variants[variant_of(&variants, m).unwrap()].features;
        assert_eq!((of(0).models, of(0).alpha_test), (MODEL_METAL_ROUGH_BIT, false));
        assert_eq!((of(1).models, of(1).alpha_test), (MODEL_EXPLICIT_BIT, true));
        assert_eq!((of(2).models, of(2).alpha_test), (MODEL_EXPLICIT_BIT, false));
        assert!(of(0).names().contains(&"metal-rough") && of(1).names().contains(&"alpha-tested"));
    }
}
