//! What the passes of a frame use: the resources, named by type, and how each pass accesses
//! them, with the mip levels where they matter. The executor (renderer::record) maps these
//! to images and Vulkan barriers; nothing here knows Vulkan.

/// Every resource a pass can read or write. The renderer owns one image (or, for the
/// textures, one per uploaded image) for each resource that some pass of the plan uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Resource {
    /// The colour target the skybox and the forward pass draw into; read back as the frame.
    HdrColour,
    /// The forward pass's depth buffer (reverse-Z).
    Depth,
    /// Every light's shadow map, as tiles of one depth image.
    ShadowAtlas,
    /// The environment as a lat-long map with mips: the source itself, or one resampled
    /// from six faces.
    EnvLatLong,
    /// The environment as a cube map with mips.
    EnvCube,
    /// The scene's textures, one image per (scene image, colour space).
    Textures,
    /// The vertex, index, draw, material, light and frame buffers.
    SceneBuffers,
    /// `--solid baked N`: one N^3 volume per baked solid material.
    SolidVolumes,
    /// `--ao ssao`: the pre-pass's geometric normals (RGB, n * 0.5 + 0.5; alpha 0 where
    /// nothing was drawn).
    AoNormals,
    /// The AO as ray-marched, before the blur.
    AoRaw,
    /// The blurred AO the forward pass samples.
    Ao,
    /// The scene's volumes, one 3D image each.
    Volumes,
    /// Empty-space skipping's grid per volume: 1 per block of 8^3 voxels that shows something.
    VolumeOccupancy,
}

impl Resource {
    pub const ALL: [Resource; 13] = [
        Resource::HdrColour,
        Resource::Depth,
        Resource::ShadowAtlas,
        Resource::EnvLatLong,
        Resource::EnvCube,
        Resource::Textures,
        Resource::SceneBuffers,
        Resource::SolidVolumes,
        Resource::AoNormals,
        Resource::AoRaw,
        Resource::Ao,
        Resource::Volumes,
        Resource::VolumeOccupancy,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Resource::HdrColour => "hdr colour",
            Resource::Depth => "depth",
            Resource::ShadowAtlas => "shadow atlas",
            Resource::EnvLatLong => "environment lat-long",
            Resource::EnvCube => "environment cube",
            Resource::Textures => "textures",
            Resource::SceneBuffers => "scene buffers",
            Resource::SolidVolumes => "baked solid textures",
            Resource::AoNormals => "ao normals",
            Resource::AoRaw => "ao (unblurred)",
            Resource::Ao => "ao",
            Resource::Volumes => "volumes",
            Resource::VolumeOccupancy => "volume occupancy",
        }
    }
}

/// How a pass uses a resource.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    /// Drawn into as a colour attachment; without `keep` the old contents are cleared.
    ColourTarget { keep: bool },
    /// Drawn into as a depth attachment; without `keep` it is cleared first.
    DepthTarget { keep: bool },
    /// Sampled by fragment shaders.
    SampledFragment,
    /// Sampled by vertex and fragment shaders (Gouraud and flat shading light per vertex).
    SampledGraphics,
    /// Sampled by fragment and tessellation-evaluation shaders (textures, where a displaced
    /// material reads its height map in the evaluation stage).
    SampledTessellation,
    /// Sampled by a compute shader.
    SampledCompute,
    /// Written whole by a compute shader as a storage image.
    StorageWrite,
    /// Read and written by a compute shader as a storage image (the volume pass composites
    /// over the colour target).
    StorageReadWrite,
    /// A mip chain built by blits: each level read once written, the next written from it.
    MipBlits,
    /// Read by shaders as vertex, index, uniform or storage buffers.
    BufferRead,
}

impl Access {
    /// Whether the pass needs what was there before.
    pub fn reads(self) -> bool {
        !matches!(
            self,
            Access::ColourTarget { keep: false } | Access::DepthTarget { keep: false } | Access::StorageWrite
        )
    }

    pub fn writes(self) -> bool {
        matches!(
            self,
            Access::ColourTarget { .. }
                | Access::DepthTarget { .. }
                | Access::StorageWrite
                | Access::StorageReadWrite
                | Access::MipBlits
        )
    }
}

/// A range of mip levels. Array layers and cube faces are always used together: every pass
/// that touches a cube touches its six faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Levels {
    pub first: u32,
    /// None: to the last level, however many the image has.
    pub count: Option<u32>,
}

impl Levels {
    pub const ALL: Levels = Levels { first: 0, count: None };
    pub const BASE: Levels = Levels { first: 0, count: Some(1) };

    /// The levels of an image with `levels` of them: first..end.
    pub fn within(self, levels: u32) -> std::ops::Range<u32> {
        let end = self.count.map_or(levels, |c| (self.first + c).min(levels));
        self.first.min(end)..end
    }

    pub fn is_all(self) -> bool {
        self == Levels::ALL
    }
}

/// One use of a resource by a pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Use {
    pub resource: Resource,
    pub access: Access,
    pub levels: Levels,
}

impl Use {
    pub fn new(resource: Resource, access: Access) -> Use {
        Use { resource, access, levels: Levels::ALL }
    }

    pub fn levels(resource: Resource, access: Access, levels: Levels) -> Use {
        Use { resource, access, levels }
    }

    /// "environment cube (level 0)" for partial ranges, the name alone otherwise.
    pub fn describe(&self) -> String {
        match (self.levels.first, self.levels.count) {
            (0, None) => self.resource.name().to_string(),
            (first, Some(1)) => format!("{} (level {first})", self.resource.name()),
            (first, None) => format!("{} (levels {first}..)", self.resource.name()),
            (first, Some(n)) => format!("{} (levels {first}..{})", self.resource.name(), first + n),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clearing_targets_read_nothing_and_every_target_writes() {
        assert!(!Access::ColourTarget { keep: false }.reads());
        assert!(Access::ColourTarget { keep: true }.reads());
        assert!(Access::MipBlits.reads() && Access::MipBlits.writes());
        assert!(!Access::SampledFragment.writes());
        assert!(!Access::StorageWrite.reads());
    }

    #[test]
    fn level_ranges_clamp_to_the_image() {
        assert_eq!(Levels::ALL.within(10), 0..10);
        assert_eq!(Levels::BASE.within(10), 0..1);
        assert_eq!(Levels { first: 3, count: Some(4) }.within(5), 3..5);
        assert_eq!(
            Use::levels(Resource::EnvCube, Access::StorageWrite, Levels::BASE).describe(),
            "environment cube (level 0)"
        );
        assert_eq!(Use::new(Resource::Depth, Access::DepthTarget { keep: false }).describe(), "depth");
    }
}
