#version 460
// Forward pass fragment shader: the material's textures per pixel, then Blinn-Phong with the
// light sums of the chosen frequency (per face, per vertex, or computed here for Phong).
#include "surface.glsl"

layout(constant_id = 0) const uint SHADING = 2u;

layout(location = 0) in vec3 in_world_pos;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec4 in_tangent;
layout(location = 3) in vec4 in_uv;
layout(location = 4) in vec4 in_color;
layout(location = 5) in vec3 in_diffuse_front;
layout(location = 6) in vec3 in_specular_front;
layout(location = 7) in vec3 in_diffuse_back;
layout(location = 8) in vec3 in_specular_back;
layout(location = 9) flat in vec3 in_flat_diffuse_front;
layout(location = 10) flat in vec3 in_flat_specular_front;
layout(location = 11) flat in vec3 in_flat_diffuse_back;
layout(location = 12) flat in vec3 in_flat_specular_back;

layout(location = 0) out vec4 out_color;

void main() {
    Uvs uvs = uvs_at(in_uv);
    Material m = materials[draws[push.draw_index].info.x];
    Surface s = evaluate_surface(m, uvs, in_color);
    if (m.flags.y == ALPHA_MASK && s.alpha < m.params.w) {
        discard;
    }
    // Double-sided materials shade back faces with the normal flipped.
    bool back = m.flags.z != 0u && !gl_FrontFacing;
    LightSums sums;
    if (SHADING == 0u) {
        sums = back ? LightSums(in_flat_diffuse_back, in_flat_specular_back)
                    : LightSums(in_flat_diffuse_front, in_flat_specular_front);
    } else if (SHADING == 1u) {
        sums = back ? LightSums(in_diffuse_back, in_specular_back) : LightSums(in_diffuse_front, in_specular_front);
    } else {
        // Interpolated normals are shorter than unit: renormalise before lighting.
        vec3 n = safe_normalize(in_normal);
        vec4 t = in_tangent;
        if (back) {
            n = -n;
            t = -t; // tangent and bitangent flip with the normal
        }
        n = apply_normal_texture(m, uvs, n, t);
        sums = light_sums(in_world_pos, n, s.coefficients.ks_shininess.w);
    }
    vec3 color = combine(s.coefficients, sums, s.occlusion) + s.emission;
    out_color = vec4(color, m.flags.y == ALPHA_BLEND ? s.alpha : 1.0);
}
