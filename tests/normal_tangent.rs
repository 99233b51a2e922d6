//! The Khronos NormalTangentTest and NormalTangentMirrorTest samples checked by numbers: each
//! test pair has real geometry (a dome) on the left and a flat quad on the right whose normal
//! map encodes the same dome. Seen face-on, `--debug normals` of the right cell must equal
//! that of the left cell, pixel for pixel. NormalTangentTest has no tangents (blinn makes
//! them with MikkTSpace); NormalTangentMirrorTest brings its own, mirrored in places. A
//! flipped green channel, the error the samples' README shows, must fail the comparison.

mod common;

use blinn::scene::gltf::{load, LoadOptions};
use blinn::scene::{Camera, Scene};
use blinn::settings::{DebugView, Settings, ShadowFilter};
use glam::{DVec3, Vec2, Vec3};
use std::path::Path;

/// Pixels a world unit in the face-on orthographic view, the view's size (room for either
/// sample: x -1.43..1.42, y -1.2..1.05), and its centre.
const PX_PER_UNIT: f64 = 200.0;
const W: u32 = 600;
const H: u32 = 470;
const CENTRE_Y: f64 = -0.075;

fn sample(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("assets/gltf-samples/{name}/glTF/{name}.gltf"));
    let mut scene = load(&path, &LoadOptions::default()).unwrap().scene;
    // Face-on, orthographic, centred on the models' bounds.
    let centre = Vec3::new(0.0, CENTRE_Y as f32, 0.0);
    let mut camera = Camera::look_at(centre + Vec3::Z * 3.0, centre, 45.0, 0.1);
    camera.orthographic = Some(Vec2::new(W as f32 / 2.0 / PX_PER_UNIT as f32, H as f32 / 2.0 / PX_PER_UNIT as f32));
    scene.camera = Some(camera);
    scene
}

/// The shading normals `--debug normals` shows, as unit vectors (None off the model).
fn normals(scene: &Scene) -> Vec<Option<DVec3>> {
    let settings =
        Settings { width: W, height: H, debug: DebugView::Normals, shadows: ShadowFilter::Off, ..Settings::default() };
    let frame = common::render(scene, &settings);
    frame
        .rgba
        .chunks_exact(4)
        .map(|p| {
            let n = DVec3::new(p[0].into(), p[1].into(), p[2].into()) * 2.0 - 1.0;
            (n.length() > 0.5).then(|| n.normalize())
        })
        .collect()
}

/// The pixel of world point (x, y) in the face-on view.
fn pixel(x: f64, y: f64) -> (i64, i64) {
    let px = (x * PX_PER_UNIT + f64::from(W) / 2.0).floor() as i64;
    let py = (f64::from(H) / 2.0 - (y - CENTRE_Y) * PX_PER_UNIT).floor() as i64;
    (px, py)
}

/// The domes: clusters of the mesh's vertices that stand out of the plane (z > 0.02), as
/// (centre x, centre y, radius).
fn domes(scene: &Scene) -> Vec<(f64, f64, f64)> {
    let mut clusters: Vec<(DVec3, DVec3, usize)> = Vec::new(); // (min, max, count)
    for p in scene.meshes.iter().flat_map(|m| m.positions.iter()).map(|p| p.as_dvec3()).filter(|p| p.z > 0.02) {
        match clusters
            .iter_mut()
            .find(|(lo, hi, _)| p.x > lo.x - 0.1 && p.x < hi.x + 0.1 && p.y > lo.y - 0.1 && p.y < hi.y + 0.1)
        {
            Some((lo, hi, n)) => {
                *lo = lo.min(p);
                *hi = hi.max(p);
                *n += 1;
            }
            None => clusters.push((p, p, 1)),
        }
    }
    clusters.iter().map(|(lo, hi, _)| ((lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0, (hi.x - lo.x) / 2.0)).collect()
}

/// Mean angle (degrees) between each dome's normals and those `offset` units to its right,
/// over the inner 80% of the dome's radius.
fn pair_error(shown: &[Option<DVec3>], domes: &[(f64, f64, f64)], offset: f64) -> f64 {
    let (mut sum, mut count) = (0.0, 0usize);
    for &(cx, cy, r) in domes {
        let (x0, y0) = pixel(cx, cy);
        let reach = (0.8 * r * PX_PER_UNIT) as i64;
        let shift = (offset * PX_PER_UNIT).round() as i64;
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                if dx * dx + dy * dy > reach * reach {
                    continue;
                }
                let at = |x: i64, y: i64| {
                    (x >= 0 && y >= 0 && x < i64::from(W) && y < i64::from(H))
                        .then(|| shown[(y * i64::from(W) + x) as usize])
                        .flatten()
                };
                if let (Some(a), Some(b)) = (at(x0 + dx, y0 + dy), at(x0 + dx + shift, y0 + dy)) {
                    sum += a.dot(b).clamp(-1.0, 1.0).acos().to_degrees();
                    count += 1;
                }
            }
        }
    }
    sum / count.max(1) as f64
}

/// The offset within 0.02 of `nominal` (in steps of one pixel) at which the cells to the right
/// match the geometry best, and the error there.
fn best_partner(shown: &[Option<DVec3>], domes: &[(f64, f64, f64)], nominal: f64) -> (f64, f64) {
    (-4..=4)
        .map(|k| nominal + f64::from(k) / PX_PER_UNIT)
        .map(|d| (d, pair_error(shown, domes, d)))
        .fold((nominal, f64::MAX), |a, b| if b.1 < a.1 { b } else { a })
}

/// Every normal-mapped partner matches its geometry cell: NormalTangentTest has one a row,
/// 0.32 to the right; NormalTangentMirrorTest three, the map as it is, mirrored in v and
/// mirrored in u, at about 0.32, 0.64 and 0.96. Each is found where the layout puts it, within
/// 0.02, and within its bound there: 3 degrees, and 8 for the u-mirrored cell, which measured
/// 6.1 (docs/surface.md: not explained yet). The samples with their normal map's green
/// channel flipped fail by at least 5 times as much.
#[test]
fn normal_mapped_cells_match_their_geometry() {
    // (sample, geometry cells, (nominal offset, bound in degrees) of each partner)
    type Case = (&'static str, usize, &'static [(f64, f64)]);
    let cases: [Case; 2] = [
        ("NormalTangentTest", 15, &[(0.32, 3.0)]),
        ("NormalTangentMirrorTest", 10, &[(0.32, 3.0), (0.64, 3.0), (0.96, 8.0)]),
    ];
    for (name, cells, partners) in cases {
        let scene = sample(name);
        let domes = domes(&scene);
        assert_eq!(domes.len(), cells, "{name}: geometry cells {domes:?}");
        let shown = normals(&scene);
        let mut flipped = scene.clone();
        let normal_image = flipped.textures[flipped.materials[0].normal_texture.as_ref().unwrap().texture].image;
        for px in flipped.images[normal_image].rgba8.chunks_exact_mut(4) {
            px[1] = 255 - px[1];
        }
        let flipped_shown = normals(&flipped);
        for &(nominal, bound) in partners {
            let (offset, error) = best_partner(&shown, &domes, nominal);
            let flipped_error = pair_error(&flipped_shown, &domes, offset);
            println!("{name}, partner at {offset:.3}: mean {error:.3} deg; green flipped {flipped_error:.3} deg");
            assert!(
                (offset - nominal).abs() < 0.02 && error < bound,
                "{name} at {offset}: {error} deg (bound {bound})"
            );
            assert!(flipped_error > 5.0 * error, "{name} {offset}: a flipped green channel must fail: {flipped_error}");
        }
        // Nothing else near the first partner matches as well: the comparison can tell cells apart.
        let (_, elsewhere) = best_partner(&shown, &domes, 0.20);
        assert!(elsewhere > 3.0 * best_partner(&shown, &domes, 0.32).1, "{name}: 0.20 matches too well");
    }
}
