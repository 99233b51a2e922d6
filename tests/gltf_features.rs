//! glTF features checked on small files written by the test: data: URI buffers, .glb,
//! `extras.blinn_phong` taken exactly, KHR_lights_punctual with range, scene ambient extras,
//! perspective and orthographic cameras, triangle strips, non-indexed and sparse geometry.
//! Pixels are compared with the f64 reference where the value is known exactly.

mod common;

use blinn::reference::blinn_phong::{shade, RefLight, RefMaterial};
use blinn::reference::raycast::{intersect_triangle, pixel_ray};
use blinn::scene::gltf::{load, LoadOptions};
use blinn::scene::Scene;
use blinn::settings::{Settings, TargetFormat};
use glam::{DVec3, Vec3};
use serde_json::{json, Value};
use std::path::Path;

const SIZE: u32 = 96;

fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ALPHABET[((n >> (18 - 6 * i)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn floats(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// A 2x2 quad at z = 0 facing +Z as 4 vertices (positions then normals), indices 0 1 2 0 2 3.
fn quad_buffer() -> Vec<u8> {
    let positions = [-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0];
    let normals = [0.0, 0.0, 1.0].repeat(4);
    let mut bytes = floats(&positions);
    bytes.extend(floats(&normals));
    bytes.extend([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()));
    bytes
}

/// The document: the quad, a Blinn-Phong material in extras, a point light with a range 3
/// above and in front of it, a camera node at z = 3 (perspective or orthographic).
fn quad_document(buffer_uri: Option<String>, camera: Value) -> Value {
    let mut buffer = json!({ "byteLength": 108 });
    if let Some(uri) = buffer_uri {
        buffer["uri"] = json!(uri);
    }
    json!({
        "asset": { "version": "2.0" },
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": { "KHR_lights_punctual": { "lights": [
            { "type": "point", "color": [1.0, 0.9, 0.8], "intensity": 6.0, "range": 5.0 }
        ] } },
        "scene": 0,
        "scenes": [{ "nodes": [0, 1, 2], "extras": { "blinn": { "ambient": [0.05, 0.04, 0.03] } } }],
        "nodes": [
            { "mesh": 0 },
            { "translation": [0.3, 0.6, 1.2], "extensions": { "KHR_lights_punctual": { "light": 0 } } },
            { "translation": [0.0, 0.0, 3.0], "camera": 0 }
        ],
        "cameras": [camera],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0, "NORMAL": 1 }, "indices": 2, "material": 0 }] }],
        "materials": [{
            "pbrMetallicRoughness": { "baseColorFactor": [0.1, 0.9, 0.1, 1.0], "metallicFactor": 1.0 },
            "extras": { "blinn_phong": { "ka": [0.3, 0.2, 0.1], "kd": [0.6, 0.4, 0.2], "ks": [0.5, 0.5, 0.5], "shininess": 24.0 } }
        }],
        "buffers": [buffer],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": 48 },
            { "buffer": 0, "byteOffset": 48, "byteLength": 48 },
            { "buffer": 0, "byteOffset": 96, "byteLength": 12 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0] },
            { "bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3" },
            { "bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR" }
        ]
    })
}

fn perspective() -> Value {
    json!({ "type": "perspective", "perspective": { "yfov": 0.8, "znear": 0.1 } })
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// A .glb holding `doc` (without a buffer URI) and `bin`.
fn glb(doc: &Value, bin: &[u8]) -> Vec<u8> {
    let mut json = serde_json::to_vec(doc).unwrap();
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    let mut bin = bin.to_vec();
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::new();
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(json);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(bin);
    out
}

fn render(path: &Path) -> (Scene, Vec<f32>) {
    let loaded = load(path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let settings = Settings { width: SIZE, height: SIZE, target_format: TargetFormat::Rgba32F, ..Settings::default() };
    let frame = common::render(&loaded.scene, &settings);
    (loaded.scene, frame.rgba)
}

/// Max relative error of the quad's interior pixels against f64 Blinn-Phong with the
/// material, light, ambient and camera exactly as the file states them.
fn quad_error(rgba: &[f32], scene: &Scene) -> (f64, usize) {
    let extras =
        RefMaterial { ka: DVec3::new(0.3, 0.2, 0.1), kd: DVec3::new(0.6, 0.4, 0.2), ks: DVec3::splat(0.5), p: 24.0 };
    quad_error_with(rgba, scene, &extras)
}

/// As quad_error, for the given material.
fn quad_error_with(rgba: &[f32], scene: &Scene, material: &RefMaterial) -> (f64, usize) {
    let light = RefLight {
        kind: blinn::reference::blinn_phong::RefLightKind::Point(DVec3::new(0.3, 0.6, 1.2)),
        radiance: DVec3::new(1.0, 0.9, 0.8) * 6.0,
        range: Some(5.0),
        attenuation: Default::default(),
    };
    let ambient = DVec3::new(0.05, 0.04, 0.03);
    let camera = scene.camera.expect("the file's camera");
    assert_eq!(camera.eye, Vec3::new(0.0, 0.0, 3.0));
    let corners = [
        DVec3::new(-1.0, -1.0, 0.0),
        DVec3::new(1.0, -1.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(-1.0, 1.0, 0.0),
    ];
    let (mut worst, mut pixels) = (0.0f64, 0);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (origin, dir) = pixel_ray(&camera, SIZE, SIZE, x, y);
            for tri in [[0, 1, 2], [0, 2, 3]] {
                let Some(hit) = intersect_triangle(origin, dir, tri.map(|i| corners[i])) else { continue };
                if hit.barycentric.iter().any(|&w| w < 0.01) {
                    continue;
                }
                let p = origin + dir * hit.t;
                let want = shade(p, DVec3::Z, origin, material, ambient, &[light]).to_array();
                let i = ((y * SIZE + x) * 4) as usize;
                for c in 0..3 {
                    worst = worst.max((f64::from(rgba[i + c]) - want[c]).abs() / want[c].max(1e-2));
                }
                pixels += 1;
            }
        }
    }
    (worst, pixels)
}

#[test]
fn data_uri_gltf_takes_extras_light_range_ambient_and_camera_exactly() {
    let dir = common::scratch_dir("gltf-data-uri");
    let uri = format!("data:application/octet-stream;base64,{}", base64(&quad_buffer()));
    let doc = quad_document(Some(uri), perspective());
    let path = write(&dir, "quad.gltf", &serde_json::to_vec_pretty(&doc).unwrap());
    let (scene, rgba) = render(&path);
    let (err, pixels) = quad_error(&rgba, &scene);
    println!("data-URI quad: {pixels} pixels, max relative error {err:.3e}");
    assert!(pixels > 1000 && err < 1e-4, "{pixels} pixels, error {err}");
}

#[test]
fn glb_and_external_bin_give_the_same_pixels_as_the_data_uri() {
    let dir = common::scratch_dir("gltf-glb");
    let bin = quad_buffer();
    let uri = format!("data:application/octet-stream;base64,{}", base64(&bin));
    let (_, from_uri) =
        render(&write(&dir, "a.gltf", &serde_json::to_vec(&quad_document(Some(uri), perspective())).unwrap()));
    write(&dir, "quad data.bin", &bin);
    let external = quad_document(Some("quad%20data.bin".into()), perspective());
    let (_, from_file) = render(&write(&dir, "b.gltf", &serde_json::to_vec(&external).unwrap()));
    let (_, from_glb) = render(&write(&dir, "c.glb", &glb(&quad_document(None, perspective()), &bin)));
    assert_eq!(from_uri, from_file);
    assert_eq!(from_uri, from_glb);
}

#[test]
fn an_orthographic_camera_shows_the_quad_at_its_true_size() {
    // xmag = ymag = 2: the view is 4 units wide, so the 2-unit quad covers the middle half.
    let dir = common::scratch_dir("gltf-ortho");
    let uri = format!("data:application/octet-stream;base64,{}", base64(&quad_buffer()));
    let camera =
        json!({ "type": "orthographic", "orthographic": { "xmag": 2.0, "ymag": 2.0, "znear": 0.1, "zfar": 10.0 } });
    let (_, rgba) = render(&write(&dir, "ortho.gltf", &serde_json::to_vec(&quad_document(Some(uri), camera)).unwrap()));
    let covered = |x: u32, y: u32| rgba[((y * SIZE + x) * 4 + 3) as usize] > 0.0;
    let row: Vec<u32> = (0..SIZE).filter(|&x| covered(x, SIZE / 2)).collect();
    let column: Vec<u32> = (0..SIZE).filter(|&y| covered(SIZE / 2, y)).collect();
    assert_eq!((row.first(), row.last()), (Some(&(SIZE / 4)), Some(&(3 * SIZE / 4 - 1))), "{row:?}");
    assert_eq!((column.first(), column.last()), (Some(&(SIZE / 4)), Some(&(3 * SIZE / 4 - 1))), "{column:?}");
}

/// The same quad as a triangle strip without indices, and as a sparse accessor over zeros:
/// both must cover exactly the pixels of the indexed triangle list.
#[test]
fn strips_non_indexed_and_sparse_geometry_match_the_indexed_quad() {
    let dir = common::scratch_dir("gltf-strip-sparse");
    let coverage = |rgba: &[f32]| rgba.chunks_exact(4).map(|p| p[3] > 0.0).collect::<Vec<_>>();
    let bin = quad_buffer();
    let uri = |b: &[u8]| format!("data:application/octet-stream;base64,{}", base64(b));
    let (_, reference) =
        render(&write(&dir, "list.gltf", &serde_json::to_vec(&quad_document(Some(uri(&bin)), perspective())).unwrap()));

    // Vertices in strip order (bottom-left, bottom-right, top-left, top-right): glTF builds
    // the triangles (0,1,2) and (1,3,2), both counter-clockwise.
    let strip_positions = floats(&[-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, -1.0, 1.0, 0.0, 1.0, 1.0, 0.0]);
    let mut strip_bin = strip_positions.clone();
    strip_bin.extend(floats(&[0.0, 0.0, 1.0].repeat(4)));
    strip_bin.extend([0u8; 12]);
    let mut strip = quad_document(Some(uri(&strip_bin)), perspective());
    strip["meshes"][0]["primitives"][0] =
        json!({ "attributes": { "POSITION": 0, "NORMAL": 1 }, "mode": 5, "material": 0 });
    let (_, from_strip) = render(&write(&dir, "strip.gltf", &serde_json::to_vec(&strip).unwrap()));
    assert_eq!(coverage(&from_strip), coverage(&reference), "the strip covers different pixels");

    // Positions as a sparse accessor with no buffer view: zeros, then all four replaced.
    let mut sparse_bin = bin.clone();
    let indices_offset = sparse_bin.len();
    sparse_bin.extend([0u8, 1, 2, 3]);
    let mut sparse = quad_document(Some(uri(&sparse_bin)), perspective());
    sparse["buffers"][0]["byteLength"] = json!(sparse_bin.len());
    sparse["bufferViews"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "buffer": 0, "byteOffset": indices_offset, "byteLength": 4 }));
    sparse["accessors"][0] = json!({
        "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0],
        "sparse": { "count": 4, "indices": { "bufferView": 3, "componentType": 5121 }, "values": { "bufferView": 0 } }
    });
    let (_, from_sparse) = render(&write(&dir, "sparse.gltf", &serde_json::to_vec(&sparse).unwrap()));
    assert_eq!(from_sparse, reference, "the sparse accessor gives different pixels");
}

#[test]
fn points_and_lines_are_skipped_with_one_warning_each() {
    let dir = common::scratch_dir("gltf-points-lines");
    let uri = format!("data:application/octet-stream;base64,{}", base64(&quad_buffer()));
    let mut doc = quad_document(Some(uri), perspective());
    let triangles = doc["meshes"][0]["primitives"][0].clone();
    let mut points = triangles.clone();
    points["mode"] = json!(0);
    let mut lines = triangles.clone();
    lines["mode"] = json!(1);
    doc["meshes"][0]["primitives"] = json!([triangles, points.clone(), points, lines]);
    let path = write(&dir, "mixed.gltf", &serde_json::to_vec(&doc).unwrap());
    let loaded = load(&path, &LoadOptions::default()).unwrap();
    assert_eq!(loaded.scene.instances.len(), 1, "only the triangles are drawn");
    let about = |what: &str| loaded.warnings.iter().filter(|w| w.contains(what)).count();
    assert_eq!((about("2 primitive(s) of points"), about("1 primitive(s) of lines")), (1, 1), "{:?}", loaded.warnings);
}

#[test]
fn emission_is_factor_times_emissive_strength() {
    let dir = common::scratch_dir("gltf-emissive");
    let uri = format!("data:application/octet-stream;base64,{}", base64(&quad_buffer()));
    let mut doc = quad_document(Some(uri), perspective());
    doc["extensionsUsed"] = json!(["KHR_lights_punctual", "KHR_materials_emissive_strength"]);
    doc["materials"][0] = json!({
        "emissiveFactor": [0.25, 0.5, 0.125],
        "extensions": { "KHR_materials_emissive_strength": { "emissiveStrength": 4.0 } },
        "extras": { "blinn_phong": { "ka": [0, 0, 0], "kd": [0, 0, 0], "ks": [0, 0, 0], "shininess": 1.0 } }
    });
    let (_, rgba) = render(&write(&dir, "glow.gltf", &serde_json::to_vec(&doc).unwrap()));
    let centre = ((SIZE / 2 * SIZE + SIZE / 2) * 4) as usize;
    assert_eq!(rgba[centre..centre + 3], [1.0, 2.0, 0.5]);
}

/// KHR_materials_unlit: the base colour exactly, whatever the light and the ambient say.
#[test]
fn unlit_materials_show_their_base_colour_alone() {
    let dir = common::scratch_dir("gltf-unlit");
    let uri = format!("data:application/octet-stream;base64,{}", base64(&quad_buffer()));
    let mut doc = quad_document(Some(uri), perspective());
    doc["extensionsUsed"] = json!(["KHR_lights_punctual", "KHR_materials_unlit"]);
    doc["extensionsRequired"] = json!(["KHR_materials_unlit"]);
    doc["materials"][0] = json!({
        "pbrMetallicRoughness": { "baseColorFactor": [0.25, 0.5, 0.125, 1.0], "metallicFactor": 0.0 },
        "extensions": { "KHR_materials_unlit": {} }
    });
    let (scene, rgba) = render(&write(&dir, "unlit.gltf", &serde_json::to_vec(&doc).unwrap()));
    assert!(!scene.lights.is_empty(), "the file's light is there, and ignored");
    let centre = ((SIZE / 2 * SIZE + SIZE / 2) * 4) as usize;
    assert_eq!(rgba[centre..centre + 3], [0.25, 0.5, 0.125]);
}

#[test]
fn spot_lights_take_position_direction_and_cones_from_their_node() {
    let dir = common::scratch_dir("gltf-spot");
    let uri = format!("data:application/octet-stream;base64,{}", base64(&quad_buffer()));
    let mut doc = quad_document(Some(uri), perspective());
    doc["extensions"]["KHR_lights_punctual"]["lights"][0] = json!({
        "type": "spot", "intensity": 5.0, "spot": { "innerConeAngle": 0.3, "outerConeAngle": 0.6 }
    });
    // Rotated 90 degrees about X: the node's -Z (where a spot shines) becomes -Y.
    let half = std::f32::consts::FRAC_PI_4;
    doc["nodes"][1] = json!({
        "translation": [0.0, 2.0, 0.0], "rotation": [-half.sin(), 0.0, 0.0, half.cos()],
        "extensions": { "KHR_lights_punctual": { "light": 0 } }
    });
    let path = write(&dir, "spot.gltf", &serde_json::to_vec(&doc).unwrap());
    let scene = load(&path, &LoadOptions::default()).unwrap().scene;
    let blinn::scene::LightKind::Spot { position, direction, inner_cone, outer_cone } = scene.lights[0].kind else {
        panic!("not a spot: {:?}", scene.lights[0].kind)
    };
    assert!((position - Vec3::new(0.0, 2.0, 0.0)).length() < 1e-6, "{position}");
    assert!((direction + Vec3::Y).length() < 1e-6, "the spot should shine down: {direction}");
    assert_eq!((inner_cone, outer_cone), (0.3, 0.6));
}

/// `extras.cast_shadows` and `extras.light_size` on a KHR_lights_punctual light; lights
/// without them cast shadows with the default size; bad values are bad input naming the light.
#[test]
fn light_extras_say_whether_and_how_a_light_casts_shadows() {
    let dir = common::scratch_dir("gltf-light-extras");
    let uri = format!("data:application/octet-stream;base64,{}", base64(&quad_buffer()));
    let mut doc = quad_document(Some(uri), perspective());
    doc["extensions"]["KHR_lights_punctual"]["lights"] = json!([
        { "type": "point", "intensity": 5.0, "extras": { "cast_shadows": false, "light_size": 0.25 } },
        { "type": "directional", "intensity": 2.0 },
        { "type": "spot", "spot": {}, "extras": { "blinn": { "falloff": "none", "cone": false } } }
    ]);
    doc["nodes"][2]["extensions"] = json!({ "KHR_lights_punctual": { "light": 1 } });
    doc["nodes"].as_array_mut().unwrap().push(json!({ "extensions": { "KHR_lights_punctual": { "light": 2 } } }));
    doc["scenes"][0]["nodes"] = json!([0, 1, 2, 3]);
    let path = write(&dir, "extras.gltf", &serde_json::to_vec(&doc).unwrap());
    let scene = load(&path, &LoadOptions::default()).unwrap().scene;
    let shadows: Vec<_> = scene.lights.iter().map(|l| (l.shadow.cast, l.shadow.size)).collect();
    assert_eq!(shadows, [(false, Some(0.25)), (true, None), (true, None)]);
    // extras.blinn.falloff and .cone: the third light has neither; the others keep glTF's.
    let attenuation: Vec<_> = scene.lights.iter().map(|l| (l.attenuation.inverse_square, l.attenuation.cone)).collect();
    assert_eq!(attenuation, [(true, true), (true, true), (false, false)]);

    for (extras, needle) in [
        (json!({ "cast_shadows": "no" }), "extras.cast_shadows must be true or false"),
        (json!({ "light_size": -1.0 }), "extras.light_size must be a positive number"),
        (json!({ "light_size": 0 }), "extras.light_size must be a positive number"),
        (json!({ "blinn": { "falloff": "linear" } }), "extras.blinn.falloff must be"),
        (json!({ "blinn": { "cone": 1 } }), "extras.blinn.cone must be true or false"),
    ] {
        doc["extensions"]["KHR_lights_punctual"]["lights"][0]["extras"] = extras;
        let path = write(&dir, "bad-extras.gltf", &serde_json::to_vec(&doc).unwrap());
        let message = match load(&path, &LoadOptions::default()) {
            Ok(_) => panic!("{needle}: loaded"),
            Err(e) => e.to_string(),
        };
        assert!(message.contains(needle), "{message}");
        assert!(message.contains("KHR_lights_punctual.lights[0]"), "{message}");
        assert!(matches!(load(&path, &LoadOptions::default()), Err(ref e) if e.exit_code() == 2), "{message}");
    }
}

/// Without extras, the metallic-roughness factors go through the shader's mapping rule; the
/// f64 reference applies the rule as src/scene/material.rs writes it.
#[test]
fn metallic_roughness_maps_to_blinn_phong_by_the_documented_rule() {
    let dir = common::scratch_dir("gltf-metal-rough");
    let uri = format!("data:application/octet-stream;base64,{}", base64(&quad_buffer()));
    let mut doc = quad_document(Some(uri), perspective());
    let (base, metallic, roughness) = (Vec3::new(0.8, 0.5, 0.2), 0.3, 0.45);
    doc["materials"][0] = json!({
        "pbrMetallicRoughness": { "baseColorFactor": [base.x, base.y, base.z, 1.0], "metallicFactor": metallic, "roughnessFactor": roughness }
    });
    let (scene, rgba) = render(&write(&dir, "mr.gltf", &serde_json::to_vec(&doc).unwrap()));
    let (ka, kd, ks, p) = blinn::scene::material::blinn_phong_from_metal_rough(base, metallic, roughness);
    let reference = RefMaterial { ka: ka.as_dvec3(), kd: kd.as_dvec3(), ks: ks.as_dvec3(), p: f64::from(p) };
    let (err, pixels) = quad_error_with(&rgba, &scene, &reference);
    println!("metallic-roughness quad (p = {p}): {pixels} pixels, max relative error {err:.3e}");
    assert!(pixels > 1000 && err < 1e-4, "{pixels} pixels, error {err}");
}

/// `extras.blinn_phong.height` is read as documented (texture, texCoord, scale, mode,
/// difference; the map linear), alone it leaves the glTF coefficients in place, and a bad
/// value is refused naming the field.
#[test]
fn height_map_extras_are_read_and_checked() {
    use blinn::scene::material::{HeightDifference, HeightMode};
    let dir = common::scratch_dir("gltf-height");
    let mut png = Vec::new();
    image::RgbaImage::from_pixel(2, 2, image::Rgba([128, 128, 128, 255]))
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let uri = format!("data:application/octet-stream;base64,{}", base64(&quad_buffer()));
    let mut doc = quad_document(Some(uri), perspective());
    doc["images"] = json!([{ "uri": format!("data:image/png;base64,{}", base64(&png)) }]);
    doc["textures"] = json!([{ "source": 0 }]);
    let height =
        json!({ "texture": { "index": 0, "texCoord": 1 }, "scale": 0.25, "mode": "both", "difference": "central" });
    doc["materials"][0]["extras"] = json!({ "blinn_phong": { "height": height } });
    let path = write(&dir, "height.gltf", &serde_json::to_vec(&doc).unwrap());
    let loaded = load(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let material = &loaded.scene.materials[0];
    let h = material.height.as_ref().expect("the height map");
    assert_eq!(
        (h.scale, h.mode, h.difference, h.texture.texcoord),
        (0.25, HeightMode::Both, HeightDifference::Central, 1)
    );
    assert!(!loaded.scene.textures[h.texture.texture].srgb, "a height map is data, read linearly");
    assert!(material.metal_rough.is_some(), "a blinn_phong holding only a height keeps the glTF material");

    for (field, value, says) in [
        ("texture", json!({ "index": 7 }), "texture 7 does not exist"),
        ("mode", json!("wobble"), "bump, displacement, both"),
        ("scale", json!("big"), "must be a finite number"),
        ("texture", json!({ "index": 0, "texCoord": 2 }), "must be 0 or 1"),
    ] {
        let mut bad = doc.clone();
        bad["materials"][0]["extras"]["blinn_phong"]["height"][field] = value;
        let path = write(&dir, "bad.gltf", &serde_json::to_vec(&bad).unwrap());
        let error = load(&path, &LoadOptions::default()).err().expect("refused").to_string();
        assert!(
            error.contains("materials[0]") && error.contains("extras.blinn_phong.height") && error.contains(says),
            "{error}"
        );
    }
}

/// `extras.blinn_phong.solid`: the pattern, its numbers, ramp and options are read; a bad
/// value is refused with the material and the field named.
#[test]
fn solid_texture_extras_are_read_and_checked() {
    use blinn::scene::solid::SolidPattern;
    let dir = common::scratch_dir("gltf-solid");
    let uri = format!("data:application/octet-stream;base64,{}", base64(&quad_buffer()));
    let mut doc = quad_document(Some(uri), perspective());
    let solid = json!({
        "pattern": "wood", "scale": 2.5, "octaves": 6, "lacunarity": 2.2, "gain": 0.4, "frequency": 3.0,
        "amplitude": 0.7, "colors": [[1, 0.5, 0], [0.2, 0.1, 0]], "specular": "pattern", "bump": 0.01
    });
    doc["materials"][0]["extras"] = json!({ "blinn_phong": { "solid": solid } });
    let path = write(&dir, "solid.gltf", &serde_json::to_vec(&doc).unwrap());
    let loaded = load(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let s = loaded.scene.materials[0].solid.as_ref().expect("the solid texture");
    assert_eq!(s.pattern, SolidPattern::Wood);
    assert_eq!((s.scale, s.octaves, s.lacunarity, s.gain, s.frequency, s.amplitude), (2.5, 6, 2.2, 0.4, 3.0, 0.7));
    assert_eq!(s.colors, [Vec3::new(1.0, 0.5, 0.0), Vec3::new(0.2, 0.1, 0.0)]);
    assert!(s.specular_from_pattern && s.bump == 0.01);
    for (field, value, says) in [
        ("pattern", json!("plaid"), "fbm, marble, wood, granite"),
        ("octaves", json!(33), "from 0 to 32"),
        ("scale", json!("big"), "must be a finite number"),
        ("colors", json!([]), "1 to 4 colours"),
        ("colors", json!([[1, 2]]), "1 to 4 colours"),
        ("specular", json!("shiny"), "\"constant\" or \"pattern\""),
    ] {
        let mut bad = doc.clone();
        bad["materials"][0]["extras"]["blinn_phong"]["solid"][field] = value;
        let path = write(&dir, "bad.gltf", &serde_json::to_vec(&bad).unwrap());
        let error = load(&path, &LoadOptions::default()).err().expect("refused").to_string();
        assert!(
            error.contains("materials[0]") && error.contains("extras.blinn_phong.solid") && error.contains(says),
            "{error}"
        );
    }
}

/// `scenes[i].extras.blinn.background`: the clear colour where nothing is drawn, linear;
/// without it the default; a bad one is bad input naming the scene and the field.
#[test]
fn a_scene_background_is_the_clear_colour() {
    let dir = common::scratch_dir("gltf-background");
    let uri = format!("data:application/octet-stream;base64,{}", base64(&quad_buffer()));
    let mut doc = quad_document(Some(uri), perspective());
    let settings = Settings { width: 32, height: 32, target_format: TargetFormat::Rgba32F, ..Settings::default() };
    let corner = |doc: &Value| {
        let path = write(&dir, "background.gltf", &serde_json::to_vec(doc).unwrap());
        let frame = common::render(&load(&path, &LoadOptions::default()).unwrap().scene, &settings);
        Vec3::from_slice(&frame.rgba[..3])
    };
    let default = Vec3::from_slice(&blinn::passes::forward::CLEAR_COLOR[..3]);
    assert!((corner(&doc) - default).abs().max_element() < 1e-6, "{}", corner(&doc));
    doc["scenes"][0]["extras"]["blinn"]["background"] = json!([0.1, 0.2, 0.3]);
    let got = corner(&doc);
    assert!((got - Vec3::new(0.1, 0.2, 0.3)).abs().max_element() < 1e-6, "{got}");
    doc["scenes"][0]["extras"]["blinn"]["background"] = json!([0.1, "blue", 0.3]);
    let path = write(&dir, "bad-background.gltf", &serde_json::to_vec(&doc).unwrap());
    let message = load(&path, &LoadOptions::default()).err().expect("a bad background loads").to_string();
    assert!(message.contains("scenes[0]") && message.contains("extras.blinn.background must be"), "{message}");
}

/// Nothing is dropped in silence: an extension the file uses and blinn does not read, an
/// animation, a skin and a morph target each get one warning naming it (a material
/// extension: "rendered without it"); the file still renders (the warnings reach stderr).
/// The file is valid by the Khronos glTF-Validator.
#[test]
fn unread_extensions_animations_skins_and_morph_targets_are_named_once_each() {
    let dir = common::scratch_dir("gltf-unread");
    // Buffer 1: the animation's times (0, 1), its translations, and a morph target's zero
    // displacements of the quad's 4 vertices.
    let mut extra = floats(&[0.0, 1.0]);
    extra.extend(floats(&[0.0, 0.0, 0.0, 0.0, 0.1, 0.0]));
    extra.extend(floats(&[0.0; 12]));
    let mut doc =
        quad_document(Some(format!("data:application/octet-stream;base64,{}", base64(&quad_buffer()))), perspective());
    doc["extensionsUsed"] = json!(["KHR_lights_punctual", "KHR_materials_clearcoat", "VENDOR_made_up"]);
    doc["materials"][0]["extensions"] = json!({ "KHR_materials_clearcoat": { "clearcoatFactor": 1.0 } });
    doc["buffers"].as_array_mut().unwrap().push(json!({
        "byteLength": extra.len(),
        "uri": format!("data:application/octet-stream;base64,{}", base64(&extra))
    }));
    let views = doc["bufferViews"].as_array_mut().unwrap();
    views.push(json!({ "buffer": 1, "byteOffset": 0, "byteLength": 8 }));
    views.push(json!({ "buffer": 1, "byteOffset": 8, "byteLength": 24 }));
    views.push(json!({ "buffer": 1, "byteOffset": 32, "byteLength": 48 }));
    let accessors = doc["accessors"].as_array_mut().unwrap();
    accessors.push(
        json!({ "bufferView": 3, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0.0], "max": [1.0] }),
    );
    accessors.push(json!({ "bufferView": 4, "componentType": 5126, "count": 2, "type": "VEC3" }));
    accessors.push(json!({ "bufferView": 5, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [0, 0, 0] }));
    doc["meshes"][0]["primitives"][0]["targets"] = json!([{ "POSITION": 5 }]);
    doc["meshes"][0]["weights"] = json!([0.0]);
    doc["animations"] = json!([{
        "samplers": [{ "input": 3, "output": 4 }],
        "channels": [{ "sampler": 0, "target": { "node": 1, "path": "translation" } }]
    }]);
    doc["skins"] = json!([{ "joints": [1] }]);
    let path = write(&dir, "unread.gltf", &serde_json::to_vec(&doc).unwrap());
    let (errors, warnings, report) = common::gltf_validate(&path);
    assert_eq!((errors, warnings), (0, 0), "{report}");

    let loaded = load(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    for (needle, says) in [
        ("KHR_materials_clearcoat", "rendered without it"),
        ("VENDOR_made_up", "not rendered"),
        ("animations: 1 animation(s)", "not played"),
        ("skins: 1 skin(s)", "bind pose"),
        ("morph targets: 1 mesh(es)", "base shape"),
    ] {
        let matching: Vec<&String> = loaded.warnings.iter().filter(|w| w.contains(needle)).collect();
        assert_eq!(matching.len(), 1, "{needle}: {:?}", loaded.warnings);
        assert!(matching[0].contains(says), "{needle}: {}", matching[0]);
    }
    assert!(!loaded.warnings.iter().any(|w| w.contains("KHR_lights_punctual")), "{:?}", loaded.warnings);
    let out = dir.join("unread.png");
    let run = common::blinn(&[
        "render",
        path.to_str().unwrap(),
        "--width",
        "32",
        "--height",
        "32",
        "-o",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success() && out.exists(), "{stderr}");
    assert!(stderr.contains("KHR_materials_clearcoat") && stderr.contains("animations"), "{stderr}");
}
