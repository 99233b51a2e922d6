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
use crate::gpu_scene::shadow_maps::{compose_view, light_tiles};
use crate::plan::{MipTarget, PassKind, PlannedPass};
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
    for (i, planned) in plan.once.iter().enumerate() {
        progress(&format!("once {}/{}: {}", i + 1, plan.once.len(), planned.kind.label()));
        let writer = ImageWriter::new(root, &format!("once/{:02}-{}", i + 1, slug(&planned.kind.label())))?;
        let images = match planned.kind {
            PassKind::Environment => cube_images(&renderer, &writer, Some(1))?,
            PassKind::Mips(MipTarget::EnvCube) => cube_images(&renderer, &writer, None)?,
            PassKind::Mips(MipTarget::EnvLatLong) => lat_long_images(&renderer, &writer)?,
            PassKind::Mips(MipTarget::Textures) => mip_chain_images(&renderer, &writer)?,
            PassKind::SolidBake => volume_images(renderer.context(), renderer.solid_volume_images(), &writer)?,
            PassKind::VolumeOccupancy => {
                volume_images(renderer.context(), renderer.volume_occupancy_images(), &writer)?
            }
            _ => Vec::new(),
        };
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
        let mut images = pass_images(ctx, pass, frame_resources, &writer)?;
        if pass.kind == PassKind::Volume {
            // What the pass marched through, as well as what it drew.
            images.extend(volume_images(ctx, &frame_resources.images.volumes, &writer)?);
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

/// A pass's outputs after it ran (the images of the resources it writes): colour targets,
/// the depth buffer, or for a shadow pass the tiles of its light.
fn pass_images(
    ctx: &Context,
    pass: &PlannedPass,
    frame: &crate::passes::FrameResources,
    writer: &ImageWriter,
) -> Result<Vec<ImageFile>> {
    let mut out = Vec::new();
    let written = pass.uses.iter().filter(|u| u.access.writes()).flat_map(|u| frame.images.of(u.resource));
    for image in written {
        let size = (image.extent().width, image.extent().height);
        let format = format_name(image.format());
        let readback = Readback::read_now(ctx, image)?;
        match pass.kind {
            PassKind::Shadow { map, .. } => {
                let shadows = frame.shadows;
                let Some(shadow_map) = shadows.maps.get(map) else { continue };
                let depth = readback.depth_f32()?;
                let (grey, w, h) = compose_view(shadows, shadow_map, &depth);
                let (raw, _, _) = light_tiles(shadows, shadow_map, &depth);
                let mut file =
                    writer.colour("shadow-map", "shadow map (this light's tiles)", &grey, (w, h), &format)?;
                file.role = "shadow map";
                file.exr = Some(writer.raw_depth_exr("shadow-map", &raw, (w, h))?);
                out.push(file);
            }
            _ if image.aspect().contains(vk::ImageAspectFlags::DEPTH) => {
                out.push(writer.depth("depth", image.name(), &readback.depth_f32()?, size, &format)?);
            }
            _ => {
                let rgba = crate::renderer::frames::linear_rgba(&readback)?;
                out.push(writer.colour(&slug(image.name()), image.name(), &rgba, size, &format)?)
            }
        }
    }
    Ok(out)
}

/// The first `levels` levels (all: None) of the environment's cube, six faces and a cross each.
fn cube_images(renderer: &Renderer, writer: &ImageWriter, levels: Option<u32>) -> Result<Vec<ImageFile>> {
    let ctx = renderer.context();
    let (cube, _) = renderer.environment_images();
    let mut out = Vec::new();
    if let Some(cube) = cube {
        for level in 0..levels.unwrap_or(cube.mip_levels()).min(cube.mip_levels()) {
            let readback = Readback::read_level_now(ctx, cube, level)?;
            let (n, _) = readback.size();
            // An 8-bit KTX2 cube is stored as its sRGB codes.
            let faces = crate::renderer::frames::linear_rgba(&readback)?;
            let format = format_name(cube.format());
            let per_face = (n * n * 4) as usize;
            for (face, name) in FACE_NAMES.iter().enumerate() {
                let texels = &faces[face * per_face..(face + 1) * per_face];
                let mut file = writer.colour(
                    &format!("cube-level{level}-{name}"),
                    &format!("cube level {level} {name}"),
                    texels,
                    (n, n),
                    &format,
                )?;
                file.role = "cube face";
                file.level = Some(level);
                out.push(file);
            }
            let (cross, w, h) = cube_cross(&faces, n as usize);
            let mut file = writer.colour(
                &format!("cube-level{level}-cross"),
                &format!("cube level {level}"),
                &cross,
                (w, h),
                &format,
            )?;
            file.role = "cube cross";
            file.level = Some(level);
            out.push(file);
        }
    }
    Ok(out)
}

/// Every level of the environment's lat-long map.
fn lat_long_images(renderer: &Renderer, writer: &ImageWriter) -> Result<Vec<ImageFile>> {
    let ctx = renderer.context();
    let (_, lat_long) = renderer.environment_images();
    let mut out = Vec::new();
    if let Some(map) = lat_long {
        for level in 0..map.mip_levels() {
            let readback = Readback::read_level_now(ctx, map, level)?;
            let mut file = writer.colour(
                &format!("lat-long-level{level}"),
                &format!("lat-long level {level}"),
                &readback.rgba_f32()?,
                readback.size(),
                &format_name(map.format()),
            )?;
            file.role = "lat-long";
            file.level = Some(level);
            out.push(file);
        }
    }
    Ok(out)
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

/// Every level of every texture that has a chain.
fn mip_chain_images(renderer: &Renderer, writer: &ImageWriter) -> Result<Vec<ImageFile>> {
    let ctx = renderer.context();
    let mut out = Vec::new();
    // Block-compressed textures (BC7 from a KTX2) are left out: the page shows RGBA8 levels,
    // and `--transcode rgba8` captures the same levels decoded.
    let rgba8 = |t: &Image| matches!(t.format(), vk::Format::R8G8B8A8_UNORM | vk::Format::R8G8B8A8_SRGB);
    for (t, texture) in renderer.texture_images().iter().enumerate().filter(|(_, t)| t.mip_levels() > 1 && rgba8(t)) {
        out.extend(texture_levels(ctx, t, texture, writer)?);
    }
    Ok(out)
}

fn texture_levels(ctx: &Context, index: usize, texture: &Image, writer: &ImageWriter) -> Result<Vec<ImageFile>> {
    let mut out = Vec::new();
    for level in 0..texture.mip_levels() {
        let readback = Readback::read_level_now(ctx, texture, level)?;
        let mut file = writer.rgba8(
            &format!("texture{index}-{}-level{level}", slug(texture.name())),
            &format!("{} level {level}", texture.name()),
            readback.rgba8()?,
            readback.size(),
            &format_name(texture.format()),
        )?;
        file.level = Some(level);
        out.push(file);
    }
    Ok(out)
}
