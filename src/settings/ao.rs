//! Ambient occlusion: where the ambient term's occlusion comes from.

crate::choice! {
    /// `--ao`: where the ambient term's occlusion comes from (docs/ambient-occlusion.md).
    pub enum AoMode for "--ao", default Map {
        /// None: the ambient term is ka * Ia everywhere.
        Off = "off",
        /// The scene's own: glTF occlusion textures and baked `_AO` vertex values.
        Map = "map",
        /// Screen-space AO computed every frame from a depth and normal pre-pass (the scene's
        /// maps are not used).
        Ssao = "ssao",
    }

    /// `--ao-resolution`: the size of the SSAO images against the frame's.
    pub enum AoResolution for "--ao-resolution", default Full {
        Full = "full",
        /// Half width and height: a quarter of the rays, upsampled bilinearly.
        Half = "half",
    }
}
