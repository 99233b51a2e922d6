//! What the passes of a frame use: the resources, what each of their images is (format,
//! extent, levels, layers, and a usage that is the union of its accesses), and how each pass
//! accesses them, with the mip levels where they matter. The renderer makes its images from
//! this table and the executor (renderer::record) maps the accesses to barriers; `blinn plan`
//! and `blinn capture` read the same table. Nothing here knows Vulkan.

/// A resource of the frame, known by its name: an image, a set of images (the textures, the
/// volumes), or the scene's buffers. The core ones are below; a technique names its own next
/// to its rule (`impl Resource { pub const AO: Resource = ... }` in plan/ao.rs), so that a
/// new one touches no list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Resource(&'static str);

impl Resource {
    /// The colour target the skybox and the forward pass draw into; read back as the frame.
    pub const HDR_COLOUR: Resource = Resource("hdr colour");
    /// The forward pass's depth buffer (reverse-Z).
    pub const DEPTH: Resource = Resource("depth");
    /// The scene's textures, one image per (scene image, colour space).
    pub const TEXTURES: Resource = Resource("textures");
    /// The vertex, index, draw, material, light and frame buffers.
    pub const SCENE_BUFFERS: Resource = Resource("scene buffers");

    pub const fn named(name: &'static str) -> Resource {
        Resource(name)
    }

    pub fn name(self) -> &'static str {
        self.0
    }
}

/// The formats the plan's images take.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    Rgba8Unorm,
    Rgba8Srgb,
    /// 4x4 blocks of 16 bytes (a KTX2 texture transcoded on the CPU).
    Bc7Unorm,
    Bc7Srgb,
    Rgba16F,
    Rgba32F,
    R8Unorm,
    R16F,
    R32F,
    D16,
    D32,
}

impl Format {
    /// The name `blinn plan` and captures print.
    pub fn name(self) -> &'static str {
        match self {
            Format::Rgba8Unorm => "RGBA8",
            Format::Rgba8Srgb => "RGBA8 sRGB",
            Format::Bc7Unorm => "BC7",
            Format::Bc7Srgb => "BC7 sRGB",
            Format::Rgba16F => "RGBA16F",
            Format::Rgba32F => "RGBA32F",
            Format::R8Unorm => "R8",
            Format::R16F => "R16F",
            Format::R32F => "R32F",
            Format::D16 => "D16",
            Format::D32 => "D32",
        }
    }

    /// (bytes, side) of one block of texels: a texel, or BC7's 4x4.
    pub fn block(self) -> (u64, u32) {
        match self {
            Format::Bc7Unorm | Format::Bc7Srgb => (16, 4),
            Format::R8Unorm => (1, 1),
            Format::R16F | Format::D16 => (2, 1),
            Format::R32F | Format::D32 | Format::Rgba8Unorm | Format::Rgba8Srgb => (4, 1),
            Format::Rgba16F => (8, 1),
            Format::Rgba32F => (16, 1),
        }
    }

    pub fn is_depth(self) -> bool {
        matches!(self, Format::D16 | Format::D32)
    }
}

impl Format {
    pub const ALL: [Format; 11] = [
        Format::Rgba8Unorm,
        Format::Rgba8Srgb,
        Format::Bc7Unorm,
        Format::Bc7Srgb,
        Format::Rgba16F,
        Format::Rgba32F,
        Format::R8Unorm,
        Format::R16F,
        Format::R32F,
        Format::D16,
        Format::D32,
    ];
}

/// A set of formats: those a device can do something with (DeviceLimits).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Formats(u16);

impl Formats {
    pub const ALL: Formats = Formats(u16::MAX);
    pub const NONE: Formats = Formats(0);

    pub fn of(formats: impl IntoIterator<Item = Format>) -> Formats {
        Formats(formats.into_iter().fold(0, |bits, f| bits | 1 << f as u16))
    }

    pub fn contains(self, format: Format) -> bool {
        self.0 & (1 << format as u16) != 0
    }
}

/// What an image is made for: the union of its accesses, and of the uploads and readbacks
/// around the passes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Usage(u8);

impl Usage {
    pub const COLOUR_TARGET: Usage = Usage(1);
    pub const DEPTH_TARGET: Usage = Usage(2);
    pub const SAMPLED: Usage = Usage(4);
    pub const STORAGE: Usage = Usage(8);
    pub const TRANSFER_SRC: Usage = Usage(16);
    pub const TRANSFER_DST: Usage = Usage(32);

    pub fn contains(self, other: Usage) -> bool {
        self.0 & other.0 == other.0
    }

    /// The names of the usages it holds, for `blinn plan`.
    pub fn names(self) -> Vec<&'static str> {
        [
            (Usage::COLOUR_TARGET, "colour target"),
            (Usage::DEPTH_TARGET, "depth target"),
            (Usage::SAMPLED, "sampled"),
            (Usage::STORAGE, "storage"),
            (Usage::TRANSFER_SRC, "transfer source"),
            (Usage::TRANSFER_DST, "transfer destination"),
        ]
        .into_iter()
        .filter(|(u, _)| self.contains(*u))
        .map(|(_, name)| name)
        .collect()
    }
}

impl std::ops::BitOr for Usage {
    type Output = Usage;

    fn bitor(self, other: Usage) -> Usage {
        Usage(self.0 | other.0)
    }
}

impl std::ops::BitOrAssign for Usage {
    fn bitor_assign(&mut self, other: Usage) {
        self.0 |= other.0;
    }
}

/// The layout of an image's texels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Flat,
    /// Six square faces.
    Cube,
    /// A 3D image `depth` slices deep.
    Volume {
        depth: u32,
    },
}

/// What one image of a resource is. The renderer makes it as this says, and a test checks
/// that it did.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageSpec {
    pub name: String,
    pub format: Format,
    pub width: u32,
    pub height: u32,
    pub shape: Shape,
    pub levels: u32,
    pub usage: Usage,
    /// Its contents come from the host before the passes run (TRANSFER_DST).
    pub uploaded: bool,
}

impl ImageSpec {
    /// An image of one level, its usage left to the plan's accesses.
    pub fn new(name: impl Into<String>, format: Format, (width, height): (u32, u32), shape: Shape) -> ImageSpec {
        ImageSpec {
            name: name.into(),
            format,
            width,
            height,
            shape,
            levels: 1,
            usage: Usage::default(),
            uploaded: false,
        }
    }

    pub fn with_levels(self, levels: u32) -> ImageSpec {
        ImageSpec { levels, ..self }
    }

    pub fn uploaded(self) -> ImageSpec {
        ImageSpec { uploaded: true, ..self }
    }

    /// Layers: six for a cube, one otherwise.
    pub fn layers(&self) -> u32 {
        if self.shape == Shape::Cube {
            6
        } else {
            1
        }
    }

    /// Bytes of every level and layer.
    pub fn bytes(&self) -> u64 {
        let (block_bytes, side) = self.format.block();
        let depth = match self.shape {
            Shape::Volume { depth } => depth,
            _ => 1,
        };
        (0..self.levels)
            .map(|l| {
                let [w, h, d] = [self.width, self.height, depth].map(|n| u64::from((n >> l).max(1)));
                w.div_ceil(u64::from(side)) * h.div_ceil(u64::from(side)) * d * block_bytes
            })
            .sum::<u64>()
            * u64::from(self.layers())
    }
}

/// The levels of a full mip chain of a `width` x `height` image (down to 1x1).
pub fn full_chain(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// Every image resource of a plan with its images' specs, in the order the rules declared
/// them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ResourceTable {
    entries: Vec<(Resource, Vec<ImageSpec>)>,
}

impl ResourceTable {
    /// Declares `resource`'s images; a resource declared twice keeps its first declaration
    /// (the forward pass and the AO pre-pass both draw into the one depth buffer).
    pub fn declare(&mut self, resource: Resource, images: Vec<ImageSpec>) {
        if !self.entries.iter().any(|(r, _)| *r == resource) {
            self.entries.push((resource, images));
        }
    }

    pub fn images(&self, resource: Resource) -> &[ImageSpec] {
        self.entries.iter().find(|(r, _)| *r == resource).map_or(&[], |(_, images)| images)
    }

    pub fn iter(&self) -> impl Iterator<Item = (Resource, &[ImageSpec])> {
        self.entries.iter().map(|(r, images)| (*r, images.as_slice()))
    }

    /// Keeps the resources `used` says, and gives each image the union of `accesses` to it,
    /// a transfer destination for uploads, and a transfer source for every image: a capture
    /// reads back whatever a pass writes, and the frame is read back.
    pub fn finish(&mut self, used: impl Fn(Resource) -> bool, accesses: &[Use]) {
        self.entries.retain(|(r, _)| used(*r));
        for (resource, images) in &mut self.entries {
            let mut usage = Usage::TRANSFER_SRC;
            for u in accesses.iter().filter(|u| u.resource == *resource) {
                usage |= u.access.usage();
            }
            for image in images.iter_mut() {
                image.usage = usage | if image.uploaded { Usage::TRANSFER_DST } else { Usage::default() };
            }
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

    /// What an image needs to be made with for this access.
    pub fn usage(self) -> Usage {
        match self {
            Access::ColourTarget { .. } => Usage::COLOUR_TARGET,
            Access::DepthTarget { .. } => Usage::DEPTH_TARGET,
            Access::SampledFragment
            | Access::SampledGraphics
            | Access::SampledTessellation
            | Access::SampledCompute => Usage::SAMPLED,
            Access::StorageWrite | Access::StorageReadWrite => Usage::STORAGE,
            Access::MipBlits => Usage::TRANSFER_SRC | Usage::TRANSFER_DST,
            Access::BufferRead => Usage::default(),
        }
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
            Use::levels(Resource::named("environment cube"), Access::StorageWrite, Levels::BASE).describe(),
            "environment cube (level 0)"
        );
        assert_eq!(Use::new(Resource::DEPTH, Access::DepthTarget { keep: false }).describe(), "depth");
    }

    #[test]
    fn an_images_bytes_count_every_level_layer_and_block() {
        let cube = ImageSpec::new("c", Format::Rgba16F, (4, 4), Shape::Cube).with_levels(3);
        assert_eq!(cube.bytes(), (16 + 4 + 1) * 8 * 6);
        let bc7 = ImageSpec::new("b", Format::Bc7Srgb, (10, 6), Shape::Flat);
        assert_eq!(bc7.bytes(), 3 * 2 * 16);
        let volume = ImageSpec::new("v", Format::R8Unorm, (4, 2), Shape::Volume { depth: 3 });
        assert_eq!(volume.bytes(), 24);
        assert_eq!((full_chain(1, 1), full_chain(512, 3)), (1, 10));
    }

    #[test]
    fn an_images_usage_is_the_union_of_its_accesses_uploads_and_readback() {
        let r = Resource::named("r");
        let mut table = ResourceTable::default();
        table.declare(r, vec![ImageSpec::new("r", Format::Rgba16F, (2, 2), Shape::Flat).uploaded()]);
        table.declare(Resource::DEPTH, vec![ImageSpec::new("d", Format::D32, (2, 2), Shape::Flat)]);
        table.declare(r, Vec::new());
        let uses = [Use::new(r, Access::SampledFragment), Use::new(r, Access::MipBlits)];
        table.finish(|res| res == r, &uses);
        assert_eq!(table.iter().count(), 1, "an unused resource is dropped; a second declaration is not");
        let usage = table.images(r)[0].usage;
        assert_eq!(usage.names(), ["sampled", "transfer source", "transfer destination"]);
    }
}
