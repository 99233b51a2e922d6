//! The window's surface and swapchain: an sRGB format (the HDR target is blitted into it, and
//! the blit encodes sRGB as `blinn render`'s PNG does), the present mode asked for or FIFO,
//! and recreation on resize or when the surface says the swapchain is out of date.

use crate::error::{Error, Result, VkContext};
use crate::gpu::Context;
use ash::{khr, vk};

crate::choice! {
    /// `--present-mode`: how frames reach the screen.
    pub enum PresentMode for "--present-mode", default Fifo {
        /// Vsync.
        Fifo = "fifo",
        Mailbox = "mailbox",
        Immediate = "immediate",
    }
}

impl PresentMode {
    fn vk(self) -> vk::PresentModeKHR {
        match self {
            PresentMode::Fifo => vk::PresentModeKHR::FIFO,
            PresentMode::Mailbox => vk::PresentModeKHR::MAILBOX,
            PresentMode::Immediate => vk::PresentModeKHR::IMMEDIATE,
        }
    }
}

pub struct Swapchain {
    ctx: Context,
    surface_fn: khr::surface::Instance,
    swapchain_fn: khr::swapchain::Device,
    pub surface: vk::SurfaceKHR,
    pub raw: vk::SwapchainKHR,
    pub images: Vec<vk::Image>,
    pub format: vk::Format,
    pub extent: vk::Extent2D,
    /// What was asked for, and what the surface gave (FIFO when the mode is missing).
    pub present_mode: vk::PresentModeKHR,
    wanted: PresentMode,
}

impl Swapchain {
    /// Takes ownership of `surface`.
    pub fn new(ctx: &Context, surface: vk::SurfaceKHR, size: (u32, u32), wanted: PresentMode) -> Result<Swapchain> {
        let surface_fn = khr::surface::Instance::new(ctx.entry(), ctx.instance());
        let swapchain_fn = khr::swapchain::Device::new(ctx.instance(), ctx.device());
        let (_, family) = ctx.queue();
        // SAFETY: valid physical device, family and surface.
        let supported =
            unsafe { surface_fn.get_physical_device_surface_support(ctx.physical_device(), family, surface) }
                .vk("vkGetPhysicalDeviceSurfaceSupportKHR")?;
        if !supported {
            // SAFETY: the surface is ours and unused.
            unsafe { surface_fn.destroy_surface(surface, None) };
            return Err(Error::Unsupported("the device's queue cannot present to this window".into()));
        }
        let mut swapchain = Swapchain {
            ctx: ctx.clone(),
            surface_fn,
            swapchain_fn,
            surface,
            raw: vk::SwapchainKHR::null(),
            images: Vec::new(),
            format: vk::Format::UNDEFINED,
            extent: vk::Extent2D::default(),
            present_mode: vk::PresentModeKHR::FIFO,
            wanted,
        };
        swapchain.recreate(size)?;
        Ok(swapchain)
    }

    /// (Re)creates the swapchain for a window of `size`; the caller has waited for the device
    /// to be idle. Returns false when the window has no area (minimised): nothing to draw.
    pub fn recreate(&mut self, size: (u32, u32)) -> Result<bool> {
        let pd = self.ctx.physical_device();
        // SAFETY: valid physical device and surface (every query below).
        let caps = unsafe { self.surface_fn.get_physical_device_surface_capabilities(pd, self.surface) }
            .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?;
        let extent = if caps.current_extent.width != u32::MAX {
            caps.current_extent
        } else {
            vk::Extent2D {
                width: size.0.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: size.1.clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        };
        if extent.width == 0 || extent.height == 0 {
            return Ok(false);
        }
        let formats = unsafe { self.surface_fn.get_physical_device_surface_formats(pd, self.surface) }
            .vk("vkGetPhysicalDeviceSurfaceFormatsKHR")?;
        let format = formats
            .iter()
            .find(|f| matches!(f.format, vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB))
            .copied()
            .ok_or_else(|| Error::Unsupported(format!("the window offers no 8-bit sRGB format: {formats:?}")))?;
        let modes = unsafe { self.surface_fn.get_physical_device_surface_present_modes(pd, self.surface) }
            .vk("vkGetPhysicalDeviceSurfacePresentModesKHR")?;
        let present_mode = if modes.contains(&self.wanted.vk()) { self.wanted.vk() } else { vk::PresentModeKHR::FIFO };
        let needed = vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC;
        if !caps.supported_usage_flags.contains(needed) {
            return Err(Error::Unsupported("the window's images cannot be blitted to and read back".into()));
        }
        let count = if caps.max_image_count == 0 {
            caps.min_image_count + 1
        } else {
            (caps.min_image_count + 1).min(caps.max_image_count)
        };
        let old = self.raw;
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(self.surface)
            .min_image_count(count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(needed)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(vk::CompositeAlphaFlagsKHR::OPAQUE)
            .present_mode(present_mode)
            .clipped(true)
            .old_swapchain(old);
        // SAFETY: valid create info; the old swapchain is retired by this call and destroyed
        // below, after the device went idle (the caller's duty).
        self.raw = unsafe { self.swapchain_fn.create_swapchain(&info, None) }.vk("vkCreateSwapchainKHR")?;
        if old != vk::SwapchainKHR::null() {
            unsafe { self.swapchain_fn.destroy_swapchain(old, None) };
        }
        self.images = unsafe { self.swapchain_fn.get_swapchain_images(self.raw) }.vk("vkGetSwapchainImagesKHR")?;
        for (i, image) in self.images.iter().enumerate() {
            self.ctx.set_name(*image, &format!("swapchain image {i}"));
        }
        self.format = format.format;
        self.extent = extent;
        self.present_mode = present_mode;
        Ok(true)
    }

    /// The next image, or None when the swapchain must be recreated first.
    pub fn acquire(&self, signal: vk::Semaphore) -> Result<Option<(u32, bool)>> {
        // SAFETY: valid swapchain and semaphore; the semaphore is unsignalled.
        match unsafe { self.swapchain_fn.acquire_next_image(self.raw, u64::MAX, signal, vk::Fence::null()) } {
            Ok((index, suboptimal)) => Ok(Some((index, suboptimal))),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(None),
            Err(e) => Err(Error::Vulkan { call: "vkAcquireNextImageKHR", result: e }),
        }
    }

    /// Presents `index` once `wait` is signalled; false when the swapchain must be recreated.
    pub fn present(&self, index: u32, wait: vk::Semaphore) -> Result<bool> {
        let swapchains = [self.raw];
        let indices = [index];
        let waits = [wait];
        let info =
            vk::PresentInfoKHR::default().wait_semaphores(&waits).swapchains(&swapchains).image_indices(&indices);
        let (queue, _) = self.ctx.queue();
        // SAFETY: the image was acquired and rendered; the queue is used from this thread only.
        match unsafe { self.swapchain_fn.queue_present(queue, &info) } {
            Ok(suboptimal) => Ok(!suboptimal),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(false),
            Err(e) => Err(Error::Vulkan { call: "vkQueuePresentKHR", result: e }),
        }
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        // SAFETY: the owner waited for the device to be idle before dropping us.
        unsafe {
            let _ = self.ctx.device().device_wait_idle();
            self.swapchain_fn.destroy_swapchain(self.raw, None);
            self.surface_fn.destroy_surface(self.surface, None);
        }
    }
}
