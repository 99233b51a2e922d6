//! A volume in a scene, for volume rendering: its voxels (values normalised, see
//! scene::volume_files), the box they fill in the world, and how they look: a transfer
//! function from value to colour and opacity, density, brightness, the lookup's offset
//! and scale, and whether its samples are lit.

use super::volume::VolumeData;
use glam::{DMat4, Vec4};
use std::path::Path;

/// The most points a transfer function may have (the volume shader's array).
pub const MAX_TRANSFER_POINTS: usize = 16;

#[derive(Clone, Debug, PartialEq)]
pub struct VolumeLook {
    /// (x, RGBA) points sorted by x: linear between them, clamped outside.
    pub transfer: Vec<(f32, Vec4)>,
    /// Opacity per sample = transfer alpha * density.
    pub density: f32,
    /// The composited colour is multiplied by it.
    pub brightness: f32,
    /// The transfer function is read at (value - offset) * scale.
    pub offset: f32,
    pub scale: f32,
    /// Blinn-Phong lighting of each sample by the scene's lights; None: the transfer
    /// function's colour as it is (emission only).
    pub shading: Option<VolumeShading>,
}

/// Blinn-Phong for a volume's samples (docs/volumes.md, Shading): the normal is the value's
/// gradient (central differences one voxel apart), turned to face the viewer; ka and kd are
/// the transfer function's colour, ks this grey specular, p this exponent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeShading {
    pub specular: f32,
    pub shininess: f32,
}

impl Default for VolumeShading {
    fn default() -> Self {
        VolumeShading { specular: 0.25, shininess: 32.0 }
    }
}

impl Default for VolumeLook {
    /// A grey ramp, transparent at 0 and half opaque at 1.
    fn default() -> Self {
        VolumeLook {
            transfer: vec![(0.0, Vec4::ZERO), (1.0, Vec4::new(1.0, 1.0, 1.0, 0.5))],
            density: 1.0,
            brightness: 1.0,
            offset: 0.0,
            scale: 1.0,
            shading: None,
        }
    }
}

impl VolumeLook {
    /// CUDA volumeRender's transfer function (nine texels with linear filtering: point i at
    /// (i + 0.5) / 9), density 0.05 and brightness 1.
    pub fn cuda_volume_render() -> VolumeLook {
        let rgba = [
            [0.0, 0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 1.0],
            [1.0, 0.5, 0.0, 1.0],
            [1.0, 1.0, 0.0, 1.0],
            [0.0, 1.0, 0.0, 1.0],
            [0.0, 1.0, 1.0, 1.0],
            [0.0, 0.0, 1.0, 1.0],
            [1.0, 0.0, 1.0, 1.0],
            [0.0, 0.0, 0.0, 0.0],
        ];
        VolumeLook {
            transfer: rgba.iter().enumerate().map(|(i, c)| ((i as f32 + 0.5) / 9.0, Vec4::from_array(*c))).collect(),
            density: 0.05,
            ..VolumeLook::default()
        }
    }
}

#[derive(Clone, Debug)]
pub struct SceneVolume {
    pub name: String,
    pub data: VolumeData,
    /// The unit cube of texture coordinates to the world (voxel i's centre at (i + 0.5) / n).
    pub box_matrix: DMat4,
    pub look: VolumeLook,
}

/// A transfer function file: [[x, r, g, b, a], ...], x increasing.
pub fn read_transfer(path: &Path) -> crate::error::Result<Vec<(f32, Vec4)>> {
    let bad = |reason: String| crate::error::Error::bad_input(path, reason);
    let text = std::fs::read(path).map_err(|e| bad(format!("cannot read it: {e}")))?;
    let json: serde_json::Value = serde_json::from_slice(&text).map_err(|e| bad(format!("not JSON: {e}")))?;
    let list = json.as_array().ok_or_else(|| bad("must be a list of [x, r, g, b, a] points".into()))?;
    if list.is_empty() || list.len() > MAX_TRANSFER_POINTS {
        return Err(bad(format!("has {} points; 1 to {MAX_TRANSFER_POINTS} are allowed", list.len())));
    }
    let mut points = Vec::new();
    for (i, p) in list.iter().enumerate() {
        let v: Option<Vec<f32>> = p
            .as_array()
            .filter(|a| a.len() == 5)
            .and_then(|a| a.iter().map(|x| x.as_f64().map(|x| x as f32)).collect());
        let v = v
            .filter(|v| v.iter().all(|x| x.is_finite()))
            .ok_or_else(|| bad(format!("point {i}: {p} is not [x, r, g, b, a]")))?;
        if points.last().is_some_and(|(x, _): &(f32, Vec4)| v[0] < *x) {
            return Err(bad(format!("point {i}: x = {} comes before the point above it", v[0])));
        }
        points.push((v[0], Vec4::new(v[1], v[2], v[3], v[4])));
    }
    Ok(points)
}
