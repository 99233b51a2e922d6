//! Surface detail: bump mapping, displacement's tessellation and solid textures.

use crate::error::{Error, Result};
use std::fmt;
use std::str::FromStr;

crate::choice! {
    /// `--bump`: how height maps bump the shading normal, over what the materials say.
    pub enum BumpOverride for "--bump", default Material {
        /// Each material's own `difference` (the default).
        Material = "material",
        /// No bump: the pipelines compile without the code (displacement is left as it is).
        Off = "off",
        /// The notes' forward difference h(u + 1) - h(u) for every height map.
        Forward = "forward",
        /// The central difference (h(u + 1) - h(u - 1)) / 2 for every height map.
        Central = "central",
    }

    /// `--noise-aa`: whether solid textures fade the noise octaves that a pixel's footprint
    /// cannot resolve (reference::noise::octave_fade).
    pub enum NoiseAa for "--noise-aa", default Clamp {
        /// Every octave, whatever the footprint: the pattern aliases where it is minified.
        Off = "off",
        /// Octaves fade out between a quarter and half a cell per pixel (their Nyquist limit).
        Clamp = "clamp",
    }
}

/// `--tessellation`: how displaced materials are tessellated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Tessellation {
    /// No tessellation: displacement is not drawn (the geometry stays flat).
    Off,
    /// Each edge split into pieces about `--tess-edge` pixels long on screen.
    #[default]
    Auto,
    /// Every edge split into N pieces (clamped to the device's maximum).
    Level(u32),
}

impl fmt::Display for Tessellation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Tessellation::Off => f.write_str("off"),
            Tessellation::Auto => f.write_str("auto"),
            Tessellation::Level(n) => write!(f, "{n}"),
        }
    }
}

impl FromStr for Tessellation {
    type Err = Error;

    fn from_str(s: &str) -> Result<Tessellation> {
        match (s, s.parse::<u32>()) {
            ("off", _) => Ok(Tessellation::Off),
            ("auto", _) => Ok(Tessellation::Auto),
            (_, Ok(level)) if level >= 1 => Ok(Tessellation::Level(level)),
            _ => Err(Error::Usage(format!("--tessellation {s}: expected off, auto or a level N >= 1"))),
        }
    }
}

/// `--solid computed|baked N`: how solid textures are evaluated (a flag of one word or two:
/// flags::words_flag).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SolidMode {
    /// The noise per pixel, every frame.
    #[default]
    Computed,
    /// Baked once, on the GPU, into an N^3 volume per material, sampled trilinearly.
    Baked(u32),
}

/// The largest N of `--solid baked N`: a 256^3 RGBA16F volume is 128 MiB.
pub const MAX_BAKE_SIZE: u32 = 256;

impl SolidMode {
    /// From `--solid`'s one or two words: `computed`, or `baked N`.
    pub fn parse(words: &[String]) -> Result<SolidMode> {
        let usage = || {
            Error::Usage(format!(
                "--solid {}: expected computed, or baked N with N from 1 to {MAX_BAKE_SIZE}",
                words.join(" ")
            ))
        };
        match words {
            [mode] if mode == "computed" => Ok(SolidMode::Computed),
            [mode, n] if mode == "baked" => n
                .parse::<u32>()
                .ok()
                .filter(|n| (1..=MAX_BAKE_SIZE).contains(n))
                .map(SolidMode::Baked)
                .ok_or_else(usage),
            _ => Err(usage()),
        }
    }
}

crate::words_flag!(
    SolidMode,
    "solid",
    ["computed|baked", "N"],
    "computed",
    "Surface",
    "Solid textures: computed (the noise per pixel) or baked N (once, on the GPU, into an N^3 volume per \
     material, sampled trilinearly; N up to 256). See docs/solid.md.",
    SolidMode::parse
);
