//! The frame as it is written: tone mapping and the colour target's precision.

crate::choice! {
    /// `--tonemap`: how HDR radiance becomes a PNG's [0, 1].
    pub enum Tonemap for "--tonemap", default None {
        /// Clamp to [0, 1].
        None = "none",
        /// c / (1 + c) per channel.
        Reinhard = "reinhard",
        /// Narkowicz's fit of the ACES filmic curve.
        Aces = "aces",
    }

    /// `--hdr-format`: the precision of the colour target.
    pub enum TargetFormat for "--hdr-format", default Auto {
        /// srgb8 where the frame ends as 8-bit sRGB and nothing HDR follows the forward pass,
        /// else rgba16f: the plan decides (plan::FramePlan::colour).
        Auto = "auto",
        Rgba16F = "rgba16f",
        Rgba32F = "rgba32f",
        /// 8-bit sRGB: the forward pass's output is the PNG's codes, half the bytes of RGBA16F
        /// and no HDR range.
        Srgb8 = "srgb8",
    }
}
