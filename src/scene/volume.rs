//! Volumes: 3D grids of texels, for solid textures and volume rendering. The CPU side holds
//! linear values as f32 (one or four channels) and encodes them to the GPU format on upload;
//! its mip chain is the 3D box filter of scene/mips.rs's 2D one, so the mean of every level
//! is the volume's mean. No Vulkan in this file.

use super::mips::axis_weights;
use half::f16;

/// How a volume's texels are stored on the GPU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VolumeFormat {
    /// One channel, 8-bit unsigned normalized (0..1).
    R8,
    /// One channel, 16-bit float.
    R16F,
    /// One channel, 32-bit float.
    R32F,
    /// Four channels, 8-bit unsigned normalized, linear (not sRGB).
    Rgba8,
}

impl VolumeFormat {
    pub fn channels(self) -> usize {
        if self == VolumeFormat::Rgba8 {
            4
        } else {
            1
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            VolumeFormat::R8 => "R8",
            VolumeFormat::R16F => "R16F",
            VolumeFormat::R32F => "R32F",
            VolumeFormat::Rgba8 => "RGBA8",
        }
    }

    /// Bytes of one texel on the GPU.
    pub fn texel_bytes(self) -> usize {
        match self {
            VolumeFormat::R8 => 1,
            VolumeFormat::R16F => 2,
            VolumeFormat::R32F | VolumeFormat::Rgba8 => 4,
        }
    }
}

/// A w x h x d volume: `texels` holds `channels` f32 per texel, x fastest, then y, then z
/// (slice after slice).
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeData {
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub depth: u32,
    pub format: VolumeFormat,
    pub texels: Vec<f32>,
}

impl VolumeData {
    /// A volume from a function of the texel's integer coordinates (one value per channel).
    pub fn from_fn(
        name: &str,
        (width, height, depth): (u32, u32, u32),
        format: VolumeFormat,
        f: impl Fn(u32, u32, u32) -> [f32; 4],
    ) -> VolumeData {
        let channels = format.channels();
        let mut texels = Vec::with_capacity((width * height * depth) as usize * channels);
        for z in 0..depth {
            for y in 0..height {
                for x in 0..width {
                    texels.extend_from_slice(&f(x, y, z)[..channels]);
                }
            }
        }
        VolumeData { name: name.into(), width, height, depth, format, texels }
    }

    pub fn texel_count(&self) -> usize {
        (self.width as usize) * (self.height as usize) * (self.depth as usize)
    }

    /// Whether `texels` has one value per channel per texel, and the volume is not empty.
    pub fn is_consistent(&self) -> bool {
        self.texel_count() > 0 && self.texels.len() == self.texel_count() * self.format.channels()
    }

    /// The texels in the GPU format, slice after slice (8-bit values rounded, clamped to 0..1).
    pub fn bytes(&self) -> Vec<u8> {
        let unorm8 = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        match self.format {
            VolumeFormat::R8 | VolumeFormat::Rgba8 => self.texels.iter().map(|&v| unorm8(v)).collect(),
            VolumeFormat::R16F => self.texels.iter().flat_map(|&v| f16::from_f32(v).to_le_bytes()).collect(),
            VolumeFormat::R32F => self.texels.iter().flat_map(|&v| v.to_le_bytes()).collect(),
        }
    }

    /// Slices `first..first + count` in the GPU format.
    pub fn slice_bytes(&self, first: u32, count: u32) -> Vec<u8> {
        let per_slice = (self.width * self.height) as usize * self.format.channels();
        let part = VolumeData {
            texels: self.texels[first as usize * per_slice..(first + count) as usize * per_slice].to_vec(),
            depth: count,
            ..self.clone()
        };
        part.bytes()
    }

    /// The next level: each side halved (at least 1), each texel the box average of the
    /// texels it covers, partly covered ones by the fraction covered.
    pub fn halved(&self) -> VolumeData {
        let (w, h, d) = ((self.width / 2).max(1), (self.height / 2).max(1), (self.depth / 2).max(1));
        let channels = self.format.channels();
        let xs: Vec<_> = (0..w).map(|x| axis_weights(x, self.width, w)).collect();
        let ys: Vec<_> = (0..h).map(|y| axis_weights(y, self.height, h)).collect();
        let mut texels = Vec::with_capacity((w * h * d) as usize * channels);
        for z in 0..d {
            let zs = axis_weights(z, self.depth, d);
            for wy in &ys {
                for wx in &xs {
                    let mut sum = [0.0f32; 4];
                    for &(sz, fz) in &zs {
                        for &(sy, fy) in wy {
                            for &(sx, fx) in wx {
                                let at = ((sz * self.height as usize + sy) * self.width as usize + sx) * channels;
                                for (c, s) in sum.iter_mut().enumerate().take(channels) {
                                    *s += fx * fy * fz * self.texels[at + c];
                                }
                            }
                        }
                    }
                    texels.extend_from_slice(&sum[..channels]);
                }
            }
        }
        VolumeData { name: self.name.clone(), width: w, height: h, depth: d, format: self.format, texels }
    }

    /// Every level after this one, down to 1x1x1.
    pub fn mip_chain(&self) -> Vec<VolumeData> {
        let mut levels = Vec::new();
        let mut level = self.clone();
        while level.width > 1 || level.height > 1 || level.depth > 1 {
            level = level.halved();
            levels.push(level.clone());
        }
        levels
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_halve_down_to_one_texel_and_keep_the_mean() {
        let v = VolumeData::from_fn("v", (6, 3, 5), VolumeFormat::R32F, |x, y, z| [(x * 7 + y * 3 + z * z) as f32; 4]);
        let mean = |v: &VolumeData| v.texels.iter().map(|&t| f64::from(t)).sum::<f64>() / v.texel_count() as f64;
        let chain = v.mip_chain();
        let sizes: Vec<_> = chain.iter().map(|l| (l.width, l.height, l.depth)).collect();
        assert_eq!(sizes, [(3, 1, 2), (1, 1, 1)]);
        for level in &chain {
            assert!((mean(level) - mean(&v)).abs() < 1e-4, "{} against {}", mean(level), mean(&v));
        }
    }

    #[test]
    fn an_even_volume_averages_each_2x2x2_block() {
        let v = VolumeData::from_fn("v", (4, 2, 2), VolumeFormat::Rgba8, |x, y, z| {
            [x as f32 / 4.0, y as f32, z as f32, 1.0]
        });
        let h = v.halved();
        assert_eq!((h.width, h.height, h.depth), (2, 1, 1));
        assert_eq!(h.texels, [0.125, 0.5, 0.5, 1.0, 0.625, 0.5, 0.5, 1.0]);
    }

    #[test]
    fn bytes_follow_the_format() {
        let v = VolumeData::from_fn("v", (2, 1, 1), VolumeFormat::R16F, |x, _, _| [x as f32 + 0.5; 4]);
        assert_eq!(v.bytes(), [f16::from_f32(0.5).to_le_bytes(), f16::from_f32(1.5).to_le_bytes()].concat());
        let v = VolumeData::from_fn("v", (1, 1, 2), VolumeFormat::R8, |_, _, z| [z as f32 * 2.0 - 0.5; 4]);
        assert_eq!(v.bytes(), [0, 255]);
        assert_eq!(v.slice_bytes(1, 1), [255]);
    }
}
