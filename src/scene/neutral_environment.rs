//! The environment blinn gives a scene whose metals would otherwise render black: a metal
//! has no diffuse term, so under a few lights and nothing to reflect it is black but for
//! its highlights. Only a scene without an environment, with at least one metallic
//! material, gets it, and `--env none` keeps it out. It is a neutral grey studio: a sky
//! brightening from 0.5 at the horizon to 1 at the zenith, a ground of 0.2, and one soft
//! panel of 3 in front of and above the default view, so that metals show their shape.

use super::environment::{lat_long_direction, Environment};
use super::Scene;

/// A material counts as metallic from this metallic factor on.
pub const METALLIC: f32 = 0.5;
/// The studio's lat-long size: smooth, so a small map loses nothing.
const SIZE: (u32, u32) = (256, 128);

/// Why `scene` calls for the studio: None where it has an environment or no metal.
pub fn reason_to_add(scene: &Scene) -> Option<String> {
    if scene.environment.is_some() {
        return None;
    }
    let metals =
        scene.materials.iter().filter(|m| m.metal_rough.as_ref().is_some_and(|r| r.metallic >= METALLIC)).count();
    (metals > 0).then(|| {
        format!(
            "{metals} metallic material(s) (metallic >= {METALLIC}) and no environment: without one to reflect, metals \
             render black; --env none leaves it out"
        )
    })
}

/// The studio's radiance toward unit direction `d` (lat-long convention: -Z at the centre).
pub fn studio_radiance(d: [f64; 3]) -> f64 {
    let smoothstep = |e0: f64, e1: f64, x: f64| {
        let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
        t * t * (3.0 - 2.0 * t)
    };
    let elevation = d[1].clamp(-1.0, 1.0).asin().to_degrees();
    if elevation < 0.0 {
        return 0.2;
    }
    let sky = 0.5 + 0.5 * (elevation.to_radians()).sin();
    // The panel: toward +Z (behind the default camera, which looks along -Z), 15 to 55
    // degrees up, 40 degrees either side, its edges soft over 8 degrees.
    let azimuth = d[0].atan2(d[2]).to_degrees();
    let across = smoothstep(40.0, 32.0, azimuth.abs());
    let up = smoothstep(15.0, 23.0, elevation) * smoothstep(55.0, 47.0, elevation);
    sky + 2.5 * across * up
}

/// The studio, with why it was added.
pub fn studio(reason: String) -> Environment {
    let (w, h) = SIZE;
    let texels = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let d = lat_long_direction((f64::from(x) + 0.5) / f64::from(w), (f64::from(y) + 0.5) / f64::from(h));
            [studio_radiance(d) as f32; 3]
        })
        .collect();
    let (mut env, _) = Environment::lat_long("neutral studio", w, h, texels).expect("a 2:1 map of finite texels");
    env.added_because = Some(reason);
    env
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::material::{Material, MetalRough};
    use glam::Vec3;

    #[test]
    fn only_a_scene_with_metal_and_no_environment_calls_for_it() {
        let metal = |metallic| Material {
            metal_rough: Some(MetalRough { metallic, roughness: 0.3, texture: None }),
            ..Material::blinn_phong("m", Vec3::ONE, Vec3::ONE, Vec3::ONE, 8.0)
        };
        let mut scene = Scene { materials: vec![metal(0.0), metal(1.0)], ..Scene::default() };
        assert!(reason_to_add(&scene).unwrap().starts_with("1 metallic material(s)"));
        scene.materials.pop();
        assert_eq!(reason_to_add(&scene), None, "a dielectric reflects 4%: it is not black");
        scene.materials.push(metal(1.0));
        scene.environment = Some(studio("test".into()));
        assert_eq!(reason_to_add(&scene), None, "the scene's own environment stays");
    }

    #[test]
    fn the_studio_is_grey_brighter_above_with_its_panel_behind_the_default_view() {
        assert_eq!(studio_radiance([0.0, -1.0, 0.0]), 0.2);
        assert!((studio_radiance([0.0, 1.0, 0.0]) - 1.0).abs() < 1e-12);
        let panel = studio_radiance([0.0, 0.6, 0.8]);
        let opposite = studio_radiance([0.0, 0.6, -0.8]);
        assert!(panel > 2.5 && opposite < 1.0, "{panel} {opposite}");
        let env = studio("why".into());
        assert_eq!(env.added_because.as_deref(), Some("why"));
    }
}
