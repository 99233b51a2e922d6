//! The numbers that Rust and the shaders must agree on, defined here and nowhere else:
//! descriptor sets and bindings, specialization-constant ids, and the codes that the GPU
//! structs and specialization constants carry. build.rs compiles this file as a module of its
//! own (which is why nothing here may `use crate::`) and writes every constant of `SECTIONS`
//! as a `#define` into the generated include `interface.glsl`; the shaders name them from
//! there and never repeat a number (the test below checks their layout qualifiers).

/// How a constant is spelled in GLSL.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Glsl {
    /// A plain integer, `5`: what layout qualifiers and `#if` take.
    Int,
    /// An unsigned integer, `5u`: what comparisons with uint values take.
    Uint,
}

/// One constant as build.rs writes it.
pub struct Constant {
    pub name: &'static str,
    pub glsl: Glsl,
    pub value: u32,
    /// Its doc comment's lines, copied into the generated file.
    pub doc: &'static [&'static str],
}

/// Defines each constant as a `pub const` and lists it, by section, in `SECTIONS`: one
/// definition gives both the Rust name and the GLSL one.
macro_rules! constants {
    ($($section:literal { $($(#[doc = $doc:literal])* $glsl:ident $name:ident = $value:expr;)* })*) => {
        $($($(#[doc = $doc])* pub const $name: u32 = $value;)*)*

        /// Every constant above, by section (a title and its constants), for build.rs.
        pub const SECTIONS: &[(&str, &[Constant])] = &[$((
            $section,
            &[$(Constant { name: stringify!($name), glsl: Glsl::$glsl, value: $name, doc: &[$($doc),*] }),*],
        )),*];
    };
}

constants! {
    "Descriptor sets and bindings: the scene's, the material's, each compute shader's one set." {
        Int SET_SCENE = 0;
        Int BINDING_FRAME = 0;
        Int BINDING_LIGHTS = 1;
        Int BINDING_DRAWS = 2;
        Int BINDING_VERTICES = 3;
        Int BINDING_INDICES = 4;
        /// The environment cube comes before the texture array. lavapipe (Mesa 22.3.6)
        /// numbers a set's samplers in binding order, and with the cube's right after the
        /// array's (a scene with textures, an environment and no shadow atlas:
        /// builtin:wgpu-mipmap under --force-all) LLVM 15 crashed compiling the forward
        /// shader, which indexes the array dynamically (a SIGSEGV in EarlyCSE), though that
        /// shader does not declare the cube.
        Int BINDING_ENV_CUBE = 5;
        Int BINDING_TEXTURES = 6;
        Int BINDING_SHADOW_ATLAS = 7;
        Int BINDING_ENV_LAT_LONG = 9;
        /// `--solid baked`: the baked solid textures, a sampler3D array.
        Int BINDING_SOLID_VOLUMES = 10;
        /// `--ao ssao`: the blurred screen-space AO the forward pass multiplies ka * Ia by.
        Int BINDING_SSAO = 11;
        /// The draw's material: its own set, rebound at a dynamic offset when the material
        /// changes.
        Int SET_MATERIAL = 1;
        Int BINDING_MATERIAL = 0;
        /// env_convert.comp and the test kernels (src/kernels) have one set each.
        Int SET_COMPUTE = 0;
        /// env_convert.comp: the lat-long map it reads and the cube level it writes.
        Int BINDING_CONVERT_LAT_LONG = 0;
        Int BINDING_CONVERT_CUBE = 1;
        /// The test kernels: their cases, their results, and ewa_cases.comp's texture.
        Int BINDING_CASES = 0;
        Int BINDING_RESULTS = 1;
        Int BINDING_CASES_TEXTURE = 2;
        /// noise_cases.comp: the noise permutation (uniform buffer).
        Int BINDING_CASES_TABLE = 3;
        /// solid_bake.comp: the volume it writes and its parameters (material, box, table).
        Int BINDING_BAKE_VOLUME = 0;
        Int BINDING_BAKE_PARAMS = 1;
        /// ssao.comp and ssao_blur.comp: the frame constants, the depth buffer, the
        /// pre-pass's normals, the AO they read (the blur) and the AO they write.
        Int BINDING_AO_FRAME = 0;
        Int BINDING_AO_DEPTH = 1;
        Int BINDING_AO_NORMALS = 2;
        Int BINDING_AO_INPUT = 3;
        Int BINDING_AO_OUTPUT = 4;
        /// Any compute set that writes the frame's colour target: it, as a storage image.
        Int BINDING_COMPUTE_TARGET = 4;
        /// volume.comp: the frame constants, its parameters, the depth buffer, the volume
        /// (and the colour target it composites into, BINDING_COMPUTE_TARGET).
        Int BINDING_VOLUME_FRAME = 0;
        Int BINDING_VOLUME_PARAMS = 1;
        Int BINDING_VOLUME_DEPTH = 2;
        Int BINDING_VOLUME_DATA = 3;
        /// overdraw_heat.frag's own set: the fragment counts it colours.
        Int SET_OVERDRAW = 0;
        Int BINDING_OVERDRAW_COUNTS = 0;
        /// volume.comp reads, volume_occupancy.comp writes: empty-space skipping's grid.
        Int BINDING_VOLUME_OCCUPANCY = 5;
        /// volume.comp: the scene's lights, for shaded samples.
        Int BINDING_VOLUME_LIGHTS = 6;
    }
    "Specialization-constant ids: the forward shaders', then the skybox's (src/passes/specialization.rs)." {
        Int SPEC_SHADING = 0;
        Int SPEC_TEXTURE_COUNT = 1;
        Int SPEC_TEXTURED = 2;
        Int SPEC_DEBUG = 3;
        Int SPEC_SHADOW_KERNEL = 4;
        Int SPEC_REFLECTS = 5;
        Int SPEC_NORMAL_MAP = 6;
        Int SPEC_OCCLUSION_MAP = 7;
        Int SPEC_LIGHT_KINDS = 8;
        Int SPEC_SPECULAR = 9;
        Int SPEC_LIGHT_COUNT = 10;
        Int SPEC_ANISOTROPIC = 11;
        Int SPEC_BUMP_MAP = 12;
        /// forward.tesc: the level (0 for auto), auto's edge in pixels, the device's maximum.
        Int SPEC_TESS_LEVEL = 13;
        Int SPEC_TESS_EDGE_PX = 14;
        Int SPEC_TESS_MAX = 15;
        /// forward.frag: the geometry is displaced by tessellation; with a bump map on top,
        /// shadow lookups offset along the generated triangles' own normal.
        Int SPEC_DISPLACED = 16;
        /// forward.frag: the material has a solid texture (SOLID), and its octaves fade at
        /// the pixel footprint (`--noise-aa clamp`, NOISE_AA).
        Int SPEC_SOLID = 17;
        Int SPEC_NOISE_AA = 18;
        /// forward.frag with HAS_SOLID_VOLUMES: the baked volumes' array size.
        Int SPEC_SOLID_VOLUME_COUNT = 19;
        /// forward.frag: where the ambient term's occlusion comes from (AO_SOURCE_*), and
        /// whether this pipeline is the SSAO pre-pass's (it writes the geometric normal).
        Int SPEC_AO_SOURCE = 20;
        Int SPEC_AO_PREPASS = 21;
        /// forward.frag: which of the base colour, metal-rough and emissive slots have a
        /// texture (one bit per surface.glsl SLOT_*; plan::features::TEXTURE_SLOT_*).
        Int SPEC_TEXTURE_SLOTS = 22;
        /// forward.frag with `--shadows pcss`: the blocker search's and the filter's grid sides,
        /// and the widest reach of either, in texels (settings::PcssConstants).
        Int SPEC_PCSS_SEARCH_GRID = 23;
        Int SPEC_PCSS_FILTER_GRID = 24;
        Int SPEC_PCSS_MAX_TEXELS = 25;
        /// forward.frag with reflections: the rule that picks the environment's level
        /// (BLUR_*), and levels added to it (settings::ReflectionBlur).
        Int SPEC_REFLECTION_BLUR = 26;
        Int SPEC_REFLECTION_BIAS = 27;
        /// The forward shaders: how many of the LIGHT_COUNT lights are points and how many
        /// directional lights, in the buffer's first slots in that order (spots follow).
        Int SPEC_POINT_LIGHTS = 28;
        Int SPEC_DIRECTIONAL_LIGHTS = 29;
        /// The forward shaders: the material models of the pipeline's materials (MODELS_*
        /// bits), whether one of them is alpha-tested, and whether the scene's meshes carry
        /// vertex colours and per-vertex AO. What a pipeline's materials and meshes lack
        /// compiles out: on llvmpipe a branch that no pixel takes still runs, and an input
        /// the shader reads is interpolated for every pixel.
        Int SPEC_MATERIAL_MODELS = 30;
        Int SPEC_ALPHA_TEST = 31;
        Int SPEC_VERTEX_COLORS = 32;
        Int SPEC_VERTEX_AO = 33;
        /// skybox.frag, a pipeline of its own.
        Int SPEC_MAGNIFIED = 0;
        /// volume.comp, a pipeline of its own: whether its samples are lit (it also takes
        /// SPEC_LIGHT_COUNT and SPEC_LIGHT_KINDS, which do not collide with 0).
        Int SPEC_VOLUME_SHADED = 0;
    }
    "Varying locations: what forward.vert, forward.tesc/.tese and forward_main.glsl pass each other (tess_io.glsl lists the tessellated ones), the skybox's ray, and every fragment shader's colour output." {
        Int VARYING_WORLD_POS = 0;
        Int VARYING_NORMAL = 1;
        Int VARYING_TANGENT = 2;
        Int VARYING_UV = 3;
        Int VARYING_COLOR = 4;
        /// Gouraud shading's light sums, front and back faces.
        Int VARYING_DIFFUSE_FRONT = 5;
        Int VARYING_SPECULAR_FRONT = 6;
        Int VARYING_DIFFUSE_BACK = 7;
        Int VARYING_SPECULAR_BACK = 8;
        /// Flat shading's, not interpolated.
        Int VARYING_FLAT_DIFFUSE_FRONT = 9;
        Int VARYING_FLAT_SPECULAR_FRONT = 10;
        Int VARYING_FLAT_DIFFUSE_BACK = 11;
        Int VARYING_FLAT_SPECULAR_BACK = 12;
        Int VARYING_BARYCENTRIC = 13;
        /// The texture slots' transformed UVs: an array of three vec4, locations 14 to 16.
        Int VARYING_SLOT_UV = 14;
        Int VARYING_OBJECT_POS = 17;
        Int VARYING_VERTEX_AO = 18;
        /// The draw constants' index of the instance (instanced draws), not interpolated.
        Int VARYING_DRAW = 19;
        Int VARYING_SKY_RAY = 0;
        Int OUTPUT_COLOR = 0;
    }
    "Light kinds (Light.kind.x), and their bits in the LIGHT_KINDS specialization constant." {
        Uint LIGHT_POINT = 0;
        Uint LIGHT_DIRECTIONAL = 1;
        Uint LIGHT_SPOT = 2;
        Uint LIGHT_POINT_BIT = 1 << LIGHT_POINT;
        Uint LIGHT_DIRECTIONAL_BIT = 1 << LIGHT_DIRECTIONAL;
        Uint LIGHT_SPOT_BIT = 1 << LIGHT_SPOT;
        /// Every kind: where the scene's are not known (all but the forward shaders).
        Uint ALL_LIGHT_KINDS = LIGHT_POINT_BIT | LIGHT_DIRECTIONAL_BIT | LIGHT_SPOT_BIT;
        /// Light.kind.y of a light without a shadow map.
        Uint NO_SHADOW_MAP = u32::MAX;
    }
    "Materials: TextureSlot.index_uv.x without a texture, Material.flags.x (model), .y (alpha)." {
        Uint NO_TEXTURE = u32::MAX;
        Uint MODEL_EXPLICIT = 0;
        Uint MODEL_METAL_ROUGH = 1;
        /// The models' bits in the MATERIAL_MODELS specialization constant.
        Uint MODEL_EXPLICIT_BIT = 1 << MODEL_EXPLICIT;
        Uint MODEL_METAL_ROUGH_BIT = 1 << MODEL_METAL_ROUGH;
        Uint ALPHA_OPAQUE = 0;
        Uint ALPHA_MASK = 1;
        Uint ALPHA_BLEND = 2;
    }
    "The wrap modes the EWA filter applies to texel coordinates (TextureSlot.index_uv.zw)." {
        Uint EWA_WRAP_REPEAT = 0;
        Uint EWA_WRAP_MIRRORED_REPEAT = 1;
        Uint EWA_WRAP_CLAMP_TO_EDGE = 2;
    }
    "The REFLECTION_BLUR specialization constant: how a reflection picks its level." {
        Uint BLUR_LOBE_AND_FOOTPRINT = 0;
        Uint BLUR_LOBE = 1;
        Uint BLUR_FOOTPRINT = 2;
        Uint BLUR_SHARP = 3;
    }
    "The AO_SOURCE specialization constant: what scales the ambient term (--ao)." {
        Uint AO_SOURCE_OFF = 0;
        /// The occlusion texture and the baked vertex AO.
        Uint AO_SOURCE_MAP = 1;
        Uint AO_SOURCE_SSAO = 2;
    }
    "The DEBUG specialization constant: --debug views drawn by the forward shaders." {
        Uint DEBUG_NONE = 0;
        Uint DEBUG_MIP_LEVEL = 1;
        Uint DEBUG_UV = 2;
        Uint DEBUG_NORMALS = 3;
        Uint DEBUG_BARYCENTRIC = 4;
        Uint DEBUG_SHADOW_FACTOR = 5;
        Uint DEBUG_NORMALS_GEOMETRIC = 6;
        Uint DEBUG_NOISE = 7;
        /// Material.solid_info.y: the solid pattern (scene::solid::SolidPattern::code).
        Uint SOLID_FBM = 0;
        Uint SOLID_MARBLE = 1;
        Uint SOLID_WOOD = 2;
        Uint SOLID_GRANITE = 3;
    }
    "The SHADING specialization constant: --shading." {
        Uint SHADING_FLAT = 0;
        Uint SHADING_GOURAUD = 1;
        Uint SHADING_PHONG = 2;
    }
    "The SHADOW_KERNEL specialization constant: --shadows; a PCF kernel's value is its width." {
        /// Also when the frame has no shadow map: the comparison code is compiled out.
        Uint SHADOW_OFF = 0;
        Uint SHADOW_HARD = 1;
        Uint SHADOW_BILINEAR = 2;
        Uint SHADOW_PCF3 = 3;
        Uint SHADOW_PCF5 = 5;
        Uint SHADOW_PCSS = 255;
    }
    "ENV_SOURCE, where a shader reads the environment: a variant macro, compared in #if." {
        Int ENV_NONE = 0;
        Int ENV_CUBE = 1;
        Int ENV_LAT_LONG = 2;
    }
    "LIGHT_LOOPS, the light loops of scene.glsl: forward.vert's variant macro and forward.frag's define, compared in #if." {
        /// No light: the ambient term alone, and none of the lighting code.
        Int LIGHT_LOOPS_NONE = 0;
        /// One loop over every light.
        Int LIGHT_LOOPS_ONE = 1;
        /// A loop per kind, each with its kind a constant and behind a test of its count.
        Int LIGHT_LOOPS_PER_KIND = 2;
    }
    "HAS_TEXTURES, forward.frag's texture array and how it is filtered: a variant macro, compared in #if." {
        Int TEXTURES_NONE = 0;
        /// Through the samplers only.
        Int TEXTURES_SAMPLED = 1;
        /// With the shader's EWA filter compiled in too (`--filter ewa`).
        Int TEXTURES_EWA = 2;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// Every `constant_id = 3`, `binding = 0`, `set = 0` or `location = 0` in `text`: a layout
    /// number written as a literal rather than by its name from interface.glsl.
    fn literal_layout_numbers(text: &str) -> Vec<String> {
        let mut found = Vec::new();
        for key in ["constant_id", "binding", "set", "location"] {
            let mut rest = text;
            while let Some(at) = rest.find(key) {
                // `offset` is not `set`.
                let part_of_a_word = rest[..at].chars().next_back().is_some_and(|c| c.is_alphanumeric() || c == '_');
                rest = &rest[at + key.len()..];
                let Some(value) = rest.trim_start().strip_prefix('=').map(str::trim_start) else { continue };
                if !part_of_a_word && value.starts_with(|c: char| c.is_ascii_digit()) {
                    let number: String = value.chars().take_while(char::is_ascii_alphanumeric).collect();
                    found.push(format!("{key} = {number}"));
                }
            }
        }
        found
    }

    fn shader_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("shaders/ is readable").flatten() {
            let path = entry.path();
            if path.is_dir() {
                shader_files(&path, out);
            } else {
                out.push(path);
            }
        }
    }

    #[test]
    fn no_shader_writes_a_set_binding_constant_id_or_location_as_a_number() {
        let mut files = Vec::new();
        shader_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders"), &mut files);
        assert!(files.len() > 10, "found only {} files under shaders/", files.len());
        let mut found = Vec::new();
        for path in files {
            let text = std::fs::read_to_string(&path).expect("shaders are UTF-8");
            found.extend(literal_layout_numbers(&text).into_iter().map(|n| format!("{}: {n}", path.display())));
        }
        assert!(found.is_empty(), "numbers that belong in src/shader_interface.rs:\n{}", found.join("\n"));
    }

    #[test]
    fn the_checker_finds_literal_layout_numbers_and_nothing_else() {
        let text = "layout(set = 0, binding=1) uniform A a;\nlayout(constant_id =  12) const uint X = 2u;\n\
                    layout(location = 3) out vec4 uv;";
        assert_eq!(literal_layout_numbers(text), ["constant_id = 12", "binding = 1", "set = 0", "location = 3"]);
        let named = "layout(set = SET_SCENE, binding = BINDING_FRAME) uniform A a;\n\
                     layout(constant_id = SPEC_SHADING) const uint SHADING = 2u;\nint offset = 4; int subset=1;\n\
                     layout(location = VARYING_UV) out vec4 uv; int allocation = 2;";
        assert_eq!(literal_layout_numbers(named), Vec::<String>::new());
    }

    #[test]
    fn the_generated_include_defines_every_constant() {
        let glsl = include_str!(concat!(env!("OUT_DIR"), "/generated/interface.glsl"));
        assert!(glsl.starts_with("// Generated by build.rs from src/shader_interface.rs"), "{glsl}");
        for c in SECTIONS.iter().flat_map(|(_, constants)| constants.iter()) {
            let value = match c.glsl {
                Glsl::Int => c.value.to_string(),
                Glsl::Uint => format!("{}u", c.value),
            };
            assert!(glsl.lines().any(|l| l == format!("#define {} {value}", c.name)), "{} = {value}:\n{glsl}", c.name);
        }
    }
}
