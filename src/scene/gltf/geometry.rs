//! glTF mesh primitives to blinn meshes: every triangle mode as a triangle list, attributes
//! read and checked, indices validated, NaN/Inf triangles dropped, normals and tangents
//! generated where the file has none.

use super::accessor::{read_floats, read_indices, Floats};
use super::draco;
use super::element::ElementError;
use crate::scene::normals::{vertex_normals_weighted, NormalWeighting};
use crate::scene::tangents::generate_tangents;
use crate::scene::Mesh;
use glam::{Vec2, Vec3, Vec4};
use gltf::mesh::Mode;

/// What the conversion noticed, reported once per file.
#[derive(Default)]
pub struct GeometryNotes {
    pub skipped_points: usize,
    pub skipped_lines: usize,
    pub dropped_nonfinite_triangles: usize,
    pub generated_normals: usize,
    pub generated_tangents: usize,
}

/// One converted primitive and the glTF material it uses (`None`: the default material).
pub struct Primitive {
    pub mesh: Mesh,
    pub material: Option<usize>,
}

/// Where one primitive's attributes come from: the document and its buffers, and whether the
/// file declares KHR_mesh_quantization.
#[derive(Clone, Copy)]
pub struct Source<'a> {
    pub document: &'a gltf::Document,
    pub buffers: &'a [Vec<u8>],
    pub quantized: bool,
}

/// Attribute `semantic` of `prim`, from its Draco stream where that carries it, else from its
/// accessor; checked to have `vertex_count` elements where that is given.
fn attribute(
    prim: &gltf::Primitive,
    semantic: gltf::Semantic,
    source: Source,
    draco: Option<&draco::Decoded>,
    element: &str,
    vertex_count: Option<usize>,
) -> Result<Option<Floats>, ElementError> {
    let Some(accessor) = prim.get(&semantic) else { return Ok(None) };
    let name = format!("{element}.attributes.{}", semantic.to_string());
    check_component_type(&semantic, &accessor, source.quantized).map_err(|e| (name.clone(), e))?;
    let floats = match draco.and_then(|d| d.attribute(&semantic.to_string())) {
        Some(decoded) => decoded.clone(),
        None => read_floats(&accessor, source.buffers).map_err(|e| (name.clone(), e))?,
    };
    if let Some(n) = vertex_count {
        if floats.count() != n {
            return Err((name, format!("has {} elements but POSITION has {n}", floats.count())));
        }
    }
    Ok(Some(floats))
}

/// glTF's rule for an attribute's component type: FLOAT positions, normals and tangents, and
/// FLOAT or normalized unsigned byte and short texture coordinates and colours; with
/// KHR_mesh_quantization also byte and short positions and texture coordinates (normalized
/// or not), and normalized byte and short normals and tangents. Anything else would be read
/// as numbers the file does not mean.
fn check_component_type(semantic: &gltf::Semantic, accessor: &gltf::Accessor, quantized: bool) -> Result<(), String> {
    use gltf::accessor::DataType as T;
    use gltf::Semantic as S;
    let (t, normalized) = (accessor.data_type(), accessor.normalized());
    let small = matches!(t, T::I8 | T::U8 | T::I16 | T::U16);
    let core = match semantic {
        S::Positions | S::Normals | S::Tangents => t == T::F32,
        S::TexCoords(_) | S::Colors(_) => t == T::F32 || (normalized && matches!(t, T::U8 | T::U16)),
        _ => true,
    };
    let with_quantization = match semantic {
        S::Positions | S::TexCoords(_) => small,
        S::Normals | S::Tangents => normalized && matches!(t, T::I8 | T::I16),
        _ => false,
    };
    if core || (quantized && with_quantization) {
        return Ok(());
    }
    let name = match t {
        T::I8 => "BYTE",
        T::U8 => "UNSIGNED_BYTE",
        T::I16 => "SHORT",
        T::U16 => "UNSIGNED_SHORT",
        T::U32 => "UNSIGNED_INT",
        T::F32 => "FLOAT",
    };
    let kind = format!("{}{name}", if normalized { "normalized " } else { "" });
    let why = if with_quantization {
        "which glTF allows only with KHR_mesh_quantization, and the file does not declare it"
    } else {
        "which glTF does not allow here"
    };
    Err(format!("accessors[{}] is {kind}, {why}", accessor.index()))
}

/// Triangle-list indices for `mode` over `indices`; `None` for points and lines.
pub fn triangulate(mode: Mode, indices: &[u32]) -> Option<Vec<u32>> {
    match mode {
        Mode::Triangles => Some(indices[..indices.len() / 3 * 3].to_vec()),
        // glTF: triangle i of a strip is (v_i, v_{i+1+i%2}, v_{i+2-i%2}), so every triangle
        // keeps the strip's winding.
        Mode::TriangleStrip => Some(
            (0..indices.len().saturating_sub(2))
                .flat_map(|i| [indices[i], indices[i + 1 + i % 2], indices[i + 2 - i % 2]])
                .collect(),
        ),
        // Fan triangle i is (v_{i+1}, v_{i+2}, v_0).
        Mode::TriangleFan => Some(
            (0..indices.len().saturating_sub(2)).flat_map(|i| [indices[i + 1], indices[i + 2], indices[0]]).collect(),
        ),
        Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip => None,
    }
}

fn vec3s(f: &Floats) -> Vec<Vec3> {
    (0..f.count()).map(|i| Vec3::from_slice(&f.element(i)[..3])).collect()
}

fn finite_or<T: Copy>(values: Vec<T>, ok: impl Fn(&T) -> bool, default: T) -> Vec<T> {
    values.into_iter().map(|v| if ok(&v) { v } else { default }).collect()
}

/// Converts primitive `p` of mesh `m`; `Ok(None)` when it is skipped (points, lines).
pub fn convert_primitive(
    mesh: &gltf::Mesh,
    prim: &gltf::Primitive,
    source: Source,
    weighting: NormalWeighting,
    needs_tangents: bool,
    notes: &mut GeometryNotes,
) -> Result<Option<Primitive>, ElementError> {
    let element = format!("meshes[{}].primitives[{}]", mesh.index(), prim.index());
    if skips_mode(prim.mode(), notes) {
        return Ok(None);
    }
    let mut draco = draco::decode(source.document, prim, source.buffers, &element)?;
    let positions = read_positions(prim, source, draco.as_ref(), &element)?;
    let n = positions.len();
    let triangles = match draco.as_mut() {
        // A Draco stream decodes to a triangle list, whatever the primitive's mode.
        Some(decoded) => std::mem::take(&mut decoded.indices),
        None => {
            let raw_indices = read_vertex_indices(prim, source.buffers, &element, n)?;
            triangulate(prim.mode(), &raw_indices).unwrap_or_default()
        }
    };
    let indices = drop_nonfinite_triangles(triangles, &positions, notes);
    let positions: Vec<Vec3> = finite_or(positions, |p| p.is_finite(), Vec3::ZERO);

    let attributes = VertexAttributes { prim, source, draco: draco.as_ref(), element: &element, count: n };
    let normals = match attributes.normals()? {
        Some(normals) => normals,
        None => {
            notes.generated_normals += 1;
            vertex_normals_weighted(&positions, &indices, weighting)
        }
    };
    let uv0 = attributes.uv(0)?;
    let uv1 = attributes.uv(1)?;
    let colors = attributes.colors()?;
    let ao = attributes.ao()?;
    let mut tangents = attributes.tangents()?;
    if tangents.is_empty() && needs_tangents && !uv0.is_empty() {
        notes.generated_tangents += 1;
        tangents = generate_tangents(&positions, &normals, &uv0, &indices);
    }
    let name = mesh.name().map_or_else(|| element.clone(), |m| format!("{m}[{}]", prim.index()));
    Ok(Some(Primitive {
        mesh: Mesh { name, positions, normals, tangents, uv0, uv1, colors, ao, indices },
        material: prim.material().index(),
    }))
}

/// Counts a primitive of points or lines in `notes` and says it is skipped.
fn skips_mode(mode: Mode, notes: &mut GeometryNotes) -> bool {
    match mode {
        Mode::Points => {
            notes.skipped_points += 1;
            true
        }
        Mode::Lines | Mode::LineLoop | Mode::LineStrip => {
            notes.skipped_lines += 1;
            true
        }
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan => false,
    }
}

/// The POSITION attribute, which every drawn primitive has, as it is (NaN and Inf included).
fn read_positions(
    prim: &gltf::Primitive,
    source: Source,
    draco: Option<&draco::Decoded>,
    element: &str,
) -> Result<Vec<Vec3>, ElementError> {
    let positions = attribute(prim, gltf::Semantic::Positions, source, draco, element, None)?
        .ok_or_else(|| (element.to_string(), "has no POSITION attribute".to_string()))?;
    if positions.components != 3 {
        return Err((format!("{element}.attributes.POSITION"), "must be VEC3".into()));
    }
    Ok(vec3s(&positions))
}

/// The primitive's indices, each checked against the vertex count `n`; 0..n where it has none.
fn read_vertex_indices(
    prim: &gltf::Primitive,
    buffers: &[Vec<u8>],
    element: &str,
    n: usize,
) -> Result<Vec<u32>, ElementError> {
    let Some(accessor) = prim.indices() else { return Ok((0..n as u32).collect()) };
    let name = format!("{element}.indices");
    let indices = read_indices(&accessor, buffers).map_err(|e| (name.clone(), e))?;
    if let Some((k, &bad)) = indices.iter().enumerate().find(|(_, &i)| i as usize >= n) {
        return Err((name, format!("index {bad} (at {k}) is not below the vertex count {n}")));
    }
    Ok(indices)
}

/// Triangles touching a NaN or Inf position are dropped (and counted); the rest of the mesh stays.
fn drop_nonfinite_triangles(indices: Vec<u32>, positions: &[Vec3], notes: &mut GeometryNotes) -> Vec<u32> {
    let before = indices.len() / 3;
    let kept: Vec<u32> = indices
        .chunks_exact(3)
        .filter(|t| t.iter().all(|&i| positions[i as usize].is_finite()))
        .flatten()
        .copied()
        .collect();
    notes.dropped_nonfinite_triangles += before - kept.len() / 3;
    kept
}

/// The optional per-vertex attributes of one primitive, each checked to have one element per
/// position; NaN and Inf values are replaced by a harmless default.
struct VertexAttributes<'a> {
    prim: &'a gltf::Primitive<'a>,
    source: Source<'a>,
    draco: Option<&'a draco::Decoded>,
    element: &'a str,
    count: usize,
}

impl VertexAttributes<'_> {
    fn get(&self, semantic: gltf::Semantic) -> Result<Option<Floats>, ElementError> {
        attribute(self.prim, semantic, self.source, self.draco, self.element, Some(self.count))
    }

    /// `None` where the file has no usable normals (then they are generated).
    fn normals(&self) -> Result<Option<Vec<Vec3>>, ElementError> {
        Ok(match self.get(gltf::Semantic::Normals)? {
            // Quantized normals are unit vectors only to the integers' precision.
            Some(f) if f.components == 3 && f.from_integers => Some(finite_or(
                vec3s(&f).into_iter().map(|n| n.normalize_or(Vec3::Y)).collect(),
                |v| v.is_finite(),
                Vec3::Y,
            )),
            Some(f) if f.components == 3 => Some(finite_or(vec3s(&f), |v| v.is_finite(), Vec3::Y)),
            _ => None,
        })
    }

    fn uv(&self, set: u32) -> Result<Vec<Vec2>, ElementError> {
        Ok(match self.get(gltf::Semantic::TexCoords(set))? {
            Some(f) if f.components == 2 => finite_or(
                (0..self.count).map(|i| Vec2::from_slice(f.element(i))).collect(),
                |v| v.is_finite(),
                Vec2::ZERO,
            ),
            _ => Vec::new(),
        })
    }

    /// COLOR_0, RGB or RGBA (alpha 1 where RGB).
    fn colors(&self) -> Result<Vec<Vec4>, ElementError> {
        Ok(match self.get(gltf::Semantic::Colors(0))? {
            Some(f) if f.components == 3 || f.components == 4 => (0..self.count)
                .map(|i| {
                    let e = f.element(i);
                    Vec4::new(e[0], e[1], e[2], if f.components == 4 { e[3] } else { 1.0 })
                })
                .map(|c| if c.is_finite() { c } else { Vec4::ONE })
                .collect(),
            _ => Vec::new(),
        })
    }

    /// `_AO`, blinn's baked per-vertex ambient occlusion: a scalar, clamped to [0, 1] (NaN: 1).
    fn ao(&self) -> Result<Vec<f32>, ElementError> {
        Ok(match self.get(gltf::Semantic::Extras("AO".into()))? {
            Some(f) if f.components == 1 => (0..self.count)
                .map(|i| f.element(i)[0])
                .map(|a| if a.is_nan() { 1.0 } else { a.clamp(0.0, 1.0) })
                .collect(),
            _ => Vec::new(),
        })
    }

    fn tangents(&self) -> Result<Vec<Vec4>, ElementError> {
        Ok(match self.get(gltf::Semantic::Tangents)? {
            Some(f) if f.components == 4 => finite_or(
                (0..self.count)
                    .map(|i| Vec4::from_slice(f.element(i)))
                    .map(|t| if f.from_integers { t.truncate().normalize_or_zero().extend(t.w) } else { t })
                    .collect(),
                |v| v.is_finite(),
                Vec4::ZERO,
            ),
            _ => Vec::new(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_and_fans_keep_their_winding() {
        // A strip 0-1-2-3 is the triangles (0,1,2) and (1,3,2), both with the first one's winding.
        assert_eq!(triangulate(Mode::TriangleStrip, &[0, 1, 2, 3]).unwrap(), [0, 1, 2, 1, 3, 2]);
        // A fan around 0: (1,2,0), (2,3,0).
        assert_eq!(triangulate(Mode::TriangleFan, &[0, 1, 2, 3]).unwrap(), [1, 2, 0, 2, 3, 0]);
        assert!(triangulate(Mode::Lines, &[0, 1]).is_none());
        assert_eq!(triangulate(Mode::Triangles, &[0, 1, 2, 3]).unwrap(), [0, 1, 2]);
    }
}
