//! The renderer's images, one entry per plan resource: the table the executor maps a pass's
//! declared uses through. An image exists only where the plan uses its resource.

use crate::gpu::Image;
use crate::plan::resources::Resource;

pub struct FrameImages {
    pub colour: Image,
    /// None where nothing needs depth (plan::features::forward_needs_depth).
    pub depth: Option<Image>,
    pub shadow_atlas: Option<Image>,
    pub env_cube: Option<Image>,
    pub env_lat_long: Option<Image>,
    /// One per (scene image, colour space).
    pub textures: Vec<Image>,
    /// One per baked solid material, in FramePlan::baked's order.
    pub solid_volumes: Vec<Image>,
    /// `--ao ssao`: the pre-pass's normals, the AO before and after its blur.
    pub ao_normals: Option<Image>,
    pub ao_raw: Option<Image>,
    pub ao: Option<Image>,
    /// One 3D image per scene volume, in scene order.
    pub volumes: Vec<Image>,
    /// Empty-space skipping's grids, in the same order (none with --volume-skipping off).
    pub volume_occupancy: Vec<Image>,
}

impl FrameImages {
    /// The depth buffer, which the plan makes for every pass that uses one.
    pub fn depth(&self) -> &Image {
        self.depth.as_ref().expect("the plan makes a depth buffer for every pass that uses one")
    }

    /// The images of `resource`: none for the scene buffers, or for a resource the plan does
    /// not use.
    pub fn of(&self, resource: Resource) -> &[Image] {
        match resource {
            Resource::HdrColour => std::slice::from_ref(&self.colour),
            Resource::Depth => self.depth.as_slice(),
            Resource::ShadowAtlas => self.shadow_atlas.as_slice(),
            Resource::EnvLatLong => self.env_lat_long.as_slice(),
            Resource::EnvCube => self.env_cube.as_slice(),
            Resource::Textures => &self.textures,
            Resource::SceneBuffers => &[],
            Resource::SolidVolumes => &self.solid_volumes,
            Resource::AoNormals => self.ao_normals.as_slice(),
            Resource::AoRaw => self.ao_raw.as_slice(),
            Resource::Ao => self.ao.as_slice(),
            Resource::Volumes => &self.volumes,
            Resource::VolumeOccupancy => &self.volume_occupancy,
        }
    }
}
