//! The forward pass: what it reads (only what its pixels show), the frame's colour target and
//! depth buffer, and what its pipelines were decided to be: one per material variant, each
//! with its specialization constants, which the AO pre-pass shares with its own changes.

use super::constants::{describe, ForwardConstants, TessellationConstants};
use super::features::{self, EnvRead, ForwardVariant, SceneBindings, SceneFacts};
use super::resources::{Access, Format, ImageSpec, Resource, ResourceTable, Shape, Use};
use super::shader_codes;
use super::textures::TexturePlan;
use super::view::FrameView;
use super::{PassKind, PlannedPass, PlannedPipeline};
use crate::scene::Scene;
use crate::settings::{AoMode, DebugView, FilterOverride, NoiseAa, Settings, Shading, ShadowFilter, TargetFormat};
use crate::shader_interface::{AO_SOURCE_MAP, AO_SOURCE_OFF, AO_SOURCE_SSAO};

/// What the forward pipelines and their draws were decided to be.
#[derive(Clone, Debug, PartialEq)]
pub struct ForwardPlan {
    /// Per variant (FramePlan::variants): its pipeline's name and constants.
    pub names: Vec<String>,
    pub constants: Vec<ForwardConstants>,
    /// The texture array is filtered by the shader's EWA code (`--filter ewa`).
    pub ewa: bool,
    /// Flat shading and the barycentric view draw non-indexed and pull whole triangles.
    pub pulls_triangles: bool,
    /// Some variant displaces: the pipelines that do have the tessellation stages.
    pub tessellated: bool,
}

impl ForwardPlan {
    /// The forward pipelines of `variants` under the plan's bindings (known once the shadow
    /// passes are culled).
    pub fn of(
        settings: &Settings,
        (variants, bindings, facts, light_kinds): (&[ForwardVariant], &SceneBindings, &SceneFacts, u32),
        (textures, tessellation): (&TexturePlan, TessellationConstants),
    ) -> ForwardPlan {
        let ao_source = match (bindings.ssao, settings.ao) {
            (true, _) => AO_SOURCE_SSAO,
            (false, AoMode::Map) => AO_SOURCE_MAP,
            (false, _) => AO_SOURCE_OFF,
        };
        let constants = variants
            .iter()
            .map(|variant| {
                let f = variant.features;
                ForwardConstants {
                    shading: shader_codes::shading(settings.shading),
                    textured: f.textured,
                    texture_slots: f.texture_slots | features::TEXTURE_SLOTS_GATED_ELSEWHERE,
                    debug: shader_codes::debug_view(settings.debug),
                    // With no shadow map the comparison code is compiled out.
                    shadow_kernel: shader_codes::shadow_kernel(if bindings.shadow_atlas {
                        settings.shadows
                    } else {
                        ShadowFilter::Off
                    }),
                    reflects: f.reflects,
                    normal_map: f.normal_map,
                    bump_map: f.bump_map,
                    occlusion_map: f.occlusion_map,
                    light_kinds,
                    specular: f.specular,
                    light_count: facts.light_count,
                    point_lights: facts.point_lights,
                    directional_lights: facts.directional_lights,
                    anisotropic: textures.anisotropic,
                    tessellation,
                    displaced: f.displaced,
                    solid: f.solid,
                    noise_aa: settings.noise_aa == NoiseAa::Clamp,
                    solid_volume_count: bindings.solid_volumes,
                    ao_source,
                    ao_prepass: false,
                    pcss_search_grid: settings.pcss.search_grid,
                    pcss_filter_grid: settings.pcss.filter_grid,
                    pcss_max_texels: settings.pcss.max_texels,
                    reflection_blur: shader_codes::blur_rule(settings.reflection_blur.rule),
                    reflection_bias: settings.reflection_blur.bias,
                    material_models: f.models,
                    alpha_test: f.alpha_test,
                    vertex_colors: facts.vertex_colors,
                    vertex_ao: facts.vertex_ao,
                }
            })
            .collect();
        ForwardPlan {
            names: variants.iter().map(|v| v.name(settings.shading)).collect(),
            constants,
            ewa: settings.filter == Some(FilterOverride::Ewa),
            pulls_triangles: settings.shading == Shading::Flat || settings.debug == DebugView::Barycentric,
            tessellated: variants.iter().any(|v| v.features.displaced),
        }
    }

    /// The pipelines the forward pass (or, for `kind` AoPrepass, the pre-pass) builds.
    pub fn pipelines(
        &self,
        kind: PassKind,
        settings: &Settings,
        scene: &Scene,
        (variants, bindings): (&[ForwardVariant], &SceneBindings),
    ) -> Vec<PlannedPipeline> {
        let prepass = kind == PassKind::AoPrepass;
        let shadows = if bindings.shadow_atlas { settings.shadows.name() } else { "none" };
        variants
            .iter()
            .zip(&self.names)
            .zip(&self.constants)
            .map(|((variant, name), constants)| {
                let names: Vec<&str> = variant.materials.iter().map(|&m| scene.materials[m].name.as_str()).collect();
                let features = variant.features.names();
                let constants = if prepass { constants.for_ao_prepass() } else { *constants };
                let name = if prepass { format!("ao pre-pass: {name}") } else { name.clone() };
                PlannedPipeline::new(
                    name,
                    vec![
                        ("shading", settings.shading.name().into()),
                        ("features", if features.is_empty() { "none".into() } else { features.join(" + ") }),
                        ("shadows", shadows.into()),
                        ("environment", bindings.forward_env.name().into()),
                        ("debug", settings.debug.name().into()),
                        ("materials", names.join(", ")),
                        ("constants", describe(&constants.named())),
                    ],
                )
            })
            .collect()
    }
}

/// The format of the colour target.
pub fn colour_target_format(colour: TargetFormat) -> Format {
    match colour {
        TargetFormat::Rgba16F | TargetFormat::Auto => Format::Rgba16F,
        TargetFormat::Rgba32F => Format::Rgba32F,
        TargetFormat::Srgb8 => Format::Rgba8Srgb,
    }
}

/// The frame's colour target and depth buffer (reverse-Z D32), at the view's size.
pub fn declare_targets(view: &FrameView, colour: TargetFormat, images: &mut ResourceTable) {
    let size = (view.width, view.height);
    images.declare(
        Resource::HDR_COLOUR,
        vec![ImageSpec::new("hdr colour", colour_target_format(colour), size, Shape::Flat)],
    );
    images.declare(Resource::DEPTH, vec![ImageSpec::new("depth", Format::D32, size, Shape::Flat)]);
}

/// The forward pass reads the shadow atlas only where its pixels show lighting (or the
/// shadow factor), and the environment only where a material reflects.
/// `tessellated`: some forward pipeline displaces, so the textures are read in the
/// tessellation-evaluation stage too.
pub fn forward_pass(
    scene: &Scene,
    settings: &Settings,
    bindings: &SceneBindings,
    shadow_maps: bool,
    tessellated: bool,
) -> PlannedPass {
    let reason = if scene.instances.is_empty() {
        "clears the colour target: the scene has no meshes".to_string()
    } else {
        format!(
            "shades {}, {} triangles, under {} light(s) with {} shading",
            crate::scene::draw_batches::DrawCount::of(scene),
            scene.triangle_count(),
            scene.lights.len(),
            settings.shading.name()
        )
    };
    let mut uses = vec![Use::new(Resource::SCENE_BUFFERS, Access::BufferRead)];
    if shadow_maps && features::shows_lighting(settings.debug) {
        uses.push(Use::new(Resource::SHADOW_ATLAS, Access::SampledGraphics));
    }
    if bindings.textures {
        let access = if tessellated { Access::SampledTessellation } else { Access::SampledFragment };
        uses.push(Use::new(Resource::TEXTURES, access));
    }
    if bindings.solid_volumes > 0 {
        uses.push(Use::new(Resource::SOLID_VOLUMES, Access::SampledFragment));
    }
    if bindings.ssao {
        uses.push(Use::new(Resource::AO, Access::SampledFragment));
    }
    match bindings.forward_env {
        EnvRead::Cube => uses.push(Use::new(Resource::ENV_CUBE, Access::SampledGraphics)),
        EnvRead::LatLong => uses.push(Use::new(Resource::ENV_LAT_LONG, Access::SampledGraphics)),
        EnvRead::None => {}
    }
    let over_skybox = bindings.skybox_env != EnvRead::None && !bindings.sky_after_geometry;
    uses.push(Use::new(Resource::HDR_COLOUR, Access::ColourTarget { keep: over_skybox }));
    if bindings.forward_depth {
        uses.push(Use::new(Resource::DEPTH, Access::DepthTarget { keep: false }));
    }
    PlannedPass::new(PassKind::Forward, reason, uses).unread("a debug view draws the frame itself")
}
