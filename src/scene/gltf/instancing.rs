//! EXT_mesh_gpu_instancing: a node that draws its mesh once per instance, each instance's
//! TRANSLATION, ROTATION and SCALE (any of them; the others default) applied before the
//! node's own transform. The instances become scene instances one after another, so that
//! crate::scene::draw_batches draws each primitive's instances in one instanced draw.

use super::accessor::{read_floats, Floats};
use super::element::ElementError;
use glam::{Mat4, Quat, Vec3};
use gltf::accessor::{DataType, Dimensions};
use serde_json::Value;

pub const EXTENSION: &str = "EXT_mesh_gpu_instancing";

/// The most instances blinn accepts in one file: each is a scene instance with its own
/// draw constants, and a million is already far beyond what a frame shows.
pub const MAX_INSTANCES: usize = 1 << 20;

/// The instance transforms of `node`, local to the node (the node's world transform goes on
/// the left); `None` where the node does not use the extension.
pub fn transforms(
    document: &gltf::Document,
    node: &gltf::Node,
    buffers: &[Vec<u8>],
    quantized: bool,
) -> Result<Option<Vec<Mat4>>, ElementError> {
    let Some(ext) = node.extension_value(EXTENSION) else { return Ok(None) };
    let element = format!("nodes[{}].extensions.{EXTENSION}", node.index());
    let attributes = ext
        .get("attributes")
        .and_then(Value::as_object)
        .ok_or_else(|| (element.clone(), "has no attributes object".to_string()))?;
    let read = |name: &str| -> Result<Option<Floats>, ElementError> {
        let Some(index) = attributes.get(name) else { return Ok(None) };
        let path = format!("{element}.attributes.{name}");
        let accessor = index
            .as_u64()
            .and_then(|i| document.accessors().nth(i as usize))
            .ok_or_else(|| (path.clone(), format!("{index} is not an accessor of the file")))?;
        check_type(name, &accessor, quantized).map_err(|e| (path.clone(), e))?;
        read_floats(&accessor, buffers).map(Some).map_err(|e| (path, e))
    };
    let translation = read("TRANSLATION")?;
    let rotation = read("ROTATION")?;
    let scale = read("SCALE")?;
    let counts: Vec<(&str, usize)> = [("TRANSLATION", &translation), ("ROTATION", &rotation), ("SCALE", &scale)]
        .into_iter()
        .filter_map(|(name, f)| f.as_ref().map(|f| (name, f.count())))
        .collect();
    let Some(&(first, count)) = counts.first() else {
        return Err((element, "has none of TRANSLATION, ROTATION and SCALE".into()));
    };
    if let Some(&(other, n)) = counts.iter().find(|(_, n)| *n != count) {
        return Err((
            element,
            format!("attributes.{other} has {n} elements but {first} has {count}: one per instance"),
        ));
    }
    if count > MAX_INSTANCES {
        return Err((element, format!("{count} instances, more than blinn accepts ({MAX_INSTANCES})")));
    }
    let vec3 =
        |f: &Option<Floats>, i: usize, default: Vec3| f.as_ref().map_or(default, |f| Vec3::from_slice(f.element(i)));
    let mut out = Vec::with_capacity(count);
    for i in 0..count {
        let t = vec3(&translation, i, Vec3::ZERO);
        let s = vec3(&scale, i, Vec3::ONE);
        // Quantized rotations are unit quaternions only to the integers' precision.
        let r = rotation.as_ref().map_or(Quat::IDENTITY, |f| Quat::from_slice(f.element(i)).normalize());
        let m = Mat4::from_scale_rotation_translation(s, r, t);
        if !m.is_finite() {
            return Err((element, format!("instance {i}'s transform is not finite (NaN, Inf or a zero rotation)")));
        }
        out.push(m);
    }
    Ok(Some(out))
}

/// The extension's rule for each attribute's accessor: VEC3 TRANSLATION and SCALE and VEC4
/// ROTATION, FLOAT, or for ROTATION normalized signed byte or short; with
/// KHR_mesh_quantization also signed byte and short TRANSLATION and SCALE, normalized or not.
fn check_type(name: &str, accessor: &gltf::Accessor, quantized: bool) -> Result<(), String> {
    let (t, normalized) = (accessor.data_type(), accessor.normalized());
    let small_signed = matches!(t, DataType::I8 | DataType::I16);
    let (dimensions, allowed) = match name {
        "ROTATION" => (Dimensions::Vec4, t == DataType::F32 || (normalized && small_signed)),
        _ => (Dimensions::Vec3, t == DataType::F32 || (quantized && small_signed)),
    };
    if accessor.dimensions() != dimensions || !allowed {
        return Err(format!(
            "accessors[{}] is {:?} {}{:?}; {name} must be {dimensions:?} FLOAT{}",
            accessor.index(),
            accessor.dimensions(),
            if normalized { "normalized " } else { "" },
            t,
            match name {
                "ROTATION" => ", or normalized BYTE or SHORT",
                _ if quantized => ", or BYTE or SHORT (KHR_mesh_quantization)",
                _ => " (BYTE or SHORT need KHR_mesh_quantization)",
            }
        ));
    }
    Ok(())
}
