#version 460
// Screen-space ambient occlusion, by the definition the f64 reference uses
// (src/reference/ao.rs): the fraction of cosine-weighted rays from the surface point that
// meet nothing within push.radius. Each ray is marched in STEPS steps; a step is blocked where
// the depth buffer holds a surface in front of it by less than push.radius (a surface further
// in front is taken as passing in front of the ray, not through it: the thickness the screen
// cannot see), and where that surface lies above the tangent plane of the point by more
// than half a pixel's footprint: the depth buffer holds a surface only at pixel centres, and
// without that rule a plane seen at a grazing angle occludes itself (the pixel a step lands
// in shows the plane nearer than the step). A step that leaves the screen or passes behind
// the eye ends the ray unblocked.
// The rays are rotated and their steps offset per pixel by a hash, so the blur that follows
// averages independent errors instead of repeating one pattern.
#include "bindings.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(set = SET_COMPUTE, binding = BINDING_AO_FRAME, std140) uniform FrameBlock { Frame frame; };
layout(set = SET_COMPUTE, binding = BINDING_AO_DEPTH) uniform sampler2D depth_buffer;
layout(set = SET_COMPUTE, binding = BINDING_AO_NORMALS) uniform sampler2D normals;
layout(set = SET_COMPUTE, binding = BINDING_AO_OUTPUT, rgba16f) uniform writeonly image2D ao_out;

layout(push_constant) uniform Push {
    float radius;
    uint samples;
    uint seed;
} push;

const uint STEPS = 8u;
const float PI = 3.14159265358979;

// A hash of two words to [0, 1) (PCG-style mixing).
float hash01(uvec2 v) {
    uint h = v.x * 747796405u + v.y * 2891336453u + 0x9e3779b9u;
    h = ((h >> ((h >> 28u) + 4u)) ^ h) * 277803737u;
    h = (h >> 22u) ^ h;
    return float(h) * (1.0 / 4294967296.0);
}

// World position of the depth-buffer point at uv (0..1 across the frame) with depth d.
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
    vec2 uv = (vec2(id) + 0.5) / vec2(size);
    vec4 packed = textureLod(normals, uv, 0.0);
    float d = textureLod(depth_buffer, uv, 0.0).r;
    // Nothing drawn here (reverse-Z clears to 0): open.
    if (packed.a < 0.5 || d <= 0.0) {
        imageStore(ao_out, id, vec4(1.0));
        return;
    }
    vec3 n = normalize(packed.xyz * 2.0 - 1.0);
    vec3 p = world_at(uv, d);
    // A pixel's extent at p's distance, across the view ray: the point one pixel up at the
    // same depth.
    float footprint = length(world_at(uv + vec2(0.0, 1.0 / float(size.y)), d) - p);
    // A tangent frame about n.
    vec3 t = normalize(abs(n.z) < 0.999 ? cross(n, vec3(0.0, 0.0, 1.0)) : cross(n, vec3(1.0, 0.0, 0.0)));
    vec3 b = cross(n, t);
    float rotation = hash01(uvec2(id) ^ uvec2(push.seed, push.seed * 7u));
    float step_offset = hash01(uvec2(id.yx) + uvec2(17u, push.seed));
    // Off the surface by half a pixel and a small part of the radius.
    float lift = 0.5 * footprint + push.radius * 1e-3;
    vec3 origin = p + n * lift;
    uint open = 0u;
    for (uint k = 0u; k < push.samples; ++k) {
        // Cosine-weighted: uniform on the disk (stratified in radius, golden-angle spaced),
        // lifted to the hemisphere.
        float r = sqrt((float(k) + 0.5) / float(push.samples));
        float phi = 2.0 * PI * (float(k) * 0.618034 + rotation);
        vec3 dir = t * (r * cos(phi)) + b * (r * sin(phi)) + n * sqrt(max(1.0 - r * r, 0.0));
        bool blocked = false;
        for (uint s = 0u; s < STEPS && !blocked; ++s) {
            float along = push.radius * (float(s) + step_offset) / float(STEPS);
            vec3 x = origin + dir * along;
            vec4 clip = frame.view_proj * vec4(x, 1.0);
            if (clip.w <= 0.0) {
                break;
            }
            vec3 ndc = clip.xyz / clip.w;
            vec2 suv = ndc.xy * 0.5 + 0.5;
            if (any(lessThan(suv, vec2(0.0))) || any(greaterThan(suv, vec2(1.0)))) {
                break;
            }
            float scene_d = textureLod(depth_buffer, suv, 0.0).r;
            // Reverse-Z: larger is nearer. The stored surface is in front of x...
            if (scene_d > ndc.z) {
                vec3 q = world_at(suv, scene_d);
                // ...by how much, along the eye's ray through it.
                float behind = length(x - frame.eye.xyz) - length(q - frame.eye.xyz);
                blocked = behind < push.radius && dot(q - p, n) > lift;
            }
        }
        open += blocked ? 0u : 1u;
    }
    float ao = float(open) / float(push.samples);
    imageStore(ao_out, id, vec4(vec3(ao), 1.0));
}
