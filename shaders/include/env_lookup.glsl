// Looking the environment up from the forward and skybox shaders. ENV_SOURCE (a variant
// macro, see build.rs) says which of the scene's images is read, and only that one is
// declared:
//   ENV_NONE: none (the scene has no environment, or no material of it reflects);
//   ENV_CUBE: the cube map;
//   ENV_LAT_LONG: the lat-long map: --env-map spherical, and the forward shader of textured
//   scenes.
// Why textured scenes: on lavapipe (Mesa 22.3.6, LLVM 15) a shader that indexes the texture
// array dynamically and also declares a sampler of another kind (a cube, a 2D array)
// crashed LLVM when the draw's variant was compiled; a second plain 2D sampler does not
// (the shadow atlas is one, src/gpu_scene/shadow_maps.rs).
#ifndef BLINN_ENV_LOOKUP_GLSL
#define BLINN_ENV_LOOKUP_GLSL

#include "bindings.glsl"
#include "environment.glsl"

#ifndef ENV_SOURCE
#define ENV_SOURCE ENV_NONE
#endif
#if ENV_SOURCE == ENV_CUBE
layout(set = SET_SCENE, binding = BINDING_ENV_CUBE) uniform samplerCube environment_cube;
#elif ENV_SOURCE == ENV_LAT_LONG
layout(set = SET_SCENE, binding = BINDING_ENV_LAT_LONG) uniform sampler2D environment_lat_long;
#endif

// The cube face size N that levels are counted in, and the number of levels: the cube's,
// or for the lat-long map its width / 4 (the same texels per radian at the equator) and
// two levels fewer than it has (a 4N x 2N map has two more than an N-texel face).
float env_face_size() {
#if ENV_SOURCE == ENV_CUBE
    return float(textureSize(environment_cube, 0).x);
#elif ENV_SOURCE == ENV_LAT_LONG
    return float(textureSize(environment_lat_long, 0).x) / 4.0;
#else
    return 1.0;
#endif
}

float env_levels() {
#if ENV_SOURCE == ENV_CUBE
    return float(textureQueryLevels(environment_cube));
#elif ENV_SOURCE == ENV_LAT_LONG
    return float(textureQueryLevels(environment_lat_long)) - 2.0;
#else
    return 1.0;
#endif
}

// E(d) for unit direction d, at mip level `lod` counted as a cube's. The lat-long map's
// level with the same footprint is the same number: its texels span 2 pi / width at the
// equator, a cube's (pi / 2) / N at a face's centre, and N is width / 4. An explicit level,
// because u jumps at the seam, where implicit derivatives would pick the coarsest level.
vec3 environment_radiance(vec3 d, float lod) {
#if ENV_SOURCE == ENV_CUBE
    return textureLod(environment_cube, d, lod).rgb;
#elif ENV_SOURCE == ENV_LAT_LONG
    return textureLod(environment_lat_long, lat_long_uv(d), lod).rgb;
#else
    return vec3(0.0);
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
