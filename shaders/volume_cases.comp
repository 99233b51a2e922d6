#version 460
// Test kernel: samples a 3D image at explicit coordinates and levels (textureLod, so the
// sampler's filter and its three address modes apply), or reads one texel (texelFetch).
#include "interface.glsl"

layout(local_size_x = 64) in;

struct VolumeCase {
    vec4 at;  // xyz: texture coordinates (or, for a fetch, the texel's integer coordinates); w: level
};

layout(set = SET_COMPUTE, binding = BINDING_CASES, std430) readonly buffer Cases { VolumeCase cases[]; };
layout(set = SET_COMPUTE, binding = BINDING_RESULTS, std430) writeonly buffer Results { vec4 results[]; };
layout(set = SET_COMPUTE, binding = BINDING_CASES_TEXTURE) uniform sampler3D volume;
layout(push_constant) uniform PushBlock { uint count; uint fetch; } push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) {
        return;
    }
    vec4 at = cases[i].at;
    results[i] = push.fetch != 0u ? texelFetch(volume, ivec3(at.xyz), int(at.w)) : textureLod(volume, at.xyz, at.w);
}
