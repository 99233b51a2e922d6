//! Whether a UV set can hold a baked texture, and which triangle each texel belongs to.
//!
//! A texel can store one AO value, so the UV set must map the surface one to one into the
//! unit square: no texel centre inside two triangles, no coordinate outside [0, 1] (a
//! repeating texture gives two surface points one texel), and no triangle with area on the
//! surface but none in UV space (it would read its neighbours' texels).

use glam::{DVec2, Vec2};

/// The triangle and barycentric coordinates at one texel's centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexelHit {
    pub triangle: usize,
    pub barycentric: [f64; 3],
}

/// A usable UV layout: per texel (row-major, row 0 at v = 0), the surface point there.
pub struct TexelMap {
    pub size: u32,
    pub hits: Vec<Option<TexelHit>>,
}

/// Barycentrics of texel centres within this of an edge count as on the edge: shared by the
/// two triangles that meet there, not an overlap.
const EDGE: f64 = 1e-6;

/// Why `uv` cannot hold a texture of `size` x `size` texels for the triangles `indices`
/// (whose 3D areas are `areas`), or the texel map when it can.
pub fn texel_map(uv: &[Vec2], indices: &[u32], areas: &[f64], size: u32) -> Result<TexelMap, String> {
    if uv.is_empty() {
        return Err("it is absent".into());
    }
    if let Some(u) = uv.iter().find(|u| !(0.0..=1.0).contains(&u.x) || !(0.0..=1.0).contains(&u.y)) {
        return Err(format!("it leaves [0, 1] (at {u}), so a texture would repeat over the surface"));
    }
    let s = f64::from(size);
    let mut hits: Vec<Option<TexelHit>> = vec![None; (size * size) as usize];
    let mut overlaps = 0usize;
    let mut flat = 0usize;
    for (t, tri) in indices.chunks_exact(3).enumerate() {
        let [a, b, c] = [0, 1, 2].map(|k| uv[tri[k] as usize].as_dvec2() * s);
        let area = (b - a).perp_dot(c - a);
        if area.abs() < 1e-12 {
            flat += usize::from(areas[t] > 0.0);
            continue;
        }
        let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
        // Texel (x, y) has its centre at (x + 0.5, y + 0.5).
        let first = |v: f64| ((v - 0.5).ceil() as i64).max(0);
        let last = |v: f64| ((v - 0.5).floor() as i64).min(i64::from(size) - 1);
        for y in first(lo.y)..=last(hi.y) {
            for x in first(lo.x)..=last(hi.x) {
                let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                let w =
                    [(c - b).perp_dot(p - b) / area, (a - c).perp_dot(p - c) / area, (b - a).perp_dot(p - a) / area];
                if w.iter().any(|&w| w < -EDGE) {
                    continue;
                }
                let slot = &mut hits[(y * i64::from(size) + x) as usize];
                match slot {
                    Some(other) if interior(&other.barycentric) && interior(&w) => overlaps += 1,
                    Some(_) => {}
                    None => *slot = Some(TexelHit { triangle: t, barycentric: w }),
                }
            }
        }
    }
    if overlaps > 0 {
        return Err(format!(
            "it overlaps: {overlaps} texel centre(s) of the {size}x{size} map lie inside two triangles"
        ));
    }
    if flat > 0 {
        return Err(format!("{flat} triangle(s) have area on the surface but none in UV space"));
    }
    Ok(TexelMap { size, hits })
}

fn interior(w: &[f64; 3]) -> bool {
    w.iter().all(|&w| w > EDGE)
}

/// Fills texels no triangle covers from their covered neighbours, ring by ring (`rings` of
/// them), so that bilinear filtering and mip levels at an island's edge do not pull in the
/// empty background; what is left is 1 (open). `covered` marks the texels that have values.
pub fn dilate(values: &mut [f32], covered: &mut [bool], size: u32, rings: u32) {
    let s = size as i64;
    for _ in 0..rings {
        let before = covered.to_vec();
        let read = values.to_vec();
        for y in 0..s {
            for x in 0..s {
                let i = (y * s + x) as usize;
                if before[i] {
                    continue;
                }
                let (mut sum, mut n) = (0.0f32, 0u32);
                for (dx, dy) in [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (1, -1), (-1, 1), (1, 1)] {
                    let (nx, ny) = (x + dx, y + dy);
                    if (0..s).contains(&nx) && (0..s).contains(&ny) && before[(ny * s + nx) as usize] {
                        sum += read[(ny * s + nx) as usize];
                        n += 1;
                    }
                }
                if n > 0 {
                    values[i] = sum / n as f32;
                    covered[i] = true;
                }
            }
        }
    }
    for (v, c) in values.iter_mut().zip(covered.iter()) {
        if !c {
            *v = 1.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const QUAD: [u32; 6] = [0, 1, 2, 0, 2, 3];

    fn square(lo: f32, hi: f32) -> Vec<Vec2> {
        vec![Vec2::new(lo, lo), Vec2::new(hi, lo), Vec2::new(hi, hi), Vec2::new(lo, hi)]
    }

    #[test]
    fn a_square_covering_the_map_gives_every_texel_one_triangle() {
        let map = texel_map(&square(0.0, 1.0), &QUAD, &[1.0, 1.0], 8).unwrap();
        assert!(map.hits.iter().all(Option::is_some));
        // Texel (7, 0) lies in the first triangle (0, 1, 2), near corner 1.
        assert_eq!(map.hits[7].unwrap().triangle, 0);
        let w = map.hits[7].unwrap().barycentric;
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12 && w[1] > 0.8, "{w:?}");
    }

    #[test]
    fn overlapping_repeating_and_flat_layouts_are_refused_with_the_reason() {
        // Two quads on the same UVs (a mirrored or shared island).
        let mut uv = square(0.1, 0.9);
        uv.extend(square(0.1, 0.9));
        let indices = [0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7];
        let e = texel_map(&uv, &indices, &[1.0; 4], 16).err().unwrap();
        assert!(e.contains("overlaps"), "{e}");
        // Adjacent quads sharing an edge are not an overlap.
        let mut side_by_side = vec![Vec2::new(0.0, 0.0), Vec2::new(0.5, 0.0), Vec2::new(0.5, 1.0), Vec2::new(0.0, 1.0)];
        side_by_side.extend([Vec2::new(0.5, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.5, 1.0)]);
        assert!(texel_map(&side_by_side, &indices, &[1.0; 4], 16).is_ok());
        let e = texel_map(&square(0.0, 2.0), &QUAD, &[1.0; 2], 16).err().unwrap();
        assert!(e.contains("leaves [0, 1]"), "{e}");
        let mut collapsed = square(0.0, 1.0);
        collapsed[2] = collapsed[0];
        let e = texel_map(&collapsed, &QUAD, &[1.0; 2], 16).err().unwrap();
        assert!(e.contains("none in UV space"), "{e}");
        assert_eq!(texel_map(&[], &QUAD, &[1.0; 2], 16).err().unwrap(), "it is absent");
    }

    #[test]
    fn dilation_fills_the_background_from_the_island_and_leaves_the_rest_open() {
        let mut values = vec![0.0f32; 16];
        let mut covered = vec![false; 16];
        values[5] = 0.25;
        covered[5] = true;
        dilate(&mut values, &mut covered, 4, 1);
        // The ring around texel (1, 1) takes its value; the far column and row stay open.
        assert_eq!(values[0], 0.25);
        assert_eq!(values[10], 0.25);
        assert_eq!(values[3], 1.0);
        assert_eq!(values[15], 1.0);
    }
}
