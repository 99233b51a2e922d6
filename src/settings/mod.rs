//! Render settings: what the user asked for, independent of Vulkan. Each option is one field
//! of `Settings`, and its `#[arg]` is the whole of its declaration: the flag, the help (the
//! doc comment), the default, the parser that refuses a bad value, and the heading of its
//! concern in `--help`. The values of an enum option are declared once by `choice!`, in the
//! file of its concern. The commands flatten `Settings` into their flags, and
//! `Settings::default()` is what no flag gives, so the two cannot differ. What follows from
//! the settings (the camera, the colour format, every size) the plan decides.

pub mod ao;
pub mod environment;
pub mod image;
pub mod shading;
pub mod shadows;
pub mod surface;
pub mod textures;
pub mod volume;

// Every setting's type, from the file of its concern.
pub use self::{ao::*, environment::*, image::*, shading::*, shadows::*, surface::*, textures::*, volume::*};

use crate::flags::{enum_parser, finite, in_range, parsed, vec3};
use crate::scene::Camera;
use clap::Args;
use glam::Vec3;

const IMAGE: &str = "Image";
const SHADING: &str = "Shading";
const TEXTURES: &str = "Textures";
const SURFACE: &str = "Surface";
const SHADOWS: &str = "Shadows";
const ENVIRONMENT: &str = "Environment";
const AO: &str = "Ambient occlusion";
const DEBUG: &str = "Debug views";

/// The largest image side blinn renders; beyond it memory use is a mistake, not a wish.
pub const MAX_DIMENSION: u32 = 16384;
/// The largest `--env-res`.
pub const MAX_ENV_FACE_SIZE: u32 = 4096;

#[derive(Clone, Debug, Args)]
pub struct Settings {
    /// Image width and height in pixels (the commands' --width and --height).
    #[arg(skip = 1280u32)]
    pub width: u32,
    #[arg(skip = 720u32)]
    pub height: u32,
    /// Overrides the scene's camera (the commands' --eye, --target, --up and --fov).
    #[arg(skip)]
    pub camera: Option<Camera>,

    /// Samples per pixel: N jittered sub-pixel samples (stratified when N is a square),
    /// averaged in float32; `--spp 512 --filter bilinear` is the texture-filtering reference.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = in_range::<1, 4096>(), help_heading = IMAGE)]
    pub spp: u32,
    /// Exposure in stops: output = radiance * 2^EV.
    #[arg(long, value_name = "EV", default_value_t = 0.0, allow_negative_numbers = true, value_parser = finite::<false>(), help_heading = IMAGE)]
    pub exposure: f32,
    /// Tone mapping for PNG output (EXR stays linear).
    #[arg(long, value_name = "CURVE", value_parser = enum_parser::<Tonemap>(), default_value_t, help_heading = IMAGE)]
    pub tonemap: Tonemap,
    /// Precision of the colour target: auto is srgb8 where the frame ends as 8-bit sRGB with
    /// nothing HDR after the forward pass (a PNG or a bench without tone mapping, exposure,
    /// --spp, volumes or a debug view), else rgba16f.
    #[arg(long = "hdr-format", value_name = "FORMAT", value_parser = enum_parser::<TargetFormat>(), default_value_t, help_heading = IMAGE)]
    pub target_format: TargetFormat,

    /// Shading frequency: one normal per face, lighting per vertex, or lighting per pixel.
    #[arg(long, value_name = "FREQUENCY", value_parser = enum_parser::<Shading>(), default_value_t, help_heading = SHADING)]
    pub shading: Shading,
    /// Ambient light Ia, overriding the scene's.
    #[arg(long, value_name = "R,G,B", value_parser = vec3::<true>(), allow_hyphen_values = true, help_heading = SHADING)]
    pub ambient: Option<Vec3>,

    /// Texture filtering for every texture, replacing the file's samplers.
    #[arg(long, value_name = "MODE", value_parser = enum_parser::<FilterOverride>(), help_heading = TEXTURES)]
    pub filter: Option<FilterOverride>,
    /// How mip chains are built: auto (cpu on a CPU device such as lavapipe, where it is
    /// faster, else blit), blit (linear blits on the GPU; the CPU where a format cannot be
    /// blitted) or cpu (a box filter in linear light, for every texture).
    #[arg(long, value_name = "HOW", value_parser = enum_parser::<MipGeneration>(), default_value_t, help_heading = TEXTURES)]
    pub mips: MipGeneration,
    /// What KTX2 (Basis Universal) textures become on the GPU: auto (BC7 where the device
    /// samples it, else RGBA8), bc7, or rgba8 (the decoded texels, exactly). Their mip levels
    /// are the file's own.
    #[arg(long, value_name = "FORMAT", value_parser = enum_parser::<Transcode>(), default_value_t, help_heading = TEXTURES)]
    pub transcode: Transcode,

    /// Bump mapping of height maps: material (each material's own difference), off, forward
    /// (the notes' h(u+1) - h(u)) or central ((h(u+1) - h(u-1)) / 2). See docs/surface.md.
    #[arg(long, value_name = "DIFFERENCE", value_parser = enum_parser::<BumpOverride>(), default_value_t, help_heading = SURFACE)]
    pub bump: BumpOverride,
    /// Displacement mapping's tessellation: off (displaced materials stay flat), auto (edges
    /// about --tess-edge pixels long on screen) or N (every edge in N pieces), clamped to the
    /// device's maximum.
    #[arg(long, value_name = "off|auto|N", default_value_t, value_parser = parsed::<Tessellation>(), help_heading = SURFACE)]
    pub tessellation: Tessellation,
    /// Auto tessellation's target edge length on screen, in pixels.
    #[arg(long, value_name = "PX", default_value_t = 8, value_parser = in_range::<1, 1024>(), help_heading = SURFACE)]
    pub tess_edge: u32,
    /// Solid textures' antialiasing: clamp (noise octaves finer than the pixel's footprint
    /// fade out) or off (every octave, aliasing where minified). See docs/solid.md.
    #[arg(long, value_name = "MODE", value_parser = enum_parser::<NoiseAa>(), default_value_t, help_heading = SURFACE)]
    pub noise_aa: NoiseAa,
    #[command(flatten)]
    pub solid: SolidMode,

    /// Shadow maps: off, hard (one comparison), bilinear (the four around, bilinearly
    /// weighted), pcf3 or pcf5 (the mean of 3x3 or 5x5 comparisons), or pcss (soft shadows
    /// sized by each light's extras.light_size).
    #[arg(long, value_name = "MODE", value_parser = enum_parser::<ShadowFilter>(), default_value_t, help_heading = SHADOWS)]
    pub shadows: ShadowFilter,
    /// Shadow map width and height in texels (a point light's cube faces at most this: see
    /// --point-faces).
    #[arg(long, value_name = "N", default_value_t = 2048, value_parser = in_range::<16, 8192>(), help_heading = SHADOWS)]
    pub shadow_res: u32,
    /// A point light's six shadow-map faces: coverage (each sized by what it covers on screen,
    /// at least 1.41 texels per pixel, 256 to --shadow-res) or full (every face --shadow-res).
    /// The viewer always uses full: its camera moves.
    #[arg(long, value_name = "SIZING", value_parser = enum_parser::<PointFaces>(), default_value_t, help_heading = SHADOWS)]
    pub point_faces: PointFaces,
    /// Shadow map depth format: d32 (D32_SFLOAT) or d16 (D16_UNORM).
    #[arg(long, value_name = "FORMAT", value_parser = enum_parser::<ShadowDepth>(), default_value_t, help_heading = SHADOWS)]
    pub shadow_depth: ShadowDepth,
    /// Shadow bias: constant and slope-scaled depth bias (vkCmdSetDepthBias factors) and the
    /// normal offset in shadow texels; 0,0,0 shows acne, large values peter-panning.
    #[arg(long, value_name = "C,S,N", default_value = "4,1.5,1.5", value_parser = parsed::<ShadowBias>(), help_heading = SHADOWS)]
    pub shadow_bias: ShadowBias,
    /// PCSS's sample grids and reach (no flag: `blinn study shadows` sweeps them).
    #[arg(skip)]
    pub pcss: PcssConstants,

    /// How the environment is sampled: cube (the cube map) or spherical (the lat-long map).
    #[arg(long, value_name = "MAP", value_parser = enum_parser::<EnvMap>(), default_value_t, help_heading = ENVIRONMENT)]
    pub env_map: EnvMap,
    /// The cube map's face size [default: the lat-long width / 4, or the faces' own size].
    #[arg(long, value_name = "N", value_parser = in_range::<1, MAX_ENV_FACE_SIZE>(), help_heading = ENVIRONMENT)]
    pub env_res: Option<u32>,
    /// How reflections pick their environment level (no flag: `blinn study reflection`).
    #[arg(skip)]
    pub reflection_blur: ReflectionBlur,

    /// Ambient occlusion on the ambient term: map (the scene's occlusion textures and baked
    /// _AO), ssao (screen-space, every frame, from a depth and normal pre-pass; needs ambient
    /// light), or off. See docs/ambient-occlusion.md.
    #[arg(long, value_name = "SOURCE", value_parser = enum_parser::<AoMode>(), default_value_t, help_heading = AO)]
    pub ao: AoMode,
    /// How far SSAO's rays look, in scene units [default: a tenth of the scene's
    /// bounding-box diagonal].
    #[arg(long, value_name = "D", value_parser = finite::<true>(), help_heading = AO)]
    pub ao_radius: Option<f32>,
    /// SSAO's rays per pixel, 1 to 256.
    #[arg(long, value_name = "N", default_value_t = 16, value_parser = in_range::<1, 256>(), help_heading = AO)]
    pub ao_samples: u32,
    /// SSAO at full or half resolution (a quarter of the rays, upsampled).
    #[arg(long, value_name = "SIZE", value_parser = enum_parser::<AoResolution>(), default_value_t, help_heading = AO)]
    pub ao_resolution: AoResolution,

    /// Show one quantity instead of the shading (normals: the shading normal after normal
    /// and height maps; normals-geometric: the interpolated one).
    #[arg(long, value_name = "VIEW", value_parser = enum_parser::<DebugView>(), default_value_t, help_heading = DEBUG)]
    pub debug: DebugView,
    /// The light `--debug shadow-factor` and `shadow-map` show [default: the first that casts
    /// shadows].
    #[arg(long = "light", value_name = "N", help_heading = DEBUG)]
    pub debug_light: Option<usize>,

    /// The volume pass's march and the overrides of the volumes' looks.
    #[command(flatten)]
    pub volume: VolumeSettings,
    /// What is derived from the request rather than asked for with a flag of its own.
    #[arg(skip)]
    pub derived: Derived,
}

/// Settings that follow from how the frames will be used, not from a quality knob.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Derived {
    /// Every effect on (plan::force_all, `--force-all`): every material's pipeline keeps all
    /// its code.
    pub force_all: bool,
    /// The camera will move (`blinn view`, `--free-camera`): nothing may depend on where it
    /// is now, so directional shadow maps cover the whole scene and every texture gets its
    /// mip chain.
    pub free_camera: bool,
    /// The frame ends as 8-bit sRGB (a PNG, or a bench standing for one): what
    /// `--hdr-format auto` asks of the plan.
    pub eight_bit_output: bool,
}

impl Default for Settings {
    /// What the command line gives without a flag.
    fn default() -> Settings {
        crate::flags::defaults()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_what_no_flag_gives() {
        let s = Settings::default();
        assert_eq!((s.width, s.height, s.spp, s.shadow_res, s.ao_samples, s.tess_edge), (1280, 720, 1, 2048, 16, 8));
        assert_eq!(
            (s.shading, s.shadows, s.debug, s.target_format),
            (Shading::Phong, ShadowFilter::Pcf3, DebugView::None, TargetFormat::Auto)
        );
        assert_eq!(s.shadow_bias, ShadowBias { constant: 4.0, slope: 1.5, normal: 1.5 });
        assert_eq!(
            (s.solid, s.tessellation, s.filter, s.env_res),
            (SolidMode::Computed, Tessellation::Auto, None, None)
        );
        assert_eq!((s.volume.step, s.volume.max_steps, s.volume.correction), (VolumeStep::Voxels(0.5), 4096, true));
    }

    #[test]
    fn flags_parse_into_their_fields_and_bad_values_are_refused() {
        let parse = |args: &[&str]| crate::flags::parse::<Settings>(args);
        let s =
            parse(&["--shadows", "pcss", "--spp", "4", "--solid", "baked", "32", "--ambient", "0.1,0.2,0.3"]).unwrap();
        assert_eq!((s.shadows, s.spp, s.solid), (ShadowFilter::Pcss, 4, SolidMode::Baked(32)));
        assert_eq!(s.ambient, Some(Vec3::new(0.1, 0.2, 0.3)));
        for (args, needle) in [
            (&["--spp", "0"][..], "--spp must be between 1 and 4096, got 0"),
            (&["--shadow-res", "8"], "--shadow-res must be between 16 and 8192, got 8"),
            (&["--shadows", "soft"], "--shadows must be off, hard, bilinear, pcf3, pcf5 or pcss, got 'soft'"),
            (&["--solid", "baked", "0"], "--solid baked 0"),
            (&["--ao-radius", "0"], "--ao-radius must be a positive number"),
            (&["--ambient", "-1,0,0"], "--ambient"),
        ] {
            let err = parse(args).unwrap_err();
            assert!(err.contains(needle), "{args:?}: {err}");
        }
    }
}
