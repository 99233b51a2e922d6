//! The f64 shadow factor of every pixel for one light, the ground truth of the shadow maps:
//! 1 where the light reaches the surface the pixel's centre ray hits, 0 where any triangle
//! blocks it. Only visibility: a surface turned away from the light is lit by nothing
//! anyway (n.l <= 0), so its factor says only whether the light's position is blocked.

use super::raycast::pixel_ray;
use super::visibility::TriangleBvh;
use crate::error::{Error, Result};
use crate::scene::{Camera, LightKind, Scene};
use crate::shadow::views::basis;
use glam::{DVec2, DVec3};

/// What the reference knows about one pixel: the shadow factor at the surface its centre ray
/// hits, and which scene instance that surface belongs to (to find where casters touch
/// receivers).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferencePixel {
    pub factor: f64,
    pub instance: usize,
    /// Whether the light reaches the surface at all: the side the camera sees faces the
    /// light, and the point is inside a spot light's outer cone and within a light's range.
    /// Where it does not, the shadow factor multiplies nothing, and comparisons skip it.
    pub reached: bool,
}

/// The light as the reference sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Emitter {
    /// A point (or, for a directional light, one direction): hard shadows, factor 0 or 1.
    Point,
    /// An extended light, for soft shadows: a disk of this radius facing the surface point
    /// (point and spot lights), or for a directional light a cone of directions whose
    /// half-angle has this tangent. The factor is the visible fraction of `samples` x
    /// `samples` stratified points on it.
    Area { size: f64, samples: u32 },
}

/// Per pixel, row-major from the top-left: `Some` where the centre ray hits the scene,
/// `None` for the background. Perspective cameras only (the rays are built from the field
/// of view).
pub fn shadow_factors(
    scene: &Scene,
    bvh: &TriangleBvh,
    camera: &Camera,
    width: u32,
    height: u32,
    light: usize,
) -> Result<Vec<Option<ReferencePixel>>> {
    shadow_factors_of(scene, bvh, camera, (width, height), light, Emitter::Point)
}

/// As shadow_factors, for any emitter.
pub fn shadow_factors_of(
    scene: &Scene,
    bvh: &TriangleBvh,
    camera: &Camera,
    (width, height): (u32, u32),
    light: usize,
    emitter: Emitter,
) -> Result<Vec<Option<ReferencePixel>>> {
    if camera.orthographic.is_some() {
        return Err(Error::Unsupported("the shadow-factor reference needs a perspective camera".into()));
    }
    let light = scene.lights.get(light).ok_or_else(|| {
        Error::Usage(format!("light {light} does not exist: the scene has {} light(s)", scene.lights.len()))
    })?;
    // Surfaces are left by a millionth of the scene's size: far above f64 rounding, far below
    // any feature a shadow map can resolve.
    let offset = scene.bounds().map_or(1e-6, |(lo, hi)| 1e-6 * f64::from((hi - lo).length()).max(1e-3));
    let mut out = Vec::with_capacity((width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            let (origin, dir) = pixel_ray(camera, width, height, x, y);
            out.push(bvh.closest_hit(origin, dir).map(|(t, n, instance)| {
                let p = origin + dir * t;
                let blocked = |shift: DVec2| match light.kind {
                    LightKind::Directional { direction } => {
                        // Toward the light is -direction; the cone is around it.
                        let d = direction.as_dvec3().normalize();
                        let (right, down) = basis(d);
                        bvh.occluded_directional(p, n, (d + right * shift.x + down * shift.y).normalize(), offset)
                    }
                    LightKind::Point { position } | LightKind::Spot { position, .. } => {
                        let c = position.as_dvec3();
                        let (right, down) = basis((c - p).normalize_or(DVec3::Y));
                        bvh.occluded(p, n, c + right * shift.x + down * shift.y, offset)
                    }
                };
                let factor = match emitter {
                    Emitter::Point => f64::from(u8::from(!blocked(DVec2::ZERO))),
                    Emitter::Area { size, samples } => {
                        let k = samples.max(1);
                        let mut visible = 0u32;
                        for j in 0..k {
                            for i in 0..k {
                                let u = (f64::from(i) + 0.5) / f64::from(k);
                                let v = (f64::from(j) + 0.5) / f64::from(k);
                                visible += u32::from(!blocked(concentric_disk(u, v) * size));
                            }
                        }
                        f64::from(visible) / f64::from(k * k)
                    }
                };
                ReferencePixel { factor, instance, reached: reaches(&light.kind, light.range, p, n, dir) }
            }));
        }
    }
    Ok(out)
}

/// Whether a light of this kind and range reaches surface point p, whose geometric normal is
/// n, on the side seen along the camera ray `view`.
fn reaches(kind: &LightKind, range: Option<f32>, p: DVec3, n: DVec3, view: DVec3) -> bool {
    let facing_camera = if n.dot(view) > 0.0 { -n } else { n };
    let to_light = match *kind {
        LightKind::Directional { direction } => -direction.as_dvec3().normalize(),
        LightKind::Point { position } | LightKind::Spot { position, .. } => position.as_dvec3() - p,
    };
    let in_cone = match *kind {
        LightKind::Spot { direction, outer_cone, .. } => {
            (-to_light).normalize_or_zero().dot(direction.as_dvec3().normalize()) > f64::from(outer_cone).cos()
        }
        _ => true,
    };
    let in_range = match (kind, range) {
        (LightKind::Directional { .. }, _) | (_, None) => true,
        (_, Some(r)) => to_light.length() < f64::from(r),
    };
    facing_camera.dot(to_light) > 0.0 && in_cone && in_range
}

/// Shirley and Chiu's concentric map from the unit square to the unit disk: equal areas
/// to equal areas, so stratified square samples stay stratified on the disk.
pub(crate) fn concentric_disk(u: f64, v: f64) -> DVec2 {
    let (a, b) = (2.0 * u - 1.0, 2.0 * v - 1.0);
    if a == 0.0 && b == 0.0 {
        return DVec2::ZERO;
    }
    let (r, phi) = if a.abs() > b.abs() {
        (a, std::f64::consts::FRAC_PI_4 * (b / a))
    } else {
        (b, std::f64::consts::FRAC_PI_2 - std::f64::consts::FRAC_PI_4 * (a / b))
    };
    DVec2::new(r * phi.cos(), r * phi.sin())
}

#[cfg(test)]
mod tests {
    /// builtin:shadows has what issue 5 asks of it: a directional, a spot and a point light,
    /// one light within 5 degrees of the horizon, a pole standing on the ground, and shadows
    /// (by the f64 reference) from the sun on the ground in view.
    #[test]
    fn the_shadows_scene_has_every_light_kind_a_grazing_light_and_real_shadows() {
        use crate::reference::visibility::TriangleBvh;
        use crate::scene::builtin::shadows_scene;
        use crate::scene::LightKind;
        use glam::Vec3;
        let scene = shadows_scene();
        let kinds = |f: fn(&LightKind) -> bool| scene.lights.iter().filter(|l| f(&l.kind)).count();
        assert!(kinds(|k| matches!(k, LightKind::Directional { .. })) >= 1);
        assert!(kinds(|k| matches!(k, LightKind::Spot { .. })) >= 1);
        assert!(kinds(|k| matches!(k, LightKind::Point { .. })) >= 1);
        let grazing = scene.lights.iter().any(|l| match l.kind {
            LightKind::Directional { direction } => direction.normalize().y.abs() < 5f32.to_radians().sin(),
            _ => false,
        });
        assert!(grazing, "no light within 5 degrees of the horizon");
        // The pole (the tallest instance) touches the ground.
        let pole = scene.instances.iter().max_by(|a, b| a.transform.y_axis.y.total_cmp(&b.transform.y_axis.y)).unwrap();
        let foot = pole.transform.transform_point3(Vec3::new(0.0, -1.0, 0.0));
        assert!(foot.y.abs() < 1e-6, "the pole's foot is at {foot}");
        let bvh = TriangleBvh::from_scene(&scene);
        let factors = shadow_factors(&scene, &bvh, &scene.camera.unwrap(), 64, 36, 0).unwrap();
        let shadowed = factors.iter().filter(|f| f.is_some_and(|p| p.factor == 0.0)).count();
        assert!(shadowed > 20, "only {shadowed} of 2304 pixels are in the sun's shadow (45 when written)");
    }

    use super::*;
    use crate::scene::{Light, LightShadow, Material, Mesh, MeshInstance};
    use glam::{Mat4, Vec3};

    fn quad(corners: [Vec3; 4]) -> Mesh {
        Mesh {
            name: "quad".into(),
            positions: corners.to_vec(),
            normals: vec![Vec3::Y; 4],
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Mesh::default()
        }
    }

    /// A unit square at height 1 over a ground plane, the light travelling along (1, -1, 0):
    /// a ground point g is shadowed exactly when g + (-1, 1, 0) (where the way back to the
    /// light crosses height 1) lies in the square. Checked pixel by pixel, analytically.
    #[test]
    fn the_shadow_of_a_square_falls_where_geometry_says() {
        let ground = quad([
            Vec3::new(-4.0, 0.0, -4.0),
            Vec3::new(-4.0, 0.0, 4.0),
            Vec3::new(4.0, 0.0, 4.0),
            Vec3::new(4.0, 0.0, -4.0),
        ]);
        let square = quad([
            Vec3::new(-0.5, 1.0, -0.5),
            Vec3::new(-0.5, 1.0, 0.5),
            Vec3::new(0.5, 1.0, 0.5),
            Vec3::new(0.5, 1.0, -0.5),
        ]);
        let direction = Vec3::new(1.0, -1.0, 0.0).normalize();
        let scene = Scene {
            name: "square over ground".into(),
            meshes: vec![ground, square],
            materials: vec![Material::blinn_phong("m", Vec3::ZERO, Vec3::ONE, Vec3::ZERO, 1.0)],
            instances: vec![
                MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY },
                MeshInstance { mesh: 1, material: 0, transform: Mat4::IDENTITY },
            ],
            lights: vec![Light {
                name: "sun".into(),
                kind: LightKind::Directional { direction },
                color: Vec3::ONE,
                intensity: 1.0,
                range: None,
                shadow: LightShadow::default(),
                attenuation: Default::default(),
            }],
            ..Scene::default()
        };
        let camera = Camera::look_at(Vec3::new(0.3, 5.0, 3.0), Vec3::new(0.5, 0.0, 0.0), 50.0, 0.1);
        let bvh = TriangleBvh::from_scene(&scene);
        let (w, h) = (96, 72);
        let factors = shadow_factors(&scene, &bvh, &camera, w, h, 0).unwrap();
        let (mut shadowed, mut wrong, mut margin) = (0, 0, 0);
        for y in 0..h {
            for x in 0..w {
                let (o, d) = pixel_ray(&camera, w, h, x, y);
                let factor = factors[(y * w + x) as usize].map(|p| p.factor);
                // Which surface the ray meets first: the square (t at height 1) or the ground.
                let t_square = (1.0 - o.y) / d.y;
                let on_square = {
                    let p = o + d * t_square;
                    p.x.abs() <= 0.5 && p.z.abs() <= 0.5
                };
                let g = o + d * (-o.y / d.y);
                let want = if on_square {
                    Some(1.0)
                } else if g.x.abs() > 4.0 || g.z.abs() > 4.0 || d.y >= 0.0 {
                    None // past the ground: background
                } else {
                    let back = g + DVec3::new(-1.0, 1.0, 0.0);
                    // Pixels whose back-projection is within 1e-6 of the square's edge could
                    // go either way in floating point.
                    if (back.x.abs() - 0.5).abs() < 1e-6 || (back.z.abs() - 0.5).abs() < 1e-6 {
                        margin += 1;
                        continue;
                    }
                    Some(if back.x.abs() <= 0.5 && back.z.abs() <= 0.5 { 0.0 } else { 1.0 })
                };
                shadowed += usize::from(want == Some(0.0));
                wrong += usize::from(factor != want);
            }
        }
        assert_eq!(wrong, 0, "{wrong} pixels wrong, {shadowed} shadowed, {margin} on the edge");
        assert!(shadowed > 100, "the test sees only {shadowed} shadowed pixels");
        assert!(shadow_factors(&scene, &bvh, &camera, 4, 4, 1).is_err());
    }

    /// The concentric map keeps stratified samples inside the disk, covering it evenly: the
    /// 16x16 cell centres have mean 0 and a mean squared radius of 1/2 (a uniform disk's),
    /// within the grid's discretisation.
    #[test]
    fn concentric_samples_cover_the_disk_evenly() {
        let k = 16;
        let points: Vec<DVec2> = (0..k * k)
            .map(|c| concentric_disk((f64::from(c % k) + 0.5) / f64::from(k), (f64::from(c / k) + 0.5) / f64::from(k)))
            .collect();
        assert!(points.iter().all(|p| p.length() <= 1.0 + 1e-12));
        let mean = points.iter().copied().sum::<DVec2>() / points.len() as f64;
        let r2 = points.iter().map(|p| p.length_squared()).sum::<f64>() / points.len() as f64;
        assert!(mean.length() < 1e-9 && (r2 - 0.5).abs() < 0.01, "{mean} {r2}");
    }
}
