//! blinn: an explicit Vulkan 1.3 renderer with Blinn-Phong shading, offscreen renders for CI,
//! and accuracy measured against an f64 reference.

pub mod bench;
pub mod bench_sweep;
pub mod capture;
pub mod error;
pub mod gpu;
pub mod gpu_scene;
pub mod kernels;
pub mod named;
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
    /// A shader compiled once per combination of its `// variants:` macros: (key, SPIR-V).
    pub type Variants = &'static [(&'static str, &'static [u8])];

    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

    /// The variant of `table` compiled with exactly these macro values (any order).
    pub fn variant(table: Variants, defines: &[(&str, u32)]) -> &'static [u8] {
        let mut sorted = defines.to_vec();
        sorted.sort();
        let key = sorted.iter().map(|(n, v)| format!("{n}={v}")).collect::<Vec<_>>().join(" ");
        match table.iter().find(|(k, _)| *k == key) {
            Some((_, spirv)) => spirv,
            // The tables come from the shaders' own `// variants:` lines: a miss is a bug here.
            None => panic!("no shader variant {key}; built: {:?}", table.iter().map(|(k, _)| k).collect::<Vec<_>>()),
        }
    }
}

pub use error::{Error, Result};
