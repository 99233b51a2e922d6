#version 460
// The skybox pass: one triangle that covers the whole target, carrying each corner's view
// ray. Points on the near plane are an affine function of the screen position, so the
// interpolated ray is exact and the fragment shader only normalises it (a matrix product
// and a division per pixel fewer, as wgpu's skybox example does it).
#include "scene.glsl"

layout(location = VARYING_SKY_RAY) out vec3 out_ray;

void main() {
    vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2)) * 2.0 - 1.0;
    // A point on the near plane (depth 1, reversed) back in world space; the ray runs from
    // the eye through it. An orthographic camera looks along one direction everywhere.
    vec4 near = frame.inv_view_proj * vec4(p, 1.0, 1.0);
    out_ray = frame.eye.w > 0.5 ? near.xyz / near.w - frame.eye.xyz : frame.view_dir.xyz;
    gl_Position = vec4(p, 0.0, 1.0);
}
