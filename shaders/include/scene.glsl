// The scene's descriptor set, and the Blinn-Phong sum over every light.
#ifndef BLINN_SCENE_GLSL
#define BLINN_SCENE_GLSL

#include "interface.glsl"

// Which light kinds the scene has (bindings.glsl), and whether this pipeline's material has
// a specular term: specialization constants, so that the code of the others goes.
layout(constant_id = SPEC_LIGHT_KINDS) const uint LIGHT_KINDS = ALL_LIGHT_KINDS;
layout(constant_id = SPEC_SPECULAR) const bool SPECULAR = true;
// How many lights the scene has: the light loop's bound and the size of the light array.
// A constant bound lets the compiler unroll the loop, and each light's loads then have
// constant offsets.
layout(constant_id = SPEC_LIGHT_COUNT) const uint LIGHT_COUNT = 0u;
const uint LIGHT_SLOTS = LIGHT_COUNT > 0u ? LIGHT_COUNT : 1u; // an array cannot be empty
// The buffer holds the lights by kind, points first, then directional lights, then spots
// (src/gpu_scene/lights.rs), and these say how many of the first two there are. With
// LIGHT_LOOPS_PER_KIND (forward.frag) each kind gets a loop of its own in which the kind is a
// constant, so a light runs only its own kind's code: llvmpipe runs a branch's code even
// where no pixel takes it, and in a scene of mixed kinds every light paid for every kind's
// shadow lookup.
layout(constant_id = SPEC_POINT_LIGHTS) const uint POINT_LIGHTS = 0u;
layout(constant_id = SPEC_DIRECTIONAL_LIGHTS) const uint DIRECTIONAL_LIGHTS = 0u;
// The material models of this pipeline's materials (MODEL_*_BIT; plan::features). Where
// they all use one, the model is a constant and the other's code goes; every shader that
// does not set it keeps both and reads Material.flags.x.
layout(constant_id = SPEC_MATERIAL_MODELS) const uint MATERIAL_MODELS = MODEL_EXPLICIT_BIT | MODEL_METAL_ROUGH_BIT;
const bool ONLY_METAL_ROUGH = MATERIAL_MODELS == MODEL_METAL_ROUGH_BIT;
const bool ONLY_EXPLICIT = MATERIAL_MODELS == MODEL_EXPLICIT_BIT;
// Each loop is a copy of the lighting and shadow code that the driver inlines and optimises
// before it folds a loop's count, so each stands behind a test of its count, which
// gpu::specialize decides before the driver sees the shader: a scene of one kind keeps one
// loop and a scene without lights none. (Without the tests, the empty loops made
// builtin:wgpu-mipmap's pipeline 23-36 ms to create against 18-19, and three loops made a
// scene of one kind's 25 ms slower.) forward.vert, whose flat and Gouraud code calls the sum
// four times, has the one loop over every light (LIGHT_LOOPS_ONE) or, in its variant for
// scenes without lights, none (LIGHT_LOOPS_NONE). Every other shader that includes this file
// has the one loop.
#ifndef LIGHT_LOOPS
#define LIGHT_LOOPS LIGHT_LOOPS_ONE
#endif
#define LIGHT_KINDS_PRESENT LIGHT_KINDS

#include "bindings.glsl"
#include "blinn_phong.glsl"

layout(set = SET_SCENE, binding = BINDING_FRAME, std140) uniform FrameBlock { Frame frame; };
// Lights and the draw's material are uniform buffers, not storage buffers, and the
// material's is bound per draw at a dynamic offset: on llvmpipe (Mesa 22.3) a uniform-buffer
// load at an offset the same for every pixel is one scalar load, while every storage-buffer
// load in a fragment shader is a loop over the SIMD lanes. Measured on builtin:wgpu-shadow,
// the forward pass took half the time after this change (README, Performance).
layout(set = SET_SCENE, binding = BINDING_LIGHTS, std140) uniform LightBlock { Light lights[LIGHT_SLOTS]; };
layout(set = SET_SCENE, binding = BINDING_DRAWS, std430) readonly buffer DrawBlock { Draw draws[]; };
layout(set = SET_SCENE, binding = BINDING_VERTICES, std430) readonly buffer VertexBlock { Vertex vertices[]; };
layout(set = SET_SCENE, binding = BINDING_INDICES, std430) readonly buffer IndexBlock { uint indices[]; };
layout(set = SET_MATERIAL, binding = BINDING_MATERIAL, std140) uniform MaterialBlock { Material material; };

#include "shadow.glsl"

layout(push_constant) uniform PushBlock {
    uint draw_index;
    uint first_index;
    int base_vertex;
    uint pad;
} push;

// Unit vector from p toward the viewer: toward the eye for a perspective camera, against the
// viewing direction for an orthographic one.
vec3 view_vector(vec3 p) {
    return frame.eye.w > 0.5 ? safe_normalize(frame.eye.xyz - p) : -frame.view_dir.xyz;
}

// The light-dependent parts of the equation, summed over every light:
// diffuse = sum I/r^2 * max(0, n.l) and specular = sum I/r^2 * max(0, n.h)^p. The material's
// kd and ks multiply them afterwards, which is the same sum because kd and ks are the same
// for every light; it lets Gouraud and flat shading apply textures per pixel.
struct LightSums {
    vec3 diffuse;
    vec3 specular;
};

// Adds one light's terms to `sums`. n lights the point; n_shadow (the surface's own normal)
// offsets its shadow lookups.
void add_light(inout LightSums sums, Light light, vec3 p, vec3 v, vec3 n, vec3 n_shadow, float shininess) {
    vec3 l;
    vec3 irradiance;
    light_incidence(light, p, l, irradiance);
    if (any(greaterThan(irradiance, vec3(0.0)))) {
        irradiance *= shadow_factor(light, p, n_shadow);
    }
    vec2 f = light_factors(n, v, l, shininess);
    sums.diffuse += irradiance * f.x;
    // Unused when the material has no specular term, so its computation goes too.
    sums.specular += SPECULAR ? irradiance * f.y : vec3(0.0);
}

// The lights in slots [first, end), all of kind `kind` (LIGHT_*): written over the loaded
// one, a constant there drops the other kinds' code.
void add_lights_of_kind(inout LightSums sums, uint first, uint end, uint kind, vec3 p, vec3 v, vec3 n,
                        vec3 n_shadow, float shininess) {
    for (uint i = first; i < end; ++i) {
        Light light = lights[i];
        light.kind.x = kind;
        add_light(sums, light, p, v, n, n_shadow, shininess);
    }
}

LightSums light_sums_offset(vec3 p, vec3 n, vec3 n_shadow, float shininess) {
    vec3 v = view_vector(p);
    LightSums sums = LightSums(vec3(0.0), vec3(0.0));
#if LIGHT_LOOPS == LIGHT_LOOPS_PER_KIND
    const uint directional_end = POINT_LIGHTS + DIRECTIONAL_LIGHTS;
    if (POINT_LIGHTS > 0u) {
        add_lights_of_kind(sums, 0u, POINT_LIGHTS, LIGHT_POINT, p, v, n, n_shadow, shininess);
    }
    if (DIRECTIONAL_LIGHTS > 0u) {
        add_lights_of_kind(sums, POINT_LIGHTS, directional_end, LIGHT_DIRECTIONAL, p, v, n, n_shadow, shininess);
    }
    if (LIGHT_COUNT > directional_end) {
        add_lights_of_kind(sums, directional_end, LIGHT_COUNT, LIGHT_SPOT, p, v, n, n_shadow, shininess);
    }
#elif LIGHT_LOOPS == LIGHT_LOOPS_ONE
    // One loop over a constant count, which the compiler can unroll into loads at constant
    // offsets. (Written as add_lights_of_kind(i, i + 1, ...) per light, the loop stayed
    // rolled and builtin:wgpu-shadow's forward pass took 2.8 times as long.)
    for (uint i = 0u; i < LIGHT_COUNT; ++i) {
        add_light(sums, lights[i], p, v, n, n_shadow, shininess);
    }
#endif
    return sums;
}

LightSums light_sums(vec3 p, vec3 n, float shininess) {
    return light_sums_offset(p, n, n, shininess);
}

// L = ka*Ia*occlusion + kd*diffuse + ks*specular.
vec3 combine(BlinnPhong c, LightSums s, float occlusion) {
    return c.ka.rgb * frame.ambient.rgb * occlusion + c.kd.rgb * s.diffuse + c.ks_shininess.rgb * s.specular;
}

// Whether m is shaded by the metallic-roughness rule: a constant where the pipeline's
// materials all use one model (MATERIAL_MODELS).
bool is_metal_rough(Material m) {
    return ONLY_METAL_ROUGH || (!ONLY_EXPLICIT && m.flags.x == MODEL_METAL_ROUGH);
}

// The metallic-roughness to Blinn-Phong rule of src/scene/material.rs.
const float MAX_SHININESS = 8192.0;
BlinnPhong from_metal_rough(vec3 base, float metallic, float roughness) {
    metallic = clamp(metallic, 0.0, 1.0);
    float alpha = clamp(roughness, 0.0, 1.0);
    alpha *= alpha;
    float p = alpha > 0.0 ? 2.0 / (alpha * alpha) - 2.0 : MAX_SHININESS;
    vec3 ks = mix(vec3(0.04), base, metallic);
    return BlinnPhong(vec4(base, 0.0), vec4(base * (1.0 - metallic), 0.0), vec4(ks, clamp(p, 1.0, MAX_SHININESS)));
}

// The material's coefficients from its factors alone (no texture): what flat and Gouraud
// shading use for the exponent p, which they need before any texture is sampled.
BlinnPhong factor_coefficients(Material m) {
    if (is_metal_rough(m)) {
        return from_metal_rough(m.base_color.rgb, m.params.x, m.params.y);
    }
    return m.coefficients;
}

#endif
