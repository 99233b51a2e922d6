#version 460
// Shadow pass: the depth of every mesh instance seen from one light, into its shadow map.
// Depth only (no fragment shader); the matrix comes from src/shadow/views.rs.
#include "bindings.glsl"

layout(set = SET_SCENE, binding = BINDING_DRAWS, std430) readonly buffer DrawBlock { Draw draws[]; };
layout(set = SET_SCENE, binding = BINDING_VERTICES, std430) readonly buffer VertexBlock { Vertex vertices[]; };

layout(push_constant) uniform ShadowPush {
    mat4 view_proj;
    uint draw_index;
} push;

void main() {
    // Instance k of an instanced draw reads the draw constants k after the first's.
    Draw d = draws[push.draw_index + uint(gl_InstanceIndex)];
    vec3 p = vertices[gl_VertexIndex].position.xyz;
    gl_Position = push.view_proj * (d.model * vec4(p, 1.0));
}
