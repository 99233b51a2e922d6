#version 460
// The forward fragment shader that reads the environment from its lat-long map only, for
// textured scenes: see ENV_LAT_LONG_ONLY in include/env_lookup.glsl.
#define ENV_LAT_LONG_ONLY
#include "forward_main.glsl"
