#version 460
// The forward fragment shader with the environment as a cube map (include/forward_main.glsl).
#include "forward_main.glsl"
