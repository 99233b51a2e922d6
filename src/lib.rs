//! blinn: an explicit Vulkan 1.3 renderer with Blinn-Phong shading, offscreen renders for CI,
//! and accuracy measured against an f64 reference.

pub mod bake;
pub mod bench;
pub mod bench_sweep;
pub mod capture;
pub mod error;
pub mod flags;
pub mod gpu;
pub mod gpu_scene;
pub mod output;
pub mod passes;
pub mod plan;

pub mod projection;
pub mod reference;
pub mod renderer;
pub mod scene;
pub mod settings;
pub mod shader_interface;
pub mod shadow;
pub mod study;
pub mod viewer;

/// SPIR-V of every shader, compiled by build.rs.
pub mod shaders {
    /// A shader compiled once per combination of its `// variants:` macros: (the macros'
    /// values, sorted by name; SPIR-V). passes::variants looks them up by typed keys.
    pub type Variants = &'static [(&'static [(&'static str, u32)], &'static [u8])];

    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

    /// The variant of `table` compiled with exactly these macro values (any order), if any.
    pub fn variant(table: Variants, defines: &[(&str, u32)]) -> Option<&'static [u8]> {
        let mut sorted = defines.to_vec();
        sorted.sort();
        table.iter().find(|(macros, _)| *macros == sorted.as_slice()).map(|(_, spirv)| *spirv)
    }
}

pub use error::{Error, Result};
