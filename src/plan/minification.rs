//! Which textures the frame's camera ever minifies: only those get a mip chain. A texture
//! drawn at most one texel per pixel is sampled at level 0 whatever the filter (the mip level
//! is log2 of the footprint, clamped at 0), so its chain would cost memory and blits and
//! change nothing. No Vulkan in this file.
//!
//! The footprint is that of the hardware: perspective-correct UVs, u / w and 1 / w affine in
//! screen space, so at a point with uv and q = 1 / w the Jacobian d(uv)/d(pixel) is
//! (grad(uv q) - uv grad(q)) / q. Its longer column (the larger of |d/dx| and |d/dy|, what
//! trilinear filtering takes the level from; anisotropic filtering uses the shorter one, so
//! this is conservative) is measured at each vertex and at the centroid of every triangle
//! in view. A triangle that reaches behind the eye counts as minified, as does any texture
//! when the result would be unreliable (a degenerate camera).

use crate::projection::view_projection;
use crate::scene::{Camera, Material, Scene, TextureRef};
use crate::settings::{Settings, Tessellation};
use glam::{DMat3, DVec2, DVec3, DVec4};

/// Why a texture does or does not get a mip chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MipNeed {
    /// Its sampler (after --filter) never reads a level other than 0.
    SamplerWithoutMips,
    /// Its image is 1x1: there is no other level.
    SingleTexel,
    /// No instance in view samples it.
    Unseen,
    /// At most this many texels per pixel anywhere in view (<= 1).
    Magnified(f64),
    /// Over one texel per pixel somewhere: the chain is built.
    Minified,
    /// --force-all, or a camera that will move (the viewer): built regardless.
    Forced,
}

impl MipNeed {
    pub fn needs_chain(self) -> bool {
        matches!(self, MipNeed::Minified | MipNeed::Forced)
    }

    /// Why there is no chain, for `blinn plan`'s skipped effects.
    pub fn reason(self) -> String {
        match self {
            MipNeed::SamplerWithoutMips => "its sampler does not use mipmaps".into(),
            MipNeed::SingleTexel => "it is 1x1".into(),
            MipNeed::Unseen => "no instance in view samples it".into(),
            MipNeed::Magnified(rate) => {
                format!("it is never minified from this camera (at most {rate:.2} texels per pixel)")
            }
            MipNeed::Minified | MipNeed::Forced => "its chain is built".into(),
        }
    }
}

fn slots(m: &Material) -> impl Iterator<Item = &TextureRef> {
    [
        m.base_color_texture.as_ref(),
        m.normal_texture.as_ref(),
        m.occlusion_texture.as_ref(),
        m.emissive_texture.as_ref(),
        m.metal_rough.as_ref().and_then(|mr| mr.texture.as_ref()),
        m.height.as_ref().map(|h| &h.texture),
    ]
    .into_iter()
    .flatten()
}

/// The mip need of every texture of the scene, in order.
pub fn mip_needs(scene: &Scene, settings: &Settings, view: &super::view::FrameView) -> Vec<MipNeed> {
    let mut needs: Vec<MipNeed> = scene
        .textures
        .iter()
        .map(|t| {
            let sampler = super::textures::sampler_of(settings.filter, t.sampler);
            let image = &scene.images[t.image];
            if sampler.mipmap.is_none() {
                MipNeed::SamplerWithoutMips
            } else if image.width <= 1 && image.height <= 1 {
                MipNeed::SingleTexel
            } else if settings.derived.force_all || settings.derived.free_camera {
                MipNeed::Forced
            } else {
                MipNeed::Unseen
            }
        })
        .collect();
    let open = |n: &MipNeed| matches!(n, MipNeed::Unseen | MipNeed::Magnified(_));
    if !needs.iter().any(open) {
        return needs;
    }
    let view_proj = view_projection(&view.camera, view.aspect).as_dmat4();
    if !view_proj.is_finite() {
        for n in needs.iter_mut().filter(|n| open(n)) {
            *n = MipNeed::Minified;
        }
        return needs;
    }
    let screen = DVec2::new(f64::from(view.width), f64::from(view.height));
    for instance in &scene.instances {
        let material = &scene.materials[instance.material];
        let refs: Vec<&TextureRef> = slots(material).filter(|r| needs.get(r.texture).is_some_and(open)).collect();
        if refs.is_empty() {
            continue;
        }
        // A displaced surface moves by up to the reach and tilts its triangles by the height
        // map's slope, which this estimate of the flat triangles cannot bound: its textures
        // count as minified.
        let displaced = settings.tessellation != Tessellation::Off && scene.displacement_reach(instance) > 0.0;
        if displaced {
            for r in refs {
                needs[r.texture] = MipNeed::Minified;
            }
            continue;
        }
        let mesh = &scene.meshes[instance.mesh];
        let clip_of = |i: u32| -> DVec4 {
            let p = mesh.positions.get(i as usize).copied().unwrap_or_default().as_dvec3();
            view_proj * instance.transform.as_dmat4() * p.extend(1.0)
        };
        for tri in mesh.indices.chunks_exact(3) {
            let clip = [clip_of(tri[0]), clip_of(tri[1]), clip_of(tri[2])];
            let view = match triangle_view(&clip, screen) {
                TriangleView::Outside => continue,
                other => other,
            };
            for r in &refs {
                if !open(&needs[r.texture]) {
                    continue;
                }
                let rate = match view {
                    TriangleView::CrossesEye => f64::INFINITY,
                    TriangleView::OnScreen(pixels, q) => {
                        let image = &scene.images[scene.textures[r.texture].image];
                        let size = DVec2::new(f64::from(image.width), f64::from(image.height));
                        let uvs = mesh_uvs(mesh, tri, r).map(|uv| uv * size);
                        texels_per_pixel(pixels, q, uvs)
                    }
                    TriangleView::Outside => unreachable!("skipped above"),
                };
                // NaN counts as minified.
                needs[r.texture] = if rate.is_nan() || rate > 1.0 {
                    MipNeed::Minified
                } else {
                    match needs[r.texture] {
                        MipNeed::Magnified(m) => MipNeed::Magnified(m.max(rate)),
                        _ => MipNeed::Magnified(rate),
                    }
                };
            }
        }
    }
    needs
}

#[derive(Clone, Copy, Debug)]
enum TriangleView {
    Outside,
    CrossesEye,
    /// Pixel positions and q = 1 / w of the three vertices.
    OnScreen([DVec2; 3], [f64; 3]),
}

fn triangle_view(clip: &[DVec4; 3], screen: DVec2) -> TriangleView {
    // Entirely beyond one side of the view volume: not drawn.
    let outside = |f: &dyn Fn(&DVec4) -> bool| clip.iter().all(f);
    if outside(&|c| c.x > c.w)
        || outside(&|c| c.x < -c.w)
        || outside(&|c| c.y > c.w)
        || outside(&|c| c.y < -c.w)
        || outside(&|c| c.w <= 0.0)
    {
        return TriangleView::Outside;
    }
    if clip.iter().any(|c| c.w <= 1e-9) {
        return TriangleView::CrossesEye;
    }
    let pixel = |c: &DVec4| (DVec2::new(c.x, c.y) / c.w * 0.5 + 0.5) * screen;
    TriangleView::OnScreen([pixel(&clip[0]), pixel(&clip[1]), pixel(&clip[2])], clip.map(|c| 1.0 / c.w))
}

fn mesh_uvs(mesh: &crate::scene::Mesh, tri: &[u32], r: &TextureRef) -> [DVec2; 3] {
    let set = if r.texcoord == 1 { &mesh.uv1 } else { &mesh.uv0 };
    let transform: DMat3 = r.transform.as_dmat3();
    [tri[0], tri[1], tri[2]].map(|i| {
        let uv = set.get(i as usize).copied().unwrap_or_default().as_dvec2();
        (transform * DVec3::new(uv.x, uv.y, 1.0)).truncate()
    })
}

/// The largest footprint, in texels per pixel along x or y, at the vertices and the
/// centroid of a triangle with pixel positions `p`, q = 1 / w and texel coordinates `uv`.
fn texels_per_pixel(p: [DVec2; 3], q: [f64; 3], uv: [DVec2; 3]) -> f64 {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let det = e1.x * e2.y - e1.y * e2.x;
    if det.abs() < 1e-12 {
        return 0.0; // edge-on: covers no pixel
    }
    // The screen gradient of a quantity affine in screen space with values f at the vertices.
    let grad = |f: [f64; 3]| {
        let (d1, d2) = (f[1] - f[0], f[2] - f[0]);
        DVec2::new(d1 * e2.y - d2 * e1.y, d2 * e1.x - d1 * e2.x) / det
    };
    let grad_q = grad(q);
    let grad_uq = grad([uv[0].x * q[0], uv[1].x * q[1], uv[2].x * q[2]]);
    let grad_vq = grad([uv[0].y * q[0], uv[1].y * q[1], uv[2].y * q[2]]);
    let at = |uv: DVec2, q: f64| {
        // Rows: d(u)/d(x, y) and d(v)/d(x, y).
        let du = (grad_uq - uv.x * grad_q) / q;
        let dv = (grad_vq - uv.y * grad_q) / q;
        let along_x = DVec2::new(du.x, dv.x).length();
        let along_y = DVec2::new(du.y, dv.y).length();
        along_x.max(along_y)
    };
    let qc = (q[0] + q[1] + q[2]) / 3.0;
    let uvc = (uv[0] * q[0] + uv[1] * q[1] + uv[2] * q[2]) / 3.0 / qc;
    let mut rate = at(uvc, qc);
    for i in 0..3 {
        rate = rate.max(at(uv[i], q[i]));
    }
    rate
}

/// Whether a skybox seen by `camera` at `height` pixels is magnified at every pixel: each
/// pixel's footprint under one texel of the environment's level 0 (`face_size` texels a cube
/// face), so that the level is 0 everywhere and skybox.frag need not work it out. A view ray
/// turns by about 2 tan(yfov / 2) / height radians per pixel at the image's centre and by
/// less away from it (by cos^2 of its angle to the axis along the radius, by cos across
/// it); a level-0 texel spans about (pi / 2) / face_size radians (env_footprint_lod in
/// env_lookup.glsl). A quarter of a level is kept as margin for the shader's finite
/// differences. An orthographic camera's rays are parallel: magnified.
pub fn skybox_magnified(camera: &Camera, height: u32, face_size: f64) -> bool {
    if camera.orthographic.is_some() {
        return true;
    }
    let per_pixel = 2.0 * (0.5 * f64::from(camera.yfov_degrees).to_radians()).tan() / f64::from(height.max(1));
    let texel = std::f64::consts::FRAC_PI_2 / face_size.max(1.0);
    let level = (per_pixel / texel).log2();
    level.is_finite() && level <= -0.25
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A screen-aligned triangle whose texels are 4 pixels wide: 0.25 texels per pixel
    /// everywhere; the same triangle with its UVs scaled by 8 has 2.
    #[test]
    fn an_affine_triangle_has_one_footprint() {
        let p = [DVec2::new(0.0, 0.0), DVec2::new(40.0, 0.0), DVec2::new(0.0, 40.0)];
        let uv = [DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0), DVec2::new(0.0, 10.0)];
        let rate = texels_per_pixel(p, [1.0; 3], uv);
        assert!((rate - 0.25).abs() < 1e-12, "{rate}");
        let rate = texels_per_pixel(p, [1.0; 3], uv.map(|u| u * 8.0));
        assert!((rate - 2.0).abs() < 1e-12, "{rate}");
    }

    /// A texture magnified on a flat plane still gets its chain where the material displaces
    /// the plane with tessellation on: the tilted, moved triangles are not the ones measured.
    /// With tessellation off, or bump mapping alone, the estimate stands.
    #[test]
    fn a_displaced_surface_counts_as_minified() {
        use crate::scene::material::{HeightDifference, HeightMap, HeightMode};
        use crate::scene::texture::{ImageData, SamplerDesc, Texture};
        use crate::scene::{shapes, MeshInstance};
        use glam::{Mat4, Vec3};
        let settings = |tessellation| Settings { width: 640, height: 480, tessellation, ..Settings::default() };
        let height = HeightMap {
            texture: TextureRef::new(0, 0),
            scale: 0.1,
            mode: HeightMode::Bump,
            difference: HeightDifference::Forward,
        };
        // A 4x4 map on a 2x2 plane seen from straight above: texels far larger than pixels.
        let bumped = Scene {
            meshes: vec![shapes::ground_plane("plane", 2.0, 1)],
            materials: vec![Material { height: Some(height), ..Material::default() }],
            images: vec![ImageData::new("small", 4, 4, vec![128; 64])],
            textures: vec![Texture { name: "h".into(), image: 0, srgb: false, sampler: SamplerDesc::default() }],
            instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
            camera: Some(Camera::look_at(Vec3::new(0.0, 3.0, 0.01), Vec3::ZERO, 45.0, 0.1)),
            ..Scene::default()
        };
        let needs =
            |s: &Scene, t| mip_needs(s, &settings(t), &super::super::view::resolve(s, &settings(t)).unwrap())[0];
        assert!(matches!(needs(&bumped, Tessellation::Auto), MipNeed::Magnified(_)));
        let mut displaced = bumped.clone();
        displaced.materials[0].height.as_mut().unwrap().mode = HeightMode::Displacement;
        assert_eq!(needs(&displaced, Tessellation::Auto), MipNeed::Minified);
        assert!(matches!(needs(&displaced, Tessellation::Off), MipNeed::Magnified(_)));
    }

    /// Perspective: a vertex twice as far (q halved) sees its texels at half the size on
    /// screen, so the footprint there doubles; the centroid lies between.
    #[test]
    fn perspective_grows_the_footprint_with_distance() {
        let p = [DVec2::new(0.0, 0.0), DVec2::new(40.0, 0.0), DVec2::new(0.0, 40.0)];
        let uv = [DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0), DVec2::new(0.0, 10.0)];
        let flat = texels_per_pixel(p, [1.0; 3], uv);
        let tilted = texels_per_pixel(p, [1.0, 0.5, 1.0], uv);
        assert!(tilted > flat * 1.5, "{tilted} vs {flat}");
    }

    fn perspective(yfov_degrees: f32) -> Camera {
        Camera {
            eye: glam::Vec3::ZERO,
            target: -glam::Vec3::Z,
            up: glam::Vec3::Y,
            yfov_degrees,
            znear: 0.1,
            zfar: None,
            orthographic: None,
            aspect_ratio: None,
        }
    }

    /// The largest angle between the view rays of neighbouring pixels, over every pixel.
    fn largest_turn_per_pixel(yfov_degrees: f64, width: u32, height: u32) -> f64 {
        let half = (0.5 * yfov_degrees.to_radians()).tan();
        let aspect = f64::from(width) / f64::from(height);
        let ray = |x: f64, y: f64| {
            let ndc = DVec2::new(2.0 * x / f64::from(width) - 1.0, 1.0 - 2.0 * y / f64::from(height));
            DVec3::new(ndc.x * half * aspect, ndc.y * half, -1.0).normalize()
        };
        let mut largest: f64 = 0.0;
        for y in 0..height {
            for x in 0..width {
                let d = ray(f64::from(x) + 0.5, f64::from(y) + 0.5);
                let dx = ray(f64::from(x) + 1.5, f64::from(y) + 0.5);
                let dy = ray(f64::from(x) + 0.5, f64::from(y) + 1.5);
                largest = largest.max(d.angle_between(dx)).max(d.angle_between(dy));
            }
        }
        largest
    }

    #[test]
    fn the_skybox_footprint_is_largest_at_the_centre_as_the_bound_says() {
        for (fov, w, h) in [(45.0, 64, 48), (90.0, 40, 40), (120.0, 30, 60), (10.0, 50, 20)] {
            let bound = 2.0 * (0.5 * f64::to_radians(fov)).tan() / f64::from(h);
            let measured = largest_turn_per_pixel(fov, w, h);
            assert!(measured <= bound * 1.0001, "fov {fov}: {measured} > {bound}");
            assert!(measured >= bound * 0.95, "fov {fov}: the bound {bound} is loose ({measured})");
        }
    }

    #[test]
    fn a_skybox_is_magnified_only_when_every_pixel_is_under_a_level_0_texel() {
        // wgpu-skybox's view: 45 degrees at 768 pixels over a 256-texel face, level -2.6.
        assert!(skybox_magnified(&perspective(45.0), 768, 256.0));
        // 90 degrees at 64 pixels: level +1.4.
        assert!(!skybox_magnified(&perspective(90.0), 64, 256.0));
        // Within the quarter-level margin of 0: not magnified.
        let fov = 2.0 * (0.9 * std::f64::consts::FRAC_PI_2 / 256.0 * 384.0 / 2.0).atan();
        assert!(!skybox_magnified(&perspective(fov.to_degrees() as f32), 384, 256.0));
        let ortho = Camera { orthographic: Some(glam::Vec2::ONE), ..perspective(45.0) };
        assert!(skybox_magnified(&ortho, 8, 4096.0));
    }
}
