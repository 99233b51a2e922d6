//! The shadow filters of shaders/include/shadow.glsl (hard, bilinear, PCF 3x3 and 5x5; the
//! last three read 2x2 texels at a time by gather) against an f64 filter of the same texels,
//! at lookup positions across a small tile: its edges, where the kernels reach into the
//! guard ring (shadow::atlas::GUARD), included. On lavapipe with validation on.

mod common;
mod kernels;

use blinn::scene::texture::ImageData;
use blinn::shader_interface::{SHADOW_BILINEAR, SHADOW_HARD, SHADOW_PCF3, SHADOW_PCF5};
use blinn::shadow::atlas::GUARD;
use kernels::shadow_cases::{evaluate, ShadowCase};

/// The tile's side, in texels.
const SIDE: i64 = 12;
/// Texels around the guard ring that no filter may read: a gather's fourth texel can land
/// there, and its comparison must be left out.
const POISON: i64 = 3;
/// Stored where no filter may read: the nearest depth, which shadows every receiver.
const POISON_CODE: u8 = 255;

struct Depths {
    codes: Vec<u8>,
    width: i64,
}

impl Depths {
    /// The tile and its guard ring hold codes 0-254 from a fixed hash; the ring beyond them
    /// holds POISON_CODE.
    fn new() -> Depths {
        let width = SIDE + 2 * (GUARD as i64 + POISON);
        let inner = POISON..width - POISON;
        let codes = (0..width * width)
            .map(|i| {
                let (x, y) = (i % width, i / width);
                if inner.contains(&x) && inner.contains(&y) {
                    ((i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 56) as u8 % 255
                } else {
                    POISON_CODE
                }
            })
            .collect();
        Depths { codes, width }
    }

    fn image(&self) -> ImageData {
        ImageData {
            name: "shadow filter depths".into(),
            width: self.width as u32,
            height: self.width as u32,
            rgba8: self.codes.iter().flat_map(|&c| [c, 0, 0, 255]).collect(),
            own_mips: Vec::new(),
            basis: None,
        }
    }

    fn origin(&self) -> i64 {
        POISON + GUARD as i64
    }

    /// The depth stored at texel t of the tile, which must lie within the guard ring.
    fn stored(&self, t: [i64; 2]) -> f64 {
        let guard = GUARD as i64;
        assert!(t.iter().all(|v| (-guard..SIDE + guard).contains(v)), "texel {t:?} lies past the guard ring");
        let [x, y] = t.map(|v| v + self.origin());
        f64::from(self.codes[(y * self.width + x) as usize]) / 255.0
    }

    fn lit_at(&self, t: [i64; 2], depth: f64) -> f64 {
        if depth >= self.stored(t) {
            1.0
        } else {
            0.0
        }
    }

    /// What the filter `kernel` gives at x (texels of the tile) for a receiver at `depth`.
    fn reference(&self, x: [f64; 2], depth: f64, kernel: u32) -> f64 {
        if kernel == SHADOW_BILINEAR {
            let s = x.map(|v| v - 0.5);
            let (i, f) = (s.map(|v| v.floor() as i64), s.map(|v| v - v.floor()));
            let at = |dx, dy| self.lit_at([i[0] + dx, i[1] + dy], depth);
            let top = at(0, 0) * (1.0 - f[0]) + at(1, 0) * f[0];
            let bottom = at(0, 1) * (1.0 - f[0]) + at(1, 1) * f[0];
            return top * (1.0 - f[1]) + bottom * f[1];
        }
        // On the tile's far edge (ndc 1) the texel is the last.
        let centre = x.map(|v| (v.floor() as i64).min(SIDE - 1));
        let r = i64::from(kernel / 2);
        let mut lit = 0.0;
        for dy in -r..=r {
            for dx in -r..=r {
                lit += self.lit_at([centre[0] + dx, centre[1] + dy], depth);
            }
        }
        lit / ((2 * r + 1) * (2 * r + 1)) as f64
    }
}

#[test]
fn gathered_filters_match_the_f64_filters_across_the_tile_and_its_edges() {
    let depths = Depths::new();
    let kernels = [SHADOW_HARD, SHADOW_BILINEAR, SHADOW_PCF3, SHADOW_PCF5];
    // Every quarter texel from one edge to the other (both ends included), each with a
    // receiver depth between two stored codes, so that no comparison is a tie.
    let steps = 4 * SIDE + 1;
    let mut cases = Vec::new();
    for kernel in kernels {
        for j in 0..steps {
            for i in 0..steps {
                let n = (kernel as i64 * steps + j) * steps + i;
                let code = (n as u64).wrapping_mul(0xD1B5_4A32_D192_ED03) >> 56;
                let depth = (code % 255) as f32 + 0.5;
                cases.push(ShadowCase { x: [i as f32 * 0.25, j as f32 * 0.25], depth: depth / 255.0, kernel });
            }
        }
    }
    let ctx = common::validated_context();
    let gpu = evaluate(&ctx, &depths.image(), [depths.origin() as u32; 2], SIDE as u32, &cases)
        .expect("the shadow filter kernel runs");
    common::assert_validation_clean(ctx);
    let mut worst = [0.0f64; 4];
    let mut partly_lit = [0usize; 4];
    for (case, &got) in cases.iter().zip(&gpu) {
        let want = depths.reference(case.x.map(f64::from), f64::from(case.depth), case.kernel);
        let k = kernels.iter().position(|&k| k == case.kernel).unwrap();
        worst[k] = worst[k].max((f64::from(got) - want).abs());
        partly_lit[k] += usize::from(want > 0.0 && want < 1.0);
        let bound = if case.kernel == SHADOW_BILINEAR { 1e-5 } else { 1e-6 };
        assert!((f64::from(got) - want).abs() <= bound, "{case:?}: the GPU gives {got}, the f64 filter {want}");
    }
    println!("largest differences (hard, bilinear, pcf3, pcf5): {worst:?}; partly lit cases: {partly_lit:?}");
    // The cases must exercise the filters: most PCF lookups see both lit and shadowed texels.
    let per_kernel = (steps * steps) as usize;
    assert!(partly_lit[2] > per_kernel / 2 && partly_lit[3] > per_kernel / 2, "{partly_lit:?}");
}
