//! How the shadow atlas is laid out: a square tile per directional or spot light and one per
//! cube face of a point light, each of its own side (shadow::coverage sizes point lights'
//! faces), packed into rows, largest first, in the smallest image that holds them. The image
//! is as large as the maps in use and no larger: its allocation, first touch and clears cost
//! only what the scene needs. Pure arithmetic, shared by the frame plan (which reports the
//! atlas) and the renderer (which makes it).
//!
//! Each tile has a ring of GUARD texels around it that its shadow pass draws too, with the
//! tile's view widened to cover it: a filter reaching up to GUARD texels past the tile's
//! edge reads the depths that lie there instead of clamping to the edge, so shadow.glsl's
//! kernels read 2x2 texels at a time by gather with no per-texel clamps.

use crate::scene::LightKind;
use glam::{Mat4, Vec3};

/// The largest atlas side: shadow.glsl unpacks a point light's face origins from 14 bits.
pub const MAX_ATLAS_SIDE: u32 = 1 << 14;

/// The texels drawn around each tile: the reach of the widest kernel past its centre texel
/// (PCF 5x5), which shadow.glsl's filters rely on (tests/shadow_filters.rs checks that they
/// read no further).
pub const GUARD: u32 = 2;

/// One square tile: where it starts in the atlas and its side, in texels, without its guard
/// ring.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tile {
    pub origin: [u32; 2],
    pub side: u32,
}

impl Tile {
    /// The texels its shadow pass clears and draws: the tile and its guard ring, as origin
    /// and side.
    pub fn drawn(&self) -> ([u32; 2], u32) {
        (self.origin.map(|v| v - GUARD), self.side + 2 * GUARD)
    }

    /// `view_proj`, whose clip x and y span the tile, widened to span the drawn square: the
    /// tile's own texels see what they would under `view_proj` (the view the lookups use),
    /// the guard ring what lies just past them.
    pub fn drawing_view(&self, view_proj: Mat4) -> Mat4 {
        let widen = self.side as f32 / self.drawn().1 as f32;
        Mat4::from_scale(Vec3::new(widen, widen, 1.0)) * view_proj
    }
}

/// One light's tiles: one, or a point light's six cube faces in Vulkan's order (+X, -X, +Y,
/// -Y, +Z, -Z).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MapPlace {
    pub light: usize,
    pub tiles: Vec<Tile>,
}

impl MapPlace {
    /// The largest of its tiles' sides.
    pub fn largest_side(&self) -> u32 {
        self.tiles.iter().map(|t| t.side).max().unwrap_or(0)
    }
}

/// The atlas: its size in texels and every light's tiles, in the order the maps were given.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Layout {
    pub width: u32,
    pub height: u32,
    pub maps: Vec<MapPlace>,
}

impl Layout {
    /// The texels the shadow passes clear and draw: the tiles and their guard rings.
    pub fn used_texels(&self) -> u64 {
        self.maps.iter().flat_map(|m| &m.tiles).map(|t| u64::from(t.drawn().1).pow(2)).sum()
    }
}

/// How many tiles a light's shadow map takes: six cube faces for a point light.
pub fn tiles_for(kind: &LightKind) -> u32 {
    if matches!(kind, LightKind::Point { .. }) {
        6
    } else {
        1
    }
}

/// The maps, each a light and its tiles' sides, packed into one image no wider or taller than
/// `max_dimension` (and MAX_ATLAS_SIDE), or None when they do not fit. Rows of tiles, largest
/// first; of the row widths tried (the largest tile, and the sums of the first tiles in that
/// order) the one giving the smallest image wins.
pub fn pack(maps: &[(usize, Vec<u32>)], max_dimension: u32) -> Option<Layout> {
    let max_dimension = max_dimension.min(MAX_ATLAS_SIDE);
    // What is packed is each tile with its guard ring.
    let sides: Vec<(usize, usize, u32)> = maps
        .iter()
        .enumerate()
        .flat_map(|(m, (_, sides))| sides.iter().enumerate().map(move |(t, &side)| (m, t, side + 2 * GUARD)))
        .collect();
    let mut order: Vec<usize> = (0..sides.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(sides[i].2));
    let widest = sides.iter().map(|s| s.2).max().unwrap_or(0);
    let mut widths = vec![widest];
    let mut sum = 0u64;
    for &i in &order {
        sum += u64::from(sides[i].2);
        if sum > u64::from(widest) && sum <= u64::from(max_dimension) {
            widths.push(sum as u32);
        }
    }
    let (width, height, origins) = widths
        .into_iter()
        .map(|width| rows(&sides, &order, width))
        .filter(|(w, h, _)| *w <= u64::from(max_dimension) && *h <= u64::from(max_dimension))
        .min_by_key(|(w, h, _)| (w * h, *w.max(h)))?;
    let mut placed: Vec<MapPlace> =
        maps.iter().map(|(light, sides)| MapPlace { light: *light, tiles: Vec::with_capacity(sides.len()) }).collect();
    for (&(m, _, drawn), origin) in sides.iter().zip(origins) {
        placed[m].tiles.push(Tile { origin: origin.map(|v| v + GUARD), side: drawn - 2 * GUARD });
    }
    Some(Layout { width: width as u32, height: height as u32, maps: placed })
}

/// The tiles in `order`, left to right in rows of at most `width` texels: the image's width
/// and height and each tile's origin (in the tiles' own order).
fn rows(sides: &[(usize, usize, u32)], order: &[usize], width: u32) -> (u64, u64, Vec<[u32; 2]>) {
    let mut origins = vec![[0, 0]; sides.len()];
    let (mut x, mut y, mut row_height, mut used_width) = (0u64, 0u64, 0u64, 0u64);
    for &i in order {
        let side = u64::from(sides[i].2);
        if x > 0 && x + side > u64::from(width) {
            y += row_height;
            x = 0;
            row_height = 0;
        }
        origins[i] = [x as u32, y.min(u64::from(u32::MAX)) as u32];
        x += side;
        row_height = row_height.max(side);
        used_width = used_width.max(x);
    }
    (used_width, y + row_height, origins)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether the drawn squares (tile and guard ring) of a and b share a texel.
    fn overlaps(a: &Tile, b: &Tile) -> bool {
        let (([ax, ay], a_side), ([bx, by], b_side)) = (a.drawn(), b.drawn());
        ax < bx + b_side && bx < ax + a_side && ay < by + b_side && by < ay + a_side
    }

    #[test]
    fn tiles_are_disjoint_inside_the_image_and_keep_their_order() {
        let cases: Vec<Vec<(usize, Vec<u32>)>> = vec![
            vec![(0, vec![2048])],
            vec![(0, vec![1024, 64, 64, 1024, 512, 1024]), (1, vec![512; 6]), (2, vec![2048])],
            vec![(3, vec![256]), (5, vec![256]), (7, vec![256])],
            vec![(0, vec![64; 6]), (1, vec![4096]), (2, vec![128; 6]), (3, vec![1000])],
        ];
        for maps in cases {
            let layout = pack(&maps, 16384).unwrap();
            let given: Vec<(usize, Vec<u32>)> =
                layout.maps.iter().map(|m| (m.light, m.tiles.iter().map(|t| t.side).collect())).collect();
            assert_eq!(given, maps);
            let tiles: Vec<&Tile> = layout.maps.iter().flat_map(|m| &m.tiles).collect();
            for (i, a) in tiles.iter().enumerate() {
                let ([x, y], side) = a.drawn();
                assert!(x + side <= layout.width && y + side <= layout.height, "{layout:?}");
                assert!(a.origin.iter().all(|&v| v >= GUARD), "{layout:?}");
                assert!(tiles[i + 1..].iter().all(|b| !overlaps(a, b)), "{layout:?}");
            }
            let area = u64::from(layout.width) * u64::from(layout.height);
            assert!(area >= layout.used_texels() && area <= 2 * layout.used_texels(), "{layout:?}");
        }
    }

    #[test]
    fn the_drawing_view_keeps_the_tile_s_texels_where_the_view_puts_them() {
        let tile = Tile { origin: [100, 40], side: 256 };
        let ([x0, y0], drawn) = tile.drawn();
        let eye = Vec3::new(1.0, 2.0, 3.0);
        let view = Mat4::perspective_infinite_reverse_rh(1.3, 1.0, 0.1) * Mat4::look_at_rh(eye, Vec3::ZERO, Vec3::Y);
        let widened = tile.drawing_view(view);
        // Window coordinates in the atlas, and depth, of p under a view spanning the square.
        let window = |m: Mat4, p: Vec3, origin: [u32; 2], side: u32| {
            let c = m * p.extend(1.0);
            let ndc = c.truncate() / c.w;
            let at = |v: f32, o: u32| (v * 0.5 + 0.5) * side as f32 + o as f32;
            Vec3::new(at(ndc.x, origin[0]), at(ndc.y, origin[1]), ndc.z)
        };
        for p in [Vec3::ZERO, Vec3::new(0.5, -0.3, 0.2), Vec3::new(-1.0, 0.7, -0.4), Vec3::new(2.0, 1.0, 0.5)] {
            let (seen, drawn_at) = (window(view, p, tile.origin, tile.side), window(widened, p, [x0, y0], drawn));
            assert!((seen - drawn_at).abs().max_element() < 1e-3, "{p}: {seen} against {drawn_at}");
        }
        // The ring: the view's clip edge (ndc 1) lands GUARD texels inside the drawn square's.
        let edge = widened * view.inverse() * glam::Vec4::new(1.0, 1.0, 0.5, 1.0);
        let ndc = edge.x / edge.w;
        assert!(((ndc * 0.5 + 0.5) * drawn as f32 - (drawn - GUARD) as f32).abs() < 1e-3, "{ndc}");
    }

    #[test]
    fn what_does_not_fit_the_device_is_refused() {
        // Four tiles of 8188 and their guard rings fill 16384 x 16384 exactly.
        let most = 8192 - 2 * GUARD;
        assert!(pack(&[(0, vec![most; 6])], 16384).is_none());
        assert!(pack(&[(0, vec![most; 4])], 16384).is_some());
        assert!(pack(&[(0, vec![most + 1; 4])], 16384).is_none(), "the guard rings count");
        assert!(pack(&[(0, vec![most; 5])], 16384).is_none());
        assert!(pack(&[(0, vec![most; 4])], 32768).is_some(), "the atlas stays within 2^14 texels a side");
        assert!(pack(&[(0, vec![most; 5])], 32768).is_none(), "the atlas stays within 2^14 texels a side");
        assert_eq!(pack(&[], 16384).unwrap().width, 0);
        let one = pack(&[(0, vec![2048])], 16384).unwrap();
        assert_eq!((one.width, one.height), (2048 + 2 * GUARD, 2048 + 2 * GUARD));
        assert_eq!(one.maps[0].tiles[0], Tile { origin: [GUARD, GUARD], side: 2048 });
    }
}
