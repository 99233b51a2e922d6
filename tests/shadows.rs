//! Shadow maps against the f64 reference: `--debug shadow-factor` of builtin:shadows for each
//! casting light, compared pixel by pixel with ray-cast visibility (reference::shadow_factor)
//! by the shadow study's metrics. Bounds are stated per light, with the measured values.

mod common;

use blinn::plan::{FramePlan, PassKind};
use blinn::reference::shadow_factor::shadow_factors;
use blinn::reference::visibility::TriangleBvh;
use blinn::scene::builtin;
use blinn::settings::{DebugView, Settings, ShadowFilter, TargetFormat};
use blinn::study::shadow_metrics::{compare, ShadowErrors};

const W: u32 = 192;
const H: u32 = 108;

fn errors(light: usize, shadows: ShadowFilter) -> ShadowErrors {
    let scene = builtin::shadows_scene();
    let settings = Settings {
        width: W,
        height: H,
        shadows,
        debug: DebugView::ShadowFactor,
        debug_light: Some(light),
        target_format: TargetFormat::Rgba32F,
        ..Settings::default()
    };
    let frame = common::render(&scene, &settings);
    let plan = FramePlan::build(&scene, &settings);
    assert_eq!(frame.recorded, plan.passes.iter().map(|p| p.kind).collect::<Vec<_>>());
    // Background pixels (alpha 0) are left out; the reference has None there too.
    let test: Vec<f32> = frame.rgba.chunks_exact(4).map(|p| if p[3] > 0.0 { p[0] } else { f32::NAN }).collect();
    let bvh = TriangleBvh::from_scene(&scene);
    let reference = shadow_factors(&scene, &bvh, &scene.camera.unwrap(), W, H, light).unwrap();
    let e = compare(&test, &reference, W, H).unwrap();
    println!("light {light}, {shadows:?}: {e:?}");
    e
}

/// Hard shadows of the sun, the spot and the grazing light at the default 2048 texels.
/// Bounds, with the values measured when the test was written: misclassified pixels (shadow
/// edges, where a texel covers several pixels, and what bias and normal offset move) under
/// 0.5% for the sun and the grazing light (0.06%, 0.34%), under 3% for the spot (1.6%: that
/// count includes pixels outside its cone, where the map says lit and the ray cast may say
/// blocked, and which the spot does not light either way); acne, lit pixels shadowed, under
/// 0.5% (0.015%, 0.04%, 0.29%); peter-panning under 15% of the shadowed pixels within 3 px
/// of a contact (1.6%, 6.5%, 0.9%).
#[test]
fn hard_shadows_match_ray_cast_visibility() {
    for (light, bound) in [(0, 0.005), (1, 0.03), (3, 0.005)] {
        let e = errors(light, ShadowFilter::Hard);
        assert!(e.pixels > 10_000, "light {light}: only {} pixels compared", e.pixels);
        assert!(e.misclassified < bound, "light {light}: {e:?}");
        assert!(e.acne < 0.005, "light {light}: acne {e:?}");
        assert!(e.peter_panning < 0.15, "light {light}: peter-panning {e:?}");
    }
}

/// PCF only blurs the edges: thresholded it classifies as the hard shadow does, and its mean
/// absolute error stays under 1% (measured 0.3% for pcf5 on the sun).
#[test]
fn pcf_stays_close_to_the_reference() {
    let e = errors(0, ShadowFilter::Pcf5);
    assert!(e.mean_abs_error < 0.01 && e.misclassified < 0.005, "{e:?}");
}

/// `--shadows off`: no shadow pass, and the shadow-factor view is 1 everywhere.
#[test]
fn shadows_off_runs_no_shadow_pass_and_lights_everything() {
    let scene = builtin::shadows_scene();
    let settings = Settings {
        width: 64,
        height: 36,
        shadows: ShadowFilter::Off,
        debug: DebugView::ShadowFactor,
        target_format: TargetFormat::Rgba32F,
        ..Settings::default()
    };
    let frame = common::render(&scene, &settings);
    assert_eq!(frame.recorded, [PassKind::Forward]);
    assert!(frame.rgba.chunks_exact(4).filter(|p| p[3] > 0.0).all(|p| p[0] == 1.0));
}
