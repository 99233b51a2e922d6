//! A small KTX 2.0 writer for the test suite: no dependencies beyond `std`.
//!
//! Two kinds of file are written:
//! * Basis Universal textures repacked from a `.basis` file (ETC1S -> BasisLZ, UASTC -> raw
//!   blocks), laid out as glTF's KHR_texture_basisu expects;
//! * uncompressed RGBA16F / RGBA32F textures (2D or cube), for HDR environment maps.
//!
//! Everything is little-endian. References: the KTX 2.0 specification (header, index, DFD,
//! key/value data, "Basis Universal Global Data") and the Khronos Data Format spec 1.3
//! (basic descriptor block); for the input, Binomial's `basisu_file_headers.h`.

/// «KTX 20»\r\n\x1A\n: the 12-byte file identifier every KTX2 file starts with.
const KTX2_IDENTIFIER: [u8; 12] = [0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A];

// Data Format Descriptor values we use (Khronos Data Format spec, khr_df.h names in comments).
const DF_MODEL_RGBSDA: u8 = 1; // KHR_DF_MODEL_RGBSDA
const DF_MODEL_ETC1S: u8 = 163; // KHR_DF_MODEL_ETC1S
const DF_MODEL_UASTC: u8 = 166; // KHR_DF_MODEL_UASTC
const DF_PRIMARIES_BT709: u8 = 1;
const DF_TRANSFER_LINEAR: u8 = 1;
const DF_TRANSFER_SRGB: u8 = 2;
const DF_SAMPLE_FLOAT_SIGNED: u8 = 0x80 | 0x40; // KHR_DF_SAMPLE_DATATYPE_FLOAT | _SIGNED

// Supercompression schemes.
const SCHEME_NONE: u32 = 0;
const SCHEME_BASISLZ: u32 = 1;

/// One sample of a basic DFD block. `bits` is the real length (stored as bits - 1).
struct Sample {
    bit_offset: u16,
    bits: u8,
    channel: u8,
    lower: u32,
    upper: u32,
}

/// The whole DFD section: dfdTotalSize followed by one basic descriptor block.
fn build_dfd(model: u8, transfer: u8, block_dim: [u8; 4], bytes_plane0: u8, samples: &[Sample]) -> Vec<u8> {
    let block_size = 24 + 16 * samples.len();
    let mut d = Vec::with_capacity(4 + block_size);
    d.extend_from_slice(&(4 + block_size as u32).to_le_bytes()); // dfdTotalSize
    d.extend_from_slice(&0u32.to_le_bytes()); // vendorId 0 (Khronos) | descriptorType 0 (basic)
    d.extend_from_slice(&2u16.to_le_bytes()); // versionNumber: KHR_DF_VERSIONNUMBER_1_3
    d.extend_from_slice(&(block_size as u16).to_le_bytes());
    d.extend_from_slice(&[model, DF_PRIMARIES_BT709, transfer, 0]); // flags 0: straight alpha
    d.extend_from_slice(&block_dim); // texelBlockDimension, each stored as size - 1
    d.extend_from_slice(&[bytes_plane0, 0, 0, 0, 0, 0, 0, 0]);
    for s in samples {
        d.extend_from_slice(&s.bit_offset.to_le_bytes());
        d.extend_from_slice(&[s.bits - 1, s.channel, 0, 0, 0, 0]); // samplePosition all 0
        d.extend_from_slice(&s.lower.to_le_bytes());
        d.extend_from_slice(&s.upper.to_le_bytes());
    }
    d
}

/// Everything that differs between the kinds of file; `assemble` does the layout.
struct Ktx2Parts {
    vk_format: u32,
    type_size: u32,
    width: u32,
    height: u32,
    faces: u32,
    scheme: u32,
    dfd: Vec<u8>,
    sgd: Vec<u8>,
    /// Level data, level 0 (largest) first.
    levels: Vec<Vec<u8>>,
    /// Alignment of each level's offset: lcm(texel block bytes, 4), or 1 when supercompressed.
    level_align: usize,
}

fn align_up(x: usize, a: usize) -> usize {
    x.div_ceil(a) * a
}

fn assemble(p: Ktx2Parts) -> Vec<u8> {
    let n = p.levels.len();
    // Key/value data: one `KTXwriter` entry, its value NUL-terminated as the spec asks.
    let kv: &[u8] = b"KTXwriter\0blinn tests\0";
    let mut kvd = (kv.len() as u32).to_le_bytes().to_vec();
    kvd.extend_from_slice(kv);
    kvd.resize(align_up(kvd.len(), 4), 0); // valuePadding counts in kvdByteLength

    // Work out every offset first so the header can be written front to back.
    let dfd_off = 80 + 24 * n; // the DFD follows the level index directly
    let kvd_off = dfd_off + p.dfd.len();
    let mut end = kvd_off + kvd.len();
    let sgd_off = if p.sgd.is_empty() { 0 } else { align_up(end, 8) };
    if !p.sgd.is_empty() {
        end = sgd_off + p.sgd.len();
    }
    // Level data goes smallest level first, so a streaming reader sees low mips early.
    let mut offsets = vec![0usize; n];
    for l in (0..n).rev() {
        offsets[l] = align_up(end, p.level_align);
        end = offsets[l] + p.levels[l].len();
    }

    let mut out = Vec::with_capacity(end);
    out.extend_from_slice(&KTX2_IDENTIFIER);
    // vkFormat, typeSize, pixelWidth, pixelHeight, pixelDepth (0: not 3D), layerCount (0: not an
    // array), faceCount, levelCount, supercompressionScheme; then the index of the DFD and KVD.
    let fields = [p.vk_format, p.type_size, p.width, p.height, 0, 0, p.faces, n as u32, p.scheme];
    for v in fields.into_iter().chain([dfd_off as u32, p.dfd.len() as u32, kvd_off as u32, kvd.len() as u32]) {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&(sgd_off as u64).to_le_bytes());
    out.extend_from_slice(&(p.sgd.len() as u64).to_le_bytes());
    for (l, data) in p.levels.iter().enumerate() {
        // BasisLZ levels cannot be "uncompressed" by a generic reader, so the spec wants 0.
        let uncompressed = if p.scheme == SCHEME_BASISLZ { 0 } else { data.len() as u64 };
        for v in [offsets[l] as u64, data.len() as u64, uncompressed] {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    out.extend_from_slice(&p.dfd);
    out.extend_from_slice(&kvd);
    if !p.sgd.is_empty() {
        out.resize(sgd_off, 0);
        out.extend_from_slice(&p.sgd);
    }
    for l in (0..n).rev() {
        out.resize(offsets[l], 0);
        out.extend_from_slice(&p.levels[l]);
    }
    out
}

/// Reads an `n`-byte little-endian unsigned integer (.basis uses 1..4-byte packed fields).
fn rd(b: &[u8], off: usize, n: usize) -> Result<u32, String> {
    let s = b.get(off..off + n).ok_or_else(|| format!("basis: truncated at byte {off}"))?;
    Ok(s.iter().rev().fold(0u32, |acc, &x| (acc << 8) | x as u32))
}

/// A bounds-checked byte range of the .basis file.
fn range(b: &[u8], ofs: u32, len: u32, what: &str) -> Result<Vec<u8>, String> {
    let (s, e) = (ofs as usize, ofs as usize + len as usize);
    b.get(s..e).map(<[u8]>::to_vec).ok_or_else(|| format!("basis: {what} ({s}..{e}) is outside the file"))
}

/// Slice descriptor (`basis_slice_desc`, 23 packed bytes).
struct Slice {
    image: u32,
    level: u32,
    flags: u32,
    width: u32,
    height: u32,
    blocks_x: u32,
    blocks_y: u32,
    ofs: u32,
    size: u32,
}

// basis_header_flags / basis_slice_desc_flags / basis_tex_format.
const BASIS_FLAG_ETC1S: u32 = 1;
const BASIS_FLAG_Y_FLIPPED: u32 = 2;
const BASIS_FLAG_HAS_ALPHA: u32 = 4;
const BASIS_FLAG_GLOBAL_CODEBOOK: u32 = 8;
const BASIS_SLICE_IS_ALPHA: u32 = 1;
const BASIS_FORMAT_ETC1S: u32 = 0;
const BASIS_FORMAT_UASTC: u32 = 1;

/// Repacks a Basis Universal `.basis` file (as written by the `basis-universal` crate 0.3.1's
/// Compressor: ETC1S or UASTC 4x4, one 2D image, one or more mip levels, with or without alpha
/// slices) into a KTX2 file as KHR_texture_basisu expects: ETC1S -> supercompressionScheme 1
/// (BasisLZ) with its supercompression global data; UASTC -> supercompressionScheme 0 with the
/// raw 16-byte UASTC blocks as level data. `srgb` sets the DFD transfer function (2 = sRGB, 1 = linear).
pub fn basis_to_ktx2(basis: &[u8], srgb: bool) -> Result<Vec<u8>, String> {
    // basis_file_header: field offsets follow from the packed sizes in basisu_file_headers.h.
    if rd(basis, 0, 2)? != u32::from(b's') | (u32::from(b'B') << 8) {
        return Err("basis: bad signature".into());
    }
    if rd(basis, 4, 2)? < 77 {
        return Err("basis: header too small".into());
    }
    let total_slices = rd(basis, 14, 3)?;
    let total_images = rd(basis, 17, 3)?;
    let tex_format = rd(basis, 20, 1)?;
    let flags = rd(basis, 21, 2)?;
    let tex_type = rd(basis, 23, 1)?;
    let (endpoint_count, endpoint_ofs, endpoint_len) = (rd(basis, 39, 2)?, rd(basis, 41, 4)?, rd(basis, 45, 3)?);
    let (selector_count, selector_ofs, selector_len) = (rd(basis, 48, 2)?, rd(basis, 50, 4)?, rd(basis, 54, 3)?);
    let (tables_ofs, tables_len) = (rd(basis, 57, 4)?, rd(basis, 61, 4)?);
    let slice_desc_ofs = rd(basis, 65, 4)? as usize;
    let extended_len = rd(basis, 73, 4)?;

    // Only what the test suite's Compressor produces; anything else would need more mapping.
    let refuse = |bad: bool, what: &str| if bad { Err(format!("basis: {what} is not supported")) } else { Ok(()) };
    refuse(total_images != 1, "more than one image")?;
    refuse(tex_type != 0, "a texture type other than 2D (array, cube, video, volume)")?;
    refuse(flags & BASIS_FLAG_Y_FLIPPED != 0, "a y-flipped texture")?;
    refuse(flags & BASIS_FLAG_GLOBAL_CODEBOOK != 0, "a global codebook")?;
    refuse(extended_len != 0, "an extended header")?;
    let etc1s = match tex_format {
        BASIS_FORMAT_ETC1S if flags & BASIS_FLAG_ETC1S != 0 => true,
        BASIS_FORMAT_UASTC if flags & BASIS_FLAG_ETC1S == 0 => false,
        _ => return Err(format!("basis: unsupported texture format {tex_format} (flags {flags:#x})")),
    };
    let has_alpha = flags & BASIS_FLAG_HAS_ALPHA != 0;

    let slices = (0..total_slices as usize)
        .map(|i| {
            let o = slice_desc_ofs + 23 * i;
            Ok(Slice {
                image: rd(basis, o, 3)?,
                level: rd(basis, o + 3, 1)?,
                flags: rd(basis, o + 4, 1)?,
                width: rd(basis, o + 5, 2)?,
                height: rd(basis, o + 7, 2)?,
                blocks_x: rd(basis, o + 9, 2)?,
                blocks_y: rd(basis, o + 11, 2)?,
                ofs: rd(basis, o + 13, 4)?,
                size: rd(basis, o + 17, 4)?,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;

    // ETC1S with alpha stores two slices per level (RGB, then alpha in the green channel);
    // UASTC keeps alpha inside its blocks, so it always has one slice per level.
    let per_level = if etc1s && has_alpha { 2 } else { 1 };
    let level_count = slices.len() / per_level;
    if slices.is_empty() || slices.len() % per_level != 0 || level_count > 16 {
        return Err(format!("basis: unexpected slice count {}", slices.len()));
    }
    let (width, height) = (slices[0].width, slices[0].height);
    for (i, s) in slices.iter().enumerate() {
        let level = (i / per_level) as u32;
        let is_alpha_slice = per_level == 2 && i % 2 == 1;
        // KTX2 derives level sizes from the base size, so the .basis mips must agree with it.
        let (w, h) = ((width >> level).max(1), (height >> level).max(1));
        if s.image != 0 || s.level != level || (s.width, s.height) != (w, h) {
            return Err(format!("basis: slice {i} is not level {level} ({w}x{h}) of image 0"));
        }
        if (s.blocks_x, s.blocks_y) != (w.div_ceil(4), h.div_ceil(4)) {
            return Err(format!("basis: slice {i} has an unexpected block count"));
        }
        if etc1s && (s.flags & BASIS_SLICE_IS_ALPHA != 0) != is_alpha_slice {
            return Err(format!("basis: slice {i} has the wrong alpha flag"));
        }
        if !etc1s && u64::from(s.size) != u64::from(s.blocks_x) * u64::from(s.blocks_y) * 16 {
            return Err(format!("basis: UASTC slice {i} is not raw 16-byte blocks"));
        }
    }

    let transfer = if srgb { DF_TRANSFER_SRGB } else { DF_TRANSFER_LINEAR };
    let full = 0xFFFF_FFFF; // sampleUpper for Basis formats: "all bits" per the KTX2 spec
    let mut levels = Vec::with_capacity(level_count);
    let (dfd, sgd, scheme, level_align);
    if etc1s {
        // ETC1S -> BasisLZ: the slices are kept as they are; the codebooks and Huffman tables
        // move into the supercompression global data, with one image desc per level saying
        // where its RGB and alpha slices sit inside that level's data.
        let mut descs = Vec::with_capacity(20 * level_count);
        for pair in slices.chunks(per_level) {
            let mut data = range(basis, pair[0].ofs, pair[0].size, "RGB slice")?;
            let (alpha_ofs, alpha_len) = match pair.get(1) {
                Some(a) => {
                    let rgb_len = data.len() as u32;
                    data.extend(range(basis, a.ofs, a.size, "alpha slice")?);
                    (rgb_len, a.size)
                }
                None => (0, 0),
            };
            // imageFlags 0: not a video P-frame.
            for v in [0, 0, pair[0].size, alpha_ofs, alpha_len] {
                descs.extend_from_slice(&v.to_le_bytes());
            }
            levels.push(data);
        }
        let mut g = Vec::new();
        g.extend_from_slice(&(endpoint_count as u16).to_le_bytes());
        g.extend_from_slice(&(selector_count as u16).to_le_bytes());
        for v in [endpoint_len, selector_len, tables_len, 0] {
            g.extend_from_slice(&v.to_le_bytes()); // ... extendedByteLength 0
        }
        g.extend(descs);
        g.extend(range(basis, endpoint_ofs, endpoint_len, "endpoint codebook")?);
        g.extend(range(basis, selector_ofs, selector_len, "selector codebook")?);
        g.extend(range(basis, tables_ofs, tables_len, "Huffman tables")?);
        // Channel ids: KHR_DF_CHANNEL_ETC1S_RGB = 0, _AAA = 15. Readers (basisu among them)
        // infer alpha from this second sample, so it must be present exactly when alpha is.
        let mut samples = vec![Sample { bit_offset: 0, bits: 64, channel: 0, lower: 0, upper: full }];
        if has_alpha {
            samples.push(Sample { bit_offset: 64, bits: 64, channel: 15, lower: 0, upper: full });
        }
        // bytesPlane stays 0: the size of a BasisLZ block is not fixed.
        dfd = build_dfd(DF_MODEL_ETC1S, transfer, [3, 3, 0, 0], 0, &samples);
        (sgd, scheme, level_align) = (g, SCHEME_BASISLZ, 1);
    } else {
        for s in &slices {
            levels.push(range(basis, s.ofs, s.size, "UASTC slice")?);
        }
        // KHR_DF_CHANNEL_UASTC_RGBA = 3 / _RGB = 0: how readers learn the texture has alpha.
        let channel = if has_alpha { 3 } else { 0 };
        let samples = [Sample { bit_offset: 0, bits: 128, channel, lower: 0, upper: full }];
        dfd = build_dfd(DF_MODEL_UASTC, transfer, [3, 3, 0, 0], 16, &samples);
        (sgd, scheme, level_align) = (Vec::new(), SCHEME_NONE, 16);
    }
    // vkFormat 0 (VK_FORMAT_UNDEFINED): the GPU format is chosen when transcoding.
    let parts =
        Ktx2Parts { vk_format: 0, type_size: 1, width, height, faces: 1, scheme, dfd, sgd, levels, level_align };
    Ok(assemble(parts))
}

/// An uncompressed KTX2 with vkFormat 97 (R16G16B16A16_SFLOAT) or 109 (R32G32B32A32_SFLOAT),
/// 2D (faces = 1) or cube (faces = 6), with the given mip levels. `levels[l]` holds the bytes
/// of level l, every face after the other (face order +X,-X,+Y,-Y,+Z,-Z), each face row-major
/// from its top-left, little-endian. Level l is max(1, w >> l) x max(1, h >> l).
pub fn float_ktx2(vk_format: u32, width: u32, height: u32, faces: u32, levels: &[Vec<u8>]) -> Result<Vec<u8>, String> {
    // Bits per channel; every texel is RGBA.
    let bits: u8 = match vk_format {
        97 => 16,
        109 => 32,
        _ => return Err(format!("float_ktx2: vkFormat {vk_format} is not RGBA16F (97) or RGBA32F (109)")),
    };
    let texel_bytes = 4 * bits as usize / 8;
    if width == 0 || height == 0 {
        return Err("float_ktx2: zero width or height".into());
    }
    if faces != 1 && faces != 6 {
        return Err(format!("float_ktx2: {faces} faces; must be 1 or 6"));
    }
    if faces == 6 && width != height {
        return Err("float_ktx2: cube faces must be square".into());
    }
    let max_levels = 32 - width.max(height).leading_zeros() as usize; // floor(log2) + 1
    if levels.is_empty() || levels.len() > max_levels {
        return Err(format!("float_ktx2: {} levels; must be 1..={max_levels}", levels.len()));
    }
    for (l, data) in levels.iter().enumerate() {
        let (w, h) = ((width >> l).max(1) as usize, (height >> l).max(1) as usize);
        let want = faces as usize * w * h * texel_bytes;
        if data.len() != want {
            return Err(format!("float_ktx2: level {l} has {} bytes, expected {want}", data.len()));
        }
    }
    // R, G, B, then A (KHR_DF_CHANNEL_RGBSDA_ALPHA = 15). Float samples give the range of a
    // normalised value as the bit patterns of -1.0 and 1.0, as the Data Format spec shows.
    let samples: Vec<Sample> = [0u8, 1, 2, 15]
        .iter()
        .enumerate()
        .map(|(i, &c)| Sample {
            bit_offset: i as u16 * bits as u16,
            bits,
            channel: c | DF_SAMPLE_FLOAT_SIGNED,
            lower: (-1.0f32).to_bits(),
            upper: 1.0f32.to_bits(),
        })
        .collect();
    // typeSize is the size of one component, for endian conversion; level offsets are aligned to
    // lcm(texel size, 4): 8 for RGBA16F, 16 for RGBA32F.
    Ok(assemble(Ktx2Parts {
        vk_format,
        type_size: bits as u32 / 8,
        width,
        height,
        faces,
        scheme: SCHEME_NONE,
        dfd: build_dfd(DF_MODEL_RGBSDA, DF_TRANSFER_LINEAR, [0; 4], texel_bytes as u8, &samples),
        sgd: Vec::new(),
        levels: levels.to_vec(),
        level_align: texel_bytes,
    }))
}
