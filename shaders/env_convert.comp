#version 460
// The environment pass: an equirectangular (lat-long) map into level 0 of a cube map, once
// per environment. Each cube texel takes the lat-long map at its centre's direction, from
// the mip level whose texels are about as large as the cube's (push.lod), so a cube smaller
// than the source averages rather than aliases. Levels below are blitted afterwards.
#include "interface.glsl"
#include "environment.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(set = SET_COMPUTE, binding = BINDING_CONVERT_LAT_LONG) uniform sampler2D lat_long;
layout(set = SET_COMPUTE, binding = BINDING_CONVERT_CUBE, rgba16f) uniform writeonly imageCube cube;

layout(push_constant) uniform Push {
    uint size;
    float lod;
} push;

void main() {
    uvec3 id = gl_GlobalInvocationID;
    if (id.x >= push.size || id.y >= push.size) {
        return;
    }
    vec2 st = (vec2(id.xy) + 0.5) / float(push.size) * 2.0 - 1.0;
    vec3 d = normalize(cube_face_direction(id.z, st));
    imageStore(cube, ivec3(id), vec4(textureLod(lat_long, lat_long_uv(d), push.lod).rgb, 1.0));
}
