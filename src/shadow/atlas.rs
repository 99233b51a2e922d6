//! How the shadow atlas is laid out: square tiles of --shadow-res texels in as square a
//! grid as fits, one tile per directional or spot light and six per point light. Pure
//! arithmetic, shared by the frame plan (which reports the atlas) and the renderer (which
//! makes it).

use crate::scene::{LightKind, Scene};

/// Columns and rows of an atlas of `tiles` tiles: as square as it gets, at least 1x1.
pub fn grid(tiles: u32) -> (u32, u32) {
    let columns = (f64::from(tiles.max(1)).sqrt().ceil() as u32).max(1);
    (columns, tiles.max(1).div_ceil(columns))
}

/// The most tiles of side `res` an image of side at most `max_dimension` holds.
pub fn max_tiles(res: u32, max_dimension: u32) -> u32 {
    let per_side = max_dimension / res.max(1);
    per_side * per_side
}

/// How many tiles a light's shadow map takes: six cube faces for a point light.
pub fn tiles_for(kind: &LightKind) -> u32 {
    if matches!(kind, LightKind::Point { .. }) {
        6
    } else {
        1
    }
}

/// How many of `lights` (in order) fit in an atlas of `max_tiles` tiles.
pub fn maps_within_tiles(scene: &Scene, lights: &[usize], max_tiles: u32) -> usize {
    let mut used = 0;
    lights
        .iter()
        .take_while(|&&l| {
            used += tiles_for(&scene.lights[l].kind);
            used <= max_tiles
        })
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_atlas_grid_is_as_square_as_it_gets_and_fits_the_device() {
        assert_eq!(grid(0), (1, 1));
        assert_eq!(grid(1), (1, 1));
        assert_eq!(grid(3), (2, 2));
        assert_eq!(grid(9), (3, 3));
        assert_eq!(grid(10), (4, 3));
        for n in 1..=64 {
            let (c, r) = grid(n);
            assert!(c * r >= n && c >= r && (c - 1) * r < n, "{n}: {c}x{r}");
        }
        // 16384 / 2048 = 8 tiles a side; grid(64) is 8x8.
        assert_eq!(max_tiles(2048, 16384), 64);
        assert_eq!(max_tiles(8192, 16384), 4);
        assert_eq!(max_tiles(8192, 4096), 0);
    }
}
