//! Reading an environment from files: a lat-long .hdr or .exr, a KTX2, or a folder of six
//! faces.

use super::environment::{Environment, FACE_NAMES};
use super::srgb::srgb_to_linear;
use crate::error::{Error, Result};
use std::path::Path;

/// Loads `--env PATH`: a Radiance .hdr or OpenEXR lat-long image, a KTX2 cube or lat-long
/// image with its own mip levels (scene::environment_ktx2), or a folder holding six faces
/// named posx, negx, posy, negy, posz, negz (.png, .jpg, .hdr or .exr; 8-bit images are
/// sRGB). Returns the environment and, when texels were repaired, one warning.
pub fn load(path: &Path) -> Result<(Environment, Option<String>)> {
    let name = path.display().to_string();
    let (env, repairs) = if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ktx2")) {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        super::environment_ktx2::load(path, &bytes)?
    } else if path.is_dir() {
        let mut faces = Vec::with_capacity(6);
        let mut size = None;
        for face in FACE_NAMES {
            let file = ["png", "jpg", "jpeg", "hdr", "exr"]
                .iter()
                .map(|ext| path.join(format!("{face}.{ext}")))
                .find(|p| p.is_file())
                .ok_or_else(|| Error::bad_input(path, format!("no {face}.png, .jpg, .hdr or .exr in the folder")))?;
            let (w, h, texels) = read_linear(&file)?;
            if w != h || size.is_some_and(|s| s != w) {
                return Err(Error::bad_input(
                    &file,
                    format!("faces must be square and of one size; this one is {w}x{h}"),
                ));
            }
            size = Some(w);
            faces.push(texels);
        }
        Environment::faces(&name, size.unwrap_or(0), faces)?
    } else {
        let (w, h, texels) = read_linear(path)?;
        Environment::lat_long(&name, w, h, texels)?
    };
    let warning = repairs.warning(&name);
    Ok((env, warning))
}

/// An image file as linear RGB: float formats as they are, 8-bit ones decoded from sRGB.
fn read_linear(path: &Path) -> Result<(u32, u32, Vec<[f32; 3]>)> {
    if !path.is_file() {
        return Err(Error::bad_input(path, "no such file"));
    }
    let image = image::ImageReader::open(path)
        .map_err(|e| Error::io(path, e))?
        .with_guessed_format()
        .map_err(|e| Error::io(path, e))?
        .decode()
        .map_err(|e| Error::bad_input(path, format!("cannot decode the image: {e}")))?;
    let (w, h) = (image.width(), image.height());
    let float = matches!(image.color(), image::ColorType::Rgb32F | image::ColorType::Rgba32F);
    let rgb = image.to_rgb32f();
    let texels = rgb.pixels().map(|p| if float { p.0 } else { p.0.map(srgb_to_linear) }).collect();
    Ok((w, h, texels))
}
