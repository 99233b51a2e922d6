//! Shadow mapping on the CPU side: the light's views (`views`). The depth pass and the
//! comparison in the forward shader build on these.

pub mod views;
