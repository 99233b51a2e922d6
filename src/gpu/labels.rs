//! Debug labels around passes, for validation messages, RenderDoc and captures. Labels never
//! span a render-pass (dynamic rendering) boundary: they open before the pass's barriers and
//! close after its end.

use super::context::Context;
use ash::vk;

pub fn begin(ctx: &Context, cmd: vk::CommandBuffer, name: &str) {
    let Some(du) = &ctx.shared.debug_utils else {
        return;
    };
    let Ok(name) = std::ffi::CString::new(name.replace('\0', " ")) else {
        return;
    };
    let label = vk::DebugUtilsLabelEXT::default().label_name(&name).color([0.4, 0.7, 1.0, 1.0]);
    // SAFETY: recording into a valid command buffer.
    unsafe { du.cmd_begin_debug_utils_label(cmd, &label) };
}

pub fn end(ctx: &Context, cmd: vk::CommandBuffer) {
    let Some(du) = &ctx.shared.debug_utils else {
        return;
    };
    // SAFETY: matched with `begin` in the same command buffer.
    unsafe { du.cmd_end_debug_utils_label(cmd) };
}
