//! How the shadow atlas is laid out: a square tile per directional or spot light and one per
//! cube face of a point light, each of its own side (shadow::coverage sizes point lights'
//! faces), packed into rows, largest first, in the smallest image that holds them. The image
//! is as large as the maps in use and no larger: its allocation, first touch and clears cost
//! only what the scene needs. Pure arithmetic, shared by the frame plan (which reports the
//! atlas) and the renderer (which makes it).

use crate::scene::LightKind;

/// The largest atlas side: shadow.glsl unpacks a point light's face origins from 14 bits.
pub const MAX_ATLAS_SIDE: u32 = 1 << 14;

/// One square tile: where it starts in the atlas and its side, in texels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tile {
    pub origin: [u32; 2],
    pub side: u32,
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
    /// The texels the tiles cover (what the shadow passes clear and draw).
    pub fn used_texels(&self) -> u64 {
        self.maps.iter().flat_map(|m| &m.tiles).map(|t| u64::from(t.side) * u64::from(t.side)).sum()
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
    let sides: Vec<(usize, usize, u32)> = maps
        .iter()
        .enumerate()
        .flat_map(|(m, (_, sides))| sides.iter().enumerate().map(move |(t, &side)| (m, t, side)))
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
    for (&(m, _, side), origin) in sides.iter().zip(origins) {
        placed[m].tiles.push(Tile { origin, side });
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

    fn overlaps(a: &Tile, b: &Tile) -> bool {
        let ([ax, ay], [bx, by]) = (a.origin, b.origin);
        ax < bx + b.side && bx < ax + a.side && ay < by + b.side && by < ay + a.side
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
                assert!(a.origin[0] + a.side <= layout.width && a.origin[1] + a.side <= layout.height, "{layout:?}");
                assert!(tiles[i + 1..].iter().all(|b| !overlaps(a, b)), "{layout:?}");
            }
            let area = u64::from(layout.width) * u64::from(layout.height);
            assert!(area >= layout.used_texels() && area <= 2 * layout.used_texels(), "{layout:?}");
        }
    }

    #[test]
    fn what_does_not_fit_the_device_is_refused() {
        assert!(pack(&[(0, vec![8192; 6])], 16384).is_none());
        assert!(pack(&[(0, vec![8192; 4])], 16384).is_some());
        assert!(pack(&[(0, vec![8192; 5])], 16384).is_none());
        assert!(pack(&[(0, vec![8192; 4])], 32768).is_some(), "the atlas stays within 2^14 texels a side");
        assert!(pack(&[(0, vec![8192; 5])], 32768).is_none(), "the atlas stays within 2^14 texels a side");
        assert_eq!(pack(&[], 16384).unwrap().width, 0);
        let one = pack(&[(0, vec![2048])], 16384).unwrap();
        assert_eq!((one.width, one.height), (2048, 2048));
    }
}
