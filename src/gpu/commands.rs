//! The Vulkan 1.3 commands blinn records, called through the core entry points on a 1.3
//! device and through the extensions they were promoted from on a 1.2 device that has them
//! (device_select::PROMOTED_EXTENSIONS). The two are the same commands with the same
//! structures; only the function pointers differ. A 1.2 device is what RenderDoc presents
//! on lavapipe, so this is what lets `renderdoccmd capture` run blinn there.

use ash::{ext, khr, vk};

pub enum Commands {
    Core(Box<ash::Device>),
    Promoted(Box<Promoted>),
}

/// The extension tables of a 1.2 device.
pub struct Promoted {
    dynamic_rendering: khr::dynamic_rendering::Device,
    synchronization2: khr::synchronization2::Device,
    dynamic_state: ext::extended_dynamic_state::Device,
    copy2: khr::copy_commands2::Device,
}

// Every method's obligations are those of the ash::Device method of the same name.
impl Commands {
    pub fn new(instance: &ash::Instance, device: &ash::Device, core: bool) -> Commands {
        if core {
            return Commands::Core(Box::new(device.clone()));
        }
        Commands::Promoted(Box::new(Promoted {
            dynamic_rendering: khr::dynamic_rendering::Device::new(instance, device),
            synchronization2: khr::synchronization2::Device::new(instance, device),
            dynamic_state: ext::extended_dynamic_state::Device::new(instance, device),
            copy2: khr::copy_commands2::Device::new(instance, device),
        }))
    }

    /// # Safety
    /// As vkCmdBeginRendering.
    pub unsafe fn begin_rendering(&self, cmd: vk::CommandBuffer, info: &vk::RenderingInfo) {
        match self {
            Commands::Core(d) => d.cmd_begin_rendering(cmd, info),
            Commands::Promoted(p) => p.dynamic_rendering.cmd_begin_rendering(cmd, info),
        }
    }

    /// # Safety
    /// As vkCmdEndRendering.
    pub unsafe fn end_rendering(&self, cmd: vk::CommandBuffer) {
        match self {
            Commands::Core(d) => d.cmd_end_rendering(cmd),
            Commands::Promoted(p) => p.dynamic_rendering.cmd_end_rendering(cmd),
        }
    }

    /// # Safety
    /// As vkCmdPipelineBarrier2.
    pub unsafe fn pipeline_barrier2(&self, cmd: vk::CommandBuffer, info: &vk::DependencyInfo) {
        match self {
            Commands::Core(d) => d.cmd_pipeline_barrier2(cmd, info),
            Commands::Promoted(p) => p.synchronization2.cmd_pipeline_barrier2(cmd, info),
        }
    }

    /// # Safety
    /// As vkCmdWriteTimestamp2.
    pub unsafe fn write_timestamp2(
        &self,
        cmd: vk::CommandBuffer,
        stage: vk::PipelineStageFlags2,
        pool: vk::QueryPool,
        query: u32,
    ) {
        match self {
            Commands::Core(d) => d.cmd_write_timestamp2(cmd, stage, pool, query),
            Commands::Promoted(p) => p.synchronization2.cmd_write_timestamp2(cmd, stage, pool, query),
        }
    }

    /// # Safety
    /// As vkQueueSubmit2.
    pub unsafe fn queue_submit2(
        &self,
        queue: vk::Queue,
        submits: &[vk::SubmitInfo2],
        fence: vk::Fence,
    ) -> ash::prelude::VkResult<()> {
        match self {
            Commands::Core(d) => d.queue_submit2(queue, submits, fence),
            Commands::Promoted(p) => p.synchronization2.queue_submit2(queue, submits, fence),
        }
    }

    /// # Safety
    /// As vkCmdSetCullMode.
    pub unsafe fn set_cull_mode(&self, cmd: vk::CommandBuffer, mode: vk::CullModeFlags) {
        match self {
            Commands::Core(d) => d.cmd_set_cull_mode(cmd, mode),
            Commands::Promoted(p) => p.dynamic_state.cmd_set_cull_mode(cmd, mode),
        }
    }

    /// # Safety
    /// As vkCmdSetFrontFace.
    pub unsafe fn set_front_face(&self, cmd: vk::CommandBuffer, face: vk::FrontFace) {
        match self {
            Commands::Core(d) => d.cmd_set_front_face(cmd, face),
            Commands::Promoted(p) => p.dynamic_state.cmd_set_front_face(cmd, face),
        }
    }

    /// # Safety
    /// As vkCmdBlitImage2.
    pub unsafe fn blit_image2(&self, cmd: vk::CommandBuffer, info: &vk::BlitImageInfo2) {
        match self {
            Commands::Core(d) => d.cmd_blit_image2(cmd, info),
            Commands::Promoted(p) => p.copy2.cmd_blit_image2(cmd, info),
        }
    }
}
