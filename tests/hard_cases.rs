//! The edge cases of the Blinn-Phong term, run through the same GLSL code the forward pass
//! uses (shaders/shading_cases.comp includes shaders/include/blinn_phong.glsl) and compared
//! with the f64 reference. None of them may produce NaN or Inf.

mod common;
mod kernels;

use blinn::reference::blinn_phong::{incidence, light_term, safe_normalize, RefLight, RefMaterial, R2_MIN};
use blinn::scene::{Light, LightKind, LightShadow, Material};
use glam::{DVec3, Vec3};
use kernels::shading_cases::{evaluate, ShadingCase};

fn material(shininess: f32) -> Material {
    Material::blinn_phong("test", Vec3::splat(0.1), Vec3::new(0.6, 0.5, 0.4), Vec3::new(0.3, 0.3, 0.35), shininess)
}

fn point(position: Vec3, intensity: f32) -> Light {
    Light {
        name: "point".into(),
        kind: LightKind::Point { position },
        color: Vec3::ONE,
        intensity,
        range: None,
        shadow: LightShadow::default(),
        attenuation: Default::default(),
    }
}

fn spot(position: Vec3, direction: Vec3) -> Light {
    Light {
        name: "spot".into(),
        kind: LightKind::Spot { position, direction: direction.normalize(), inner_cone: 0.2, outer_cone: 0.5 },
        color: Vec3::ONE,
        intensity: 10.0,
        range: None,
        shadow: LightShadow::default(),
        attenuation: Default::default(),
    }
}

/// A spot 2 above the origin whose axis is tilted `angle` away from the origin.
fn spot_off_axis(angle: f32) -> Light {
    spot(Vec3::new(0.0, 2.0, 0.0), Vec3::new(angle.tan(), -1.0, 0.0))
}

fn ranged(position: Vec3, range: f32) -> Light {
    Light { range: Some(range), ..point(position, 10.0) }
}

/// `light` without 1/r^2 (extras.blinn.falloff "none") and, for a spot, without its cone.
fn unattenuated(light: Light, cone: bool) -> Light {
    Light { attenuation: blinn::scene::Attenuation { inverse_square: false, cone }, ..light }
}

fn directional(direction: Vec3) -> Light {
    Light {
        name: "sun".into(),
        kind: LightKind::Directional { direction },
        color: Vec3::ONE,
        intensity: 2.0,
        range: None,
        shadow: LightShadow::default(),
        attenuation: Default::default(),
    }
}

struct Case {
    name: &'static str,
    position: Vec3,
    normal: Vec3,
    eye: Vec3,
    light: Light,
    material: Material,
    /// What the rule says, independently of the f64 reference.
    expect: Expect,
    /// Allowed relative difference between the GPU (f32) and the f64 reference.
    tolerance: f64,
}

enum Expect {
    Zero,
    DiffuseOnly,
    /// kd*E*n.l + ks*E: the p = 0 rule.
    SpecularFactorOne,
    /// Finite and positive.
    Positive,
}

fn reference(case: &Case) -> (DVec3, DVec3, f64) {
    let p = case.position.as_dvec3();
    let n = safe_normalize(case.normal.as_dvec3());
    let v = safe_normalize(case.eye.as_dvec3() - p);
    let light = RefLight::from(&case.light);
    let (l, e) = incidence(&light, p);
    (light_term(n, v, l, e, &RefMaterial::from(&case.material)), e, n.dot(l))
}

fn cases() -> Vec<Case> {
    let up = Vec3::Y;
    let o = Vec3::ZERO;
    let eye = Vec3::new(0.0, 3.0, 1.0);
    let c = |name, position, normal, eye, light, shininess, expect| Case {
        name,
        position,
        normal,
        eye,
        light,
        material: material(shininess),
        expect,
        tolerance: 1e-4,
    };
    vec![
        c("light behind the surface (n.l < 0)", o, up, eye, point(Vec3::new(0.5, -2.0, 0.0), 10.0), 32.0, Expect::Zero),
        c(
            "light in the tangent plane (n.l = 0)",
            o,
            up,
            eye,
            point(Vec3::new(2.0, 0.0, 0.0), 10.0),
            32.0,
            Expect::Zero,
        ),
        c("directional light from below", o, up, eye, directional(Vec3::new(0.0, 1.0, 0.0)), 32.0, Expect::Zero),
        c(
            "viewer exactly opposite the light (v = -l, |v+l| = 0)",
            o,
            up,
            Vec3::new(-1.0, -2.0, 0.0),
            point(Vec3::new(1.0, 2.0, 0.0), 10.0),
            32.0,
            Expect::DiffuseOnly,
        ),
        c("p = 0", o, up, eye, point(Vec3::new(1.0, 1.0, 0.5), 10.0), 0.0, Expect::SpecularFactorOne),
        c(
            "p = 0 with n.h < 0 (viewer below the surface)",
            o,
            up,
            Vec3::new(-3.0, -0.5, 0.0),
            point(Vec3::new(3.0, 0.2, 0.0), 10.0),
            0.0,
            Expect::SpecularFactorOne,
        ),
        c("light at the shaded point (r = 0)", o, up, eye, point(o, 10.0), 32.0, Expect::Zero),
        c(
            "light 1e-5 above the point (r^2 clamped)",
            o,
            up,
            eye,
            point(Vec3::new(0.0, 1e-5, 0.0), 1.0),
            32.0,
            Expect::Positive,
        ),
        c("zero normal", o, Vec3::ZERO, eye, point(Vec3::new(0.0, 2.0, 0.0), 10.0), 32.0, Expect::Zero),
        c(
            "grazing light (n.l = 1e-4)",
            o,
            up,
            eye,
            directional(-Vec3::new(1.0, 1e-4, 0.0).normalize()),
            32.0,
            Expect::Positive,
        ),
        // Ill-conditioned on purpose: |v+l| ~ 1e-4, so f32 rounding of v and l (6e-8) moves h
        // by ~6e-4 and n.h^1e6 amplifies that. The rule to check is that it stays finite;
        // f32 cannot match f64 to 1e-4 here, so the tolerance is 2e-3 (1.0e-3 measured).
        Case {
            tolerance: 2e-3,
            ..c(
                "grazing view and light, huge shininess",
                o,
                up,
                Vec3::new(-100.0, 0.001, 0.0),
                point(Vec3::new(100.0, 0.01, 0.0), 1e4),
                1e6,
                Expect::Positive,
            )
        },
        c(
            "mirror direction with p = 1e6 (n.h = 1)",
            o,
            up,
            Vec3::new(-1.0, 1.0, 0.0),
            point(Vec3::new(1.0, 1.0, 0.0), 2.0),
            1e6,
            Expect::Positive,
        ),
        // The point sits 0, 0.1, 0.35 and 0.7 rad off the axis of a spot 2 above it
        // (inner cone 0.2, outer 0.5).
        c("spot: on its axis", o, up, eye, spot(Vec3::new(0.0, 2.0, 0.0), -Vec3::Y), 16.0, Expect::Positive),
        c("spot: inside the inner cone", o, up, eye, spot_off_axis(0.1), 16.0, Expect::Positive),
        c("spot: in the falloff band", o, up, eye, spot_off_axis(0.35), 16.0, Expect::Positive),
        c("spot: outside the outer cone", o, up, eye, spot_off_axis(0.7), 16.0, Expect::Zero),
        c("point light within its range", o, up, eye, ranged(Vec3::new(0.0, 2.0, 0.0), 3.0), 16.0, Expect::Positive),
        c("point light beyond its range", o, up, eye, ranged(Vec3::new(0.0, 2.0, 0.0), 1.9), 16.0, Expect::Zero),
        // Without falloff, I at any distance; without a cone, a spot lights outside it too.
        c(
            "point light without falloff, 4 away",
            o,
            up,
            eye,
            unattenuated(point(Vec3::new(0.0, 4.0, 0.0), 2.0), true),
            16.0,
            Expect::Positive,
        ),
        c(
            "spot without a cone, far outside it",
            o,
            up,
            eye,
            unattenuated(spot_off_axis(1.2), false),
            16.0,
            Expect::Positive,
        ),
        c(
            "spot without falloff, outside its cone",
            o,
            up,
            eye,
            unattenuated(spot_off_axis(0.7), true),
            16.0,
            Expect::Zero,
        ),
        c(
            "unnormalised normal",
            o,
            Vec3::new(0.0, 250.0, 0.0),
            eye,
            point(Vec3::new(0.0, 2.0, 1.0), 10.0),
            8.0,
            Expect::Positive,
        ),
        c(
            "tiny normal (1e-20)",
            o,
            Vec3::new(0.0, 1e-20, 0.0),
            eye,
            point(Vec3::new(0.0, 2.0, 1.0), 10.0),
            8.0,
            Expect::Zero,
        ),
    ]
}

#[test]
fn hard_cases_follow_the_documented_rules_on_the_gpu() {
    let cases = cases();
    let gpu_cases: Vec<ShadingCase> =
        cases.iter().map(|c| ShadingCase::new(c.position, c.normal, c.eye, &c.light, &c.material)).collect();
    let ctx = common::validated_context();
    let results = evaluate(&ctx, &gpu_cases).expect("running the shading kernel");
    common::assert_validation_clean(ctx);
    assert_eq!(results.len(), cases.len());

    for (case, got) in cases.iter().zip(&results) {
        let got = got.as_dvec3();
        assert!(got.is_finite(), "{}: GPU gave {got}", case.name);
        let (want, irradiance, n_dot_l) = reference(case);
        assert!(want.is_finite(), "{}: reference gave {want}", case.name);
        let kd = case.material.kd.as_dvec3();
        let ks = case.material.ks.as_dvec3();
        match case.expect {
            Expect::Zero => assert_eq!(got, DVec3::ZERO, "{}", case.name),
            Expect::DiffuseOnly => {
                let diffuse = kd * irradiance * n_dot_l;
                assert!((want - diffuse).length() < 1e-12 * diffuse.length(), "{}: reference {want}", case.name)
            }
            Expect::SpecularFactorOne => {
                let expected = kd * irradiance * n_dot_l + ks * irradiance;
                assert!((want - expected).length() < 1e-12 * expected.length(), "{}: reference {want}", case.name)
            }
            Expect::Positive => {
                assert!(want.min_element() > 0.0, "{}: reference {want}", case.name)
            }
        }
        // GPU against f64: relative, with dark channels judged against 1e-2.
        let err = (got - want).abs() / want.abs().max(DVec3::splat(1e-2));
        assert!(err.max_element() < case.tolerance, "{}: GPU {got} vs f64 {want} (relative {err})", case.name);
    }
    // The falloff case really is partial: between 0 and the full cone's irradiance.
    let on_axis = reference(&cases[cases.iter().position(|c| c.name == "spot: inside the inner cone").unwrap()]).1.x;
    let band = reference(&cases[cases.iter().position(|c| c.name == "spot: in the falloff band").unwrap()]).1.x;
    assert!(band > 0.1 * on_axis && band < 0.9 * on_axis, "falloff {band} vs full {on_axis}");
    // Unattenuated lights give E = I exactly.
    for (name, intensity) in
        [("point light without falloff, 4 away", 2.0), ("spot without a cone, far outside it", 10.0)]
    {
        let e = reference(&cases[cases.iter().position(|c| c.name == name).unwrap()]).1;
        assert_eq!(e, DVec3::splat(intensity), "{name}");
    }
    // The clamp case really hit the clamp: E = 1 / R2_MIN.
    let clamp = cases.iter().position(|c| c.name.contains("clamped")).unwrap();
    assert!((reference(&cases[clamp]).1.x - 1.0 / R2_MIN).abs() < 1e-6 / R2_MIN);
}
