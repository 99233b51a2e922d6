//! Which mesh instances a light's shadow map needs. A flat instance (every vertex on one
//! plane) can shadow nothing when the light lies strictly on one side of its plane and every
//! other instance on that side too, touching the plane allowed: the segment from any of
//! their points to the light never crosses the plane, and a plane cannot hide its own
//! points from a light off it. Such an instance, a ground under everything, is left out of
//! that light's shadow pass. An instance whose material displaces its geometry is never flat,
//! and its bounds grow by the displacement's reach (Scene::instance_bounds). No Vulkan in this
//! file.

use super::views::Bounds;
use crate::scene::{LightKind, Mesh, Scene};
use glam::{DVec3, Mat4};

/// The plane n.x = d, n unit.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Plane {
    n: DVec3,
    d: f64,
}

/// What one instance is, seen from the lights: its bounds, and its plane if it is flat.
struct InstanceShape {
    bounds: Bounds,
    plane: Option<Plane>,
}

/// Distances below this fraction of the scene's size count as on the plane.
const FLAT: f64 = 1e-6;

/// The length of a box's diagonal, 0 for an empty one.
fn diagonal(b: &Bounds) -> f64 {
    if b.is_empty() {
        0.0
    } else {
        (b.max - b.min).length()
    }
}

fn shape(mesh: &Mesh, transform: Mat4, reach: f64) -> InstanceShape {
    let points: Vec<DVec3> = mesh.positions.iter().map(|&p| transform.transform_point3(p).as_dvec3()).collect();
    let bounds = points.iter().fold(Bounds::EMPTY, |b, &p| b.union(Bounds { min: p, max: p }));
    if reach > 0.0 {
        let grown = if bounds.is_empty() {
            bounds
        } else {
            Bounds { min: bounds.min - DVec3::splat(reach), max: bounds.max + DVec3::splat(reach) }
        };
        return InstanceShape { bounds: grown, plane: None };
    }
    let extent = diagonal(&bounds);
    // The plane of the triangle with the largest area (its normal, and a corner on it);
    // then every vertex must lie on it.
    let largest = mesh
        .indices
        .chunks_exact(3)
        .filter_map(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| points.get(i as usize).copied());
            let a = a?;
            Some(((b? - a).cross(c? - a), a))
        })
        .max_by(|x, y| x.0.length_squared().total_cmp(&y.0.length_squared()));
    let plane = largest.filter(|(n, _)| n.length() > FLAT * extent * extent).and_then(|(n, corner)| {
        let n = n.normalize();
        let d = n.dot(corner);
        points.iter().all(|p| (n.dot(*p) - d).abs() <= FLAT * extent.max(1e-30)).then_some(Plane { n, d })
    });
    InstanceShape { bounds, plane }
}

/// For each instance of `scene`: whether it goes into the shadow pass of light `light`.
/// Blended instances are left to the pass itself (it draws none).
pub fn casting_instances(scene: &Scene, light: usize) -> Vec<bool> {
    let shapes: Vec<InstanceShape> = scene
        .instances
        .iter()
        .map(|inst| shape(&scene.meshes[inst.mesh], inst.transform, f64::from(scene.displacement_reach(inst))))
        .collect();
    let n = shapes.len();
    // The union of every other instance's bounds, from prefix and suffix unions.
    let mut before = vec![Bounds::EMPTY; n + 1];
    let mut after = vec![Bounds::EMPTY; n + 1];
    for i in 0..n {
        before[i + 1] = before[i].union(shapes[i].bounds);
        after[n - 1 - i] = after[n - i].union(shapes[n - 1 - i].bounds);
    }
    let scene_size = diagonal(&before[n]).max(1e-30);
    let kind = &scene.lights[light].kind;
    (0..n)
        .map(|i| match shapes[i].plane {
            Some(plane) => !shadows_nothing(plane, kind, before[i].union(after[i + 1]), scene_size),
            None => true,
        })
        .collect()
}

/// Whether instance `i` of `scene` is flat: every vertex on one plane, and not displaced.
pub fn is_flat(scene: &Scene, i: usize) -> bool {
    let inst = &scene.instances[i];
    shape(&scene.meshes[inst.mesh], inst.transform, f64::from(scene.displacement_reach(inst))).plane.is_some()
}

/// Whether a flat instance on `plane` can shadow nothing: the light strictly on one side,
/// and `others` (the rest of the scene's bounds) on that side or on the plane.
fn shadows_nothing(plane: Plane, light: &LightKind, others: Bounds, scene_size: f64) -> bool {
    let tolerance = FLAT * scene_size;
    let side = match *light {
        LightKind::Point { position } | LightKind::Spot { position, .. } => {
            let s = plane.n.dot(position.as_dvec3()) - plane.d;
            if s.abs() <= tolerance {
                return false; // the light in the plane: grazing, decide nothing
            }
            s.signum()
        }
        LightKind::Directional { direction } => {
            // `direction` is where the light travels; the light lies the other way.
            let s = -plane.n.dot(direction.as_dvec3());
            if s.abs() <= 1e-9 {
                return false;
            }
            s.signum()
        }
    };
    others.is_empty() || others.corners().iter().all(|c| side * (plane.n.dot(*c) - plane.d) >= -tolerance)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Light, LightShadow, MeshInstance};
    use glam::Vec3;

    fn quad(y: f32) -> Mesh {
        Mesh {
            name: "ground".into(),
            positions: vec![
                Vec3::new(-5.0, y, -5.0),
                Vec3::new(5.0, y, -5.0),
                Vec3::new(5.0, y, 5.0),
                Vec3::new(-5.0, y, 5.0),
            ],
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Mesh::default()
        }
    }

    fn cube_at(centre: Vec3) -> Mesh {
        let mut positions = Vec::new();
        for i in 0..8 {
            let corner = Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32) - 0.5;
            positions.push(centre + corner);
        }
        Mesh { name: "cube".into(), positions, indices: vec![0, 1, 3, 0, 3, 2, 4, 5, 7, 0, 4, 6], ..Mesh::default() }
    }

    fn scene(meshes: Vec<Mesh>, light: LightKind) -> Scene {
        let instances =
            (0..meshes.len()).map(|m| MeshInstance { mesh: m, material: 0, transform: Mat4::IDENTITY }).collect();
        let light = Light {
            name: "l".into(),
            kind: light,
            color: Vec3::ONE,
            intensity: 1.0,
            range: None,
            shadow: LightShadow::default(),
            attenuation: Default::default(),
        };
        Scene { meshes, instances, lights: vec![light], ..Scene::default() }
    }

    const ABOVE: LightKind = LightKind::Point { position: Vec3::new(0.0, 4.0, 0.0) };

    #[test]
    fn a_ground_under_everything_and_the_light_casts_nothing() {
        // The cube rests on the ground (its bottom at y = 0): touching the plane is allowed.
        let s = scene(vec![quad(0.0), cube_at(Vec3::new(0.0, 0.5, 0.0))], ABOVE);
        assert_eq!(casting_instances(&s, 0), [false, true]);
        let sun = LightKind::Directional { direction: Vec3::new(0.3, -1.0, 0.2) };
        assert_eq!(casting_instances(&scene(vec![quad(0.0), cube_at(Vec3::Y)], sun), 0), [false, true]);
    }

    #[test]
    fn a_plane_with_something_beyond_it_or_the_light_below_it_casts() {
        // Something under the ground: the ground can shadow it.
        let s = scene(vec![quad(0.0), cube_at(Vec3::new(0.0, -2.0, 0.0))], ABOVE);
        assert_eq!(casting_instances(&s, 0), [true, true]);
        // The light below, everything above: the ground shadows the cube.
        let below = LightKind::Point { position: Vec3::new(0.0, -4.0, 0.0) };
        assert_eq!(casting_instances(&scene(vec![quad(0.0), cube_at(Vec3::Y)], below), 0), [true, true]);
        // The light in the plane: undecided, so it casts.
        let grazing = LightKind::Point { position: Vec3::new(9.0, 0.0, 0.0) };
        assert_eq!(casting_instances(&scene(vec![quad(0.0), cube_at(Vec3::Y)], grazing), 0), [true, true]);
        let sideways = LightKind::Directional { direction: Vec3::X };
        assert_eq!(casting_instances(&scene(vec![quad(0.0), cube_at(Vec3::Y)], sideways), 0), [true, true]);
    }

    #[test]
    fn a_displaced_plane_casts_and_grows_the_bounds_of_the_others() {
        use crate::scene::material::{HeightDifference, HeightMap, HeightMode};
        use crate::scene::{Material, TextureRef};
        let displaced = |mode| Material {
            height: Some(HeightMap {
                texture: TextureRef::new(0, 0),
                scale: 0.5,
                mode,
                difference: HeightDifference::Forward,
            }),
            ..Material::default()
        };
        // The ground displaces: its bumps shadow one another, so it casts.
        let mut s = scene(vec![quad(0.0), cube_at(Vec3::new(0.0, 0.5, 0.0))], ABOVE);
        s.materials = vec![displaced(HeightMode::Displacement), Material::default()];
        assert_eq!(casting_instances(&s, 0), [true, true]);
        // Bump mapping alone leaves it flat.
        s.materials[0] = displaced(HeightMode::Bump);
        assert_eq!(casting_instances(&s, 0), [false, true]);
        // A flat ground under a displaced cube resting on it: the cube may reach 0.5 below
        // the ground, where the ground can shadow it.
        let mut s = scene(vec![quad(0.0), cube_at(Vec3::new(0.0, 0.5, 0.0))], ABOVE);
        s.instances[1].material = 1;
        s.materials = vec![Material::default(), displaced(HeightMode::Both)];
        assert_eq!(casting_instances(&s, 0), [true, true]);
    }

    #[test]
    fn meshes_that_are_not_flat_always_cast() {
        let s = scene(vec![cube_at(Vec3::ZERO), cube_at(Vec3::new(0.0, 3.0, 0.0))], ABOVE);
        assert_eq!(casting_instances(&s, 0), [true, true]);
        // A quad bent by a millimetre in ten metres is no longer flat.
        let mut bent = quad(0.0);
        bent.positions[2].y = 0.001;
        assert_eq!(casting_instances(&scene(vec![bent, cube_at(Vec3::Y)], ABOVE), 0), [true, true]);
    }
}
