//! Image error metrics between a test render and a reference. Both images are linear RGBA f32,
//! row-major, four floats a pixel (the renderer's `Frame.rgba`), of the same size; alpha is
//! ignored. RMSE and PSNR are measured in linear light, FLIP on the sRGB8 images a viewer sees.

use crate::error::{Error, Result};
use crate::output::linear_to_srgb8;

/// Checks that both images hold the same, non-zero number of whole RGBA pixels.
fn check_pair(test: &[f32], reference: &[f32]) -> Result<()> {
    if test.len() != reference.len() {
        return Err(Error::Usage(format!(
            "image sizes differ: the test image has {} floats, the reference {}",
            test.len(),
            reference.len()
        )));
    }
    if test.is_empty() || test.len() % 4 != 0 {
        return Err(Error::Usage(format!("an RGBA image needs a non-zero multiple of 4 floats, not {}", test.len())));
    }
    Ok(())
}

/// Mean of the squared RGB differences, in f64.
fn mean_squared_error(test: &[f32], reference: &[f32]) -> Result<f64> {
    check_pair(test, reference)?;
    let sum: f64 = test
        .chunks_exact(4)
        .zip(reference.chunks_exact(4))
        .flat_map(|(t, r)| (0..3).map(move |k| (t[k] as f64 - r[k] as f64).powi(2)))
        .sum();
    Ok(sum / (test.len() / 4 * 3) as f64)
}

/// Root-mean-square error over the R, G and B channels of every pixel, in linear light
/// (alpha ignored). 0 for identical images; NaN if either image holds a NaN.
pub fn rmse(test: &[f32], reference: &[f32]) -> Result<f64> {
    Ok(mean_squared_error(test, reference)?.sqrt())
}

/// Peak signal-to-noise ratio in dB with a peak of 1.0 (linear light, RGB, alpha ignored):
/// `-10 log10(MSE)`, the same as `20 log10(1 / RMSE)`. Higher is better; identical images give
/// `f64::INFINITY`.
pub fn psnr(test: &[f32], reference: &[f32]) -> Result<f64> {
    let mse = mean_squared_error(test, reference)?;
    Ok(if mse == 0.0 { f64::INFINITY } else { -10.0 * mse.log10() })
}

/// The image as 8-bit sRGB RGB, each channel clamped to [0, 1] first (NaN becomes 0).
fn to_srgb8(rgba: &[f32]) -> Vec<u8> {
    let clamp = |x: f32| if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
    rgba.chunks_exact(4).flat_map(|p| [0, 1, 2].map(|k| linear_to_srgb8(clamp(p[k])))).collect()
}

/// Mean FLIP error (NVIDIA's perceptual difference, LDR-FLIP through the `nv-flip` crate, at
/// its default 67 pixels per degree) between the two images as sRGB8, each linear channel
/// clamped to [0, 1] and encoded as `blinn render` writes a PNG without tone mapping. 0 for
/// identical images; 1 is the largest difference.
pub fn flip_mean(test: &[f32], reference: &[f32], width: u32, height: u32) -> Result<f64> {
    check_pair(test, reference)?;
    let pixels = width as usize * height as usize;
    if test.len() != pixels * 4 {
        return Err(Error::Usage(format!(
            "a {width}x{height} RGBA image has {} floats, these have {}",
            pixels * 4,
            test.len()
        )));
    }
    Ok(flip_mean_srgb8(&to_srgb8(test), &to_srgb8(reference), width, height))
}

/// Mean FLIP between two sRGB8 RGB images of `width` x `height` (3 bytes a pixel, row-major),
/// such as two PNGs `blinn render` wrote.
pub fn flip_mean_srgb8(test: &[u8], reference: &[u8], width: u32, height: u32) -> f64 {
    let reference = nv_flip::FlipImageRgb8::with_data(width, height, reference);
    let test = nv_flip::FlipImageRgb8::with_data(width, height, test);
    let error = nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    f64::from(nv_flip::FlipPool::from_image(&error).mean())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A w x h image of one colour with alpha 1.
    fn flat(w: u32, h: u32, rgb: [f32; 3]) -> Vec<f32> {
        (0..w * h).flat_map(|_| [rgb[0], rgb[1], rgb[2], 1.0]).collect()
    }

    /// A w x h test pattern: a smooth ramp with a checker on top.
    fn pattern(w: u32, h: u32) -> Vec<f32> {
        (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .flat_map(|(x, y)| {
                let ramp = x as f32 / w as f32;
                let check = if (x / 4 + y / 4) % 2 == 0 { 0.2 } else { 0.0 };
                [ramp * 0.7 + check, 0.5 * (1.0 - ramp) + check, 0.3, 1.0]
            })
            .collect()
    }

    #[test]
    fn identical_images_have_no_error() {
        let image = pattern(32, 24);
        assert_eq!(rmse(&image, &image).unwrap(), 0.0);
        assert_eq!(psnr(&image, &image).unwrap(), f64::INFINITY);
        assert_eq!(flip_mean(&image, &image, 32, 24).unwrap(), 0.0);
    }

    #[test]
    fn a_uniform_offset_gives_the_hand_computed_rmse_and_psnr() {
        // 0.5 and 0.625 are exact in f32: every RGB sample differs by 1/8, so RMSE = 0.125 and
        // PSNR = 20 log10(8) = 18.0618 dB. A different alpha must change nothing.
        let reference = flat(4, 3, [0.5; 3]);
        let mut test = flat(4, 3, [0.625; 3]);
        test.iter_mut().skip(3).step_by(4).for_each(|a| *a = 0.0);
        assert!((rmse(&test, &reference).unwrap() - 0.125).abs() < 1e-12);
        assert!((psnr(&test, &reference).unwrap() - 18.061_799_739_838_87).abs() < 1e-9);
    }

    #[test]
    fn one_channel_of_one_pixel_off() {
        // Two pixels, six RGB samples, one off by 0.25: MSE = 0.0625 / 6, RMSE = 0.25 / sqrt(6)
        // = 0.102062, PSNR = 10 log10(96) = 19.8227 dB.
        let reference = [0.5, 0.5, 0.5, 1.0, 0.25, 0.25, 0.25, 1.0];
        let test = [0.5, 0.5, 0.5, 1.0, 0.25, 0.5, 0.25, 1.0];
        assert!((rmse(&test, &reference).unwrap() - 0.25 / 6f64.sqrt()).abs() < 1e-12);
        assert!((psnr(&test, &reference).unwrap() - 10.0 * 96f64.log10()).abs() < 1e-9);
        // The metric is symmetric.
        assert_eq!(rmse(&test, &reference).unwrap(), rmse(&reference, &test).unwrap());
    }

    #[test]
    fn flip_ranks_a_big_difference_above_a_small_one() {
        let (w, h) = (48, 32);
        let reference = pattern(w, h);
        let slightly: Vec<f32> = reference.iter().map(|v| v * 1.02).collect();
        let very: Vec<f32> = reference.iter().enumerate().map(|(i, v)| if i % 4 == 3 { *v } else { 1.0 - v }).collect();
        let small = flip_mean(&slightly, &reference, w, h).unwrap();
        let big = flip_mean(&very, &reference, w, h).unwrap();
        assert!(small > 0.0 && small < 0.1, "slightly different: {small}");
        println!("mean FLIP: slightly different {small}, very different {big}");
        assert!(big > 0.2 && big <= 1.0, "very different: {big}");
        assert!(big > 5.0 * small, "very different {big} vs slightly different {small}");
    }

    #[test]
    fn flip_clamps_out_of_range_and_nan_values() {
        let reference = flat(8, 8, [1.0; 3]);
        let hdr = flat(8, 8, [7.5; 3]);
        assert_eq!(flip_mean(&hdr, &reference, 8, 8).unwrap(), 0.0);
        let nan = flat(8, 8, [f32::NAN; 3]);
        assert!(flip_mean(&nan, &flat(8, 8, [-1.0; 3]), 8, 8).unwrap() == 0.0);
    }

    #[test]
    fn size_mismatches_are_usage_errors() {
        let a = flat(4, 4, [0.5; 3]);
        let b = flat(4, 3, [0.5; 3]);
        for result in [rmse(&a, &b), psnr(&a, &b), flip_mean(&a, &b, 4, 4), flip_mean(&a, &a, 4, 3)] {
            let error = result.unwrap_err();
            assert!(matches!(error, Error::Usage(_)), "{error}");
            assert_eq!(error.exit_code(), 2);
        }
        assert!(matches!(rmse(&[], &[]), Err(Error::Usage(_))));
        assert!(matches!(rmse(&[0.0; 3], &[0.0; 3]), Err(Error::Usage(_))));
        assert!(matches!(flip_mean(&[], &[], 0, 0), Err(Error::Usage(_))));
    }
}
