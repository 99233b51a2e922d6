//! The files a capture writes for one image: colour as PNG (sRGB, clamped) and EXR (linear
//! float), depth as a normalised PNG and the raw depths as EXR, cube maps as six faces and
//! a cross, texture levels as stored, volumes as slices and a strip of them. Each file is recorded as an `ImageFile` for the
//! manifest, with its path relative to the capture folder.

use crate::error::{Error, Result};
pub use crate::output::cube_cross;
use crate::output::{encode, OutputFormat};
use crate::settings::Tonemap;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// One image of the capture, as the manifest lists it.
#[derive(Clone, Debug)]
pub struct ImageFile {
    pub name: String,
    /// colour, depth, shadow map, cube face, cube cross, lat-long, mip level.
    pub role: &'static str,
    pub width: u32,
    pub height: u32,
    /// The GPU format it was read from.
    pub format: String,
    pub level: Option<u32>,
    /// The PNG, relative to the capture folder (always written: the page shows it).
    pub png: String,
    /// The EXR with the values as the GPU holds them, where there is one.
    pub exr: Option<String>,
}

impl ImageFile {
    pub fn to_json(&self) -> Value {
        json!({
            "name": self.name,
            "role": self.role,
            "width": self.width,
            "height": self.height,
            "format": self.format,
            "level": self.level,
            "png": self.png,
            "exr": self.exr,
        })
    }
}

/// Writes files under one folder of the capture.
pub struct ImageWriter {
    root: PathBuf,
    folder: String,
}

fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).map_err(|e| Error::io(path, e))
}

impl ImageWriter {
    /// `folder`: relative to the capture's root, created here.
    pub fn new(root: &Path, folder: &str) -> Result<ImageWriter> {
        let dir = root.join(folder);
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        Ok(ImageWriter { root: root.to_path_buf(), folder: folder.to_string() })
    }

    fn path(&self, file: &str) -> (PathBuf, String) {
        let relative = format!("{}/{file}", self.folder);
        (self.root.join(&relative), relative)
    }

    /// Linear RGBA f32 as `stem.png` (sRGB, clamped) and `stem.exr`.
    pub fn colour(&self, stem: &str, name: &str, rgba: &[f32], size: (u32, u32), format: &str) -> Result<ImageFile> {
        let (png_path, png) = self.path(&format!("{stem}.png"));
        write(&png_path, &encode(rgba, size.0, size.1, OutputFormat::Png, 0.0, Tonemap::None)?)?;
        let (exr_path, exr) = self.path(&format!("{stem}.exr"));
        write(&exr_path, &encode(rgba, size.0, size.1, OutputFormat::Exr, 0.0, Tonemap::None)?)?;
        Ok(ImageFile {
            name: name.into(),
            role: "colour",
            width: size.0,
            height: size.1,
            format: format.into(),
            level: None,
            png,
            exr: Some(exr),
        })
    }

    /// Depths (reverse-Z: larger is nearer, 0 where nothing was drawn) as a normalised grey
    /// PNG, nearer brighter, and the raw values as EXR (in every channel, alpha 1).
    pub fn depth(&self, stem: &str, name: &str, depth: &[f32], size: (u32, u32), format: &str) -> Result<ImageFile> {
        let grey = normalised_depth(depth);
        let mut file = self.colour(stem, name, &grey, size, format)?;
        file.role = "depth";
        file.exr = Some(self.raw_depth_exr(stem, depth, size)?);
        Ok(file)
    }

    /// The depths as they are, in every channel (alpha 1), as `stem.exr`; its relative path.
    pub fn raw_depth_exr(&self, stem: &str, depth: &[f32], size: (u32, u32)) -> Result<String> {
        let raw: Vec<f32> = depth.iter().flat_map(|&d| [d, d, d, 1.0]).collect();
        let (exr_path, exr) = self.path(&format!("{stem}.exr"));
        write(&exr_path, &encode(&raw, size.0, size.1, OutputFormat::Exr, 0.0, Tonemap::None)?)?;
        Ok(exr)
    }

    /// One slice of a volume: `raw` as the GPU holds it as `stem.exr`, and its first channel
    /// (for a baked solid texture, the pattern's t) as a grey `stem.png`.
    pub fn volume_slice(
        &self,
        stem: &str,
        name: &str,
        raw: &[f32],
        size: (u32, u32),
        format: &str,
    ) -> Result<ImageFile> {
        let grey: Vec<f32> = raw.chunks_exact(4).flat_map(|p| [p[0], p[0], p[0], 1.0]).collect();
        let (png_path, png) = self.path(&format!("{stem}.png"));
        write(&png_path, &encode(&grey, size.0, size.1, OutputFormat::Png, 0.0, Tonemap::None)?)?;
        let (exr_path, exr) = self.path(&format!("{stem}.exr"));
        write(&exr_path, &encode(raw, size.0, size.1, OutputFormat::Exr, 0.0, Tonemap::None)?)?;
        Ok(ImageFile {
            name: name.into(),
            role: "volume slice",
            width: size.0,
            height: size.1,
            format: format.into(),
            level: Some(0),
            png,
            exr: Some(exr),
        })
    }

    /// 8-bit RGBA as stored (a texture level) as `stem.png`; no EXR.
    pub fn rgba8(&self, stem: &str, name: &str, rgba: Vec<u8>, size: (u32, u32), format: &str) -> Result<ImageFile> {
        let (png_path, png) = self.path(&format!("{stem}.png"));
        let image = image::RgbaImage::from_raw(size.0, size.1, rgba)
            .ok_or_else(|| Error::Unsupported(format!("{name}: size does not match its texels")))?;
        image
            .save_with_format(&png_path, image::ImageFormat::Png)
            .map_err(|e| Error::bad_input(&png_path, e.to_string()))?;
        Ok(ImageFile {
            name: name.into(),
            role: "mip level",
            width: size.0,
            height: size.1,
            format: format.into(),
            level: None,
            png,
            exr: None,
        })
    }
}

/// Nearer brighter: 0.1 at the farthest drawn texel to 1 at the nearest, 0 where nothing
/// was drawn (depth 0, the reverse-Z clear), as grey RGBA.
pub fn normalised_depth(depth: &[f32]) -> Vec<f32> {
    let (lo, hi) = depth.iter().filter(|d| **d > 0.0).fold((f32::MAX, 0.0f32), |(lo, hi), &d| (lo.min(d), hi.max(d)));
    depth
        .iter()
        .flat_map(|&d| {
            let v = if d > 0.0 { 0.1 + 0.9 * (d - lo) / (hi - lo).max(f32::MIN_POSITIVE) } else { 0.0 };
            [v, v, v, 1.0]
        })
        .collect()
}

/// The cube-map face names in Vulkan's layer order.
pub const FACE_NAMES: [&str; 6] = ["posx", "negx", "posy", "negy", "posz", "negz"];

/// A file-name-safe form of a label: "shadow: light 0" -> "shadow-light-0".
pub fn slug(label: &str) -> String {
    let mut out = String::new();
    for c in label.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
    }
    out.trim_end_matches('-').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs_are_safe_file_names() {
        assert_eq!(slug("shadow: light 0"), "shadow-light-0");
        assert_eq!(slug("Duck (sRGB)"), "duck-srgb");
        assert_eq!(slug("../../etc"), "etc");
    }

    #[test]
    fn depth_normalises_the_drawn_texels_only() {
        let grey = normalised_depth(&[0.0, 0.2, 0.6]);
        assert_eq!(grey[0], 0.0);
        assert!((grey[4] - 0.1).abs() < 1e-6 && (grey[8] - 1.0).abs() < 1e-6, "{grey:?}");
    }

    #[test]
    fn the_cross_puts_each_face_in_its_place() {
        let n = 2;
        // Face f holds f + 1 everywhere, so no face looks like the empty background.
        let faces: Vec<f32> = (0..6).flat_map(|f| std::iter::repeat_n(f as f32 + 1.0, n * n * 4)).collect();
        let (rgba, w, h) = cube_cross(&faces, n);
        assert_eq!((w, h), (8, 6));
        assert_eq!(rgba[0], 0.0, "the corners are empty");
        let at = |x: usize, y: usize| rgba[(y * 8 + x) * 4];
        assert_eq!(at(4, 2), 1.0); // +X right of centre
        assert_eq!(at(0, 2), 2.0); // -X on the left
        assert_eq!(at(2, 0), 3.0); // +Y on top
        assert_eq!(at(2, 4), 4.0); // -Y below
        assert_eq!(at(2, 2), 5.0); // +Z in the centre
        assert_eq!(at(6, 2), 6.0); // -Z at the right end
    }
}
