#version 460
// Test kernel: the shadow filters of shaders/include/shadow.glsl (lit_filtered: hard,
// bilinear, PCF 3x3 and 5x5, read by gather) on explicit cases against one tile of a
// texture, so that tests/shadow_filters.rs can check them against an f64 filter of the same
// texels, the tile's guard ring included.
#define HAS_SHADOW_ATLAS 1
#include "shadow.glsl"

layout(local_size_x = 64) in;

struct ShadowCase {
    vec2 x;      // where the receiver lands, in texels of the tile (shadow_lookup's x)
    float depth; // the receiver's depth
    uint kernel; // SHADOW_HARD, SHADOW_BILINEAR, SHADOW_PCF3 or SHADOW_PCF5
};

layout(set = SET_COMPUTE, binding = BINDING_CASES, std430) readonly buffer Cases { ShadowCase cases[]; };
layout(set = SET_COMPUTE, binding = BINDING_RESULTS, std430) writeonly buffer Results { float results[]; };
layout(push_constant) uniform PushBlock {
    uint count;
    int origin_x;
    int origin_y;
    int side;
} push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) {
        return;
    }
    ShadowCase c = cases[i];
    Tile tile = Tile(ivec2(push.origin_x, push.origin_y), push.side);
    results[i] = lit_filtered(tile, c.x, c.depth, c.kernel);
}
