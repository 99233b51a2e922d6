//! EXT_texture_webp: a texture's WebP image is read in preference to its PNG fallback (and
//! blinn says so), lossless WebP with alpha decodes to its exact texels, lossy WebP from
//! libwebp's own encoder (cwebp) stays close to the image it was made from, a file that
//! requires the extension and has no fallback loads, and damaged WebP data is refused with
//! exit 2 naming the image. Every file written here passes the Khronos glTF-Validator.

mod common;

use blinn::scene::gltf::packed::PackedGltf;
use blinn::scene::gltf::{load, LoadOptions};
use serde_json::{json, Value};
use std::io::Cursor;
use std::path::{Path, PathBuf};

const SIDE: u32 = 8;

/// An 8x8 RGBA image: a colour gradient with alpha falling along y (alpha 255 to 31).
fn gradient() -> image::RgbaImage {
    image::RgbaImage::from_fn(SIDE, SIDE, |x, y| {
        image::Rgba([(x * 32) as u8, (y * 32) as u8, 200, (255 - y * 32) as u8])
    })
}

fn encoded(img: &image::RgbaImage, format: image::ImageFormat) -> Vec<u8> {
    let mut bytes = Vec::new();
    img.write_to(&mut Cursor::new(&mut bytes), format).unwrap();
    bytes
}

/// A quad with UVs, unlit, its base colour the texture: `images` are (bytes, mime type), in
/// the binary chunk; `texture` the texture object.
fn quad_glb(images: &[(Vec<u8>, &str)], texture: Value, required: bool) -> Vec<u8> {
    let floats = |v: &[f32]| v.iter().flat_map(|f| f.to_le_bytes()).collect::<Vec<u8>>();
    let mut parts = vec![
        floats(&[-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0]),
        floats(&[0.0, 0.0, 1.0].repeat(4)),
        floats(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]),
        [0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()).collect(),
    ];
    parts.extend(images.iter().map(|(bytes, _)| bytes.clone()));
    let mut extensions = vec!["KHR_materials_unlit", "EXT_texture_webp"];
    extensions.sort();
    let doc = json!({
        "asset": { "version": "2.0" },
        "extensionsUsed": extensions,
        "extensionsRequired": if required { json!(["EXT_texture_webp"]) } else { json!([]) },
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0] },
            { "bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3" },
            { "bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2" },
            { "bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR" }
        ],
        "images": images.iter().enumerate().map(|(i, (_, mime))| json!({ "bufferView": 4 + i, "mimeType": mime })).collect::<Vec<_>>(),
        "samplers": [{ "magFilter": 9728, "minFilter": 9728 }],
        "textures": [texture],
        "materials": [{
            "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 }, "metallicFactor": 0.0 },
            "extensions": { "KHR_materials_unlit": {} }
        }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2 }, "indices": 3, "material": 0 }] }],
        "nodes": [{ "mesh": 0 }],
        "scenes": [{ "nodes": [0] }],
        "scene": 0
    });
    let mut doc = doc;
    if !required {
        doc.as_object_mut().unwrap().remove("extensionsRequired");
    }
    // The project's own GLB writer: the parts become buffer views 0.., in order.
    let mut glb = PackedGltf { json: doc, bin: Vec::new() };
    for part in &parts {
        glb.push_view(part, None);
    }
    glb.to_glb()
}

fn write_valid(dir: &Path, name: &str, glb: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, glb).unwrap();
    let (errors, warnings, report) = common::gltf_validate(&path);
    assert_eq!((errors, warnings), (0, 0), "{name}: {report}");
    path
}

/// The texels of the one image the file's one texture samples.
fn texture_texels(path: &Path) -> (Vec<u8>, Vec<String>) {
    let loaded = load(path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let scene = loaded.scene;
    assert_eq!(scene.textures.len(), 1);
    (scene.images[scene.textures[0].image].rgba8.clone(), loaded.warnings)
}

#[test]
fn the_webp_image_is_read_before_the_fallback_and_lossless_keeps_every_texel() {
    let dir = common::scratch_dir("gltf-webp");
    let img = gradient();
    let fallback = image::RgbaImage::from_pixel(SIDE, SIDE, image::Rgba([255, 0, 0, 255]));
    let texture = json!({ "source": 0, "sampler": 0, "extensions": { "EXT_texture_webp": { "source": 1 } } });
    let images = [
        (encoded(&fallback, image::ImageFormat::Png), "image/png"),
        (encoded(&img, image::ImageFormat::WebP), "image/webp"),
    ];
    let path = write_valid(&dir, "with-fallback.glb", &quad_glb(&images, texture, false));
    let (texels, warnings) = texture_texels(&path);
    assert_eq!(texels, img.as_raw().as_slice(), "lossless WebP, alpha included, decodes exactly");
    let said: Vec<&String> = warnings.iter().filter(|w| w.contains("EXT_texture_webp")).collect();
    assert_eq!(said.len(), 1, "{warnings:?}");
    assert!(said[0].contains("1 texture(s)") && said[0].contains("fallback"), "{}", said[0]);
    // It renders: the unlit quad's centre shows the WebP's colours, not the red fallback.
    let settings = blinn::settings::Settings { width: 32, height: 32, ..Default::default() };
    let loaded = load(&path, &LoadOptions::default()).unwrap();
    let frame = common::render(&loaded.scene, &settings);
    let centre = ((16 * 32 + 16) * 4) as usize;
    assert!(frame.rgba[centre + 2] > frame.rgba[centre], "{:?}", &frame.rgba[centre..centre + 4]);

    // Required, without a fallback: the WebP is the only image.
    let texture = json!({ "sampler": 0, "extensions": { "EXT_texture_webp": { "source": 0 } } });
    let images = [(encoded(&img, image::ImageFormat::WebP), "image/webp")];
    let path = write_valid(&dir, "required.glb", &quad_glb(&images, texture, true));
    let (texels, warnings) = texture_texels(&path);
    assert_eq!(texels, img.as_raw().as_slice());
    assert!(!warnings.iter().any(|w| w.contains("fallback")), "no fallback to speak of: {warnings:?}");
}

/// Lossy WebP as libwebp's cwebp writes it (quality 90, alpha kept): within 2 codes of the
/// source per channel on average (measured 0.91 with cwebp 1.2.4).
#[test]
fn lossy_webp_from_cwebp_decodes_close_to_its_source() {
    let dir = common::scratch_dir("gltf-webp-lossy");
    let img = image::RgbaImage::from_fn(64, 64, |x, y| {
        image::Rgba([(x * 4) as u8, (y * 4) as u8, ((x + y) * 2) as u8, 255 - y as u8])
    });
    let png = dir.join("source.png");
    img.save(&png).unwrap();
    let webp = dir.join("lossy.webp");
    let run = std::process::Command::new("cwebp")
        .args(["-quiet", "-q", "90", "-exact", png.to_str().unwrap(), "-o", webp.to_str().unwrap()])
        .status()
        .unwrap_or_else(|e| panic!("cwebp (Debian's webp package, installed by `scripts/install-deps test`): {e}"));
    assert!(run.success());
    let bytes = std::fs::read(&webp).unwrap();
    assert_eq!(&bytes[12..16], b"VP8X", "an extended (lossy with alpha) WebP");
    let texture = json!({ "sampler": 0, "extensions": { "EXT_texture_webp": { "source": 0 } } });
    let path = write_valid(&dir, "lossy.glb", &quad_glb(&[(bytes, "image/webp")], texture, true));
    let (texels, _) = texture_texels(&path);
    let error: f64 =
        texels.iter().zip(img.as_raw()).map(|(a, b)| f64::from(a.abs_diff(*b))).sum::<f64>() / texels.len() as f64;
    println!("lossy WebP q90: mean {error:.2} codes from the source");
    assert!(error < 2.0, "mean {error} codes");
}

#[test]
fn damaged_webp_data_exits_2_naming_the_image() {
    let dir = common::scratch_dir("gltf-webp-damaged");
    let mut webp = encoded(&gradient(), image::ImageFormat::WebP);
    webp.truncate(webp.len() / 2);
    let texture = json!({ "sampler": 0, "extensions": { "EXT_texture_webp": { "source": 0 } } });
    let path = dir.join("truncated.glb");
    std::fs::write(&path, quad_glb(&[(webp, "image/webp")], texture, true)).unwrap();
    let out = dir.join("out.png");
    let run = common::blinn(&["render", path.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("images[0]") && !stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists());
}
