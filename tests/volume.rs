//! Volumes from files (raw + sidecar, NRRD, vtk.js .vti) and the f64 volume march
//! (reference::volume) against NVIDIA's own render of Bucky (ref_volume.ppm), with the
//! sample's settings. Bad files are refused naming the file and the field.

mod common;

use blinn::reference::volume::{march, Compositing, March, Sampling, Transfer};
use blinn::scene::volume_files;
use glam::{DMat4, DVec3, DVec4};
use std::path::{Path, PathBuf};

fn asset(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/volumes").join(relative)
}

/// CUDA volumeRender's transfer function (builtin:volume's), in f64.
fn cuda_transfer() -> Transfer {
    let look = blinn::scene::volume_look::VolumeLook::cuda_volume_render();
    Transfer { points: look.transfer.iter().map(|(x, c)| (f64::from(*x), c.as_dvec4())).collect() }
}

fn cuda_march(compositing: Compositing) -> March {
    March {
        step: 0.01,
        max_steps: 500,
        density: 0.05,
        brightness: 1.0,
        offset: 0.0,
        scale: 1.0,
        transfer: cuda_transfer(),
        compositing,
        sampling: Sampling::Trilinear,
        cutoff: 0.95,
        correction: None,
        shading: None,
    }
}

/// The box [-1, 1]^3 the sample draws the volume in.
fn cuda_box() -> DMat4 {
    DMat4::from_translation(DVec3::splat(-1.0)) * DMat4::from_scale(DVec3::splat(2.0))
}

/// The sample's eye ray for pixel (x, y) of a w x h image, y counted from the bottom row: from
/// (0, 0, 4) through (u, v, -2) with u = x / w * 2 - 1 (its pixel corners).
fn cuda_ray(x: f64, y: f64, w: f64, h: f64) -> (DVec3, DVec3) {
    let (u, v) = (x / w * 2.0 - 1.0, y / h * 2.0 - 1.0);
    (DVec3::new(0.0, 0.0, 4.0), DVec3::new(u, v, -2.0).normalize())
}

fn read_ppm(path: &Path) -> (u32, u32, Vec<u8>) {
    let bytes = std::fs::read(path).unwrap();
    // P6, comment lines, width height, maxval, one whitespace byte, then RGB.
    let mut fields = Vec::new();
    let mut at = 0;
    while fields.len() < 4 {
        if bytes[at] == b'#' {
            while bytes[at] != b'\n' {
                at += 1;
            }
        } else if bytes[at].is_ascii_whitespace() {
            at += 1;
        } else {
            let start = at;
            while !bytes[at].is_ascii_whitespace() {
                at += 1;
            }
            fields.push(String::from_utf8_lossy(&bytes[start..at]).to_string());
        }
    }
    assert_eq!(fields[0], "P6");
    let (w, h): (u32, u32) = (fields[1].parse().unwrap(), fields[2].parse().unwrap());
    (w, h, bytes[at + 1..].to_vec())
}

#[test]
fn the_f64_march_reproduces_nvidias_bucky_render_back_to_front() {
    let bucky = volume_files::load(&asset("bucky/Bucky.json")).unwrap();
    assert_eq!((bucky.data.width, bucky.data.height, bucky.data.depth), (32, 32, 32));
    let (w, h, ppm) = read_ppm(&asset("bucky/ref_volume.ppm"));
    assert_eq!((w, h), (512, 512));
    let march_settings = cuda_march(Compositing::BackToFront);
    // Every 4th pixel each way: 16384 of them. The PPM's first row is the sample's y = 0
    // (the bottom row on its screen).
    let (mut worst, mut sum, mut n) = (0.0f64, 0.0, 0);
    for py in (0..h).step_by(4) {
        for px in (0..w).step_by(4) {
            let ray = cuda_ray(f64::from(px), f64::from(py), f64::from(w), f64::from(h));
            let c = march(&bucky.data, &cuda_box(), ray, f64::INFINITY, &march_settings);
            let i = ((py * w + px) * 3) as usize;
            for k in 0..3 {
                let ours = (c[k].clamp(0.0, 1.0) * 255.0).round();
                let d = (ours - f64::from(ppm[i + k])).abs();
                worst = worst.max(d);
                sum += d;
                n += 1;
            }
        }
    }
    let mean = sum / n as f64;
    println!("f64 back-to-front against ref_volume.ppm: mean {mean:.4}, worst {worst} of 255");
    // Measured: mean 0.12, worst 1 (rounding).
    assert!(mean < 0.2 && worst <= 1.0, "mean {mean}, worst {worst}");
}

/// builtin:volume on the GPU with the CUDA sample's settings, as linear RGB on black (the
/// volume pass composites over the clear colour: out = volume + (1 - alpha) clear).
fn gpu_bucky(compositing: blinn::settings::VolumeCompositing, size: u32) -> Vec<[f64; 3]> {
    use blinn::settings::{Settings, TargetFormat, VolumeSettings, VolumeStep};
    let scene = blinn::scene::builtin::load("volume").unwrap();
    let settings = Settings {
        width: size,
        height: size,
        target_format: TargetFormat::Rgba32F,
        volume: VolumeSettings {
            step: VolumeStep::World(0.01),
            max_steps: 500,
            correction: false,
            compositing,
            ..VolumeSettings::default()
        },
        ..Settings::default()
    };
    let frame = common::render(&scene, &settings);
    let clear = blinn::passes::forward::CLEAR_COLOR;
    frame
        .rgba
        .chunks_exact(4)
        .map(|p| {
            let a = f64::from(p[3]);
            [0, 1, 2].map(|k| f64::from(p[k]) - (1.0 - a) * f64::from(clear[k]))
        })
        .collect()
}

#[test]
fn the_volume_pass_renders_bucky_as_nvidias_reference_does() {
    let (w, h, ppm) = read_ppm(&asset("bucky/ref_volume.ppm"));
    let gpu = gpu_bucky(blinn::settings::VolumeCompositing::BackToFront, w);
    // blinn's row 0 is the top; the PPM's is the sample's bottom row. blinn samples pixel
    // centres, the sample pixel corners: half a pixel apart, which shows at sharp edges.
    let (mut sum, mut worst, mut n, mut off) = (0.0f64, 0.0f64, 0, 0);
    for y in 0..h {
        for x in 0..w {
            let ours = gpu[(y * w + x) as usize];
            let i = (((h - 1 - y) * w + x) * 3) as usize;
            for k in 0..3 {
                let d = ((ours[k].clamp(0.0, 1.0) * 255.0).round() - f64::from(ppm[i + k])).abs();
                sum += d;
                worst = worst.max(d);
                off += usize::from(d > 8.0);
                n += 1;
            }
        }
    }
    let mean = sum / n as f64;
    println!("GPU back-to-front against ref_volume.ppm: mean {mean:.3} of 255, worst {worst}, {off} of {n} values off by more than 8");
    // Measured: mean 0.78, 1.94% of the values off by more than 8 (all along sharp edges:
    // the half pixel). The f64 march with the sample's own pixel corners agrees to a mean
    // of 0.12 and at most 1 (the test above), and the GPU with the f64 march at its pixel
    // centres to 2.8e-4 (the test below).
    assert!(mean < 1.0 && (off as f64) < 0.025 * n as f64, "mean {mean}, {off} values off by more than 8");
}

#[test]
fn the_volume_pass_matches_the_f64_march_at_its_pixel_centres_front_to_back() {
    let size = 128u32;
    let gpu = gpu_bucky(blinn::settings::VolumeCompositing::FrontToBack, size);
    let bucky = volume_files::load(&asset("bucky/Bucky.json")).unwrap();
    let m = cuda_march(Compositing::FrontToBack);
    let (mut worst, mut sum) = (0.0f64, 0.0);
    for y in 0..size {
        for x in 0..size {
            // blinn's pixel (x, y) from the top is the sample's (x + 0.5, size - 0.5 - y).
            let ray = cuda_ray(f64::from(x) + 0.5, f64::from(size - y) - 0.5, f64::from(size), f64::from(size));
            let want = march(&bucky.data, &cuda_box(), ray, f64::INFINITY, &m);
            let got = gpu[(y * size + x) as usize];
            for k in 0..3 {
                let d = (got[k] - want[k]).abs();
                worst = worst.max(d);
                sum += d;
            }
        }
    }
    let mean = sum / f64::from(size * size * 3);
    println!("GPU front-to-back against the f64 march: mean {mean:.2e}, worst {worst:.2e}");
    // Measured: mean 2.8e-4, worst 1.2e-2: the filter's weights on R8 texels at an opacity
    // edge (bucky_f32 below).
    assert!(mean < 1e-3 && worst < 0.03, "mean {mean}, worst {worst}");
}

#[test]
fn headsq_loads_with_its_spacing_and_thirty_degree_direction() {
    let head = volume_files::load(&asset("headsq/headsq.vti")).unwrap();
    let d = &head.data;
    assert_eq!((d.width, d.height, d.depth), (64, 64, 93));
    assert_eq!(head.stored, volume_files::VoxelType::I16);
    assert_eq!(head.stored_range, (0.0, 3926.0));
    assert_eq!(head.spacing, DVec3::new(3.2, 3.2, 1.5));
    // The i axis turned 30 degrees about z, towards +y (vtk.js stores the axes as columns).
    let i_axis = head.direction.x_axis;
    assert!((i_axis - DVec3::new(0.866, 0.5, 0.0).normalize()).length() < 1e-12, "{i_axis}");
    assert!((i_axis.angle_between(DVec3::X).to_degrees() - 30.0).abs() < 0.01);
    // The box: 64 x 3.2 = 204.8 along i and j, 93 x 1.5 = 139.5 along k.
    let m = head.box_matrix();
    let sides = [0, 1, 2].map(|k| m.col(k).truncate().length());
    assert!(sides.iter().zip([204.8, 204.8, 139.5]).all(|(s, want)| (s - want).abs() < 1e-9), "{sides:?}");
}

/// Every voxel opaque, so the render shows the volume's box: its mask against the f64 box
/// seen through each pixel centre.
fn box_mask_agreement(volume: &Path, camera: blinn::scene::Camera) -> (usize, usize) {
    use blinn::settings::{Settings, TargetFormat, VolumeSettings};
    let size = 96;
    let file = volume_files::load(volume).unwrap();
    let mut scene = blinn::scene::Scene { name: "box".into(), camera: Some(camera), ..Default::default() };
    let box_matrix = file.box_matrix();
    scene.volumes.push(blinn::scene::volume_look::SceneVolume {
        name: "v".into(),
        data: file.data,
        box_matrix,
        look: blinn::scene::volume_look::VolumeLook {
            transfer: vec![(0.0, DVec4::ONE.as_vec4()), (1.0, DVec4::ONE.as_vec4())],
            density: 1.0,
            ..Default::default()
        },
    });
    let settings = Settings {
        width: size,
        height: size,
        target_format: TargetFormat::Rgba32F,
        volume: VolumeSettings::default(),
        ..Settings::default()
    };
    let frame = common::render(&scene, &settings);
    let to_box = box_matrix.inverse();
    let (mut pixels, mut wrong) = (0, 0);
    for y in 0..size {
        for x in 0..size {
            let (o, d) = blinn::reference::raycast::pixel_ray(&camera, size, size, x, y);
            let inside = blinn::reference::volume::box_interval(&to_box, o, d).is_some_and(|(n, f)| f - n > 1e-3);
            let drawn = frame.rgba[((y * size + x) * 4 + 3) as usize] > 0.5;
            pixels += usize::from(inside);
            wrong += usize::from(inside != drawn);
        }
    }
    (pixels, wrong)
}

#[test]
fn headsq_renders_with_its_aspect_and_orientation() {
    let head = asset("headsq/headsq.vti");
    let file = volume_files::load(&head).unwrap();
    let centre = file.box_matrix().transform_point3(DVec3::splat(0.5)).as_vec3();
    // From above (down -z, the turned square) and from the side (204.8 wide, 139.5 tall).
    for eye in [glam::Vec3::new(0.0, 0.0, 600.0), glam::Vec3::new(0.0, -600.0, 0.0)] {
        let mut camera = blinn::scene::Camera::look_at(centre + eye, centre, 40.0, 1.0);
        if eye.y != 0.0 {
            camera.up = glam::Vec3::Z;
        }
        let (pixels, wrong) = box_mask_agreement(&head, camera);
        println!("headsq's box from {eye}: {pixels} pixels, {wrong} disagree");
        // Only pixels whose centre lies within rounding of the box's edge may differ.
        assert!(pixels > 1000 && wrong * 50 < pixels, "{wrong} of {pixels}");
    }
}

#[test]
fn nrrd_raw_and_gzip_read_as_the_raw_sidecar_does() {
    let dir = common::scratch_dir("volume-nrrd");
    let bucky = volume_files::load(&asset("bucky/Bucky.json")).unwrap();
    let raw = std::fs::read(asset("bucky/Bucky_32x32x32_uint8.raw")).unwrap();
    let header = |encoding: &str| {
        format!("NRRD0004\n# a comment\ntype: uchar\ndimension: 3\nsizes: 32 32 32\nencoding: {encoding}\nspace directions: (2,0,0) (0,2,0) (0,0,2)\nspace origin: (1,2,3)\n\n")
    };
    let mut plain = header("raw").into_bytes();
    plain.extend(&raw);
    std::fs::write(dir.join("b.nrrd"), &plain).unwrap();
    let mut gz = header("gzip").into_bytes();
    let mut encoder = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    std::io::Write::write_all(&mut encoder, &raw).unwrap();
    gz.extend(encoder.finish().unwrap());
    std::fs::write(dir.join("g.nrrd"), &gz).unwrap();
    for name in ["b.nrrd", "g.nrrd"] {
        let v = volume_files::load(&dir.join(name)).unwrap();
        assert_eq!(v.data.texels, bucky.data.texels, "{name}");
        assert_eq!((v.spacing, v.origin), (DVec3::splat(2.0), DVec3::new(1.0, 2.0, 3.0)), "{name}");
    }
}

#[test]
fn bad_volume_files_exit_2_naming_the_file_and_field_and_write_nothing() {
    let dir = common::scratch_dir("volume-bad");
    let write = |name: &str, bytes: &[u8]| {
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    };
    write("four.raw", &[0, 1, 2, 3]);
    write("nan.raw", &[f32::NAN.to_le_bytes(), 1.0f32.to_le_bytes()].concat());
    let sidecar = |name: &str, json: &str| write(name, json.as_bytes());
    let cases = [
        (sidecar("short.json", r#"{"raw": "four.raw", "dims": [2, 2, 2], "type": "u8"}"#), "truncated"),
        (sidecar("long.json", r#"{"raw": "four.raw", "dims": [1, 1, 2], "type": "u8"}"#), "more than the dims hold"),
        (sidecar("type.json", r#"{"raw": "four.raw", "dims": [2, 2, 1], "type": "u12"}"#), "type"),
        (sidecar("zero.json", r#"{"raw": "four.raw", "dims": [0, 2, 2], "type": "u8"}"#), "zero size"),
        (
            sidecar("huge.json", r#"{"raw": "four.raw", "dims": [4294967296, 4294967296, 4294967296], "type": "u8"}"#),
            "overflows",
        ),
        (sidecar("nan.json", r#"{"raw": "nan.raw", "dims": [2, 1, 1], "type": "f32"}"#), "is NaN"),
        (sidecar("dims.json", r#"{"raw": "four.raw", "dims": [2, 2], "type": "u8"}"#), "dims"),
        (sidecar("missing.json", r#"{"raw": "nothere.raw", "dims": [1, 1, 1], "type": "u8"}"#), "nothere.raw"),
        (write("bad.nrrd", b"NRRD0004\ntype: uchar\ndimension: 3\nencoding: raw\n\n\x00"), "sizes: missing"),
        (write("gz.nrrd", b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\nencoding: gzip\n\nnot gzip"), "gzip"),
    ];
    let out = dir.join("out.png");
    for (file, expect) in cases {
        let result = common::blinn(&[
            "render",
            "--volume",
            file.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--width",
            "16",
            "--height",
            "16",
        ]);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{}: {stderr}", file.display());
        assert!(stderr.contains(expect), "{}: {stderr}", file.display());
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!out.exists(), "{}: an image was written", file.display());
    }
    // Bad look flags too: the flag named, exit 2, nothing written.
    for (flag, value) in [("--volume-shininess", "-1"), ("--volume-specular", "nan"), ("--volume-density", "-0.5")] {
        let result = common::blinn(&["render", "builtin:volume", flag, value, "-o", out.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{flag} {value}: {stderr}");
        assert!(stderr.contains(flag) && !stderr.contains("panicked"), "{flag} {value}: {stderr}");
        assert!(!out.exists(), "{flag} {value}: an image was written");
    }
}

/// The render of `scene` (its first volume) against the f64 march at every pixel centre,
/// from the near plane (where the pass's rays start) to the first opaque triangle: (mean,
/// worst) absolute difference of the linear RGB on black.
fn against_f64(scene: &blinn::scene::Scene, volume_settings: blinn::settings::VolumeSettings, size: u32) -> (f64, f64) {
    use blinn::settings::{Settings, TargetFormat};
    let settings = Settings {
        width: size,
        height: size,
        target_format: TargetFormat::Rgba32F,
        volume: volume_settings.clone(),
        ..Settings::default()
    };
    let frame = common::render(scene, &settings);
    let camera = scene.camera_or_default();
    let volume = &scene.volumes[0];
    let m = blinn::study::volume::march_for(scene, volume, &volume_settings);
    let bvh = blinn::reference::visibility::TriangleBvh::from_scene(scene);
    let forward = (camera.target - camera.eye).normalize().as_dvec3();
    let clear = blinn::passes::forward::CLEAR_COLOR;
    let (mut sum, mut worst, mut n) = (0.0f64, 0.0f64, 0usize);
    for y in 0..size {
        for x in 0..size {
            let (eye, dir) = blinn::reference::raycast::pixel_ray(&camera, size, size, x, y);
            let near = f64::from(camera.znear) / dir.dot(forward);
            let origin = eye + dir * near;
            let hit = bvh.closest_hit(origin, dir);
            let t_opaque = hit.map_or(f64::INFINITY, |h| h.0);
            let want = march(&volume.data, &volume.box_matrix, (origin, dir), t_opaque, &m);
            let p = &frame.rgba[((y * size + x) * 4) as usize..][..4];
            // The pass composites over what is there: the clear colour, or (the tests'
            // opaque objects are black) nothing.
            let under = if hit.is_some() { 0.0 } else { 1.0 };
            for k in 0..3 {
                let expected = want[k] + (1.0 - want.w.clamp(0.0, 1.0)) * under * f64::from(clear[k]);
                let got = f64::from(p[k]);
                let d = (got - expected).abs();
                sum += d;
                worst = worst.max(d);
                n += 1;
            }
        }
    }
    (sum / n as f64, worst)
}

/// A scene with one volume: `data` in the box `box_matrix`, the default grey ramp at
/// `density`, seen by `camera`; and black opaque `meshes` (mesh, transform).
fn volume_scene(
    data: blinn::scene::volume::VolumeData,
    box_matrix: DMat4,
    density: f32,
    camera: blinn::scene::Camera,
    meshes: Vec<(blinn::scene::Mesh, glam::Mat4)>,
) -> blinn::scene::Scene {
    use blinn::scene::{Material, MeshInstance, Scene};
    let mut scene = Scene { name: "volume case".into(), camera: Some(camera), ..Scene::default() };
    scene.materials.push(Material::blinn_phong("black", glam::Vec3::ZERO, glam::Vec3::ZERO, glam::Vec3::ZERO, 1.0));
    for (mesh, transform) in meshes {
        scene.meshes.push(mesh);
        scene.instances.push(MeshInstance { mesh: scene.meshes.len() - 1, material: 0, transform });
    }
    let look = blinn::scene::volume_look::VolumeLook { density, ..Default::default() };
    scene.volumes.push(blinn::scene::volume_look::SceneVolume { name: "case".into(), data, box_matrix, look });
    scene
}

fn bucky_data() -> blinn::scene::volume::VolumeData {
    blinn::scene::volume_builtin::bucky()
}

/// Bucky's values as R32F texels: the GPU's trilinear filter then weighs them in f32, where
/// it weighs R8 texels with fewer bits (llvmpipe), which puts the R8 render up to 1e-2 from
/// the f64 march at an opacity edge. With R32F the pass and the march agree to 1e-6.
fn bucky_f32() -> blinn::scene::volume::VolumeData {
    blinn::scene::volume::VolumeData { format: blinn::scene::volume::VolumeFormat::R32F, ..bucky_data() }
}

fn unit_box_at(centre: DVec3, side: f64) -> DMat4 {
    DMat4::from_translation(centre - DVec3::splat(side / 2.0)) * DMat4::from_scale(DVec3::splat(side))
}

#[test]
fn hard_cases_match_the_f64_march() {
    use blinn::scene::Camera;
    use blinn::settings::{VolumeSettings, VolumeStep};
    use glam::Vec3;
    let look_at = |eye: Vec3, target: Vec3| Camera::look_at(eye, target, 50.0, 0.05);
    let one_voxel = blinn::scene::volume::VolumeData::from_fn(
        "one",
        (1, 1, 1),
        blinn::scene::volume::VolumeFormat::R8,
        |_, _, _| [0.6; 4],
    );
    let far = DVec3::new(1e6, -2e6, 5e5);
    let sphere = blinn::scene::shapes::uv_sphere("sphere", 48, 24);
    let cases: Vec<(&str, blinn::scene::Scene, VolumeSettings)> = vec![
        // Rays in the plane of the box's top face (y = 1).
        (
            "parallel to a face",
            volume_scene(
                bucky_f32(),
                unit_box_at(DVec3::ZERO, 2.0),
                1.0,
                look_at(Vec3::new(0.0, 1.0, 5.0), Vec3::new(0.0, 1.0, 0.0)),
                vec![],
            ),
            VolumeSettings::default(),
        ),
        // Along the box's top front edge.
        (
            "grazing an edge",
            volume_scene(
                bucky_f32(),
                unit_box_at(DVec3::ZERO, 2.0),
                1.0,
                look_at(Vec3::new(-5.0, 1.0, 1.0), Vec3::new(0.0, 1.0, 1.0)),
                vec![],
            ),
            VolumeSettings::default(),
        ),
        (
            "the camera inside the box",
            volume_scene(
                bucky_f32(),
                unit_box_at(DVec3::ZERO, 2.0),
                1.0,
                look_at(Vec3::new(0.1, 0.2, 0.3), Vec3::new(0.0, 0.0, -1.0)),
                vec![],
            ),
            VolumeSettings::default(),
        ),
        (
            "a step larger than the box",
            volume_scene(
                bucky_f32(),
                unit_box_at(DVec3::ZERO, 2.0),
                1.0,
                look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO),
                vec![],
            ),
            VolumeSettings { step: VolumeStep::World(3.0), ..Default::default() },
        ),
        (
            "a 1x1x1 volume",
            volume_scene(
                one_voxel,
                unit_box_at(DVec3::ZERO, 2.0),
                1.0,
                look_at(Vec3::new(1.0, 2.0, 5.0), Vec3::ZERO),
                vec![],
            ),
            VolumeSettings::default(),
        ),
        (
            "zero density",
            volume_scene(
                bucky_f32(),
                unit_box_at(DVec3::ZERO, 2.0),
                0.0,
                look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO),
                vec![],
            ),
            VolumeSettings::default(),
        ),
        (
            "opacity saturating in the first step",
            volume_scene(
                bucky_f32(),
                unit_box_at(DVec3::ZERO, 2.0),
                1e4,
                look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO),
                vec![],
            ),
            VolumeSettings::default(),
        ),
        (
            "far from the origin",
            volume_scene(
                bucky_f32(),
                unit_box_at(far, 2.0),
                1.0,
                look_at(far.as_vec3() + Vec3::new(0.0, 0.0, 5.0), far.as_vec3()),
                vec![],
            ),
            VolumeSettings::default(),
        ),
        (
            "an opaque object cutting through",
            volume_scene(
                bucky_f32(),
                unit_box_at(DVec3::ZERO, 2.0),
                1.0,
                look_at(Vec3::new(0.0, 0.5, 5.0), Vec3::ZERO),
                vec![(sphere, glam::Mat4::from_scale(Vec3::splat(0.6)))],
            ),
            VolumeSettings::default(),
        ),
    ];
    for (name, scene, settings) in cases {
        let (mean, worst) = against_f64(&scene, settings, 64);
        println!("{name}: mean {mean:.2e}, worst {worst:.2e}");
        // Measured: means 0 to 1.9e-7 (inside the box), worsts up to 1.6e-6 (the opaque
        // sphere); with R8 texels, means up to 5.0e-4 and worsts up to 9.1e-3.
        assert!(mean < 1e-6 && worst < 2e-5, "{name}: mean {mean}, worst {worst}");
    }
}

/// `scene` lit: CUDA's colours at density 0.3, Blinn-Phong on, a point light with a range, a
/// spot and a directional light around `centre`, and a little ambient.
fn lit(mut scene: blinn::scene::Scene, centre: glam::Vec3) -> blinn::scene::Scene {
    use blinn::scene::{Light, LightKind, LightShadow};
    use glam::Vec3;
    let light = |name: &str, kind, color: Vec3, intensity, range| Light {
        name: name.into(),
        kind,
        color,
        intensity,
        range,
        shadow: LightShadow { cast: false, size: None },
        attenuation: Default::default(),
    };
    scene.lights = vec![
        light(
            "point",
            LightKind::Point { position: centre + Vec3::new(2.0, 1.5, 2.5) },
            Vec3::new(1.0, 0.9, 0.8),
            9.0,
            Some(12.0),
        ),
        light(
            "spot",
            LightKind::Spot {
                position: centre + Vec3::new(-2.5, 2.0, 1.0),
                direction: Vec3::new(2.5, -2.0, -1.0).normalize(),
                inner_cone: 0.2,
                outer_cone: 0.45,
            },
            Vec3::new(0.5, 0.7, 1.0),
            8.0,
            None,
        ),
        light(
            "sun",
            LightKind::Directional { direction: Vec3::new(0.3, -1.0, -0.2).normalize() },
            Vec3::ONE,
            0.4,
            None,
        ),
    ];
    scene.ambient = Vec3::splat(0.1);
    let look = &mut scene.volumes[0].look;
    let cuda = blinn::scene::volume_look::VolumeLook::cuda_volume_render();
    look.transfer = cuda.transfer;
    look.density = 0.3;
    look.shading = Some(blinn::scene::volume_look::VolumeShading::default());
    scene
}

#[test]
fn shaded_samples_match_the_f64_march_under_point_spot_and_directional_lights() {
    use blinn::scene::Camera;
    use blinn::settings::VolumeSettings;
    use glam::Vec3;
    let look_at = |eye: Vec3, target: Vec3| Camera::look_at(eye, target, 50.0, 0.05);
    let far = DVec3::new(1e6, -2e6, 5e5);
    let one_voxel = blinn::scene::volume::VolumeData::from_fn(
        "one",
        (1, 1, 1),
        blinn::scene::volume::VolumeFormat::R8,
        |_, _, _| [0.6; 4],
    );
    // Bucky's values as R8 (as the file has them) or R32F: the GPU's trilinear filter weighs
    // 8-bit texels with fewer bits than f32 (llvmpipe), which the gradient's differences
    // magnify; with R32F texels only f32 arithmetic is left.
    let bucky_at = |centre: DVec3, format| {
        let c = centre.as_vec3();
        let camera = look_at(c + Vec3::new(1.5, 1.0, 3.5), c);
        let data = blinn::scene::volume::VolumeData { format, ..bucky_f32() };
        lit(volume_scene(data, unit_box_at(centre, 2.0), 1.0, camera, vec![]), c)
    };
    use blinn::scene::volume::VolumeFormat::{R32F, R8};
    let camera = look_at(Vec3::new(1.0, 2.0, 5.0), Vec3::ZERO);
    let one_voxel = volume_scene(one_voxel, unit_box_at(DVec3::ZERO, 2.0), 1.0, camera, vec![]);
    // (case, mean bound, worst bound).
    let cases = [
        // Measured: mean 1.2e-7, worst 7.4e-6 (llvmpipe, R32F).
        ("lit Bucky, R32F", bucky_at(DVec3::ZERO, R32F), 1e-6, 1e-4),
        ("lit Bucky far from the origin, R32F", bucky_at(far, R32F), 1e-6, 1e-4),
        // A constant volume: its gradient is zero, so ambient alone lights it.
        ("a lit 1x1x1 volume", lit(one_voxel, Vec3::ZERO), 1e-6, 1e-4),
        // Measured: mean 5.9e-4, worst 8.3e-2; unlit at ambient 1 the same scene's worst is
        // 1.4e-2 (the filter's weights alone).
        ("lit Bucky, R8", bucky_at(DVec3::ZERO, R8), 2e-3, 0.15),
    ];
    for (name, scene, mean_bound, worst_bound) in cases {
        let (mean, worst) = against_f64(&scene, VolumeSettings::default(), 64);
        println!("{name}: mean {mean:.2e}, worst {worst:.2e}");
        assert!(mean < mean_bound && worst < worst_bound, "{name}: mean {mean}, worst {worst}");
    }
    // The lighting is there to be got wrong: unlit, the same render is far from the lit truth.
    let scene = bucky_at(DVec3::ZERO, R32F);
    let (lit_mean, _) = against_f64(&scene, VolumeSettings::default(), 32);
    let gpu_unlit = {
        use blinn::settings::{Settings, TargetFormat};
        let mut unlit = scene.clone();
        unlit.volumes[0].look.shading = None;
        let settings = Settings { width: 32, height: 32, target_format: TargetFormat::Rgba32F, ..Settings::default() };
        common::render(&unlit, &settings).rgba
    };
    let gpu_lit = {
        use blinn::settings::{Settings, TargetFormat};
        let settings = Settings { width: 32, height: 32, target_format: TargetFormat::Rgba32F, ..Settings::default() };
        common::render(&scene, &settings).rgba
    };
    let change =
        gpu_lit.iter().zip(&gpu_unlit).map(|(a, b)| f64::from((a - b).abs())).sum::<f64>() / gpu_lit.len() as f64;
    println!("lighting changes the render by {change:.3e} per channel on average; lit error {lit_mean:.2e}");
    assert!(change > 20.0 * lit_mean, "the lighting changes the render by {change}, its error is {lit_mean}");
}

#[test]
fn the_volume_pass_exists_only_with_a_volume_and_a_capture_shows_its_slices() {
    use blinn::plan::{DeviceLimits, FramePlan, PassKind};
    use blinn::settings::Settings;
    let with = blinn::scene::builtin::load("volume").unwrap();
    let plan = FramePlan::build(&with, &Settings::default(), &DeviceLimits::UNLIMITED).unwrap();
    let pass = plan.passes.iter().find(|p| p.kind == PassKind::Volume).expect("a volume pass");
    assert!(
        pass.reason.contains("Bucky (32x32x32)") && pass.reads().contains(&"volumes".to_string()),
        "{}",
        pass.reason
    );
    // Unlit by default; a lit look (what --volume-shading on makes) says so, with the lights.
    assert!(!pass.reason.contains("lit"), "{}", pass.reason);
    let mut shaded = with.clone();
    shaded.volumes[0].look.shading = Some(Default::default());
    let plan = FramePlan::build(&shaded, &Settings::default(), &DeviceLimits::UNLIMITED).unwrap();
    let pass = plan.passes.iter().find(|p| p.kind == PassKind::Volume).unwrap();
    assert!(
        pass.reason.contains("samples lit (Blinn-Phong") && pass.reason.contains("by 1 light(s)"),
        "{}",
        pass.reason
    );
    let without = blinn::scene::builtin::load("sphere").unwrap();
    let plan = FramePlan::build(&without, &Settings::default(), &DeviceLimits::UNLIMITED).unwrap();
    assert!(!plan.has(PassKind::Volume) && !plan.uses(blinn::plan::resources::Resource::VOLUMES));
    let debug = Settings { debug: blinn::settings::DebugView::Uv, ..Settings::default() };
    let plan = FramePlan::build(&with, &debug, &DeviceLimits::UNLIMITED).unwrap();
    assert!(!plan.has(PassKind::Volume));
    assert!(plan.skipped.iter().any(|s| s.effect == "volume rendering" && s.reason.contains("--debug uv")));
    let dir = common::scratch_dir("volume-capture");
    let out = dir.join("cap");
    let result =
        common::blinn(&["capture", "builtin:volume", "-o", out.to_str().unwrap(), "--width", "48", "--height", "48"]);
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    let pass_dir = out.join("passes/02-volume");
    for file in ["hdr-colour.png", "volume0-bucky-slice0.png", "volume0-bucky-slice31.png", "volume0-bucky-strip.png"] {
        assert!(pass_dir.join(file).exists(), "the capture lacks {file}");
    }
}

#[test]
fn empty_space_skipping_changes_no_pixel() {
    use blinn::settings::{Settings, TargetFormat, VolumeCompositing, VolumeSampling, VolumeSettings};
    let head = volume_files::load(&asset("headsq/headsq.vti")).unwrap();
    let mut headsq = blinn::scene::Scene { name: "headsq".into(), ..Default::default() };
    let box_matrix = head.box_matrix();
    headsq.volumes.push(blinn::scene::volume_look::SceneVolume {
        name: "headsq".into(),
        data: head.data,
        box_matrix,
        // Air (below 0.51) transparent: most blocks are empty.
        look: blinn::scene::volume_look::VolumeLook {
            transfer: vec![
                (0.51, DVec4::ZERO.as_vec4()),
                (0.53, glam::Vec4::new(1.0, 0.8, 0.7, 0.4)),
                (0.56, glam::Vec4::ONE),
            ],
            ..Default::default()
        },
    });
    let scenes = [blinn::scene::builtin::load("volume").unwrap(), headsq];
    for scene in &scenes {
        for (compositing, sampling, before) in [
            (VolumeCompositing::FrontToBack, VolumeSampling::Trilinear, false),
            (VolumeCompositing::BackToFront, VolumeSampling::Nearest, false),
            (VolumeCompositing::FrontToBack, VolumeSampling::Trilinear, true),
        ] {
            let render = |skipping| {
                let volume = VolumeSettings {
                    skipping,
                    compositing,
                    sampling,
                    transfer_order: if before {
                        blinn::settings::TransferOrder::Before
                    } else {
                        blinn::settings::TransferOrder::After
                    },
                    ..Default::default()
                };
                let settings = Settings {
                    width: 96,
                    height: 96,
                    target_format: TargetFormat::Rgba32F,
                    volume,
                    ..Settings::default()
                };
                common::render(scene, &settings).rgba
            };
            let (with, without) = (render(true), render(false));
            let differ = with.iter().zip(&without).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
            let largest = with.iter().zip(&without).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
            println!("largest difference {largest}");
            let shown = without.chunks_exact(4).filter(|p| p[3] > 0.0).count();
            println!("{}: {compositing:?} {sampling:?} before {before}: {differ} values differ, {shown} pixels show the volume", scene.name);
            assert!(shown > 500, "{}: the volume must show", scene.name);
            assert_eq!(differ, 0, "{}: {compositing:?} {sampling:?}: skipping changed {differ} values", scene.name);
        }
    }
}

#[test]
fn a_gltf_scene_places_its_volumes_from_extras() {
    use blinn::settings::{Settings, TargetFormat};
    let dir = common::scratch_dir("volume-gltf");
    let bucky = asset("bucky/Bucky.json");
    // Bucky.json's grid is 32 units from -0.5 (spacing 1): scaled by 1/16 and moved by
    // -0.96875 it fills [-1, 1]^3, as builtin:volume's does.
    let transfer: Vec<[f32; 5]> = blinn::scene::volume_look::VolumeLook::cuda_volume_render()
        .transfer
        .iter()
        .map(|(x, c)| [*x, c.x, c.y, c.z, c.w])
        .collect();
    let gltf = serde_json::json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [], "extras": {"blinn": {"volumes": [{
            "file": bucky.to_str().unwrap(),
            "translation": [-0.96875, -0.96875, -0.96875],
            "scale": [0.0625, 0.0625, 0.0625],
            "transfer": transfer,
            "density": 0.05
        }]}}}]
    });
    let path = dir.join("bucky.gltf");
    std::fs::write(&path, serde_json::to_vec(&gltf).unwrap()).unwrap();
    let loaded = blinn::scene::gltf::load(&path, &Default::default()).unwrap().scene;
    let builtin = blinn::scene::builtin::load("volume").unwrap();
    assert_eq!(loaded.volumes.len(), 1);
    assert!(loaded.volumes[0].box_matrix.abs_diff_eq(builtin.volumes[0].box_matrix, 1e-12));
    let settings = Settings {
        width: 64,
        height: 64,
        target_format: TargetFormat::Rgba32F,
        camera: builtin.camera,
        ..Settings::default()
    };
    let a = common::render(&loaded, &settings).rgba;
    let b = common::render(&builtin, &settings).rgba;
    let largest = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0f32, f32::max);
    assert!(largest < 1e-6, "the glTF's volume renders as builtin:volume's: largest difference {largest}");
    // A broken entry names its field.
    let mut broken = gltf.clone();
    broken["scenes"][0]["extras"]["blinn"]["volumes"][0]["density"] = serde_json::json!("thick");
    std::fs::write(&path, serde_json::to_vec(&broken).unwrap()).unwrap();
    let e = blinn::scene::gltf::load(&path, &Default::default()).err().unwrap().to_string();
    assert!(e.contains("extras.blinn.volumes[0].density"), "{e}");
    // "shading" lights the samples, its fields defaulted or given; a bad one names itself.
    let mut shaded = gltf.clone();
    shaded["scenes"][0]["extras"]["blinn"]["volumes"][0]["shading"] = serde_json::json!({"specular": 0.5});
    std::fs::write(&path, serde_json::to_vec(&shaded).unwrap()).unwrap();
    let loaded = blinn::scene::gltf::load(&path, &Default::default()).unwrap().scene;
    let want = blinn::scene::volume_look::VolumeShading { specular: 0.5, ..Default::default() };
    assert_eq!(loaded.volumes[0].look.shading, Some(want));
    shaded["scenes"][0]["extras"]["blinn"]["volumes"][0]["shading"] = serde_json::json!({"shininess": -1});
    std::fs::write(&path, serde_json::to_vec(&shaded).unwrap()).unwrap();
    let e = blinn::scene::gltf::load(&path, &Default::default()).err().unwrap().to_string();
    assert!(e.contains("extras.blinn.volumes[0].shading.shininess"), "{e}");
}

#[test]
fn the_error_falls_as_the_step_shrinks_with_opacity_correction() {
    use blinn::settings::{Settings, TargetFormat, VolumeSettings, VolumeStep};
    use blinn::study::volume::{truth_image, TRUTH_STEP};
    let scene = blinn::scene::builtin::load("volume").unwrap();
    let size = 48;
    let under = blinn::passes::forward::CLEAR_COLOR;
    let truth_settings =
        VolumeSettings { step: VolumeStep::Voxels(TRUTH_STEP), max_steps: 1 << 20, ..Default::default() };
    let truth = truth_image(&scene, &truth_settings, size, under);
    let errors: Vec<f64> = [2.0f32, 1.0, 0.5, 0.25]
        .iter()
        .map(|&step| {
            let volume = VolumeSettings { step: VolumeStep::Voxels(step), ..Default::default() };
            let settings = Settings {
                width: size,
                height: size,
                target_format: TargetFormat::Rgba32F,
                volume,
                ..Settings::default()
            };
            let rgba = common::render(&scene, &settings).rgba;
            let rgb: Vec<f32> = rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2], 1.0]).collect();
            blinn::study::metrics::rmse(&rgb, &truth).unwrap()
        })
        .collect();
    println!("RMSE against the 1/16-voxel truth at steps 2, 1, 1/2, 1/4 voxels: {errors:?}");
    // Each halving of the step cuts the error by 40% or more; blinn study volume measured
    // about 2.5x per halving.
    for pair in errors.windows(2) {
        assert!(pair[1] < 0.6 * pair[0], "{errors:?}");
    }
}
