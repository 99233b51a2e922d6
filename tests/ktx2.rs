//! KTX2 textures as real files carry them: glTF images through KHR_texture_basisu (ETC1S and
//! UASTC, transcoded to BC7 or RGBA8), with the mip levels the file was made with. The files
//! are made here: Binomial's encoder (the `basis-universal` crate) writes a .basis file, and
//! tests/common/ktx2_write.rs repacks it as KTX2; Debian's gltfpack has no BasisU.

mod common;
#[path = "common/ktx2_write.rs"]
mod ktx2_write;

use basis_universal::{BasisTextureFormat, ColorSpace, Compressor, CompressorParams};
use blinn::plan::{FramePlan, MipTarget, PassKind};
use blinn::scene::texture::{ImageData, SamplerDesc, Texture, TextureRef};
use blinn::scene::{Camera, Material, MeshInstance, Scene};
use blinn::settings::{Settings, ShadowFilter, Transcode};
use glam::{Mat4, Vec3};
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq)]
enum Codec {
    Etc1s,
    Uastc,
}

/// A .basis file of `levels` (level 0 first, each RGBA8 at Vulkan's level sizes), or of
/// level 0 with the encoder's own chain when `generate_mips`.
fn encode_basis(levels: &[(Vec<u8>, u32, u32)], codec: Codec, srgb: bool, generate_mips: bool) -> Vec<u8> {
    let mut p = CompressorParams::new();
    p.set_basis_format(match codec {
        Codec::Etc1s => BasisTextureFormat::ETC1S,
        Codec::Uastc => BasisTextureFormat::UASTC4x4,
    });
    p.set_color_space(if srgb { ColorSpace::Srgb } else { ColorSpace::Linear });
    p.set_generate_mipmaps(generate_mips);
    p.set_print_status_to_stdout(false);
    if codec == Codec::Etc1s {
        p.set_etc1s_quality_level(basis_universal::ETC1S_QUALITY_DEFAULT);
    } else {
        p.set_uastc_quality_level(basis_universal::UASTC_QUALITY_DEFAULT);
    }
    let (base, w, h) = &levels[0];
    p.resize_source_image_list(1);
    p.source_image_mut(0).init(base, *w, *h, 4);
    for (level, (rgba, w, h)) in levels.iter().enumerate().skip(1) {
        p.source_mipmap_image_mut(0, level as u32 - 1).init(rgba, *w, *h, 4);
    }
    let mut compressor = Compressor::new(2);
    // SAFETY: the parameters outlive the compression, as the crate requires.
    unsafe {
        assert!(compressor.init(&p), "basis-universal refused the parameters");
        compressor.process().expect("basis-universal could not compress");
    }
    compressor.basis_file().to_vec()
}

fn ktx2(levels: &[(Vec<u8>, u32, u32)], codec: Codec, srgb: bool, generate_mips: bool) -> Vec<u8> {
    ktx2_write::basis_to_ktx2(&encode_basis(levels, codec, srgb, generate_mips), srgb).unwrap()
}

fn png_rgba8(path: &Path) -> (Vec<u8>, u32, u32) {
    let image = image::open(path).unwrap().into_rgba8();
    let (w, h) = image.dimensions();
    (image.into_raw(), w, h)
}

/// The test's own writer is checked first, against an independent reader and transcoder:
/// the pure-Rust `basisu` reading our KTX2 gives, level by level, exactly the RGBA8 that
/// Binomial's C++ transcoder gives from the .basis file it came from.
#[test]
fn the_test_writer_repacks_basis_files_faithfully() {
    use basis_universal::{TranscodeParameters, Transcoder, TranscoderTextureFormat};
    let (w, h) = (37u32, 21u32);
    let rgba: Vec<u8> = (0..w * h)
        .flat_map(|i| {
            let (x, y) = (i % w, i / w);
            [(x * 7) as u8, (y * 12) as u8, ((x * y) % 251) as u8, (255 - x * 6) as u8]
        })
        .collect();
    for codec in [Codec::Etc1s, Codec::Uastc] {
        let basis = encode_basis(&[(rgba.clone(), w, h)], codec, true, true);
        let ktx = ktx2_write::basis_to_ktx2(&basis, true).unwrap();
        let ours = basisu::Transcoder::new(&ktx).unwrap();
        let mut theirs = Transcoder::new();
        theirs.prepare_transcoding(&basis).unwrap();
        let levels = theirs.image_level_count(&basis, 0);
        assert_eq!(ours.level_count(), levels, "{codec:?}");
        assert_eq!(levels, 6, "{codec:?}: 37x21 has six levels down to 1x1");
        for level in 0..levels {
            let params = TranscodeParameters { image_index: 0, level_index: level, ..Default::default() };
            let expected = theirs.transcode_image_level(&basis, TranscoderTextureFormat::RGBA32, params).unwrap();
            let got = ours.transcode(level, basisu::TargetFormat::Rgba32, basisu::DecodeFlags::NONE).unwrap();
            assert!(got == expected, "{codec:?} level {level}: the two transcoders disagree");
        }
    }
}

/// A copy of sample `name`'s glTF folder in `dir`, with every image also written as a KTX2
/// (`codec`, its chain made by the encoder) that each texture names through
/// KHR_texture_basisu. With `fallback`, each texture keeps its PNG as `source` (blinn must
/// prefer the KTX2); without, the extension is required and the KTX2 is all there is.
fn basisu_copy(name: &str, dir: &Path, codec: Codec, fallback: bool) -> PathBuf {
    let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/gltf-samples").join(name).join("glTF");
    let to = dir.join(format!("{name}-{codec:?}-{}", if fallback { "fallback" } else { "only" }));
    std::fs::create_dir_all(&to).unwrap();
    for entry in std::fs::read_dir(&from).unwrap().flatten() {
        std::fs::copy(entry.path(), to.join(entry.file_name())).unwrap();
    }
    let gltf_path = to.join(format!("{name}.gltf"));
    let mut doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&gltf_path).unwrap()).unwrap();
    let images = doc["images"].as_array().unwrap().clone();
    let first_ktx2 = images.len();
    for (i, image) in images.iter().enumerate() {
        let uri = image["uri"].as_str().unwrap();
        // The colour space only sets the encoder's error metric; blinn reads sRGB or linear
        // from the material slot, as for PNG.
        let ktx = ktx2(&[png_rgba8(&to.join(uri))], codec, true, true);
        let ktx_uri = format!("image{i}.ktx2");
        std::fs::write(to.join(&ktx_uri), ktx).unwrap();
        doc["images"].as_array_mut().unwrap().push(serde_json::json!({ "uri": ktx_uri, "mimeType": "image/ktx2" }));
    }
    for texture in doc["textures"].as_array_mut().unwrap() {
        let png = texture["source"].as_u64().unwrap() as usize;
        texture["extensions"] = serde_json::json!({ "KHR_texture_basisu": { "source": first_ktx2 + png } });
        if !fallback {
            texture.as_object_mut().unwrap().remove("source");
        }
    }
    doc["extensionsUsed"] = serde_json::json!(["KHR_texture_basisu"]);
    if !fallback {
        doc["extensionsRequired"] = serde_json::json!(["KHR_texture_basisu"]);
        // The PNGs are no longer named by any texture; take them out of the file too.
        for i in (0..first_ktx2).rev() {
            doc["images"].as_array_mut().unwrap().remove(i);
        }
        for texture in doc["textures"].as_array_mut().unwrap() {
            let source = texture["extensions"]["KHR_texture_basisu"]["source"].as_u64().unwrap();
            texture["extensions"]["KHR_texture_basisu"]["source"] = (source - first_ktx2 as u64).into();
        }
    }
    std::fs::write(&gltf_path, serde_json::to_vec_pretty(&doc).unwrap()).unwrap();
    gltf_path
}

fn render(file: &Path, png: &Path, transcode: &str) -> std::process::Output {
    let (file, png) = (file.to_str().unwrap(), png.to_str().unwrap());
    common::blinn(&["render", file, "-o", png, "--width", "240", "--height", "180", "--transcode", transcode])
}

/// The samples with their textures as ETC1S and UASTC KTX2 render like the PNG originals,
/// as BC7 (the default on a device that samples it) and as RGBA8. ETC1S is the lossier
/// codec (a few bits per texel); measured FLIP values are printed, and the bound is
/// stated with them in docs/textures.md.
#[test]
fn basisu_samples_render_like_the_originals() {
    let dir = common::scratch_dir("ktx2-samples");
    for name in ["BoxTextured", "Duck"] {
        let original =
            Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("assets/gltf-samples/{name}/glTF/{name}.gltf"));
        let reference = dir.join(format!("{name}.png"));
        let run = render(&original, &reference, "auto");
        assert!(run.status.success(), "{name}: {}", String::from_utf8_lossy(&run.stderr));
        for (codec, bound) in [(Codec::Etc1s, 0.05), (Codec::Uastc, 0.02)] {
            for fallback in [true, false] {
                let file = basisu_copy(name, &dir, codec, fallback);
                for transcode in ["auto", "rgba8"] {
                    let out = file.with_file_name(format!("render-{transcode}.png"));
                    let run = render(&file, &out, transcode);
                    assert!(run.status.success(), "{}: {}", file.display(), String::from_utf8_lossy(&run.stderr));
                    let error = common::png_flip(&reference, &out);
                    println!("{name} {codec:?} fallback={fallback} --transcode {transcode}: FLIP {error:.4}");
                    assert!(error < bound, "{name} {codec:?} {transcode}: FLIP {error} against the PNG original");
                }
            }
        }
    }
}

/// Level k of a 64x64 image, a solid colour that says which level it is.
fn level_colour(level: usize) -> [u8; 4] {
    [[230, 30, 30, 255], [30, 200, 30, 255], [30, 30, 230, 255], [230, 230, 30, 255]][level.min(3)]
}

fn solid_levels() -> Vec<(Vec<u8>, u32, u32)> {
    (0..7).map(|l| (level_colour(l).repeat(1 << (2 * (6 - l))), 64 >> l, 64 >> l)).collect()
}

/// A 2x2 quad, its emissive texture the KTX2 image, seen from 9.66 units with a 45 degree
/// field of view at 64x64 pixels: 64 / (2 x 9.66 x tan 22.5) = 8 pixels a unit, so the
/// 64 texels span 16 pixels, 4 texels a pixel, and trilinear filtering reads level 2.
fn far_quad_scene(image: ImageData) -> Scene {
    let quad = common::quad_mesh(common::UPRIGHT_UVS);
    let material = Material {
        emissive: Vec3::ONE,
        emissive_texture: Some(TextureRef::new(0, 0)),
        ..Material::blinn_phong("levels", Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 1.0)
    };
    Scene {
        name: "own levels".into(),
        meshes: vec![quad],
        materials: vec![material],
        images: vec![image],
        textures: vec![Texture { name: "levels".into(), image: 0, srgb: false, sampler: SamplerDesc::default() }],
        instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
        camera: Some(Camera::look_at(Vec3::new(0.0, 0.0, 9.66), Vec3::ZERO, 45.0, 0.1)),
        ..Scene::default()
    }
}

/// A KTX2's own mip levels are used as they are: each level of this file is a different
/// solid colour, which no chain built from level 0 (all red) could give. The plan builds no
/// chain for it and says why, the GPU image has the file's levels, and the minified quad
/// shows level 2's blue, as BC7 and as RGBA8.
#[test]
fn a_ktx2_textures_own_levels_are_used_as_they_are() {
    for codec in [Codec::Etc1s, Codec::Uastc] {
        let file = ktx2(&solid_levels(), codec, false, false);
        let image = blinn::scene::gltf::decode_image("levels.ktx2", &file).unwrap();
        assert_eq!(image.own_levels(), 7, "{codec:?}");
        for (l, level) in image.own_mips.iter().enumerate() {
            let want = level_colour(l + 1);
            let got = &level.rgba8[..4];
            let close = got.iter().zip(want).all(|(&g, w)| (i32::from(g) - i32::from(w)).abs() <= 8);
            assert!(close, "{codec:?} level {}: {got:?}, the file says {want:?}", l + 1);
        }
        let scene = far_quad_scene(image);
        let settings = Settings { width: 64, height: 64, shadows: ShadowFilter::Off, ..Settings::default() };
        let plan = FramePlan::build(&scene, &settings, &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
        assert!(!plan.once.iter().any(|p| p.kind == PassKind::Mips(MipTarget::Textures)), "{codec:?}: {plan:?}");
        let why = plan.skipped.iter().find(|s| s.effect == "mip chain").expect("the plan says why no chain is built");
        assert!(why.reason.contains("its own 7 mip levels"), "{}", why.reason);

        let ctx = common::validated_context();
        for transcode in [Transcode::Bc7, Transcode::Rgba8] {
            let settings = Settings { transcode, ..settings.clone() };
            let mut renderer = blinn::renderer::Renderer::new(&ctx, &scene, &settings).unwrap();
            assert_eq!(renderer.texture_levels()[0].1, 7, "{codec:?} {transcode:?}");
            let format = renderer.texture_images()[0].format();
            let bc7 = format == ash::vk::Format::BC7_UNORM_BLOCK;
            assert_eq!(bc7, transcode == Transcode::Bc7, "{codec:?} {transcode:?}: {format:?}");
            let frame = renderer.render().unwrap();
            // Linear emissive (0.12, 0.12, 0.9) for level 2; level 1 is green, level 3 yellow.
            let centre = &frame.rgba[(32 * 64 + 32) * 4..][..3];
            assert!(centre[2] > 0.6 && centre[0] < 0.3 && centre[1] < 0.3, "{codec:?} {transcode:?}: {centre:?}");
        }
        common::assert_validation_clean(ctx);
    }
}

/// Broken KTX2 data in a glTF is refused with exit 2 and a message naming the image.
#[test]
fn a_broken_ktx2_image_is_refused_with_its_name() {
    let dir = common::scratch_dir("ktx2-broken");
    let file = basisu_copy("BoxTextured", &dir, Codec::Uastc, false);
    let ktx = file.with_file_name("image0.ktx2");
    let bytes = std::fs::read(&ktx).unwrap();
    std::fs::write(&ktx, &bytes[..bytes.len() / 2]).unwrap();
    let out = file.with_file_name("broken.png");
    let run = render(&file, &out, "auto");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("images[0]") && stderr.contains("KTX2"), "{stderr}");
    assert!(!out.exists(), "a refused file leaves no output");
}

/// One level down: the mean of each 2x2 block of every face (a side of 1 stays 1).
fn box_down(level: &[[f32; 3]], (w, h): (u32, u32), faces: usize) -> Vec<[f32; 3]> {
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let per_face = (w * h) as usize;
    let mut out = Vec::with_capacity(nw as usize * nh as usize * faces);
    for f in 0..faces {
        let face = &level[f * per_face..][..per_face];
        for y in 0..nh {
            for x in 0..nw {
                let mut sum = [0.0f32; 3];
                let (xs, ys) = ([2 * x, (2 * x + 1).min(w - 1)], [2 * y, (2 * y + 1).min(h - 1)]);
                for sy in ys {
                    for sx in xs {
                        let t = face[(sy * w + sx) as usize];
                        (0..3).for_each(|c| sum[c] += t[c] / 4.0);
                    }
                }
                out.push(sum);
            }
        }
    }
    out
}

/// The full chain of `base` (every face of a level after the other), level 0 first.
fn box_chain(base: Vec<[f32; 3]>, (w, h): (u32, u32), faces: usize) -> Vec<Vec<[f32; 3]>> {
    let mut levels = vec![base];
    let (mut lw, mut lh) = (w, h);
    while lw > 1 || lh > 1 {
        let next = box_down(levels.last().unwrap(), (lw, lh), faces);
        (lw, lh) = ((lw / 2).max(1), (lh / 2).max(1));
        levels.push(next);
    }
    levels
}

/// An RGBA16F (97) or RGBA32F (109) KTX2 of `levels`, alpha 1.
fn float_file(levels: &[Vec<[f32; 3]>], (w, h): (u32, u32), faces: u32, half: bool) -> Vec<u8> {
    let bytes: Vec<Vec<u8>> = levels
        .iter()
        .map(|level| {
            let channels = level.iter().flat_map(|t| [t[0], t[1], t[2], 1.0]);
            if half {
                channels.flat_map(|c| half::f16::from_f32(c).to_le_bytes()).collect()
            } else {
                channels.flat_map(f32::to_le_bytes).collect()
            }
        })
        .collect();
    ktx2_write::float_ktx2(if half { 97 } else { 109 }, w, h, faces, &bytes).unwrap()
}

/// An environment as its source file loads: every face's texels one after the other.
struct EnvTexels {
    path: PathBuf,
    texels: Vec<[f32; 3]>,
    side: (u32, u32),
    faces: u32,
}

/// The two environments the tests have, as loaded from their PNG/HDR sources: the 1024x512
/// lat-long HDR and the six 512x512 Yokohama faces.
fn environment_sources() -> [EnvTexels; 2] {
    use blinn::scene::environment::EnvSource;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    [root.join("env/chinese_garden_1k.hdr"), root.join("cubemaps/Yokohama3")].map(|path| {
        let (env, _) = blinn::scene::environment_files::load(&path).unwrap();
        match env.source {
            EnvSource::LatLong { width, height, texels } => EnvTexels { path, texels, side: (width, height), faces: 1 },
            EnvSource::Faces { size, faces } => {
                EnvTexels { path, texels: faces.concat(), side: (size, size), faces: 6 }
            }
        }
    })
}

/// `--env FILE.ktx2`, a lat-long map (RGBA32F) or a cube (RGBA16F) with its own levels: the
/// GPU image holds exactly the file's levels (each scaled here by its level number, which no
/// chain built from level 0 could give), the plan builds no chain for it and says why, and
/// with a faithful 2x2 box chain the mirror scene renders like the HDR/PNG source whose
/// chain blinn builds.
#[test]
fn ktx2_environments_bring_their_own_levels() {
    let dir = common::scratch_dir("ktx2-env");
    let ctx = common::validated_context();
    for EnvTexels { path: source, texels: base, side, faces } in environment_sources() {
        let cube = faces == 6;
        let levels = box_chain(base, side, faces as usize);
        let marked: Vec<Vec<[f32; 3]>> =
            levels.iter().enumerate().map(|(l, v)| v.iter().map(|t| t.map(|c| c * (1 + l) as f32)).collect()).collect();
        let marked_file = dir.join(if cube { "marked-cube.ktx2" } else { "marked-lat-long.ktx2" });
        std::fs::write(&marked_file, float_file(&marked, side, faces, cube)).unwrap();
        let (env, _) = blinn::scene::environment_files::load(&marked_file).unwrap();
        assert_eq!(env.own_levels() as usize, levels.len(), "{}", source.display());
        let mut scene = blinn::scene::builtin::load("mirror").unwrap();
        scene.environment = Some(env);
        let settings = Settings { width: 64, height: 36, ..Settings::default() };
        let plan = FramePlan::build(&scene, &settings, &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
        let own_chain = PassKind::Mips(if cube { MipTarget::EnvCube } else { MipTarget::EnvLatLong });
        assert!(!plan.once.iter().any(|p| p.kind == own_chain), "{}: {:?}", source.display(), plan.once);
        let why = plan.skipped.iter().map(|s| s.reason.as_str()).find(|r| r.contains("environment")).unwrap_or("");
        assert!(why.contains(&format!("its own {} mip levels", levels.len())), "{why}");

        let renderer = blinn::renderer::Renderer::new(&ctx, &scene, &settings).unwrap();
        let (cube_image, lat_long_image) = renderer.environment_images();
        let image = if cube { cube_image } else { lat_long_image }.expect("the plan uses the source's image");
        assert_eq!(image.mip_levels() as usize, levels.len());
        let level = 3;
        let read =
            blinn::gpu::readback::Readback::read_level_now(&ctx, image, level as u32).unwrap().rgba_f32().unwrap();
        let want = &marked[level];
        assert_eq!(read.len(), want.len() * 4);
        let worst = read
            .chunks_exact(4)
            .zip(want)
            .map(|(g, w)| (0..3).map(|c| (g[c] - w[c]).abs() / w[c].max(1e-3)).fold(0.0, f32::max));
        let worst = worst.fold(0.0, f32::max);
        assert!(worst < 2e-3, "{}: level {level} differs from the file's by {worst} (relative)", source.display());
        drop(renderer);

        let faithful = dir.join(if cube { "cube.ktx2" } else { "lat-long.ktx2" });
        std::fs::write(&faithful, float_file(&levels, side, faces, cube)).unwrap();
        let render = |env: &Path, png: &Path| {
            let (env, png) = (env.to_str().unwrap(), png.to_str().unwrap());
            let run = common::blinn(&[
                "render",
                "builtin:mirror",
                "--env",
                env,
                "-o",
                png,
                "--width",
                "240",
                "--height",
                "135",
            ]);
            assert!(run.status.success(), "{env}: {}", String::from_utf8_lossy(&run.stderr));
        };
        let (a, b) = (faithful.with_extension("source.png"), faithful.with_extension("png"));
        render(&source, &a);
        render(&faithful, &b);
        let error = common::png_flip(&a, &b);
        println!("{}: FLIP {error:.5} between the source and its KTX2", source.display());
        assert!(error < 0.01, "{}: FLIP {error}", source.display());
    }
    common::assert_validation_clean(ctx);
}

/// An 8-bit sRGB KTX2 cube (the wgpu skybox's own) is sampled as stored: the GPU cube is
/// R8G8B8A8_SRGB with the file's levels and codes (alpha made opaque), the plan lists it at
/// its 4 bytes a texel, and the mirror scene under it renders to within one code of the
/// same texels as RGBA16F, the format every other environment has.
#[test]
fn an_eight_bit_ktx2_cube_is_sampled_as_stored() {
    use blinn::scene::environment::EnvSource;
    let dir = common::scratch_dir("ktx2-env-rgba8");
    let ctx = common::validated_context();
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/peers/wgpu/skybox/rgba8.ktx2");
    let (env, _) = blinn::scene::environment_files::load(&file).unwrap();
    let codes = env.rgba8.clone().expect("an 8-bit cube keeps its codes");
    assert!(codes.srgb);
    let EnvSource::Faces { size, faces } = &env.source else { panic!("the file is a cube") };
    let size = *size;
    let levels: Vec<Vec<[f32; 3]>> = std::iter::once(faces.concat()).chain(env.own_mips.iter().cloned()).collect();
    assert!(levels.len() > 3, "the file carries its own chain");

    let mut scene = blinn::scene::builtin::load("mirror").unwrap();
    scene.environment = Some(env);
    let settings = Settings { width: 64, height: 36, ..Settings::default() };
    let plan = FramePlan::build(&scene, &settings, &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
    let planned = blinn::plan::report::resources(&plan, &scene);
    let cube = planned.iter().find(|r| r.name == "environment cube").expect("the plan lists the cube");
    assert_eq!(cube.format, "RGBA8 sRGB");
    let renderer = blinn::renderer::Renderer::new(&ctx, &scene, &settings).unwrap();
    let image = renderer.environment_images().0.expect("the plan uses the cube");
    assert_eq!(image.format(), ash::vk::Format::R8G8B8A8_SRGB);
    assert_eq!(image.mip_levels() as usize, levels.len());
    // Level 2 as read back is the file's own level 2, byte for byte.
    let level_bytes = |l: usize| 6 * ((size >> l).max(1) as usize).pow(2) * 4;
    let offset: usize = (0..2).map(level_bytes).sum();
    let read = blinn::gpu::readback::Readback::read_level_now(&ctx, image, 2).unwrap().rgba8().unwrap();
    assert!(read == codes.bytes[offset..offset + level_bytes(2)], "level 2 differs from the file's codes");
    drop(renderer);

    let as_half = dir.join("as-half.ktx2");
    std::fs::write(&as_half, float_file(&levels, (size, size), 6, true)).unwrap();
    let render = |env: &Path, png: &Path| {
        let (env, png) = (env.to_str().unwrap(), png.to_str().unwrap());
        let args = ["render", "builtin:mirror", "--env", env, "-o", png, "--width", "240", "--height", "135"];
        let run = common::blinn(&args);
        assert!(run.status.success(), "{env}: {}", String::from_utf8_lossy(&run.stderr));
    };
    let (a, b) = (dir.join("rgba8.png"), dir.join("half.png"));
    render(&file, &a);
    render(&as_half, &b);
    let codes = |png: &Path| image::open(png).unwrap().into_rgb8().into_raw();
    let (eight, half) = (codes(&a), codes(&b));
    let worst = eight.iter().zip(&half).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
    let off = eight.iter().zip(&half).filter(|(x, y)| x != y).count();
    println!("{off} of {} codes differ, by at most {worst}", eight.len());
    // The half floats round the decoded codes once, and the sampler decodes them itself:
    // the frames' codes may differ by that rounding, not more. (A mean FLIP would not say
    // it: near the mirror's sharp reflections one code weighs 0.01.)
    assert!(worst <= 1, "codes differ by {worst}");
    common::assert_validation_clean(ctx);
}

/// KTX2 environments blinn cannot read are refused with exit 2 and what is wrong.
#[test]
fn unreadable_ktx2_environments_are_refused() {
    let dir = common::scratch_dir("ktx2-env-bad");
    let level = |n: usize, bytes: usize| vec![0x3cu8; n * bytes];
    let cases: [(&str, Vec<u8>, &str); 4] = [
        ("basis.ktx2", ktx2(&solid_levels()[..1], Codec::Uastc, false, false), "no texel format"),
        ("not-square.ktx2", ktx2_write::float_ktx2(97, 8, 8, 1, &[level(64, 8)]).unwrap(), "2:1"),
        ("truncated.ktx2", ktx2_write::float_ktx2(97, 16, 8, 1, &[level(128, 8)]).unwrap()[..100].to_vec(), "KTX2"),
        ("garbage.ktx2", b"not a ktx2 file at all".to_vec(), "not a readable KTX2"),
    ];
    for (name, bytes, says) in cases {
        let file = dir.join(name);
        std::fs::write(&file, bytes).unwrap();
        let out = dir.join(format!("{name}.png"));
        let run =
            common::blinn(&["render", "builtin:mirror", "--env", file.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{name}: {stderr}");
        assert!(stderr.contains(name) && stderr.contains(says), "{name}: {stderr}");
        assert!(!out.exists(), "{name}: a refused file leaves no output");
    }
}

/// Damaged KTX2 files never panic the readers blinn uses (`basisu` for textures, `ktx2` for
/// environments): byte flips, runs of 0xFF and truncations of an ETC1S, a UASTC and an
/// RGBA16F cube file, each decoded in-process. Seeded, so a failure replays; the seed and the
/// case are in the message. basisu 0.1 itself panics on some of these; blinn catches it,
/// and a render of such a file exits 2 with a message and no panic on stderr.
#[test]
fn damaged_ktx2_files_are_errors_not_panics() {
    let levels = solid_levels();
    let cube = float_file(&box_chain(vec![[0.5, 0.25, 2.0]; 6 * 16], (4, 4), 6), (4, 4), 6, true);
    let files = [ktx2(&levels, Codec::Etc1s, true, false), ktx2(&levels, Codec::Uastc, false, false), cube];
    let dir = common::scratch_dir("ktx2-damaged");
    let seed: u64 = std::env::var("BLINN_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0x6b74_7832);
    let mut transcoder_gave_up = None;
    let mut state = seed;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for (f, original) in files.iter().enumerate() {
        for case in 0..400 {
            let mut bytes = original.clone();
            let at = (next() as usize) % bytes.len();
            match case % 4 {
                0 => bytes[at] ^= 1 << (next() % 8),
                1 => bytes.truncate(at),
                2 => bytes[at..].iter_mut().take(1 + (next() % 8) as usize).for_each(|b| *b = 0xFF),
                _ => bytes[at] = next() as u8,
            }
            let path = dir.join(format!("case{f}-{case}.ktx2"));
            let result = std::panic::catch_unwind(|| {
                if f == 2 {
                    std::fs::write(&path, &bytes).unwrap();
                    blinn::scene::environment_files::load(&path).map(|_| ()).map_err(|e| e.to_string())
                } else {
                    blinn::scene::gltf::decode_image("t", &bytes).map(|_| ())
                }
            });
            assert!(result.is_ok(), "seed {seed}: file {f} case {case} (byte {at}) panicked");
            if let Ok(Err(e)) = &result {
                if e.contains("gave up") && transcoder_gave_up.is_none() {
                    transcoder_gave_up = Some(bytes);
                }
            }
        }
    }
    let Some(bytes) = transcoder_gave_up else {
        // basisu 0.1's panic is an integer overflow (src/scene/basis.rs), which only a build
        // with overflow checks raises: the dev profile, which CI runs. Built with --release,
        // the same cases come back as errors or pixels, and the loop above has checked that
        // none of them panics.
        if cfg!(debug_assertions) {
            panic!("seed {seed}: no case made the transcoder give up");
        }
        println!("seed {seed}: built without overflow checks, no case made the transcoder give up");
        return;
    };
    let file = basisu_copy("BoxTextured", &dir, Codec::Etc1s, false);
    std::fs::write(file.with_file_name("image0.ktx2"), bytes).unwrap();
    let out = file.with_file_name("out.png");
    let run = render(&file, &out, "auto");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("images[0]") && !stderr.contains("panicked"), "{stderr}");
}
