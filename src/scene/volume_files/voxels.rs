//! What every volume reader ends in: the stored voxels decoded into values normalised over
//! their type's range, and the grid placed in the world (`VolumeFile`); and the helpers the
//! readers share (reading, gunzip, the voxel count, JSON number lists).

use crate::error::{Error, Result};
use crate::scene::volume::{VolumeData, VolumeFormat};
use glam::{DMat3, DVec3};
use std::path::Path;

/// The most voxels a volume may have (a 1024 x 1024 x 256 grid): more is a mistake, not data.
pub const MAX_VOXELS: u64 = 1 << 28;

/// How voxels are stored in the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VoxelType {
    U8,
    U16,
    I16,
    F32,
}

impl VoxelType {
    pub fn bytes(self) -> usize {
        match self {
            VoxelType::U8 => 1,
            VoxelType::U16 | VoxelType::I16 => 2,
            VoxelType::F32 => 4,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            VoxelType::U8 => "u8",
            VoxelType::U16 => "u16",
            VoxelType::I16 => "i16",
            VoxelType::F32 => "f32",
        }
    }

    /// The value a stored voxel stands for, over the type's range: 0..1 for the integers.
    fn normalise(self, v: f64) -> f64 {
        match self {
            VoxelType::U8 => v / 255.0,
            VoxelType::U16 => v / 65535.0,
            VoxelType::I16 => (v + 32768.0) / 65535.0,
            VoxelType::F32 => v,
        }
    }

    /// The GPU format that holds the normalised values exactly enough: R8 for u8 (exact),
    /// R32F for the rest (a 16-bit float would merge neighbouring 16-bit values).
    fn format(self) -> VolumeFormat {
        match self {
            VoxelType::U8 => VolumeFormat::R8,
            _ => VolumeFormat::R32F,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Endian {
    Little,
    Big,
}

/// A volume and where its grid lies: voxel (i, j, k)'s centre is at
/// origin + direction * (spacing * (i, j, k)), in the file's units; the direction's columns
/// are normalised.
#[derive(Clone, Debug)]
pub struct VolumeFile {
    pub data: VolumeData,
    pub stored: VoxelType,
    pub spacing: DVec3,
    /// Columns: the unit directions of the i, j and k axes.
    pub direction: DMat3,
    pub origin: DVec3,
    /// The smallest and largest stored value (before normalising).
    pub stored_range: (f64, f64),
}

impl VolumeFile {
    /// The world-space box of the voxels' cells (each voxel's centre +- half a spacing) as a
    /// matrix from the unit cube [0, 1]^3, which is also the volume's texture coordinates.
    pub fn box_matrix(&self) -> glam::DMat4 {
        let dims = DVec3::new(f64::from(self.data.width), f64::from(self.data.height), f64::from(self.data.depth));
        let corner = self.origin - self.direction * (self.spacing * 0.5);
        let axes = DMat3::from_cols(
            self.direction.x_axis * self.spacing.x * dims.x,
            self.direction.y_axis * self.spacing.y * dims.y,
            self.direction.z_axis * self.spacing.z * dims.z,
        );
        glam::DMat4::from_cols(
            axes.x_axis.extend(0.0),
            axes.y_axis.extend(0.0),
            axes.z_axis.extend(0.0),
            corner.extend(1.0),
        )
    }
}

/// Checks dims and returns the voxel count.
pub(super) fn voxel_count(path: &Path, field: &str, dims: [u64; 3]) -> Result<usize> {
    if dims.contains(&0) {
        return Err(Error::bad_input(path, format!("{field}: {dims:?} has a zero size")));
    }
    let count = dims.iter().try_fold(1u64, |n, &d| n.checked_mul(d));
    match count {
        Some(n) if n <= MAX_VOXELS => Ok(n as usize),
        _ => Err(Error::bad_input(
            path,
            format!("{field}: {dims:?} is more than the {MAX_VOXELS} voxels blinn reads (or overflows)"),
        )),
    }
}

/// The voxels `bytes` holds as normalised f32, after checking it holds exactly `dims` of
/// them; NaN and infinite voxels are refused (the transfer function has no value for them).
#[allow(clippy::too_many_arguments)]
pub(super) fn decode(
    path: &Path,
    name: &str,
    bytes: &[u8],
    (dims, stored, endian): ([u64; 3], VoxelType, Endian),
    (spacing, direction, origin): (DVec3, DMat3, DVec3),
) -> Result<VolumeFile> {
    let count = voxel_count(path, "dims", dims)?;
    let want = count * stored.bytes();
    if bytes.len() != want {
        let what = if bytes.len() < want { "truncated?" } else { "more than the dims hold" };
        return Err(Error::bad_input(
            path,
            format!("the data has {} bytes; {dims:?} {} voxels need {want} ({what})", bytes.len(), stored.name()),
        ));
    }
    if !(spacing.is_finite() && spacing.min_element() > 0.0) {
        return Err(Error::bad_input(path, format!("spacing: {spacing} must be positive and finite")));
    }
    if !(direction.is_finite() && origin.is_finite()) || direction.determinant().abs() < 1e-9 {
        return Err(Error::bad_input(path, "direction and origin must be finite, the directions independent"));
    }
    // Direction cosines are unit vectors; files round them (headsq's 0.866 for cos 30
    // degrees), which would otherwise scale the spacing by their length.
    let direction =
        DMat3::from_cols(direction.x_axis.normalize(), direction.y_axis.normalize(), direction.z_axis.normalize());
    let word = |chunk: &[u8]| -> [u8; 4] {
        let mut w = [0u8; 4];
        w[..chunk.len()].copy_from_slice(chunk);
        if endian == Endian::Big {
            w[..chunk.len()].reverse();
        }
        w
    };
    let mut texels = Vec::with_capacity(count);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, chunk) in bytes.chunks_exact(stored.bytes()).enumerate() {
        let w = word(chunk);
        let v = match stored {
            VoxelType::U8 => f64::from(w[0]),
            VoxelType::U16 => f64::from(u16::from_le_bytes([w[0], w[1]])),
            VoxelType::I16 => f64::from(i16::from_le_bytes([w[0], w[1]])),
            VoxelType::F32 => f64::from(f32::from_le_bytes(w)),
        };
        if !v.is_finite() {
            let (x, y) = (i as u64 % dims[0], i as u64 / dims[0] % dims[1]);
            let z = i as u64 / (dims[0] * dims[1]);
            return Err(Error::bad_input(path, format!("voxel ({x}, {y}, {z}) is {v}: every voxel must be finite")));
        }
        lo = lo.min(v);
        hi = hi.max(v);
        texels.push(stored.normalise(v) as f32);
    }
    let [width, height, depth] = dims.map(|d| d as u32);
    let data = VolumeData { name: name.into(), width, height, depth, format: stored.format(), texels };
    Ok(VolumeFile { data, stored, spacing, direction, origin, stored_range: (lo, hi) })
}

/// Reads gzip data, refusing more than `limit` bytes out (a small file must not expand
/// without end).
pub(super) fn gunzip(path: &Path, compressed: &[u8], limit: usize) -> Result<Vec<u8>> {
    use std::io::Read;
    let mut out = Vec::with_capacity(limit.min(1 << 30));
    flate2::read::GzDecoder::new(compressed)
        .take(limit as u64 + 1)
        .read_to_end(&mut out)
        .map_err(|e| Error::bad_input(path, format!("the gzip data does not decompress: {e}")))?;
    Ok(out)
}

/// `json[field]` as N numbers (None when absent), refused naming the file and field when it
/// is anything else.
pub(super) fn numbers<const N: usize>(path: &Path, json: &serde_json::Value, field: &str) -> Result<Option<[f64; N]>> {
    let Some(value) = json.get(field) else { return Ok(None) };
    let bad = || Error::bad_input(path, format!("{field}: must be a list of {N} numbers, got {value}"));
    let list = value.as_array().filter(|a| a.len() == N).ok_or_else(bad)?;
    let mut out = [0.0; N];
    for (o, v) in out.iter_mut().zip(list) {
        *o = v.as_f64().ok_or_else(bad)?;
    }
    Ok(Some(out))
}

pub(super) fn read(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| Error::bad_input(path, format!("cannot read it: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_type_normalises_over_its_range_in_either_byte_order() {
        let path = Path::new("t");
        let frame = (DVec3::ONE, DMat3::IDENTITY, DVec3::ZERO);
        let cases: [(VoxelType, Endian, Vec<u8>, [f32; 2]); 5] = [
            (VoxelType::U8, Endian::Little, vec![0, 255], [0.0, 1.0]),
            (VoxelType::U16, Endian::Little, vec![0, 0, 255, 255], [0.0, 1.0]),
            (VoxelType::U16, Endian::Big, vec![0, 1, 0, 0], [1.0 / 65535.0, 0.0]),
            (VoxelType::I16, Endian::Little, vec![0, 0x80, 0xff, 0x7f], [0.0, 1.0]),
            (VoxelType::F32, Endian::Big, [0.5f32.to_be_bytes(), 2.0f32.to_be_bytes()].concat(), [0.5, 2.0]),
        ];
        for (stored, endian, bytes, want) in cases {
            let v = decode(path, "t", &bytes, ([2, 1, 1], stored, endian), frame).unwrap();
            assert_eq!(v.data.texels, want, "{stored:?} {endian:?}");
        }
    }

    #[test]
    fn wrong_sizes_zero_dims_overflow_and_nan_are_refused_naming_the_problem() {
        let path = Path::new("t");
        let frame = (DVec3::ONE, DMat3::IDENTITY, DVec3::ZERO);
        let err = |bytes: &[u8], dims: [u64; 3], stored| {
            decode(path, "t", bytes, (dims, stored, Endian::Little), frame).err().unwrap().to_string()
        };
        assert!(err(&[0; 7], [2, 2, 2], VoxelType::U8).contains("truncated"));
        assert!(err(&[0; 9], [2, 2, 2], VoxelType::U8).contains("more than the dims hold"));
        assert!(err(&[], [0, 2, 2], VoxelType::U8).contains("zero size"));
        assert!(err(&[], [1 << 40, 1 << 40, 1 << 40], VoxelType::U8).contains("overflows"));
        assert!(err(&f32::NAN.to_le_bytes(), [1, 1, 1], VoxelType::F32).contains("voxel (0, 0, 0) is NaN"));
        let flat = (DVec3::ONE, DMat3::from_cols(DVec3::X, DVec3::X, DVec3::Z), DVec3::ZERO);
        assert!(decode(path, "t", &[0], ([1, 1, 1], VoxelType::U8, Endian::Little), flat).is_err());
    }

    #[test]
    fn the_box_covers_every_cell_along_the_directions() {
        let path = Path::new("t");
        let turn = DMat3::from_rotation_z(30f64.to_radians());
        let frame = (DVec3::new(3.2, 3.2, 1.5), turn, DVec3::new(1.0, 2.0, 3.0));
        let v = decode(path, "t", &[0; 4 * 4 * 2], ([4, 4, 2], VoxelType::U8, Endian::Little), frame).unwrap();
        let m = v.box_matrix();
        // Voxel (0, 0, 0)'s centre is half a texel in from the box's corner.
        let first = m.transform_point3(DVec3::new(0.125, 0.125, 0.25));
        assert!((first - v.origin).length() < 1e-12, "{first}");
        // The k axis spans 2 x 1.5 along z.
        assert!((m.transform_vector3(DVec3::Z) - DVec3::new(0.0, 0.0, 3.0)).length() < 1e-12);
        // The i axis is turned 30 degrees about z.
        let i = m.transform_vector3(DVec3::X).normalize();
        assert!((i - DVec3::new(0.866_025, 0.5, 0.0)).length() < 1e-5, "{i}");
    }
}
