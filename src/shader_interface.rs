//! Constants that the shaders share with Rust: light kinds, texture and material codes.
//! Defined here only; the GLSL side reads the same values.

pub const LIGHT_POINT: u32 = 0;
pub const LIGHT_DIRECTIONAL: u32 = 1;
pub const LIGHT_SPOT: u32 = 2;
pub const NO_TEXTURE: u32 = u32::MAX;
pub const MODEL_EXPLICIT: u32 = 0;
pub const MODEL_METAL_ROUGH: u32 = 1;
pub const ALPHA_OPAQUE: u32 = 0;
pub const ALPHA_MASK: u32 = 1;
pub const ALPHA_BLEND: u32 = 2;
/// GpuLight.kind[1] of a light without a shadow map.
pub const NO_SHADOW_MAP: u32 = u32::MAX;
