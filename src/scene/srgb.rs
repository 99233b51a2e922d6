//! The sRGB transfer function (IEC 61966-2-1) both ways: exact, and by tables where a power
//! per channel would be most of the work (decoding 8-bit images, encoding PNGs and CPU mip
//! levels).

/// The linear value of each 8-bit sRGB code: a table, since a power per channel is most of
/// decoding an 8-bit image (35 ms of a 1024x768 frame's readback on the CI machine).
pub fn srgb8_to_linear() -> &'static [f32; 256] {
    static TABLE: std::sync::OnceLock<[f32; 256]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|code| srgb_to_linear(code as f32 / 255.0)))
}

/// The sRGB transfer function's inverse, for a code in [0, 1].
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The sRGB transfer function (IEC 61966-2-1) from linear [0, 1] to an 8-bit code.
pub fn linear_to_srgb8(x: f32) -> u8 {
    let x = x.clamp(0.0, 1.0);
    let s = if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0 + 0.5).floor() as u8
}

/// linear_to_srgb8 without a powf per channel: the smallest linear value of each code,
/// found by bisection on linear_to_srgb8 itself, so the two agree exactly (it is monotonic),
/// and per 1/4096 of [0, 1] the code where that bucket starts. Codes lie at least 1/(255 *
/// 12.92) = 3.0e-4 apart in linear light (the spacing of the linear segment near black), more
/// than a bucket's 2.4e-4, so a bucket holds at most one threshold: a lookup and a
/// comparison or two give the code. With it, encoding and writing builtin:default's 1280x720 PNG
/// went from 46 to 24 ms (`blinn render --timings`, "encode+write png", three runs each,
/// llvmpipe machine); the CPU mip chain (scene::mips) encodes its levels with it too.
pub struct SrgbThresholds {
    thresholds: [f32; 257],
    bucket_codes: Vec<u8>,
}

const SRGB_BUCKETS: usize = 4096;

impl SrgbThresholds {
    /// The table, built once per process (about 0.3 ms) and shared.
    pub fn shared() -> &'static SrgbThresholds {
        static TABLE: std::sync::OnceLock<SrgbThresholds> = std::sync::OnceLock::new();
        TABLE.get_or_init(SrgbThresholds::new)
    }

    fn new() -> SrgbThresholds {
        // thresholds[256] = +inf: nothing reaches a code past 255.
        let mut thresholds = [f32::INFINITY; 257];
        thresholds[0] = 0.0;
        for (code, slot) in thresholds.iter_mut().enumerate().take(256).skip(1) {
            let (mut lo, mut hi) = (0.0f32, 1.0f32);
            // lo maps below `code`, hi to it or above; 40 halvings reach adjacent floats.
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if usize::from(linear_to_srgb8(mid)) >= code {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            *slot = hi;
        }
        let bucket_codes = (0..=SRGB_BUCKETS)
            .map(|b| {
                let start = b as f32 / SRGB_BUCKETS as f32;
                // The number of codes whose threshold is at or below the bucket's start, less 1.
                (thresholds.partition_point(|&t| t <= start) - 1) as u8
            })
            .collect();
        SrgbThresholds { thresholds, bucket_codes }
    }

    /// The code of linear x; NaN is 0, as in linear_to_srgb8.
    pub fn encode(&self, x: f32) -> u8 {
        let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
        // The code where x's bucket starts, one step off at most: the bucket holds at most
        // one threshold, and where the product rounds up onto the next bucket, x lies within
        // rounding of its start.
        let code = self.bucket_codes[(x * SRGB_BUCKETS as f32) as usize];
        if x < self.thresholds[usize::from(code)] {
            code - 1
        } else {
            code + u8::from(x >= self.thresholds[usize::from(code) + 1])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table agrees with the formula everywhere: at every threshold, just below it, and
    /// on a fine sweep.
    #[test]
    fn the_threshold_table_is_the_transfer_function() {
        let table = SrgbThresholds::new();
        for code in 1..256usize {
            let t = table.thresholds[code];
            assert_eq!(table.encode(t), linear_to_srgb8(t));
            let below = f32::from_bits(t.to_bits() - 1);
            assert_eq!(table.encode(below), linear_to_srgb8(below), "just below code {code}");
        }
        for i in 0..=100_000 {
            let x = i as f32 / 100_000.0 * 1.1 - 0.05;
            assert_eq!(table.encode(x), linear_to_srgb8(x), "{x}");
        }
        assert_eq!(table.encode(f32::NAN), linear_to_srgb8(f32::NAN));
        // At the buckets' edges, where the index's rounding matters, and either side of them.
        for b in 0..=SRGB_BUCKETS {
            let edge = b as f32 / SRGB_BUCKETS as f32;
            for x in [f32::from_bits(edge.to_bits().saturating_sub(1)), edge, f32::from_bits(edge.to_bits() + 1)] {
                assert_eq!(table.encode(x), linear_to_srgb8(x), "{x} at bucket {b}");
            }
        }
        // What the lookup relies on: no bucket holds two thresholds.
        let closest = table.thresholds[1..256].windows(2).map(|w| w[1] - w[0]).fold(f32::INFINITY, f32::min);
        assert!(closest > 1.0 / SRGB_BUCKETS as f32, "{closest}");
    }

    #[test]
    fn every_srgb8_code_survives_decoding_to_linear_and_back() {
        // An 8-bit sRGB colour target is read back as linear f32 and written to PNG again.
        for code in 0..=255u8 {
            let linear = srgb_to_linear(f32::from(code) / 255.0);
            assert_eq!(linear_to_srgb8(linear), code);
        }
    }
}
