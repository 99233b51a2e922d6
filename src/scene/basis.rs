//! KTX2 images as glTF carries them (KHR_texture_basisu): Basis Universal ETC1S or UASTC
//! data, with the mip levels the file was made with. The pure-Rust `basisu` crate reads the
//! KTX2 container (BasisLZ and Zstandard supercompression included) and transcodes.
//!
//! Loading transcodes every level to RGBA8, which the CPU side (plan, references, the
//! RGBA8 upload) reads; the file's bytes stay in the image so that the upload can transcode
//! them to BC7 instead where the device samples it (gpu_scene::textures). No Vulkan here.

use super::texture::{ImageData, MipLevel, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE};
use basisu::{DecodeFlags, SourceFormat, TargetFormat, Transcoder};
use std::cell::Cell;
use std::panic::AssertUnwindSafe;
use std::sync::{Arc, Once};

/// The 12 bytes every KTX 2.0 file starts with.
pub const KTX2_IDENTIFIER: [u8; 12] = [0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A];

pub fn is_ktx2(bytes: &[u8]) -> bool {
    bytes.starts_with(&KTX2_IDENTIFIER)
}

/// A checked Basis Universal KTX2: one 2D image, ETC1S or UASTC LDR, sides within blinn's
/// limits, levels that halve down from the base.
struct Checked<'a> {
    transcoder: Transcoder<'a>,
    levels: u32,
}

fn check(bytes: &[u8]) -> Result<Checked<'_>, String> {
    let transcoder = Transcoder::new(bytes).map_err(|e| format!("not a readable Basis Universal KTX2 file ({e:?})"))?;
    match transcoder.source_format() {
        SourceFormat::Etc1s | SourceFormat::UastcLdr => {}
        other => return Err(format!("holds {other:?} data; blinn reads ETC1S and UASTC (LDR) KTX2 images")),
    }
    if transcoder.is_video() {
        return Err("is a video (animated ETC1S); blinn reads still images".into());
    }
    if transcoder.face_count() != 1 || transcoder.layer_count() > 1 {
        return Err(format!(
            "has {} faces and {} layers; a glTF texture is one 2D image",
            transcoder.face_count(),
            transcoder.layer_count()
        ));
    }
    let (w, h) = transcoder.base_dimensions();
    if w == 0 || h == 0 || w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE || u64::from(w) * u64::from(h) > MAX_IMAGE_PIXELS {
        return Err(format!(
            "its header claims {w}x{h} texels; blinn accepts up to {MAX_IMAGE_SIDE} per side and {MAX_IMAGE_PIXELS} in all"
        ));
    }
    let levels = transcoder.level_count();
    let full_chain = 32 - w.max(h).leading_zeros();
    if levels > full_chain {
        return Err(format!("claims {levels} mip levels; a {w}x{h} image has at most {full_chain}"));
    }
    Ok(Checked { transcoder, levels })
}

fn transcode(checked: &Checked, level: u32, target: TargetFormat) -> Result<Vec<u8>, String> {
    checked.transcoder.transcode(level, target, DecodeFlags::NONE).map_err(|e| {
        format!("its KTX2 mip level {level} does not transcode to {target:?}: damaged or truncated ({e:?})")
    })
}

thread_local! {
    /// Set while this thread runs the transcoder, whose panics are reported as errors.
    static IN_TRANSCODER: Cell<bool> = const { Cell::new(false) };
}

/// Runs `f`, turning a panic inside `basisu` into an error about the file. basisu 0.1 can
/// panic on damaged data (an offset sum that overflows, found by tests/ktx2.rs's
/// damaged-file cases), and a damaged file is bad input, not a crash: the panic is caught
/// and its message kept off stderr (the hook stays quiet only on this thread, only here).
fn guarded<T>(f: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    static QUIET_HOOK: Once = Once::new();
    QUIET_HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !IN_TRANSCODER.with(Cell::get) {
                previous(info);
            }
        }));
    });
    IN_TRANSCODER.with(|c| c.set(true));
    let result = std::panic::catch_unwind(AssertUnwindSafe(f));
    IN_TRANSCODER.with(|c| c.set(false));
    result.unwrap_or_else(|_| Err("its KTX2 data is damaged: the Basis Universal transcoder gave up on it".into()))
}

/// Decodes a KTX2 image: its base level into `rgba8` and the levels it carries below into
/// `own_mips`, all as RGBA8; the file's bytes are kept for a BC7 transcode at upload.
pub fn decode(name: &str, bytes: &[u8]) -> Result<ImageData, String> {
    guarded(|| decode_unguarded(name, bytes))
}

fn decode_unguarded(name: &str, bytes: &[u8]) -> Result<ImageData, String> {
    let checked = check(bytes)?;
    let (w, h) = checked.transcoder.base_dimensions();
    let mut image = ImageData::new(name, w, h, transcode(&checked, 0, TargetFormat::Rgba32)?);
    for level in 1..checked.levels {
        let rgba8 = transcode(&checked, level, TargetFormat::Rgba32)?;
        image.own_mips.push(MipLevel { width: (w >> level).max(1), height: (h >> level).max(1), rgba8 });
    }
    image.basis = Some(Arc::from(bytes));
    Ok(image)
}

/// Every level of a KTX2 image decode() accepted, transcoded to BC7 blocks (16 bytes per
/// 4x4 block, edge blocks padded), level 0 first.
pub fn transcode_bc7(bytes: &[u8]) -> Result<Vec<Vec<u8>>, String> {
    guarded(|| {
        let checked = check(bytes)?;
        (0..checked.levels).map(|level| transcode(&checked, level, TargetFormat::Bc7Rgba)).collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_ktx2_bytes_are_taken_for_ktx2() {
        assert!(is_ktx2(&KTX2_IDENTIFIER));
        assert!(!is_ktx2(b"\x89PNG\r\n\x1a\n"));
        let mut truncated = KTX2_IDENTIFIER.to_vec();
        truncated.extend_from_slice(&[0; 20]);
        let error = decode("t", &truncated).unwrap_err();
        assert!(error.contains("not a readable"), "{error}");
    }
}
