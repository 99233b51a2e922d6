//! Pipeline layouts and pipelines (graphics with dynamic rendering, and compute), with
//! specialization constants for feature variants.

use super::context::Context;
use super::deferred::Retired;
use super::shader::ShaderModule;
use crate::error::{Result, VkContext};
use ash::vk;

pub struct PipelineLayout {
    ctx: Context,
    pub raw: vk::PipelineLayout,
}

impl PipelineLayout {
    pub fn new(ctx: &Context, name: &str, sets: &[vk::DescriptorSetLayout], push_bytes: u32) -> Result<PipelineLayout> {
        let ranges = [vk::PushConstantRange::default()
            .stage_flags(vk::ShaderStageFlags::ALL_GRAPHICS | vk::ShaderStageFlags::COMPUTE)
            .size(push_bytes)];
        let mut info = vk::PipelineLayoutCreateInfo::default().set_layouts(sets);
        if push_bytes > 0 {
            info = info.push_constant_ranges(&ranges);
        }
        // SAFETY: valid device and layouts.
        let raw = unsafe { ctx.device().create_pipeline_layout(&info, None) }.vk("vkCreatePipelineLayout")?;
        ctx.set_name(raw, name);
        Ok(PipelineLayout { ctx: ctx.clone(), raw })
    }
}

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        self.ctx.retire(Retired::PipelineLayout(self.raw));
    }
}

pub struct Pipeline {
    ctx: Context,
    pub raw: vk::Pipeline,
    pub name: String,
    /// Graphics or compute: where it is bound.
    pub bind_point: vk::PipelineBindPoint,
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        self.ctx.retire(Retired::Pipeline(self.raw));
    }
}

/// 32-bit specialization constants, each given with its id (the shader's `constant_id`; the
/// ids themselves are defined above this module, in shader_interface.rs).
pub struct Specialization {
    entries: Vec<vk::SpecializationMapEntry>,
    data: Vec<u8>,
}

impl Specialization {
    /// None: every constant keeps the shader's default.
    pub fn none() -> Specialization {
        Specialization::from_pairs(&[])
    }

    /// (constant id, value) pairs, stored in the order given. An id given twice is a bug.
    pub fn from_pairs(pairs: &[(u32, u32)]) -> Specialization {
        for (i, (id, _)) in pairs.iter().enumerate() {
            assert!(pairs[..i].iter().all(|(other, _)| other != id), "specialization constant {id} given twice");
        }
        let entries = (0u32..)
            .zip(pairs)
            .map(|(i, &(constant_id, _))| vk::SpecializationMapEntry { constant_id, offset: i * 4, size: 4 })
            .collect();
        let values: Vec<u32> = pairs.iter().map(|&(_, value)| value).collect();
        Specialization { entries, data: bytemuck::cast_slice(&values).to_vec() }
    }

    /// (constant id, value) for every constant, in the order given.
    pub fn pairs(&self) -> Vec<(u32, u32)> {
        let values = self.data.chunks_exact(4).map(|b| u32::from_ne_bytes([b[0], b[1], b[2], b[3]]));
        self.entries.iter().map(|e| e.constant_id).zip(values).collect()
    }

    fn info(&self) -> vk::SpecializationInfo<'_> {
        vk::SpecializationInfo::default().map_entries(&self.entries).data(&self.data)
    }
}

/// How a graphics pipeline's fragments combine with its colour target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Blend {
    /// They replace it.
    Off,
    /// Alpha blending over it (transparent surfaces).
    Alpha,
    /// Added to it, colour and alpha (counting fragments).
    Add,
}

pub struct GraphicsDesc<'a> {
    pub name: &'a str,
    pub vertex: &'a ShaderModule,
    /// None for depth-only pipelines (shadow maps).
    pub fragment: Option<&'a ShaderModule>,
    /// Tessellation control and evaluation stages: the draws are patches of 3 vertices.
    pub tessellation: Option<(&'a ShaderModule, &'a ShaderModule)>,
    pub specialization: &'a Specialization,
    pub layout: &'a PipelineLayout,
    /// None: no colour attachment.
    pub color_format: Option<vk::Format>,
    pub depth_format: vk::Format,
    /// Constant and slope-scaled depth bias (vkCmdSetDepthBias units), or none.
    pub depth_bias: Option<(f32, f32)>,
    pub depth_compare: vk::CompareOp,
    /// How fragments combine with the target; blending ones write no depth.
    pub blend: Blend,
    /// Depth writes (where there is a depth attachment and no blending); false tests only.
    pub depth_write: bool,
}

impl Pipeline {
    pub fn graphics(ctx: &Context, desc: &GraphicsDesc) -> Result<Pipeline> {
        let spec = desc.specialization.info();
        let values = desc.specialization.pairs();
        let mut modules = vec![(vk::ShaderStageFlags::VERTEX, desc.vertex.for_pipeline(ctx, &values)?)];
        if let Some(fragment) = desc.fragment {
            modules.push((vk::ShaderStageFlags::FRAGMENT, fragment.for_pipeline(ctx, &values)?));
        }
        if let Some((control, evaluation)) = desc.tessellation {
            modules.push((vk::ShaderStageFlags::TESSELLATION_CONTROL, control.for_pipeline(ctx, &values)?));
            modules.push((vk::ShaderStageFlags::TESSELLATION_EVALUATION, evaluation.for_pipeline(ctx, &values)?));
        }
        // The constants are frozen into the modules; the specialization info still goes with
        // them for any that could not be (a 64-bit one), and an entry for an id a module no
        // longer has is ignored (Vulkan 1.3, VkSpecializationInfo).
        let stages: Vec<_> = modules
            .iter()
            .map(|(stage, module)| {
                vk::PipelineShaderStageCreateInfo::default()
                    .stage(*stage)
                    .module(module.raw)
                    .name(c"main")
                    .specialization_info(&spec)
            })
            .collect();
        // Vertices are pulled from storage buffers in the shader: no vertex input state.
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default();
        let topology = if desc.tessellation.is_some() {
            vk::PrimitiveTopology::PATCH_LIST
        } else {
            vk::PrimitiveTopology::TRIANGLE_LIST
        };
        let assembly = vk::PipelineInputAssemblyStateCreateInfo::default().topology(topology);
        let tessellation = vk::PipelineTessellationStateCreateInfo::default().patch_control_points(3);
        let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
        // Cull mode and front face are dynamic: they change per draw with the material's
        // double-sidedness and the sign of the transform's determinant.
        let mut raster =
            vk::PipelineRasterizationStateCreateInfo::default().polygon_mode(vk::PolygonMode::FILL).line_width(1.0);
        if let Some((constant, slope)) = desc.depth_bias {
            raster = raster.depth_bias_enable(true).depth_bias_constant_factor(constant).depth_bias_slope_factor(slope);
        }
        let multisample =
            vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(vk::SampleCountFlags::TYPE_1);
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(true)
            .depth_write_enable(desc.depth_write && desc.blend == Blend::Off)
            .depth_compare_op(desc.depth_compare);
        let mut attachment =
            vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA);
        let factors = match desc.blend {
            Blend::Off => None,
            // Colour: src * a + dst * (1 - a); coverage: a + dst_a * (1 - a).
            Blend::Alpha => Some((vk::BlendFactor::SRC_ALPHA, vk::BlendFactor::ONE_MINUS_SRC_ALPHA)),
            // Colour and alpha: src + dst.
            Blend::Add => Some((vk::BlendFactor::ONE, vk::BlendFactor::ONE)),
        };
        if let Some((src_colour, dst)) = factors {
            attachment = attachment
                .blend_enable(true)
                .src_color_blend_factor(src_colour)
                .dst_color_blend_factor(dst)
                .color_blend_op(vk::BlendOp::ADD)
                .src_alpha_blend_factor(vk::BlendFactor::ONE)
                .dst_alpha_blend_factor(dst)
                .alpha_blend_op(vk::BlendOp::ADD);
        }
        let attachments: Vec<_> = desc.color_format.map(|_| attachment).into_iter().collect();
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&attachments);
        let dynamic_states = [
            vk::DynamicState::VIEWPORT,
            vk::DynamicState::SCISSOR,
            vk::DynamicState::CULL_MODE,
            vk::DynamicState::FRONT_FACE,
        ];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let color_formats: Vec<vk::Format> = desc.color_format.into_iter().collect();
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(&color_formats)
            .depth_attachment_format(desc.depth_format);
        let mut info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(desc.layout.raw)
            .push_next(&mut rendering);
        if desc.tessellation.is_some() {
            info = info.tessellation_state(&tessellation);
        }
        // SAFETY: every pointer in `info` refers to locals alive for the call.
        let raw = unsafe { ctx.device().create_graphics_pipelines(ctx.pipeline_cache(), &[info], None) }
            .map_err(|(_, e)| e)
            .vk("vkCreateGraphicsPipelines")?[0];
        ctx.set_name(raw, desc.name);
        Ok(Pipeline { ctx: ctx.clone(), raw, name: desc.name.to_string(), bind_point: vk::PipelineBindPoint::GRAPHICS })
    }

    pub fn compute(
        ctx: &Context,
        name: &str,
        module: &ShaderModule,
        layout: &PipelineLayout,
        specialization: &Specialization,
    ) -> Result<Pipeline> {
        let spec = specialization.info();
        let module = module.for_pipeline(ctx, &specialization.pairs())?;
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(module.raw)
            .name(c"main")
            .specialization_info(&spec);
        let info = vk::ComputePipelineCreateInfo::default().stage(stage).layout(layout.raw);
        // SAFETY: as for graphics pipelines.
        let raw = unsafe { ctx.device().create_compute_pipelines(ctx.pipeline_cache(), &[info], None) }
            .map_err(|(_, e)| e)
            .vk("vkCreateComputePipelines")?[0];
        ctx.set_name(raw, name);
        Ok(Pipeline { ctx: ctx.clone(), raw, name: name.to_string(), bind_point: vk::PipelineBindPoint::COMPUTE })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_constant_is_stored_with_its_id_in_the_order_given() {
        let s = Specialization::from_pairs(&[(5, 7), (0, 1), (12, u32::MAX)]);
        let entries: Vec<_> = s.entries.iter().map(|e| (e.constant_id, e.offset, e.size)).collect();
        assert_eq!(entries, [(5, 0, 4), (0, 4, 4), (12, 8, 4)]);
        let values: &[u32] = bytemuck::cast_slice(&s.data);
        assert_eq!(values, [7, 1, u32::MAX]);
        assert!(Specialization::none().entries.is_empty() && Specialization::none().data.is_empty());
    }

    #[test]
    #[should_panic(expected = "specialization constant 3 given twice")]
    fn an_id_given_twice_is_refused() {
        Specialization::from_pairs(&[(3, 1), (4, 0), (3, 2)]);
    }
}
