//! Texture filtering, mip chains and what KTX2 textures become.

crate::choice! {
    /// `--filter`: replaces the filtering of every glTF sampler (wrap modes stay the file's).
    pub enum FilterOverride for "--filter", default Trilinear {
        Nearest = "nearest",
        Bilinear = "bilinear",
        Trilinear = "trilinear",
        /// Trilinear with 2, 4, 8 or 16 anisotropic samples.
        Aniso2 = "aniso2",
        Aniso4 = "aniso4",
        Aniso8 = "aniso8",
        Aniso16 = "aniso16",
        /// Heckbert's elliptical weighted average over the mip pyramid, in the shader
        /// (shaders/include/ewa.glsl); the sampler is not used.
        Ewa = "ewa",
    }
}

impl FilterOverride {
    /// The anisotropic samples of an aniso filter (1 for the others).
    pub fn anisotropy(self) -> u32 {
        match self {
            FilterOverride::Aniso2 => 2,
            FilterOverride::Aniso4 => 4,
            FilterOverride::Aniso8 => 8,
            FilterOverride::Aniso16 => 16,
            _ => 1,
        }
    }
}

crate::choice! {
    /// `--mips`: how mip chains below a texture's base level are built.
    pub enum MipGeneration for "--mips", default Auto {
        /// Blit on a GPU, Cpu on a CPU device (lavapipe), where the box filter is faster: a
        /// 512x512 sRGB chain took 153 ms of GPU time as blits and 13.8 ms of wall time in all
        /// (CPU filter and upload) on llvmpipe (blinn bench builtin:wgpu-mipmap).
        Auto = "auto",
        /// Linear blits on the GPU, or the CPU where the format cannot be blitted linearly.
        Blit = "blit",
        /// A box filter on the CPU (in linear light for sRGB), for every texture.
        Cpu = "cpu",
    }

    /// `--transcode`: what a KTX2 (Basis Universal) texture becomes on the GPU.
    pub enum Transcode for "--transcode", default Auto {
        /// BC7 where the device samples it with linear filtering, else RGBA8.
        Auto = "auto",
        /// BC7 blocks (16 bytes per 4x4 texels); a device without BC7 is an error.
        Bc7 = "bc7",
        /// RGBA8 texels, 4 bytes each: what the file decodes to, exactly.
        Rgba8 = "rgba8",
    }
}
