//! Displacement mapping by tessellation against the f64 displaced surface: a coarse sphere
//! displaced by an analytic field, seen face-on, covers the pixels that a fine f64 mesh of
//! the displaced surface covers (ray-cast through reference::visibility's BVH), the more so
//! the higher the tessellation level; it has no cracks; bump mapping alone keeps the round
//! outline; and only displaced materials get a tessellated pipeline. On blinn study
//! surface's sphere, displaced geometry casts the f64 displaced surface's shadow.

mod common;

use blinn::plan::{DeviceLimits, FramePlan};
use blinn::reference::displaced::DisplacedSphere;
use blinn::reference::visibility::TriangleBvh;
use blinn::scene::material::{HeightDifference, HeightMap, HeightMode};
use blinn::scene::texture::{ImageData, SamplerDesc, Texture, TextureRef};
use blinn::scene::{shapes, Camera, Material, MeshInstance, Scene};
use blinn::settings::{Settings, Shading, ShadowFilter, Tessellation};
use glam::{DVec3, Mat4, Vec2, Vec3};

/// builtin:bumps's field (periodic in u, flat at the poles) and the scale.
fn field(u: f64, v: f64) -> f64 {
    blinn::scene::bumps::bumps_height(u, v)
}
const C: f64 = 0.15;
const SIZE: u32 = 128;
/// Half the orthographic view's side, in world units.
const HALF: f64 = 1.4;

fn height_image(side: u32) -> ImageData {
    let rgba8 = (0..side * side)
        .flat_map(|i| {
            let (u, v) = ((f64::from(i % side) + 0.5) / f64::from(side), (f64::from(i / side) + 0.5) / f64::from(side));
            let h = (field(u, v) * 255.0).round() as u8;
            [h, h, h, 255]
        })
        .collect();
    ImageData::new("height", side, side, rgba8)
}

/// A coarse (32 x 16) unit sphere whose material displaces by the field, seen face-on from +Z
/// (the UV seam down the middle), orthographic.
fn sphere(mode: HeightMode) -> Scene {
    let height =
        HeightMap { texture: TextureRef::new(0, 0), scale: C as f32, mode, difference: HeightDifference::Forward };
    let material = Material {
        height: Some(height),
        ..Material::blinn_phong("displaced", Vec3::splat(0.1), Vec3::splat(0.7), Vec3::splat(0.2), 32.0)
    };
    let mut camera = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 45.0, 0.1);
    camera.orthographic = Some(Vec2::splat(HALF as f32));
    Scene {
        name: "displaced sphere".into(),
        meshes: vec![shapes::uv_sphere("sphere", 32, 16)],
        materials: vec![material],
        images: vec![height_image(512)],
        textures: vec![Texture { name: "height".into(), image: 0, srgb: false, sampler: SamplerDesc::default() }],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
        camera: Some(camera),
        ..Scene::default()
    }
}

/// The f64 displaced surface as a fine mesh: the unit sphere at 512 x 256, each point moved
/// along its normal by c h(u, v) (reference::displaced).
fn reference_bvh() -> TriangleBvh {
    let exact = DisplacedSphere { centre: DVec3::ZERO, radius: 1.0, c: C, field };
    TriangleBvh::new(exact.triangles(512, 256))
}

/// Which pixels the f64 surface covers: each pixel centre's ray along -Z.
fn reference_coverage(bvh: &TriangleBvh) -> Vec<bool> {
    (0..SIZE * SIZE)
        .map(|i| {
            let (x, y) = (i % SIZE, i / SIZE);
            let wx = ((f64::from(x) + 0.5) / f64::from(SIZE) * 2.0 - 1.0) * HALF;
            let wy = (1.0 - (f64::from(y) + 0.5) / f64::from(SIZE) * 2.0) * HALF;
            bvh.any_hit(DVec3::new(wx, wy, 5.0), DVec3::NEG_Z, 10.0)
        })
        .collect()
}

fn coverage(scene: &Scene, tessellation: Tessellation) -> Vec<bool> {
    let settings =
        Settings { width: SIZE, height: SIZE, tessellation, shadows: ShadowFilter::Off, ..Settings::default() };
    let frame = common::render(scene, &settings);
    frame.rgba.chunks_exact(4).map(|p| p[3] > 0.5).collect()
}

fn differing(a: &[bool], b: &[bool]) -> usize {
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

/// The silhouette converges to the f64 displaced surface's as the level rises: the pixels
/// whose coverage differs, printed (measured on llvmpipe in docs/surface.md), fall from level
/// 1 to 2 to 4 and stay there at 8 and 16 (the rest is the 32 x 16 base mesh's facets and
/// the pixel grid), and auto (edges about 8 pixels) is within 2% of the outline's pixels.
/// Bump mapping alone keeps the round outline and misses far more.
#[test]
fn displaced_silhouettes_converge_to_the_f64_surface() {
    let truth = reference_coverage(&reference_bvh());
    let outline = truth.iter().filter(|&&c| c).count();
    let displaced = sphere(HeightMode::Displacement);
    let misses: Vec<(String, usize)> = [1, 2, 4, 8, 16]
        .map(Tessellation::Level)
        .into_iter()
        .chain([Tessellation::Auto])
        .map(|t| (t.to_string(), differing(&coverage(&displaced, t), &truth)))
        .collect();
    let bumped = differing(&coverage(&sphere(HeightMode::Bump), Tessellation::Auto), &truth);
    println!("{outline} pixels covered by the f64 surface; differing: {misses:?}; bump only {bumped}");
    let miss = |i: usize| misses[i].1;
    assert!(miss(0) > miss(1) && miss(1) > miss(2), "the silhouette must converge as the level rises: {misses:?}");
    assert!(miss(3) <= miss(2) + 5 && miss(4) <= miss(2) + 5, "and stay converged: {misses:?}");
    assert!(miss(5) * 50 < outline, "auto: {} of {outline} pixels differ", miss(5));
    assert!(bumped > 3 * miss(5), "bump mapping keeps the round outline: {bumped} against {}", miss(5));
}

/// No cracks: every pixel well inside the f64 outline (its 7 x 7 neighbourhood all covered
/// there, a margin wider than the coarse mesh's own error at the outline) is covered by the
/// displaced mesh, across the UV seam and at the poles, at every level.
#[test]
fn displaced_meshes_are_watertight() {
    let truth = reference_coverage(&reference_bvh());
    let inside = |i: usize| {
        let (x, y) = ((i as u32 % SIZE) as i64, (i as u32 / SIZE) as i64);
        (-3..=3).all(|dy| {
            (-3..=3).all(|dx| {
                let (px, py) = (x + dx, y + dy);
                px >= 0
                    && py >= 0
                    && px < i64::from(SIZE)
                    && py < i64::from(SIZE)
                    && truth[(py * i64::from(SIZE) + px) as usize]
            })
        })
    };
    let displaced = sphere(HeightMode::Displacement);
    for t in [Tessellation::Level(3), Tessellation::Level(7), Tessellation::Level(16), Tessellation::Auto] {
        let covered = coverage(&displaced, t);
        let holes = (0..truth.len()).filter(|&i| inside(i) && !covered[i]).count();
        assert_eq!(holes, 0, "--tessellation {t}: {holes} pixels inside the surface show the background");
    }
}

/// Only displaced materials get a tessellated pipeline, and only under Phong shading with
/// tessellation on; a level above the device's maximum is clamped with a warning (the
/// pipeline's level constant is clamped the same way; rendering at llvmpipe's maximum, 64,
/// takes minutes, so it is not rendered here), and a device without tessellation shaders
/// draws the material flat, saying so.
#[test]
fn tessellation_is_planned_only_where_a_material_displaces() {
    let plan = |scene: &Scene, shading: Shading, tessellation: Tessellation, limits: &DeviceLimits| {
        let settings = Settings { shading, tessellation, ..Settings::default() };
        FramePlan::build(scene, &settings, limits).unwrap()
    };
    let tessellated = |p: &FramePlan| p.variants.iter().any(|v| v.features.displaced);
    let all = DeviceLimits::UNLIMITED;
    let displaced = sphere(HeightMode::Displacement);
    assert!(tessellated(&plan(&displaced, Shading::Phong, Tessellation::Auto, &all)));
    assert!(!tessellated(&plan(&displaced, Shading::Phong, Tessellation::Off, &all)));
    assert!(!tessellated(&plan(&displaced, Shading::Gouraud, Tessellation::Auto, &all)));
    assert!(!tessellated(&plan(&sphere(HeightMode::Bump), Shading::Phong, Tessellation::Auto, &all)));
    // With a shadow-casting light, the shadow pass gets its own tessellated pipeline, named in
    // the plan with its reason, and reads the height maps; without displacement it has none.
    let shadow_pipelines = |scene: &Scene, tessellation: Tessellation| {
        let settings = Settings { tessellation, ..Settings::default() };
        let p = FramePlan::build(scene, &settings, &all).unwrap();
        let names: Vec<String> = blinn::plan::report::pipelines(&p)
            .into_iter()
            .filter(|pipeline| pipeline.pass == "shadow")
            .map(|pipeline| pipeline.name)
            .collect();
        let shadow_reads: Vec<String> =
            p.passes.iter().filter(|q| q.reason.contains("casts shadows")).flat_map(|q| q.reads()).collect();
        (names, shadow_reads)
    };
    let lit = |mode| {
        blinn::study::surface::scene(
            match mode {
                HeightMode::Bump => blinn::study::surface::Technique::Bump,
                _ => blinn::study::surface::Technique::Displacement(Tessellation::Auto),
            },
            true,
        )
    };
    let (names, reads) = shadow_pipelines(&lit(HeightMode::Displacement), Tessellation::Auto);
    assert_eq!(names, ["shadow depth", "shadow depth [displaced (tessellated)]"]);
    assert!(reads.contains(&"textures".to_string()), "{reads:?}");
    let (names, reads) = shadow_pipelines(&lit(HeightMode::Displacement), Tessellation::Off);
    assert_eq!(names, ["shadow depth"]);
    assert!(!reads.contains(&"textures".to_string()), "{reads:?}");
    let (names, _) = shadow_pipelines(&lit(HeightMode::Bump), Tessellation::Auto);
    assert_eq!(names, ["shadow depth"]);
    let clamped = plan(&displaced, Shading::Phong, Tessellation::Level(500), &all);
    assert!(
        clamped.warnings.iter().any(|w| w.contains("--tessellation 500") && w.contains("64")),
        "{:?}",
        clamped.warnings
    );
    // On the test's device the maximum is its own (15 on llvmpipe, see gpu::context).
    let ctx = common::validated_context();
    let device = blinn::renderer::device_limits(&ctx);
    let on_device = plan(&displaced, Shading::Phong, Tessellation::Level(500), &device);
    let said = format!("up to level {}", device.max_tessellation_level);
    assert!(on_device.warnings.iter().any(|w| w.contains(&said)), "{:?}", on_device.warnings);
    common::assert_validation_clean(ctx);
    let none = DeviceLimits { max_tessellation_level: 0, ..all };
    let flat = plan(&displaced, Shading::Phong, Tessellation::Auto, &none);
    assert!(!tessellated(&flat) && flat.warnings.iter().any(|w| w.contains("no tessellation")), "{:?}", flat.warnings);
}

/// A displaced plane seen at 89.9 degrees from its normal, at every level: finite pixels and
/// no validation message (common::render checks both), with something drawn.
#[test]
fn a_displaced_plane_at_89_9_degrees_stays_finite() {
    let mut scene = sphere(HeightMode::Displacement);
    scene.meshes = vec![shapes::ground_plane("plane", 2.0, 8)];
    let angle = 89.9f32.to_radians();
    let eye = Vec3::new(0.0, 3.0 * angle.cos(), 3.0 * angle.sin());
    scene.camera = Some(Camera::look_at(eye, Vec3::ZERO, 45.0, 0.01));
    for t in [Tessellation::Level(1), Tessellation::Level(8), Tessellation::Auto] {
        let covered = coverage(&scene, t);
        assert!(covered.iter().any(|&c| c), "--tessellation {t}: the plane seen edge-on draws nothing");
    }
}

/// Where normals split (a cube's hard edges: each corner is three vertices with three
/// normals), displacement moves the copies of one corner apart, and the cube opens along
/// its edges: background shows through between the faces. That is what displacement along
/// the normal does to a mesh with hard edges (docs/surface.md); the smooth sphere above has
/// no such gaps.
#[test]
fn a_displaced_cube_opens_along_its_hard_edges() {
    let mut scene = sphere(HeightMode::Displacement);
    scene.meshes = vec![shapes::unit_cube("cube")];
    scene.instances[0].transform =
        Mat4::from_rotation_y(0.6) * Mat4::from_rotation_x(0.5) * Mat4::from_scale(Vec3::splat(0.6));
    let flat = coverage(&scene, Tessellation::Off);
    let displaced = coverage(&scene, Tessellation::Level(8));
    // Pixels the flat cube covers well inside its outline that the displaced one leaves open.
    let inside = |i: usize| {
        let (x, y) = ((i as u32 % SIZE) as i64, (i as u32 / SIZE) as i64);
        (-3..=3).all(|d| {
            let (px, py) = (x + d, y + d);
            px >= 0
                && py >= 0
                && px < i64::from(SIZE)
                && py < i64::from(SIZE)
                && flat[(py * i64::from(SIZE) + px) as usize]
        })
    };
    let gaps = (0..flat.len()).filter(|&i| inside(i) && !displaced[i]).count();
    println!("displaced cube: {gaps} pixels open inside the flat cube's outline");
    assert!(gaps > 0, "a displaced cube with split normals should open along its edges");
}

/// blinn study surface's sphere over a ground under a low sun, at 192x108, against the f64
/// displaced sphere: the displaced geometry casts its own shadow and shades with its own
/// normal, which bump mapping cannot. Measured on llvmpipe at level 4 (docs/surface.md has the
/// study at 320x180): 4.4% of shadow pixels misclassified with bump mapping, 0.37% displaced
/// and 0.47% with both; 2.2% when the shadow pass draws the flat mesh instead (checked once
/// by disabling its tessellated pipeline). The bound for displaced is 1%, and bump mapping
/// must miss at least four times as many.
#[test]
fn displaced_geometry_casts_the_displaced_surfaces_shadow() {
    use blinn::study::surface::{errors, Reference, Technique};
    let ctx = common::validated_context();
    let reference = Reference::new(192, 108).unwrap();
    let bump = errors(&ctx, Technique::Bump, &reference).unwrap();
    let displaced = errors(&ctx, Technique::Displacement(Tessellation::Level(4)), &reference).unwrap();
    let both = errors(&ctx, Technique::Both(Tessellation::Level(4)), &reference).unwrap();
    common::assert_validation_clean(ctx);
    println!("bump {bump:?}\ndisplaced {displaced:?}\nboth {both:?}");
    for e in [&displaced, &both] {
        assert!(e.shadow_misclassified < 0.01, "displaced shadows: {e:?}");
        assert!(bump.shadow_misclassified > 4.0 * e.shadow_misclassified, "bump {bump:?} against {e:?}");
        assert!(e.silhouette * 5 < bump.silhouette, "silhouettes: {e:?} against bump {bump:?}");
        assert!(e.shading_mean < 2.5 && e.shading_mean.is_finite(), "shading: {e:?}");
    }
}
