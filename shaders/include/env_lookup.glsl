// Looking the environment up from the forward and skybox shaders: the cube map, or with
// --env-map spherical the lat-long map itself.
//
// ENV_LAT_LONG_ONLY (forward_lat_long.frag, used for textured scenes): no cube sampler is
// declared, and every lookup reads the lat-long map. On lavapipe (Mesa 22.3.6, LLVM 15) a
// shader that indexes the texture array dynamically and also declares a sampler of another
// kind (a cube, a 2D array) crashed LLVM when the draw's variant was compiled; a second
// plain 2D sampler does not (the shadow atlas is one, src/renderer/shadow_maps.rs).
#ifndef BLINN_ENV_LOOKUP_GLSL
#define BLINN_ENV_LOOKUP_GLSL

#include "bindings.glsl"
#include "environment.glsl"

// 0: no environment (the code below is never run), 1: cube map, 2: lat-long map.
layout(constant_id = 6) const uint ENV_MODE = 0u;
#ifndef ENV_LAT_LONG_ONLY
layout(set = SET_SCENE, binding = BINDING_ENV_CUBE) uniform samplerCube environment_cube;
#endif
layout(set = SET_SCENE, binding = BINDING_ENV_LAT_LONG) uniform sampler2D environment_lat_long;

// The cube face size N that levels are counted in, and the number of levels: the cube's,
// or for the lat-long map its width / 4 (the same texels per radian at the equator).
float env_face_size() {
#ifdef ENV_LAT_LONG_ONLY
    return float(textureSize(environment_lat_long, 0).x) / 4.0;
#else
    return float(textureSize(environment_cube, 0).x);
#endif
}

float env_levels() {
#ifdef ENV_LAT_LONG_ONLY
    return float(textureQueryLevels(environment_lat_long)) - 2.0;
#else
    return float(textureQueryLevels(environment_cube));
#endif
}

// E(d) for unit direction d, from mip level `lod` of the cube. The lat-long map's level
// with the same footprint: its texels span 2 pi / width at the equator, a cube's (pi / 2) /
// size at a face's centre. An explicit level, because u jumps at the seam, where implicit
// derivatives would pick the coarsest level.
vec3 environment_radiance(vec3 d, float lod) {
#ifdef ENV_LAT_LONG_ONLY
    return textureLod(environment_lat_long, lat_long_uv(d), lod).rgb;
#else
    if (ENV_MODE == 2u) {
        float ratio = float(textureSize(environment_lat_long, 0).x) / (4.0 * env_face_size());
        return textureLod(environment_lat_long, lat_long_uv(d), lod + log2(ratio)).rgb;
    }
    return textureLod(environment_cube, d, lod).rgb;
#endif
}

// The cube level whose texels are as large as this pixel's footprint in direction: d
// changes by |dd/dx| radians from one pixel to the next (d is unit), and a level-L texel of
// an N-texel face spans about (pi / 2) 2^L / N. Fragment shaders only, in uniform control
// flow (implicit derivatives).
float env_footprint_lod(vec3 d) {
    float change = max(length(dFdx(d)), length(dFdy(d)));
    return log2(max(change * 2.0 * env_face_size() / ENV_PI, 1e-8));
}

#endif
