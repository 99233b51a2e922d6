//! A vtk.js image folder (what vtk.js's HttpDataSetReader reads, e.g. headsq.vti):
//! `index.json` with `extent` [i0, i1, j0, j1, k0, k1], `spacing`, `origin`, `direction`
//! (nine numbers, column after column: the i, j and k axes, as gl-matrix stores a mat3) and
//! `pointData.arrays[0].data` naming its scalars: `dataType` (Uint8Array, Uint16Array,
//! Int16Array, Float32Array), `ref.basepath` and `ref.id` (the file `basepath/id`, or
//! `basepath/id.gz` gzip'd), `ref.encode` (LittleEndian or BigEndian) and `size`.

use super::voxels::{decode, gunzip, numbers, read, voxel_count, Endian, VolumeFile, VoxelType};
use crate::error::{Error, Result};
use glam::{DMat3, DVec3};
use serde_json::Value;
use std::path::Path;

pub fn load(folder: &Path) -> Result<VolumeFile> {
    let index = folder.join("index.json");
    if !index.is_file() {
        return Err(Error::bad_input(folder, "a .vti folder needs an index.json"));
    }
    let json: Value =
        serde_json::from_slice(&read(&index)?).map_err(|e| Error::bad_input(&index, format!("not JSON: {e}")))?;
    let extent = numbers::<6>(&index, &json, "extent")?.ok_or_else(|| Error::bad_input(&index, "extent: missing"))?;
    let dims = [0, 2, 4].map(|a| extent[a + 1] - extent[a] + 1.0);
    if dims.iter().any(|d| !(d.is_finite() && *d >= 1.0 && d.fract() == 0.0)) {
        return Err(Error::bad_input(&index, format!("extent: {extent:?} gives no whole, positive sizes")));
    }
    let dims = dims.map(|d| d as u64);
    let spacing = numbers::<3>(&index, &json, "spacing")?.map_or(DVec3::ONE, DVec3::from);
    let origin = numbers::<3>(&index, &json, "origin")?.map_or(DVec3::ZERO, DVec3::from);
    let direction = numbers::<9>(&index, &json, "direction")?.map_or(DMat3::IDENTITY, |d| DMat3::from_cols_array(&d));
    // The image's grid starts at the extent's first index.
    let start = DVec3::new(extent[0], extent[2], extent[4]);
    let origin = origin + direction * (spacing * start);
    let data = &json["pointData"]["arrays"][0]["data"];
    if data.is_null() {
        return Err(Error::bad_input(&index, "pointData.arrays[0].data: missing (the folder has no scalars)"));
    }
    let stored = match data["dataType"].as_str() {
        Some("Uint8Array") => VoxelType::U8,
        Some("Uint16Array") => VoxelType::U16,
        Some("Int16Array") => VoxelType::I16,
        Some("Float32Array") => VoxelType::F32,
        _ => {
            return Err(Error::bad_input(
                &index,
                format!(
                    "pointData.arrays[0].data.dataType: {} is not Uint8Array, Uint16Array, Int16Array or Float32Array",
                    data["dataType"]
                ),
            ))
        }
    };
    if data["numberOfComponents"].as_u64().unwrap_or(1) != 1 {
        return Err(Error::bad_input(&index, "pointData.arrays[0].data.numberOfComponents: blinn reads one"));
    }
    let count = voxel_count(&index, "extent", dims)?;
    if let Some(size) = data["size"].as_u64().filter(|&s| s != count as u64) {
        return Err(Error::bad_input(
            &index,
            format!("pointData.arrays[0].data.size: {size}, but the extent holds {count}"),
        ));
    }
    let reference = &data["ref"];
    let endian = match reference["encode"].as_str() {
        None | Some("LittleEndian") => Endian::Little,
        Some("BigEndian") => Endian::Big,
        Some(other) => {
            return Err(Error::bad_input(&index, format!("ref.encode: '{other}' is not LittleEndian or BigEndian")))
        }
    };
    let id =
        reference["id"].as_str().ok_or_else(|| Error::bad_input(&index, "pointData.arrays[0].data.ref.id: missing"))?;
    let base = folder.join(reference["basepath"].as_str().unwrap_or("data"));
    let (data_path, gzipped) = if base.join(format!("{id}.gz")).is_file() {
        (base.join(format!("{id}.gz")), true)
    } else {
        (base.join(id), false)
    };
    let bytes = read(&data_path)?;
    let voxels = if gzipped { gunzip(&data_path, &bytes, count * stored.bytes())? } else { bytes };
    let name = folder.file_stem().and_then(|s| s.to_str()).unwrap_or("volume");
    decode(&data_path, name, &voxels, (dims, stored, endian), (spacing, direction, origin))
}
