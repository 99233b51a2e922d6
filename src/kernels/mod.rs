//! Small compute kernels that run the renderer's shader code on explicit inputs, for tests and
//! studies that need the GPU's exact answer for a given case.

pub mod ewa;
pub mod shading_cases;
