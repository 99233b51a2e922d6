#version 460
// Tessellation control for displaced materials: the levels of each triangle's edges. With
// --tessellation N every edge gets N (at most the device's maximum); with auto, an edge's
// level is its length on screen over --tess-edge pixels. Each edge's level depends on that
// edge's two end points alone, computed the same way from either triangle that shares it,
// so neighbouring patches split a shared edge alike and the displaced mesh has no cracks.
#include "bindings.glsl"
#include "tess_io.glsl"

layout(vertices = 3) out;

layout(constant_id = SPEC_TESS_LEVEL) const uint TESS_LEVEL = 0u;
layout(constant_id = SPEC_TESS_EDGE_PX) const uint TESS_EDGE_PX = 8u;
layout(constant_id = SPEC_TESS_MAX) const uint TESS_MAX = 64u;

layout(set = SET_SCENE, binding = BINDING_FRAME, std140) uniform FrameBlock { Frame frame; };

TESS_VARYINGS(in, in_, [])
TESS_VARYINGS(out, out_, [])

// The screen position of world point p in pixels (frame.counts.z is the target's height,
// counts.w its width); `behind` says the point is behind the eye.
vec2 to_pixels(vec3 p, out bool behind) {
    vec4 clip = frame.view_proj * vec4(p, 1.0);
    behind = clip.w <= 1e-6;
    return clip.xy / max(clip.w, 1e-6) * 0.5 * vec2(frame.counts.wz);
}

float edge_level(vec3 a, vec3 b) {
    if (TESS_LEVEL > 0u) {
        return float(min(TESS_LEVEL, TESS_MAX));
    }
    bool behind_a, behind_b;
    vec2 pa = to_pixels(a, behind_a);
    vec2 pb = to_pixels(b, behind_b);
    if (behind_a || behind_b) {
        return float(TESS_MAX);
    }
    return clamp(distance(pa, pb) / float(TESS_EDGE_PX), 1.0, float(TESS_MAX));
}

void main() {
    out_world_pos[gl_InvocationID] = in_world_pos[gl_InvocationID];
    out_normal[gl_InvocationID] = in_normal[gl_InvocationID];
    out_tangent[gl_InvocationID] = in_tangent[gl_InvocationID];
    out_uv[gl_InvocationID] = in_uv[gl_InvocationID];
    out_color[gl_InvocationID] = in_color[gl_InvocationID];
    out_barycentric[gl_InvocationID] = in_barycentric[gl_InvocationID];
    out_slot_uv[gl_InvocationID] = in_slot_uv[gl_InvocationID];
    out_object_pos[gl_InvocationID] = in_object_pos[gl_InvocationID];
    out_vertex_ao[gl_InvocationID] = in_vertex_ao[gl_InvocationID];
    out_draw[gl_InvocationID] = in_draw[gl_InvocationID];
    if (gl_InvocationID == 0) {
        // Outer level i belongs to the edge opposite corner i.
        float e0 = edge_level(in_world_pos[1], in_world_pos[2]);
        float e1 = edge_level(in_world_pos[2], in_world_pos[0]);
        float e2 = edge_level(in_world_pos[0], in_world_pos[1]);
        gl_TessLevelOuter[0] = e0;
        gl_TessLevelOuter[1] = e1;
        gl_TessLevelOuter[2] = e2;
        gl_TessLevelInner[0] = max(e0, max(e1, e2));
    }
}
