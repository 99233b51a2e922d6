// The volume pass's parameters and its transfer function, shared by volume.comp and
// volume_occupancy.comp (src/passes/volume.rs fills the block).
#ifndef BLINN_VOLUME_GLSL
#define BLINN_VOLUME_GLSL

layout(set = SET_COMPUTE, binding = BINDING_VOLUME_PARAMS, std140) uniform ParamsBlock {
    mat4 world_to_box;   // world (camera-relative) to the unit cube of texture coordinates
    vec4 look;           // x: density, y: brightness, z: lookup offset, w: lookup scale
    vec4 march;          // x: step (world units), y: cutoff, z: reference step for the
                         // opacity correction (0: none), w: jitter (1: on)
    uvec4 counts;        // x: max steps, y: transfer points, z: back to front (1), w: transfer
                         // before interpolation (1)
    vec4 transfer_x[4];  // the points' x, four to a vec4
    vec4 transfer_rgba[16];
    uvec4 dims;          // xyz: the volume's size in voxels; w: empty-space skipping (1)
    vec4 shading;        // lit samples (volume.comp's SHADED): x: ks, y: p
} params;

// Empty-space skipping's blocks: VOLUME_BLOCK voxels a side.
const uint VOLUME_BLOCK = 8u;

float transfer_point_x(uint i) {
    return params.transfer_x[i / 4u][i % 4u];
}

vec4 transfer(float x) {
    uint n = params.counts.y;
    if (n == 0u) {
        return vec4(0.0);
    }
    if (x <= transfer_point_x(0u)) {
        return params.transfer_rgba[0];
    }
    for (uint i = 1u; i < n; ++i) {
        float x1 = transfer_point_x(i);
        if (x <= x1) {
            float x0 = transfer_point_x(i - 1u);
            float t = x1 > x0 ? (x - x0) / (x1 - x0) : 1.0;
            return mix(params.transfer_rgba[i - 1u], params.transfer_rgba[i], t);
        }
    }
    return params.transfer_rgba[n - 1u];
}

// Whether the transfer function's alpha (times the density) is 0 for every value in
// [lo, hi]: the largest alpha of a piecewise-linear function on an interval is at its ends
// or at a point inside. The interval is widened by a little, so that a filtered value that
// rounds past a block's min or max still finds alpha 0.
bool transfer_clear(float lo, float hi) {
    if (params.look.x == 0.0) {
        return true;
    }
    float a = (lo - params.look.z) * params.look.w;
    float b = (hi - params.look.z) * params.look.w;
    float x0 = min(a, b);
    float x1 = max(a, b);
    float pad = 1e-5 * max(1.0, max(abs(x0), abs(x1)));
    x0 -= pad;
    x1 += pad;
    if (transfer(x0).a != 0.0 || transfer(x1).a != 0.0) {
        return false;
    }
    for (uint i = 0u; i < params.counts.y; ++i) {
        float x = transfer_point_x(i);
        if (x > x0 && x < x1 && params.transfer_rgba[i].a != 0.0) {
            return false;
        }
    }
    return true;
}

#endif
