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

impl BufferBinding<'_> {
    fn layout_binding(&self) -> vk::DescriptorSetLayoutBinding<'static> {
        vk::DescriptorSetLayoutBinding::default()
            .binding(self.binding)
            .descriptor_type(self.kind)
            .descriptor_count(1)
            .stage_flags(self.stages)
    }

    fn pool_size(&self) -> vk::DescriptorPoolSize {
        vk::DescriptorPoolSize { ty: self.kind, descriptor_count: 1 }
    }
}

impl SampledImagesBinding {
    fn kind(&self) -> vk::DescriptorType {
        if self.storage {
            vk::DescriptorType::STORAGE_IMAGE
        } else {
            vk::DescriptorType::COMBINED_IMAGE_SAMPLER
        }
    }

    fn layout_binding(&self) -> vk::DescriptorSetLayoutBinding<'static> {
        vk::DescriptorSetLayoutBinding::default()
            .binding(self.binding)
            .descriptor_type(self.kind())
            .descriptor_count(self.images.len() as u32)
            .stage_flags(self.stages)
    }

    fn pool_size(&self) -> vk::DescriptorPoolSize {
        vk::DescriptorPoolSize { ty: self.kind(), descriptor_count: self.images.len() as u32 }
    }

    fn image_infos(&self) -> Vec<vk::DescriptorImageInfo> {
        let layout = if self.storage { vk::ImageLayout::GENERAL } else { vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL };
        self.images
            .iter()
            .map(|&(view, sampler)| {
                vk::DescriptorImageInfo::default().image_view(view).sampler(sampler).image_layout(layout)
            })
            .collect()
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
        let layout = create_layout(ctx, name, bindings, images)?;
        let pool = match create_pool(ctx, bindings, images) {
            Ok(p) => p,
            Err(e) => {
                ctx.retire(Retired::DescriptorSetLayout(layout));
                return Err(e);
            }
        };
        // From here on, dropping `this` on an error frees the pool and the layout.
        let mut this = DescriptorSet { ctx: ctx.clone(), layout, pool, set: vk::DescriptorSet::null() };
        ctx.set_name(pool, &format!("{name} pool"));
        let layouts = [layout];
        let alloc = vk::DescriptorSetAllocateInfo::default().descriptor_pool(pool).set_layouts(&layouts);
        // SAFETY: the pool has room for exactly this set.
        this.set = unsafe { ctx.device().allocate_descriptor_sets(&alloc) }.vk("vkAllocateDescriptorSets")?[0];
        ctx.set_name(this.set, name);
        this.write(bindings, images);
        Ok(this)
    }

    /// Points every binding of the set at its buffer or images.
    fn write(&self, bindings: &[BufferBinding], images: &[SampledImagesBinding]) {
        let infos: Vec<[vk::DescriptorBufferInfo; 1]> = bindings
            .iter()
            .map(|b| [vk::DescriptorBufferInfo::default().buffer(b.buffer.raw()).offset(0).range(b.range)])
            .collect();
        let image_infos: Vec<Vec<vk::DescriptorImageInfo>> = images.iter().map(|b| b.image_infos()).collect();
        let mut writes: Vec<_> = bindings
            .iter()
            .zip(&infos)
            .map(|(b, info)| {
                vk::WriteDescriptorSet::default()
                    .dst_set(self.set)
                    .dst_binding(b.binding)
                    .descriptor_type(b.kind)
                    .buffer_info(info)
            })
            .collect();
        writes.extend(images.iter().zip(&image_infos).filter(|(_, infos)| !infos.is_empty()).map(|(b, infos)| {
            vk::WriteDescriptorSet::default()
                .dst_set(self.set)
                .dst_binding(b.binding)
                .descriptor_type(b.kind())
                .image_info(infos)
        }));
        // SAFETY: the set and buffers are alive; no command buffer uses the set yet.
        unsafe { self.ctx.device().update_descriptor_sets(&writes, &[]) };
    }
}

/// The set's layout: one binding per buffer, one array binding per image list.
fn create_layout(
    ctx: &Context,
    name: &str,
    bindings: &[BufferBinding],
    images: &[SampledImagesBinding],
) -> Result<vk::DescriptorSetLayout> {
    let layout_bindings: Vec<_> =
        bindings.iter().map(|b| b.layout_binding()).chain(images.iter().map(|b| b.layout_binding())).collect();
    let layout_info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&layout_bindings);
    // SAFETY: valid device; create infos point at locals.
    let layout =
        unsafe { ctx.device().create_descriptor_set_layout(&layout_info, None) }.vk("vkCreateDescriptorSetLayout")?;
    ctx.set_name(layout, &format!("{name} layout"));
    Ok(layout)
}

/// A pool with room for exactly one set of these bindings.
fn create_pool(
    ctx: &Context,
    bindings: &[BufferBinding],
    images: &[SampledImagesBinding],
) -> Result<vk::DescriptorPool> {
    let sizes: Vec<_> = bindings.iter().map(|b| b.pool_size()).chain(images.iter().map(|b| b.pool_size())).collect();
    let pool_info = vk::DescriptorPoolCreateInfo::default().max_sets(1).pool_sizes(&sizes);
    // SAFETY: valid device; the create info points at locals.
    unsafe { ctx.device().create_descriptor_pool(&pool_info, None) }.vk("vkCreateDescriptorPool")
}

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        self.ctx.retire(Retired::DescriptorPool(self.pool));
        self.ctx.retire(Retired::DescriptorSetLayout(self.layout));
    }
}
