//! The EWA filter of shaders/include/ewa.glsl (behind `--filter ewa`), run on the GPU through
//! shaders/ewa_cases.comp, against the f64 reference in src/reference/ewa.rs: ordinary
//! footprints (isotropic, magnified, anisotropic 1:8 and 1:32, rotated, sheared), the three
//! wrap modes at the borders and far outside [0, 1], and the hard cases (zero, NaN, Inf and
//! huge derivatives, |uv| up to 1e6, a 1x1 and a 37x13 texture). None may produce NaN or Inf.
//!
//! Each case is compared twice:
//! - with the reference filtering the mip chain the GPU stored (read back with texelFetch by
//!   `stored_levels`): the same texels, so this checks the filter alone, tightly;
//! - with the reference filtering its own pyramid (2x2 box filter, f64): this adds the error of
//!   the driver's mip chain. lavapipe's linear blit is not a rounded box filter: it returns
//!   floor(v) + 1 steps for an exact box value v (158 -> 159, 153.75 -> 154), so each level is
//!   biased by +0.6 UNORM steps on average, +3 steps at the 1x1 level of a 64x64 image. The
//!   bound there is one step per blit between level 0 and the coarsest level used.

mod common;
mod kernels;

use blinn::reference::ewa::{self as reference, ewa_detailed, EwaSample, Level, Pyramid, MAX_EWA_TAPS};
use blinn::scene::texture::{ImageData, Wrap};
use glam::{DVec4, Vec2, Vec4};
use kernels::ewa::{evaluate, evaluate_detailed, stored_levels, EwaCase, EwaResult};
use std::f32::consts::PI;

/// Largest |GPU - reference| per channel accepted when both filter the same stored levels.
const TOLERANCE: f64 = 0.01 / 255.0;
/// How far one blit of the driver's mip chain may be from the 2x2 box filter (one UNORM step).
const BLIT_STEP: f64 = 1.0 / 255.0;

const REPEAT: [Wrap; 2] = [Wrap::Repeat, Wrap::Repeat];
const MIRROR: [Wrap; 2] = [Wrap::MirroredRepeat, Wrap::MirroredRepeat];
const CLAMP: [Wrap; 2] = [Wrap::ClampToEdge, Wrap::ClampToEdge];
const ALL_WRAPS: [[Wrap; 2]; 3] = [REPEAT, MIRROR, CLAMP];

fn hash(mut h: u32) -> u32 {
    h = h.wrapping_mul(0x9e37_79b1);
    h ^= h >> 15;
    h = h.wrapping_mul(0x85eb_ca77);
    h ^= h >> 13;
    h = h.wrapping_mul(0xc2b2_ae3d);
    h ^ (h >> 16)
}

/// Per-texel noise over a smooth pattern, so that every level has detail and no two texels or
/// channels are alike.
fn texture(name: &str, width: u32, height: u32, seed: u32) -> ImageData {
    let mut rgba8 = Vec::with_capacity((width * height * 4) as usize);
    for y in 0..height {
        for x in 0..width {
            for c in 0..4 {
                let noise = (hash(seed ^ ((y * width + x) * 4 + c)) & 0xff) as f32;
                let phase = 2.0 * PI * (x as f32 * (1.0 + c as f32) / width as f32 + y as f32 * 2.0 / height as f32);
                let smooth = 127.5 + 127.5 * (phase + c as f32).sin();
                rgba8.push((0.5 * noise + 0.5 * smooth).round() as u8);
            }
        }
    }
    ImageData::new(name, width, height, rgba8)
}

struct Case {
    name: String,
    uv: Vec2,
    ddx: Vec2,
    ddy: Vec2,
    wrap: [Wrap; 2],
}

impl Case {
    fn new(name: impl Into<String>, uv: Vec2, ddx: Vec2, ddy: Vec2, wrap: [Wrap; 2]) -> Case {
        Case { name: name.into(), uv, ddx, ddy, wrap }
    }

    fn gpu(&self) -> EwaCase {
        EwaCase::new(self.uv, self.ddx, self.ddy, self.wrap)
    }

    /// The reference on exactly the f32 inputs the GPU gets.
    fn reference(&self, pyramid: &Pyramid) -> EwaSample {
        ewa_detailed(pyramid, self.uv.as_dvec2(), self.ddx.as_dvec2(), self.ddy.as_dvec2(), self.wrap)
    }
}

/// An ellipse with semi-axes `major` and `minor` (texels of a `size`-texel texture) whose
/// major axis is at `angle` degrees from u, as derivatives ddx (major) and ddy (minor).
fn ellipse(size: f32, major: f32, minor: f32, angle: f32) -> (Vec2, Vec2) {
    let (s, c) = angle.to_radians().sin_cos();
    (Vec2::new(c, s) * major / size, Vec2::new(-s, c) * minor / size)
}

fn max_abs(a: Vec4, b: DVec4) -> f64 {
    let d = (a.as_dvec4() - b).abs();
    // f64::max would drop a NaN channel.
    if d.is_finite() {
        d.max_element()
    } else {
        f64::INFINITY
    }
}

fn assert_finite(results: &[EwaResult], cases: &[Case]) {
    for (r, c) in results.iter().zip(cases) {
        assert!(r.color.is_finite(), "{}: the GPU returned {} (NaN and Inf are never acceptable)", c.name, r.color);
        assert!(r.taps as usize <= MAX_EWA_TAPS, "{}: {} taps, more than MAX_EWA_TAPS", c.name, r.taps);
    }
}

fn texel_range(image: &ImageData) -> (Vec4, Vec4) {
    let texels = image.rgba8.chunks_exact(4).map(|t| Vec4::new(t[0].into(), t[1].into(), t[2].into(), t[3].into()));
    let (lo, hi) = texels.fold((Vec4::splat(255.0), Vec4::ZERO), |(lo, hi), t| (lo.min(t), hi.max(t)));
    (lo / 255.0, hi / 255.0)
}

/// The mip chain as the GPU stored it, and the reference's own.
struct Pyramids {
    stored: Pyramid,
    model: Pyramid,
}

fn pyramids(ctx: &blinn::gpu::Context, image: &ImageData) -> Pyramids {
    let levels = stored_levels(ctx, image).expect("reading the mip chain back");
    let stored = Pyramid::from_levels(
        levels
            .into_iter()
            .map(|l| Level {
                width: l.width as usize,
                height: l.height as usize,
                // The readback is an f32 of k / 255; the stored value is k / 255 exactly.
                texels: l.texels.iter().map(|t| (t.as_dvec4() * 255.0).round() / 255.0).collect(),
            })
            .collect(),
    );
    let model = Pyramid::from_rgba8(image.width, image.height, &image.rgba8);
    assert_eq!(stored.levels[0], model.levels[0], "level 0 is the image itself");
    Pyramids { stored, model }
}

/// The coarsest level a lookup reads: the number of blits between it and the image.
fn coarsest_level(s: &EwaSample, last: usize) -> usize {
    (s.level + usize::from(s.lod > s.level as f64)).min(last)
}

/// Compares every case with the reference on both pyramids; prints a line per case, fails on
/// a difference above `tolerance` on the stored levels, or above `tolerance` plus one
/// BLIT_STEP per blit on the reference's own pyramid. Returns the largest differences.
fn compare(label: &str, pyramids: &Pyramids, cases: &[Case], results: &[EwaResult], tolerance: f64) -> (f64, f64) {
    let last = pyramids.model.levels.len() - 1;
    let (mut worst, mut worst_model) = (0.0f64, 0.0f64);
    let mut failures = Vec::new();
    println!("{label}: |GPU - reference| in UNORM steps, on the stored levels / on the box pyramid");
    for (case, got) in cases.iter().zip(results) {
        let want = case.reference(&pyramids.stored);
        let model = case.reference(&pyramids.model);
        let diff = max_abs(got.color, want.color);
        let diff_model = max_abs(got.color, model.color);
        let bound_model = tolerance + BLIT_STEP * coarsest_level(&model, last) as f64;
        println!(
            "  {:<48} {:>7.4} / {:>6.3} (bound {:.2})  level {} vs {}, lod {:.3} vs {:.3}, taps {} vs {}",
            case.name,
            diff * 255.0,
            diff_model * 255.0,
            bound_model * 255.0,
            got.level,
            want.level,
            got.lod,
            want.lod,
            got.taps,
            want.taps
        );
        worst = worst.max(diff);
        worst_model = worst_model.max(diff_model);
        if diff > tolerance || diff_model > bound_model {
            failures.push(format!(
                "{}: GPU {} vs reference {} on the stored levels ({:.4} steps), {} on the box pyramid ({:.4} steps)",
                case.name,
                got.color,
                want.color,
                diff * 255.0,
                model.color,
                diff_model * 255.0
            ));
        }
        assert!(
            got.level as usize == want.level || (f64::from(got.lod) - want.lod).abs() < 1e-4,
            "{}: GPU filtered level {} (lod {}), the reference level {} (lod {})",
            case.name,
            got.level,
            got.lod,
            want.level,
            want.lod
        );
    }
    println!(
        "{label}: worst {:.4} UNORM steps on the stored levels (tolerance {:.4}), {:.3} on the box pyramid, {} cases",
        worst * 255.0,
        tolerance * 255.0,
        worst_model * 255.0,
        cases.len()
    );
    assert!(failures.is_empty(), "{label}: {} case(s) out of bounds:\n{}", failures.len(), failures.join("\n"));
    (worst, worst_model)
}

fn run(ctx: &blinn::gpu::Context, image: &ImageData, cases: &[Case]) -> Vec<EwaResult> {
    let gpu: Vec<EwaCase> = cases.iter().map(Case::gpu).collect();
    let results = evaluate_detailed(ctx, image, &gpu).expect("running the EWA kernel");
    assert_eq!(results.len(), cases.len());
    assert_finite(&results, cases);
    results
}

fn ordinary_cases() -> Vec<Case> {
    let t = 1.0 / 64.0;
    let e = |major, minor, angle| ellipse(64.0, major, minor, angle);
    let uv = Vec2::new(0.37, 0.61);
    let mut cases = Vec::new();
    let mut add =
        |name: &str, uv: Vec2, (ddx, ddy): (Vec2, Vec2), wrap| cases.push(Case::new(name, uv, ddx, ddy, wrap));
    add("isotropic 1 texel (lod exactly 0)", uv, e(1.0, 1.0, 0.0), REPEAT);
    add("isotropic 1.5 texels", uv, e(1.5, 1.5, 0.0), REPEAT);
    add("isotropic 2 texels (lod exactly 1)", uv, e(2.0, 2.0, 0.0), REPEAT);
    add("isotropic 5.3 texels", Vec2::new(0.713, 0.208), e(5.3, 5.3, 0.0), REPEAT);
    add("isotropic 12 texels, rotated 30 deg", uv, e(12.0, 12.0, 30.0), REPEAT);
    add("isotropic 40 texels (blend with 1x1)", uv, e(40.0, 40.0, 10.0), REPEAT);
    add("magnification 0.1 texel", uv, e(0.1, 0.1, 0.0), REPEAT);
    add("magnification 0.5 texel at a centre", Vec2::new(10.5 * t, 20.5 * t), e(0.5, 0.5, 0.0), REPEAT);
    add("magnification 0.3 x 0.05, rotated 70 deg", uv, e(0.3, 0.05, 70.0), REPEAT);
    add("1:8 along u", uv, e(8.0 * 1.3, 1.3, 0.0), REPEAT);
    add("1:8 along v", uv, e(8.0 * 1.3, 1.3, 90.0), REPEAT);
    add("1:8 rotated 30 deg", Vec2::new(0.52, 0.33), e(8.0 * 1.2, 1.2, 30.0), REPEAT);
    add("1:8 rotated 45 deg", uv, e(8.0 * 1.7, 1.7, 45.0), REPEAT);
    add("1:8 rotated 137 deg, minor 3.1", uv, e(8.0 * 3.1, 3.1, 137.0), REPEAT);
    add("1:32 along u (clamped to 1:16)", uv, e(32.0 * 1.1, 1.1, 0.0), REPEAT);
    add("1:32 rotated 60 deg (clamped)", uv, e(32.0 * 1.2, 1.2, 60.0), REPEAT);
    add("1:32 rotated 45 deg, minor 0.6 (clamped)", uv, e(32.0 * 0.6, 0.6, 45.0), REPEAT);
    add("1:16 rotated 20 deg, minor 1.3", uv, e(16.0 * 1.3, 1.3, 20.0), REPEAT);
    add("sheared derivatives", uv, (Vec2::new(3.0, 1.0) * t, Vec2::new(-0.5, 2.0) * t), REPEAT);
    add("line footprint (ddy = 0)", uv, (Vec2::new(4.0, 2.0) * t, Vec2::ZERO), REPEAT);
    add("1:8 across the u = 0 border", Vec2::new(0.02, 0.5), e(10.0, 1.25, 0.0), REPEAT);
    for wrap in ALL_WRAPS {
        let w = format!("{:?}", wrap[0]);
        add(&format!("{w}: u = 0 border, 3 texels"), Vec2::new(0.0, 0.5), e(3.0, 3.0, 0.0), wrap);
        add(&format!("{w}: u = 1 border, 3 texels"), Vec2::new(1.0, 0.45), e(3.0, 3.0, 0.0), wrap);
        add(&format!("{w}: corner (0, 0), 2.5 texels"), Vec2::ZERO, e(2.5, 2.5, 0.0), wrap);
        add(&format!("{w}: corner (1, 1), 1:8 at 45 deg"), Vec2::ONE, e(12.0, 1.5, 45.0), wrap);
        add(&format!("{w}: v = 1 border, magnified"), Vec2::new(0.3, 1.0 - 0.25 * t), e(0.2, 0.2, 0.0), wrap);
        add(&format!("{w}: on a texel edge, 1 texel"), Vec2::new(17.0 * t, 0.5), e(1.0, 1.0, 0.0), wrap);
        add(&format!("{w}: uv (-3.27, 5.81)"), Vec2::new(-3.27, 5.81), e(2.2, 1.7, 15.0), wrap);
        add(&format!("{w}: uv (17.5, -9.25), 1:8"), Vec2::new(17.5, -9.25), e(9.6, 1.2, 80.0), wrap);
        add(&format!("{w}: uv (-0.01, 1.3)"), Vec2::new(-0.01, 1.3), e(4.0, 4.0, 0.0), wrap);
    }
    add("repeat s, clamp t at (1, 1)", Vec2::ONE, e(3.0, 2.0, 30.0), [Wrap::Repeat, Wrap::ClampToEdge]);
    add(
        "mirror s, repeat t at (-1.2, 2.05)",
        Vec2::new(-1.2, 2.05),
        e(6.0, 1.5, 120.0),
        [Wrap::MirroredRepeat, Wrap::Repeat],
    );
    add(
        "clamp s, mirror t at (1.5, -0.5)",
        Vec2::new(1.5, -0.5),
        e(2.0, 2.0, 0.0),
        [Wrap::ClampToEdge, Wrap::MirroredRepeat],
    );
    cases
}

#[test]
fn ewa_matches_the_f64_reference() {
    let ctx = common::validated_context();
    let image = texture("noise 64x64", 64, 64, 7);
    let pyramids = pyramids(&ctx, &image);
    // The driver's mip chain against the box filter: at most one step per blit.
    for (k, (stored, model)) in pyramids.stored.levels.iter().zip(&pyramids.model.levels).enumerate() {
        let diffs: Vec<f64> =
            stored.texels.iter().zip(&model.texels).map(|(a, b)| (*a - *b).abs().max_element()).collect();
        let (max, mean) = (diffs.iter().cloned().fold(0.0, f64::max), diffs.iter().sum::<f64>() / diffs.len() as f64);
        let bias = stored.texels.iter().zip(&model.texels).map(|(a, b)| (*a - *b).element_sum() / 4.0).sum::<f64>()
            / diffs.len() as f64;
        println!(
            "mip level {k} ({}x{}): stored - box filter: max |d| {:.3}, mean |d| {:.3}, mean d {:+.3} UNORM steps",
            stored.width,
            stored.height,
            max * 255.0,
            mean * 255.0,
            bias * 255.0
        );
        assert!(max <= BLIT_STEP * k as f64 + 1e-9, "mip level {k} is {:.3} steps from the box filter", max * 255.0);
    }
    let cases = ordinary_cases();
    let results = run(&ctx, &image, &cases);
    compare("ordinary cases, 64x64", &pyramids, &cases, &results, TOLERANCE);
    // `evaluate` is `evaluate_detailed` without the details.
    let plain = evaluate(&ctx, &image, &cases.iter().map(Case::gpu).collect::<Vec<_>>()).expect("evaluate");
    assert!(plain.iter().zip(&results).all(|(a, b)| *a == b.color));
    common::assert_validation_clean(ctx);
}

#[test]
fn ewa_hard_cases_stay_finite_and_bounded() {
    let ctx = common::validated_context();
    let image = texture("noise 64x64", 64, 64, 11);
    let pyramids = pyramids(&ctx, &image);
    let (lo, hi) = texel_range(&image);
    let t = 1.0 / 64.0;
    let uv = Vec2::new(0.43, 0.29);
    let nan = f32::NAN;
    let inf = f32::INFINITY;
    let e = |major, minor, angle| ellipse(64.0, major, minor, angle);
    let mut cases = Vec::new();
    for wrap in ALL_WRAPS {
        let w = format!("{:?}", wrap[0]);
        let mut add = |name: &str, uv: Vec2, (ddx, ddy): (Vec2, Vec2)| {
            cases.push(Case::new(format!("{w}: {name}"), uv, ddx, ddy, wrap))
        };
        add("ddx = ddy = 0", uv, (Vec2::ZERO, Vec2::ZERO));
        add("ddx = ddy = 0 at a texel centre", Vec2::new(5.5 * t, 60.5 * t), (Vec2::ZERO, Vec2::ZERO));
        add("ddx = ddy = 0 at uv (1, 0)", Vec2::new(1.0, 0.0), (Vec2::ZERO, Vec2::ZERO));
        add("ddx.x NaN", uv, (Vec2::new(nan, 2.0 * t), Vec2::new(0.0, 2.0 * t)));
        add("all derivatives NaN", uv, (Vec2::splat(nan), Vec2::splat(nan)));
        add("ddy.y NaN, ddx 1:8", uv, (Vec2::new(8.0 * t, 0.0), Vec2::new(t, nan)));
        add("uv NaN", Vec2::new(nan, 0.3), (Vec2::splat(t), Vec2::new(-t, t)));
        add("uv Inf", Vec2::new(0.3, -inf), (Vec2::splat(t), Vec2::new(-t, t)));
        add("uv 1e4 + 0.37, 2 texels", Vec2::new(1e4 + 0.37, -1e4 - 0.81), e(2.0, 2.0, 0.0));
        add("uv 1e4, 1:8 at 30 deg", Vec2::new(-1e4 + 0.61, 1e4), e(9.0, 1.125, 30.0));
        add("uv 1e6 + 0.37, magnified", Vec2::new(1e6 + 0.37, 1e6 + 0.75), e(0.3, 0.3, 0.0));
        add("uv -1e6, 3 texels", Vec2::new(-1e6 - 0.125, 0.5), e(3.0, 3.0, 0.0));
        add("uv 1e30", Vec2::new(1e30, -1e30), e(2.0, 2.0, 0.0));
        add("ddx Inf", uv, (Vec2::new(inf, 0.0), Vec2::new(0.0, t)));
        add("ddx 1e30, ddy 0", uv, (Vec2::new(1e30, -1e30), Vec2::ZERO));
        add("1:16 at 45 deg, worst tap estimate", uv, e(16.0 * 1.99, 1.99, 45.0));
        add("1:16 along u, minor 1.44", uv, e(16.0 * 1.44, 1.44, 0.0));
        add("1:16 along u, minor 1.99 (moves up)", uv, e(16.0 * 1.99, 1.99, 0.0));
        add("1:1000 at 10 deg", uv, e(1000.0, 1.0, 10.0));
    }
    let huge_start = cases.len();
    for wrap in ALL_WRAPS {
        let w = format!("{:?}", wrap[0]);
        let mut add = |name: &str, uv: Vec2, ddx: Vec2, ddy: Vec2| {
            cases.push(Case::new(format!("{w}: {name}"), uv, ddx, ddy, wrap))
        };
        add("derivatives 1e6", uv, Vec2::new(1e6, 0.0), Vec2::new(0.0, 1e6));
        add("derivatives 1e6, rotated", uv, Vec2::new(1e6, 1e6), Vec2::new(-1e6, 1e6));
        add("derivatives 1e6 at uv 1e6", Vec2::splat(1e6), Vec2::new(1e6, 0.0), Vec2::new(0.0, 1e6));
        add("derivatives -Inf", uv, Vec2::splat(-inf), Vec2::new(inf, 0.0));
    }
    let results = run(&ctx, &image, &cases);
    for (case, got) in cases.iter().zip(&results) {
        assert!(
            got.color.cmpge(lo - 1e-6).all() && got.color.cmple(hi + 1e-6).all(),
            "{}: {} outside the texels' range {lo} .. {hi}",
            case.name,
            got.color
        );
    }
    compare("hard cases, 64x64", &pyramids, &cases, &results, TOLERANCE);
    // Beyond the coarsest level the result is the 1x1 level, one fetch: the mean of all texels
    // for a box pyramid of a power-of-two image, up to one step per blit for the driver's.
    let mean = image
        .rgba8
        .chunks_exact(4)
        .fold(DVec4::ZERO, |s, t| s + DVec4::new(t[0].into(), t[1].into(), t[2].into(), t[3].into()))
        / (64.0 * 64.0 * 255.0);
    let one_by_one = pyramids.stored.levels[6].texel(0, 0);
    let mut worst: f64 = 0.0;
    for (case, got) in cases[huge_start..].iter().zip(&results[huge_start..]) {
        assert_eq!((got.taps, got.level), (1, 6), "{}: one fetch of the 1x1 level", case.name);
        assert!(
            max_abs(got.color, one_by_one) <= 1e-6,
            "{}: {} is not the 1x1 level {one_by_one}",
            case.name,
            got.color
        );
        let diff = max_abs(got.color, mean);
        worst = worst.max(diff);
        assert!(diff <= 6.0 * BLIT_STEP + 1e-6, "{}: {} is not the texture's mean {mean}", case.name, got.color);
    }
    println!(
        "huge derivatives: the 1x1 level exactly; |GPU - mean of all texels| {:.3} UNORM steps (bound 6 blits x 1 step)",
        worst * 255.0
    );
    common::assert_validation_clean(ctx);
}

#[test]
fn ewa_of_a_1x1_texture_is_its_texel() {
    let ctx = common::validated_context();
    let image = ImageData::new("1x1", 1, 1, vec![12, 200, 77, 255]);
    let pyramids = pyramids(&ctx, &image);
    let want = Vec4::new(12.0, 200.0, 77.0, 255.0) / 255.0;
    let nan = f32::NAN;
    let mut cases = Vec::new();
    for wrap in ALL_WRAPS {
        let mut add = |name: &str, uv: Vec2, ddx: Vec2, ddy: Vec2| {
            cases.push(Case::new(format!("{:?}: {name}", wrap[0]), uv, ddx, ddy, wrap))
        };
        add("zero derivatives", Vec2::new(0.3, 0.7), Vec2::ZERO, Vec2::ZERO);
        add("magnified", Vec2::new(-2.5, 0.0), Vec2::new(0.01, 0.0), Vec2::new(0.0, 0.01));
        add("one texel", Vec2::new(0.5, 0.5), Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0));
        add("1:32", Vec2::new(0.9, 0.1), Vec2::new(3.0, 1.0), Vec2::new(-0.01, 0.03));
        add("huge", Vec2::new(1e6, -1e6), Vec2::new(1e6, 0.0), Vec2::new(0.0, 1e6));
        add("NaN", Vec2::new(nan, 0.5), Vec2::new(nan, 0.0), Vec2::splat(nan));
    }
    let results = run(&ctx, &image, &cases);
    for (case, got) in cases.iter().zip(&results) {
        assert!(
            (got.color - want).abs().max_element() <= 1e-6,
            "{}: {} instead of the texel {want}",
            case.name,
            got.color
        );
    }
    compare("1x1 texture", &pyramids, &cases, &results, 1e-6);
    common::assert_validation_clean(ctx);
}

/// A non-power-of-two texture: the odd levels of a linear blit are not a box filter, so the
/// requirement is finiteness and plausibility (inside the texels' range). Against the stored
/// levels the filter is still checked exactly; the difference from the reference's model of
/// the blits is printed for information.
#[test]
fn ewa_of_a_37x13_texture_is_finite_and_plausible() {
    let ctx = common::validated_context();
    let image = texture("noise 37x13", 37, 13, 3);
    let pyramids = pyramids(&ctx, &image);
    let (lo, hi) = texel_range(&image);
    let mut cases = Vec::new();
    let mut n = 0u32;
    let mut next = || {
        n += 1;
        (hash(n) as f32) / u32::MAX as f32
    };
    for i in 0..600 {
        let wrap = ALL_WRAPS[i % 3];
        let uv = Vec2::new(next() * 6.0 - 3.0, next() * 6.0 - 3.0);
        // Footprints from 0.01 to 100 texels of level 0, eccentricity up to 64.
        let major = 10f32.powf(next() * 4.0 - 2.0);
        let minor = major / 2f32.powf(next() * 6.0);
        let (ddx, ddy) = ellipse(1.0, major / 37.0, minor / 13.0, next() * 180.0);
        cases.push(Case::new(format!("random {i}"), uv, ddx, ddy, wrap));
    }
    for wrap in ALL_WRAPS {
        cases.push(Case::new("zero", Vec2::new(0.999, 0.001), Vec2::ZERO, Vec2::ZERO, wrap));
        cases.push(Case::new("huge", Vec2::new(0.5, 0.5), Vec2::splat(1e6), Vec2::new(-1e6, 1e6), wrap));
        cases.push(Case::new(
            "1:32 along v",
            Vec2::new(0.1, 0.9),
            Vec2::new(0.0, 0.5),
            Vec2::new(0.5 / 32.0, 0.0),
            wrap,
        ));
    }
    let results = run(&ctx, &image, &cases);
    let (mut worst, mut worst_model, mut other_level) = (0.0f64, 0.0f64, 0);
    for (case, got) in cases.iter().zip(&results) {
        assert!(
            got.color.cmpge(lo - 1e-6).all() && got.color.cmple(hi + 1e-6).all(),
            "{}: {} outside the texels' range {lo} .. {hi}",
            case.name,
            got.color
        );
        let want = case.reference(&pyramids.stored);
        if got.level as usize != want.level && (f64::from(got.lod) - want.lod).abs() > 1e-4 {
            other_level += 1;
            continue;
        }
        let diff = max_abs(got.color, want.color);
        assert!(
            diff <= TOLERANCE,
            "{}: GPU {} vs reference {} ({:.4} steps)",
            case.name,
            got.color,
            want.color,
            diff * 255.0
        );
        worst = worst.max(diff);
        worst_model = worst_model.max(max_abs(got.color, case.reference(&pyramids.model).color));
    }
    println!(
        "37x13: {} cases finite and inside the texels' range; on the stored levels worst {:.4} UNORM steps \
         ({other_level} chose another level); against the reference's blit model {:.3} steps",
        cases.len(),
        worst * 255.0,
        worst_model * 255.0
    );
    assert!(other_level * 100 <= cases.len(), "{other_level} cases chose another level than the reference");
    common::assert_validation_clean(ctx);
}

/// Random footprints over every level, eccentricities to 1:256 and all wrap modes: never more
/// than MAX_EWA_TAPS fetches, and the reference's answer wherever both chose the same level.
#[test]
fn ewa_random_footprints_respect_the_tap_bound() {
    let ctx = common::validated_context();
    let image = texture("noise 64x64", 64, 64, 5);
    let pyramids = pyramids(&ctx, &image);
    let mut n = 1000u32;
    let mut next = || {
        n += 1;
        (hash(n) as f32) / u32::MAX as f32
    };
    let cases: Vec<Case> = (0..4000)
        .map(|i| {
            let major = 2f32.powf(next() * 12.0 - 4.0);
            let minor = major / 2f32.powf(next() * 8.0);
            let (ddx, ddy) = ellipse(64.0, major, minor, next() * 360.0);
            let uv = Vec2::new(next() * 4.0 - 2.0, next() * 4.0 - 2.0);
            Case::new(format!("random {i}"), uv, ddx, ddy, ALL_WRAPS[i % 3])
        })
        .collect();
    let results = run(&ctx, &image, &cases);
    let (mut worst, mut other_level, mut max_taps, mut tap_diff) = (0.0f64, 0, 0, 0i64);
    for (case, got) in cases.iter().zip(&results) {
        let want = case.reference(&pyramids.stored);
        max_taps = max_taps.max(got.taps);
        if got.level as usize != want.level && (f64::from(got.lod) - want.lod).abs() > 1e-4 {
            other_level += 1;
            continue;
        }
        tap_diff = tap_diff.max((got.taps as i64 - want.taps as i64).abs());
        let diff = max_abs(got.color, want.color);
        assert!(
            diff <= TOLERANCE,
            "{}: GPU {} vs reference {} ({:.4} steps)",
            case.name,
            got.color,
            want.color,
            diff * 255.0
        );
        worst = worst.max(diff);
    }
    println!(
        "random footprints: {} cases, worst {:.4} UNORM steps, most taps {max_taps} (bound {MAX_EWA_TAPS}), \
         taps differ by at most {tap_diff}, {other_level} chose another level",
        cases.len(),
        worst * 255.0
    );
    assert!(other_level * 200 <= cases.len(), "{other_level} cases chose another level than the reference");
    common::assert_validation_clean(ctx);
}

/// The shader's constants are the reference's.
#[test]
fn ewa_constants_agree_with_the_reference() {
    let source = include_str!("../shaders/include/ewa.glsl");
    let define = |name: &str| -> f64 {
        let line = source
            .lines()
            .find(|l| l.split_whitespace().take(2).eq(["#define", name]))
            .unwrap_or_else(|| panic!("ewa.glsl has no #define {name}"));
        line.split_whitespace().nth(2).and_then(|v| v.parse().ok()).unwrap_or_else(|| panic!("{line}"))
    };
    assert_eq!(define("EWA_RADIUS"), reference::EWA_RADIUS);
    assert_eq!(define("EWA_ALPHA"), reference::EWA_ALPHA);
    assert_eq!(define("EWA_MAX_ECCENTRICITY"), reference::EWA_MAX_ECCENTRICITY);
    assert_eq!(define("MAX_EWA_TAPS"), reference::MAX_EWA_TAPS as f64);
    assert_eq!(define("EWA_MAX_TEXELS"), reference::EWA_MAX_TEXELS);
    assert_eq!(define("EWA_MIN_VARIANCE") as f32, reference::EWA_MIN_VARIANCE as f32);
    assert_eq!(define("EWA_MIN_WEIGHT") as f32, reference::EWA_MIN_WEIGHT as f32);
    assert_eq!(define("EWA_TAP_MARGIN"), reference::EWA_TAP_MARGIN);
}
