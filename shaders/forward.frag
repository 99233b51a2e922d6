#version 460
// The forward fragment shader (include/forward_main.glsl), one variant per set of bindings a
// scene's descriptor set may have (src/plan/features.rs picks it).
// variants: HAS_SHADOW_ATLAS=0,1 HAS_TEXTURES=TEXTURES_NONE,TEXTURES_SAMPLED,TEXTURES_EWA ENV_SOURCE=ENV_NONE,ENV_CUBE,ENV_LAT_LONG HAS_SOLID_VOLUMES=0,1 HAS_SSAO=0,1 LIGHT_LOOPS=LIGHT_LOOPS_NONE,LIGHT_LOOPS_ONE,LIGHT_LOOPS_PER_KIND
#include "forward_main.glsl"
