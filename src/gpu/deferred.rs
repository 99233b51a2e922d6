//! Deferred destruction: a handle dropped on the CPU may still be in use by submitted GPU work,
//! so it waits here, tagged with the last submission, until the timeline passes that value.

use ash::vk;
use gpu_allocator::vulkan::{Allocation, Allocator};

/// A Vulkan object whose destruction waits for the GPU.
pub enum Retired {
    Buffer(vk::Buffer, Allocation),
    Image(vk::Image, Allocation),
    ImageView(vk::ImageView),
    Pipeline(vk::Pipeline),
    PipelineLayout(vk::PipelineLayout),
    DescriptorSetLayout(vk::DescriptorSetLayout),
    DescriptorPool(vk::DescriptorPool),
    QueryPool(vk::QueryPool),
    Sampler(vk::Sampler),
}

#[derive(Default)]
pub struct DeferredQueue {
    pending: Vec<(u64, Retired)>,
}

impl DeferredQueue {
    pub fn push(&mut self, after_submission: u64, object: Retired) {
        self.pending.push((after_submission, object));
    }

    pub fn len(&self) -> usize {
        self.pending.len()
    }

    pub fn is_empty(&self) -> bool {
        self.pending.is_empty()
    }

    /// Destroys every object whose submission has completed (`completed` from the timeline).
    pub fn collect(&mut self, completed: u64, device: &ash::Device, allocator: &mut Allocator) {
        let (ready, waiting): (Vec<_>, Vec<_>) = self.pending.drain(..).partition(|(v, _)| *v <= completed);
        self.pending = waiting;
        for (_, object) in ready {
            destroy(object, device, allocator);
        }
    }
}

fn destroy(object: Retired, device: &ash::Device, allocator: &mut Allocator) {
    // SAFETY: the timeline says the GPU finished every submission that could use the object,
    // and the object is owned by this queue alone.
    unsafe {
        match object {
            Retired::Buffer(b, a) => {
                device.destroy_buffer(b, None);
                free(allocator, a);
            }
            Retired::Image(i, a) => {
                device.destroy_image(i, None);
                free(allocator, a);
            }
            Retired::ImageView(v) => device.destroy_image_view(v, None),
            Retired::Pipeline(p) => device.destroy_pipeline(p, None),
            Retired::PipelineLayout(l) => device.destroy_pipeline_layout(l, None),
            Retired::DescriptorSetLayout(l) => device.destroy_descriptor_set_layout(l, None),
            Retired::DescriptorPool(p) => device.destroy_descriptor_pool(p, None),
            Retired::QueryPool(q) => device.destroy_query_pool(q, None),
            Retired::Sampler(x) => device.destroy_sampler(x, None),
        }
    }
}

fn free(allocator: &mut Allocator, allocation: Allocation) {
    if let Err(e) = allocator.free(allocation) {
        eprintln!("blinn: freeing GPU memory failed: {e}");
    }
}
