//! Shadow mapping on the CPU side: the light's views (`views`) and the atlas's layout
//! (`atlas`). The depth pass and the
//! comparison in the forward shader build on these.

pub mod atlas;
pub mod views;
