//! `--env FILE.ktx2`: an environment map with the mip levels it was made with, parsed with the
//! `ktx2` crate. A cube (six faces, Vulkan's order) or a 2:1 lat-long image, in
//! R16G16B16A16_SFLOAT, R32G32B32A32_SFLOAT, or R8G8B8A8 SRGB or UNORM (decoded to linear;
//! an 8-bit environment has no HDR range), uncompressed. Its levels below the base are
//! kept in `Environment::own_mips` and uploaded as they are; no chain is built for it. An
//! 8-bit cube also keeps its codes (`Environment::rgba8`), which the GPU samples as stored.

use super::environment::{sanitise, Environment, Repairs, Rgba8Levels};
use super::srgb::srgb8_to_linear;
use super::texture::{MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE};
use crate::error::{Error, Result};
use half::f16;
use ktx2::{Format, Reader};
use std::path::Path;

/// How a texel format's RGBA is stored.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Texels {
    Half,
    Float,
    Srgb8,
    Unorm8,
}

impl Texels {
    fn bytes(self) -> usize {
        match self {
            Texels::Half => 8,
            Texels::Float => 16,
            Texels::Srgb8 | Texels::Unorm8 => 4,
        }
    }
}

const FORMATS: &str = "R16G16B16A16_SFLOAT, R32G32B32A32_SFLOAT, R8G8B8A8_SRGB or R8G8B8A8_UNORM";

/// The texel formats blinn reads.
fn texel_kind(format: Option<Format>) -> std::result::Result<Texels, String> {
    match format {
        Some(Format::R16G16B16A16_SFLOAT) => Ok(Texels::Half),
        Some(Format::R32G32B32A32_SFLOAT) => Ok(Texels::Float),
        Some(Format::R8G8B8A8_SRGB) => Ok(Texels::Srgb8),
        Some(Format::R8G8B8A8_UNORM) => Ok(Texels::Unorm8),
        Some(Format::BC6H_UFLOAT_BLOCK | Format::BC6H_SFLOAT_BLOCK) => Err(format!(
            "is BC6H; blinn reads KTX2 environments as {FORMATS} (it has no BC6H decoder for the CPU side, which \
                 the references and the lat-long resampling read)"
        )),
        None => Err(format!("has no texel format (a Basis Universal texture?); an environment is {FORMATS}")),
        Some(other) => Err(format!("is {other:?}; blinn reads KTX2 environments as {FORMATS}")),
    }
}

/// Linear RGB of every RGBA texel: little-endian halves or floats, or 8-bit codes.
fn rgb_texels(data: &[u8], kind: Texels) -> Vec<[f32; 3]> {
    let srgb = srgb8_to_linear();
    let channel = |c: &[u8]| match kind {
        Texels::Half => f16::from_le_bytes([c[0], c[1]]).to_f32(),
        Texels::Float => f32::from_le_bytes([c[0], c[1], c[2], c[3]]),
        Texels::Srgb8 => srgb[c[0] as usize],
        Texels::Unorm8 => f32::from(c[0]) / 255.0,
    };
    let step = kind.bytes() / 4;
    data.chunks_exact(kind.bytes()).map(|t| [channel(&t[0..]), channel(&t[step..]), channel(&t[2 * step..])]).collect()
}

/// Reads a KTX2 environment. `path` names the file in errors.
pub fn load(path: &Path, bytes: &[u8]) -> Result<(Environment, Repairs)> {
    let bad = |m: String| Error::bad_input(path, m);
    let reader = Reader::new(bytes).map_err(|e| bad(format!("not a readable KTX2 file: {e}")))?;
    let header = reader.header();
    let kind = texel_kind(header.format).map_err(|m| bad(format!("its format {m}")))?;
    let bytes_per_texel = kind.bytes();
    if let Some(scheme) = header.supercompression_scheme {
        return Err(bad(format!("its levels are supercompressed ({scheme:?}); blinn reads uncompressed levels")));
    }
    let (w, h, faces) = (header.pixel_width, header.pixel_height, header.face_count);
    if header.pixel_depth > 1 || header.layer_count > 1 || !(faces == 1 || faces == 6) {
        return Err(bad(format!(
            "is {}x{}x{} with {} layers and {faces} faces; an environment is one 2D image or one cube",
            w, h, header.pixel_depth, header.layer_count
        )));
    }
    if w == 0 || h == 0 || w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE || u64::from(w) * u64::from(h) > MAX_IMAGE_PIXELS {
        return Err(bad(format!(
            "its header claims {w}x{h} texels; blinn accepts up to {MAX_IMAGE_SIDE} per side and {MAX_IMAGE_PIXELS} in all"
        )));
    }
    let full_chain = 32 - w.max(h).leading_zeros();
    if header.level_count > full_chain {
        return Err(bad(format!("claims {} mip levels; a {w}x{h} image has at most {full_chain}", header.level_count)));
    }
    let mut levels = Vec::new();
    // An 8-bit cube keeps its codes for the GPU (Rgba8Levels), alpha made opaque.
    let eight_bit = matches!(kind, Texels::Srgb8 | Texels::Unorm8) && faces == 6;
    let mut rgba8 = Vec::new();
    for (l, level) in reader.levels().enumerate() {
        let (lw, lh) = ((w >> l).max(1) as usize, (h >> l).max(1) as usize);
        let want = lw * lh * faces as usize * bytes_per_texel;
        if level.data.len() != want {
            return Err(bad(format!(
                "mip level {l} has {} bytes; {lw}x{lh} x {faces} face(s) take {want}",
                level.data.len()
            )));
        }
        levels.push(rgb_texels(level.data, kind));
        if eight_bit {
            rgba8.extend(level.data.chunks_exact(4).flat_map(|t| [t[0], t[1], t[2], 255]));
        }
    }
    let name = path.display().to_string();
    let mut own_mips = levels.split_off(1);
    let base = levels.pop().ok_or_else(|| bad("has no mip levels".into()))?;
    let (mut env, mut repairs) = if faces == 6 {
        if w != h {
            return Err(bad(format!("its cube faces are {w}x{h}; they must be square")));
        }
        let per_face = (w as usize) * (h as usize);
        Environment::faces(&name, w, base.chunks_exact(per_face).map(<[_]>::to_vec).collect())?
    } else {
        Environment::lat_long(&name, w, h, base)?
    };
    for level in &mut own_mips {
        sanitise(level, &mut repairs);
    }
    env.own_mips = own_mips;
    env.rgba8 = eight_bit.then(|| Rgba8Levels { srgb: kind == Texels::Srgb8, bytes: rgba8 });
    Ok((env, repairs))
}
