//! The frame's shadow maps: one 2D depth image (the atlas) holding a square tile per
//! directional or spot light of the plan and six per point light (its cube faces, in Vulkan's
//! face order, each sized by shadow::coverage), where the plan's layout puts them
//! (shadow::atlas), with each light's views. One image for
//! every light keeps the shadows to one descriptor of the per-stage sampler budget that
//! textures need, and a tile index, unlike an index into an array of descriptors, may differ
//! between neighbouring pixels (along a cube's seams).
//!
//! Why not a layered image with a comparison sampler: on lavapipe (Mesa 22.3.6, LLVM 15) a
//! textured forward shader then crashed LLVM when the draw's shader variant was compiled
//! (a SIGSEGV in EarlyCSE), even with the shadow code reduced to a constant; a plain 2D
//! image read with texelFetch and textureGather does not. The shader compares depths itself
//! (shadow.glsl).
//!
//! A frame whose plan has no shadow pass gets no atlas: its descriptor set has no binding
//! for one, and its shaders are the variants that declare none (plan::features).

use super::conv;
use crate::error::{Error, Result};
use crate::gpu::image::Image;
use crate::gpu::sampler::Sampler;
use crate::gpu::Context;
use crate::plan::resources::Resource;
use crate::plan::FramePlan;
use crate::scene::texture::{Filter, SamplerDesc, Wrap};
use crate::scene::{Camera, LightKind, Scene};
use crate::shadow::atlas;
pub use crate::shadow::views::scene_bounds;
use crate::shadow::views::{self, Bounds, CameraFrustum, LightView};
use ash::vk;
use glam::{DVec3, Mat4};

/// A directional light's angular diameter, in degrees, when its `extras.light_size` is
/// unset: about twice the sun's (0.53 degrees), so PCSS's penumbrae are visible.
pub const DEFAULT_SUN_DIAMETER_DEG: f64 = 1.0;
/// A point or spot light's diameter when unset, as a fraction of the scene's diagonal.
pub const DEFAULT_LIGHT_DIAMETER: f64 = 0.02;

/// One light's shadow map: `views.len()` tiles of the atlas, where `place` says.
pub struct ShadowMap {
    pub light: usize,
    pub place: atlas::MapPlace,
    /// One view, or a point light's six cube faces, for positions relative to the render
    /// origin (gpu_scene::render_origin).
    pub views: Vec<LightView>,
    /// PCSS's light size: the tangent of the angular radius for a directional light, the
    /// radius in world units for the others.
    pub light_size: f32,
}

pub struct ShadowMaps {
    pub maps: Vec<ShadowMap>,
    /// The atlas's width in texels (0 without one).
    pub width: u32,
    sampler: Option<Sampler>,
}

/// How the atlas is sampled. The shader reads texels with texelFetch and textureGather,
/// which ignores the filter; clamping keeps a gather's texels past the atlas's edge (ones the
/// kernels leave out) inside the image.
pub const ATLAS_SAMPLER: SamplerDesc = SamplerDesc {
    wrap_s: Wrap::ClampToEdge,
    wrap_t: Wrap::ClampToEdge,
    mag: Filter::Nearest,
    min: Filter::Nearest,
    mipmap: None,
    max_anisotropy: 1,
};

impl ShadowMaps {
    /// The maps of the plan's shadow lights and the atlas that holds their tiles (None when
    /// the plan has no shadow pass); the renderer keeps the atlas in its FrameImages.
    pub fn new(ctx: &Context, scene: &Scene, plan: &FramePlan) -> Result<(ShadowMaps, Option<Image>)> {
        let bounds = scene_bounds(scene);
        let camera = &plan.view.camera;
        let frustum = if plan.shadow.whole_scene_fit { None } else { camera_frustum(camera, plan.view.aspect_f64()) };
        // The GPU sees positions relative to the render origin.
        let origin = super::render_origin(camera);
        let layout = &plan.shadow.atlas;
        let mut maps = Vec::new();
        for place in &layout.maps {
            let l = &scene.lights[place.light];
            let res = place.largest_side();
            let views = match l.kind {
                LightKind::Directional { direction } => vec![match &frustum {
                    Some(f) => views::directional_for(direction.as_dvec3(), f, &bounds, res),
                    None => views::directional(direction.as_dvec3(), &bounds, res),
                }],
                LightKind::Spot { position, direction, outer_cone, .. } => {
                    vec![views::spot(position.as_dvec3(), direction.as_dvec3(), f64::from(outer_cone), &bounds, res)]
                }
                LightKind::Point { position } => (place.tiles.iter().enumerate())
                    .map(|(face, tile)| views::point(position.as_dvec3(), &bounds, tile.side)[face])
                    .collect(),
            };
            let light_size = light_size_param(&l.kind, l.shadow.size.map(f64::from), &bounds) as f32;
            let views: Vec<LightView> = views.iter().map(|v| v.relative_to(origin)).collect();
            maps.push(ShadowMap { light: place.light, place: place.clone(), light_size, views });
        }
        let Some(spec) = plan.images.images(Resource::SHADOW_ATLAS).first() else {
            return Ok((ShadowMaps { maps: Vec::new(), width: 0, sampler: None }, None));
        };
        let format = conv::format(spec.format);
        // SAFETY: plain query on the context's physical device.
        let props = unsafe { ctx.instance().get_physical_device_format_properties(ctx.physical_device(), format) };
        let needed = vk::FormatFeatureFlags::SAMPLED_IMAGE | vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT;
        if !props.optimal_tiling_features.contains(needed) {
            return Err(Error::Unsupported(format!("this device cannot render and sample {format:?} shadow maps")));
        }
        let atlas = conv::image(ctx, spec)?;
        let sampler = conv::sampler(ctx, "shadow atlas sampler", &ATLAS_SAMPLER)?;
        Ok((ShadowMaps { maps, width: layout.width, sampler: Some(sampler) }, Some(atlas)))
    }

    /// The shadow-atlas binding, when there is an atlas.
    pub fn binding(&self, atlas: Option<&Image>) -> Option<(vk::ImageView, vk::Sampler)> {
        Some((atlas?.view(), self.sampler.as_ref()?.raw))
    }

    /// What the shadow pass draws for `map`'s face `face`: the texels of its tile and guard
    /// ring in the atlas, and the face's view widened to cover them (Tile::drawing_view).
    pub fn face_drawing(map: &ShadowMap, face: u32) -> (vk::Rect2D, Mat4) {
        let tile = map.place.tiles[face as usize];
        let ([x, y], drawn) = tile.drawn();
        let rect = vk::Rect2D {
            offset: vk::Offset2D { x: x as i32, y: y as i32 },
            extent: vk::Extent2D { width: drawn, height: drawn },
        };
        (rect, tile.drawing_view(map.views[face as usize].view_proj))
    }
}

/// The debug view of one light's map from the atlas's depths (row-major, atlas width): its
/// tiles as light_tiles lays them out, as grey RGBA (nearer brighter, from 0.1 at the
/// farthest covered texel to 1 at the nearest; 0 where nothing was drawn).
pub fn compose_view(shadows: &ShadowMaps, map: &ShadowMap, depth: &[f32]) -> (Vec<f32>, u32, u32) {
    let (depths, width, height) = light_tiles(shadows, map, depth);
    let (lo, hi) =
        depths.iter().copied().filter(|d| *d > 0.0).fold((f32::MAX, 0.0f32), |(lo, hi), d| (lo.min(d), hi.max(d)));
    let rgba = depths
        .iter()
        .flat_map(|&d| {
            let v = if d > 0.0 { 0.1 + 0.9 * (d - lo) / (hi - lo).max(f32::MIN_POSITIVE) } else { 0.0 };
            [v, v, v, 1.0]
        })
        .collect();
    (rgba, width, height)
}

/// One light's tiles from the atlas's depths (row-major, atlas width), three to a row in
/// cells of the largest tile's side (a smaller face in its cell's top-left corner, 0 around
/// it), raw depths, with their width and height.
pub fn light_tiles(shadows: &ShadowMaps, map: &ShadowMap, depth: &[f32]) -> (Vec<f32>, u32, u32) {
    let atlas_width = shadows.width as usize;
    let cell = map.place.largest_side() as usize;
    let faces = map.place.tiles.len();
    let (width, height) = (cell * faces.min(3), cell * faces.div_ceil(3));
    let mut out = vec![0.0; width * height];
    for (face, tile) in map.place.tiles.iter().enumerate() {
        let (side, [x0, y0]) = (tile.side as usize, tile.origin.map(|v| v as usize));
        let (cx, cy) = ((face % 3) * cell, (face / 3) * cell);
        for y in 0..side {
            let src = (y0 + y) * atlas_width + x0;
            let dst = (cy + y) * width + cx;
            out[dst..dst + side].copy_from_slice(&depth[src..src + side]);
        }
    }
    (out, width as u32, height as u32)
}

/// PCSS's light-size parameter (see ShadowMap::light_size) from `extras.light_size`: for a
/// directional light its angular diameter in degrees, for the others its diameter in scene
/// units; the defaults above when unset.
pub fn light_size_param(kind: &LightKind, size: Option<f64>, bounds: &Bounds) -> f64 {
    match kind {
        LightKind::Directional { .. } => (0.5 * size.unwrap_or(DEFAULT_SUN_DIAMETER_DEG)).to_radians().tan(),
        _ => 0.5 * size.unwrap_or(DEFAULT_LIGHT_DIAMETER * 2.0 * bounds.radius()),
    }
}

/// What the directional fit needs of the camera; `None` for an orthographic camera (whose
/// lights get the whole-scene fit) or a degenerate one.
pub fn camera_frustum(camera: &Camera, aspect: f64) -> Option<CameraFrustum> {
    let forward = (camera.target - camera.eye).as_dvec3().normalize_or_zero();
    if camera.orthographic.is_some() || forward == DVec3::ZERO {
        return None;
    }
    Some(CameraFrustum {
        eye: camera.eye.as_dvec3(),
        forward,
        tan_half_y: (0.5 * f64::from(camera.yfov_degrees)).to_radians().tan(),
        aspect,
        near: f64::from(camera.znear),
        far: camera.zfar.map(f64::from),
    })
}
