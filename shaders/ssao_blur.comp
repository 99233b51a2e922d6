#version 460
// The SSAO's bilateral blur: each texel the weighted mean of the 5x5 around it, a tap's
// weight its Gaussian distance weight times how alike its surface is: the same plane within
// a tenth of the AO radius (the tap's point against this texel's tangent plane) and a
// normal within about 25 degrees. Edges between surfaces stay sharp, and the background
// (no geometry) neither takes nor gives AO.
#include "bindings.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(set = SET_COMPUTE, binding = BINDING_AO_FRAME, std140) uniform FrameBlock { Frame frame; };
layout(set = SET_COMPUTE, binding = BINDING_AO_DEPTH) uniform sampler2D depth_buffer;
layout(set = SET_COMPUTE, binding = BINDING_AO_NORMALS) uniform sampler2D normals;
layout(set = SET_COMPUTE, binding = BINDING_AO_INPUT) uniform sampler2D ao_in;
layout(set = SET_COMPUTE, binding = BINDING_AO_OUTPUT, rgba16f) uniform writeonly image2D ao_out;

layout(push_constant) uniform Push {
    float radius;
    uint samples;
    uint seed;
} push;

vec3 world_at(vec2 uv, float d) {
    vec4 w = frame.inv_view_proj * vec4(uv * 2.0 - 1.0, d, 1.0);
    return w.xyz / w.w;
}

void main() {
    ivec2 size = imageSize(ao_out);
    ivec2 id = ivec2(gl_GlobalInvocationID.xy);
    if (id.x >= size.x || id.y >= size.y) {
        return;
    }
    vec2 texel = 1.0 / vec2(size);
    vec2 uv = (vec2(id) + 0.5) * texel;
    vec4 packed = textureLod(normals, uv, 0.0);
    float d = textureLod(depth_buffer, uv, 0.0).r;
    if (packed.a < 0.5 || d <= 0.0) {
        imageStore(ao_out, id, vec4(1.0));
        return;
    }
    vec3 n = normalize(packed.xyz * 2.0 - 1.0);
    vec3 p = world_at(uv, d);
    float plane_tolerance = push.radius * 0.1;
    float sum = 0.0;
    float weights = 0.0;
    for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
            vec2 tap = uv + vec2(dx, dy) * texel;
            vec4 tap_normal = textureLod(normals, tap, 0.0);
            float tap_d = textureLod(depth_buffer, tap, 0.0).r;
            if (tap_normal.a < 0.5 || tap_d <= 0.0) {
                continue;
            }
            vec3 q = world_at(tap, tap_d);
            float off_plane = abs(dot(q - p, n)) / plane_tolerance;
            float alike = max(dot(normalize(tap_normal.xyz * 2.0 - 1.0), n), 0.0);
            float w = exp(-0.5 * float(dx * dx + dy * dy) / 2.25) * exp(-off_plane * off_plane) * pow(alike, 16.0);
            sum += w * textureLod(ao_in, tap, 0.0).r;
            weights += w;
        }
    }
    // The centre tap always counts (weight 1), so weights > 0.
    imageStore(ao_out, id, vec4(vec3(sum / weights), 1.0));
}
