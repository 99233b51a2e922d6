#version 460
// Tessellation evaluation of the shadow pass for displaced materials: the vertex forward.tese
// makes (include/displace.glsl, at the levels forward.tesc sets from the camera), seen from
// the light. Depth only.
#include "bindings.glsl"
#include "tess_io.glsl"

layout(triangles, equal_spacing, cw) in;

layout(constant_id = SPEC_TEXTURE_COUNT) const uint TEXTURE_COUNT = 1u;

layout(set = SET_MATERIAL, binding = BINDING_MATERIAL, std140) uniform MaterialBlock { Material material; };
layout(set = SET_SCENE, binding = BINDING_TEXTURES) uniform sampler2D textures[TEXTURE_COUNT];

layout(push_constant) uniform ShadowPush {
    mat4 view_proj;
    uint draw_index;
} push;

TESS_VARYINGS(in, in_, [])
#include "displace.glsl"

void main() {
    gl_Position = push.view_proj * vec4(displaced_position(material), 1.0);
}
