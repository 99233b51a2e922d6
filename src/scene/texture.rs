//! Images, textures and samplers as the scene describes them (no Vulkan here).

use super::mips::MipLevel;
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

/// The sRGB transfer function (IEC 61966-2-1) from linear [0, 1] to an 8-bit code.
pub fn linear_to_srgb8(x: f32) -> u8 {
    let x = x.clamp(0.0, 1.0);
    let s = if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0 + 0.5).floor() as u8
}

/// linear_to_srgb8 without a powf per channel: the smallest linear value of each code,
/// found by bisection on linear_to_srgb8 itself, so the two agree exactly (it is monotonic),
/// and per 1/4096 of [0, 1] the code where that bucket starts. Codes lie at least 1/(255 *
/// 12.92) = 3.0e-4 apart in linear light (the spacing of the linear segment near black), more
/// than a bucket's 2.4e-4, so a bucket holds at most one threshold: a lookup and a
/// comparison or two give the code. With it, encoding and writing builtin:default's 1280x720 PNG
/// went from 46 to 24 ms (`blinn render --timings`, "encode+write png", three runs each,
/// llvmpipe machine); the CPU mip chain (scene::mips) encodes its levels with it too.
pub struct SrgbThresholds {
    thresholds: [f32; 257],
    bucket_codes: Vec<u8>,
}

const SRGB_BUCKETS: usize = 4096;

impl SrgbThresholds {
    /// The table, built once per process (about 0.3 ms) and shared.
    pub fn shared() -> &'static SrgbThresholds {
        static TABLE: std::sync::OnceLock<SrgbThresholds> = std::sync::OnceLock::new();
        TABLE.get_or_init(SrgbThresholds::new)
    }

    fn new() -> SrgbThresholds {
        // thresholds[256] = +inf: nothing reaches a code past 255.
        let mut thresholds = [f32::INFINITY; 257];
        thresholds[0] = 0.0;
        for (code, slot) in thresholds.iter_mut().enumerate().take(256).skip(1) {
            let (mut lo, mut hi) = (0.0f32, 1.0f32);
            // lo maps below `code`, hi to it or above; 40 halvings reach adjacent floats.
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if usize::from(linear_to_srgb8(mid)) >= code {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            *slot = hi;
        }
        let bucket_codes = (0..=SRGB_BUCKETS)
            .map(|b| {
                let start = b as f32 / SRGB_BUCKETS as f32;
                // The number of codes whose threshold is at or below the bucket's start, less 1.
                (thresholds.partition_point(|&t| t <= start) - 1) as u8
            })
            .collect();
        SrgbThresholds { thresholds, bucket_codes }
    }

    /// The code of linear x; NaN is 0, as in linear_to_srgb8.
    pub fn encode(&self, x: f32) -> u8 {
        let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
        // The code where x's bucket starts, one step off at most: the bucket holds at most
        // one threshold, and where the product rounds up onto the next bucket, x lies within
        // rounding of its start.
        let code = self.bucket_codes[(x * SRGB_BUCKETS as f32) as usize];
        if x < self.thresholds[usize::from(code)] {
            code - 1
        } else {
            code + u8::from(x >= self.thresholds[usize::from(code) + 1])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table agrees with the formula everywhere: at every threshold, just below it, and
    /// on a fine sweep.
    #[test]
    fn the_threshold_table_is_the_transfer_function() {
        let table = SrgbThresholds::new();
        for code in 1..256usize {
            let t = table.thresholds[code];
            assert_eq!(table.encode(t), linear_to_srgb8(t));
            let below = f32::from_bits(t.to_bits() - 1);
            assert_eq!(table.encode(below), linear_to_srgb8(below), "just below code {code}");
        }
        for i in 0..=100_000 {
            let x = i as f32 / 100_000.0 * 1.1 - 0.05;
            assert_eq!(table.encode(x), linear_to_srgb8(x), "{x}");
        }
        assert_eq!(table.encode(f32::NAN), linear_to_srgb8(f32::NAN));
        // At the buckets' edges, where the index's rounding matters, and either side of them.
        for b in 0..=SRGB_BUCKETS {
            let edge = b as f32 / SRGB_BUCKETS as f32;
            for x in [f32::from_bits(edge.to_bits().saturating_sub(1)), edge, f32::from_bits(edge.to_bits() + 1)] {
                assert_eq!(table.encode(x), linear_to_srgb8(x), "{x} at bucket {b}");
            }
        }
        // What the lookup relies on: no bucket holds two thresholds.
        let closest = table.thresholds[1..256].windows(2).map(|w| w[1] - w[0]).fold(f32::INFINITY, f32::min);
        assert!(closest > 1.0 / SRGB_BUCKETS as f32, "{closest}");
    }

    #[test]
    fn every_srgb8_code_survives_decoding_to_linear_and_back() {
        // An 8-bit sRGB colour target is read back as linear f32 and written to PNG again.
        for code in 0..=255u8 {
            let linear = crate::scene::environment::srgb_to_linear(f32::from(code) / 255.0);
            assert_eq!(linear_to_srgb8(linear), code);
        }
    }

    #[test]
    fn texture_transform_matches_the_extension_example() {
        // Offset (0, 1), rotation pi/2, scale (0.5, 0.5): uv (1, 0) scales to (0.5, 0), the
        // rotation's first column takes it to (0.5 cos, 0.5 sin) = (0, 0.5), plus the offset.
        let m = texture_transform(Vec2::new(0.0, 1.0), std::f32::consts::FRAC_PI_2, Vec2::splat(0.5));
        let uv = m * glam::Vec3::new(1.0, 0.0, 1.0);
        assert!((uv.truncate() - Vec2::new(0.0, 1.5)).length() < 1e-6, "{uv}");
    }
}
