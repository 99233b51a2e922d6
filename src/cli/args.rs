//! The flags render, plan, capture, view and bench share: the scene and what is added to it,
//! the size and the camera, the device, and the quality options (blinn::settings::Settings,
//! flattened in).

pub use blinn::flags::enum_parser;
use blinn::flags::{in_range, vec3};
use blinn::gpu::ContextOptions;
use blinn::scene::normals::NormalWeighting;
use blinn::settings::{Settings, MAX_DIMENSION};
use clap::Args;
use glam::Vec3;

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
    #[arg(long, value_parser = enum_parser::<NormalWeighting>(), default_value_t)]
    pub normals: NormalWeighting,
    #[command(flatten)]
    pub volume: super::volume_args::VolumeArgs,
    /// The environment: an equirectangular .hdr or .exr (2:1), or a folder of six faces
    /// (posx, negx, posy, negy, posz, negz); `none` drops the scene's own. Default: the
    /// scene's (scenes[i].extras.blinn.environment), else none.
    #[arg(long, value_name = "FILE|none")]
    pub env: Option<String>,
    /// Turn every effect on, whether the scene calls for it or not (every light casts, a black
    /// environment where there is none, the textured shader): what the derived plan saves.
    #[arg(long)]
    pub force_all: bool,
    /// Render as `blinn view` does, for a camera that may move: directional shadow maps fit
    /// the whole scene and every texture gets its mip chain (to compare with a screenshot).
    #[arg(long)]
    pub free_camera: bool,
    /// Image width (default 1280, or 720 times the camera's aspect ratio).
    #[arg(long, value_parser = in_range::<1, MAX_DIMENSION>())]
    pub width: Option<u32>,
    /// Image height (default 720).
    #[arg(long, value_parser = in_range::<1, MAX_DIMENSION>())]
    pub height: Option<u32>,
    /// Camera position, overriding the scene's camera.
    #[arg(long, value_name = "X,Y,Z", value_parser = vec3::<false>(), allow_hyphen_values = true)]
    pub eye: Option<Vec3>,
    /// Point the camera looks at (with --eye).
    #[arg(long, value_name = "X,Y,Z", value_parser = vec3::<false>(), allow_hyphen_values = true)]
    pub target: Option<Vec3>,
    /// Camera up vector.
    #[arg(long, value_name = "X,Y,Z", value_parser = vec3::<false>(), allow_hyphen_values = true)]
    pub up: Option<Vec3>,
    /// Vertical field of view in degrees.
    #[arg(long, value_name = "DEG")]
    pub fov: Option<f32>,
    /// The quality options, each declared once in blinn::settings.
    #[command(flatten)]
    pub settings: Settings,
    /// Print where the time went: device setup, upload, pipelines, GPU time per pass, readback, encode.
    #[arg(long)]
    pub timings: bool,
    /// List the built-in scenes and exit.
    #[arg(long)]
    pub list_builtins: bool,
    #[command(flatten)]
    pub device: DeviceArgs,
}
