//! Decoding the images textures use: header checked before decoding (so a file claiming
//! enormous dimensions is refused without allocating), decoded on every core, with progress
//! on a terminal when there is enough to wait for.

use super::source::image_bytes;
use crate::scene::texture::{ImageData, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE};
use std::io::{Cursor, IsTerminal, Write};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Decodes one image to RGBA8 (a KTX2 with the levels it carries); errors describe what is
/// wrong with it.
pub fn decode(name: &str, bytes: &[u8]) -> Result<ImageData, String> {
    if crate::scene::basis::is_ktx2(bytes) {
        return crate::scene::basis::decode(name, bytes);
    }
    let reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| format!("cannot read the image data: {e}"))?;
    if reader.format().is_none() {
        return Err("not a PNG, JPEG, WebP or KTX2 image (unknown format)".into());
    }
    let (w, h) = reader.into_dimensions().map_err(|e| format!("cannot decode the image header: {e}"))?;
    if w == 0 || h == 0 || w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE || u64::from(w) * u64::from(h) > MAX_IMAGE_PIXELS {
        return Err(format!(
            "its header claims {w}x{h} pixels; blinn accepts up to {MAX_IMAGE_SIDE} per side and {MAX_IMAGE_PIXELS} in all"
        ));
    }
    let mut reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| format!("cannot read the image data: {e}"))?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_IMAGE_SIDE);
    limits.max_image_height = Some(MAX_IMAGE_SIDE);
    limits.max_alloc = Some(MAX_IMAGE_PIXELS * 16);
    reader.limits(limits);
    let decoded = reader.decode().map_err(|e| format!("cannot decode the image: {e}"))?;
    let rgba = decoded.into_rgba8();
    Ok(ImageData::new(name.to_string(), rgba.width(), rgba.height(), rgba.into_raw()))
}

/// Decodes `wanted` images of the document (by index) in parallel. The result has one entry
/// per wanted image, in order; the error names the image.
pub fn decode_all(
    document: &gltf::Document,
    wanted: &[usize],
    buffers: &[Vec<u8>],
    base: &Path,
) -> Result<Vec<ImageData>, (String, String)> {
    let images: Vec<gltf::Image> = document.images().collect();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(wanted.len().max(1));
    let show_progress = std::io::stderr().is_terminal() && wanted.len() > 1;
    let mut results: Vec<Option<Result<ImageData, String>>> = (0..wanted.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        let Some(&index) = wanted.get(k) else { break };
                        let image = &images[index];
                        let name = image.name().map_or_else(|| format!("images[{index}]"), str::to_string);
                        let result = image_bytes(image, buffers, base).and_then(|bytes| decode(&name, &bytes));
                        mine.push((k, result));
                        let finished = done.fetch_add(1, Ordering::Relaxed) + 1;
                        if show_progress {
                            eprint!("\rdecoding textures: {finished}/{}", wanted.len());
                            let _ = std::io::stderr().flush();
                        }
                    }
                    mine
                })
            })
            .collect();
        for worker in workers {
            // A worker only panics on a bug in an image decoder; report it as that image's error.
            if let Ok(mine) = worker.join() {
                for (k, r) in mine {
                    results[k] = Some(r);
                }
            }
        }
    });
    if show_progress {
        eprintln!();
    }
    results
        .into_iter()
        .zip(wanted)
        .map(|(r, &index)| match r {
            Some(Ok(data)) => Ok(data),
            Some(Err(e)) => Err((format!("images[{index}]"), e)),
            None => Err((format!("images[{index}]"), "the image decoder failed".into())),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_png_decodes_and_garbage_does_not() {
        let mut png = Vec::new();
        image::RgbaImage::from_pixel(3, 2, image::Rgba([10, 20, 30, 255]))
            .write_to(&mut Cursor::new(&mut png), image::ImageFormat::Png)
            .unwrap();
        let img = decode("t", &png).unwrap();
        assert_eq!((img.width, img.height, &img.rgba8[..4]), (3, 2, &[10u8, 20, 30, 255][..]));
        assert!(decode("t", b"definitely not an image").is_err());
        assert!(decode("t", &png[..20]).is_err(), "a truncated PNG must fail cleanly");
    }
}
