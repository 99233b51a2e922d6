//! Screen-space ambient occlusion (`--ao ssao`): whether it runs, and its three passes.
//!
//! The AO needs depth and normals before the forward pass shades, since it scales the
//! ambient term only. Forward's own depth comes too late for that: reusing it would mean
//! writing the ambient term to an attachment of its own and adding it back in a compose pass
//! after the AO, two full-screen targets more per pixel. A pre-pass draws the opaque geometry
//! once more instead, into the depth buffer (which the forward pass then clears and redraws)
//! and a normal target; the AO is ray-marched against them and blurred, and the forward pass
//! samples the blurred AO at its pixel.

use super::features::{self, SceneBindings};
use super::resources::{Access, Format, ImageSpec, Resource, ResourceTable, Shape, Use};
use super::view::FrameView;
use super::{PassKind, PlannedPass, PlannedPipeline, SkippedEffect};
use crate::scene::Scene;
use crate::settings::{AoMode, AoResolution, Settings};

impl Resource {
    /// The pre-pass's geometric normals (RGB, n * 0.5 + 0.5; alpha 0 where nothing was
    /// drawn).
    pub const AO_NORMALS: Resource = Resource::named("ao normals");
    /// The AO as ray-marched, before the blur.
    pub const AO_RAW: Resource = Resource::named("ao (unblurred)");
    /// The blurred AO the forward pass samples.
    pub const AO: Resource = Resource::named("ao");
}

/// What the SSAO passes are asked to do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AoPlan {
    /// How far a ray looks, in scene units (--ao-radius, else a tenth of the diagonal).
    pub radius: f32,
    pub samples: u32,
    pub resolution: AoResolution,
}

/// The AO image's size for a frame of `width` x `height`.
pub fn ao_extent(plan: &AoPlan, width: u32, height: u32) -> (u32, u32) {
    match plan.resolution {
        AoResolution::Full => (width, height),
        AoResolution::Half => (width.div_ceil(2), height.div_ceil(2)),
    }
}

/// The AO plan and its passes (pre-pass, AO, blur), or why there is none.
pub fn ssao(
    scene: &Scene,
    settings: &Settings,
    bindings: &SceneBindings,
    (tessellated, view): (bool, &FrameView),
    images: &mut ResourceTable,
) -> Result<(AoPlan, Vec<PlannedPass>), SkippedEffect> {
    let skip = |reason: String| SkippedEffect { effect: "screen-space AO", reason };
    match settings.ao {
        AoMode::Map => {
            return Err(skip(
                "--ao map: the ambient term uses the scene's occlusion maps (--ao ssao computes AO per frame)".into(),
            ))
        }
        AoMode::Off => return Err(skip("--ao off: no occlusion on the ambient term".into())),
        AoMode::Ssao => {}
    }
    if settings.ambient.unwrap_or(scene.ambient).max_element() <= 0.0 {
        return Err(skip("the scene has no ambient light for AO to scale (--ambient R,G,B adds some)".into()));
    }
    if !features::shows_lighting(settings.debug) {
        return Err(skip(format!("--debug {} shows no lighting", settings.debug.name())));
    }
    if scene.instances.is_empty() {
        return Err(skip("the scene has no meshes to occlude anything".into()));
    }
    let (radius, whence) = match settings.ao_radius {
        Some(r) => (r, "--ao-radius"),
        None => (
            scene.bounds().map_or(1.0, |(lo, hi)| (hi - lo).length() * 0.1).max(1e-6),
            "a tenth of the scene's diagonal",
        ),
    };
    let plan = AoPlan { radius, samples: settings.ao_samples, resolution: settings.ao_resolution };
    let mut prepass_uses = vec![Use::new(Resource::SCENE_BUFFERS, Access::BufferRead)];
    if bindings.textures {
        // Displaced materials read their height map in the evaluation stage.
        let access = if tessellated { Access::SampledTessellation } else { Access::SampledFragment };
        prepass_uses.push(Use::new(Resource::TEXTURES, access));
    }
    prepass_uses.push(Use::new(Resource::AO_NORMALS, Access::ColourTarget { keep: false }));
    prepass_uses.push(Use::new(Resource::DEPTH, Access::DepthTarget { keep: false }));
    let frame = (view.width, view.height);
    let extent = ao_extent(&plan, frame.0, frame.1);
    let image = |name: &str, size| vec![ImageSpec::new(name, Format::Rgba16F, size, Shape::Flat)];
    images.declare(Resource::AO_NORMALS, image("ao normals", frame));
    images.declare(Resource::AO_RAW, image("ao (unblurred)", extent));
    images.declare(Resource::AO, image("ao", extent));
    let pipeline = |name: &str, specialization| vec![PlannedPipeline::new(name, specialization)];
    let passes = vec![
        PlannedPass::new(
            PassKind::AoPrepass,
            "--ao ssao: the opaque geometry's depth and geometric normals, before the forward pass shades \
             (forward's own depth comes after the ambient term is needed)",
            prepass_uses,
        ),
        PlannedPass::new(
            PassKind::Ssao,
            format!(
                "{} rays per pixel, ray-marched against the depth within {radius:.4} ({whence}), at {} resolution",
                plan.samples, plan.resolution
            ),
            vec![
                Use::new(Resource::SCENE_BUFFERS, Access::BufferRead),
                Use::new(Resource::DEPTH, Access::SampledCompute),
                Use::new(Resource::AO_NORMALS, Access::SampledCompute),
                Use::new(Resource::AO_RAW, Access::StorageWrite),
            ],
        )
        .pipelines(pipeline(
            "ssao",
            vec![
                ("rays", plan.samples.to_string()),
                ("radius", format!("{:.4}", plan.radius)),
                ("resolution", plan.resolution.to_string()),
            ],
        )),
        PlannedPass::new(
            PassKind::SsaoBlur,
            "a 5x5 bilateral blur of the AO, weighted by depth and normal so that edges stay",
            vec![
                Use::new(Resource::SCENE_BUFFERS, Access::BufferRead),
                Use::new(Resource::AO_RAW, Access::SampledCompute),
                Use::new(Resource::DEPTH, Access::SampledCompute),
                Use::new(Resource::AO_NORMALS, Access::SampledCompute),
                Use::new(Resource::AO, Access::StorageWrite),
            ],
        )
        .pipelines(pipeline("ssao blur", vec![("kernel", "5x5, depth and normal weighted".into())])),
    ];
    let passes = passes.into_iter().map(|p| p.unread("nothing reads the AO")).collect();
    Ok((plan, passes))
}
