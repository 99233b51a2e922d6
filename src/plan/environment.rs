//! A scene's environment: its once-passes, its images and their sizes, and the skybox. A
//! lat-long source gets its mip chain, then is converted into the cube's level 0, whose chain
//! follows; six faces are uploaded into the cube as they are, and a lat-long map is resampled
//! from them on the CPU. Reachability then keeps only the passes whose images something reads.

use super::features::{EnvRead, SceneBindings};
use super::resources::{full_chain, Access, Format, ImageSpec, Levels, Resource, ResourceTable, Shape, Use};
use super::{MipTarget, PassKind, PlannedPass, PlannedPipeline};
use crate::error::{Error, Result};
use crate::scene::environment::{EnvSource, Environment};
use crate::settings::{EnvMap, Settings, MAX_ENV_FACE_SIZE};

impl Resource {
    /// The environment as a lat-long map with mips: the source itself, or one resampled
    /// from six faces.
    pub const ENV_LAT_LONG: Resource = Resource::named("environment lat-long");
    /// The environment as a cube map with mips.
    pub const ENV_CUBE: Resource = Resource::named("environment cube");
}

/// The environment's image sizes, decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EnvironmentPlan {
    /// The cube map's face side.
    pub cube_size: u32,
    /// The lat-long map's width and height.
    pub lat_long: (u32, u32),
}

pub fn plan(env: &Environment, settings: &Settings) -> EnvironmentPlan {
    EnvironmentPlan { cube_size: cube_size(env, settings), lat_long: lat_long_size(env) }
}

/// `--env-res` where six faces give the size: refused unless it is theirs.
pub fn check(env: &Environment, settings: &Settings) -> Result<()> {
    match (&env.source, settings.env_res) {
        (EnvSource::Faces { size: n, .. }, Some(asked)) if asked != *n => Err(Error::Usage(format!(
            "--env-res {asked}: {} is a set of {n}x{n} faces, which are used at their own size",
            env.name
        ))),
        _ => Ok(()),
    }
}

/// The cube map and the lat-long map, each with room for its chain (or with the file's own
/// levels): an 8-bit KTX2 cube is sampled as stored, the others are RGBA16F.
pub fn declare(env: &Environment, plan: &EnvironmentPlan, images: &mut ResourceTable) {
    let levels = |(w, h): (u32, u32)| if env.own_levels() > 1 { env.own_levels() } else { full_chain(w, h) };
    let n = plan.cube_size;
    let (cube_format, faces) = match (&env.source, &env.rgba8) {
        (EnvSource::Faces { .. }, Some(codes)) => {
            (if codes.srgb { Format::Rgba8Srgb } else { Format::Rgba8Unorm }, true)
        }
        (EnvSource::Faces { .. }, None) => (Format::Rgba16F, true),
        (EnvSource::LatLong { .. }, _) => (Format::Rgba16F, false),
    };
    let cube = ImageSpec::new(format!("environment cube '{}'", env.name), cube_format, (n, n), Shape::Cube);
    // A lat-long source's cube is the environment pass's to fill, from level 0 of a chain.
    let cube = if faces { cube.with_levels(levels((n, n))).uploaded() } else { cube.with_levels(full_chain(n, n)) };
    images.declare(Resource::ENV_CUBE, vec![cube]);
    let name = match env.source {
        EnvSource::LatLong { .. } => format!("environment lat-long '{}'", env.name),
        EnvSource::Faces { .. } => format!("environment lat-long '{}' (from its faces)", env.name),
    };
    let own = if faces { full_chain(plan.lat_long.0, plan.lat_long.1) } else { levels(plan.lat_long) };
    let lat_long = ImageSpec::new(name, Format::Rgba16F, plan.lat_long, Shape::Flat).with_levels(own).uploaded();
    images.declare(Resource::ENV_LAT_LONG, vec![lat_long]);
}

/// The skybox, drawn first where something blends over it, else after the opaque geometry
/// where the depth is the far plane's.
pub fn skybox_pass(settings: &Settings, bindings: &SceneBindings) -> PlannedPass {
    let env = if bindings.skybox_env == EnvRead::Cube { Resource::ENV_CUBE } else { Resource::ENV_LAT_LONG };
    let after = bindings.sky_after_geometry;
    let mut uses = vec![
        Use::new(Resource::SCENE_BUFFERS, Access::BufferRead),
        Use::new(env, Access::SampledGraphics),
        Use::new(Resource::HDR_COLOUR, Access::ColourTarget { keep: after }),
    ];
    let reason = if after {
        // Tested against the depth the forward pass left: only the far plane's pixels.
        uses.push(Use::new(Resource::DEPTH, Access::DepthTarget { keep: true }));
        format!(
            "the background is the environment ({} map), drawn after the opaque geometry where the depth is the far \
             plane's",
            settings.env_map.name()
        )
    } else {
        format!(
            "the background is the environment ({} map), drawn first: blended surfaces blend over it",
            settings.env_map.name()
        )
    };
    let pipeline = PlannedPipeline::new("skybox", vec![("environment", bindings.skybox_env.name().into())]);
    PlannedPass::new(PassKind::Skybox, reason, uses)
        .unread("a debug view draws the frame itself")
        .pipelines(vec![pipeline])
}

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

fn mips(target: MipTarget, reason: String, settings: &Settings) -> PlannedPass {
    let kind = PassKind::Mips(target);
    PlannedPass::new(kind, reason, vec![Use::new(target.resource(), Access::MipBlits)])
        .unread(unread_reason(kind, settings))
}

/// The environment's candidate once-passes, in the order they run. A source that carries its
/// own levels (a KTX2) gets no chain built for it: they are uploaded as they are.
pub fn once_passes(env: &Environment, settings: &Settings, plan: &EnvironmentPlan) -> Vec<PlannedPass> {
    let own = !env.own_mips.is_empty();
    let mut passes = chain_candidates(env, settings, plan);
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

fn chain_candidates(env: &Environment, settings: &Settings, plan: &EnvironmentPlan) -> Vec<PlannedPass> {
    let name = &env.name;
    let n = plan.cube_size;
    match &env.source {
        EnvSource::LatLong { width, height, .. } => vec![
            mips(MipTarget::EnvLatLong, format!("builds the mip chain of the {width}x{height} lat-long map '{name}' by blits, once"), settings),
            PlannedPass::new(
                PassKind::Environment,
                format!("converts the {width}x{height} lat-long map '{name}' into level 0 of a cube map of six {n}x{n} faces, once"),
                vec![
                    Use::new(Resource::ENV_LAT_LONG, Access::SampledCompute),
                    Use::levels(Resource::ENV_CUBE, Access::StorageWrite, Levels::BASE),
                ],
            )
            .unread(unread_reason(PassKind::Environment, settings))
            .pipelines(vec![PlannedPipeline::new("environment conversion", Vec::new())]),
            mips(MipTarget::EnvCube, format!("builds the mip chain of the {n}x{n} cube map by blits, once"), settings),
        ],
        EnvSource::Faces { size, .. } => {
            let (w, h) = lat_long_size(env);
            vec![
                mips(MipTarget::EnvCube, format!("builds the mip chain of the six {size}x{size} faces '{name}' by blits, once"), settings),
                mips(
                    MipTarget::EnvLatLong,
                    format!("builds the mip chain of the {w}x{h} lat-long map resampled from the faces '{name}' on the CPU, once"),
                    settings,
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
