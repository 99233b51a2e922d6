//! Constants that no flag sets, whose price the studies measure by sweeping them: PCSS's
//! sample grids and reach (`blinn study shadows`) and the rule by which reflections pick a
//! blurred level of the environment (`blinn study reflection`). They reach the shaders as
//! specialization constants (passes::specialization).

use crate::shader_interface as gl;

/// The constants of `--shadows pcss` (shaders/include/shadow.glsl): the square grids of the
/// blocker search and of the filter, and the widest either reaches, in texels, which bounds
/// the cost. No flag sets them; `blinn study shadows` sweeps them around the defaults.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PcssConstants {
    pub search_grid: u32,
    pub filter_grid: u32,
    pub max_texels: u32,
}

impl Default for PcssConstants {
    fn default() -> Self {
        PcssConstants { search_grid: 8, filter_grid: 5, max_texels: 24 }
    }
}

/// The grids' side lengths PcssConstants may have: at least 2 (the samples span the kernel
/// from edge to edge), at most 16 (256 lookups a step).
pub const PCSS_GRID_RANGE: (u32, u32) = (2, 16);

/// Which level of the environment's mip chain a reflection reads (forward_main.glsl's
/// environment_reflection), plus `bias` levels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ReflectionBlur {
    pub rule: BlurRule,
    pub bias: i32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BlurRule {
    /// The Blinn-Phong lobe's width (about 2 / sqrt(p) radians) or the pixel's footprint in
    /// directions, whichever is the larger: the renderer's rule.
    #[default]
    LobeAndFootprint,
    /// The lobe's width alone: a curved mirror aliases.
    Lobe,
    /// The footprint alone: every surface reflects like a mirror.
    Footprint,
    /// Level 0 always: no blur at all.
    Sharp,
}

impl BlurRule {
    pub const ALL: [BlurRule; 4] = [BlurRule::LobeAndFootprint, BlurRule::Lobe, BlurRule::Footprint, BlurRule::Sharp];

    pub fn name(self) -> &'static str {
        match self {
            BlurRule::LobeAndFootprint => "lobe and footprint",
            BlurRule::Lobe => "lobe",
            BlurRule::Footprint => "footprint",
            BlurRule::Sharp => "sharp",
        }
    }

    /// The REFLECTION_BLUR specialization constant's value.
    pub fn shader_id(self) -> u32 {
        match self {
            BlurRule::LobeAndFootprint => gl::BLUR_LOBE_AND_FOOTPRINT,
            BlurRule::Lobe => gl::BLUR_LOBE,
            BlurRule::Footprint => gl::BLUR_FOOTPRINT,
            BlurRule::Sharp => gl::BLUR_SHARP,
        }
    }
}
