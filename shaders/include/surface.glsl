// Fragment-stage material evaluation: samples the material's textures and returns the
// Blinn-Phong coefficients, coverage, emission and occlusion at one pixel.
#ifndef BLINN_SURFACE_GLSL
#define BLINN_SURFACE_GLSL

#include "scene.glsl"
#include "ewa.glsl"

// The number of textures is a specialization constant, so the array is exactly the scene's.
layout(constant_id = 1) const uint TEXTURE_COUNT = 1u;
// False when no material of the scene has a texture: the sampling code is compiled out
// (on llvmpipe it cost a third of the forward pass even with every slot empty).
layout(constant_id = 2) const bool TEXTURED = true;
// --filter ewa: Heckbert's elliptical weighted average in the shader instead of the sampler.
layout(constant_id = 4) const bool EWA = false;
// --filter anisoN: the device's anisotropic filtering.
layout(constant_id = 5) const bool ANISO = false;
layout(set = SET_SCENE, binding = BINDING_TEXTURES) uniform sampler2D textures[TEXTURE_COUNT];

// Both UV sets at this pixel with their screen-space derivatives. The derivatives are taken
// from the interpolated inputs at the top of main(), in uniform control flow, and carried
// through the texture transform by hand: the transform comes from a storage buffer, and
// llvmpipe's helper invocations do not load it, so derivatives of transformed UVs would be
// garbage along triangle edges (every 2x2 quad on an edge sampled the smallest mip).
struct Uvs {
    vec4 uv;  // xy: TEXCOORD_0, zw: TEXCOORD_1
    vec4 ddx;
    vec4 ddy;
};

Uvs uvs_at(vec4 uv) {
    return TEXTURED ? Uvs(uv, dFdx(uv), dFdy(uv)) : Uvs(uv, vec4(0.0), vec4(0.0));
}

// A footprint longer than one whole texture per pixel is clamped to that length: beyond it
// every filter should return the texture's mean, and lavapipe's anisotropic filter returned
// wrong colours (up to 55 steps off on a constant texture) for far larger gradients. NaN and
// Inf become one whole texture too.
vec2 clamp_footprint(vec2 g) {
    float l = length(g);
    if (!(l < 1e30)) {
        return vec2(1.0, 0.0);
    }
    return l > 1.0 ? g / l : g;
}

vec4 sample_slot(TextureSlot s, Uvs uvs, vec4 fallback) {
    // The index comes from the draw's material, so it is dynamically uniform.
    if (!TEXTURED || s.index_uv.x == NO_TEXTURE) {
        return fallback;
    }
    bool second = s.index_uv.y == 1u;
    vec2 uv = second ? uvs.uv.zw : uvs.uv.xy;
    vec2 ddx = second ? uvs.ddx.zw : uvs.ddx.xy;
    vec2 ddy = second ? uvs.ddy.zw : uvs.ddy.xy;
    // uv' = A * uv + t with A the 2x2 part of the KHR_texture_transform matrix.
    mat2 a = mat2(s.row0.x, s.row1.x, s.row0.y, s.row1.y);
    vec2 t = vec2(s.row0.z, s.row1.z);
    vec2 gx = clamp_footprint(a * ddx);
    vec2 gy = clamp_footprint(a * ddy);
    // With anisotropic filtering, a pixel covering a whole texture (or with NaN or Inf
    // gradients) reads the 1x1 level, the texture's mean, with texelFetch: lavapipe's
    // anisotropic filter returned up to 1.6 times a constant texture's value there and took
    // minutes, with textureLod too. Tested before clamping, which leaves lengths a rounding
    // short of 1.
    vec2 rx = a * ddx;
    vec2 ry = a * ddy;
    if (ANISO && !(max(dot(rx, rx), dot(ry, ry)) < 1.0)) {
        return texelFetch(textures[s.index_uv.x], ivec2(0), textureQueryLevels(textures[s.index_uv.x]) - 1);
    }
    if (EWA) {
        return ewa_sample(textures[s.index_uv.x], a * uv + t, gx, gy, s.index_uv.zw);
    }
    return textureGrad(textures[s.index_uv.x], a * uv + t, gx, gy);
}

struct Surface {
    BlinnPhong coefficients;
    float alpha;
    vec3 emission;
    float occlusion;
};

Surface evaluate_surface(Material m, Uvs uvs, vec4 vertex_color) {
    Surface s;
    vec4 base_tex = sample_slot(m.base_color_tex, uvs, vec4(1.0)) * vertex_color;
    if (m.flags.x == MODEL_METAL_ROUGH) {
        vec4 mr = sample_slot(m.metal_rough_tex, uvs, vec4(1.0));
        s.coefficients = from_metal_rough(m.base_color.rgb * base_tex.rgb, m.params.x * mr.b, m.params.y * mr.g);
    } else {
        s.coefficients = m.coefficients;
        s.coefficients.kd.rgb *= base_tex.rgb;
    }
    s.alpha = m.base_color.a * base_tex.a;
    s.emission = m.emissive_normal_scale.rgb * sample_slot(m.emissive_tex, uvs, vec4(1.0)).rgb;
    float ao = sample_slot(m.occlusion_tex, uvs, vec4(1.0)).r;
    s.occlusion = 1.0 + m.params.z * (ao - 1.0);
    return s;
}

// The shading normal with the normal texture applied (glTF: tangent-space, scaled in xy).
// n, t unit; t.w the bitangent sign. Without a texture or a tangent, n itself.
vec3 apply_normal_texture(Material m, Uvs uvs, vec3 n, vec4 t) {
    if (m.normal_tex.index_uv.x == NO_TEXTURE || dot(t.xyz, t.xyz) == 0.0) {
        return n;
    }
    vec3 tangent = safe_normalize(t.xyz - n * dot(n, t.xyz));
    vec3 bitangent = cross(n, tangent) * (t.w < 0.0 ? -1.0 : 1.0);
    vec3 tn = sample_slot(m.normal_tex, uvs, vec4(0.5, 0.5, 1.0, 1.0)).xyz * 2.0 - 1.0;
    tn.xy *= m.emissive_normal_scale.w;
    return safe_normalize(tangent * tn.x + bitangent * tn.y + n * tn.z);
}

#endif
