#version 460
// Tessellation evaluation for displaced materials, in the camera's view: each generated
// vertex displaced by include/displace.glsl. Its normal is the displaced surface's at the
// vertex ("displacement": detail between the generated vertices is interpolated away), or
// the patch normal that forward.frag bumps per pixel ("both": the bump map on top keeps the
// detail finer than the tessellation).
#include "bindings.glsl"
#include "tess_io.glsl"

// cw: the generated triangles keep the winding of the patch, corner 0 at u, 1 at v, 2 at w.
layout(triangles, equal_spacing, cw) in;

layout(constant_id = SPEC_TEXTURE_COUNT) const uint TEXTURE_COUNT = 1u;
// The material is bump-mapped on top of its displacement (HeightMode::Both).
layout(constant_id = SPEC_BUMP_MAP) const bool BUMP_MAP = false;

layout(set = SET_SCENE, binding = BINDING_FRAME, std140) uniform FrameBlock { Frame frame; };
layout(set = SET_MATERIAL, binding = BINDING_MATERIAL, std140) uniform MaterialBlock { Material material; };
layout(set = SET_SCENE, binding = BINDING_TEXTURES) uniform sampler2D textures[TEXTURE_COUNT];

TESS_VARYINGS(in, in_, [])
TESS_VARYINGS(out, out_, )
#include "displace.glsl"
// forward.frag's Gouraud and flat inputs: zero, as Phong shading leaves them.
layout(location = VARYING_DIFFUSE_FRONT) out vec3 out_diffuse_front;
layout(location = VARYING_SPECULAR_FRONT) out vec3 out_specular_front;
layout(location = VARYING_DIFFUSE_BACK) out vec3 out_diffuse_back;
layout(location = VARYING_SPECULAR_BACK) out vec3 out_specular_back;
layout(location = VARYING_FLAT_DIFFUSE_FRONT) flat out vec3 out_flat_diffuse_front;
layout(location = VARYING_FLAT_SPECULAR_FRONT) flat out vec3 out_flat_specular_front;
layout(location = VARYING_FLAT_DIFFUSE_BACK) flat out vec3 out_flat_diffuse_back;
layout(location = VARYING_FLAT_SPECULAR_BACK) flat out vec3 out_flat_specular_back;

void main() {
    Material m = material;
    vec3 p = displaced_position(m);
    out_world_pos = p;
    // With a bump map on top ("both"), the fragment shader bends the patch normal per pixel,
    // which keeps the detail finer than the tessellation; otherwise the displaced surface's
    // normal at this vertex is interpolated.
    out_normal = BUMP_MAP ? patch_normal() : displaced_normal(m);
    out_tangent = LERP3(in_tangent);
    out_uv = LERP3(in_uv);
    out_color = LERP3(in_color);
    out_barycentric = LERP3(in_barycentric);
    // The undisplaced point: a solid texture stays where the material is.
    out_object_pos = LERP3(in_object_pos);
    out_vertex_ao = LERP3(in_vertex_ao);
    out_draw = in_draw[0];
    for (int i = 0; i < 3; i++) {
        out_slot_uv[i] = LERP3(vec4[3](in_slot_uv[0][i], in_slot_uv[1][i], in_slot_uv[2][i]));
    }
    out_diffuse_front = vec3(0.0);
    out_specular_front = vec3(0.0);
    out_diffuse_back = vec3(0.0);
    out_specular_back = vec3(0.0);
    out_flat_diffuse_front = vec3(0.0);
    out_flat_specular_front = vec3(0.0);
    out_flat_diffuse_back = vec3(0.0);
    out_flat_specular_back = vec3(0.0);
    gl_Position = frame.view_proj * vec4(p, 1.0);
}
