//! The flags render, plan, capture, view and bench share: the scene, the effects, the camera
//! and the device; and the value parsers they use.

use blinn::gpu::ContextOptions;
use blinn::named::{self, Named};
use blinn::scene::normals::NormalWeighting;
use blinn::settings::{
    AoMode, AoResolution, BumpOverride, DebugView, EnvMap, FilterOverride, MipGeneration, NoiseAa, PointFaces, Shading,
    ShadowDepth, ShadowFilter, Tessellation, Transcode,
};
use blinn::settings::{TargetFormat, Tonemap};
use clap::builder::{PossibleValue, TypedValueParser};
use clap::error::ErrorKind;
use clap::Args;
use glam::Vec3;
use std::ffi::OsStr;
use std::marker::PhantomData;
use std::str::FromStr;

#[derive(Args)]
pub struct DeviceArgs {
    /// Use the device whose name contains NAME (or with this index); default: a real GPU
    /// when present, else lavapipe. Also BLINN_DEVICE.
    #[arg(long, value_name = "NAME")]
    pub device: Option<String>,
    /// Enable Khronos validation with synchronization validation (also BLINN_VALIDATION=1).
    #[arg(long)]
    pub validation: bool,
}

impl DeviceArgs {
    /// BLINN_VALIDATION and BLINN_DEVICE, with the flags on top.
    pub fn context_options(&self) -> ContextOptions {
        let mut options = ContextOptions::from_env();
        options.validation |= self.validation;
        if self.device.is_some() {
            options.device = self.device.clone();
        }
        options
    }
}

#[derive(Args)]
pub struct RenderArgs {
    /// A .gltf or .glb file, or builtin:NAME (see --list-builtins); default builtin:default.
    pub scene: Option<String>,
    /// Which scene of a glTF file to render (default: its default scene).
    #[arg(long = "scene", value_name = "N")]
    pub scene_index: Option<usize>,
    /// Render from the file's camera N (default: its first camera, else one framing the scene).
    #[arg(long, value_name = "N")]
    pub camera: Option<usize>,
    /// How vertex normals are built where a glTF mesh has none.
    #[arg(long, value_parser = enum_parser::<NormalWeighting>(), default_value_t = NormalWeighting::Angle)]
    pub normals: NormalWeighting,
    /// Texture filtering for every texture, replacing the file's samplers:
    /// nearest, bilinear, trilinear, aniso2, aniso4, aniso8 or aniso16.
    #[arg(long, value_name = "MODE", value_parser = enum_parser::<FilterOverride>())]
    pub filter: Option<FilterOverride>,
    /// Samples per pixel: N jittered sub-pixel samples (stratified when N is a square),
    /// averaged in float32; `--spp 512 --filter bilinear` is the texture-filtering reference.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub spp: u32,
    /// How mip chains are built: auto (cpu on a CPU device such as lavapipe, where it is
    /// faster, else blit), blit (linear blits on the GPU; the CPU where a format cannot be
    /// blitted) or cpu (a box filter in linear light, for every texture).
    #[arg(long, value_parser = enum_parser::<MipGeneration>(), default_value_t = MipGeneration::Auto)]
    pub mips: MipGeneration,
    /// What KTX2 (Basis Universal) textures become on the GPU: auto (BC7 where the device
    /// samples it, else RGBA8), bc7, or rgba8 (the decoded texels, exactly). Their mip levels
    /// are the file's own.
    #[arg(long, value_parser = enum_parser::<Transcode>(), default_value_t = Transcode::Auto)]
    pub transcode: Transcode,
    /// Bump mapping of height maps: material (each material's own difference), off, forward
    /// (the notes' h(u+1) - h(u)) or central ((h(u+1) - h(u-1)) / 2). See docs/surface.md.
    #[arg(long, value_parser = enum_parser::<BumpOverride>(), default_value_t = BumpOverride::Material)]
    pub bump: BumpOverride,
    /// Displacement mapping's tessellation: off (displaced materials stay flat), auto (edges
    /// about --tess-edge pixels long on screen) or N (every edge in N pieces), clamped to the
    /// device's maximum.
    #[arg(long, value_name = "off|auto|N", default_value = "auto")]
    pub tessellation: Tessellation,
    /// Auto tessellation's target edge length on screen, in pixels.
    #[arg(long, value_name = "PX", default_value_t = 8, value_parser = clap::value_parser!(u32).range(1..))]
    pub tess_edge: u32,
    /// Solid textures' antialiasing: clamp (noise octaves finer than the pixel's footprint
    /// fade out) or off (every octave, aliasing where minified). See docs/solid.md.
    #[arg(long, value_parser = enum_parser::<NoiseAa>(), default_value_t = NoiseAa::Clamp)]
    pub noise_aa: NoiseAa,
    /// Ambient occlusion on the ambient term: map (the scene's occlusion textures and baked
    /// _AO), ssao (screen-space, every frame, from a depth and normal pre-pass; needs ambient
    /// light), or off. See docs/ambient-occlusion.md.
    #[arg(long, value_parser = enum_parser::<AoMode>(), default_value_t = AoMode::Map)]
    pub ao: AoMode,
    /// How far SSAO's rays look, in scene units [default: a tenth of the scene's
    /// bounding-box diagonal].
    #[arg(long, value_name = "D")]
    pub ao_radius: Option<f32>,
    /// SSAO's rays per pixel (1 to 256).
    #[arg(long, value_name = "N", default_value_t = 16)]
    pub ao_samples: u32,
    /// SSAO at full or half resolution (a quarter of the rays, upsampled).
    #[arg(long, value_parser = enum_parser::<AoResolution>(), default_value_t = AoResolution::Full)]
    pub ao_resolution: AoResolution,
    #[command(flatten)]
    pub volume: super::volume_args::VolumeArgs,
    /// Solid textures: computed (the noise per pixel) or baked N (once, on the GPU, into an
    /// N^3 volume per material, sampled trilinearly; N up to 256). See docs/solid.md.
    #[arg(long, num_args = 1..=2, value_names = ["computed|baked", "N"], default_values_t = ["computed".to_string()])]
    pub solid: Vec<String>,
    /// Shadow maps: off, hard (one comparison), bilinear (the four around, bilinearly
    /// weighted), pcf3 or pcf5 (the mean of 3x3 or 5x5 comparisons), or pcss (soft shadows
    /// sized by each light's extras.light_size).
    #[arg(long, value_name = "MODE", default_value_t = ShadowFilter::Pcf3)]
    #[arg(value_parser = enum_parser::<ShadowFilter>())]
    pub shadows: ShadowFilter,
    /// Shadow map width and height in texels (a point light's cube faces at most this: see
    /// --point-faces).
    #[arg(long, value_name = "N", default_value_t = 2048)]
    pub shadow_res: u32,
    /// A point light's six shadow-map faces: coverage (each sized by what it covers on screen,
    /// at least 1.41 texels per pixel, 256 to --shadow-res) or full (every face --shadow-res).
    /// The viewer always uses full: its camera moves.
    #[arg(long, value_name = "SIZING", value_parser = enum_parser::<PointFaces>(), default_value_t = PointFaces::Coverage)]
    pub point_faces: PointFaces,
    /// Shadow map depth format: d32 (D32_SFLOAT) or d16 (D16_UNORM).
    #[arg(long, value_name = "FORMAT", value_parser = enum_parser::<ShadowDepth>(), default_value_t = ShadowDepth::D32)]
    pub shadow_depth: ShadowDepth,
    /// Shadow bias: constant and slope-scaled depth bias (vkCmdSetDepthBias factors) and the
    /// normal offset in shadow texels; 0,0,0 shows acne, large values peter-panning.
    #[arg(long, value_name = "C,S,N", default_value = "4,1.5,1.5")]
    pub shadow_bias: String,
    /// The environment: an equirectangular .hdr or .exr (2:1), or a folder of six faces
    /// (posx, negx, posy, negy, posz, negz); `none` drops the scene's own. Default: the
    /// scene's (scenes[i].extras.blinn.environment), else none.
    #[arg(long, value_name = "FILE|none")]
    pub env: Option<String>,
    /// How the environment is sampled: cube (the cube map) or spherical (the lat-long map).
    #[arg(long, value_name = "MAP", value_parser = enum_parser::<EnvMap>(), default_value_t = EnvMap::Cube)]
    pub env_map: EnvMap,
    /// The cube map's face size (default: the lat-long width / 4, or the faces' own size).
    #[arg(long, value_name = "N")]
    pub env_res: Option<u32>,
    /// Turn every effect on, whether the scene calls for it or not (every light casts, a black
    /// environment where there is none, the textured shader): what the derived plan saves.
    #[arg(long)]
    pub force_all: bool,
    /// Render as `blinn view` does, for a camera that may move: directional shadow maps fit
    /// the whole scene and every texture gets its mip chain (to compare with a screenshot).
    #[arg(long)]
    pub free_camera: bool,
    /// The light `--debug shadow-factor` shows (default: the first that casts shadows).
    #[arg(long, value_name = "N")]
    pub light: Option<usize>,
    /// Show one quantity instead of the shading (normals: the shading normal after normal
    /// and height maps; normals-geometric: the interpolated one).
    #[arg(long, value_name = "VIEW", value_parser = enum_parser::<DebugView>())]
    pub debug: Option<DebugView>,
    /// Image width (default 1280, or 720 times the camera's aspect ratio).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height (default 720).
    #[arg(long)]
    pub height: Option<u32>,
    /// Camera position, overriding the scene's camera.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub eye: Option<Vec3>,
    /// Point the camera looks at (with --eye).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub target: Option<Vec3>,
    /// Camera up vector.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub up: Option<Vec3>,
    /// Vertical field of view in degrees.
    #[arg(long, value_name = "DEG")]
    pub fov: Option<f32>,
    /// Shading frequency: one normal per face, lighting per vertex, or lighting per pixel.
    #[arg(long, value_parser = enum_parser::<Shading>(), default_value_t = Shading::Phong)]
    pub shading: Shading,
    /// Ambient light Ia, overriding the scene's.
    #[arg(long, value_name = "R,G,B", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub ambient: Option<Vec3>,
    /// Exposure in stops: output = radiance * 2^EV.
    #[arg(long, value_name = "EV", default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,
    /// Tone mapping for PNG output (EXR stays linear).
    #[arg(long, value_parser = enum_parser::<Tonemap>(), default_value_t = Tonemap::None)]
    pub tonemap: Tonemap,
    /// Precision of the colour target [default: srgb8 where the frame ends as 8-bit sRGB
    /// with nothing HDR after the forward pass (a PNG or a bench without tone mapping,
    /// exposure, --spp, volumes or a debug view), else rgba16f].
    #[arg(long, value_parser = enum_parser::<TargetFormat>())]
    pub hdr_format: Option<TargetFormat>,
    /// Print where the time went: device setup, upload, pipelines, GPU time per pass, readback, encode.
    #[arg(long)]
    pub timings: bool,
    /// List the built-in scenes and exit.
    #[arg(long)]
    pub list_builtins: bool,
    #[command(flatten)]
    pub device: DeviceArgs,
}

/// `--eye`, `--target`, `--up`, `--ambient`: three comma-separated finite numbers.
pub fn parse_vec3(s: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y, z] = parts.as_slice() else {
        return Err(format!("expected three comma-separated numbers like 1,2.5,-3, got '{s}'"));
    };
    let num = |t: &str| t.parse::<f32>().ok().filter(|v| v.is_finite()).ok_or(format!("'{t}' is not a finite number"));
    Ok(Vec3::new(num(x)?, num(y)?, num(z)?))
}

/// The value parser of a flag that takes one of a library enum's names (`Named::ALL`, as
/// `Display` prints them): `--help` lists them, and any other value fails with the enum's
/// `FromStr` message, which lists them too (exit code 2).
#[derive(Clone)]
pub struct EnumParser<T> {
    names: Vec<&'static str>,
    value: PhantomData<T>,
}

pub fn enum_parser<T: Named + FromStr<Err = blinn::Error>>() -> EnumParser<T> {
    // clap (without its `string` feature) takes only 'static names; the command is built
    // once per run, so these few bytes are leaked once.
    let names = named::names::<T>().into_iter().map(|n| &*Box::leak(n.into_boxed_str())).collect();
    EnumParser { names, value: PhantomData }
}

impl<T> TypedValueParser for EnumParser<T>
where
    T: Named + FromStr<Err = blinn::Error> + Send + Sync,
{
    type Value = T;

    fn parse_ref(&self, cmd: &clap::Command, _: Option<&clap::Arg>, value: &OsStr) -> Result<T, clap::Error> {
        let text = value.to_string_lossy();
        // Formatted like clap's own errors: the message, the usage line, where to find help.
        text.parse().map_err(|e: blinn::Error| clap::Error::raw(ErrorKind::InvalidValue, e).format(&mut cmd.clone()))
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(self.names.iter().map(|&name| PossibleValue::new(name))))
    }
}
