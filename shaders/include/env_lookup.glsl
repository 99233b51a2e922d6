// Looking the environment up from the forward and skybox shaders: the cube map, or with
// --env-map spherical the lat-long map itself.
#ifndef BLINN_ENV_LOOKUP_GLSL
#define BLINN_ENV_LOOKUP_GLSL

#include "bindings.glsl"
#include "environment.glsl"

// 0: no environment (the code below is never run), 1: cube map, 2: lat-long map.
layout(constant_id = 6) const uint ENV_MODE = 0u;
layout(set = SET_SCENE, binding = BINDING_ENV_CUBE) uniform samplerCube environment_cube;
layout(set = SET_SCENE, binding = BINDING_ENV_LAT_LONG) uniform sampler2D environment_lat_long;

// E(d) for unit direction d, from mip level `lod` of the cube. The lat-long map's level
// with the same footprint: its texels span 2 pi / width at the equator, a cube's (pi / 2) /
// size at a face's centre. An explicit level, because u jumps at the seam, where implicit
// derivatives would pick the coarsest level.
vec3 environment_radiance(vec3 d, float lod) {
    if (ENV_MODE == 2u) {
        float ratio = float(textureSize(environment_lat_long, 0).x) / (4.0 * float(textureSize(environment_cube, 0).x));
        return textureLod(environment_lat_long, lat_long_uv(d), lod + log2(ratio)).rgb;
    }
    return textureLod(environment_cube, d, lod).rgb;
}

// The cube level whose texels are as large as this pixel's footprint in direction: d
// changes by |dd/dx| radians from one pixel to the next (d is unit), and a level-L texel of
// an N-texel face spans about (pi / 2) 2^L / N. Fragment shaders only, in uniform control
// flow (implicit derivatives).
float env_footprint_lod(vec3 d) {
    float change = max(length(dFdx(d)), length(dFdy(d)));
    return log2(max(change * 2.0 * float(textureSize(environment_cube, 0).x) / ENV_PI, 1e-8));
}

#endif
