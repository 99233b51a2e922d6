//! The price-tag studies of the knobs that had none (--normals, --hdr-format, --mips), run
//! small: their rows exist with finite errors, and they order as the physics says they
//! must. No timing is asserted, only that each row has one.

mod common;

use blinn::study::report::Table;
use blinn::study::{hdr_format, mips, normals};

/// The value of `column` in the row labelled `label`.
fn value(table: &Table, label: &str, column: &str) -> f64 {
    let c = table.columns.iter().position(|c| c.name == column).unwrap_or_else(|| panic!("no column {column}"));
    let row = table.rows.iter().find(|r| r.label == label).unwrap_or_else(|| panic!("no row {label}"));
    row.values[c]
}

fn assert_times(table: &Table, column: &str) {
    for row in &table.rows {
        let t = value(table, &row.label, column);
        assert!(t.is_finite() && t >= 0.0, "{}: {column} {t}", row.label);
    }
}

/// rgba32f holds the frame to 24 bits, rgba16f to 11 and srgb8 to 8 (clipped at 1), so their
/// distance from the rgba32f frame rises in that order; so does, here, their distance from
/// the f64 truth, as the 512x256 sphere leaves little else (measured at 96x54:
/// printed).
#[test]
fn wider_colour_targets_are_closer_to_the_truth() {
    let ctx = common::validated_context();
    let table = hdr_format::study(&ctx, 96, 54).expect("the hdr-format study");
    common::assert_validation_clean(ctx);
    println!("{}", blinn::study::report::to_markdown(&table, "test"));
    assert_eq!(table.rows.len(), 3);
    assert_times(&table, "GPU time");
    let against = |label: &str, column: &str| value(&table, label, column);
    assert_eq!(against("rgba32f", "RMSE vs rgba32f"), 0.0);
    let (half, eight) = (against("rgba16f", "RMSE vs rgba32f"), against("srgb8", "RMSE vs rgba32f"));
    assert!(half > 0.0 && half < eight, "rgba16f {half}, srgb8 {eight}");
    let truth = ["rgba32f", "rgba16f", "srgb8"].map(|l| against(l, "RMSE vs f64"));
    assert!(truth.iter().all(|e| e.is_finite() && *e > 0.0), "{truth:?}");
    assert!(truth[0] <= truth[1] && truth[1] < truth[2], "RMSE vs f64: {truth:?}");
}

/// Every weighting of every mesh is a row, with the analytic normals beside them. The
/// analytic normals have no angle error, and they shade closest to the f64 sphere: computed
/// normals are off everywhere, and one-sided along the seam, whose vertices are doubled.
#[test]
fn every_normal_weighting_has_a_price_tag() {
    let ctx = common::validated_context();
    let table = normals::study(&ctx, 96, 54).expect("the normals study");
    common::assert_validation_clean(ctx);
    println!("{}", blinn::study::report::to_markdown(&table, "test"));
    assert_eq!(table.rows.len(), normals::MESHES.len() * 4);
    assert_times(&table, "GPU time");
    assert_times(&table, "CPU normals");
    for (mesh, ..) in normals::MESHES {
        let analytic = format!("analytic {mesh}");
        assert!(value(&table, &analytic, "max angle error") < 1e-3, "{analytic}");
        let exact = value(&table, &analytic, "RMSE");
        for weighting in ["plain", "area", "angle"] {
            let label = format!("{weighting} {mesh}");
            let (angle, rmse) = (value(&table, &label, "mean angle error"), value(&table, &label, "RMSE"));
            assert!(angle > 0.0 && angle.is_finite(), "{label}: mean angle {angle}");
            assert!(rmse.is_finite() && rmse >= exact, "{label}: RMSE {rmse}, analytic {exact}");
        }
    }
}

/// On a power-of-two texture both chains are the f64 box filter within rounding: blit's
/// linear taps land between exactly the four texels a box averages. Bound: under one 8-bit
/// step RMS per level and 2 steps at worst (the blit rounds each level, the CPU once).
#[test]
fn blit_and_cpu_chains_match_the_box_filter_at_powers_of_two() {
    let ctx = common::validated_context();
    let table = mips::study(&ctx).expect("the mips study");
    common::assert_validation_clean(ctx);
    println!("{}", blinn::study::report::to_markdown(&table, "test"));
    assert_eq!(table.rows.len(), mips::SIZES.len() * 3);
    for label in ["blit 512x512", "cpu 512x512"] {
        let (mean, max) = (value(&table, label, "mean level RMSE"), value(&table, label, "max error"));
        assert!(mean < 1.0 && max <= 2.0, "{label}: mean level RMSE {mean}, max {max} steps");
        let time = value(&table, label, "chain time");
        assert!(time.is_finite() && time > 0.0, "{label}: chain time {time}");
    }
    // The 8-bit floor is below every chain.
    for (w, h) in mips::SIZES {
        let floor = value(&table, &format!("rounded truth {w}x{h}"), "mean level RMSE");
        for chain in ["blit", "cpu"] {
            let e = value(&table, &format!("{chain} {w}x{h}"), "mean level RMSE");
            assert!(floor <= e, "{chain} {w}x{h}: {e} under the floor {floor}");
        }
    }
}

/// PCSS's constants one at a time: every row exists with finite errors, and more samples in
/// either step do not take it further from the area light (pooled MAE against the 8x8-ray
/// truth; tolerance 2% of the fewer-sample row's, for the sampling pattern's luck). Measured
/// at 160x90: printed.
#[test]
fn more_pcss_samples_are_no_further_from_the_area_light() {
    let ctx = common::validated_context();
    let table = blinn::study::shadows::pcss_study(&ctx, 160, 90).expect("the PCSS rows");
    common::assert_validation_clean(ctx);
    println!("{}", blinn::study::report::to_markdown(&table, "test"));
    assert_eq!(table.rows.len(), 1 + blinn::study::shadows::PCSS_SWEEP.len());
    assert_times(&table, "GPU time");
    for row in &table.rows {
        for column in ["MAE vs area light", "penumbra MAE vs area light", "misclassified"] {
            let v = value(&table, &row.label, column);
            assert!(v.is_finite() && v >= 0.0, "{}: {column} {v}", row.label);
        }
    }
    let mae = |label: &str| value(&table, label, "MAE vs area light");
    for (fewer, more) in [
        ("pcss 2048 search 4", "pcss 2048"),
        ("pcss 2048", "pcss 2048 search 12"),
        ("pcss 2048 filter 3", "pcss 2048"),
        ("pcss 2048", "pcss 2048 filter 8"),
    ] {
        let (a, b) = (mae(fewer), mae(more));
        assert!(b <= a * 1.02, "{more} ({b}) is further from the area light than {fewer} ({a})");
    }
}

/// Every reflection-blur rule is a row with finite errors on each sphere, and on the rough
/// sphere (p = 12, a lobe about 33 degrees wide) the rules that follow the lobe are far
/// closer to the f64 lobe average than those that ignore it: measured 0.0104 against 0.0307
/// (sharp) and 0.0234 (footprint) at 160x90; the bound is 0.6 times theirs.
#[test]
fn the_lobe_rule_beats_ignoring_the_lobe_on_a_rough_sphere() {
    let ctx = common::validated_context();
    let table = blinn::study::reflection::study(&ctx, 128, 72).expect("the reflection study");
    common::assert_validation_clean(ctx);
    println!("{}", blinn::study::report::to_markdown(&table, "test"));
    assert_eq!(table.rows.len(), blinn::study::reflection::configurations().len());
    assert_times(&table, "GPU time");
    for row in &table.rows {
        for column in ["mirror error", "glossy error", "rough error", "mean error"] {
            let v = value(&table, &row.label, column);
            assert!(v.is_finite() && v > 0.0, "{}: {column} {v}", row.label);
        }
    }
    let rough = |label: &str| value(&table, label, "rough error");
    for lobe in ["lobe and footprint", "lobe"] {
        for blind in ["sharp", "footprint"] {
            assert!(
                rough(lobe) < 0.6 * rough(blind),
                "rough sphere: {lobe} {} against {blind} {}",
                rough(lobe),
                rough(blind)
            );
        }
    }
}
