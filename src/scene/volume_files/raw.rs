//! A raw voxel file described by a JSON sidecar:
//! `{"raw": "Bucky_32x32x32_uint8.raw", "dims": [32, 32, 32], "type": "u8",
//!   "spacing": [1, 1, 1], "endian": "little"}`; x fastest. `raw` is relative to the sidecar;
//! spacing defaults to 1 and endian to little; `origin` ([x, y, z]) and `direction` (nine
//! numbers, the i, j and k axes one after the other) are optional.

use super::voxels::{decode, numbers, read, Endian, VolumeFile, VoxelType};
use crate::error::{Error, Result};
use glam::{DMat3, DVec3};
use serde_json::Value;
use std::path::Path;

pub fn load(path: &Path) -> Result<VolumeFile> {
    let text = read(path)?;
    let json: Value =
        serde_json::from_slice(&text).map_err(|e| Error::bad_input(path, format!("the sidecar is not JSON: {e}")))?;
    let field = |name: &str| json.get(name).ok_or_else(|| Error::bad_input(path, format!("{name}: missing")));
    let raw = field("raw")?.as_str().ok_or_else(|| Error::bad_input(path, "raw: must be a file name"))?;
    let dims = field("dims")?;
    let dims = dims
        .as_array()
        .filter(|a| a.len() == 3)
        .and_then(|a| a.iter().map(Value::as_u64).collect::<Option<Vec<u64>>>())
        .ok_or_else(|| Error::bad_input(path, format!("dims: must be three whole numbers, got {dims}")))?;
    let stored = match field("type")?.as_str() {
        Some("u8") => VoxelType::U8,
        Some("u16") => VoxelType::U16,
        Some("i16") => VoxelType::I16,
        Some("f32") => VoxelType::F32,
        _ => return Err(Error::bad_input(path, format!("type: {} is not one of u8, u16, i16, f32", json["type"]))),
    };
    let endian = match json.get("endian").map(|e| e.as_str()) {
        None | Some(Some("little")) => Endian::Little,
        Some(Some("big")) => Endian::Big,
        Some(_) => return Err(Error::bad_input(path, format!("endian: {} is neither little nor big", json["endian"]))),
    };
    let spacing = numbers::<3>(path, &json, "spacing")?.map_or(DVec3::ONE, DVec3::from);
    let origin = numbers::<3>(path, &json, "origin")?.map_or(DVec3::ZERO, DVec3::from);
    let direction = numbers::<9>(path, &json, "direction")?.map_or(DMat3::IDENTITY, |d| DMat3::from_cols_array(&d));
    let data_path = path.parent().unwrap_or(Path::new(".")).join(raw);
    let bytes = read(&data_path)?;
    let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("volume");
    // Errors about the data name the data file; those about the sidecar's fields, the sidecar.
    decode(&data_path, name, &bytes, ([dims[0], dims[1], dims[2]], stored, endian), (spacing, direction, origin))
}
