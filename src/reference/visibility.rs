//! Ground truth for shadows, in f64: is the segment from a surface point to a light blocked by
//! any of the scene's triangles? A bounding volume hierarchy over the world-space triangles
//! makes a query cost about log(triangles) instead of every triangle.
//!
//! Independent of the shadow maps it judges: it reads only the scene's plain geometry.

use super::raycast::intersect_triangle;
use crate::scene::Scene;
use glam::DVec3;

/// Triangles per leaf: below this a node is not split.
const LEAF_SIZE: usize = 4;

#[derive(Clone, Copy, Debug)]
struct Aabb {
    min: DVec3,
    max: DVec3,
}

impl Aabb {
    const EMPTY: Aabb = Aabb { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) };

    fn grow(self, p: DVec3) -> Aabb {
        Aabb { min: self.min.min(p), max: self.max.max(p) }
    }

    fn union(self, o: Aabb) -> Aabb {
        Aabb { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    /// Whether the ray origin + t dir meets the box for some t in [0, t_max] (slab test;
    /// `inv` is 1 / dir per component, infinite for zero components).
    fn hit(&self, origin: DVec3, inv: DVec3, t_max: f64) -> bool {
        let t0 = (self.min - origin) * inv;
        let t1 = (self.max - origin) * inv;
        // NaN (0 * inf, an origin on a slab of a flat box) must not reject: min/max ignore it.
        let near = t0.min(t1).max_element().max(0.0);
        let far = t0.max(t1).min_element().min(t_max);
        near <= far
    }
}

#[derive(Clone, Copy, Debug)]
enum Node {
    /// Triangles `first .. first + count` of the ordered list.
    Leaf { bounds: Aabb, first: usize, count: usize },
    /// Children at `left` and `right` in the node list.
    Inner { bounds: Aabb, left: usize, right: usize },
}

impl Node {
    fn bounds(&self) -> &Aabb {
        match self {
            Node::Leaf { bounds, .. } | Node::Inner { bounds, .. } => bounds,
        }
    }
}

/// The scene's triangles in world space, in a BVH.
pub struct TriangleBvh {
    triangles: Vec<[DVec3; 3]>,
    /// The scene instance each triangle came from (0 for triangles given directly).
    owners: Vec<usize>,
    nodes: Vec<Node>,
}

impl TriangleBvh {
    /// Every triangle of every instance that casts shadows, transformed to world space:
    /// blended (transparent) materials cast none, as in the shadow pass; triangles with a
    /// non-finite vertex are left out (the renderer drops them too).
    pub fn from_scene(scene: &Scene) -> TriangleBvh {
        let mut triangles = Vec::new();
        for (owner, inst) in scene.instances.iter().enumerate() {
            if scene.materials[inst.material].alpha_mode == crate::scene::material::AlphaMode::Blend {
                continue;
            }
            let mesh = &scene.meshes[inst.mesh];
            let m = inst.transform.as_dmat4();
            let world: Vec<DVec3> = mesh.positions.iter().map(|p| m.transform_point3(p.as_dvec3())).collect();
            for tri in mesh.indices.chunks_exact(3) {
                let t = [world[tri[0] as usize], world[tri[1] as usize], world[tri[2] as usize]];
                if t.iter().all(|v| v.is_finite()) {
                    triangles.push((t, owner));
                }
            }
        }
        TriangleBvh::with_owners(triangles)
    }

    pub fn new(triangles: Vec<[DVec3; 3]>) -> TriangleBvh {
        TriangleBvh::with_owners(triangles.into_iter().map(|t| (t, 0)).collect())
    }

    fn with_owners(mut tagged: Vec<([DVec3; 3], usize)>) -> TriangleBvh {
        let mut nodes = Vec::new();
        if !tagged.is_empty() {
            let n = tagged.len();
            build(&mut tagged, 0, n, &mut nodes);
        }
        let (triangles, owners) = tagged.into_iter().unzip();
        TriangleBvh { triangles, owners, nodes }
    }

    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Whether any triangle meets origin + t dir for t in (0, t_max).
    pub fn any_hit(&self, origin: DVec3, dir: DVec3, t_max: f64) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let inv = DVec3::ONE / dir;
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i];
            if !node.bounds().hit(origin, inv, t_max) {
                continue;
            }
            match *node {
                Node::Leaf { first, count, .. } => {
                    let blocked = self.triangles[first..first + count]
                        .iter()
                        .any(|&t| intersect_triangle(origin, dir, t).is_some_and(|h| h.t < t_max));
                    if blocked {
                        return true;
                    }
                }
                Node::Inner { left, right, .. } => {
                    stack.push(left);
                    stack.push(right);
                }
            }
        }
        false
    }

    /// The nearest triangle the ray origin + t dir meets at t > 0: (t, that triangle's unit
    /// geometric normal, either facing, and the instance it belongs to).
    pub fn closest_hit(&self, origin: DVec3, dir: DVec3) -> Option<(f64, DVec3, usize)> {
        if self.nodes.is_empty() {
            return None;
        }
        let inv = DVec3::ONE / dir;
        let mut best: Option<(f64, usize)> = None;
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i];
            let t_max = best.map_or(f64::INFINITY, |(t, _)| t);
            if !node.bounds().hit(origin, inv, t_max) {
                continue;
            }
            match *node {
                Node::Leaf { first, count, .. } => {
                    for k in first..first + count {
                        if let Some(h) = intersect_triangle(origin, dir, self.triangles[k]) {
                            if h.t < best.map_or(f64::INFINITY, |(t, _)| t) {
                                best = Some((h.t, k));
                            }
                        }
                    }
                }
                Node::Inner { left, right, .. } => {
                    stack.push(left);
                    stack.push(right);
                }
            }
        }
        best.map(|(t, k)| {
            let [a, b, c] = self.triangles[k];
            (t, (b - a).cross(c - a).normalize(), self.owners[k])
        })
    }

    /// Whether the segment from surface point `p` (geometric normal `n`, facing the light or
    /// not) to `light` is blocked. The start is moved off the surface by `offset` along the
    /// normal toward the light's side, and the end stops `offset` short of the light, so that
    /// neither the surface itself nor geometry touching the light counts.
    pub fn occluded(&self, p: DVec3, n: DVec3, light: DVec3, offset: f64) -> bool {
        let side = if n.dot(light - p) >= 0.0 { 1.0 } else { -1.0 };
        let start = p + n * (side * offset);
        let to_light = light - start;
        let dist = to_light.length();
        if dist.is_nan() || dist <= offset {
            return false;
        }
        self.any_hit(start, to_light / dist, dist - offset)
    }

    /// Whether the ray from `p` (moved off the surface as in `occluded`) toward a directional
    /// light, i.e. against the light's travel `direction`, meets anything.
    pub fn occluded_directional(&self, p: DVec3, n: DVec3, direction: DVec3, offset: f64) -> bool {
        let to_light = -direction.normalize();
        let side = if n.dot(to_light) >= 0.0 { 1.0 } else { -1.0 };
        self.any_hit(p + n * (side * offset), to_light, f64::INFINITY)
    }
}

/// Builds the subtree over triangles[first..end], splitting at the median of the centroids
/// along the longest axis of their bounds. Returns the node's index.
fn build(triangles: &mut [([DVec3; 3], usize)], first: usize, end: usize, nodes: &mut Vec<Node>) -> usize {
    let bounds = triangles[first..end].iter().flat_map(|(t, _)| t).fold(Aabb::EMPTY, |b, &p| b.grow(p));
    let index = nodes.len();
    if end - first <= LEAF_SIZE {
        nodes.push(Node::Leaf { bounds, first, count: end - first });
        return index;
    }
    let centroid = |(t, _): &([DVec3; 3], usize)| (t[0] + t[1] + t[2]) / 3.0;
    let extent = triangles[first..end].iter().fold(Aabb::EMPTY, |b, t| b.grow(centroid(t)));
    let size = extent.max - extent.min;
    let axis = if size.x >= size.y && size.x >= size.z {
        0
    } else if size.y >= size.z {
        1
    } else {
        2
    };
    let mid = (first + end) / 2;
    triangles[first..end].select_nth_unstable_by(mid - first, |a, b| centroid(a)[axis].total_cmp(&centroid(b)[axis]));
    // Reserve this node's slot, then fill it once the children's indices are known.
    nodes.push(Node::Leaf { bounds, first, count: 0 });
    let left = build(triangles, first, mid, nodes);
    let right = build(triangles, mid, end, nodes);
    let union = nodes[left].bounds().union(*nodes[right].bounds());
    nodes[index] = Node::Inner { bounds: union, left, right };
    index
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic generator for the random cases.
    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }

        fn point(&mut self, scale: f64) -> DVec3 {
            DVec3::new(self.next() - 0.5, self.next() - 0.5, self.next() - 0.5) * scale
        }
    }

    #[test]
    fn the_bvh_agrees_with_testing_every_triangle() {
        let mut rng = Lcg(7);
        let triangles: Vec<[DVec3; 3]> = (0..500)
            .map(|_| {
                let c = rng.point(10.0);
                [c + rng.point(3.0), c + rng.point(3.0), c + rng.point(3.0)]
            })
            .collect();
        let bvh = TriangleBvh::new(triangles.clone());
        let mut hits = 0;
        for _ in 0..2000 {
            let origin = rng.point(14.0);
            let dir = rng.point(1.0).normalize();
            let t_max = rng.next() * 20.0;
            let brute = triangles.iter().any(|&t| intersect_triangle(origin, dir, t).is_some_and(|h| h.t < t_max));
            assert_eq!(bvh.any_hit(origin, dir, t_max), brute, "origin {origin} dir {dir} t_max {t_max}");
            let nearest =
                triangles.iter().filter_map(|&t| intersect_triangle(origin, dir, t)).map(|h| h.t).reduce(f64::min);
            assert_eq!(bvh.closest_hit(origin, dir).map(|h| h.0), nearest, "origin {origin} dir {dir}");
            hits += usize::from(brute);
        }
        // Both outcomes occur, so the agreement means something.
        assert!(hits > 200 && hits < 1800, "{hits} hits of 2000");
    }

    /// A unit square at height 1 over the ground: points under it are shadowed from a light
    /// above, points beside it are not, and the ground does not shadow itself.
    #[test]
    fn a_square_shadows_the_ground_under_it() {
        let (a, b, c, d) = (
            DVec3::new(-0.5, 1.0, -0.5),
            DVec3::new(0.5, 1.0, -0.5),
            DVec3::new(0.5, 1.0, 0.5),
            DVec3::new(-0.5, 1.0, 0.5),
        );
        let ground = [DVec3::new(-5.0, 0.0, -5.0), DVec3::new(5.0, 0.0, -5.0), DVec3::new(0.0, 0.0, 5.0)];
        let bvh = TriangleBvh::new(vec![[a, b, c], [a, c, d], ground]);
        let light = DVec3::new(0.0, 3.0, 0.0);
        let up = DVec3::Y;
        assert!(bvh.occluded(DVec3::new(0.1, 0.0, 0.1), up, light, 1e-9));
        assert!(!bvh.occluded(DVec3::new(2.0, 0.0, 0.0), up, light, 1e-9));
        assert!(bvh.occluded_directional(DVec3::ZERO, up, DVec3::NEG_Y, 1e-9));
        assert!(!bvh.occluded_directional(DVec3::new(0.7, 0.0, 0.0), up, DVec3::NEG_Y, 1e-9));
        // Grazing: a light just above the horizon sees the point beside the square.
        assert!(!bvh.occluded_directional(DVec3::new(2.0, 0.0, 0.0), up, DVec3::new(-1.0, -1e-3, 0.0), 1e-9));
        // A light inside the square's plane region below it, i.e. between square and ground.
        assert!(!bvh.occluded(DVec3::new(0.1, 0.0, 0.1), up, DVec3::new(0.0, 0.5, 0.0), 1e-9));
        assert!(!TriangleBvh::new(Vec::new()).any_hit(DVec3::ZERO, DVec3::X, 1.0));
        // The nearest hit from above is the square, with its normal.
        let (t, n, _) = bvh.closest_hit(DVec3::new(0.1, 3.0, 0.1), DVec3::NEG_Y).unwrap();
        assert!((t - 2.0).abs() < 1e-12 && (n.abs() - DVec3::Y).length() < 1e-12, "{t} {n}");
    }
}
