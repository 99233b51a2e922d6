//! Buffers: RAII over a vk::Buffer and its named allocation, with staging upload.

use super::context::Context;
use super::deferred::Retired;
use crate::error::{Error, Result, VkContext};
use ash::vk;
use gpu_allocator::vulkan::Allocation;
use gpu_allocator::MemoryLocation;

pub struct Buffer {
    ctx: Context,
    raw: vk::Buffer,
    allocation: Option<Allocation>,
    size: u64,
    name: String,
}

impl Buffer {
    pub fn new(
        ctx: &Context,
        name: &str,
        size: u64,
        usage: vk::BufferUsageFlags,
        location: MemoryLocation,
    ) -> Result<Buffer> {
        let device = ctx.device();
        let info =
            vk::BufferCreateInfo::default().size(size.max(4)).usage(usage).sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid device and create info.
        let raw = unsafe { device.create_buffer(&info, None) }.vk("vkCreateBuffer")?;
        // SAFETY: buffer just created on this device.
        let requirements = unsafe { device.get_buffer_memory_requirements(raw) };
        let allocation = match ctx.allocate(name, requirements, location, true) {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: never used.
                unsafe { device.destroy_buffer(raw, None) };
                return Err(e);
            }
        };
        let buffer = Buffer { ctx: ctx.clone(), raw, allocation: Some(allocation), size, name: name.to_string() };
        // SAFETY: memory from the allocator, bound once at its offset.
        unsafe { device.bind_buffer_memory(raw, buffer.memory(), buffer.offset()) }.vk("vkBindBufferMemory")?;
        ctx.set_name(raw, name);
        Ok(buffer)
    }

    /// A device-local buffer filled through a staging buffer.
    pub fn upload(ctx: &Context, name: &str, data: &[u8], usage: vk::BufferUsageFlags) -> Result<Buffer> {
        let size = data.len() as u64;
        let buffer = Buffer::new(ctx, name, size, usage | vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuOnly)?;
        if data.is_empty() {
            return Ok(buffer);
        }
        let mut staging = Buffer::new(
            ctx,
            &format!("{name} (staging)"),
            size,
            vk::BufferUsageFlags::TRANSFER_SRC,
            MemoryLocation::CpuToGpu,
        )?;
        staging.write_bytes(data)?;
        ctx.submit_and_wait(&format!("upload {name}"), |cmd| {
            let region = [vk::BufferCopy::default().size(size)];
            // SAFETY: both buffers are alive for the submission, which is waited on.
            unsafe { ctx.device().cmd_copy_buffer(cmd, staging.raw, buffer.raw, &region) };
            // Make the copy visible to whatever reads the buffer in later submissions.
            let mut batch = super::barriers::BarrierBatch::default();
            batch.transfer_to_shaders();
            batch.record(ctx, cmd);
            Ok(())
        })?;
        Ok(buffer)
    }

    pub fn raw(&self) -> vk::Buffer {
        self.raw
    }

    pub fn size(&self) -> u64 {
        self.size
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    fn memory(&self) -> vk::DeviceMemory {
        // SAFETY: the allocation is only taken in Drop.
        self.allocation.as_ref().map(|a| unsafe { a.memory() }).unwrap_or_default()
    }

    fn offset(&self) -> u64 {
        self.allocation.as_ref().map(|a| a.offset()).unwrap_or(0)
    }

    /// Writes into a host-visible buffer.
    pub fn write_bytes(&mut self, data: &[u8]) -> Result<()> {
        self.write_bytes_at(0, data)
    }

    /// Writes into a host-visible buffer from byte `offset`.
    pub fn write_bytes_at(&mut self, offset: usize, data: &[u8]) -> Result<()> {
        let name = self.name.clone();
        let slice = self
            .allocation
            .as_mut()
            .and_then(|a| a.mapped_slice_mut())
            .ok_or_else(|| Error::Unsupported(format!("buffer '{name}' is not host visible")))?;
        if offset + data.len() > slice.len() {
            return Err(Error::Unsupported(format!(
                "{} bytes at {offset} do not fit buffer '{name}' of {}",
                data.len(),
                slice.len()
            )));
        }
        slice[offset..offset + data.len()].copy_from_slice(data);
        Ok(())
    }

    /// The contents of a host-visible buffer (after the GPU work writing it has completed).
    pub fn read_bytes(&self) -> Result<&[u8]> {
        self.allocation
            .as_ref()
            .and_then(|a| a.mapped_slice())
            .map(|s| &s[..self.size as usize])
            .ok_or_else(|| Error::Unsupported(format!("buffer '{}' is not host visible", self.name)))
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        if let Some(allocation) = self.allocation.take() {
            self.ctx.retire(Retired::Buffer(self.raw, allocation));
        }
    }
}
