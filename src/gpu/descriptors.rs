//! A descriptor set with its own layout and pool: whole uniform and storage buffers, and
//! arrays of combined image samplers or storage images.

use super::buffer::Buffer;
use super::context::Context;
use super::deferred::Retired;
use crate::error::{Result, VkContext};
use ash::vk;

/// How many equal slots a UNIFORM_BUFFER_DYNAMIC buffer holds (the frames in flight of
/// `blinn view`); each bind picks one by its dynamic offset.
pub const DYNAMIC_SLOTS: u64 = 2;

pub struct BufferBinding<'a> {
    pub binding: u32,
    pub kind: vk::DescriptorType,
    pub stages: vk::ShaderStageFlags,
    pub buffer: &'a Buffer,
    /// The bytes the descriptor sees from offset 0: vk::WHOLE_SIZE, or for a
    /// UNIFORM_BUFFER_DYNAMIC binding one slot, which each bind picks by its dynamic offset.
    pub range: vk::DeviceSize,
}

/// An array of sampled images, each with its sampler, in one binding; or, with `storage`,
/// of storage images (in GENERAL layout; the samplers are ignored).
pub struct SampledImagesBinding {
    pub binding: u32,
    pub stages: vk::ShaderStageFlags,
    /// (image view in SHADER_READ_ONLY_OPTIMAL, sampler); at least one.
    pub images: Vec<(vk::ImageView, vk::Sampler)>,
    pub storage: bool,
}

impl SampledImagesBinding {
    fn kind(&self) -> vk::DescriptorType {
        if self.storage {
            vk::DescriptorType::STORAGE_IMAGE
        } else {
            vk::DescriptorType::COMBINED_IMAGE_SAMPLER
        }
    }
}

pub struct DescriptorSet {
    ctx: Context,
    pub layout: vk::DescriptorSetLayout,
    pool: vk::DescriptorPool,
    pub set: vk::DescriptorSet,
}

impl DescriptorSet {
    pub fn new(
        ctx: &Context,
        name: &str,
        bindings: &[BufferBinding],
        images: &[SampledImagesBinding],
    ) -> Result<DescriptorSet> {
        let device = ctx.device();
        let mut layout_bindings: Vec<_> = bindings
            .iter()
            .map(|b| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(b.binding)
                    .descriptor_type(b.kind)
                    .descriptor_count(1)
                    .stage_flags(b.stages)
            })
            .collect();
        layout_bindings.extend(images.iter().map(|b| {
            vk::DescriptorSetLayoutBinding::default()
                .binding(b.binding)
                .descriptor_type(b.kind())
                .descriptor_count(b.images.len() as u32)
                .stage_flags(b.stages)
        }));
        let layout_info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&layout_bindings);
        // SAFETY: valid device; create infos point at locals.
        let layout =
            unsafe { device.create_descriptor_set_layout(&layout_info, None) }.vk("vkCreateDescriptorSetLayout")?;
        ctx.set_name(layout, &format!("{name} layout"));
        let mut sizes: Vec<_> =
            bindings.iter().map(|b| vk::DescriptorPoolSize { ty: b.kind, descriptor_count: 1 }).collect();
        sizes.extend(
            images.iter().map(|b| vk::DescriptorPoolSize { ty: b.kind(), descriptor_count: b.images.len() as u32 }),
        );
        let pool_info = vk::DescriptorPoolCreateInfo::default().max_sets(1).pool_sizes(&sizes);
        // SAFETY: as above.
        let pool = match unsafe { device.create_descriptor_pool(&pool_info, None) }.vk("vkCreateDescriptorPool") {
            Ok(p) => p,
            Err(e) => {
                ctx.retire(Retired::DescriptorSetLayout(layout));
                return Err(e);
            }
        };
        let mut this = DescriptorSet { ctx: ctx.clone(), layout, pool, set: vk::DescriptorSet::null() };
        ctx.set_name(pool, &format!("{name} pool"));
        let layouts = [layout];
        let alloc = vk::DescriptorSetAllocateInfo::default().descriptor_pool(pool).set_layouts(&layouts);
        // SAFETY: the pool has room for exactly this set.
        this.set = unsafe { device.allocate_descriptor_sets(&alloc) }.vk("vkAllocateDescriptorSets")?[0];
        ctx.set_name(this.set, name);
        let infos: Vec<[vk::DescriptorBufferInfo; 1]> = bindings
            .iter()
            .map(|b| [vk::DescriptorBufferInfo::default().buffer(b.buffer.raw()).offset(0).range(b.range)])
            .collect();
        let image_infos: Vec<Vec<vk::DescriptorImageInfo>> = images
            .iter()
            .map(|b| {
                b.images
                    .iter()
                    .map(|&(view, sampler)| {
                        let layout = if b.storage {
                            vk::ImageLayout::GENERAL
                        } else {
                            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL
                        };
                        vk::DescriptorImageInfo::default().image_view(view).sampler(sampler).image_layout(layout)
                    })
                    .collect()
            })
            .collect();
        let mut writes: Vec<_> = bindings
            .iter()
            .zip(&infos)
            .map(|(b, info)| {
                vk::WriteDescriptorSet::default()
                    .dst_set(this.set)
                    .dst_binding(b.binding)
                    .descriptor_type(b.kind)
                    .buffer_info(info)
            })
            .collect();
        writes.extend(images.iter().zip(&image_infos).filter(|(_, infos)| !infos.is_empty()).map(|(b, infos)| {
            vk::WriteDescriptorSet::default()
                .dst_set(this.set)
                .dst_binding(b.binding)
                .descriptor_type(b.kind())
                .image_info(infos)
        }));
        // SAFETY: the set and buffers are alive; no command buffer uses the set yet.
        unsafe { device.update_descriptor_sets(&writes, &[]) };
        Ok(this)
    }
}

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        self.ctx.retire(Retired::DescriptorPool(self.pool));
        self.ctx.retire(Retired::DescriptorSetLayout(self.layout));
    }
}
