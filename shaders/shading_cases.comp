#version 460
// Test kernel: evaluates the forward pass's Blinn-Phong code (blinn_phong.glsl) on explicit
// inputs, so that hard cases (v = -l, p = 0, r = 0, n.l < 0, zero normals) are checked
// exactly against the f64 reference in src/reference.
#include "blinn_phong.glsl"

layout(local_size_x = 64) in;

struct ShadingCase {
    vec4 position;
    vec4 normal;
    vec4 eye;
    Light light;
    BlinnPhong material;
};

layout(set = SET_COMPUTE, binding = BINDING_CASES, std430) readonly buffer Cases { ShadingCase cases[]; };
layout(set = SET_COMPUTE, binding = BINDING_RESULTS, std430) writeonly buffer Results { vec4 results[]; };
layout(push_constant) uniform PushBlock { uint count; } push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) {
        return;
    }
    ShadingCase c = cases[i];
    vec3 p = c.position.xyz;
    vec3 n = safe_normalize(c.normal.xyz);
    vec3 v = safe_normalize(c.eye.xyz - p);
    vec3 l;
    vec3 irradiance;
    light_incidence(c.light, p, l, irradiance);
    results[i] = vec4(blinn_phong_light(n, v, l, irradiance, c.material), 0.0);
}
