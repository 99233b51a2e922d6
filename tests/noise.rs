//! The GLSL improved noise (shaders/include/noise.glsl, run by shaders/noise_cases.comp)
//! against the f64 reference (src/reference/noise.rs): value and analytic gradient at
//! thousands of points, lattice points, coordinates where float32 loses the fraction, and
//! non-finite input.

mod common;
mod kernels;

use blinn::reference::noise::{noise, noise_and_gradient};
use glam::{DVec3, Vec3, Vec4};
use kernels::noise_cases::{evaluate, NoiseCase};

/// Float32 bounds for the value and the gradient (whose entries reach about 3), measured below
/// (the test prints the worst errors: 8.3e-7 and 2.9e-6 near the origin on llvmpipe) with
/// more than twice that as headroom.
const VALUE_BOUND: f64 = 2e-6;
const GRADIENT_BOUND: f64 = 1e-5;

/// A deterministic spread of points: a 64-bit LCG mapped to [-range, range]^3.
fn points(count: usize, range: f64, seed: u64) -> Vec<DVec3> {
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    (0..count).map(|_| DVec3::new(next(), next(), next()) * range).collect()
}

/// The worst value and gradient errors of `gpu` against f64 at `points` (as the GPU saw them).
fn worst(gpu: &[Vec4], points: &[DVec3]) -> (f64, f64) {
    let mut value = 0.0f64;
    let mut gradient = 0.0f64;
    for (g, p) in gpu.iter().zip(points) {
        let (n, d) = noise_and_gradient(*p);
        assert!(g.is_finite(), "{p}: {g}");
        value = value.max((f64::from(g.x) - n).abs());
        gradient = gradient.max((DVec3::new(g.y.into(), g.z.into(), g.w.into()) - d).abs().max_element());
    }
    (value, gradient)
}

#[test]
fn glsl_noise_matches_f64_within_float32_rounding() {
    let ctx = common::validated_context();
    // The f64 reference is evaluated at the point rounded to float32, the input the GPU has.
    let near: Vec<DVec3> = points(4096, 100.0, 1).iter().map(|p| p.as_vec3().as_dvec3()).collect();
    let gpu = evaluate(&ctx, &near.iter().map(|p| NoiseCase::at(p.as_vec3())).collect::<Vec<_>>()).unwrap();
    let (value, gradient) = worst(&gpu, &near);
    println!("|p| <= 100, 4096 points: worst value error {value:.3e}, gradient {gradient:.3e}");
    assert!(value < VALUE_BOUND && gradient < GRADIENT_BOUND, "value {value:e}, gradient {gradient:e}");
    // The noise is not constant there: the comparison can fail.
    let spread = gpu.iter().map(|g| g.x.abs()).fold(0.0f32, f32::max);
    assert!(spread > 0.5, "{spread}");

    // Near 1e4 float32 keeps 10 fractional bits; at the rounded point the noise still agrees.
    let far: Vec<DVec3> =
        points(1024, 1.0, 2).iter().map(|p| (*p + DVec3::new(1e4, -1e4, 1e4)).as_vec3().as_dvec3()).collect();
    let gpu = evaluate(&ctx, &far.iter().map(|p| NoiseCase::at(p.as_vec3())).collect::<Vec<_>>()).unwrap();
    let (value, gradient) = worst(&gpu, &far);
    println!("|p| near 1e4: worst value error {value:.3e}, gradient {gradient:.3e}");
    assert!(value < VALUE_BOUND && gradient < GRADIENT_BOUND, "value {value:e}, gradient {gradient:e}");

    // Split in f64 into cell and fraction, the noise at 1e9 and at -2^40 + 0.3 is as exact
    // as near the origin.
    for offset in [DVec3::splat(1e9), DVec3::new(-(2f64.powi(40)), 2f64.powi(23), 1e6)] {
        let split: Vec<DVec3> = points(1024, 1.0, 3).iter().map(|p| *p + offset).collect();
        let gpu = evaluate(&ctx, &split.iter().map(|p| NoiseCase::split(*p)).collect::<Vec<_>>()).unwrap();
        let (value, gradient) = worst(&gpu, &split);
        println!("split at {offset}: worst value error {value:.3e}, gradient {gradient:.3e}");
        assert!(value < VALUE_BOUND && gradient < GRADIENT_BOUND, "at {offset}: {value:e}, {gradient:e}");
    }
    common::assert_validation_clean(ctx);
}

/// Exactly 0 at lattice points; through the float path, 0 wherever float32 has no fraction
/// (2^23 and beyond: every float there is an integer); 0 for infinite and NaN input.
#[test]
fn lattice_points_large_and_non_finite_coordinates() {
    let ctx = common::validated_context();
    let mut cases = Vec::new();
    for x in -3..3 {
        for y in [-256, 0, 255, 1000] {
            cases.push(Vec3::new(x as f32, y as f32, 7.0));
        }
    }
    let integral = cases.len();
    let big = 2f32.powi(23);
    cases.extend([
        Vec3::new(big + 0.3, 0.5, 0.5),
        Vec3::new(1e9, -1e9, 3.0),
        Vec3::new(f32::MAX, 1.0, 2.0),
        Vec3::new(f32::INFINITY, 0.5, 0.5),
        Vec3::new(0.5, f32::NEG_INFINITY, 0.5),
        Vec3::new(0.5, 0.5, f32::NAN),
    ]);
    let gpu = evaluate(&ctx, &cases.iter().map(|&p| NoiseCase::at(p)).collect::<Vec<_>>()).unwrap();
    common::assert_validation_clean(ctx);
    for (p, g) in cases.iter().zip(&gpu) {
        assert!(g.is_finite(), "{p}: {g}");
        assert_eq!(g.x, 0.0, "noise at {p} (float32 {:?})", p.to_array());
    }
    // The f64 reference agrees on the integral points, and is not 0 at 2^23 + 0.3, which
    // float32 cannot hold (the split path serves that).
    for p in &cases[..integral] {
        assert_eq!(noise(p.x.into(), p.y.into(), p.z.into()), 0.0);
    }
    assert_ne!(noise(2f64.powi(23) + 0.3, 0.5, 0.5), 0.0);
}

/// fBm and turbulence in GLSL against f64, value and gradient, at 4 and 8 octaves (lacunarity
/// 2, gain 0.5), and with 0 octaves (exactly 0). The bound grows with the octaves' summed
/// weights, at most 2, times their frequency for the gradient.
#[test]
fn fbm_and_turbulence_match_f64() {
    use blinn::reference::noise::Octaves;
    let ctx = common::validated_context();
    let at: Vec<DVec3> = points(1024, 20.0, 4).iter().map(|p| p.as_vec3().as_dvec3()).collect();
    for count in [0, 4, 8] {
        let octaves = Octaves { count, lacunarity: 2.0, gain: 0.5 };
        for turbulence in [false, true] {
            let cases: Vec<NoiseCase> =
                at.iter().map(|p| NoiseCase::octaves(p.as_vec3(), (count, 2.0, 0.5), turbulence, 0.0)).collect();
            let gpu = evaluate(&ctx, &cases).unwrap();
            let (mut value, mut gradient) = (0.0f64, 0.0f64);
            for (g, p) in gpu.iter().zip(&at) {
                let (n, d) = octaves.with_gradient(*p, turbulence);
                value = value.max((f64::from(g.x) - n).abs());
                gradient = gradient.max((DVec3::new(g.y.into(), g.z.into(), g.w.into()) - d).abs().max_element());
            }
            println!("{count} octaves, turbulence {turbulence}: worst value {value:.3e}, gradient {gradient:.3e}");
            if count == 0 {
                assert!(gpu.iter().all(|g| *g == Vec4::ZERO));
            }
            assert!(value < 2.0 * VALUE_BOUND, "{count} octaves: value {value:e}");
            let top = 2f64.powi(count as i32 - 1).max(1.0);
            assert!(gradient < 2.0 * GRADIENT_BOUND * top, "{count} octaves: gradient {gradient:e}");
        }
    }
    common::assert_validation_clean(ctx);
}
