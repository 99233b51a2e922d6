//! Sub-pixel sample offsets for `--spp N`: the pixel is split into a sqrt(N) x sqrt(N) grid
//! with one jittered sample per cell when N is a square (stratified), else N jittered
//! samples. Deterministic: the same N gives the same offsets, so renders are reproducible.

/// A fixed-seed hash to [0, 1) (splitmix64), enough for jitter and free of dependencies.
fn unit(seed: u64) -> f32 {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 40) as f32 / (1u64 << 24) as f32
}

/// Offsets in pixels, each in [-0.5, 0.5)^2 around the pixel centre; one zero offset for N = 1.
pub fn offsets(spp: u32) -> Vec<[f32; 2]> {
    if spp <= 1 {
        return vec![[0.0, 0.0]];
    }
    let side = (spp as f64).sqrt().round() as u32;
    if side * side == spp {
        let cell = 1.0 / side as f32;
        (0..spp)
            .map(|i| {
                let (cx, cy) = (i % side, i / side);
                let jx = unit(u64::from(i) * 2);
                let jy = unit(u64::from(i) * 2 + 1);
                [(cx as f32 + jx) * cell - 0.5, (cy as f32 + jy) * cell - 0.5]
            })
            .collect()
    } else {
        (0..spp).map(|i| [unit(u64::from(i) * 2) - 0.5, unit(u64::from(i) * 2 + 1) - 0.5]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stratified_offsets_put_one_sample_in_every_cell() {
        let o = offsets(16);
        assert_eq!(o.len(), 16);
        let mut cells = [false; 16];
        for [x, y] in &o {
            assert!((-0.5..0.5).contains(x) && (-0.5..0.5).contains(y));
            let cell = (((y + 0.5) * 4.0) as usize) * 4 + ((x + 0.5) * 4.0) as usize;
            cells[cell] = true;
        }
        assert!(cells.iter().all(|&c| c), "a cell has no sample");
        assert_eq!(offsets(16), o, "offsets are deterministic");
    }

    #[test]
    fn jittered_offsets_cover_the_pixel_evenly_on_average() {
        let o = offsets(1000);
        let mean = o.iter().fold([0.0f32; 2], |m, p| [m[0] + p[0] / 1000.0, m[1] + p[1] / 1000.0]);
        assert!(mean[0].abs() < 0.03 && mean[1].abs() < 0.03, "{mean:?}");
        assert_eq!(offsets(1), vec![[0.0, 0.0]]);
    }
}
