//! Shader modules from the SPIR-V that build.rs compiled into the binary. A module is kept as
//! its words; each pipeline gets a Vulkan module of its own with its specialization constants
//! frozen in (gpu::specialize), made for the pipeline's creation and destroyed after it.

use super::context::Context;
use super::specialize::specialize;
use crate::error::{Error, Result, VkContext};
use ash::vk;

pub struct ShaderModule {
    name: String,
    words: Vec<u32>,
}

impl ShaderModule {
    pub fn new(name: &str, spirv: &[u8]) -> Result<ShaderModule> {
        let words = ash::util::read_spv(&mut std::io::Cursor::new(spirv))
            .map_err(|e| Error::Unsupported(format!("embedded SPIR-V for {name} is malformed: {e}")))?;
        Ok(ShaderModule { name: name.to_string(), words })
    }

    /// A Vulkan module of this shader for a pipeline with the constants `values` ((constant
    /// id, value)): specialized, unless BLINN_SPECIALIZE=off asks for the words as compiled
    /// (to measure what specializing saves, or to rule it out).
    pub fn for_pipeline(&self, ctx: &Context, values: &[(u32, u32)]) -> Result<PipelineModule> {
        let specialized = specialize_enabled().then(|| specialize(&self.words, values)).flatten();
        let words = specialized.as_deref().unwrap_or(&self.words);
        let info = vk::ShaderModuleCreateInfo::default().code(words);
        // SAFETY: SPIR-V words produced by glslang at build time, rewritten by
        // gpu::specialize into a module that is still valid.
        let raw = unsafe { ctx.device().create_shader_module(&info, None) }.vk("vkCreateShaderModule")?;
        ctx.set_name(raw, &self.name);
        Ok(PipelineModule { ctx: ctx.clone(), raw })
    }
}

fn specialize_enabled() -> bool {
    !std::env::var("BLINN_SPECIALIZE").is_ok_and(|v| v == "off" || v == "0")
}

/// A Vulkan shader module that lives while its pipeline is created: a pipeline does not need
/// its modules once made.
pub struct PipelineModule {
    ctx: Context,
    pub raw: vk::ShaderModule,
}

impl Drop for PipelineModule {
    fn drop(&mut self) {
        // SAFETY: the module was made on this device and only pipeline creation used it.
        unsafe { self.ctx.device().destroy_shader_module(self.raw, None) };
    }
}
