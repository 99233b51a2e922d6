//! Bounds-checked accessor reading. Every offset, stride and count in the file is checked
//! against the bytes actually there before anything is read, so a broken file is an error
//! naming the accessor, never a panic.

use gltf::accessor::{DataType, Dimensions};

/// More elements than this in one accessor is a broken or hostile file, not a model.
pub const MAX_ELEMENTS: usize = 1 << 26;

/// An accessor without a buffer view (all zeros, perhaps with sparse values) costs nothing to
/// declare, so a 500-byte file could ask for gigabytes; such accessors are held to fewer
/// elements than those backed by bytes in the file.
pub const MAX_UNBACKED_ELEMENTS: usize = 1 << 22;

/// The scalars of an accessor, `components` per element, as f32 (normalized integers mapped
/// to [0, 1] or [-1, 1] as glTF defines; other integers converted as they are).
#[derive(Clone)]
pub struct Floats {
    pub values: Vec<f32>,
    pub components: usize,
    /// Read from an integer type (quantized): unit vectors need normalizing again.
    pub from_integers: bool,
}

impl Floats {
    pub fn element(&self, i: usize) -> &[f32] {
        &self.values[i * self.components..(i + 1) * self.components]
    }

    pub fn count(&self) -> usize {
        self.values.len() / self.components.max(1)
    }
}

pub fn components(d: Dimensions) -> usize {
    match d {
        Dimensions::Scalar => 1,
        Dimensions::Vec2 => 2,
        Dimensions::Vec3 => 3,
        Dimensions::Vec4 => 4,
        Dimensions::Mat2 => 4,
        Dimensions::Mat3 => 9,
        Dimensions::Mat4 => 16,
    }
}

fn component_size(t: DataType) -> usize {
    match t {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

/// Reads one component at `bytes[0..size]`.
fn read_component(bytes: &[u8], t: DataType, normalized: bool) -> f32 {
    match (t, normalized) {
        (DataType::F32, _) => f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]),
        (DataType::U8, false) => f32::from(bytes[0]),
        (DataType::U8, true) => f32::from(bytes[0]) / 255.0,
        (DataType::I8, false) => f32::from(bytes[0] as i8),
        (DataType::I8, true) => (f32::from(bytes[0] as i8) / 127.0).max(-1.0),
        (DataType::U16, false) => f32::from(u16::from_le_bytes([bytes[0], bytes[1]])),
        (DataType::U16, true) => f32::from(u16::from_le_bytes([bytes[0], bytes[1]])) / 65535.0,
        (DataType::I16, false) => f32::from(i16::from_le_bytes([bytes[0], bytes[1]])),
        (DataType::I16, true) => (f32::from(i16::from_le_bytes([bytes[0], bytes[1]])) / 32767.0).max(-1.0),
        (DataType::U32, _) => u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as f32,
    }
}

fn read_index(bytes: &[u8], size: usize) -> u32 {
    match size {
        1 => u32::from(bytes[0]),
        2 => u32::from(u16::from_le_bytes([bytes[0], bytes[1]])),
        _ => u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]),
    }
}

/// The bytes of buffer view `view`, checked against its buffer.
pub fn view_bytes<'b>(view: &gltf::buffer::View, buffers: &'b [Vec<u8>]) -> Result<&'b [u8], String> {
    let buffer = buffers
        .get(view.buffer().index())
        .ok_or_else(|| format!("bufferViews[{}] names a missing buffer", view.index()))?;
    let end = view.offset().checked_add(view.length());
    match end {
        Some(end) if end <= buffer.len() => Ok(&buffer[view.offset()..end]),
        _ => Err(format!(
            "bufferViews[{}] (offset {}, length {}) lies outside buffers[{}], which has {} bytes",
            view.index(),
            view.offset(),
            view.length(),
            view.buffer().index(),
            buffer.len()
        )),
    }
}

/// `count` elements of `elem_size` bytes every `stride` bytes from `offset` fit in `bytes`,
/// the data of bufferViews[`view`]. The error gives the numbers, so the user can see which one
/// is wrong.
fn check_fits(
    what: &str,
    view: usize,
    bytes: &[u8],
    offset: usize,
    stride: usize,
    count: usize,
    elem_size: usize,
) -> Result<(), String> {
    if count == 0 {
        return Ok(());
    }
    let needed =
        stride.checked_mul(count - 1).and_then(|x| x.checked_add(offset)).and_then(|x| x.checked_add(elem_size));
    let layout = format!("byteOffset {offset}, count {count}, {elem_size}-byte elements every {stride} bytes");
    match needed {
        Some(n) if n <= bytes.len() => Ok(()),
        Some(n) => Err(format!("{what} needs {n} bytes but bufferViews[{view}] has {} ({layout})", bytes.len())),
        None => Err(format!("{what} needs more bytes than can be addressed ({layout})")),
    }
}

/// Reads `accessor` into floats. Errors say what is wrong, without the element path (the
/// caller knows which attribute it asked for).
pub fn read_floats(accessor: &gltf::Accessor, buffers: &[Vec<u8>]) -> Result<Floats, String> {
    let name = format!("accessors[{}]", accessor.index());
    let comps = components(accessor.dimensions());
    let size = component_size(accessor.data_type());
    let elem_size = comps * size;
    let count = accessor.count();
    if count > MAX_ELEMENTS {
        return Err(format!("{name} has {count} elements, more than blinn accepts ({MAX_ELEMENTS})"));
    }
    if accessor.view().is_none() && count > MAX_UNBACKED_ELEMENTS {
        return Err(format!(
            "{name} has no bufferView and {count} elements; blinn accepts up to {MAX_UNBACKED_ELEMENTS} without one"
        ));
    }
    let mut values = vec![0.0f32; count * comps];
    if let Some(view) = accessor.view() {
        let bytes = view_bytes(&view, buffers)?;
        let stride = view.stride().unwrap_or(elem_size);
        if stride < elem_size {
            return Err(format!("{name}: byteStride {stride} is smaller than one element ({elem_size} bytes)"));
        }
        check_fits(&name, view.index(), bytes, accessor.offset(), stride, count, elem_size)?;
        for i in 0..count {
            let at = accessor.offset() + i * stride;
            for c in 0..comps {
                let b = &bytes[at + c * size..at + (c + 1) * size];
                values[i * comps + c] = read_component(b, accessor.data_type(), accessor.normalized());
            }
        }
    }
    if let Some(sparse) = accessor.sparse() {
        let n = sparse.count();
        if n > count {
            return Err(format!("{name}: sparse.count {n} is more than the accessor's count {count}"));
        }
        let idx = sparse.indices();
        let idx_size = match idx.index_type() {
            gltf::accessor::sparse::IndexType::U8 => 1,
            gltf::accessor::sparse::IndexType::U16 => 2,
            gltf::accessor::sparse::IndexType::U32 => 4,
        };
        let idx_bytes = view_bytes(&idx.view(), buffers)?;
        check_fits(
            &format!("{name}.sparse.indices"),
            idx.view().index(),
            idx_bytes,
            idx.offset(),
            idx_size,
            n,
            idx_size,
        )?;
        let val = sparse.values();
        let val_bytes = view_bytes(&val.view(), buffers)?;
        check_fits(
            &format!("{name}.sparse.values"),
            val.view().index(),
            val_bytes,
            val.offset(),
            elem_size,
            n,
            elem_size,
        )?;
        for k in 0..n {
            let at = idx.offset() + k * idx_size;
            let target = read_index(&idx_bytes[at..at + idx_size], idx_size) as usize;
            if target >= count {
                return Err(format!("{name}.sparse.indices[{k}] = {target} is not below the count {count}"));
            }
            for c in 0..comps {
                let at = val.offset() + k * elem_size + c * size;
                values[target * comps + c] =
                    read_component(&val_bytes[at..at + size], accessor.data_type(), accessor.normalized());
            }
        }
    }
    Ok(Floats { values, components: comps, from_integers: accessor.data_type() != DataType::F32 })
}

/// Reads an index accessor (unsigned scalar integers) into u32.
pub fn read_indices(accessor: &gltf::Accessor, buffers: &[Vec<u8>]) -> Result<Vec<u32>, String> {
    let ok_type = matches!(accessor.data_type(), DataType::U8 | DataType::U16 | DataType::U32);
    if accessor.dimensions() != Dimensions::Scalar || !ok_type || accessor.normalized() {
        return Err(format!(
            "accessors[{}] is {:?} {:?}; indices must be unsigned 8, 16 or 32-bit scalars",
            accessor.index(),
            accessor.dimensions(),
            accessor.data_type()
        ));
    }
    // u32 values above 2^24 do not survive f32: read them directly.
    let floats_exact = accessor.data_type() != DataType::U32;
    if floats_exact {
        return Ok(read_floats(accessor, buffers)?.values.into_iter().map(|v| v as u32).collect());
    }
    let count = accessor.count();
    if count > MAX_ELEMENTS {
        return Err(format!("accessors[{}] has {count} elements, more than blinn accepts", accessor.index()));
    }
    let mut out = vec![0u32; count];
    if let Some(view) = accessor.view() {
        let bytes = view_bytes(&view, buffers)?;
        let stride = view.stride().unwrap_or(4).max(4);
        check_fits(
            &format!("accessors[{}]", accessor.index()),
            view.index(),
            bytes,
            accessor.offset(),
            stride,
            count,
            4,
        )?;
        for (i, v) in out.iter_mut().enumerate() {
            let at = accessor.offset() + i * stride;
            *v = read_index(&bytes[at..at + 4], 4);
        }
    }
    if accessor.sparse().is_some() {
        // Rare for indices; go through the general path, exact below 2^24 vertices.
        return Ok(read_floats(accessor, buffers)?.values.into_iter().map(|v| v as u32).collect());
    }
    Ok(out)
}
