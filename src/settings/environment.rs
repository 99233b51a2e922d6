//! How the environment is read, and how reflections blur it (no flag: `blinn study
//! reflection` sweeps the rule).

crate::choice! {
    /// `--env-map`: how the environment is sampled.
    pub enum EnvMap for "--env-map", default Cube {
        /// The cube map made by the environment pass.
        Cube = "cube",
        /// The lat-long source itself (a lat-long environment only): distorted near the poles.
        Spherical = "spherical",
    }

    /// The rule by which a reflection picks its level.
    pub enum BlurRule for "the reflection blur rule", default LobeAndFootprint {
        /// The Blinn-Phong lobe's width (about 2 / sqrt(p) radians) or the pixel's footprint
        /// in directions, whichever is the larger: the renderer's rule.
        LobeAndFootprint = "lobe and footprint",
        /// The lobe's width alone: a curved mirror aliases.
        Lobe = "lobe",
        /// The footprint alone: every surface reflects like a mirror.
        Footprint = "footprint",
        /// Level 0 always: no blur at all.
        Sharp = "sharp",
    }
}

/// Which level of the environment's mip chain a reflection reads (forward_main.glsl's
/// environment_reflection), plus `bias` levels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ReflectionBlur {
    pub rule: BlurRule,
    pub bias: i32,
}
