//! glTF materials to blinn materials: metallic-roughness kept for the shader's mapping rule,
//! or `extras.blinn_phong` taken exactly; textures with their samplers, colour spaces, UV
//! sets and KHR_texture_transform.

use crate::scene::material::{AlphaMode, HeightDifference, HeightMap, HeightMode, Material, MetalRough};
use crate::scene::solid::{SolidPattern, SolidTexture, MAX_OCTAVES, MAX_RAMP};
use crate::scene::texture::{texture_transform, Filter, SamplerDesc, Texture, TextureRef, Wrap};
use glam::{Vec2, Vec3, Vec4};
use std::collections::HashMap;

/// Builds the scene's textures as materials ask for them: one per (glTF texture, colour space).
#[derive(Default)]
pub struct TextureTable {
    pub textures: Vec<Texture>,
    keys: HashMap<(usize, bool), usize>,
}

impl TextureTable {
    fn get(&mut self, texture: &gltf::Texture, srgb: bool) -> usize {
        let key = (texture.index(), srgb);
        if let Some(&i) = self.keys.get(&key) {
            return i;
        }
        // Every texture has an image in range: source::check_what_gltf_assumes.
        let image =
            super::source::texture_image(texture.extensions(), texture.source().map(|i| i.index())).unwrap_or(0);
        self.textures.push(Texture {
            name: texture.name().map_or_else(|| format!("textures[{}]", texture.index()), str::to_string),
            image,
            srgb,
            sampler: sampler_desc(&texture.sampler()),
        });
        self.keys.insert(key, self.textures.len() - 1);
        self.textures.len() - 1
    }
}

fn wrap(w: gltf::texture::WrappingMode) -> Wrap {
    match w {
        gltf::texture::WrappingMode::Repeat => Wrap::Repeat,
        gltf::texture::WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        gltf::texture::WrappingMode::ClampToEdge => Wrap::ClampToEdge,
    }
}

fn sampler_desc(s: &gltf::texture::Sampler) -> SamplerDesc {
    use gltf::texture::{MagFilter, MinFilter};
    let default = SamplerDesc::default();
    let mag = match s.mag_filter() {
        Some(MagFilter::Nearest) => Filter::Nearest,
        Some(MagFilter::Linear) => Filter::Linear,
        None => default.mag,
    };
    let (min, mipmap) = match s.min_filter() {
        Some(MinFilter::Nearest) => (Filter::Nearest, None),
        Some(MinFilter::Linear) => (Filter::Linear, None),
        Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, Some(Filter::Nearest)),
        Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, Some(Filter::Nearest)),
        Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, Some(Filter::Linear)),
        Some(MinFilter::LinearMipmapLinear) => (Filter::Linear, Some(Filter::Linear)),
        None => (default.min, default.mipmap),
    };
    SamplerDesc { wrap_s: wrap(s.wrap_s()), wrap_t: wrap(s.wrap_t()), mag, min, mipmap, max_anisotropy: 1 }
}

/// KHR_texture_transform from its JSON (for the texture infos the gltf crate gives no
/// accessor for): the matrix and the texCoord override.
fn transform_from_json(ext: Option<&serde_json::Value>) -> (glam::Mat3, Option<u32>) {
    let Some(ext) = ext else { return (glam::Mat3::IDENTITY, None) };
    let pair = |key: &str, default: f32| {
        let v = ext.get(key).and_then(|v| v.as_array());
        let at = |i: usize| v.and_then(|a| a.get(i)).and_then(|x| x.as_f64()).map_or(default, |x| x as f32);
        Vec2::new(at(0), at(1))
    };
    let rotation = ext.get("rotation").and_then(|r| r.as_f64()).unwrap_or(0.0) as f32;
    let tex_coord = ext.get("texCoord").and_then(|t| t.as_u64()).map(|t| t as u32);
    (texture_transform(pair("offset", 0.0), rotation, pair("scale", 1.0)), tex_coord)
}

fn info_ref(table: &mut TextureTable, info: &gltf::texture::Info, srgb: bool) -> TextureRef {
    let index = table.get(&info.texture(), srgb);
    match info.texture_transform() {
        Some(t) => TextureRef {
            texture: index,
            texcoord: t.tex_coord().unwrap_or(info.tex_coord()),
            transform: texture_transform(Vec2::from(t.offset()), t.rotation(), Vec2::from(t.scale())),
        },
        None => TextureRef::new(index, info.tex_coord()),
    }
}

fn json_ref(
    table: &mut TextureTable,
    texture: &gltf::Texture,
    tex_coord: u32,
    ext: Option<&serde_json::Value>,
) -> TextureRef {
    let index = table.get(texture, false);
    let (transform, override_coord) = transform_from_json(ext);
    TextureRef { texture: index, texcoord: override_coord.unwrap_or(tex_coord), transform }
}

/// `material.extras.blinn_phong = {ka, kd, ks: [r, g, b], shininess: p, reflectivity: [r, g,
/// b] (optional)}`, if present.
#[allow(clippy::type_complexity)]
fn blinn_phong_extras(extras: &gltf::json::Extras) -> Result<Option<(Vec3, Vec3, Vec3, f32, Option<Vec3>)>, String> {
    let Some(raw) = extras else { return Ok(None) };
    let value: serde_json::Value = serde_json::from_str(raw.get()).map_err(|e| format!("extras: {e}"))?;
    let Some(bp) = value.get("blinn_phong") else { return Ok(None) };
    // blinn_phong may hold only a height map: then the material keeps its glTF coefficients.
    if ["ka", "kd", "ks", "shininess"].iter().all(|k| bp.get(k).is_none()) {
        return Ok(None);
    }
    let colour = |key: &str| -> Result<Vec3, String> {
        let v = bp.get(key).ok_or_else(|| format!("extras.blinn_phong.{key} is missing"))?;
        let a: Option<Vec<f32>> = v.as_array().map(|a| a.iter().filter_map(|x| x.as_f64()).map(|x| x as f32).collect());
        match a {
            Some(a) if a.len() == 3 && a.iter().all(|x| x.is_finite() && *x >= 0.0) => Ok(Vec3::from_slice(&a)),
            _ => Err(format!("extras.blinn_phong.{key} must be three non-negative numbers [r, g, b]")),
        }
    };
    let p = bp
        .get("shininess")
        .and_then(|p| p.as_f64())
        .filter(|p| p.is_finite() && *p >= 0.0)
        .ok_or("extras.blinn_phong.shininess must be a non-negative number")?;
    let reflectivity = if bp.get("reflectivity").is_some() { Some(colour("reflectivity")?) } else { None };
    Ok(Some((colour("ka")?, colour("kd")?, colour("ks")?, p as f32, reflectivity)))
}

/// `material.extras.blinn_phong.height = {texture: {index, texCoord}, scale, mode: "bump" |
/// "displacement" | "both", difference: "forward" | "central"}`, if present. The height map
/// is linear data, read from the red channel.
fn height_extras(
    document: &gltf::Document,
    extras: &gltf::json::Extras,
    table: &mut TextureTable,
) -> Result<Option<HeightMap>, String> {
    let Some(raw) = extras else { return Ok(None) };
    let value: serde_json::Value = serde_json::from_str(raw.get()).map_err(|e| format!("extras: {e}"))?;
    let Some(h) = value.get("blinn_phong").and_then(|bp| bp.get("height")) else { return Ok(None) };
    let field = |key: &str| format!("extras.blinn_phong.height.{key}");
    let index =
        h["texture"]["index"].as_u64().ok_or_else(|| format!("{} must be a texture index", field("texture.index")))?;
    let texture = usize::try_from(index).ok().and_then(|i| document.textures().nth(i)).ok_or_else(|| {
        format!(
            "{}: texture {index} does not exist (the file has {})",
            field("texture.index"),
            document.textures().len()
        )
    })?;
    let tex_coord = match h["texture"].get("texCoord") {
        None => 0,
        Some(k) => {
            k.as_u64().filter(|&k| k <= 1).ok_or_else(|| format!("{} must be 0 or 1", field("texture.texCoord")))?
        }
    };
    let scale = match h.get("scale") {
        None => 1.0,
        Some(c) => {
            c.as_f64().filter(|c| c.is_finite()).ok_or_else(|| format!("{} must be a finite number", field("scale")))?
        }
    };
    let choice = |key: &str, names: &[&str]| -> Result<usize, String> {
        match h.get(key) {
            None => Ok(0),
            Some(v) => v
                .as_str()
                .and_then(|s| names.iter().position(|n| *n == s))
                .ok_or_else(|| format!("{} must be one of {}", field(key), names.join(", "))),
        }
    };
    let mode = [HeightMode::Bump, HeightMode::Displacement, HeightMode::Both]
        [choice("mode", &["bump", "displacement", "both"])?];
    let difference =
        [HeightDifference::Forward, HeightDifference::Central][choice("difference", &["forward", "central"])?];
    let texture = json_ref(table, &texture, tex_coord as u32, None);
    Ok(Some(HeightMap { texture, scale: scale as f32, mode, difference }))
}

/// `extras.blinn_phong.solid` (scene::solid): the pattern's name, and optionally its numbers,
/// ramp, specular and bump; every value is checked, and the error names the field.
fn solid_extras(extras: &gltf::json::Extras) -> Result<Option<SolidTexture>, String> {
    let Some(raw) = extras else { return Ok(None) };
    let value: serde_json::Value = serde_json::from_str(raw.get()).map_err(|e| format!("extras: {e}"))?;
    let Some(s) = value.get("blinn_phong").and_then(|bp| bp.get("solid")) else { return Ok(None) };
    let field = |key: &str| format!("extras.blinn_phong.solid.{key}");
    let names: Vec<&str> = SolidPattern::ALL.iter().map(|p| p.name()).collect();
    let pattern = s["pattern"]
        .as_str()
        .and_then(|name| SolidPattern::ALL.into_iter().find(|p| p.name() == name))
        .ok_or_else(|| format!("{} must be one of {}", field("pattern"), names.join(", ")))?;
    let mut solid = SolidTexture::new(pattern);
    let number = |key: &str, default: f32| -> Result<f32, String> {
        match s.get(key) {
            None => Ok(default),
            Some(v) => v
                .as_f64()
                .map(|x| x as f32)
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("{} must be a finite number", field(key))),
        }
    };
    solid.scale = number("scale", solid.scale)?;
    solid.lacunarity = number("lacunarity", solid.lacunarity)?;
    solid.gain = number("gain", solid.gain)?;
    solid.frequency = number("frequency", solid.frequency)?;
    solid.amplitude = number("amplitude", solid.amplitude)?;
    solid.bump = number("bump", solid.bump)?;
    if let Some(o) = s.get("octaves") {
        solid.octaves = o
            .as_u64()
            .filter(|&o| o <= u64::from(MAX_OCTAVES))
            .ok_or_else(|| format!("{} must be a whole number from 0 to {MAX_OCTAVES}", field("octaves")))?
            as u32;
    }
    if let Some(c) = s.get("colors") {
        let bad = || format!("{} must be 1 to {MAX_RAMP} colours, each [r, g, b] of finite numbers", field("colors"));
        let list = c.as_array().filter(|l| (1..=MAX_RAMP).contains(&l.len())).ok_or_else(bad)?;
        solid.colors = list
            .iter()
            .map(|rgb| {
                let a = rgb.as_array().filter(|a| a.len() == 3).ok_or_else(bad)?;
                let v: Vec<f32> =
                    a.iter().filter_map(|x| x.as_f64()).map(|x| x as f32).filter(|x| x.is_finite()).collect();
                if v.len() == 3 {
                    Ok(Vec3::new(v[0], v[1], v[2]))
                } else {
                    Err(bad())
                }
            })
            .collect::<Result<_, _>>()?;
    }
    if let Some(spec) = s.get("specular") {
        solid.specular_from_pattern = match spec.as_str() {
            Some("constant") => false,
            Some("pattern") => true,
            _ => return Err(format!("{} must be \"constant\" or \"pattern\"", field("specular"))),
        };
    }
    Ok(Some(solid))
}

/// Converts glTF material `m`; the error is (element, reason).
pub fn convert(
    document: &gltf::Document,
    m: &gltf::Material,
    table: &mut TextureTable,
) -> Result<Material, (String, String)> {
    let element = match m.index() {
        Some(i) => format!("materials[{i}]"),
        None => "the default material".to_string(),
    };
    let pbr = m.pbr_metallic_roughness();
    let base = Vec4::from(pbr.base_color_factor());
    let mut material = Material {
        name: m.name().map_or_else(|| element.clone(), str::to_string),
        base_color: base,
        base_color_texture: pbr.base_color_texture().map(|i| info_ref(table, &i, true)),
        emissive: Vec3::from(m.emissive_factor()) * m.emissive_strength().unwrap_or(1.0),
        emissive_texture: m.emissive_texture().map(|i| info_ref(table, &i, true)),
        alpha_mode: match m.alpha_mode() {
            gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
            gltf::material::AlphaMode::Mask => AlphaMode::Mask { cutoff: m.alpha_cutoff().unwrap_or(0.5) },
            gltf::material::AlphaMode::Blend => AlphaMode::Blend,
        },
        double_sided: m.double_sided(),
        ..Material::default()
    };
    if let Some(n) = m.normal_texture() {
        material.normal_texture =
            Some(json_ref(table, &n.texture(), n.tex_coord(), n.extension_value("KHR_texture_transform")));
        material.normal_scale = n.scale();
    }
    if let Some(o) = m.occlusion_texture() {
        material.occlusion_texture =
            Some(json_ref(table, &o.texture(), o.tex_coord(), o.extension_value("KHR_texture_transform")));
        material.occlusion_strength = o.strength();
    }
    material.height = height_extras(document, m.extras(), table).map_err(|e| (element.clone(), e))?;
    material.solid = solid_extras(m.extras()).map_err(|e| (element.clone(), e))?;
    if m.unlit() {
        // KHR_materials_unlit: the base colour alone, lit by nothing. In Blinn-Phong terms
        // every coefficient is 0 and the base colour (with its texture) is emitted.
        material.ka = Vec3::ZERO;
        material.kd = Vec3::ZERO;
        material.ks = Vec3::ZERO;
        material.shininess = 1.0;
        material.emissive = base.truncate();
        material.emissive_texture = material.base_color_texture.clone();
        return Ok(material);
    }
    match blinn_phong_extras(m.extras()).map_err(|e| (element.clone(), e))? {
        Some((ka, kd, ks, p, reflectivity)) => {
            material.ka = ka;
            material.kd = kd;
            material.ks = ks;
            material.shininess = p;
            material.reflectivity = reflectivity;
        }
        None => {
            material.metal_rough = Some(MetalRough {
                metallic: pbr.metallic_factor(),
                roughness: pbr.roughness_factor(),
                texture: pbr.metallic_roughness_texture().map(|i| info_ref(table, &i, false)),
            });
            // The factor-only coefficients, for anything on the CPU that wants them.
            let (ka, kd, ks, p) = crate::scene::material::blinn_phong_from_metal_rough(
                base.truncate(),
                pbr.metallic_factor(),
                pbr.roughness_factor(),
            );
            (material.ka, material.kd, material.ks, material.shininess) = (ka, kd, ks, p);
        }
    }
    let finite = material.base_color.is_finite() && material.emissive.is_finite() && material.normal_scale.is_finite();
    if !finite {
        return Err((element, "has a non-finite factor (NaN or Inf)".into()));
    }
    Ok(material)
}

/// glTF's default material, for primitives without one: base colour 1, metallic 1,
/// roughness 1.
pub fn gltf_default_material() -> Material {
    let (ka, kd, ks, shininess) = crate::scene::material::blinn_phong_from_metal_rough(Vec3::ONE, 1.0, 1.0);
    Material {
        name: "glTF default material".into(),
        ka,
        kd,
        ks,
        shininess,
        metal_rough: Some(MetalRough { metallic: 1.0, roughness: 1.0, texture: None }),
        ..Material::default()
    }
}
