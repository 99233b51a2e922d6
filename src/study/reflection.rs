//! `blinn study reflection`: the rule by which an environment reflection picks a blurred
//! level of the cube's mip chain (forward_main.glsl's environment_reflection), against the
//! alternatives: the lobe's width alone, the pixel's footprint alone, no blur (level 0), and
//! the renderer's rule one level sharper and one blurrier. On builtin:mirror's three spheres
//! (a mirror, p = 200 and p = 12) under its generated sky, with the lights and ambient off so
//! that every sphere pixel is reflection alone.
//!
//! Truth: per pixel, 4x4 rays; where a ray meets a sphere (the analytic sphere), the mean of
//! E(d) over the sphere's Blinn-Phong lobe, the directions d whose half vector h with the
//! view makes weight (n . h)^p, in f64 from the source map (reference::environment), by 8x8
//! stratified samples of h (importance-sampled, so each sample weighs v . h). Errors are the
//! environment study's: mean absolute error after x / (1 + x), per sphere. Time: the frame's
//! GPU time and its forward pass's.

use super::report::{Column, PlotSpec, Row, Table};
use super::{per_pixel, timing};
use crate::error::Result;
use crate::gpu::Context;
use crate::reference::environment::radiance;
use crate::reference::raycast::{image_ray, intersect_sphere};
use crate::renderer::Renderer;
use crate::scene::environment::Environment;
use crate::scene::{builtin, Scene};
use crate::settings::{BlurRule, ReflectionBlur, Settings, TargetFormat};
use glam::{DVec3, Vec3};

/// The configurations: every rule, and the renderer's rule with a level less and one more.
pub fn configurations() -> Vec<(String, ReflectionBlur)> {
    let mut out: Vec<_> =
        BlurRule::ALL.iter().map(|&rule| (rule.name().to_string(), ReflectionBlur { rule, bias: 0 })).collect();
    for bias in [-1, 1] {
        let blur = ReflectionBlur { rule: BlurRule::LobeAndFootprint, bias };
        out.push((format!("lobe and footprint {bias:+}"), blur));
    }
    out
}

/// Rays per pixel side, and lobe samples per side for each ray.
const PIXEL_RAYS: u32 = 4;
const LOBE_SAMPLES: u32 = 8;

/// builtin:mirror with only its environment lighting the spheres.
pub fn reflection_scene() -> Scene {
    let mut scene = builtin::mirror_scene();
    scene.lights.clear();
    scene.ambient = Vec3::ZERO;
    scene
}

/// A sphere of the scene: centre, Blinn-Phong exponent and reflectivity.
struct Sphere {
    centre: DVec3,
    p: f64,
    reflectivity: DVec3,
}

fn spheres(scene: &Scene) -> Vec<Sphere> {
    scene
        .instances
        .iter()
        .map(|i| {
            let m = &scene.materials[i.material];
            Sphere {
                centre: i.transform.w_axis.truncate().as_dvec3(),
                p: f64::from(m.shininess),
                reflectivity: m.reflectivity.unwrap_or(Vec3::ZERO).as_dvec3(),
            }
        })
        .collect()
}

/// The nearest sphere the ray meets, and where.
fn hit(spheres: &[Sphere], o: DVec3, d: DVec3) -> Option<(usize, DVec3)> {
    spheres
        .iter()
        .enumerate()
        .filter_map(|(k, s)| intersect_sphere(o, d, s.centre, 1.0).map(|t| (k, t)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(k, t)| (k, o + d * t))
}

/// The lobe's mean of E seen along d at point x of sphere s.
fn lobe_mean(env: &Environment, s: &Sphere, x: DVec3, d: DVec3, seed: u32) -> DVec3 {
    let n = (x - s.centre).normalize();
    let v = -d;
    // A frame around n.
    let t = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y }.cross(n).normalize();
    let b = n.cross(t);
    let (mut sum, mut weight) = (DVec3::ZERO, 0.0);
    for j in 0..LOBE_SAMPLES {
        for i in 0..LOBE_SAMPLES {
            // Stratified, with a fixed jitter per pixel so that strata do not line up.
            let jitter = f64::from(seed.wrapping_mul(2_654_435_761) >> 8) / f64::from(1u32 << 24);
            let u = (f64::from(i) + (jitter + 0.5).fract()) / f64::from(LOBE_SAMPLES);
            let w = (f64::from(j) + (jitter * 7.0 + 0.5).fract()) / f64::from(LOBE_SAMPLES);
            // h with density proportional to (n . h)^p around n.
            let cos_h = u.powf(1.0 / (s.p + 1.0));
            let sin_h = (1.0 - cos_h * cos_h).max(0.0).sqrt();
            let phi = std::f64::consts::TAU * w;
            let h = (t * phi.cos() + b * phi.sin()) * sin_h + n * cos_h;
            let vh = v.dot(h);
            let l = h * (2.0 * vh) - v;
            if vh > 0.0 && l.dot(n) > 0.0 {
                sum += radiance(env, l) * vh;
                weight += vh;
            }
        }
    }
    if weight > 0.0 {
        sum / weight
    } else {
        radiance(env, d - n * (2.0 * d.dot(n)))
    }
}

/// Per pixel: the sphere its centre ray meets and the f64 reflection averaged over its rays,
/// or None where any ray misses or meets another sphere (edges are left out).
pub fn truth(scene: &Scene, width: u32, height: u32) -> Vec<Option<(usize, DVec3)>> {
    let env = scene.environment.as_ref().expect("builtin:mirror has an environment");
    let camera = scene.camera.expect("builtin:mirror has a camera");
    let spheres = spheres(scene);
    per_pixel((width * height) as usize, |index| {
        let (x, y) = (index as u32 % width, index as u32 / width);
        let mut first = None;
        let mut sum = DVec3::ZERO;
        for j in 0..PIXEL_RAYS {
            for i in 0..PIXEL_RAYS {
                let sx = f64::from(x) + (f64::from(i) + 0.5) / f64::from(PIXEL_RAYS);
                let sy = f64::from(y) + (f64::from(j) + 0.5) / f64::from(PIXEL_RAYS);
                let (o, d) = image_ray(&camera, width, height, sx, sy);
                let (k, p) = hit(&spheres, o, d)?;
                if *first.get_or_insert(k) != k {
                    return None;
                }
                let s = &spheres[k];
                sum += s.reflectivity * lobe_mean(env, s, p, d, (index as u32 * PIXEL_RAYS + j) * PIXEL_RAYS + i);
            }
        }
        Some((first?, sum / f64::from(PIXEL_RAYS * PIXEL_RAYS)))
    })
}

/// Mean absolute error per channel after x / (1 + x) over each sphere's pixels.
pub fn sphere_errors(rgba: &[f32], truth: &[Option<(usize, DVec3)>], spheres: usize) -> Vec<f64> {
    let map = |v: DVec3| v / (DVec3::ONE + v.max(DVec3::ZERO));
    let mut sums = vec![(0.0, 0usize); spheres];
    for (p, t) in rgba.chunks_exact(4).zip(truth) {
        if let Some((k, t)) = t {
            let got = DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
            sums[*k].0 += (map(got) - map(*t)).abs().element_sum() / 3.0;
            sums[*k].1 += 1;
        }
    }
    sums.iter().map(|(e, n)| e / (*n).max(1) as f64).collect()
}

pub fn study(ctx: &Context, width: u32, height: u32) -> Result<Table> {
    let scene = reflection_scene();
    timing::step("reflection: f64 truth");
    let truth = truth(&scene, width, height);
    let mut rows = Vec::new();
    for (label, reflection_blur) in configurations() {
        let settings =
            Settings { width, height, reflection_blur, target_format: TargetFormat::Rgba32F, ..Settings::default() };
        let mut renderer = Renderer::new(ctx, &scene, &settings)?;
        let rgba = renderer.render()?.rgba;
        let times = timing::median_pass_ms(&mut renderer, &label, &["", "forward"])?;
        let errors = sphere_errors(&rgba, &truth, scene.instances.len());
        let mean = errors.iter().sum::<f64>() / errors.len() as f64;
        rows.push(Row { label, values: [times[0], times[1]].into_iter().chain(errors).chain([mean]).collect() });
    }
    timing::progress_done();
    let column = |name: &str, unit: &str| Column { name: name.into(), unit: unit.into() };
    let mut columns = vec![column("GPU time", "ms"), column("forward pass", "ms")];
    columns.extend(scene.instances.iter().map(|i| column(&format!("{} error", scene.materials[i.material].name), "")));
    columns.push(column("mean error", ""));
    Ok(Table {
        title: format!(
            "Reflection blur on builtin:mirror's spheres at {width}x{height}, against the f64 lobe average ({PIXEL_RAYS}x{PIXEL_RAYS} rays x {LOBE_SAMPLES}x{LOBE_SAMPLES} lobe samples per pixel)"
        ),
        columns,
        rows,
    })
}

pub fn plot() -> PlotSpec {
    PlotSpec {
        x_column: 0,
        y_column: 5,
        log_x: true,
        log_y: true,
        title: "Reflection blur rules: mean sphere error against GPU time".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_uniform_sky_reflects_itself_at_every_roughness() {
        // E = 2 everywhere: every lobe's mean is 2, whatever p, whatever the direction.
        let env = Environment::lat_long("grey", 16, 8, vec![[2.0; 3]; 16 * 8]).unwrap().0;
        for p in [12.0, 200.0, 1e7] {
            let s = Sphere { centre: DVec3::ZERO, p, reflectivity: DVec3::ONE };
            let x = DVec3::new(0.3, 0.4, 1.0).normalize();
            let m = lobe_mean(&env, &s, x, DVec3::new(0.1, -0.2, -1.0).normalize(), 7);
            assert!((m - DVec3::splat(2.0)).abs().max_element() < 1e-9, "p {p}: {m}");
        }
    }

    #[test]
    fn every_rule_and_bias_is_a_configuration() {
        let labels: Vec<String> = configurations().into_iter().map(|c| c.0).collect();
        assert_eq!(
            labels,
            ["lobe and footprint", "lobe", "footprint", "sharp", "lobe and footprint -1", "lobe and footprint +1"]
        );
    }
}
