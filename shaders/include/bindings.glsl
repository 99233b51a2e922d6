// The struct layouts shared with src/gpu_scene/layout.rs, whose host side asserts the same
// sizes and offsets at compile time. The set and binding numbers and the codes stored in
// these structs (LIGHT_*, NO_SHADOW_MAP, NO_TEXTURE, MODEL_*, ALPHA_*) are in
// interface.glsl, generated from src/shader_interface.rs.
#ifndef BLINN_BINDINGS_GLSL
#define BLINN_BINDINGS_GLSL

#include "interface.glsl"

// One light; `radiance.rgb` is I = colour * intensity.
struct Light {
    vec4 position;  // xyz: position (point, spot); w: glTF range, 0 for none
    vec4 direction; // xyz: directional: unit direction toward the light; spot: unit direction it shines
    vec4 radiance;  // rgb: I; w: 1 without 1/r^2 falloff
    vec4 spot;      // x, y: cone scale and offset, t = cos_angle * x + y (KHR_lights_punctual); 0, 1 without a cone
    uvec4 kind;     // x: LIGHT_*; y: the light's shadow map or NO_SHADOW_MAP; z, w: unused (a view is perspective unless the light is directional)
    mat4 shadow_view_proj; // world position to shadow-map clip space (src/shadow/views.rs)
    vec4 shadow;    // x: one shadow texel in world units (at distance 1 for perspective views);
                    // y: near plane (perspective) or depth span (orthographic); z: PCSS light
                    // size (radius, or tan of the half-angle for directional); w: normal offset in texels
    ivec4 tile;     // xy: the atlas tile's origin in texels; z: its side in texels
    uvec4 point_faces[2]; // a point light's cube faces 0-3, 4-5: origin x | y << 14 | log2(side) << 28
};

// Which light kinds the scene has, one bit each (LIGHT_*_BIT): a specialization constant
// in the forward shaders (scene.glsl), ALL_LIGHT_KINDS elsewhere. The tests below then fold to
// false for an absent kind, and its code goes. That matters on llvmpipe, which runs the
// code of a branch no pixel takes.
#ifndef LIGHT_KINDS_PRESENT
#define LIGHT_KINDS_PRESENT ALL_LIGHT_KINDS
#endif
bool is_directional(Light l) {
    return (LIGHT_KINDS_PRESENT & LIGHT_DIRECTIONAL_BIT) != 0u && l.kind.x == LIGHT_DIRECTIONAL;
}
bool is_point(Light l) { return (LIGHT_KINDS_PRESENT & LIGHT_POINT_BIT) != 0u && l.kind.x == LIGHT_POINT; }
bool is_spot(Light l) { return (LIGHT_KINDS_PRESENT & LIGHT_SPOT_BIT) != 0u && l.kind.x == LIGHT_SPOT; }
// A perspective shadow view: point and spot lights have one, directional lights an
// orthographic one (src/shadow/views.rs).
bool perspective_shadow(Light l) { return !is_directional(l); }

// Blinn-Phong coefficients; ks_shininess.w is the exponent p.
struct BlinnPhong {
    vec4 ka;
    vec4 kd;
    vec4 ks_shininess;
};

// A material's use of a texture: index into textures[], UV set, KHR_texture_transform rows.
struct TextureSlot {
    uvec4 index_uv; // x: texture index or NO_TEXTURE, y: 0 for TEXCOORD_0, 1 for TEXCOORD_1
    vec4 row0;      // uv' = (dot(row0.xyz, vec3(uv, 1)), dot(row1.xyz, vec3(uv, 1)))
    vec4 row1;
};

// The UV a slot samples at, from a vertex's two UV sets (xy, zw), through its transform.
vec2 slot_uv(TextureSlot s, vec4 uvs) {
    vec3 uv = vec3(s.index_uv.y == 1u ? uvs.zw : uvs.xy, 1.0);
    return vec2(dot(s.row0.xyz, uv), dot(s.row1.xyz, uv));
}

struct Material {
    BlinnPhong coefficients;     // MODEL_EXPLICIT: used as given (kd times the base texture)
    vec4 base_color;             // linear RGBA factor
    vec4 emissive_normal_scale;  // rgb: emitted radiance; w: normal texture scale
    vec4 params;                 // x: metallic, y: roughness, z: occlusion strength, w: alpha cutoff
    uvec4 flags;                 // x: MODEL_*, y: ALPHA_*, z: double-sided
    TextureSlot base_color_tex;
    TextureSlot metal_rough_tex;
    TextureSlot normal_tex;
    TextureSlot occlusion_tex;
    TextureSlot emissive_tex;
    vec4 reflectivity;           // rgb: environment reflectivity; w: 1 given, 0 derived (ks)
    TextureSlot height_tex;
    vec4 height;                 // x: world units per unit of h; y: 1 bumps; z: 1 central difference
    uvec4 solid_info;            // x: 1 with a solid texture; y: SOLID_* pattern; z: octaves; w: 1 ks follows t
    vec4 solid_noise;            // x: scale, y: lacunarity, z: gain, w: frequency
    vec4 solid_shape;            // x: amplitude, y: bump, z: ramp colours
    vec4 solid_ramp[4];          // linear RGB
    vec4 solid_box_min;          // --solid baked: xyz the box's corner in object space; w: volume index + 1, 0 computed
    vec4 solid_box_size;         // xyz: the box's size
};

// One draw: object-to-world transform, its inverse transpose for normals.
struct Draw {
    mat4 model;
    mat4 normal_matrix;
    uvec4 info; // x: material index; y: 1 when the transform mirrors (negative determinant)
};

// Vertices are pulled from a storage buffer (flat shading needs whole triangles).
struct Vertex {
    vec4 position; // xyz
    vec4 normal;   // xyz
    vec4 tangent;  // xyz, w: bitangent sign (zero when the mesh has none)
    vec4 uv;       // xy: TEXCOORD_0, zw: TEXCOORD_1
    vec4 color;    // COLOR_0, linear RGBA (1 when absent)
};

struct Frame {
    mat4 view_proj;
    vec4 eye;      // xyz: camera position in world space; w: 1 perspective, 0 orthographic
    vec4 ambient;  // rgb: Ia
    uvec4 counts;  // x: number of lights
    vec4 view_dir; // xyz: the direction an orthographic camera looks
    mat4 inv_view_proj; // clip space to world space
    uvec4 noise_permutation[16]; // improved noise's table, four entries a word (noise.glsl)
};

#endif
