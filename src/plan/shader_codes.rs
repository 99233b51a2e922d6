//! What the settings' choices are called in the shaders: the codes of shader_interface.rs
//! that the specialization constants carry.

use crate::settings::{BlurRule, DebugView, Shading, ShadowFilter};
use crate::shader_interface as gl;

/// SHADING.
pub fn shading(shading: Shading) -> u32 {
    match shading {
        Shading::Flat => gl::SHADING_FLAT,
        Shading::Gouraud => gl::SHADING_GOURAUD,
        Shading::Phong => gl::SHADING_PHONG,
    }
}

/// SHADOW_KERNEL: the width of the comparison kernel, 0 off (SHADOW_PCSS for PCSS, whose
/// kernel's spacing varies).
pub fn shadow_kernel(filter: ShadowFilter) -> u32 {
    match filter {
        ShadowFilter::Off => gl::SHADOW_OFF,
        ShadowFilter::Hard => gl::SHADOW_HARD,
        ShadowFilter::Bilinear => gl::SHADOW_BILINEAR,
        ShadowFilter::Pcf3 => gl::SHADOW_PCF3,
        ShadowFilter::Pcf5 => gl::SHADOW_PCF5,
        ShadowFilter::Pcss => gl::SHADOW_PCSS,
    }
}

/// DEBUG: the views the forward shaders draw. Every other view leaves them shading as usual:
/// the shadow-map and environment views are read back after an ordinary frame, and a view
/// drawn by passes of its own has its plan rule and shaders instead.
pub fn debug_view(view: DebugView) -> u32 {
    match view {
        DebugView::MipLevel => gl::DEBUG_MIP_LEVEL,
        DebugView::Uv => gl::DEBUG_UV,
        DebugView::Normals => gl::DEBUG_NORMALS,
        DebugView::NormalsGeometric => gl::DEBUG_NORMALS_GEOMETRIC,
        DebugView::Barycentric => gl::DEBUG_BARYCENTRIC,
        DebugView::ShadowFactor => gl::DEBUG_SHADOW_FACTOR,
        DebugView::Noise => gl::DEBUG_NOISE,
        _ => gl::DEBUG_NONE,
    }
}

/// REFLECTION_BLUR.
pub fn blur_rule(rule: BlurRule) -> u32 {
    match rule {
        BlurRule::LobeAndFootprint => gl::BLUR_LOBE_AND_FOOTPRINT,
        BlurRule::Lobe => gl::BLUR_LOBE,
        BlurRule::Footprint => gl::BLUR_FOOTPRINT,
        BlurRule::Sharp => gl::BLUR_SHARP,
    }
}
