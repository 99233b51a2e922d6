//! Two frames in flight: each slot has its command buffer, its fence, the semaphore its
//! swapchain image is acquired with, its timestamps and its frame-constant slot in the
//! scene's uniform buffer, so the CPU records frame N+1 while the GPU draws frame N. A frame
//! records the renderer's passes into the HDR target, blits it into the swapchain image
//! (the blit encodes sRGB as `blinn render`'s PNG does), and for a screenshot copies the
//! image it presents to a host buffer.

use super::swapchain::Swapchain;
use crate::error::{Result, VkContext};
use crate::gpu::barriers::{BarrierBatch, ExternalUse};
use crate::gpu::queries::Timestamps;
use crate::gpu::ImageUse;
use crate::gpu::{Buffer, Context};
use crate::renderer::Renderer;
use ash::vk;

pub const FRAMES_IN_FLIGHT: usize = 2;

struct Slot {
    cmd: vk::CommandBuffer,
    fence: vk::Fence,
    acquired: vk::Semaphore,
    timestamps: Option<Timestamps>,
    /// A submission used this slot and has not been waited for.
    in_flight: bool,
}

/// The pixels of the last presented frame (8-bit sRGB RGBA, top row first).
pub struct Screenshot {
    pub width: u32,
    pub height: u32,
    pub rgba8: Vec<u8>,
}

pub struct Presenter {
    ctx: Context,
    pool: vk::CommandPool,
    slots: Vec<Slot>,
    /// Signalled when a swapchain image's frame is drawn, one per image.
    rendered: Vec<vk::Semaphore>,
    next: usize,
    /// GPU time of the last frame whose slot was waited for, from its timestamps.
    pub last_gpu_ms: Option<f64>,
    screenshot: Option<(Buffer, vk::Extent2D, vk::Format, usize)>,
}

fn semaphore(ctx: &Context, name: &str) -> Result<vk::Semaphore> {
    // SAFETY: valid device and create info.
    let s =
        unsafe { ctx.device().create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }.vk("vkCreateSemaphore")?;
    ctx.set_name(s, name);
    Ok(s)
}

impl Presenter {
    pub fn new(ctx: &Context, swapchain: &Swapchain, passes: u32) -> Result<Presenter> {
        let device = ctx.device();
        let (_, family) = ctx.queue();
        let info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: valid device and create info (and below).
        let pool = unsafe { device.create_command_pool(&info, None) }.vk("vkCreateCommandPool")?;
        let alloc = vk::CommandBufferAllocateInfo::default()
            .command_pool(pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(FRAMES_IN_FLIGHT as u32);
        let cmds = unsafe { device.allocate_command_buffers(&alloc) }.vk("vkAllocateCommandBuffers")?;
        let mut slots = Vec::new();
        for (i, cmd) in cmds.into_iter().enumerate() {
            ctx.set_name(cmd, &format!("viewer frame slot {i}"));
            let fence = unsafe { device.create_fence(&vk::FenceCreateInfo::default(), None) }.vk("vkCreateFence")?;
            slots.push(Slot {
                cmd,
                fence,
                acquired: semaphore(ctx, &format!("image acquired {i}"))?,
                timestamps: Timestamps::new(ctx, passes + 1)?,
                in_flight: false,
            });
        }
        let mut presenter = Presenter {
            ctx: ctx.clone(),
            pool,
            slots,
            rendered: Vec::new(),
            next: 0,
            last_gpu_ms: None,
            screenshot: None,
        };
        presenter.swapchain_changed(swapchain)?;
        Ok(presenter)
    }

    /// After the swapchain was (re)created: one `rendered` semaphore per image.
    pub fn swapchain_changed(&mut self, swapchain: &Swapchain) -> Result<()> {
        self.wait_all()?;
        for s in self.rendered.drain(..) {
            // SAFETY: idle device: no submission or present waits on it any more.
            unsafe { self.ctx.device().destroy_semaphore(s, None) };
        }
        for i in 0..swapchain.images.len() {
            self.rendered.push(semaphore(&self.ctx, &format!("frame rendered, image {i}"))?);
        }
        Ok(())
    }

    /// Timestamps sized for a new renderer's passes.
    pub fn renderer_changed(&mut self, passes: u32) -> Result<()> {
        self.wait_all()?;
        for slot in &mut self.slots {
            slot.timestamps = Timestamps::new(&self.ctx, passes + 1)?;
        }
        Ok(())
    }

    /// Waits for every frame in flight.
    pub fn wait_all(&mut self) -> Result<()> {
        for i in 0..self.slots.len() {
            self.wait_slot(i)?;
        }
        Ok(())
    }

    fn wait_slot(&mut self, i: usize) -> Result<()> {
        let slot = &mut self.slots[i];
        if !slot.in_flight {
            return Ok(());
        }
        // SAFETY: the fence was submitted with this slot's last frame.
        unsafe { self.ctx.device().wait_for_fences(&[slot.fence], true, u64::MAX) }.vk("vkWaitForFences")?;
        unsafe { self.ctx.device().reset_fences(&[slot.fence]) }.vk("vkResetFences")?;
        slot.in_flight = false;
        if let Some(ts) = &slot.timestamps {
            self.last_gpu_ms = Some(ts.read_ms()?.iter().map(|(_, ms)| ms).sum());
        }
        Ok(())
    }

    /// The slot the next frame uses, once its previous frame has finished: the caller may
    /// then write that slot's frame constants.
    pub fn begin(&mut self) -> Result<u32> {
        let i = self.next;
        self.wait_slot(i)?;
        Ok(i as u32)
    }

    /// Draws and presents one frame in slot `slot`; false when the swapchain is out of date
    /// (recreate it and try again). With `screenshot`, the presented image is kept.
    pub fn draw(
        &mut self,
        slot: u32,
        renderer: &mut Renderer,
        swapchain: &Swapchain,
        screenshot: bool,
    ) -> Result<bool> {
        let i = slot as usize;
        let Some((index, suboptimal)) = swapchain.acquire(self.slots[i].acquired)? else {
            return Ok(false);
        };
        let ctx = self.ctx.clone();
        let device = ctx.device();
        let cmd = self.slots[i].cmd;
        // SAFETY: the slot's previous submission has completed (begin), so its command
        // buffer may be reset and recorded.
        unsafe {
            device.reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty()).vk("vkResetCommandBuffer")?;
            device
                .begin_command_buffer(
                    cmd,
                    &vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT),
                )
                .vk("vkBeginCommandBuffer")?;
        }
        if let Some(ts) = self.slots[i].timestamps.as_mut() {
            ts.reset(cmd);
        }
        renderer.record_frame(cmd, slot, self.slots[i].timestamps.as_mut());
        let image = swapchain.images[index as usize];
        self.record_blit(cmd, renderer, image, swapchain.extent);
        if screenshot {
            self.record_screenshot(cmd, image, swapchain)?;
        }
        // The image is a blit destination after the blit (or the screenshot's copy).
        let mut to_present = BarrierBatch::default();
        to_present.external(image, swapchain_range(), BLIT_DESTINATION, PRESENTED);
        to_present.record(&ctx, cmd);
        // SAFETY: recording into the slot's command buffer, begun above.
        unsafe { device.end_command_buffer(cmd).vk("vkEndCommandBuffer")? };
        let waits = [vk::SemaphoreSubmitInfo::default()
            .semaphore(self.slots[i].acquired)
            .stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)];
        let signals = [vk::SemaphoreSubmitInfo::default()
            .semaphore(self.rendered[index as usize])
            .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
        let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
        let submit = [vk::SubmitInfo2::default()
            .wait_semaphore_infos(&waits)
            .command_buffer_infos(&cmds)
            .signal_semaphore_infos(&signals)];
        let (queue, _) = ctx.queue();
        // SAFETY: one thread uses the queue; every object outlives the fence wait.
        unsafe { ctx.cmds().queue_submit2(queue, &submit, self.slots[i].fence) }.vk("vkQueueSubmit2")?;
        self.slots[i].in_flight = true;
        self.next = (i + 1) % self.slots.len();
        let current = swapchain.present(index, self.rendered[index as usize])?;
        Ok(current && !suboptimal)
    }

    /// HDR target to swapchain image, same size: a nearest blit, which converts to sRGB.
    fn record_blit(&self, cmd: vk::CommandBuffer, renderer: &Renderer, image: vk::Image, extent: vk::Extent2D) {
        let color = renderer.color_image();
        let mut batch = BarrierBatch::default();
        batch.use_image(color, ImageUse::TransferSrc, false);
        batch.external(image, swapchain_range(), ACQUIRED, BLIT_DESTINATION);
        batch.record(&self.ctx, cmd);
        let src = color.extent();
        let corner = |e: vk::Extent2D| vk::Offset3D { x: e.width as i32, y: e.height as i32, z: 1 };
        let layers = vk::ImageSubresourceLayers::default().aspect_mask(vk::ImageAspectFlags::COLOR).layer_count(1);
        let region = [vk::ImageBlit2::default()
            .src_subresource(layers)
            .src_offsets([vk::Offset3D::default(), corner(src)])
            .dst_subresource(layers)
            .dst_offsets([vk::Offset3D::default(), corner(extent)])];
        let blit = vk::BlitImageInfo2::default()
            .src_image(color.raw())
            .src_image_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)
            .dst_image(image)
            .dst_image_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
            .regions(&region)
            .filter(vk::Filter::NEAREST);
        // SAFETY: recording; both images are in the layouts named.
        unsafe { self.ctx.cmds().blit_image2(cmd, &blit) };
    }

    /// Copies the swapchain image (after the blit) to a host buffer, back in TRANSFER_DST.
    fn record_screenshot(&mut self, cmd: vk::CommandBuffer, image: vk::Image, swapchain: &Swapchain) -> Result<()> {
        let extent = swapchain.extent;
        let bytes = u64::from(extent.width) * u64::from(extent.height) * 4;
        let buffer = Buffer::new(
            &self.ctx,
            "screenshot",
            bytes,
            vk::BufferUsageFlags::TRANSFER_DST,
            gpu_allocator::MemoryLocation::GpuToCpu,
        )?;
        let mut to_src = BarrierBatch::default();
        to_src.external(image, swapchain_range(), BLIT_DESTINATION, COPY_SOURCE);
        // After the copy: the buffer to the host, the image back to what the present expects.
        let mut back = BarrierBatch::default();
        back.transfer_to_host();
        back.external(image, swapchain_range(), COPY_SOURCE, BLIT_DESTINATION);
        let region = [vk::BufferImageCopy::default()
            .image_subresource(
                vk::ImageSubresourceLayers::default().aspect_mask(vk::ImageAspectFlags::COLOR).layer_count(1),
            )
            .image_extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 })];
        to_src.record(&self.ctx, cmd);
        // SAFETY: recording; the barrier put the image in the layout the copy names.
        unsafe {
            self.ctx.device().cmd_copy_image_to_buffer(
                cmd,
                image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer.raw(),
                &region,
            )
        };
        back.record(&self.ctx, cmd);
        self.screenshot = Some((buffer, extent, swapchain.format, self.next));
        Ok(())
    }

    /// The screenshot taken by the last `draw(.., true)`, once its frame has finished.
    pub fn take_screenshot(&mut self) -> Result<Option<Screenshot>> {
        let Some((buffer, extent, format, slot)) = self.screenshot.take() else { return Ok(None) };
        self.wait_slot(slot)?;
        let mut rgba8 = buffer.read_bytes()?.to_vec();
        if format == vk::Format::B8G8R8A8_SRGB {
            for px in rgba8.chunks_exact_mut(4) {
                px.swap(0, 2);
            }
        }
        Ok(Some(Screenshot { width: extent.width, height: extent.height, rgba8 }))
    }
}

/// A swapchain image's uses: acquired (contents undefined; chained to the acquire
/// semaphore's wait, which is at the transfer stage), blitted into, copied from for a
/// screenshot, presented.
const ACQUIRED: ExternalUse = ExternalUse {
    layout: vk::ImageLayout::UNDEFINED,
    stages: vk::PipelineStageFlags2::ALL_TRANSFER,
    access: vk::AccessFlags2::NONE,
};
const BLIT_DESTINATION: ExternalUse = ExternalUse {
    layout: vk::ImageLayout::TRANSFER_DST_OPTIMAL,
    stages: vk::PipelineStageFlags2::ALL_TRANSFER,
    access: vk::AccessFlags2::TRANSFER_WRITE,
};
const COPY_SOURCE: ExternalUse = ExternalUse {
    layout: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
    stages: vk::PipelineStageFlags2::ALL_TRANSFER,
    access: vk::AccessFlags2::TRANSFER_READ,
};
const PRESENTED: ExternalUse = ExternalUse {
    layout: vk::ImageLayout::PRESENT_SRC_KHR,
    stages: vk::PipelineStageFlags2::NONE,
    access: vk::AccessFlags2::NONE,
};

fn swapchain_range() -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange::default().aspect_mask(vk::ImageAspectFlags::COLOR).level_count(1).layer_count(1)
}

impl Drop for Presenter {
    fn drop(&mut self) {
        let _ = self.wait_all();
        let device = self.ctx.device();
        // SAFETY: every submission of ours has completed.
        unsafe {
            for slot in &self.slots {
                device.destroy_fence(slot.fence, None);
                device.destroy_semaphore(slot.acquired, None);
            }
            for s in &self.rendered {
                device.destroy_semaphore(*s, None);
            }
            device.destroy_command_pool(self.pool, None);
        }
    }
}
