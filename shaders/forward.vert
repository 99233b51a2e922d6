#version 460
// Forward pass vertex shader. SHADING selects the shading frequency of the lecture notes:
//   0 flat:    one face normal per triangle, lit once at the centroid (non-indexed draw);
//   1 gouraud: lit per vertex, colour interpolated;
//   2 phong:   position and normal interpolated, lit per pixel in forward.frag.
#include "scene.glsl"

layout(constant_id = 0) const uint SHADING = 2u;

layout(location = 0) out vec3 out_world_pos;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec3 out_gouraud;
layout(location = 3) flat out vec3 out_flat;

vec3 to_world(Draw d, vec3 p) {
    return (d.model * vec4(p, 1.0)).xyz;
}

vec3 normal_to_world(Draw d, vec3 n) {
    return safe_normalize(mat3(d.normal_matrix) * n);
}

void main() {
    Draw d = draws[push.draw_index];
    uint vertex_id;
    if (SHADING == 0u) {
        // Non-indexed draw over 3 * triangles: fetch this vertex's triangle from the index buffer.
        uint first = push.first_index + (uint(gl_VertexIndex) / 3u) * 3u;
        Vertex a = vertices[int(indices[first]) + push.base_vertex];
        Vertex b = vertices[int(indices[first + 1u]) + push.base_vertex];
        Vertex c = vertices[int(indices[first + 2u]) + push.base_vertex];
        vertex_id = uint(int(indices[push.first_index + uint(gl_VertexIndex)]) + push.base_vertex);
        vec3 face_n = normal_to_world(d, cross(b.position.xyz - a.position.xyz, c.position.xyz - a.position.xyz));
        vec3 face_center = to_world(d, (a.position.xyz + b.position.xyz + c.position.xyz) / 3.0);
        out_flat = shade(face_center, face_n, d.material);
    } else {
        vertex_id = uint(gl_VertexIndex);
        out_flat = vec3(0.0);
    }
    Vertex vtx = vertices[vertex_id];
    vec3 world = to_world(d, vtx.position.xyz);
    vec3 n = normal_to_world(d, vtx.normal.xyz);
    out_world_pos = world;
    out_normal = n;
    out_gouraud = SHADING == 1u ? shade(world, n, d.material) : vec3(0.0);
    gl_Position = frame.view_proj * vec4(world, 1.0);
}
