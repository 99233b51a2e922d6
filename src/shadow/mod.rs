//! Shadow mapping on the CPU side: the light's views (`views`), the atlas's layout
//! (`atlas`), how large a point light's faces need to be (`coverage`) and which instances
//! each light's map needs (`casters`). The depth pass and the comparison in the forward
//! shader build on these.

pub mod atlas;
pub mod casters;
pub mod coverage;
pub mod views;
