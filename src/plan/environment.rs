//! The once-passes of a scene's environment and the sizes of its images. A lat-long source
//! gets its mip chain, then is converted into the cube's level 0, whose chain follows; six
//! faces are uploaded into the cube as they are, and a lat-long map is resampled from them on
//! the CPU. Reachability then keeps only the passes whose images something reads.

use super::features::EnvRead;
use super::resources::{Access, Levels, Resource, Use};
use super::{MipTarget, PassKind, PlannedPass};
use crate::scene::environment::{EnvSource, Environment};
use crate::settings::{EnvMap, Settings, MAX_ENV_FACE_SIZE};

/// The side of the cube map's faces: `--env-res`, or the source's natural size.
pub fn cube_size(env: &Environment, settings: &Settings) -> u32 {
    match &env.source {
        EnvSource::Faces { size, .. } => *size,
        EnvSource::LatLong { .. } => {
            settings.env_res.unwrap_or_else(|| env.natural_face_size()).clamp(1, MAX_ENV_FACE_SIZE)
        }
    }
}

/// The lat-long map's size: the source's, or 4N x 2N (at most 4096 x 2048) resampled from N x N
/// faces.
pub fn lat_long_size(env: &Environment) -> (u32, u32) {
    match &env.source {
        EnvSource::LatLong { width, height, .. } => (*width, *height),
        EnvSource::Faces { size, .. } => ((4 * size).min(4096), (2 * size).min(2048)),
    }
}

/// The face size N that the shaders count levels in (env_face_size in env_lookup.glsl) for
/// reads from `source`: the cube's, or the lat-long map's width / 4.
pub fn face_size(env: &Environment, settings: &Settings, source: EnvRead) -> Option<u32> {
    match source {
        EnvRead::Cube => Some(cube_size(env, settings)),
        EnvRead::LatLong => Some(lat_long_size(env).0 / 4),
        EnvRead::None => None,
    }
}

fn mips(target: MipTarget, reason: String) -> PlannedPass {
    PlannedPass {
        kind: PassKind::Mips(target),
        reason,
        uses: vec![Use::new(target.resource(), Access::MipBlits)],
        side_effect: false,
    }
}

/// The environment's candidate once-passes, in the order they run. A source that carries its
/// own levels (a KTX2) gets no chain built for it: they are uploaded as they are.
pub fn candidates(env: &Environment, settings: &Settings) -> Vec<PlannedPass> {
    let own = !env.own_mips.is_empty();
    let mut passes = chain_candidates(env, settings);
    passes.retain(|p| match (&env.source, p.kind) {
        (EnvSource::LatLong { .. }, PassKind::Mips(MipTarget::EnvLatLong)) => !own,
        (EnvSource::Faces { .. }, PassKind::Mips(MipTarget::EnvCube)) => !own,
        _ => true,
    });
    passes
}

/// Why no pass builds the source's chain, where the file carries its own levels.
pub fn own_levels_note(env: &Environment) -> Option<String> {
    (!env.own_mips.is_empty()).then(|| {
        format!(
            "environment '{}': its file carries its own {} mip levels, which are used as they are",
            env.name,
            1 + env.own_mips.len()
        )
    })
}

fn chain_candidates(env: &Environment, settings: &Settings) -> Vec<PlannedPass> {
    let name = &env.name;
    let n = cube_size(env, settings);
    match &env.source {
        EnvSource::LatLong { width, height, .. } => vec![
            mips(MipTarget::EnvLatLong, format!("builds the mip chain of the {width}x{height} lat-long map '{name}' by blits, once")),
            PlannedPass {
                kind: PassKind::Environment,
                reason: format!(
                    "converts the {width}x{height} lat-long map '{name}' into level 0 of a cube map of six {n}x{n} faces, once"
                ),
                uses: vec![
                    Use::new(Resource::EnvLatLong, Access::SampledCompute),
                    Use::levels(Resource::EnvCube, Access::StorageWrite, Levels::BASE),
                ],
                side_effect: false,
            },
            mips(MipTarget::EnvCube, format!("builds the mip chain of the {n}x{n} cube map by blits, once")),
        ],
        EnvSource::Faces { size, .. } => {
            let (w, h) = lat_long_size(env);
            vec![
                mips(MipTarget::EnvCube, format!("builds the mip chain of the six {size}x{size} faces '{name}' by blits, once")),
                mips(
                    MipTarget::EnvLatLong,
                    format!("builds the mip chain of the {w}x{h} lat-long map resampled from the faces '{name}' on the CPU, once"),
                ),
            ]
        }
    }
}

/// Why an environment pass that nothing reads is left out.
pub fn unread_reason(kind: PassKind, settings: &Settings) -> String {
    let cube = matches!(kind, PassKind::Environment | PassKind::Mips(MipTarget::EnvCube));
    if !cube {
        return "nothing reads a lat-long map".into();
    }
    if settings.env_map == EnvMap::Spherical {
        "nothing reads the environment cube: --env-map spherical reads the lat-long map".into()
    } else {
        "nothing reads the environment cube".into()
    }
}
