//! How a shadow-factor image (from a shadow map) differs from the f64 reference, split the
//! way the artifacts of shadow mapping are named:
//! - misclassified: the fraction of pixels whose test factor, thresholded at 1/2, disagrees
//!   with the reference's lit or shadowed (the error of hard shadows);
//! - mean absolute error of the factor (the error of soft shadows, whose reference factors
//!   lie between 0 and 1), over all pixels and over the penumbrae only (where the reference
//!   is strictly between 0 and 1, so the few pixels soft shadows are about are not drowned
//!   by the many that every filter gets right);
//! - acne: of the pixels the reference says are lit, the fraction the test shadows (a
//!   surface shadowing itself through depth quantisation or too little bias);
//! - peter-panning: of the shadowed pixels next to a contact, where a caster meets its
//!   receiver on screen, the fraction the test lights (the gap too much bias opens there).
//!
//! A pixel is compared where the reference hits a surface that the light reaches (facing it,
//! inside a spot's cone, within range: elsewhere the factor multiplies nothing) and the test
//! factor is finite.

use crate::error::{Error, Result};
use crate::reference::shadow_factor::ReferencePixel;

/// Pixels within this many pixels (Chebyshev distance) of a pixel of another instance count
/// as next to a contact.
pub const CONTACT_RADIUS: i64 = 3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowErrors {
    /// Pixels compared.
    pub pixels: usize,
    pub misclassified: f64,
    pub mean_abs_error: f64,
    pub acne: f64,
    pub peter_panning: f64,
    /// The reference's shadowed pixels next to a contact (the denominator of peter-panning).
    pub contact_pixels: usize,
    /// The mean absolute error over the reference's penumbra pixels, and how many there are.
    pub penumbra_mae: f64,
    pub penumbra_pixels: usize,
}

/// Compares `test` (one factor per pixel, row-major) with `reference` of the same size.
pub fn compare(test: &[f32], reference: &[Option<ReferencePixel>], width: u32, height: u32) -> Result<ShadowErrors> {
    let n = (width as usize) * (height as usize);
    if test.len() != n || reference.len() != n {
        return Err(Error::Usage(format!(
            "shadow factor images of {width}x{height} need {n} pixels; the test has {}, the reference {}",
            test.len(),
            reference.len()
        )));
    }
    let at = |x: i64, y: i64| -> Option<ReferencePixel> {
        if x < 0 || y < 0 || x >= i64::from(width) || y >= i64::from(height) {
            None
        } else {
            reference[(y as usize) * (width as usize) + x as usize]
        }
    };
    let near_contact = |x: i64, y: i64, instance: usize| {
        (-CONTACT_RADIUS..=CONTACT_RADIUS).any(|dy| {
            (-CONTACT_RADIUS..=CONTACT_RADIUS).any(|dx| at(x + dx, y + dy).is_some_and(|p| p.instance != instance))
        })
    };
    let (mut pixels, mut wrong, mut abs_sum) = (0usize, 0usize, 0.0f64);
    let (mut lit, mut acne, mut contact, mut panned) = (0usize, 0usize, 0usize, 0usize);
    let (mut penumbra, mut penumbra_sum) = (0usize, 0.0f64);
    for y in 0..i64::from(height) {
        for x in 0..i64::from(width) {
            let Some(truth) = at(x, y).filter(|p| p.reached) else { continue };
            let t = test[(y as usize) * (width as usize) + x as usize];
            if !t.is_finite() {
                continue;
            }
            let t = f64::from(t);
            pixels += 1;
            abs_sum += (t - truth.factor).abs();
            if truth.factor > 0.0 && truth.factor < 1.0 {
                penumbra += 1;
                penumbra_sum += (t - truth.factor).abs();
            }
            let (test_lit, truth_lit) = (t >= 0.5, truth.factor >= 0.5);
            wrong += usize::from(test_lit != truth_lit);
            if truth_lit {
                lit += 1;
                acne += usize::from(!test_lit);
            } else if near_contact(x, y, truth.instance) {
                contact += 1;
                panned += usize::from(test_lit);
            }
        }
    }
    let ratio = |a: usize, b: usize| if b == 0 { 0.0 } else { a as f64 / b as f64 };
    Ok(ShadowErrors {
        pixels,
        misclassified: ratio(wrong, pixels),
        mean_abs_error: if pixels == 0 { 0.0 } else { abs_sum / pixels as f64 },
        acne: ratio(acne, lit),
        peter_panning: ratio(panned, contact),
        contact_pixels: contact,
        penumbra_mae: if penumbra == 0 { 0.0 } else { penumbra_sum / penumbra as f64 },
        penumbra_pixels: penumbra,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 16x8 image: instance 0 (the ground) everywhere but a caster (instance 1) in columns
    /// 6..8; the reference shadows columns 8..12 of the ground.
    fn reference() -> Vec<Option<ReferencePixel>> {
        (0..8)
            .flat_map(|_| {
                (0..16).map(|x| {
                    let instance = usize::from((6..8).contains(&x));
                    let factor = if (8..12).contains(&x) { 0.0 } else { 1.0 };
                    Some(ReferencePixel { factor, instance, reached: true })
                })
            })
            .collect()
    }

    fn factors(f: impl Fn(usize) -> f32) -> Vec<f32> {
        (0..8).flat_map(|_| (0..16).map(&f)).collect()
    }

    #[test]
    fn a_perfect_map_has_no_error_of_any_kind() {
        let truth = reference();
        let test: Vec<f32> = truth.iter().map(|p| p.unwrap().factor as f32).collect();
        let e = compare(&test, &truth, 16, 8).unwrap();
        assert_eq!((e.misclassified, e.mean_abs_error, e.acne, e.peter_panning), (0.0, 0.0, 0.0, 0.0));
        assert_eq!(e.pixels, 128);
        // Shadowed columns 8, 9 and 10 are within 3 pixels of the caster's column 7.
        assert_eq!(e.contact_pixels, 3 * 8);
    }

    #[test]
    fn acne_and_peter_panning_are_told_apart() {
        let truth = reference();
        // Peter-panning: the shadow starts two columns late (8 and 9 lit).
        let late = factors(|x| if (10..12).contains(&x) { 0.0 } else { 1.0 });
        let e = compare(&late, &truth, 16, 8).unwrap();
        assert_eq!(e.acne, 0.0);
        assert!((e.peter_panning - 2.0 / 3.0).abs() < 1e-12, "{e:?}");
        assert!((e.misclassified - 16.0 / 128.0).abs() < 1e-12, "{e:?}");
        // Acne: every other lit ground column shadowed.
        let speckled = factors(|x| if (8..12).contains(&x) || x % 2 == 0 { 0.0 } else { 1.0 });
        let e = compare(&speckled, &truth, 16, 8).unwrap();
        assert_eq!(e.peter_panning, 0.0);
        assert!(e.acne > 0.4, "{e:?}");
        // Soft factors count in the mean absolute error.
        let soft = factors(|x| if (8..12).contains(&x) { 0.25 } else { 1.0 });
        let e = compare(&soft, &truth, 16, 8).unwrap();
        assert_eq!(e.misclassified, 0.0);
        assert!((e.mean_abs_error - 0.25 * 32.0 / 128.0).abs() < 1e-12, "{e:?}");
        assert_eq!((e.penumbra_pixels, e.penumbra_mae), (0, 0.0));
        // Against a soft reference (0.5 in column 8), only that column is penumbra.
        let mut soft_truth = truth.clone();
        for row in soft_truth.chunks_exact_mut(16) {
            row[8] = Some(ReferencePixel { factor: 0.5, instance: 0, reached: true });
        }
        let e = compare(&soft, &soft_truth, 16, 8).unwrap();
        assert_eq!(e.penumbra_pixels, 8);
        assert!((e.penumbra_mae - 0.25).abs() < 1e-12, "{e:?}");
    }

    #[test]
    fn sizes_must_match_and_non_finite_test_pixels_are_left_out() {
        let truth = reference();
        assert!(compare(&[1.0; 10], &truth, 16, 8).is_err());
        let mut test: Vec<f32> = truth.iter().map(|p| p.unwrap().factor as f32).collect();
        test[0] = f32::NAN;
        assert_eq!(compare(&test, &truth, 16, 8).unwrap().pixels, 127);
        // Nor are pixels the light does not reach, whatever their factors.
        let mut unreached = truth.clone();
        unreached[1] = unreached[1].map(|p| ReferencePixel { reached: false, ..p });
        test[1] = 0.5;
        assert_eq!(compare(&test, &unreached, 16, 8).unwrap().pixels, 126);
    }
}
