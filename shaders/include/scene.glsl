// The scene's descriptor set, and the full shading sum over every light.
#ifndef BLINN_SCENE_GLSL
#define BLINN_SCENE_GLSL

#include "bindings.glsl"
#include "blinn_phong.glsl"

layout(set = SET_SCENE, binding = BINDING_FRAME, std140) uniform FrameBlock { Frame frame; };
layout(set = SET_SCENE, binding = BINDING_LIGHTS, std430) readonly buffer LightBlock { Light lights[]; };
layout(set = SET_SCENE, binding = BINDING_DRAWS, std430) readonly buffer DrawBlock { Draw draws[]; };
layout(set = SET_SCENE, binding = BINDING_VERTICES, std430) readonly buffer VertexBlock { Vertex vertices[]; };
layout(set = SET_SCENE, binding = BINDING_INDICES, std430) readonly buffer IndexBlock { uint indices[]; };

layout(push_constant) uniform PushBlock {
    uint draw_index;
    uint first_index;
    int base_vertex;
    uint pad;
} push;

// L at world position p with unit normal n (or zero) for the given material.
vec3 shade(vec3 p, vec3 n, Material m) {
    vec3 v = safe_normalize(frame.eye.xyz - p);
    vec3 radiance = m.ka.rgb * frame.ambient.rgb;
    for (uint i = 0u; i < frame.counts.x; ++i) {
        vec3 l;
        vec3 irradiance;
        light_incidence(lights[i], p, l, irradiance);
        radiance += blinn_phong_light(n, v, l, irradiance, m);
    }
    return radiance;
}

#endif
