// Displacement by the height map, in a tessellation evaluation shader: each generated vertex
// is interpolated from the patch's three corners, then moved along its interpolated normal by
// c h, with h the height map's red channel (level 0, bilinear) at the height slot's UV.
// forward.tese (the camera's view) and shadow.tese (a light's) both displace through these
// functions, so the surface that casts a shadow is the surface that is seen. The including
// shader declares `textures[TEXTURE_COUNT]` and the patch inputs of TESS_VARYINGS(in, in_, []).
#ifndef BLINN_DISPLACE_GLSL
#define BLINN_DISPLACE_GLSL

#define LERP3(a) (gl_TessCoord.x * a[0] + gl_TessCoord.y * a[1] + gl_TessCoord.z * a[2])

vec3 safe_unit(vec3 v) {
    float l = length(v);
    return l > 1e-30 ? v / l : vec3(0.0, 0.0, 1.0);
}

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

// Whether material m displaces: it has a height map the shader's texture array holds.
bool displaces(Material m) {
    uint index = m.height_tex.index_uv.x;
    return index != NO_TEXTURE && index < TEXTURE_COUNT;
}

// The generated vertex on the undisplaced patch, its unit normal, and its height-map UV.
vec3 patch_position() { return LERP3(in_world_pos); }
vec3 patch_normal() { return safe_unit(LERP3(in_normal)); }
vec2 patch_height_uv() { return LERP3(vec2[3](height_uv(0), height_uv(1), height_uv(2))); }

// The generated vertex moved along the patch normal by c h.
vec3 displaced_position(Material m) {
    vec3 p = patch_position();
    if (displaces(m)) {
        p += patch_normal() * m.height.x * height_at(m.height_tex.index_uv.x, patch_height_uv());
    }
    return p;
}

// The displaced surface's unit normal at the generated vertex: the bump formula of the same
// map (reference::bump), (p_u + c h_u n) x (p_v + c h_v n), with the height's derivatives one
// texel apart at level 0 and the surface's by u and v from the patch's corners (exact for a
// flat patch with affine UVs), taken in the plane normal to the interpolated n: the flat
// patch's own p_u x p_v is its facet's normal, which would shade a smooth mesh flat. The
// patch normal where the UVs span nothing.
vec3 displaced_normal(Material m) {
    vec3 n = patch_normal();
    if (!displaces(m)) {
        return n;
    }
    uint index = m.height_tex.index_uv.x;
    vec2 uv = patch_height_uv();
    vec3 e1 = in_world_pos[1] - in_world_pos[0];
    vec3 e2 = in_world_pos[2] - in_world_pos[0];
    vec2 d1 = height_uv(1) - height_uv(0);
    vec2 d2 = height_uv(2) - height_uv(0);
    float det = d1.x * d2.y - d2.x * d1.y;
    if (!(abs(det) > 1e-20)) {
        return n;
    }
    vec3 p_u = (e1 * d2.y - e2 * d1.y) / det;
    vec3 p_v = (e2 * d1.x - e1 * d2.x) / det;
    p_u -= n * dot(n, p_u);
    p_v -= n * dot(n, p_v);
    float c = m.height.x;
    vec2 texel = 1.0 / vec2(textureSize(textures[index], 0));
    float h = height_at(index, uv);
    float h_u = (height_at(index, uv + vec2(texel.x, 0.0)) - h) / texel.x;
    float h_v = (height_at(index, uv + vec2(0.0, texel.y)) - h) / texel.y;
    vec3 bumped = cross(p_u + c * h_u * n, p_v + c * h_v * n);
    return safe_unit(dot(bumped, n) < 0.0 ? -bumped : bumped);
}

#endif
