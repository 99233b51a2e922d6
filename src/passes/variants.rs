//! The shaders compiled once per set of bindings (build.rs's `// variants:` lines), looked up
//! by typed keys instead of macro strings. Each key type is the one place that names its
//! shader's macros, and the tests below check that every value of every key has a compiled
//! variant and every compiled variant a key: the lookup cannot miss, and nothing is compiled
//! that no key reaches.

use crate::plan::features::EnvRead;
use crate::shader_interface::{LIGHT_LOOPS_NONE, LIGHT_LOOPS_ONE, TEXTURES_EWA, TEXTURES_NONE, TEXTURES_SAMPLED};
use crate::shaders::{self, Variants};

/// The key of one shader's variants.
pub trait VariantKey: Copy + Sized {
    /// The shader's compiled variants (shaders.rs).
    const TABLE: Variants;

    /// The macro values this variant was compiled with.
    fn macros(self) -> Vec<(&'static str, u32)>;

    /// Every value of the key.
    fn all() -> Vec<Self>;

    /// The variant's SPIR-V.
    fn spirv(self) -> &'static [u8] {
        let macros = self.macros();
        match shaders::variant(Self::TABLE, &macros) {
            Some(spirv) => spirv,
            // The tests below find every key's variant: a miss is a bug here.
            None => panic!("no shader variant {macros:?}"),
        }
    }
}

/// forward.vert: whether the scene's set has the shadow atlas (HAS_SHADOW_ATLAS), and
/// whether the scene has lights (LIGHT_LOOPS: none, or the one loop of flat and Gouraud
/// shading, never one per kind).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ForwardVertVariant {
    pub shadow_atlas: bool,
    pub lights: bool,
}

impl VariantKey for ForwardVertVariant {
    const TABLE: Variants = shaders::FORWARD_VERT;

    fn macros(self) -> Vec<(&'static str, u32)> {
        let loops = if self.lights { LIGHT_LOOPS_ONE } else { LIGHT_LOOPS_NONE };
        vec![("HAS_SHADOW_ATLAS", u32::from(self.shadow_atlas)), ("LIGHT_LOOPS", loops)]
    }

    fn all() -> Vec<Self> {
        let mut all = Vec::new();
        for shadow_atlas in [false, true] {
            for lights in [false, true] {
                all.push(ForwardVertVariant { shadow_atlas, lights });
            }
        }
        all
    }
}

/// forward.frag's texture array (HAS_TEXTURES): none, sampled through its samplers, or with
/// the shader's EWA filter compiled in too.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureVariant {
    None,
    Sampled,
    Ewa,
}

impl TextureVariant {
    /// `textures`: the scene's set has the texture array; `ewa`: `--filter ewa`.
    pub fn of(textures: bool, ewa: bool) -> TextureVariant {
        match (textures, ewa) {
            (false, _) => TextureVariant::None,
            (true, false) => TextureVariant::Sampled,
            (true, true) => TextureVariant::Ewa,
        }
    }

    fn macro_value(self) -> u32 {
        match self {
            TextureVariant::None => TEXTURES_NONE,
            TextureVariant::Sampled => TEXTURES_SAMPLED,
            TextureVariant::Ewa => TEXTURES_EWA,
        }
    }
}

/// forward.frag: which optional bindings the scene's set has (HAS_SHADOW_ATLAS,
/// HAS_TEXTURES, HAS_SOLID_VOLUMES), and where it reads the environment (ENV_SOURCE).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ForwardFragVariant {
    pub shadow_atlas: bool,
    pub textures: TextureVariant,
    pub env: EnvRead,
    pub solid_volumes: bool,
    /// The blurred SSAO image (HAS_SSAO).
    pub ssao: bool,
}

impl VariantKey for ForwardFragVariant {
    const TABLE: Variants = shaders::FORWARD_FRAG;

    fn macros(self) -> Vec<(&'static str, u32)> {
        vec![
            ("HAS_SHADOW_ATLAS", u32::from(self.shadow_atlas)),
            ("HAS_TEXTURES", self.textures.macro_value()),
            ("ENV_SOURCE", self.env as u32),
            ("HAS_SOLID_VOLUMES", u32::from(self.solid_volumes)),
            ("HAS_SSAO", u32::from(self.ssao)),
        ]
    }

    fn all() -> Vec<Self> {
        let mut all = Vec::new();
        for shadow_atlas in [false, true] {
            for textures in [TextureVariant::None, TextureVariant::Sampled, TextureVariant::Ewa] {
                for env in [EnvRead::None, EnvRead::Cube, EnvRead::LatLong] {
                    for solid_volumes in [false, true] {
                        for ssao in [false, true] {
                            all.push(ForwardFragVariant { shadow_atlas, textures, env, solid_volumes, ssao });
                        }
                    }
                }
            }
        }
        all
    }
}

/// Where the skybox reads the environment. Never nowhere: without an environment no skybox
/// pass runs, and skybox.frag has no variant for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SkyboxEnv {
    Cube,
    LatLong,
}

impl SkyboxEnv {
    /// None for EnvRead::None.
    pub fn of(env: EnvRead) -> Option<SkyboxEnv> {
        match env {
            EnvRead::None => None,
            EnvRead::Cube => Some(SkyboxEnv::Cube),
            EnvRead::LatLong => Some(SkyboxEnv::LatLong),
        }
    }

    pub fn env_read(self) -> EnvRead {
        match self {
            SkyboxEnv::Cube => EnvRead::Cube,
            SkyboxEnv::LatLong => EnvRead::LatLong,
        }
    }
}

/// skybox.frag: where it reads the environment (ENV_SOURCE).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SkyboxFragVariant {
    pub env: SkyboxEnv,
}

impl VariantKey for SkyboxFragVariant {
    const TABLE: Variants = shaders::SKYBOX_FRAG;

    fn macros(self) -> Vec<(&'static str, u32)> {
        vec![("ENV_SOURCE", self.env.env_read() as u32)]
    }

    fn all() -> Vec<Self> {
        [SkyboxEnv::Cube, SkyboxEnv::LatLong].map(|env| SkyboxFragVariant { env }).to_vec()
    }
}

/// volume.comp: whether the HDR target it composites into is RGBA32F (TARGET_RGBA32F; a
/// storage image's format is in the shader).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VolumeCompVariant {
    pub rgba32f: bool,
}

impl VariantKey for VolumeCompVariant {
    const TABLE: Variants = shaders::VOLUME_COMP;

    fn macros(self) -> Vec<(&'static str, u32)> {
        vec![("TARGET_RGBA32F", u32::from(self.rgba32f))]
    }

    fn all() -> Vec<Self> {
        [false, true].map(|rgba32f| VolumeCompVariant { rgba32f }).to_vec()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every value of `K` finds its own variant, and every compiled variant is some value's.
    fn keys_and_variants_match<K: VariantKey + std::fmt::Debug>(compiled: usize) {
        let all = K::all();
        assert_eq!(K::TABLE.len(), compiled, "the compiled variants");
        assert_eq!(all.len(), compiled, "{all:?}");
        let mut reached = Vec::new();
        for key in all {
            let mut macros = key.macros();
            assert!(shaders::variant(K::TABLE, &macros).is_some(), "{key:?} has no variant");
            macros.sort();
            assert!(!reached.contains(&macros), "{key:?} has another key's macros");
            reached.push(macros);
        }
        for (macros, _) in K::TABLE {
            assert!(reached.iter().any(|r| r.as_slice() == *macros), "no key reaches the variant {macros:?}");
        }
    }

    #[test]
    fn every_volume_key_has_its_variant() {
        keys_and_variants_match::<VolumeCompVariant>(2);
    }

    #[test]
    fn every_forward_vertex_key_has_its_variant() {
        keys_and_variants_match::<ForwardVertVariant>(4);
    }

    #[test]
    fn every_forward_fragment_key_has_its_variant() {
        keys_and_variants_match::<ForwardFragVariant>(72);
    }

    #[test]
    fn every_skybox_key_has_its_variant() {
        keys_and_variants_match::<SkyboxFragVariant>(2);
        assert_eq!(SkyboxEnv::of(EnvRead::None), None);
        for env in [SkyboxEnv::Cube, SkyboxEnv::LatLong] {
            assert_eq!(SkyboxEnv::of(env.env_read()), Some(env));
        }
    }
}
