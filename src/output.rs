//! Writing frames: `.exr` as linear float32 RGBA (the format for numeric checks), `.png` as
//! 8-bit sRGB after exposure and tone mapping. Files are written to a temporary name in the
//! same folder and renamed into place, so a failed write never leaves a half-written image.

use crate::error::{Error, Result};
use crate::settings::Tonemap;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputFormat {
    Png,
    Exr,
}

impl OutputFormat {
    pub fn from_path(path: &Path) -> Result<OutputFormat> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("png") => Ok(OutputFormat::Png),
            Some("exr") => Ok(OutputFormat::Exr),
            _ => Err(Error::Usage(format!("{}: output must end in .png or .exr", path.display()))),
        }
    }
}

/// Maps linear radiance (already scaled by exposure) into [0, 1].
pub fn tonemap(c: f32, op: Tonemap) -> f32 {
    // NaN maps to black; +Inf and huge values saturate (the bound keeps ACES from Inf/Inf).
    let c = if c.is_nan() { 0.0 } else { c.clamp(0.0, 1e6) };
    match op {
        Tonemap::None => c.min(1.0),
        Tonemap::Reinhard => c / (1.0 + c),
        // Krzysztof Narkowicz, "ACES Filmic Tone Mapping Curve" (2015).
        Tonemap::Aces => ((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14)).clamp(0.0, 1.0),
    }
}

pub use crate::scene::srgb::{linear_to_srgb8, SrgbThresholds};

/// Encodes the frame to bytes in memory (PNG or EXR).
pub fn encode(
    rgba: &[f32],
    width: u32,
    height: u32,
    format: OutputFormat,
    exposure: f32,
    op: Tonemap,
) -> Result<Vec<u8>> {
    let scale = exposure.exp2();
    match format {
        OutputFormat::Png => {
            let srgb = SrgbThresholds::shared();
            let rgb: Vec<u8> =
                rgba.chunks_exact(4).flat_map(|p| [0, 1, 2].map(|k| srgb.encode(tonemap(p[k] * scale, op)))).collect();
            encode_png_rgb8(rgb, width, height)
        }
        OutputFormat::Exr => {
            let scaled: Vec<f32> =
                rgba.chunks_exact(4).flat_map(|p| [p[0] * scale, p[1] * scale, p[2] * scale, p[3]]).collect();
            let image = image::Rgba32FImage::from_raw(width, height, scaled)
                .ok_or_else(|| Error::Unsupported("frame size does not match its pixels".into()))?;
            let mut bytes = Vec::new();
            image
                .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::OpenExr)
                .map_err(|e| Error::Unsupported(format!("encoding the image failed: {e}")))?;
            Ok(bytes)
        }
    }
}

/// Encodes 8-bit sRGB RGBA pixels (the viewer's screenshot) as a PNG like `encode`'s: RGB,
/// the alpha dropped.
pub fn encode_png_rgba8(rgba8: &[u8], width: u32, height: u32) -> Result<Vec<u8>> {
    if rgba8.len() as u64 != u64::from(width) * u64::from(height) * 4 {
        return Err(Error::Unsupported("frame size does not match its pixels".into()));
    }
    encode_png_rgb8(rgba8.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect(), width, height)
}

/// RGB8 as a PNG with fast compression: at 1024x768 the default level took 30-50 ms of a
/// one-frame render on the CI machine, the fast one a fraction of that, for a larger file.
/// Every row is filtered with Paeth rather than the adaptive choice among all five filters:
/// builtin:wgpu-skybox's frame took 7.9 ms to convert and encode with the adaptive choice
/// and 6.2 ms with Paeth, for the same size within 0.01% (597 KB), and
/// builtin:default's 3.1 and 2.6 ms for 223 and 228 KB (a standalone loop over the two
/// frames, four runs each, on the CI machine).
fn encode_png_rgb8(rgb: Vec<u8>, width: u32, height: u32) -> Result<Vec<u8>> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder as _;
    if rgb.len() as u64 != u64::from(width) * u64::from(height) * 3 {
        return Err(Error::Unsupported("frame size does not match its pixels".into()));
    }
    let mut bytes = Vec::new();
    PngEncoder::new_with_quality(&mut bytes, CompressionType::Fast, FilterType::Paeth)
        .write_image(&rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| Error::Unsupported(format!("encoding the image failed: {e}")))?;
    Ok(bytes)
}

/// The folder `path` will be written into, or a usage error if it does not exist; called
/// before rendering so that a typo in `-o` fails at once rather than after the frame.
pub fn destination_folder(path: &Path) -> Result<PathBuf> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(Error::Usage(format!("{}: the folder {} does not exist", path.display(), dir.display())));
    }
    if path.is_dir() {
        return Err(Error::Usage(format!("{} is a folder; give a file name ending in .png or .exr", path.display())));
    }
    Ok(dir)
}

/// Writes `bytes` to `path` atomically: temporary file in the same folder, then rename, so a
/// reader never sees half an image and a failed run leaves any earlier file as it was.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = destination_folder(path)?;
    let file_name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{file_name}.{}.tmp", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// The six faces of a cube (layer after layer, RGBA f32, `n` texels a side) unfolded as a
/// cross, 4n x 3n: +Y on top, -X +Z +X -Z across, -Y below; transparent elsewhere.
pub fn cube_cross(faces: &[f32], n: usize) -> (Vec<f32>, u32, u32) {
    // (column, row) of each face in Vulkan's order +X, -X, +Y, -Y, +Z, -Z.
    let place = [(2, 1), (0, 1), (1, 0), (1, 2), (1, 1), (3, 1)];
    let (w, h) = (4 * n, 3 * n);
    let mut rgba = vec![0.0; w * h * 4];
    for (face, (col, row)) in place.into_iter().enumerate() {
        for y in 0..n {
            let src = &faces[((face * n + y) * n) * 4..][..n * 4];
            let dst = ((row * n + y) * w + col * n) * 4;
            rgba[dst..dst + n * 4].copy_from_slice(src);
        }
    }
    (rgba, w as u32, h as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_endpoints_and_midpoint() {
        assert_eq!(linear_to_srgb8(0.0), 0);
        assert_eq!(linear_to_srgb8(1.0), 255);
        // Linear 0.18 (mid grey) is sRGB 0.4614, code 118.
        assert_eq!(linear_to_srgb8(0.18), 118);
    }

    #[test]
    fn tonemaps_are_bounded_and_nan_safe() {
        for op in [Tonemap::None, Tonemap::Reinhard, Tonemap::Aces] {
            for c in [0.0, 0.5, 1.0, 10.0, 1e30, f32::INFINITY, f32::NAN, -1.0] {
                let t = tonemap(c, op);
                assert!(c.is_nan() || c <= 0.0 || t > 0.0, "{op:?}({c}) = {t}");
                assert!((0.0..=1.0).contains(&t), "{op:?}({c}) = {t}");
            }
        }
        assert_eq!(tonemap(1.0, Tonemap::Reinhard), 0.5);
    }

    #[test]
    fn an_rgba8_png_keeps_the_colour_and_drops_the_alpha() {
        let rgba8 = [10, 20, 30, 0, 40, 50, 60, 255];
        let png = encode_png_rgba8(&rgba8, 2, 1).unwrap();
        let decoded = image::load_from_memory(&png).unwrap();
        assert_eq!(decoded.color(), image::ColorType::Rgb8);
        assert_eq!(decoded.into_rgb8().into_raw(), [10, 20, 30, 40, 50, 60]);
        assert!(encode_png_rgba8(&rgba8, 3, 1).is_err());
    }

    #[test]
    fn output_format_comes_from_the_extension() {
        assert_eq!(OutputFormat::from_path(Path::new("a.PNG")).unwrap(), OutputFormat::Png);
        assert_eq!(OutputFormat::from_path(Path::new("a.exr")).unwrap(), OutputFormat::Exr);
        assert_eq!(OutputFormat::from_path(Path::new("a.jpg")).unwrap_err().exit_code(), 2);
    }
}
