//! Images: 2D, cube maps and 3D volumes; RAII over a vk::Image, its view and its named
//! allocation. The image remembers its last declared use, per mip level, so that barriers can
//! be derived (see barriers.rs).

use super::context::Context;
use super::deferred::Retired;
use super::image_use::ImageUse;
use crate::error::{Result, VkContext};
use ash::vk;
use gpu_allocator::vulkan::Allocation;
use gpu_allocator::MemoryLocation;
use std::cell::RefCell;

pub struct ImageDesc<'a> {
    pub name: &'a str,
    pub format: vk::Format,
    pub width: u32,
    pub height: u32,
    pub usage: vk::ImageUsageFlags,
    /// 1 for a plain image; `mip_count(width, height)` (`mip_count_3d` for a volume) for a
    /// full chain.
    pub mip_levels: u32,
    pub shape: ImageShape,
}

/// What kind of image: its type, layers and view.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageShape {
    /// One 2D layer.
    Flat,
    /// Six square layers in Vulkan's face order (+X, -X, +Y, -Y, +Z, -Z), viewed as a cube.
    Cube,
    /// A 3D image of this many slices (1 or more: a 1x1x1 volume is still 3D).
    Volume { depth: u32 },
}

/// Levels in a full mip chain down to 1x1.
pub fn mip_count(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// Levels in a full 3D mip chain down to 1x1x1.
pub fn mip_count_3d(width: u32, height: u32, depth: u32) -> u32 {
    mip_count(width.max(depth), height)
}

pub struct Image {
    ctx: Context,
    raw: vk::Image,
    view: vk::ImageView,
    allocation: Option<Allocation>,
    format: vk::Format,
    extent: vk::Extent2D,
    /// Slices of a volume; 1 otherwise.
    depth: u32,
    volume: bool,
    aspect: vk::ImageAspectFlags,
    mip_levels: u32,
    layers: u32,
    usage: vk::ImageUsageFlags,
    name: String,
    /// The last declared use of each mip level (every layer of a level shares it).
    last_use: RefCell<Vec<ImageUse>>,
}

impl Image {
    pub fn new(ctx: &Context, desc: &ImageDesc) -> Result<Image> {
        let device = ctx.device();
        let cube = desc.shape == ImageShape::Cube;
        let layers = if cube { 6 } else { 1 };
        let (image_type, depth) = match desc.shape {
            ImageShape::Volume { depth } => (vk::ImageType::TYPE_3D, depth.max(1)),
            ImageShape::Flat | ImageShape::Cube => (vk::ImageType::TYPE_2D, 1),
        };
        let flags = if cube { vk::ImageCreateFlags::CUBE_COMPATIBLE } else { vk::ImageCreateFlags::empty() };
        let info = vk::ImageCreateInfo::default()
            .flags(flags)
            .image_type(image_type)
            .format(desc.format)
            .extent(vk::Extent3D { width: desc.width, height: desc.height, depth })
            .mip_levels(desc.mip_levels.max(1))
            .array_layers(layers)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid device and create info.
        let raw = unsafe { device.create_image(&info, None) }.vk("vkCreateImage")?;
        // SAFETY: image just created on this device.
        let requirements = unsafe { device.get_image_memory_requirements(raw) };
        let allocation = match ctx.allocate(desc.name, requirements, MemoryLocation::GpuOnly, false) {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: never used.
                unsafe { device.destroy_image(raw, None) };
                return Err(e);
            }
        };
        // SAFETY: fresh allocation, bound once.
        let bound = unsafe { device.bind_image_memory(raw, allocation.memory(), allocation.offset()) };
        let aspect = aspect_of(desc.format);
        let mut image = Image {
            ctx: ctx.clone(),
            raw,
            view: vk::ImageView::null(),
            allocation: Some(allocation),
            format: desc.format,
            extent: vk::Extent2D { width: desc.width, height: desc.height },
            depth,
            volume: image_type == vk::ImageType::TYPE_3D,
            aspect,
            mip_levels: desc.mip_levels.max(1),
            layers,
            usage: desc.usage,
            name: desc.name.to_string(),
            last_use: RefCell::new(vec![ImageUse::Undefined; desc.mip_levels.max(1) as usize]),
        };
        bound.vk("vkBindImageMemory")?;
        let view_info = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(image.view_type())
            .format(desc.format)
            .subresource_range(image.full_range());
        // SAFETY: the image is bound to memory.
        image.view = unsafe { device.create_image_view(&view_info, None) }.vk("vkCreateImageView")?;
        ctx.set_name(raw, desc.name);
        ctx.set_name(image.view, &format!("{} view", desc.name));
        Ok(image)
    }

    /// What the image was made for.
    pub fn usage(&self) -> vk::ImageUsageFlags {
        self.usage
    }

    pub fn raw(&self) -> vk::Image {
        self.raw
    }

    pub fn view(&self) -> vk::ImageView {
        self.view
    }

    pub fn format(&self) -> vk::Format {
        self.format
    }

    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    /// Slices: the depth of a volume, 1 for 2D images and cubes.
    pub fn depth(&self) -> u32 {
        self.depth
    }

    pub fn is_volume(&self) -> bool {
        self.volume
    }

    /// Width, height and depth of mip level `level` (each halved, at least 1).
    pub fn level_extent(&self, level: u32) -> (u32, u32, u32) {
        let half = |v: u32| (v >> level).max(1);
        (half(self.extent.width), half(self.extent.height), half(self.depth))
    }

    fn view_type(&self) -> vk::ImageViewType {
        if self.volume {
            vk::ImageViewType::TYPE_3D
        } else if self.layers == 6 {
            vk::ImageViewType::CUBE
        } else {
            vk::ImageViewType::TYPE_2D
        }
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn aspect(&self) -> vk::ImageAspectFlags {
        self.aspect
    }

    pub fn full_range(&self) -> vk::ImageSubresourceRange {
        vk::ImageSubresourceRange::default()
            .aspect_mask(self.aspect)
            .level_count(self.mip_levels)
            .layer_count(self.layers)
    }

    /// 6 for a cube map, else 1.
    pub fn layers(&self) -> u32 {
        self.layers
    }

    pub fn mip_levels(&self) -> u32 {
        self.mip_levels
    }

    /// Whether every level of `levels` was last declared as `usage`.
    pub fn last_use_is(&self, levels: std::ops::Range<u32>, usage: ImageUse) -> bool {
        self.last_use.borrow()[levels.start as usize..levels.end as usize].iter().all(|u| *u == usage)
    }

    /// The last declared use of mip level `level`.
    pub fn last_use_of(&self, level: u32) -> ImageUse {
        self.last_use.borrow()[level as usize]
    }

    /// Only barriers.rs records uses, as it records the barriers that make them true.
    pub(super) fn set_last_use(&self, levels: std::ops::Range<u32>, next: ImageUse) {
        for level in &mut self.last_use.borrow_mut()[levels.start as usize..levels.end as usize] {
            *level = next;
        }
    }

    /// Bytes of device memory backing the image.
    pub fn memory_size(&self) -> u64 {
        self.allocation.as_ref().map(|a| a.size()).unwrap_or(0)
    }
}

fn aspect_of(format: vk::Format) -> vk::ImageAspectFlags {
    match format {
        vk::Format::D32_SFLOAT | vk::Format::D16_UNORM => vk::ImageAspectFlags::DEPTH,
        vk::Format::D24_UNORM_S8_UINT | vk::Format::D32_SFLOAT_S8_UINT => {
            vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
        }
        _ => vk::ImageAspectFlags::COLOR,
    }
}

/// An extra view of an image (one mip level, for a storage binding); destroyed with it or
/// before, through the context's deferred destruction.
pub struct LevelView {
    ctx: Context,
    pub raw: vk::ImageView,
}

impl Image {
    /// A view of one mip level over every layer (a cube view for a cube map, 3D for a volume).
    pub fn level_view(&self, level: u32) -> Result<LevelView> {
        let info = vk::ImageViewCreateInfo::default()
            .image(self.raw)
            .view_type(self.view_type())
            .format(self.format)
            .subresource_range(self.full_range().base_mip_level(level).level_count(1));
        // SAFETY: the image is alive and bound; the level exists (checked by validation).
        let raw = unsafe { self.ctx.device().create_image_view(&info, None) }.vk("vkCreateImageView")?;
        self.ctx.set_name(raw, &format!("{} level {level}", self.name));
        Ok(LevelView { ctx: self.ctx.clone(), raw })
    }
}

impl Drop for LevelView {
    fn drop(&mut self) {
        self.ctx.retire(Retired::ImageView(self.raw));
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        if self.view != vk::ImageView::null() {
            self.ctx.retire(Retired::ImageView(self.view));
        }
        if let Some(allocation) = self.allocation.take() {
            self.ctx.retire(Retired::Image(self.raw, allocation));
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn mip_count_reaches_one_by_one() {
        assert_eq!(super::mip_count(1, 1), 1);
        assert_eq!(super::mip_count(256, 256), 9);
        assert_eq!(super::mip_count(211, 211), 8);
        assert_eq!(super::mip_count(2048, 1), 12);
        assert_eq!(super::mip_count_3d(4, 4, 64), 7);
        assert_eq!(super::mip_count_3d(1, 1, 1), 1);
    }
}
