//! The f64 oracle: Blinn-Phong and ray casting in double precision, written independently of the
//! shaders and the renderer it judges (it uses only the scene model's plain data).

pub mod ao;
pub mod blinn_phong;
pub mod bump;
pub mod displaced;
pub mod environment;
pub mod ewa;
pub mod noise;
pub mod raycast;
pub mod shadow_factor;
pub mod solid;
pub mod visibility;
pub mod volume;
