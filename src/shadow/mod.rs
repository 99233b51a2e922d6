//! Shadow mapping on the CPU side: the light's views (`views`), the atlas's layout
//! (`atlas`) and which instances each light's map needs (`casters`). The depth pass and the
//! comparison in the forward shader build on these.

pub mod atlas;
pub mod casters;
pub mod views;
