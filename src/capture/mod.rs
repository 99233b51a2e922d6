//! `blinn capture`: one frame, recorded and taken apart. For every pass in order, its
//! outputs as they are at that point of the frame, its GPU time, pipeline statistics, draws
//! and the layout transitions before it; for the work done once (the environment, the mip
//! chains), every level it made. `manifest.json` (schema in manifest.rs) holds all of it with
//! the device, the settings, the plan and the allocations, and `index.html` shows it in a
//! browser with no network access.
//!
//! Two frames are rendered. The first is the ordinary frame, logged: its barriers, draws,
//! timings and statistics are the real frame's. The second runs the same passes one
//! submission each, so each pass's outputs can be read back before the next pass changes
//! them (reading back between passes adds transitions that the ordinary frame does not have,
//! which is why the log comes from the first). Rendering is deterministic, so both frames
//! draw the same pixels.
//!
//! The capture is written into a temporary folder beside DIR and renamed into place, so a
//! failed capture leaves nothing half-written and an existing DIR is replaced only with
//! `--force`, and only once the new capture is complete.

pub mod html;
pub mod images;
pub mod manifest;

use crate::error::{Error, Result};
use crate::gpu::readback::Readback;
use crate::gpu::{Context, Image};
use crate::gpu_scene::images::FrameImages;
use crate::gpu_scene::shadow_maps::{compose_view, light_tiles};
use crate::plan::resources::{Access, Resource};
use crate::plan::{PassKind, PlannedPass};
use crate::renderer::Renderer;
use crate::scene::Scene;
use crate::settings::Settings;
use ash::vk;
use images::{cube_cross, slug, ImageFile, ImageWriter, FACE_NAMES};
use std::path::{Path, PathBuf};

/// What a capture found in one pass.
pub struct CapturedPass {
    pub index: usize,
    pub log: crate::renderer::PassLog,
    pub reason: String,
    pub images: Vec<ImageFile>,
}

/// The work done once, and the images it made.
pub struct CapturedOnce {
    pub name: String,
    pub kind: PassKind,
    pub reason: String,
    pub gpu_ms: Option<f64>,
    pub images: Vec<ImageFile>,
}

pub struct Capture {
    pub once: Vec<CapturedOnce>,
    pub passes: Vec<CapturedPass>,
    pub frame: ImageFile,
    pub warnings: Vec<String>,
}

/// Fails (usage, exit 2) when `dir` exists and `force` is not given, before any work.
pub fn check_destination(dir: &Path, force: bool) -> Result<()> {
    if dir.exists() && !force {
        return Err(Error::Usage(format!(
            "{} already exists; give another folder, or --force to replace it",
            dir.display()
        )));
    }
    let parent = parent_of(dir);
    if !parent.is_dir() {
        return Err(Error::Usage(format!("{}: the folder {} does not exist", dir.display(), parent.display())));
    }
    Ok(())
}

fn parent_of(dir: &Path) -> PathBuf {
    match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Captures one frame of `scene` into `dir`. `progress` hears of each step.
pub fn capture(
    ctx: &Context,
    scene: &Scene,
    settings: &Settings,
    dir: &Path,
    force: bool,
    progress: &mut dyn FnMut(&str),
) -> Result<Capture> {
    check_destination(dir, force)?;
    let name = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "capture".into());
    let tmp = parent_of(dir).join(format!(".{name}.capture-{}.tmp", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).map_err(|e| Error::io(&tmp, e))?;
    let result = write_capture(ctx, scene, settings, &tmp, progress);
    let capture = match result {
        Ok(c) => c,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp);
            return Err(e);
        }
    };
    move_into_place(&tmp, dir)?;
    Ok(capture)
}

fn move_into_place(tmp: &Path, dir: &Path) -> Result<()> {
    let old = parent_of(dir).join(format!(
        ".{}.old-{}",
        dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
        std::process::id()
    ));
    let replaced = dir.exists();
    if replaced {
        std::fs::rename(dir, &old).map_err(|e| Error::io(dir, e))?;
    }
    if let Err(e) = std::fs::rename(tmp, dir) {
        if replaced {
            let _ = std::fs::rename(&old, dir);
        }
        let _ = std::fs::remove_dir_all(tmp);
        return Err(Error::io(dir, e));
    }
    if replaced {
        let _ = std::fs::remove_dir_all(&old);
    }
    Ok(())
}

fn write_capture(
    ctx: &Context,
    scene: &Scene,
    settings: &Settings,
    root: &Path,
    progress: &mut dyn FnMut(&str),
) -> Result<Capture> {
    progress("making the renderer (the environment and the mip chains run now, once)");
    let mut renderer = Renderer::new(ctx, scene, settings)?;
    let warnings = renderer.warnings().to_vec();
    let plan = renderer.plan().clone();
    progress("rendering the frame with its log");
    let (frame, log) = renderer.render_logged()?;
    let frame_file = ImageWriter::new(root, ".")?.colour(
        "frame",
        "final frame",
        &frame.rgba,
        (frame.width, frame.height),
        "RGBA32F (read back)",
    )?;

    let mut once = Vec::new();
    let frame_images = renderer.frame_images();
    for (i, planned) in plan.once.iter().enumerate() {
        progress(&format!("once {}/{}: {}", i + 1, plan.once.len(), planned.kind.label()));
        let writer = ImageWriter::new(root, &format!("once/{:02}-{}", i + 1, slug(&planned.kind.label())))?;
        let images = written_images(ctx, planned, frame_images, &writer)?;
        let gpu_ms = renderer.setup.once_gpu_ms.get(i).map(|(_, ms)| *ms);
        once.push(CapturedOnce {
            name: planned.kind.label(),
            kind: planned.kind,
            reason: planned.reason.clone(),
            gpu_ms,
            images,
        });
    }

    let mut passes: Vec<CapturedPass> = Vec::new();
    let total = log.len();
    let mut log = log.into_iter();
    let mut index = 0;
    renderer.render_pass_by_pass(|pass, frame_resources| {
        let label = pass.kind.label();
        progress(&format!("pass {}/{}: {label}", index + 1, total));
        let writer = ImageWriter::new(root, &format!("passes/{:02}-{}", index + 1, slug(&label)))?;
        let mut images = match pass.kind {
            PassKind::Shadow { map, .. } => shadow_tiles(ctx, map, frame_resources, &writer)?,
            _ => written_images(ctx, pass, frame_resources.images, &writer)?,
        };
        if pass.kind == PassKind::Volume {
            // What the pass marched through, as well as what it drew.
            images.extend(volume_images(ctx, frame_resources.images.of(Resource::VOLUMES), &writer)?);
        }
        let entry = log.next().ok_or_else(|| Error::Unsupported("the logged frame had fewer passes".into()))?;
        let reason = plan.passes.get(index).map(|p| p.reason.clone()).unwrap_or_default();
        passes.push(CapturedPass { index, log: entry, reason, images });
        index += 1;
        Ok(())
    })?;
    let capture = Capture { once, passes, frame: frame_file, warnings };
    progress("writing manifest.json and index.html");
    let manifest = manifest::build(&capture, &renderer, scene, settings, &plan);
    let text = serde_json::to_string_pretty(&manifest).map_err(|e| Error::Unsupported(e.to_string()))?;
    let path = root.join("manifest.json");
    std::fs::write(&path, text).map_err(|e| Error::io(&path, e))?;
    let path = root.join("index.html");
    std::fs::write(&path, html::page(&manifest)).map_err(|e| Error::io(&path, e))?;
    Ok(capture)
}

fn format_name(format: vk::Format) -> String {
    format!("{format:?}")
}

/// What `pass` wrote, as the plan's uses say, image by image of each resource it writes:
/// every level it wrote (a mip chain's every level, with its base), cube maps as six faces
/// and a cross a level, volumes as slices and a strip, depth as depth. Block-compressed
/// images are left out: the page shows RGBA8 levels, and `--transcode rgba8` captures the
/// same levels decoded.
fn written_images(
    ctx: &Context,
    pass: &PlannedPass,
    images: &FrameImages,
    writer: &ImageWriter,
) -> Result<Vec<ImageFile>> {
    let mut out = Vec::new();
    for u in pass.uses.iter().filter(|u| u.access.writes()) {
        let written = images.of(u.resource);
        for (index, image) in written.iter().enumerate() {
            let levels = match u.access {
                // Levels 1.. were made from level 0: all of them, or none for one level.
                Access::MipBlits if image.mip_levels() == 1 => continue,
                Access::MipBlits => 0..image.mip_levels(),
                _ => u.levels.within(image.mip_levels()),
            };
            let stem = if written.len() > 1 { format!("{index}-{}", slug(image.name())) } else { slug(image.name()) };
            out.extend(image_files(ctx, image, levels, &stem, writer)?);
        }
    }
    Ok(out)
}

/// The files of `levels` of one image, by its shape and format.
fn image_files(
    ctx: &Context,
    image: &Image,
    levels: std::ops::Range<u32>,
    stem: &str,
    writer: &ImageWriter,
) -> Result<Vec<ImageFile>> {
    if image.is_volume() {
        return volume_images(ctx, std::slice::from_ref(image), writer);
    }
    if matches!(image.format(), vk::Format::BC7_SRGB_BLOCK | vk::Format::BC7_UNORM_BLOCK) {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    let chain = image.mip_levels() > 1;
    let format = format_name(image.format());
    for level in levels {
        let readback = Readback::read_level_now(ctx, image, level)?;
        let (stem, name) = if chain {
            (format!("{stem}-level{level}"), format!("{} level {level}", image.name()))
        } else {
            (stem.to_string(), image.name().to_string())
        };
        if image.layers() == 6 {
            out.extend(cube_files(&readback, (&stem, &name), level, &format, writer)?);
            continue;
        }
        let mut file = if image.aspect().contains(vk::ImageAspectFlags::DEPTH) {
            writer.depth(&stem, &name, &readback.depth_f32()?, readback.size(), &format)?
        } else if matches!(image.format(), vk::Format::R8G8B8A8_UNORM | vk::Format::R8G8B8A8_SRGB) && chain {
            // A texture's levels: its own codes.
            writer.rgba8(&stem, &name, readback.rgba8()?, readback.size(), &format)?
        } else {
            writer.colour(&stem, &name, &crate::renderer::frames::linear_rgba(&readback)?, readback.size(), &format)?
        };
        if chain {
            file.level = Some(level);
        }
        out.push(file);
    }
    Ok(out)
}

/// One level of a cube: its six faces and a cross of them.
fn cube_files(
    readback: &Readback,
    (stem, name): (&str, &str),
    level: u32,
    format: &str,
    writer: &ImageWriter,
) -> Result<Vec<ImageFile>> {
    let (n, _) = readback.size();
    // An 8-bit KTX2 cube is stored as its sRGB codes.
    let faces = crate::renderer::frames::linear_rgba(readback)?;
    let per_face = (n * n * 4) as usize;
    let mut out = Vec::new();
    for (face, face_name) in FACE_NAMES.iter().enumerate() {
        let texels = &faces[face * per_face..(face + 1) * per_face];
        let mut file =
            writer.colour(&format!("{stem}-{face_name}"), &format!("{name} {face_name}"), texels, (n, n), format)?;
        file.role = "cube face";
        file.level = Some(level);
        out.push(file);
    }
    let (cross, w, h) = cube_cross(&faces, n as usize);
    let mut file = writer.colour(&format!("{stem}-cross"), name, &cross, (w, h), format)?;
    file.role = "cube cross";
    file.level = Some(level);
    out.push(file);
    Ok(out)
}

/// A shadow pass's output: its light's tiles of the atlas, as depth and as grey.
fn shadow_tiles(
    ctx: &Context,
    map: usize,
    frame: &crate::passes::FrameResources,
    writer: &ImageWriter,
) -> Result<Vec<ImageFile>> {
    let (Some(atlas), Some(shadow_map)) = (frame.images.one(Resource::SHADOW_ATLAS), frame.shadows.maps.get(map))
    else {
        return Ok(Vec::new());
    };
    let depth = Readback::read_now(ctx, atlas)?.depth_f32()?;
    let (grey, w, h) = compose_view(frame.shadows, shadow_map, &depth);
    let (raw, _, _) = light_tiles(frame.shadows, shadow_map, &depth);
    let format = format_name(atlas.format());
    let mut file = writer.colour("shadow-map", "shadow map (this light's tiles)", &grey, (w, h), &format)?;
    file.role = "shadow map";
    file.exr = Some(writer.raw_depth_exr("shadow-map", &raw, (w, h))?);
    Ok(vec![file])
}

/// The most slices of a volume a capture writes: evenly spaced, first and last included.
pub const MAX_SLICES: u32 = 16;

/// Level 0 of every volume of `volumes`: up to MAX_SLICES slices (grey as PNG, the raw
/// values as EXR: for a baked solid texture t and its gradient) and a strip of them side by
/// side.
fn volume_images(ctx: &Context, volumes: &[Image], writer: &ImageWriter) -> Result<Vec<ImageFile>> {
    let mut out = Vec::new();
    for (v, volume) in volumes.iter().enumerate() {
        let readback = Readback::read_level_now(ctx, volume, 0)?;
        let (w, h) = readback.size();
        let depth = readback.depth();
        let texels = readback.rgba_f32()?;
        let per_slice = (w * h * 4) as usize;
        let format = format_name(volume.format());
        let count = depth.min(MAX_SLICES);
        let picked: Vec<u32> = (0..count).map(|i| if count == 1 { 0 } else { i * (depth - 1) / (count - 1) }).collect();
        let mut strip = vec![0.0f32; per_slice * picked.len()];
        for (k, &z) in picked.iter().enumerate() {
            let slice = &texels[z as usize * per_slice..(z as usize + 1) * per_slice];
            let stem = format!("volume{v}-{}-slice{z}", slug(volume.name()));
            out.push(writer.volume_slice(&stem, &format!("{} slice {z}", volume.name()), slice, (w, h), &format)?);
            for row in 0..h as usize {
                let (from, to) = (row * w as usize * 4, (row * picked.len() + k) * w as usize * 4);
                strip[to..to + w as usize * 4].copy_from_slice(&slice[from..from + w as usize * 4]);
            }
        }
        let stem = format!("volume{v}-{}-strip", slug(volume.name()));
        let name =
            format!("{} slices {}", volume.name(), picked.iter().map(u32::to_string).collect::<Vec<_>>().join(", "));
        let mut file = writer.volume_slice(&stem, &name, &strip, (w * picked.len() as u32, h), &format)?;
        file.role = "volume strip";
        out.push(file);
    }
    Ok(out)
}
