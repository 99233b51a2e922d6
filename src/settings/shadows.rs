//! Shadow maps: their filter, depth format, point-light faces and bias, and the constants of
//! PCSS that no flag sets (`blinn study shadows` sweeps them).

use crate::error::{Error, Result};
use std::str::FromStr;

crate::choice! {
    /// `--shadows`: how shadow maps are filtered, or none at all.
    pub enum ShadowFilter for "--shadows", default Pcf3 {
        /// No shadow passes, no shadow maps: every light reaches everything it faces.
        Off = "off",
        /// One depth comparison at the nearest texel.
        Hard = "hard",
        /// The four comparisons around the point, weighted bilinearly: what a comparison
        /// sampler with linear filtering returns (wgpu's shadow example samples with one).
        Bilinear = "bilinear",
        /// The mean of 3x3 comparisons around it (percentage-closer filtering).
        Pcf3 = "pcf3",
        /// The mean of 5x5 comparisons.
        Pcf5 = "pcf5",
        /// Percentage-closer soft shadows: a blocker search estimates the penumbra from the
        /// light's size, then PCF over a kernel that wide.
        Pcss = "pcss",
    }

    /// `--shadow-depth`: the shadow maps' depth format.
    pub enum ShadowDepth for "--shadow-depth", default D32 {
        D32 = "d32",
        /// Half the memory and bandwidth; 1/65536 depth steps, which the depth bias has to cover.
        D16 = "d16",
    }

    /// `--point-faces`: how large a point light's six shadow-map faces are.
    pub enum PointFaces for "--point-faces", default Coverage {
        /// Each face sized by what it covers on screen, up to --shadow-res (shadow::coverage).
        Coverage = "coverage",
        /// Every face --shadow-res (the power of two at or below it).
        Full = "full",
    }
}

/// `--shadow-bias CONSTANT,SLOPE,NORMAL`: how far shadow casters and receivers are pushed
/// apart. Constant and slope are vkCmdSetDepthBias factors (units of the depth format's
/// resolution, and of the depth slope), applied away from the light; normal is the normal
/// offset in shadow texels. Too little shows acne, too much peter-panning (docs/shadows.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowBias {
    pub constant: f32,
    pub slope: f32,
    pub normal: f32,
}

impl FromStr for ShadowBias {
    type Err = Error;

    fn from_str(s: &str) -> Result<ShadowBias> {
        match crate::flags::numbers::<3>(s) {
            Some([constant, slope, normal]) if [constant, slope, normal].iter().all(|v| (0.0..=1000.0).contains(v)) => {
                Ok(ShadowBias { constant, slope, normal })
            }
            _ => Err(Error::Usage(format!(
                "--shadow-bias takes CONSTANT,SLOPE,NORMAL (three numbers >= 0 and <= 1000, as 4,1.5,1.5), got '{s}'"
            ))),
        }
    }
}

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
