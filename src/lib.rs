//! blinn: an explicit Vulkan 1.3 renderer with Blinn-Phong shading, offscreen renders for CI,
//! and accuracy measured against an f64 reference.

pub mod error;
pub mod gpu;
pub mod kernels;
pub mod output;
pub mod passes;
pub mod plan;
pub mod plan_report;
pub mod projection;
pub mod reference;
pub mod renderer;
pub mod scene;
pub mod settings;
pub mod shadow;
pub mod study;

/// SPIR-V of every shader, compiled by build.rs.
pub mod shaders {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}

pub use error::{Error, Result};
