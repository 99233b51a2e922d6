#version 460
#include "scene.glsl"

layout(constant_id = 0) const uint SHADING = 2u;

layout(location = 0) in vec3 in_world_pos;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_gouraud;
layout(location = 3) flat in vec3 in_flat;

layout(location = 0) out vec4 out_color;

void main() {
    vec3 color;
    if (SHADING == 0u) {
        color = in_flat;
    } else if (SHADING == 1u) {
        color = in_gouraud;
    } else {
        // Interpolated normals are shorter than unit: renormalise before lighting.
        color = shade(in_world_pos, safe_normalize(in_normal), draws[push.draw_index].material);
    }
    out_color = vec4(color, 1.0);
}
