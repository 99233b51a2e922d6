#version 460
// Test kernel: improved noise (noise.glsl) and its gradient on explicit inputs, through the
// float path (a point) or the split path (an integer cell and a fraction), against
// src/reference/noise.rs.
#include "interface.glsl"

layout(set = SET_COMPUTE, binding = BINDING_CASES_TABLE, std140) uniform TableBlock { uvec4 permutation[16]; } table;
#define NOISE_TABLE table.permutation
#include "noise.glsl"

layout(local_size_x = 64) in;

struct NoiseCase {
    vec4 point;   // xyz: the point, or the fraction in the split path; w: the path, below
    uvec4 cell;   // xyz: the cell's corner (its low eight bits matter) in the split path; w: octaves
    vec4 octave;  // x: lacunarity, y: gain, z: footprint
};

// NoiseCase.point.w: which function runs.
const float PATH_POINT = 0.0;
const float PATH_SPLIT = 1.0;
const float PATH_FBM = 2.0;
const float PATH_TURBULENCE = 3.0;

layout(set = SET_COMPUTE, binding = BINDING_CASES, std430) readonly buffer Cases { NoiseCase cases[]; };
layout(set = SET_COMPUTE, binding = BINDING_RESULTS, std430) writeonly buffer Results { vec4 results[]; };
layout(push_constant) uniform PushBlock { uint count; } push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) {
        return;
    }
    NoiseCase c = cases[i];
    if (c.point.w == PATH_SPLIT) {
        results[i] = noise_cell(c.cell.xyz, c.point.xyz);
    } else if (c.point.w == PATH_FBM || c.point.w == PATH_TURBULENCE) {
        results[i] = noise_octaves(c.point.xyz, c.cell.w, c.octave.x, c.octave.y, c.point.w == PATH_TURBULENCE, c.octave.z);
    } else {
        results[i] = noise_grad(c.point.xyz);
    }
}
