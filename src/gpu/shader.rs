//! Shader modules from the SPIR-V that build.rs compiled into the binary.

use super::context::Context;
use super::deferred::Retired;
use crate::error::{Error, Result, VkContext};
use ash::vk;

pub struct ShaderModule {
    ctx: Context,
    pub raw: vk::ShaderModule,
}

impl ShaderModule {
    pub fn new(ctx: &Context, name: &str, spirv: &[u8]) -> Result<ShaderModule> {
        let words = ash::util::read_spv(&mut std::io::Cursor::new(spirv))
            .map_err(|e| Error::Unsupported(format!("embedded SPIR-V for {name} is malformed: {e}")))?;
        let info = vk::ShaderModuleCreateInfo::default().code(&words);
        // SAFETY: valid SPIR-V words produced by glslang at build time.
        let raw = unsafe { ctx.device().create_shader_module(&info, None) }.vk("vkCreateShaderModule")?;
        ctx.set_name(raw, name);
        Ok(ShaderModule { ctx: ctx.clone(), raw })
    }
}

impl Drop for ShaderModule {
    fn drop(&mut self) {
        self.ctx.retire(Retired::ShaderModule(self.raw));
    }
}
