//! The renderer owns the GPU copy of a scene and executes a frame plan into an offscreen
//! target. It knows no window and no capture: it runs the plan's passes in order, each wrapped
//! in a debug label and a timestamp pair, with the barriers the passes declared.

pub mod frames;
pub mod record;
pub mod setup;
pub mod supersample;

use crate::error::Result;
use crate::gpu::queries::{PipelineStatistics, Timestamps};
use crate::gpu::readback::Readback;
use crate::gpu::upload::TexelBlocks;
use crate::gpu::{Context, Image};
use crate::gpu_scene::environment::EnvironmentMaps;
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::shadow_maps::{self, ShadowMaps};
use crate::gpu_scene::texture_set::TextureSet;
use crate::gpu_scene::GpuScene;
use crate::plan::resources::Resource;
use crate::plan::FramePlan;
pub use frames::{Frame, FrameTiming};
pub use record::PassLog;
use record::Scheduled;
pub use setup::{device_limits, SetupTimings};

pub struct Renderer {
    ctx: Context,
    plan: FramePlan,
    scene: GpuScene,
    shadows: ShadowMaps,
    environment: EnvironmentMaps,
    /// Owns the textures' samplers, which the descriptor set refers to (the images are in
    /// `images`).
    _textures: TextureSet,
    /// One entry per plan resource.
    images: FrameImages,
    /// Whether the shadow maps hold this scene's shadows (after the first frame).
    shadows_current: bool,
    passes: Vec<Scheduled>,
    readback: Readback,
    timestamps: Option<Timestamps>,
    /// Made for the first logged frame (captures).
    statistics: Option<PipelineStatistics>,
    spp: u32,
    /// Whether a frame of an 8-bit sRGB target is decoded to linear f32 as it is read back
    /// (Renderer::bytes_only_frames).
    decode_srgb8: bool,
    warnings: Vec<String>,
    pub setup: SetupTimings,
}

impl Renderer {
    /// Things the user should know: textures downscaled, shadow maps dropped by the device's
    /// limits.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    pub fn plan(&self) -> &FramePlan {
        &self.plan
    }

    /// `--debug shadow-map`: the shadow map of `light` (default: the first casting light) as
    /// an RGBA image (see DebugView::ShadowMap), read back from the atlas of the last frame.
    pub fn shadow_map_view(&self, light: Option<usize>) -> Result<(Vec<f32>, u32, u32)> {
        let map = match light {
            Some(l) => self.shadows.maps.iter().find(|m| m.light == l),
            None => self.shadows.maps.first(),
        };
        let Some(map) = map else {
            return Err(crate::Error::Usage(match light {
                Some(l) => format!("--debug shadow-map: light {l} has no shadow map (see `blinn plan` for why)"),
                None => "--debug shadow-map: no light casts a shadow map in this scene".into(),
            }));
        };
        let Some(atlas) = self.images.one(Resource::SHADOW_ATLAS) else {
            return Err(crate::Error::Usage("--debug shadow-map: no light casts a shadow map in this scene".into()));
        };
        let depth = Readback::read_now(&self.ctx, atlas)?.depth_f32()?;
        Ok(shadow_maps::compose_view(&self.shadows, map, &depth))
    }

    /// `--debug env`: level 0 of the environment's cube map as a cross (DebugView::Env),
    /// transparent where the cross has no face.
    pub fn environment_cross(&self) -> Result<(Vec<f32>, u32, u32)> {
        if !self.environment.present {
            return Err(crate::Error::Usage(
                "--debug env: the scene has no environment (add one with --env FILE)".into(),
            ));
        }
        let Some(cube) = self.images.one(Resource::ENV_CUBE) else {
            return Err(crate::Error::Usage(
                "--debug env shows the cube map, and --env-map spherical makes none: drop --env-map spherical".into(),
            ));
        };
        let faces = frames::linear_rgba(&Readback::read_now(&self.ctx, cube)?)?;
        Ok(crate::output::cube_cross(&faces, cube.extent().width as usize))
    }

    /// Each uploaded texture image's name and mip level count (1: no chain was built).
    pub fn texture_levels(&self) -> Vec<(String, u32)> {
        self.images.of(Resource::TEXTURES).iter().map(|t| (t.name().to_string(), t.mip_levels())).collect()
    }

    /// Textures' device memory with mips, and without (base levels only).
    pub fn texture_memory(&self) -> (u64, u64) {
        let textures = self.images.of(Resource::TEXTURES);
        let with_mips = textures.iter().map(|t| t.memory_size()).sum();
        let base = textures
            .iter()
            .map(|t| TexelBlocks::of(t.format()).layer_bytes((t.extent().width, t.extent().height)))
            .sum();
        (with_mips, base)
    }

    /// The HDR target the passes draw into.
    pub fn color_image(&self) -> &Image {
        self.images.colour()
    }

    /// Moves the camera, for frames that use frame-constant slot `slot` (which no frame in
    /// flight may be reading).
    pub fn set_camera(&mut self, slot: u32, camera: &crate::scene::Camera) -> Result<()> {
        self.scene.set_camera(slot, camera, self.plan.view.aspect)
    }

    /// The context the renderer draws with.
    pub fn context(&self) -> &Context {
        &self.ctx
    }

    /// The environment's cube map and lat-long map, where they exist.
    pub fn environment_images(&self) -> (Option<&Image>, Option<&Image>) {
        (self.images.one(Resource::ENV_CUBE), self.images.one(Resource::ENV_LAT_LONG))
    }

    /// The baked solid textures' volumes (`--solid baked N`), in FramePlan::baked's order.
    pub fn solid_volume_images(&self) -> &[Image] {
        self.images.of(Resource::SOLID_VOLUMES)
    }

    /// Empty-space skipping's grids, one per volume (none without skipping).
    pub fn volume_occupancy_images(&self) -> &[Image] {
        self.images.of(Resource::VOLUME_OCCUPANCY)
    }

    /// The uploaded texture images (one per scene image and colour space).
    pub fn texture_images(&self) -> &[Image] {
        self.images.of(Resource::TEXTURES)
    }

    /// The frame's images, one entry per resource of the plan's table.
    pub fn frame_images(&self) -> &FrameImages {
        &self.images
    }

    /// The shadow maps of the frame (light, tiles) and their atlas.
    pub fn shadow_maps(&self) -> &ShadowMaps {
        &self.shadows
    }
}
