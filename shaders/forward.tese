#version 460
// Tessellation evaluation for displaced materials: each generated vertex is interpolated
// from the patch's three corners, then moved along its interpolated normal by c h, with h the
// height map's red channel (level 0, bilinear) at the height slot's UV. Its normal is the displaced
// surface's: the bump formula of the same map at the vertex (reference::bump), so the shading
// carries the map's full detail whatever the tessellation, and no bump goes on top.
#include "bindings.glsl"
#include "tess_io.glsl"

// cw: the generated triangles keep the winding of the patch, corner 0 at u, 1 at v, 2 at w.
layout(triangles, equal_spacing, cw) in;

layout(constant_id = SPEC_TEXTURE_COUNT) const uint TEXTURE_COUNT = 1u;

layout(set = SET_SCENE, binding = BINDING_FRAME, std140) uniform FrameBlock { Frame frame; };
layout(set = SET_MATERIAL, binding = BINDING_MATERIAL, std140) uniform MaterialBlock { Material material; };
layout(set = SET_SCENE, binding = BINDING_TEXTURES) uniform sampler2D textures[TEXTURE_COUNT];

TESS_VARYINGS(in, in_, [])
TESS_VARYINGS(out, out_, )
// forward.frag's Gouraud and flat inputs: zero, as Phong shading leaves them.
layout(location = 5) out vec3 out_diffuse_front;
layout(location = 6) out vec3 out_specular_front;
layout(location = 7) out vec3 out_diffuse_back;
layout(location = 8) out vec3 out_specular_back;
layout(location = 9) flat out vec3 out_flat_diffuse_front;
layout(location = 10) flat out vec3 out_flat_specular_front;
layout(location = 11) flat out vec3 out_flat_diffuse_back;
layout(location = 12) flat out vec3 out_flat_specular_back;

vec3 safe_unit(vec3 v) {
    float l = length(v);
    return l > 1e-30 ? v / l : vec3(0.0, 0.0, 1.0);
}

#define LERP3(a) (gl_TessCoord.x * a[0] + gl_TessCoord.y * a[1] + gl_TessCoord.z * a[2])

// h at `uv`, bilinear over level 0 with the texture repeating. It is filtered here with
// texelFetch rather than by the sampler: llvmpipe's LLVM 15 crashes (in SelectionDAG) when it
// compiles a filtered textureLod in a tessellation evaluation shader.
float height_at(uint index, vec2 uv) {
    ivec2 size = textureSize(textures[index], 0);
    vec2 st = uv * vec2(size) - 0.5;
    vec2 base = floor(st);
    vec2 f = st - base;
    ivec2 i0 = ivec2(base);
    float h[4];
    for (int k = 0; k < 4; k++) {
        ivec2 at = i0 + ivec2(k & 1, k >> 1);
        at = ((at % size) + size) % size;
        h[k] = texelFetch(textures[index], at, 0).r;
    }
    return mix(mix(h[0], h[1], f.x), mix(h[2], h[3], f.x), f.y);
}

// The height slot's UV at each corner: slot 5, the zw of slot_uv[2].
vec2 height_uv(int corner) {
    return in_slot_uv[corner][2].zw;
}

void main() {
    Material m = material;
    vec3 p = LERP3(in_world_pos);
    vec3 n = safe_unit(LERP3(in_normal));
    vec4 t = LERP3(in_tangent);
    vec2 uv = LERP3(vec2[3](height_uv(0), height_uv(1), height_uv(2)));
    uint index = m.height_tex.index_uv.x;
    float c = m.height.x;
    vec3 normal = n;
    if (index != NO_TEXTURE && index < TEXTURE_COUNT) {
        float h = height_at(index, uv);
        // The surface's derivatives by u and v, from the patch's corners (exact for a flat
        // patch with affine UVs), and the height's, one texel apart at level 0.
        vec3 e1 = in_world_pos[1] - in_world_pos[0];
        vec3 e2 = in_world_pos[2] - in_world_pos[0];
        vec2 d1 = height_uv(1) - height_uv(0);
        vec2 d2 = height_uv(2) - height_uv(0);
        float det = d1.x * d2.y - d2.x * d1.y;
        if (abs(det) > 1e-20) {
            vec3 p_u = (e1 * d2.y - e2 * d1.y) / det;
            vec3 p_v = (e2 * d1.x - e1 * d2.x) / det;
            vec2 texel = 1.0 / vec2(textureSize(textures[index], 0));
            float h_u = (height_at(index, uv + vec2(texel.x, 0.0)) - h) / texel.x;
            float h_v = (height_at(index, uv + vec2(0.0, texel.y)) - h) / texel.y;
            vec3 bumped = cross(p_u + c * h_u * n, p_v + c * h_v * n);
            normal = safe_unit(dot(bumped, n) < 0.0 ? -bumped : bumped);
        }
        p += n * c * h;
    }
    out_world_pos = p;
    out_normal = normal;
    out_tangent = t;
    out_uv = LERP3(in_uv);
    out_color = LERP3(in_color);
    out_barycentric = LERP3(in_barycentric);
    for (int i = 0; i < 3; i++) {
        out_slot_uv[i] = gl_TessCoord.x * in_slot_uv[0][i] + gl_TessCoord.y * in_slot_uv[1][i] + gl_TessCoord.z * in_slot_uv[2][i];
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
