#version 460
// The forward fragment shader (include/forward_main.glsl), one variant per set of bindings a
// scene's descriptor set may have (src/plan/features.rs picks it).
// variants: HAS_SHADOW_ATLAS=0,1 HAS_TEXTURES=TEXTURES_NONE,TEXTURES_SAMPLED,TEXTURES_EWA ENV_SOURCE=ENV_NONE,ENV_CUBE,ENV_LAT_LONG HAS_SOLID_VOLUMES=0,1 HAS_SSAO=0,1
// A loop per light kind, each behind a test of its count: with the counts specialization
// constants, gpu::specialize removes the loops of the kinds a scene lacks, and all of them
// in a scene without lights (include/scene.glsl).
#define LIGHT_LOOPS LIGHT_LOOPS_PER_KIND
#include "forward_main.glsl"
