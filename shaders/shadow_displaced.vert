#version 460
// Shadow pass vertex shader for displaced materials: the world-space vertex, its normal and
// its UVs, as forward.vert hands them to forward.tesc, which sets the same levels here as in
// the camera's view (shadow.tese then displaces and projects to the light).
#include "bindings.glsl"
#include "tess_io.glsl"

layout(set = SET_SCENE, binding = BINDING_DRAWS, std430) readonly buffer DrawBlock { Draw draws[]; };
layout(set = SET_SCENE, binding = BINDING_VERTICES, std430) readonly buffer VertexBlock { Vertex vertices[]; };
layout(set = SET_MATERIAL, binding = BINDING_MATERIAL, std140) uniform MaterialBlock { Material material; };

layout(push_constant) uniform ShadowPush {
    mat4 view_proj;
    uint draw_index;
} push;

TESS_VARYINGS(out, out_, )

void main() {
    // Instance k of an instanced draw reads the draw constants k after the first's.
    uint draw = push.draw_index + uint(gl_InstanceIndex);
    Draw d = draws[draw];
    out_draw = draw;
    Material m = material;
    Vertex vtx = vertices[gl_VertexIndex];
    vec3 world = (d.model * vec4(vtx.position.xyz, 1.0)).xyz;
    vec3 n = mat3(d.normal_matrix) * vtx.normal.xyz;
    float l = length(n);
    out_world_pos = world;
    out_normal = l > 1e-30 ? n / l : vec3(0.0, 0.0, 1.0);
    out_tangent = vec4(mat3(d.model) * vtx.tangent.xyz, vtx.tangent.w);
    out_uv = vtx.uv;
    out_color = vtx.color;
    out_barycentric = vec3(0.0);
    out_object_pos = vtx.position.xyz;
    out_vertex_ao = 1.0;
    // Only the height slot is read downstream.
    out_slot_uv = vec4[3](vec4(0.0), vec4(0.0), vec4(0.0, 0.0, slot_uv(m.height_tex, vtx.uv)));
    gl_Position = vec4(world, 1.0);
}
