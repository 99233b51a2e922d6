#version 460
// Bakes a solid texture (solid.glsl) into a volume: each texel holds (t, dt/dp) at its
// centre, the object-space point box_min + (i + 0.5) / N box_size, with every octave (the
// footprint is the sampler's business once baked). Sampled trilinearly at (p - box_min) /
// box_size, the texel centres give back exactly these values.
#include "bindings.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;

layout(set = SET_COMPUTE, binding = BINDING_BAKE_VOLUME, rgba16f) uniform writeonly image3D volume;
layout(set = SET_COMPUTE, binding = BINDING_BAKE_PARAMS, std140) uniform BakeBlock {
    Material material;
    vec4 box_min;
    vec4 box_size;
    uvec4 permutation[16];
} bake;

#define NOISE_TABLE bake.permutation
#include "solid.glsl"

void main() {
    ivec3 size = imageSize(volume);
    ivec3 id = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(id, size))) {
        return;
    }
    vec3 p = bake.box_min.xyz + (vec3(id) + 0.5) / vec3(size) * bake.box_size.xyz;
    imageStore(volume, id, solid_pattern(bake.material, p, 0.0));
}
