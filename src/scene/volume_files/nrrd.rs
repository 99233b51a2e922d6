//! NRRD (teem's "nearly raw raster data"): a text header of `field: value` lines after a
//! `NRRD000N` magic line, ended by a blank line, then the data (or, with `data file`, in a
//! file of its own: a detached .nhdr header). The fields CT and scientific volumes use:
//! `type`, `dimension` (3), `sizes`, `encoding` (raw, gzip), `endian`, `spacings`, `space
//! directions`, `space origin`, `data file`. `#` lines are comments; `key:=value` lines are
//! key/value pairs, ignored.

use super::voxels::{decode, gunzip, read, voxel_count, Endian, VolumeFile, VoxelType};
use crate::error::{Error, Result};
use glam::{DMat3, DVec3};
use std::path::Path;

fn voxel_type(path: &Path, value: &str) -> Result<VoxelType> {
    Ok(match value {
        "uchar" | "unsigned char" | "uint8" | "uint8_t" => VoxelType::U8,
        "ushort" | "unsigned short" | "unsigned short int" | "uint16" | "uint16_t" => VoxelType::U16,
        "short" | "short int" | "signed short" | "signed short int" | "int16" | "int16_t" => VoxelType::I16,
        "float" => VoxelType::F32,
        other => {
            return Err(Error::bad_input(
                path,
                format!("type: '{other}' is not one blinn reads (uchar, short, ushort, float)"),
            ))
        }
    })
}

/// "(1,0,0) (0,1,0) (0,0,1)": three vectors.
fn vectors(path: &Path, field: &str, value: &str) -> Result<Vec<DVec3>> {
    let bad = || Error::bad_input(path, format!("{field}: '{value}' is not three (x,y,z) vectors"));
    let vectors: Vec<DVec3> = value
        .split(')')
        .map(|part| part.trim().trim_start_matches('(').trim())
        .filter(|part| !part.is_empty())
        .map(|part| {
            let v: Vec<f64> =
                part.split(',').map(|n| n.trim().parse::<f64>()).collect::<std::result::Result<_, _>>().ok()?;
            (v.len() == 3).then(|| DVec3::new(v[0], v[1], v[2]))
        })
        .collect::<Option<_>>()
        .ok_or_else(bad)?;
    Ok(vectors)
}

fn three_numbers<T: std::str::FromStr>(path: &Path, field: &str, value: &str) -> Result<[T; 3]> {
    let parts: Vec<T> = value
        .split_whitespace()
        .map(str::parse::<T>)
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| Error::bad_input(path, format!("{field}: '{value}' is not numbers")))?;
    <[T; 3]>::try_from(parts).map_err(|_| Error::bad_input(path, format!("{field}: '{value}' must be three numbers")))
}

pub fn load(path: &Path) -> Result<VolumeFile> {
    let bytes = read(path)?;
    if !bytes.starts_with(b"NRRD000") {
        return Err(Error::bad_input(path, "not NRRD: the file must start with NRRD0001 to NRRD0005"));
    }
    // The header ends at the first empty line.
    let end = bytes.windows(2).position(|w| w == b"\n\n");
    let header_end = end.map_or(bytes.len(), |e| e + 1);
    let header =
        std::str::from_utf8(&bytes[..header_end]).map_err(|_| Error::bad_input(path, "the header is not text"))?;
    let (mut stored, mut dims, mut encoding, mut endian) = (None, None, "raw".to_string(), Endian::Little);
    let (mut spacing, mut directions, mut origin, mut data_file) = (None, None, DVec3::ZERO, None);
    for line in header.lines().skip(1) {
        let line = line.trim_end();
        if line.is_empty() || line.starts_with('#') || line.contains(":=") {
            continue;
        }
        let Some((field, value)) = line.split_once(':') else {
            return Err(Error::bad_input(path, format!("header line '{line}' is not 'field: value'")));
        };
        let value = value.trim();
        match field.trim() {
            "type" => stored = Some(voxel_type(path, value)?),
            "dimension" if value != "3" => {
                return Err(Error::bad_input(path, format!("dimension: {value}; a volume has 3")));
            }
            "sizes" => dims = Some(three_numbers::<u64>(path, "sizes", value)?),
            "encoding" => encoding = value.to_string(),
            "endian" => {
                endian = match value {
                    "little" => Endian::Little,
                    "big" => Endian::Big,
                    other => {
                        return Err(Error::bad_input(path, format!("endian: '{other}' is neither little nor big")))
                    }
                }
            }
            "spacings" => spacing = Some(DVec3::from(three_numbers::<f64>(path, "spacings", value)?)),
            "space directions" => {
                let v = vectors(path, "space directions", value)?;
                if v.len() != 3 {
                    return Err(Error::bad_input(path, format!("space directions: '{value}' must have three vectors")));
                }
                directions = Some(v);
            }
            "space origin" => {
                origin = *vectors(path, "space origin", value)?
                    .first()
                    .ok_or_else(|| Error::bad_input(path, "space origin: missing its (x,y,z)"))?
            }
            "data file" | "datafile" => data_file = Some(value.to_string()),
            _ => {}
        }
    }
    let stored = stored.ok_or_else(|| Error::bad_input(path, "type: missing"))?;
    let dims = dims.ok_or_else(|| Error::bad_input(path, "sizes: missing"))?;
    // Space directions carry the spacing in their lengths.
    let (spacing, direction) = match directions {
        Some(v) => {
            let lengths = DVec3::new(v[0].length(), v[1].length(), v[2].length());
            if lengths.min_element() <= 0.0 {
                return Err(Error::bad_input(path, "space directions: a zero vector"));
            }
            (lengths, DMat3::from_cols(v[0] / lengths.x, v[1] / lengths.y, v[2] / lengths.z))
        }
        None => (spacing.unwrap_or(DVec3::ONE), DMat3::IDENTITY),
    };
    let count = voxel_count(path, "sizes", dims)?;
    let (data_path, payload) = match &data_file {
        Some(name) => {
            let p = path.parent().unwrap_or(Path::new(".")).join(name);
            let b = read(&p)?;
            (p, b)
        }
        None if end.is_some() => (path.to_path_buf(), bytes[header_end + 1..].to_vec()),
        None => return Err(Error::bad_input(path, "the header has no blank line before the data")),
    };
    let want = count * stored.bytes();
    let voxels = match encoding.as_str() {
        "raw" => payload,
        "gzip" | "gz" => gunzip(&data_path, &payload, want)?,
        other => return Err(Error::bad_input(path, format!("encoding: '{other}' is not raw or gzip"))),
    };
    let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("volume");
    decode(&data_path, name, &voxels, (dims, stored, endian), (spacing, direction, origin))
}
