//! Volumes read from files for volume rendering: raw voxels with a JSON sidecar (raw.rs),
//! NRRD with raw or gzip data (nrrd.rs), and vtk.js image folders (vti.rs). Every reader ends
//! in `decode`, which turns the stored voxels into values normalised over the type's range
//! (u8 / 255; u16 / 65535; i16 (v + 32768) / 65535; f32 as stored), and in `VolumeFile`,
//! which places the grid in the world: origin, spacing and direction as the file gives them.
//! Bad input is refused naming the file and the field (exit code 2), before anything is
//! written.

mod nrrd;
mod raw;
mod voxels;
mod vti;

use crate::error::{Error, Result};
use std::path::Path;
pub use voxels::{Endian, VolumeFile, VoxelType, MAX_VOXELS};

/// Reads a volume: `.json` (a raw file's sidecar), `.nrrd` or `.nhdr`, or a vtk.js `.vti`
/// folder (its index.json and data/).
pub fn load(path: &Path) -> Result<VolumeFile> {
    if path.is_dir() {
        return vti::load(path);
    }
    if !path.exists() {
        return Err(Error::bad_input(path, "no such file"));
    }
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("json") => raw::load(path),
        Some("nrrd" | "nhdr") => nrrd::load(path),
        _ => Err(Error::bad_input(
            path,
            "not a volume blinn reads: a raw file's .json sidecar, a .nrrd or .nhdr, or a vtk.js .vti folder",
        )),
    }
}
