#version 460
// --debug overdraw, the count: every mesh instance where the forward pass puts it
// (src/plan/overdraw.rs says what is counted).
#include "bindings.glsl"

layout(set = SET_SCENE, binding = BINDING_FRAME, std140) uniform FrameBlock { Frame frame; };
layout(set = SET_SCENE, binding = BINDING_DRAWS, std430) readonly buffer DrawBlock { Draw draws[]; };
layout(set = SET_SCENE, binding = BINDING_VERTICES, std430) readonly buffer VertexBlock { Vertex vertices[]; };

layout(push_constant) uniform OverdrawPush {
    uint draw_index;
} push;

void main() {
    // Instance k of an instanced draw reads the draw constants k after the first's.
    Draw d = draws[push.draw_index + uint(gl_InstanceIndex)];
    vec3 p = vertices[gl_VertexIndex].position.xyz;
    gl_Position = frame.view_proj * vec4((d.model * vec4(p, 1.0)).xyz, 1.0);
}
