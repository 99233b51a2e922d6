//! Images, textures and samplers as the scene describes them (no Vulkan here).

use glam::{Mat3, Vec2};
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Wrap {
    #[default]
    Repeat,
    MirroredRepeat,
    ClampToEdge,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Filter {
    Nearest,
    #[default]
    Linear,
}

/// How a texture is sampled (glTF sampler). `mipmap: None` samples level 0 only.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SamplerDesc {
    pub wrap_s: Wrap,
    pub wrap_t: Wrap,
    pub mag: Filter,
    pub min: Filter,
    pub mipmap: Option<Filter>,
    /// 1 for none; 2..16 for anisotropic filtering.
    pub max_anisotropy: u32,
}

impl Default for SamplerDesc {
    /// glTF leaves unset filters to the implementation: trilinear, repeat.
    fn default() -> Self {
        SamplerDesc {
            wrap_s: Wrap::Repeat,
            wrap_t: Wrap::Repeat,
            mag: Filter::Linear,
            min: Filter::Linear,
            mipmap: Some(Filter::Linear),
            max_anisotropy: 1,
        }
    }
}

/// Decoded pixels, RGBA8, row-major from the top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageData {
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub rgba8: Vec<u8>,
    /// The levels below the base that the file itself carries (a KTX2's mip chain), used as
    /// they are. Empty for PNG and JPEG, whose chain blinn builds where a sampler needs it.
    pub own_mips: Vec<MipLevel>,
    /// A KTX2 file's Basis Universal data, kept so that the upload can transcode it to a
    /// block format the device samples (BC7) instead of uploading `rgba8`.
    pub basis: Option<Arc<[u8]>>,
}

impl ImageData {
    /// An image decoded to RGBA8 with no levels of its own.
    pub fn new(name: impl Into<String>, width: u32, height: u32, rgba8: Vec<u8>) -> ImageData {
        ImageData { name: name.into(), width, height, rgba8, own_mips: Vec::new(), basis: None }
    }

    /// How many mip levels the file carries, the base included.
    pub fn own_levels(&self) -> u32 {
        1 + self.own_mips.len() as u32
    }
}

/// An image with a colour space and a sampler: what the shader samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    pub name: String,
    pub image: usize,
    /// Colour textures (base colour, emissive) are sRGB; data textures are linear.
    pub srgb: bool,
    pub sampler: SamplerDesc,
}

/// A material's use of a texture: which UV set, and the KHR_texture_transform.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureRef {
    pub texture: usize,
    /// 0 for TEXCOORD_0, 1 for TEXCOORD_1.
    pub texcoord: u32,
    /// uv' = transform * (uv, 1).
    pub transform: Mat3,
}

impl TextureRef {
    pub fn new(texture: usize, texcoord: u32) -> TextureRef {
        TextureRef { texture, texcoord, transform: Mat3::IDENTITY }
    }
}

/// One level: its size and RGBA8 pixels, row-major from the top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct MipLevel {
    pub width: u32,
    pub height: u32,
    pub rgba8: Vec<u8>,
}

/// The largest image side blinn decodes.
pub const MAX_IMAGE_SIDE: u32 = 16384;
/// And the most pixels (256 MiB of RGBA8).
pub const MAX_IMAGE_PIXELS: u64 = 1 << 26;

/// The KHR_texture_transform matrix, translation * rotation * scale, with the rotation matrix
/// exactly as the extension's GLSL writes it: mat3(cos, sin, 0, -sin, cos, 0, 0, 0, 1), which
/// GLSL reads column by column.
pub fn texture_transform(offset: Vec2, rotation: f32, scale: Vec2) -> Mat3 {
    let (s, c) = rotation.sin_cos();
    let translation = Mat3::from_cols_array(&[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, offset.x, offset.y, 1.0]);
    let rotation = Mat3::from_cols_array(&[c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0]);
    let scale = Mat3::from_diagonal(scale.extend(1.0));
    translation * rotation * scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texture_transform_matches_the_extension_example() {
        // Offset (0, 1), rotation pi/2, scale (0.5, 0.5): uv (1, 0) scales to (0.5, 0), the
        // rotation's first column takes it to (0.5 cos, 0.5 sin) = (0, 0.5), plus the offset.
        let m = texture_transform(Vec2::new(0.0, 1.0), std::f32::consts::FRAC_PI_2, Vec2::splat(0.5));
        let uv = m * glam::Vec3::new(1.0, 0.0, 1.0);
        assert!((uv.truncate() - Vec2::new(0.0, 1.5)).length() < 1e-6, "{uv}");
    }
}
