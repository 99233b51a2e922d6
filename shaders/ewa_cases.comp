#version 460
// Test kernel: evaluates the EWA filter of shaders/include/ewa.glsl (the code behind
// `--filter ewa`) on explicit cases against one texture, so that it can be checked against
// the f64 reference in src/reference/ewa.rs, hard cases included.
//
// mode 0: results[i] = ewa_sample(texture, uv, ddx, ddy, wrap) with what it did.
// mode 1: results[i].color = texelFetch(texture, ivec2(uv), int(wrap.x)): reads the mip chain
//         back as the GPU stored it, so that the reference can filter the same texels.
#include "ewa.glsl"

layout(local_size_x = 64) in;

struct EwaCase {
    vec2 uv;
    vec2 ddx;
    vec2 ddy;
    uvec2 wrap; // s, t: EWA_WRAP_*
};

struct EwaResult {
    vec4 color;
    uvec2 info; // x: texelFetch calls, y: the finer level filtered
    float lod;  // the level position blended
    float pad;
};

layout(set = SET_COMPUTE, binding = BINDING_CASES, std430) readonly buffer Cases { EwaCase cases[]; };
layout(set = SET_COMPUTE, binding = BINDING_RESULTS, std430) writeonly buffer Results { EwaResult results[]; };
layout(set = SET_COMPUTE, binding = BINDING_CASES_TEXTURE) uniform sampler2D ewa_texture;
layout(push_constant) uniform PushBlock {
    uint count;
    uint mode;
} push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) {
        return;
    }
    EwaCase c = cases[i];
    if (push.mode == 1u) {
        results[i] = EwaResult(texelFetch(ewa_texture, ivec2(c.uv), int(c.wrap.x)), uvec2(1u, c.wrap.x), 0.0, 0.0);
        return;
    }
    uvec2 info;
    float lod;
    vec4 color = ewa_sample_info(ewa_texture, c.uv, c.ddx, c.ddy, c.wrap, info, lod);
    results[i] = EwaResult(color, info, lod, 0.0);
}
