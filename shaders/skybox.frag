#version 460
// variants: ENV_SOURCE=ENV_CUBE,ENV_LAT_LONG
// The skybox: every pixel shows the environment along its view ray, E(d), filtered over
// the pixel's footprint.
#include "scene.glsl"
#include "env_lookup.glsl"

// Whether every pixel's footprint is under one texel of level 0
// (plan::minification::skybox_magnified, from the projection): then the level is 0
// everywhere, without working it out per pixel (a quarter of this pass on llvmpipe).
layout(constant_id = SPEC_MAGNIFIED) const bool MAGNIFIED = false;

layout(location = VARYING_SKY_RAY) in vec3 in_ray;
layout(location = OUTPUT_COLOR) out vec4 out_color;

void main() {
    // The level of the pixel's footprint: a wide view of a fine map would alias at level 0.
    vec3 d = normalize(in_ray);
    float lod = MAGNIFIED ? 0.0 : max(env_footprint_lod(d), 0.0);
    out_color = vec4(environment_radiance(d, lod), 1.0);
}
