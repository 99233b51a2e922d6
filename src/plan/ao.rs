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
use super::resources::{Access, Resource, Use};
use super::{PassKind, PlannedPass, SkippedEffect};
use crate::scene::Scene;
use crate::settings::{AoMode, AoResolution, Settings};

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
    tessellated: bool,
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
    let mut prepass_uses = vec![Use::new(Resource::SceneBuffers, Access::BufferRead)];
    if bindings.textures {
        // Displaced materials read their height map in the evaluation stage.
        let access = if tessellated { Access::SampledTessellation } else { Access::SampledFragment };
        prepass_uses.push(Use::new(Resource::Textures, access));
    }
    prepass_uses.push(Use::new(Resource::AoNormals, Access::ColourTarget { keep: false }));
    prepass_uses.push(Use::new(Resource::Depth, Access::DepthTarget { keep: false }));
    let passes = vec![
        PlannedPass {
            kind: PassKind::AoPrepass,
            reason: "--ao ssao: the opaque geometry's depth and geometric normals, before the forward pass shades \
                     (forward's own depth comes after the ambient term is needed)"
                .into(),
            uses: prepass_uses,
            side_effect: false,
        },
        PlannedPass {
            kind: PassKind::Ssao,
            reason: format!(
                "{} rays per pixel, ray-marched against the depth within {radius:.4} ({whence}), at {} resolution",
                plan.samples, plan.resolution
            ),
            uses: vec![
                Use::new(Resource::SceneBuffers, Access::BufferRead),
                Use::new(Resource::Depth, Access::SampledCompute),
                Use::new(Resource::AoNormals, Access::SampledCompute),
                Use::new(Resource::AoRaw, Access::StorageWrite),
            ],
            side_effect: false,
        },
        PlannedPass {
            kind: PassKind::SsaoBlur,
            reason: "a 5x5 bilateral blur of the AO, weighted by depth and normal so that edges stay".into(),
            uses: vec![
                Use::new(Resource::SceneBuffers, Access::BufferRead),
                Use::new(Resource::AoRaw, Access::SampledCompute),
                Use::new(Resource::Depth, Access::SampledCompute),
                Use::new(Resource::AoNormals, Access::SampledCompute),
                Use::new(Resource::Ao, Access::StorageWrite),
            ],
            side_effect: false,
        },
    ];
    Ok((plan, passes))
}
