//! Materials: Blinn-Phong coefficients given directly, or derived from glTF's
//! metallic-roughness parameters by the rule in `blinn_phong_from_metal_rough` (the shader
//! applies the same rule per pixel, after textures).

use super::texture::TextureRef;
use glam::{Vec3, Vec4};

#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum AlphaMode {
    #[default]
    Opaque,
    /// Pixels with alpha below the cutoff are discarded.
    Mask { cutoff: f32 },
    /// Blended over what is behind, drawn after the opaque geometry, back to front.
    Blend,
}

/// glTF metallic-roughness parameters; when present they define ka, kd, ks and p.
#[derive(Clone, Debug, PartialEq)]
pub struct MetalRough {
    pub metallic: f32,
    pub roughness: f32,
    /// Blue channel metallic, green channel roughness (glTF).
    pub texture: Option<TextureRef>,
}

/// What a height map does to the surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum HeightMode {
    /// Only the shading normal changes (bump mapping): silhouettes and shadows stay flat.
    #[default]
    Bump,
    /// The geometry moves along the normal (tessellation, Phong shading).
    Displacement,
    /// Both: displaced geometry, bump for the detail finer than the tessellation.
    Both,
}

/// Which finite difference bump mapping takes of the height map.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum HeightDifference {
    /// The notes' h(u + 1) - h(u), one texel step on.
    #[default]
    Forward,
    /// (h(u + 1) - h(u - 1)) / 2: second-order, one more pair of reads.
    Central,
}

/// `extras.blinn_phong.height`: a height field h (the texture's red channel, 0..1) and the
/// world units per unit of h.
#[derive(Clone, Debug, PartialEq)]
pub struct HeightMap {
    pub texture: TextureRef,
    pub scale: f32,
    pub mode: HeightMode,
    pub difference: HeightDifference,
}

impl HeightMap {
    /// How far the geometry may move, in world units: |c| (h is in 0..1) where the mode
    /// displaces, 0 for bump mapping alone.
    pub fn reach(&self) -> f32 {
        if self.mode == HeightMode::Bump {
            0.0
        } else {
            self.scale.abs()
        }
    }

    /// Whether the shading normal is bumped (Bump or Both).
    pub fn bumps(&self) -> bool {
        matches!(self.mode, HeightMode::Bump | HeightMode::Both)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    /// Blinn-Phong coefficients in linear RGB, and the specular exponent p; used as given
    /// when `metal_rough` is `None` (built-in scenes, `extras.blinn_phong`).
    pub ka: Vec3,
    pub kd: Vec3,
    pub ks: Vec3,
    pub shininess: f32,
    pub metal_rough: Option<MetalRough>,
    /// Linear RGBA base colour factor. With `metal_rough` it is the glTF base colour; the
    /// alpha always gives coverage for the alpha modes.
    pub base_color: Vec4,
    /// sRGB base colour texture: multiplies the base colour, or kd when the coefficients
    /// are given directly.
    pub base_color_texture: Option<TextureRef>,
    pub normal_texture: Option<TextureRef>,
    pub normal_scale: f32,
    /// Red channel occlusion; scales the ambient term by 1 + strength * (ao - 1).
    pub occlusion_texture: Option<TextureRef>,
    pub occlusion_strength: f32,
    /// Emitted radiance (factor times KHR_materials_emissive_strength), times the texture.
    pub emissive: Vec3,
    pub emissive_texture: Option<TextureRef>,
    pub alpha_mode: AlphaMode,
    /// Both faces are drawn; back faces are shaded with the normal flipped.
    pub double_sided: bool,
    /// How much of the environment a surface reflects: reflectivity * E(reflect(-v, n)) is
    /// added to the Blinn-Phong result (`extras.blinn_phong.reflectivity`). `None`: zero for
    /// explicit coefficients, the specular colour ks for metallic-roughness materials.
    pub reflectivity: Option<Vec3>,
    /// A height map (`extras.blinn_phong.height`): bump mapping, displacement, or both.
    pub height: Option<HeightMap>,
    /// A solid texture (`extras.blinn_phong.solid`): a procedural pattern that drives kd.
    pub solid: Option<super::solid::SolidTexture>,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            name: String::new(),
            ka: Vec3::splat(0.8),
            kd: Vec3::splat(0.8),
            ks: Vec3::splat(0.04),
            shininess: 16.0,
            metal_rough: None,
            base_color: Vec4::ONE,
            base_color_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            emissive: Vec3::ZERO,
            emissive_texture: None,
            alpha_mode: AlphaMode::Opaque,
            double_sided: false,
            reflectivity: None,
            height: None,
            solid: None,
        }
    }
}

impl Material {
    /// A material with the Blinn-Phong coefficients given directly and nothing else.
    pub fn blinn_phong(name: &str, ka: Vec3, kd: Vec3, ks: Vec3, shininess: f32) -> Material {
        Material { name: name.to_string(), ka, kd, ks, shininess, ..Material::default() }
    }
}

/// Highest specular exponent the mapping gives (roughness 0 would ask for infinity).
pub const MAX_SHININESS: f32 = 8192.0;

/// The metallic-roughness to Blinn-Phong rule (the shader applies the same per pixel):
/// - kd = base * (1 - metallic): metals have no diffuse term;
/// - ks = mix(0.04, base, metallic): dielectrics reflect ~4% at normal incidence, metals
///   their base colour;
/// - ka = base: the ambient term stands in for light from every direction, which a metal
///   reflects too, so it is not darkened by metallic;
/// - p = 2 / alpha^2 - 2 with alpha = roughness^2, the exponent whose Blinn-Phong lobe matches
///   a Beckmann distribution of that alpha (Walter et al. 2007), clamped to [1, 8192].
pub fn blinn_phong_from_metal_rough(base: Vec3, metallic: f32, roughness: f32) -> (Vec3, Vec3, Vec3, f32) {
    let metallic = metallic.clamp(0.0, 1.0);
    let alpha = roughness.clamp(0.0, 1.0).powi(2);
    let kd = base * (1.0 - metallic);
    let ks = Vec3::splat(0.04).lerp(base, metallic);
    let p = if alpha > 0.0 { 2.0 / (alpha * alpha) - 2.0 } else { MAX_SHININESS };
    (base, kd, ks, p.clamp(1.0, MAX_SHININESS))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metal_rough_mapping_endpoints() {
        let base = Vec3::new(0.8, 0.4, 0.2);
        let (ka, kd, ks, p) = blinn_phong_from_metal_rough(base, 0.0, 1.0);
        assert_eq!((ka, kd, ks, p), (base, base, Vec3::splat(0.04), 1.0));
        let (_, kd, ks, p) = blinn_phong_from_metal_rough(base, 1.0, 0.5);
        assert_eq!(kd, Vec3::ZERO);
        assert_eq!(ks, base);
        assert_eq!(p, 30.0); // alpha = 0.25: 2 / 0.0625 - 2
        assert_eq!(blinn_phong_from_metal_rough(base, 0.5, 0.0).3, MAX_SHININESS);
    }
}
