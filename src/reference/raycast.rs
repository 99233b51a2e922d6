//! Camera rays and analytic ray-sphere intersection in f64, for comparing renders of
//! builtin:sphere with exact geometry.

use crate::scene::Camera;
use glam::DVec3;

/// The ray through the centre of pixel (x, y) of a `width` x `height` image (y down), built
/// from the camera's field of view directly rather than from the renderer's matrices.
pub fn pixel_ray(camera: &Camera, width: u32, height: u32, x: u32, y: u32) -> (DVec3, DVec3) {
    image_ray(camera, width, height, f64::from(x) + 0.5, f64::from(y) + 0.5)
}

/// The ray through image position (x, y), in pixels from the top-left corner.
pub fn image_ray(camera: &Camera, width: u32, height: u32, x: f64, y: f64) -> (DVec3, DVec3) {
    let eye = camera.eye.as_dvec3();
    let forward = (camera.target.as_dvec3() - eye).normalize();
    let right = forward.cross(camera.up.as_dvec3()).normalize();
    let up = right.cross(forward);
    let tan_half = (f64::from(camera.yfov_degrees).to_radians() * 0.5).tan();
    let aspect = f64::from(width) / f64::from(height);
    let ndc_x = x / f64::from(width) * 2.0 - 1.0;
    let ndc_y = 1.0 - y / f64::from(height) * 2.0;
    let dir = forward + right * (ndc_x * tan_half * aspect) + up * (ndc_y * tan_half);
    (eye, dir.normalize())
}

/// Nearest hit of the ray with the sphere (centre, radius) at t > 0, if any.
pub fn intersect_sphere(origin: DVec3, dir: DVec3, center: DVec3, radius: f64) -> Option<f64> {
    let oc = origin - center;
    let b = oc.dot(dir);
    let c = oc.length_squared() - radius * radius;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let sq = disc.sqrt();
    // The numerically stable root: avoid subtracting nearly equal numbers.
    let q = if b > 0.0 { -b - sq } else { -b + sq };
    let (t0, t1) = if q != 0.0 { (c / q, q) } else { (0.0, 0.0) };
    let (near, far) = if t0 < t1 { (t0, t1) } else { (t1, t0) };
    if near > 0.0 {
        Some(near)
    } else if far > 0.0 {
        Some(far)
    } else {
        None
    }
}

/// Where a ray meets a triangle: distance t along the ray and the barycentric weights of the
/// three vertices at the hit point.
#[derive(Clone, Copy, Debug)]
pub struct TriangleHit {
    pub t: f64,
    pub barycentric: [f64; 3],
}

/// Ray-triangle intersection (Moller-Trumbore), either facing; `None` for a miss, a hit
/// behind the origin, or a ray parallel to the triangle's plane. The weights are those of
/// the 3D hit point, so they are the perspective-correct interpolation weights of a render.
pub fn intersect_triangle(origin: DVec3, dir: DVec3, [a, b, c]: [DVec3; 3]) -> Option<TriangleHit> {
    let e1 = b - a;
    let e2 = c - a;
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let s = origin - a;
    let u = s.dot(p) * inv;
    let q = s.cross(e1);
    let v = dir.dot(q) * inv;
    let t = e2.dot(q) * inv;
    if u < 0.0 || v < 0.0 || u + v > 1.0 || t <= 0.0 {
        return None;
    }
    Some(TriangleHit { t, barycentric: [1.0 - u - v, u, v] })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn centre_pixel_ray_hits_the_front_of_the_sphere() {
        let camera = Camera::look_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, 40.0, 0.1);
        let (o, d) = pixel_ray(&camera, 101, 101, 50, 50);
        let t = intersect_sphere(o, d, DVec3::ZERO, 1.0).unwrap();
        assert!((t - 2.0).abs() < 1e-12);
        // The top row is world-up.
        let (_, top) = pixel_ray(&camera, 101, 101, 50, 0);
        assert!(top.y > 0.0);
    }

    #[test]
    fn far_away_sphere_is_stable() {
        let o = DVec3::new(0.0, 0.0, 1e7);
        let t = intersect_sphere(o, -DVec3::Z, DVec3::ZERO, 1.0).unwrap();
        assert!((t - (1e7 - 1.0)).abs() < 1e-6);
        assert!(intersect_sphere(o, DVec3::Z, DVec3::ZERO, 1.0).is_none());
    }

    #[test]
    fn triangle_hit_weights_reproduce_the_hit_point() {
        let tri = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(2.0, -1.0, 0.5), DVec3::new(0.0, 1.5, -0.5)];
        let origin = DVec3::new(0.1, 0.2, 4.0);
        let dir = (DVec3::new(0.2, 0.1, 0.0) - origin).normalize();
        let hit = intersect_triangle(origin, dir, tri).unwrap();
        let [w0, w1, w2] = hit.barycentric;
        let from_weights = tri[0] * w0 + tri[1] * w1 + tri[2] * w2;
        assert!((from_weights - (origin + dir * hit.t)).length() < 1e-12);
        assert!(intersect_triangle(origin, -dir, tri).is_none(), "hit behind the origin");
        assert!(intersect_triangle(DVec3::new(5.0, 0.0, 4.0), DVec3::NEG_Z, tri).is_none(), "miss");
    }
}
