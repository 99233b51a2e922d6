//! Render settings: what the user asked for on the command line, independent of Vulkan.

pub mod study_knobs;
pub mod volume;
pub use study_knobs::{BlurRule, PcssConstants, ReflectionBlur, PCSS_GRID_RANGE};
pub use volume::{VolumeCompositing, VolumeSampling, VolumeSettings, VolumeStep};

use crate::error::{Error, Result};
use crate::named::{self, Named};
use crate::scene::texture::{Filter, SamplerDesc};
use crate::scene::Camera;
use crate::shader_interface as gl;
use glam::Vec3;
use std::fmt;
use std::str::FromStr;

/// The shading frequencies of the lecture notes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Shading {
    /// One face normal per triangle; lit once per triangle.
    Flat,
    /// Lit per vertex, colour interpolated.
    Gouraud,
    /// Normal interpolated, lit per pixel.
    #[default]
    Phong,
}

impl Shading {
    pub const ALL: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];

    pub fn name(self) -> &'static str {
        match self {
            Shading::Flat => "flat",
            Shading::Gouraud => "gouraud",
            Shading::Phong => "phong",
        }
    }

    /// The specialization constant value the shaders read.
    pub fn shader_id(self) -> u32 {
        match self {
            Shading::Flat => gl::SHADING_FLAT,
            Shading::Gouraud => gl::SHADING_GOURAUD,
            Shading::Phong => gl::SHADING_PHONG,
        }
    }
}

impl Named for Shading {
    const ALL: &'static [Shading] = &Shading::ALL;
}

impl fmt::Display for Shading {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Shading {
    type Err = Error;

    fn from_str(s: &str) -> Result<Shading> {
        named::find(s).ok_or_else(|| Error::Usage(named::unknown::<Shading>("--shading", s)))
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Tonemap {
    /// Clamp to [0, 1].
    #[default]
    None,
    /// c / (1 + c) per channel.
    Reinhard,
    /// Narkowicz's fit of the ACES filmic curve.
    Aces,
}

impl Named for Tonemap {
    const ALL: &'static [Tonemap] = &[Tonemap::None, Tonemap::Reinhard, Tonemap::Aces];
}

impl fmt::Display for Tonemap {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Tonemap::None => "none",
            Tonemap::Reinhard => "reinhard",
            Tonemap::Aces => "aces",
        })
    }
}

impl FromStr for Tonemap {
    type Err = Error;

    fn from_str(s: &str) -> Result<Tonemap> {
        named::find(s).ok_or_else(|| Error::Usage(named::unknown::<Tonemap>("--tonemap", s)))
    }
}

/// Precision of the colour target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TargetFormat {
    #[default]
    Rgba16F,
    Rgba32F,
    /// 8-bit sRGB: the forward pass's output is the PNG's codes, half the bytes of RGBA16F
    /// and no HDR range; for frames that end as 8-bit sRGB with nothing HDR after the
    /// forward pass (Settings::eight_bit_suffices).
    Srgb8,
}

impl Named for TargetFormat {
    const ALL: &'static [TargetFormat] = &[TargetFormat::Rgba16F, TargetFormat::Rgba32F, TargetFormat::Srgb8];
}

/// The names `--hdr-format` takes.
impl fmt::Display for TargetFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            TargetFormat::Rgba16F => "rgba16f",
            TargetFormat::Rgba32F => "rgba32f",
            TargetFormat::Srgb8 => "srgb8",
        })
    }
}

impl FromStr for TargetFormat {
    type Err = Error;

    fn from_str(s: &str) -> Result<TargetFormat> {
        named::find(s).ok_or_else(|| Error::Usage(named::unknown::<TargetFormat>("--hdr-format", s)))
    }
}

/// `--shadows`: how shadow maps are filtered, or none at all.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ShadowFilter {
    /// No shadow passes, no shadow maps: every light reaches everything it faces.
    Off,
    /// One depth comparison at the nearest texel.
    Hard,
    /// The four comparisons around the point, weighted bilinearly: what a comparison sampler
    /// with linear filtering returns (wgpu's shadow example samples with one).
    Bilinear,
    /// The mean of 3x3 comparisons around it (percentage-closer filtering).
    #[default]
    Pcf3,
    /// The mean of 5x5 comparisons.
    Pcf5,
    /// Percentage-closer soft shadows: a blocker search estimates the penumbra from the
    /// light's size, then PCF over a kernel that wide.
    Pcss,
}

impl ShadowFilter {
    pub fn parse(s: &str) -> Result<ShadowFilter> {
        match s {
            "off" => Ok(ShadowFilter::Off),
            "hard" => Ok(ShadowFilter::Hard),
            "bilinear" => Ok(ShadowFilter::Bilinear),
            "pcf3" => Ok(ShadowFilter::Pcf3),
            "pcf5" => Ok(ShadowFilter::Pcf5),
            "pcss" => Ok(ShadowFilter::Pcss),
            _ => Err(Error::Usage(format!("--shadows must be off, hard, bilinear, pcf3, pcf5 or pcss, got '{s}'"))),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            ShadowFilter::Off => "off",
            ShadowFilter::Hard => "hard",
            ShadowFilter::Bilinear => "bilinear",
            ShadowFilter::Pcf3 => "pcf3",
            ShadowFilter::Pcf5 => "pcf5",
            ShadowFilter::Pcss => "pcss",
        }
    }

    /// The SHADOW_KERNEL specialization constant: the width of the comparison kernel, 0 off
    /// (SHADOW_PCSS for PCSS, whose kernel's spacing varies).
    pub fn kernel(self) -> u32 {
        match self {
            ShadowFilter::Off => gl::SHADOW_OFF,
            ShadowFilter::Hard => gl::SHADOW_HARD,
            ShadowFilter::Bilinear => gl::SHADOW_BILINEAR,
            ShadowFilter::Pcf3 => gl::SHADOW_PCF3,
            ShadowFilter::Pcf5 => gl::SHADOW_PCF5,
            ShadowFilter::Pcss => gl::SHADOW_PCSS,
        }
    }
}

impl Named for ShadowFilter {
    const ALL: &'static [ShadowFilter] = &[
        ShadowFilter::Off,
        ShadowFilter::Hard,
        ShadowFilter::Bilinear,
        ShadowFilter::Pcf3,
        ShadowFilter::Pcf5,
        ShadowFilter::Pcss,
    ];
}

impl fmt::Display for ShadowFilter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ShadowFilter {
    type Err = Error;

    fn from_str(s: &str) -> Result<ShadowFilter> {
        ShadowFilter::parse(s)
    }
}

/// `--env-map`: how the environment is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EnvMap {
    /// The cube map made by the environment pass.
    #[default]
    Cube,
    /// The lat-long source itself (a lat-long environment only): distorted near the poles.
    Spherical,
}

impl EnvMap {
    pub fn name(self) -> &'static str {
        match self {
            EnvMap::Cube => "cube",
            EnvMap::Spherical => "spherical",
        }
    }
}

impl Named for EnvMap {
    const ALL: &'static [EnvMap] = &[EnvMap::Cube, EnvMap::Spherical];
}

impl fmt::Display for EnvMap {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for EnvMap {
    type Err = Error;

    fn from_str(s: &str) -> Result<EnvMap> {
        named::find(s).ok_or_else(|| Error::Usage(named::unknown::<EnvMap>("--env-map", s)))
    }
}

/// `--shadow-depth`: the shadow maps' depth format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ShadowDepth {
    #[default]
    D32,
    /// Half the memory and bandwidth; 1/65536 depth steps, which the depth bias has to cover.
    D16,
}

impl ShadowDepth {
    pub fn parse(s: &str) -> Result<ShadowDepth> {
        match s {
            "d32" => Ok(ShadowDepth::D32),
            "d16" => Ok(ShadowDepth::D16),
            _ => Err(Error::Usage(format!("--shadow-depth must be d32 or d16, got '{s}'"))),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            ShadowDepth::D32 => "d32",
            ShadowDepth::D16 => "d16",
        }
    }
}

impl Named for ShadowDepth {
    const ALL: &'static [ShadowDepth] = &[ShadowDepth::D32, ShadowDepth::D16];
}

impl fmt::Display for ShadowDepth {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ShadowDepth {
    type Err = Error;

    fn from_str(s: &str) -> Result<ShadowDepth> {
        ShadowDepth::parse(s)
    }
}

/// `--point-faces`: how large a point light's six shadow-map faces are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PointFaces {
    /// Each face sized by what it covers on screen, up to --shadow-res (shadow::coverage).
    #[default]
    Coverage,
    /// Every face --shadow-res (the power of two at or below it).
    Full,
}

impl PointFaces {
    pub fn parse(s: &str) -> Result<PointFaces> {
        match s {
            "coverage" => Ok(PointFaces::Coverage),
            "full" => Ok(PointFaces::Full),
            _ => Err(Error::Usage(format!("--point-faces must be coverage or full, got '{s}'"))),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            PointFaces::Coverage => "coverage",
            PointFaces::Full => "full",
        }
    }
}

impl Named for PointFaces {
    const ALL: &'static [PointFaces] = &[PointFaces::Coverage, PointFaces::Full];
}

impl fmt::Display for PointFaces {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PointFaces {
    type Err = Error;

    fn from_str(s: &str) -> Result<PointFaces> {
        PointFaces::parse(s)
    }
}

/// `--shadow-bias CONSTANT,SLOPE,NORMAL`: how far shadow casters and receivers are pushed
/// apart. Constant and slope are vkCmdSetDepthBias factors (units of the depth format's
/// resolution, and of the depth slope), applied away from the light; normal is the normal
/// offset in shadow texels. Too little shows acne, too much peter-panning (README, Shadows).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowBias {
    pub constant: f32,
    pub slope: f32,
    pub normal: f32,
}

impl Default for ShadowBias {
    fn default() -> Self {
        ShadowBias { constant: 4.0, slope: 1.5, normal: 1.5 }
    }
}

impl ShadowBias {
    pub fn parse(s: &str) -> Result<ShadowBias> {
        let bad = || {
            Error::Usage(format!(
                "--shadow-bias takes CONSTANT,SLOPE,NORMAL (three numbers >= 0 and <= 1000, as 4,1.5,1.5), got '{s}'"
            ))
        };
        let values: Vec<f32> =
            s.split(',').map(|v| v.trim().parse::<f32>()).collect::<std::result::Result<_, _>>().map_err(|_| bad())?;
        match values[..] {
            [constant, slope, normal] if values.iter().all(|v| (0.0..=1000.0).contains(v)) => {
                Ok(ShadowBias { constant, slope, normal })
            }
            _ => Err(bad()),
        }
    }
}

/// The smallest and largest `--shadow-res`.
pub const SHADOW_RES_RANGE: (u32, u32) = (16, 8192);

/// `--mips`: how mip chains below a texture's base level are built.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MipGeneration {
    /// Blit on a GPU, Cpu on a CPU device (lavapipe), where the box filter is faster: a
    /// 512x512 sRGB chain took 153 ms of GPU time as blits and 13.8 ms of wall time in all
    /// (CPU filter and upload) on llvmpipe (blinn bench builtin:wgpu-mipmap).
    #[default]
    Auto,
    /// Linear blits on the GPU, or the CPU where the format cannot be blitted linearly.
    Blit,
    /// A box filter on the CPU (in linear light for sRGB), for every texture.
    Cpu,
}

impl Named for MipGeneration {
    const ALL: &'static [MipGeneration] = &[MipGeneration::Auto, MipGeneration::Blit, MipGeneration::Cpu];
}

impl fmt::Display for MipGeneration {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            MipGeneration::Auto => "auto",
            MipGeneration::Blit => "blit",
            MipGeneration::Cpu => "cpu",
        })
    }
}

impl FromStr for MipGeneration {
    type Err = Error;

    fn from_str(s: &str) -> Result<MipGeneration> {
        named::find(s).ok_or_else(|| Error::Usage(named::unknown::<MipGeneration>("--mips", s)))
    }
}

/// `--transcode`: what a KTX2 (Basis Universal) texture becomes on the GPU.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Transcode {
    /// BC7 where the device samples it with linear filtering, else RGBA8.
    #[default]
    Auto,
    /// BC7 blocks (16 bytes per 4x4 texels); a device without BC7 is an error.
    Bc7,
    /// RGBA8 texels, 4 bytes each: what the file decodes to, exactly.
    Rgba8,
}

impl Named for Transcode {
    const ALL: &'static [Transcode] = &[Transcode::Auto, Transcode::Bc7, Transcode::Rgba8];
}

impl fmt::Display for Transcode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Transcode::Auto => "auto",
            Transcode::Bc7 => "bc7",
            Transcode::Rgba8 => "rgba8",
        })
    }
}

impl FromStr for Transcode {
    type Err = Error;

    fn from_str(s: &str) -> Result<Transcode> {
        named::find(s).ok_or_else(|| Error::Usage(named::unknown::<Transcode>("--transcode", s)))
    }
}

/// `--bump`: how height maps bump the shading normal, over what the materials say.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BumpOverride {
    /// Each material's own `difference` (the default).
    #[default]
    Material,
    /// No bump: the pipelines compile without the code (displacement is left as it is).
    Off,
    /// The notes' forward difference h(u + 1) - h(u) for every height map.
    Forward,
    /// The central difference (h(u + 1) - h(u - 1)) / 2 for every height map.
    Central,
}

impl BumpOverride {
    /// Applies the override to the scene's materials, before planning. `off` drops height
    /// maps that only bump and turns "both" into "displacement".
    pub fn apply(self, materials: &mut [crate::scene::Material]) {
        use crate::scene::material::{HeightDifference, HeightMode};
        for m in materials.iter_mut() {
            let Some(height) = m.height.as_mut() else { continue };
            match (self, height.mode) {
                (BumpOverride::Material, _) | (BumpOverride::Off, HeightMode::Displacement) => {}
                (BumpOverride::Off, HeightMode::Bump) => m.height = None,
                (BumpOverride::Off, HeightMode::Both) => height.mode = HeightMode::Displacement,
                (BumpOverride::Forward, _) => height.difference = HeightDifference::Forward,
                (BumpOverride::Central, _) => height.difference = HeightDifference::Central,
            }
        }
    }
}

impl Named for BumpOverride {
    const ALL: &'static [BumpOverride] =
        &[BumpOverride::Material, BumpOverride::Off, BumpOverride::Forward, BumpOverride::Central];
}

impl fmt::Display for BumpOverride {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            BumpOverride::Material => "material",
            BumpOverride::Off => "off",
            BumpOverride::Forward => "forward",
            BumpOverride::Central => "central",
        })
    }
}

impl FromStr for BumpOverride {
    type Err = Error;

    fn from_str(s: &str) -> Result<BumpOverride> {
        named::find(s).ok_or_else(|| Error::Usage(named::unknown::<BumpOverride>("--bump", s)))
    }
}

/// `--noise-aa`: whether solid textures fade the noise octaves that a pixel's footprint
/// cannot resolve (reference::noise::octave_fade).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NoiseAa {
    /// Every octave, whatever the footprint: the pattern aliases where it is minified.
    Off,
    /// Octaves fade out between a quarter and half a cell per pixel (their Nyquist limit).
    #[default]
    Clamp,
}

impl Named for NoiseAa {
    const ALL: &'static [NoiseAa] = &[NoiseAa::Off, NoiseAa::Clamp];
}

impl fmt::Display for NoiseAa {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            NoiseAa::Off => "off",
            NoiseAa::Clamp => "clamp",
        })
    }
}

impl FromStr for NoiseAa {
    type Err = Error;

    fn from_str(s: &str) -> Result<NoiseAa> {
        named::find(s).ok_or_else(|| Error::Usage(named::unknown::<NoiseAa>("--noise-aa", s)))
    }
}

/// `--ao`: where the ambient term's occlusion comes from (docs/ambient-occlusion.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AoMode {
    /// None: the ambient term is ka * Ia everywhere.
    Off,
    /// The scene's own: glTF occlusion textures and baked `_AO` vertex values.
    #[default]
    Map,
    /// Screen-space AO computed every frame from a depth and normal pre-pass (the scene's
    /// maps are not used).
    Ssao,
}

impl Named for AoMode {
    const ALL: &'static [AoMode] = &[AoMode::Off, AoMode::Map, AoMode::Ssao];
}

impl fmt::Display for AoMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            AoMode::Off => "off",
            AoMode::Map => "map",
            AoMode::Ssao => "ssao",
        })
    }
}

impl FromStr for AoMode {
    type Err = Error;

    fn from_str(s: &str) -> Result<AoMode> {
        named::find(s).ok_or_else(|| Error::Usage(named::unknown::<AoMode>("--ao", s)))
    }
}

/// `--ao-resolution`: the size of the SSAO images against the frame's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AoResolution {
    #[default]
    Full,
    /// Half width and height: a quarter of the rays, upsampled bilinearly.
    Half,
}

impl Named for AoResolution {
    const ALL: &'static [AoResolution] = &[AoResolution::Full, AoResolution::Half];
}

impl fmt::Display for AoResolution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            AoResolution::Full => "full",
            AoResolution::Half => "half",
        })
    }
}

impl FromStr for AoResolution {
    type Err = Error;

    fn from_str(s: &str) -> Result<AoResolution> {
        named::find(s).ok_or_else(|| Error::Usage(named::unknown::<AoResolution>("--ao-resolution", s)))
    }
}

/// The most rays per pixel `--ao-samples` takes.
pub const MAX_AO_SAMPLES: u32 = 256;

/// `--solid`: how solid textures are evaluated.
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
            [mode, n] if mode == "baked" => match n.parse::<u32>() {
                Ok(n) if (1..=MAX_BAKE_SIZE).contains(&n) => Ok(SolidMode::Baked(n)),
                _ => Err(usage()),
            },
            _ => Err(usage()),
        }
    }
}

impl fmt::Display for SolidMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolidMode::Computed => f.write_str("computed"),
            SolidMode::Baked(n) => write!(f, "baked {n}"),
        }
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
        match s {
            "off" => Ok(Tessellation::Off),
            "auto" => Ok(Tessellation::Auto),
            n => match n.parse::<u32>() {
                Ok(level) if level >= 1 => Ok(Tessellation::Level(level)),
                _ => Err(Error::Usage(format!("--tessellation {s}: expected off, auto or a level N >= 1"))),
            },
        }
    }
}

/// `--debug`: shows one quantity instead of the shading.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DebugView {
    #[default]
    None,
    /// The mip level D = log2 L of the base-colour texture, as a colour ramp (0 blue .. 8 red).
    MipLevel,
    /// TEXCOORD_0 as red and green (fractional part).
    Uv,
    /// The shading normal after the normal or height map (Phong shading; the interpolated
    /// normal otherwise), n * 0.5 + 0.5.
    Normals,
    /// The interpolated normal before any map, n * 0.5 + 0.5.
    NormalsGeometric,
    /// Each triangle's barycentric coordinates as RGB.
    Barycentric,
    /// The shadow factor of one light (`--light N`, default the first that casts shadows):
    /// 1 fully lit, 0 fully shadowed, in all three channels.
    ShadowFactor,
    /// The shadow map of one light (`--light N` as above) instead of the frame: its depth,
    /// nearer brighter, normalised over the covered texels (black where nothing was drawn);
    /// a point light's six cube faces as a 3x2 grid (+X -X +Y / -Y +Z -Z).
    ShadowMap,
    /// The environment's cube map (level 0) instead of the frame, unfolded as a cross: +Y
    /// on top, -X +Z +X -Z across the middle, -Y below.
    Env,
    /// One octave of raw improved noise n(p) at p = the object-space point times the solid
    /// material's scale, unscaled (-1..1), in all three channels (0 without a solid texture).
    Noise,
}

impl DebugView {
    /// The name `--debug` takes.
    pub fn name(self) -> &'static str {
        match self {
            DebugView::None => "none",
            DebugView::MipLevel => "mip-level",
            DebugView::Uv => "uv",
            DebugView::Normals => "normals",
            DebugView::NormalsGeometric => "normals-geometric",
            DebugView::Barycentric => "barycentric",
            DebugView::ShadowFactor => "shadow-factor",
            DebugView::ShadowMap => "shadow-map",
            DebugView::Env => "env",
            DebugView::Noise => "noise",
        }
    }

    /// Whether the picture still shows lighting: the mip-level, UV, normal and barycentric
    /// views colour each pixel from one quantity, so nothing reads the shadow maps or the
    /// environment's reflection (the plan culls them).
    pub fn shows_lighting(self) -> bool {
        !matches!(
            self,
            DebugView::MipLevel
                | DebugView::Uv
                | DebugView::Normals
                | DebugView::NormalsGeometric
                | DebugView::Barycentric
                | DebugView::Noise
        )
    }

    /// The DEBUG_* specialization constant of the forward shaders.
    pub fn shader_id(self) -> u32 {
        match self {
            DebugView::None => gl::DEBUG_NONE,
            DebugView::MipLevel => gl::DEBUG_MIP_LEVEL,
            DebugView::Uv => gl::DEBUG_UV,
            DebugView::Normals => gl::DEBUG_NORMALS,
            DebugView::NormalsGeometric => gl::DEBUG_NORMALS_GEOMETRIC,
            DebugView::Barycentric => gl::DEBUG_BARYCENTRIC,
            // Read back from the shadow atlas after an ordinary frame.
            DebugView::ShadowMap | DebugView::Env => gl::DEBUG_NONE,
            DebugView::ShadowFactor => gl::DEBUG_SHADOW_FACTOR,
            DebugView::Noise => gl::DEBUG_NOISE,
        }
    }
}

impl Named for DebugView {
    const ALL: &'static [DebugView] = &[
        DebugView::None,
        DebugView::MipLevel,
        DebugView::Uv,
        DebugView::Normals,
        DebugView::NormalsGeometric,
        DebugView::Barycentric,
        DebugView::ShadowFactor,
        DebugView::ShadowMap,
        DebugView::Env,
        DebugView::Noise,
    ];
}

impl fmt::Display for DebugView {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for DebugView {
    type Err = Error;

    fn from_str(s: &str) -> Result<DebugView> {
        named::find(s).ok_or_else(|| Error::Usage(named::unknown::<DebugView>("--debug", s)))
    }
}

/// `--filter`: replaces the filtering of every glTF sampler (wrap modes stay the file's).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterOverride {
    Nearest,
    Bilinear,
    Trilinear,
    /// Trilinear with this many anisotropic samples (2..16).
    Anisotropic(u32),
    /// Heckbert's elliptical weighted average over the mip pyramid, in the shader
    /// (shaders/include/ewa.glsl); the sampler is not used.
    Ewa,
}

impl FilterOverride {
    /// The name `--filter` takes.
    pub fn name(self) -> String {
        match self {
            FilterOverride::Nearest => "nearest".into(),
            FilterOverride::Bilinear => "bilinear".into(),
            FilterOverride::Trilinear => "trilinear".into(),
            FilterOverride::Anisotropic(n) => format!("aniso{n}"),
            FilterOverride::Ewa => "ewa".into(),
        }
    }

    pub fn parse(s: &str) -> Result<FilterOverride> {
        let parsed = match s {
            "nearest" => Some(FilterOverride::Nearest),
            "bilinear" => Some(FilterOverride::Bilinear),
            "trilinear" => Some(FilterOverride::Trilinear),
            "ewa" => Some(FilterOverride::Ewa),
            _ => s
                .strip_prefix("aniso")
                .and_then(|n| n.parse::<u32>().ok())
                .filter(|n| [2, 4, 8, 16].contains(n))
                .map(FilterOverride::Anisotropic),
        };
        parsed.ok_or_else(|| {
            Error::Usage(format!(
                "--filter must be nearest, bilinear, trilinear, aniso2, aniso4, aniso8, aniso16 or ewa, got '{s}'"
            ))
        })
    }

    pub fn apply(self, sampler: SamplerDesc) -> SamplerDesc {
        let (filter, mipmap, max_anisotropy) = match self {
            // The notes' point sampling and bilinear filtering read the base level only.
            FilterOverride::Nearest => (Filter::Nearest, None, 1),
            FilterOverride::Bilinear => (Filter::Linear, None, 1),
            FilterOverride::Trilinear => (Filter::Linear, Some(Filter::Linear), 1),
            FilterOverride::Anisotropic(n) => (Filter::Linear, Some(Filter::Linear), n),
            // EWA fetches texels itself; the sampler only has to allow every level.
            FilterOverride::Ewa => (Filter::Nearest, Some(Filter::Nearest), 1),
        };
        SamplerDesc { mag: filter, min: filter, mipmap, max_anisotropy, ..sampler }
    }
}

/// The values `--filter` takes: anisotropic filtering with 2, 4, 8 or 16 samples.
impl Named for FilterOverride {
    const ALL: &'static [FilterOverride] = &[
        FilterOverride::Nearest,
        FilterOverride::Bilinear,
        FilterOverride::Trilinear,
        FilterOverride::Anisotropic(2),
        FilterOverride::Anisotropic(4),
        FilterOverride::Anisotropic(8),
        FilterOverride::Anisotropic(16),
        FilterOverride::Ewa,
    ];
}

impl fmt::Display for FilterOverride {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

impl FromStr for FilterOverride {
    type Err = Error;

    fn from_str(s: &str) -> Result<FilterOverride> {
        FilterOverride::parse(s)
    }
}

#[derive(Clone, Debug)]
pub struct Settings {
    pub width: u32,
    pub height: u32,
    pub shading: Shading,
    /// Overrides the scene's Ia.
    pub ambient: Option<Vec3>,
    /// Overrides the scene's camera.
    pub camera: Option<Camera>,
    /// Exposure in stops: colours are scaled by 2^exposure before output.
    pub exposure: f32,
    pub tonemap: Tonemap,
    pub target_format: TargetFormat,
    /// Overrides every texture sampler's filtering.
    pub filter: Option<FilterOverride>,
    /// Samples per pixel (jittered, averaged in f32); 1 for none.
    pub spp: u32,
    pub debug: DebugView,
    pub mips: MipGeneration,
    pub transcode: Transcode,
    pub tessellation: Tessellation,
    /// `--tess-edge`: the screen length, in pixels, that auto tessellation aims each edge at.
    pub tess_edge: u32,
    pub noise_aa: NoiseAa,
    pub solid: SolidMode,
    pub shadows: ShadowFilter,
    /// Width and height of every shadow map, in texels; point lights' faces at most this.
    pub shadow_res: u32,
    pub point_faces: PointFaces,
    pub shadow_depth: ShadowDepth,
    pub shadow_bias: ShadowBias,
    /// PCSS's sample grids and reach (no flag: `blinn study shadows` sweeps them).
    pub pcss: PcssConstants,
    /// How reflections pick their environment level (no flag: `blinn study reflection`).
    pub reflection_blur: ReflectionBlur,
    pub env_map: EnvMap,
    /// `--env-res`: the cube map's face size; `None` for the source's (width / 4).
    pub env_res: Option<u32>,
    /// `--light N`: the light `--debug shadow-factor` shows.
    pub debug_light: Option<usize>,
    pub ao: AoMode,
    /// `--ao-radius`: how far SSAO's rays look, in scene units; None: a tenth of the scene's
    /// bounding-box diagonal (bake-ao's default distance too).
    pub ao_radius: Option<f32>,
    /// `--ao-samples`: SSAO's rays per pixel.
    pub ao_samples: u32,
    pub ao_resolution: AoResolution,
    /// The volume pass's march and the overrides of the volumes' looks (`--volume-*`).
    pub volume: VolumeSettings,
    /// What is derived from the request rather than asked for with a setting of its own.
    pub derived: Derived,
}

/// Settings that follow from how the frames will be used, not from a quality knob: set by
/// `plan::force_all` and by the viewer (`--force-all` and `--free-camera` ask for the same).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Derived {
    /// Every effect on (plan::force_all): every material's pipeline keeps all its code.
    pub force_all: bool,
    /// The camera will move (`blinn view`): nothing may depend on where it is now, so
    /// directional shadow maps cover the whole scene and every texture gets its mip chain.
    pub free_camera: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            width: 1280,
            height: 720,
            shading: Shading::Phong,
            ambient: None,
            camera: None,
            exposure: 0.0,
            tonemap: Tonemap::None,
            target_format: TargetFormat::Rgba16F,
            filter: None,
            spp: 1,
            debug: DebugView::None,
            mips: MipGeneration::Auto,
            transcode: Transcode::Auto,
            tessellation: Tessellation::Auto,
            tess_edge: 8,
            noise_aa: NoiseAa::Clamp,
            solid: SolidMode::Computed,
            shadows: ShadowFilter::Pcf3,
            shadow_res: 2048,
            point_faces: PointFaces::Coverage,
            shadow_depth: ShadowDepth::D32,
            shadow_bias: ShadowBias::default(),
            pcss: PcssConstants::default(),
            reflection_blur: ReflectionBlur::default(),
            env_map: EnvMap::Cube,
            env_res: None,
            debug_light: None,
            ao: AoMode::Map,
            ao_radius: None,
            ao_samples: 16,
            ao_resolution: AoResolution::Full,
            volume: VolumeSettings::default(),
            derived: Derived::default(),
        }
    }
}

/// The most samples per pixel `--spp` takes.
pub const MAX_SPP: u32 = 4096;

/// The largest image side blinn renders; beyond it memory use is a mistake, not a wish.
pub const MAX_DIMENSION: u32 = 16384;

/// The largest `--env-res`.
pub const MAX_ENV_FACE_SIZE: u32 = 4096;

impl Settings {
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [("--width", self.width), ("--height", self.height)] {
            if v == 0 || v > MAX_DIMENSION {
                return Err(Error::Usage(format!("{name} must be between 1 and {MAX_DIMENSION}, got {v}")));
            }
        }
        if self.spp == 0 || self.spp > MAX_SPP {
            return Err(Error::Usage(format!("--spp must be between 1 and {MAX_SPP}, got {}", self.spp)));
        }
        if let Some(n) = self.env_res.filter(|n| *n == 0 || *n > MAX_ENV_FACE_SIZE) {
            return Err(Error::Usage(format!("--env-res must be between 1 and {}, got {n}", MAX_ENV_FACE_SIZE)));
        }
        let (lo, hi) = SHADOW_RES_RANGE;
        if !(lo..=hi).contains(&self.shadow_res) {
            return Err(Error::Usage(format!("--shadow-res must be between {lo} and {hi}, got {}", self.shadow_res)));
        }
        let (lo, hi) = PCSS_GRID_RANGE;
        let p = self.pcss;
        if !(lo..=hi).contains(&p.search_grid) || !(lo..=hi).contains(&p.filter_grid) || p.max_texels == 0 {
            return Err(Error::Usage(format!(
                "PCSS grids must be {lo} to {hi} samples a side, and its reach positive: {p:?}"
            )));
        }
        if !self.exposure.is_finite() {
            return Err(Error::Usage("--exposure must be a finite number".into()));
        }
        if let Some(a) = self.ambient {
            if !a.is_finite() || a.min_element() < 0.0 {
                return Err(Error::Usage(format!("--ambient must be finite and non-negative, got {a}")));
            }
        }
        if let Some(c) = &self.camera {
            validate_camera(c)?;
        }
        if self.ao_samples == 0 || self.ao_samples > MAX_AO_SAMPLES {
            return Err(Error::Usage(format!(
                "--ao-samples must be between 1 and {MAX_AO_SAMPLES}, got {}",
                self.ao_samples
            )));
        }
        if let Some(r) = self.ao_radius.filter(|r| !(r.is_finite() && *r > 0.0)) {
            return Err(Error::Usage(format!("--ao-radius must be a positive distance, got {r}")));
        }
        Ok(())
    }

    /// Whether an 8-bit sRGB colour target loses nothing for `scene`, given that the frame
    /// ends as 8-bit sRGB (a PNG, not an EXR): no tone mapping or exposure to apply to HDR
    /// values afterwards, one sample per pixel (more are averaged in linear float), no
    /// volume (the volume pass composites into a float storage image), no debug view.
    pub fn eight_bit_suffices(&self, scene: &crate::scene::Scene) -> bool {
        self.tonemap == Tonemap::None
            && self.exposure == 0.0
            && self.spp == 1
            && self.debug == DebugView::None
            && scene.volumes.is_empty()
    }
}

pub fn validate_camera(c: &Camera) -> Result<()> {
    if !(c.eye.is_finite() && c.target.is_finite() && c.up.is_finite()) {
        return Err(Error::Usage("camera eye, target and up must be finite".into()));
    }
    if (c.target - c.eye).length_squared() < 1e-12 {
        return Err(Error::Usage("camera eye and target must differ".into()));
    }
    if !(c.yfov_degrees > 0.0 && c.yfov_degrees < 180.0) {
        return Err(Error::Usage(format!("--fov must be between 0 and 180 degrees, got {}", c.yfov_degrees)));
    }
    Ok(())
}
