#version 460
// Empty-space skipping's grid, once per volume: for each block of VOLUME_BLOCK^3 voxels, the
// smallest and largest value of its voxels and a one-voxel apron around them (a trilinear
// sample in the block reads its neighbours), and whether the transfer function's alpha is 0
// over that whole range: 0 for an empty block, which the volume pass's rays step over.
#include "bindings.glsl"
#include "volume.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;

layout(set = SET_COMPUTE, binding = BINDING_VOLUME_DATA) uniform sampler3D volume;
layout(set = SET_COMPUTE, binding = BINDING_VOLUME_OCCUPANCY, r32f) uniform writeonly image3D grid;

void main() {
    ivec3 block = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(block, imageSize(grid)))) {
        return;
    }
    ivec3 dims = ivec3(params.dims.xyz);
    ivec3 first = max(block * int(VOLUME_BLOCK) - 1, ivec3(0));
    ivec3 last = min((block + 1) * int(VOLUME_BLOCK), dims - 1);
    float lo = 3.4e38;
    float hi = -3.4e38;
    for (int z = first.z; z <= last.z; ++z) {
        for (int y = first.y; y <= last.y; ++y) {
            for (int x = first.x; x <= last.x; ++x) {
                float v = texelFetch(volume, ivec3(x, y, z), 0).r;
                lo = min(lo, v);
                hi = max(hi, v);
            }
        }
    }
    imageStore(grid, block, vec4(transfer_clear(lo, hi) ? 0.0 : 1.0));
}
