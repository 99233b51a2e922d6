//! `scenes[i].extras.blinn.volumes`: volumes a glTF scene places in the world,
//! `[{"file": "bucky/Bucky.json", "matrix": [16 numbers] | "translation"/"rotation"/"scale",
//!    "transfer": [[x, r, g, b, a], ...], "density": d, "brightness": b,
//!    "transfer_offset": o, "transfer_scale": s, "shading": {"specular": ks, "shininess": p}}]`
//! (the lookup at (v - o) * s; "shading", with either field or none, lights the samples).
//! `file` is relative to the glTF file; the transform (glTF's conventions:
//! a column-major matrix, or TRS with an [x, y, z, w] quaternion) places the volume's own
//! grid (its file's origin, spacing and direction) in the scene.

use crate::scene::volume_files;
use crate::scene::volume_look::{SceneVolume, VolumeLook, VolumeShading, MAX_TRANSFER_POINTS};
use glam::{DMat4, DQuat, DVec3, Vec4};
use serde_json::Value;
use std::path::Path;

fn numbers(value: &Value, n: usize) -> Option<Vec<f64>> {
    let list = value.as_array().filter(|a| a.len() == n)?;
    let v: Option<Vec<f64>> = list.iter().map(Value::as_f64).collect();
    v.filter(|v| v.iter().all(|x| x.is_finite()))
}

fn transform(entry: &Value, field: &str) -> Result<DMat4, String> {
    if let Some(m) = entry.get("matrix") {
        let m = numbers(m, 16).ok_or(format!("{field}.matrix: must be 16 finite numbers"))?;
        return Ok(DMat4::from_cols_slice(&m));
    }
    let get = |name: &str, n: usize, default: Vec<f64>| match entry.get(name) {
        None => Ok(default),
        Some(v) => numbers(v, n).ok_or(format!("{field}.{name}: must be {n} finite numbers")),
    };
    let t = get("translation", 3, vec![0.0; 3])?;
    let r = get("rotation", 4, vec![0.0, 0.0, 0.0, 1.0])?;
    let s = get("scale", 3, vec![1.0; 3])?;
    let rotation = DQuat::from_xyzw(r[0], r[1], r[2], r[3]);
    if (rotation.length() - 1.0).abs() > 1e-3 {
        return Err(format!("{field}.rotation: must be a unit quaternion [x, y, z, w]"));
    }
    Ok(DMat4::from_scale_rotation_translation(DVec3::from_slice(&s), rotation.normalize(), DVec3::from_slice(&t)))
}

fn look(entry: &Value, field: &str) -> Result<VolumeLook, String> {
    let mut look = VolumeLook::default();
    if let Some(points) = entry.get("transfer") {
        let list = points
            .as_array()
            .filter(|l| !l.is_empty() && l.len() <= MAX_TRANSFER_POINTS)
            .ok_or(format!("{field}.transfer: must be a list of 1 to {MAX_TRANSFER_POINTS} [x, r, g, b, a] points"))?;
        look.transfer.clear();
        for (i, p) in list.iter().enumerate() {
            let v = numbers(p, 5).ok_or(format!("{field}.transfer[{i}]: must be [x, r, g, b, a]"))?;
            if look.transfer.last().is_some_and(|(x, _)| (v[0] as f32) < *x) {
                return Err(format!("{field}.transfer[{i}]: x comes before the point above it"));
            }
            look.transfer.push((v[0] as f32, Vec4::new(v[1] as f32, v[2] as f32, v[3] as f32, v[4] as f32)));
        }
    }
    for (name, slot) in [
        ("density", &mut look.density),
        ("brightness", &mut look.brightness),
        ("transfer_offset", &mut look.offset),
        ("transfer_scale", &mut look.scale),
    ] {
        if let Some(v) = entry.get(name) {
            *slot =
                v.as_f64().filter(|x| x.is_finite()).ok_or(format!("{field}.{name}: must be a finite number"))? as f32;
        }
    }
    if look.density < 0.0 {
        return Err(format!("{field}.density: must be 0 or more"));
    }
    if let Some(shading) = entry.get("shading") {
        look.shading = Some(shading_of(shading, &format!("{field}.shading"))?);
    }
    Ok(look)
}

fn shading_of(value: &Value, field: &str) -> Result<VolumeShading, String> {
    let object =
        value.as_object().ok_or(format!("{field}: must be an object {{\"specular\": ks, \"shininess\": p}}"))?;
    let mut shading = VolumeShading::default();
    for (name, slot) in [("specular", &mut shading.specular), ("shininess", &mut shading.shininess)] {
        if let Some(v) = object.get(name) {
            *slot = v
                .as_f64()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .ok_or(format!("{field}.{name}: must be a number, 0 or more"))? as f32;
        }
    }
    Ok(shading)
}

/// The volumes of `scene`'s extras; `base` is the glTF file's folder. Errors are
/// (element, reason); a volume file's own errors come back as they are.
pub fn volumes_of(scene: Option<&gltf::Scene>, base: &Path) -> crate::Result<Result<Vec<SceneVolume>, String>> {
    let Some(raw) = scene.and_then(|s| s.extras().as_ref()) else { return Ok(Ok(Vec::new())) };
    let value: Value = match serde_json::from_str(raw.get()) {
        Ok(v) => v,
        Err(e) => return Ok(Err(format!("extras: {e}"))),
    };
    let Some(list) = value.get("blinn").and_then(|b| b.get("volumes")) else { return Ok(Ok(Vec::new())) };
    let Some(list) = list.as_array() else { return Ok(Err("extras.blinn.volumes: must be a list".into())) };
    let mut out = Vec::new();
    for (i, entry) in list.iter().enumerate() {
        let field = format!("extras.blinn.volumes[{i}]");
        let Some(file) = entry.get("file").and_then(Value::as_str).filter(|f| !f.is_empty()) else {
            return Ok(Err(format!("{field}.file: must be a path")));
        };
        let placed = match (transform(entry, &field), look(entry, &field)) {
            (Ok(t), Ok(l)) => (t, l),
            (Err(e), _) | (_, Err(e)) => return Ok(Err(e)),
        };
        let loaded = volume_files::load(&base.join(file))?;
        let name = loaded.data.name.clone();
        out.push(SceneVolume { name, box_matrix: placed.0 * loaded.box_matrix(), data: loaded.data, look: placed.1 });
    }
    Ok(Ok(out))
}
