// Fragment-stage material evaluation: samples the material's textures and returns the
// Blinn-Phong coefficients, coverage, emission and occlusion at one pixel.
#ifndef BLINN_SURFACE_GLSL
#define BLINN_SURFACE_GLSL

#include "scene.glsl"
#include "ewa.glsl"
#include "solid.glsl"

// The number of textures is a specialization constant, so the array is exactly the scene's.
layout(constant_id = SPEC_TEXTURE_COUNT) const uint TEXTURE_COUNT = 1u;
// False when this pipeline's material has no texture: the sampling code is compiled out
// (on llvmpipe it cost a third of the forward pass even with every slot empty).
layout(constant_id = SPEC_TEXTURED) const bool TEXTURED = true;
// Which slots have a texture, one bit per SLOT_* below (the normal, occlusion and height
// slots have constants of their own and keep their bits): the code of an empty slot goes.
layout(constant_id = SPEC_TEXTURE_SLOTS) const uint TEXTURE_SLOTS = 0xffu;
// Whether the material has a normal texture (Phong shading only), an occlusion texture.
layout(constant_id = SPEC_NORMAL_MAP) const bool NORMAL_MAP = true;
layout(constant_id = SPEC_OCCLUSION_MAP) const bool OCCLUSION_MAP = true;
// Whether the material has a height map that bumps the shading normal (Phong shading only).
layout(constant_id = SPEC_BUMP_MAP) const bool BUMP_MAP = true;
// Whether some texture of the scene filters anisotropically. Then every slot samples with
// explicit gradients, each clamped to one whole texture per pixel (clamp_footprint says
// why). Otherwise texture() takes the quad's own derivatives, which are the same gradients
// unclamped; a footprint over one texture picks the last level either way. On llvmpipe that
// is a third faster than textureGrad: the level is chosen once per quad.
layout(constant_id = SPEC_ANISOTROPIC) const bool ANISOTROPIC = true;
// HAS_TEXTURES (a variant macro, see build.rs): TEXTURES_NONE unless the scene's descriptor
// set has the texture array, that is unless the scene has textures; TEXTURES_EWA where
// `--filter ewa` asks for Heckbert's elliptical weighted average in the shader instead of the
// sampler. Only that variant has its code: inlined into every slot's sampling, it doubled the
// SPIR-V, and lavapipe inlined and optimised all of it before a constant that turned it off
// folded it away (builtin:wgpu-mipmap's pipeline took 56-83 ms to create with it, 27 ms
// without; `blinn render builtin:wgpu-mipmap --timings`).
#ifndef HAS_TEXTURES
#define HAS_TEXTURES TEXTURES_NONE
#endif
#if HAS_TEXTURES != TEXTURES_NONE
layout(set = SET_SCENE, binding = BINDING_TEXTURES) uniform sampler2D textures[TEXTURE_COUNT];
#endif

// The texture slots, in the order forward.vert packs their UVs: two per vec4.
#define SLOT_BASE_COLOR 0u
#define SLOT_METAL_ROUGH 1u
#define SLOT_NORMAL 2u
#define SLOT_EMISSIVE 3u
#define SLOT_OCCLUSION 4u
#define SLOT_HEIGHT 5u

// Every slot's UV at this pixel with its screen-space derivatives, taken at the top of
// main() in uniform control flow. The vertex shader applies each slot's KHR_texture_transform
// (an affine map, so interpolating its result is exact). It was moved there when materials
// were a storage buffer: llvmpipe's helper invocations do not load storage buffers, so a
// transform applied here left helper lanes with UV (0, 0). Derivatives would then be garbage
// along triangle edges (every 2x2 quad on an edge sampled the smallest mip), and llvmpipe's
// anisotropic filter, which takes its footprint from the coordinates' own differences across
// the quad whatever gradients it is given, visited the whole texture for every pixel (a
// minute for an 80x45 frame of DamagedHelmet).
struct Uvs {
    vec4 uv[3];
    vec4 ddx[3];
    vec4 ddy[3];
};

Uvs uvs_at(vec4 slot_uv[3]) {
    Uvs u;
    for (int i = 0; i < 3; i++) {
        u.uv[i] = slot_uv[i];
        u.ddx[i] = TEXTURED ? dFdx(slot_uv[i]) : vec4(0.0);
        u.ddy[i] = TEXTURED ? dFdy(slot_uv[i]) : vec4(0.0);
    }
    return u;
}

vec2 pick(vec4 packed[3], uint slot) {
    vec4 v = packed[slot / 2u];
    return slot % 2u == 0u ? v.xy : v.zw;
}

// A footprint longer than one whole texture per pixel is clamped to that length: beyond it
// every filter should return the texture's mean, and a sampler's cost can grow with the
// footprint (llvmpipe's anisotropic filter visits every texel under it). NaN and Inf become
// one whole texture too.
vec2 clamp_footprint(vec2 g) {
    float l = length(g);
    if (!(l < 1e30)) {
        return vec2(1.0, 0.0);
    }
    return l > 1.0 ? g / l : g;
}

vec4 sample_slot(TextureSlot s, uint slot, Uvs uvs, vec4 fallback) {
    // The index comes from the draw's material, so it is dynamically uniform.
#if HAS_TEXTURES == TEXTURES_NONE
    return fallback;
#else
    if (!TEXTURED || (TEXTURE_SLOTS & (1u << slot)) == 0u || s.index_uv.x == NO_TEXTURE) {
        return fallback;
    }
    vec2 uv = pick(uvs.uv, slot);
    vec2 gx = clamp_footprint(pick(uvs.ddx, slot));
    vec2 gy = clamp_footprint(pick(uvs.ddy, slot));
#if HAS_TEXTURES == TEXTURES_EWA
    return ewa_sample(textures[s.index_uv.x], uv, gx, gy, s.index_uv.zw);
#else
    if (!ANISOTROPIC) {
        return texture(textures[s.index_uv.x], uv);
    }
    return textureGrad(textures[s.index_uv.x], uv, gx, gy);
#endif
#endif
}

struct Surface {
    BlinnPhong coefficients;
    float alpha;
    vec3 emission;
    float occlusion;
    // The normal texture's texel, tangent-space in [0, 1] ((0.5, 0.5, 1) without one): read
    // here with the others, before the alpha test's discard, because implicit derivatives
    // need every pixel of the quad.
    vec3 normal_texel;
    // The height map's slope c dh/du, c dh/dv per unit of the slot's u and v ((0, 0) without
    // one), read here for the same reason.
    vec2 height_slope;
    // The solid texture's world-space gradient of t times its bump (zero without either):
    // the gradient of the height the pattern bumps the normal by.
    vec3 solid_height_gradient;
};

// Bump mapping's slope of the height field, as the notes take it: differences of h one
// texel apart, dp/du = c [h(u + 1) - h(u)], here per unit of u (divided by the step). The
// texel is that of the mip level the pixel's footprint picks (the trilinear level, clamped
// to the levels the image has), so a minified height map is differenced over its filtered
// level and does not alias; magnified, it is one texel of level 0. m.height.z selects the
// central difference (h(u + 1) - h(u - 1)) / 2.
vec2 height_slope(Material m, Uvs uvs) {
#if HAS_TEXTURES == TEXTURES_NONE
    return vec2(0.0);
#else
    TextureSlot s = m.height_tex;
    if (!BUMP_MAP || !TEXTURED || s.index_uv.x == NO_TEXTURE || m.height.y == 0.0) {
        return vec2(0.0);
    }
    vec2 uv = pick(uvs.uv, SLOT_HEIGHT);
    vec2 size = vec2(textureSize(textures[s.index_uv.x], 0));
    vec2 gx = clamp_footprint(pick(uvs.ddx, SLOT_HEIGHT)) * size;
    vec2 gy = clamp_footprint(pick(uvs.ddy, SLOT_HEIGHT)) * size;
    float last = float(textureQueryLevels(textures[s.index_uv.x]) - 1);
    float lod = clamp(log2(max(max(length(gx), length(gy)), 1e-30)), 0.0, last);
    vec2 texel = exp2(lod) / size;
    float h0 = textureLod(textures[s.index_uv.x], uv, lod).r;
    float hu = textureLod(textures[s.index_uv.x], uv + vec2(texel.x, 0.0), lod).r;
    float hv = textureLod(textures[s.index_uv.x], uv + vec2(0.0, texel.y), lod).r;
    vec2 slope;
    if (m.height.z > 0.5) {
        float hu_back = textureLod(textures[s.index_uv.x], uv - vec2(texel.x, 0.0), lod).r;
        float hv_back = textureLod(textures[s.index_uv.x], uv - vec2(0.0, texel.y), lod).r;
        slope = vec2(hu - hu_back, hv - hv_back) / (2.0 * texel);
    } else {
        slope = vec2(hu - h0, hv - h0) / texel;
    }
    return m.height.x * slope;
#endif
}

// |dP/du| and |dP/dv| of the height slot's UVs at this pixel, world units per unit of u and
// v, from the screen derivatives of the world position (pos_dx, pos_dy) and of the UVs:
// dP/dx = P_u du/dx + P_v dv/dx and the same for y, solved for P_u and P_v. Exact for a
// triangle with affine UVs. (0, 0) where the UVs do not span the triangle. P_u and P_v are
// taken in the plane normal to n (the interpolated normal), as the bump formula has them:
// on a displaced surface ("both") that removes the displacement's own slope c h_u n from
// the derivatives, leaving the undisplaced surface's, and elsewhere it changes nothing
// beyond the facets' curvature.
vec2 uv_lengths(Uvs uvs, vec3 pos_dx, vec3 pos_dy, vec3 n) {
    vec2 uv_dx = pick(uvs.ddx, SLOT_HEIGHT);
    vec2 uv_dy = pick(uvs.ddy, SLOT_HEIGHT);
    float det = uv_dx.x * uv_dy.y - uv_dy.x * uv_dx.y;
    float scale = max(dot(uv_dx, uv_dx), dot(uv_dy, uv_dy));
    if (!(abs(det) > 1e-12 * scale) || !(scale > 0.0)) {
        return vec2(0.0);
    }
    vec3 p_u = (pos_dx * uv_dy.y - pos_dy * uv_dx.y) / det;
    vec3 p_v = (pos_dy * uv_dx.x - pos_dx * uv_dy.x) / det;
    p_u -= n * dot(n, p_u);
    p_v -= n * dot(n, p_v);
    return vec2(length(p_u), length(p_v));
}

// The bumped normal: tangent-space (-dp/du, -dp/dv, 1), normalised, through the TBN, with
// dp/du the slope per world unit along the tangent (c dh/du / |dP/du|), so that c is world
// units per unit of h. glTF's bitangent (scene/tangents.rs) points along decreasing v, image
// up, so the slope along it is -c dh/dv / |dP/dv|. n, t unit; t.w the bitangent sign.
// Without a slope, a tangent or a UV frame, n itself.
vec3 apply_bump(vec3 n, vec4 t, vec2 slope, vec2 lengths) {
    if (!BUMP_MAP || slope == vec2(0.0) || dot(t.xyz, t.xyz) == 0.0 || !(min(lengths.x, lengths.y) > 0.0)) {
        return n;
    }
    vec3 tangent = safe_normalize(t.xyz - n * dot(n, t.xyz));
    vec3 bitangent = cross(n, tangent) * (t.w < 0.0 ? -1.0 : 1.0);
    vec2 dp = vec2(slope.x, -slope.y) / lengths;
    return safe_normalize(n - dp.x * tangent - dp.y * bitangent);
}

Surface evaluate_surface(Material m, Uvs uvs, vec4 vertex_color) {
    Surface s;
    vec4 base_tex = sample_slot(m.base_color_tex, SLOT_BASE_COLOR, uvs, vec4(1.0)) * vertex_color;
    if (is_metal_rough(m)) {
        vec4 mr = sample_slot(m.metal_rough_tex, SLOT_METAL_ROUGH, uvs, vec4(1.0));
        s.coefficients = from_metal_rough(m.base_color.rgb * base_tex.rgb, m.params.x * mr.b, m.params.y * mr.g);
    } else {
        s.coefficients = m.coefficients;
        s.coefficients.kd.rgb *= base_tex.rgb;
    }
    s.alpha = m.base_color.a * base_tex.a;
    s.emission = m.emissive_normal_scale.rgb * sample_slot(m.emissive_tex, SLOT_EMISSIVE, uvs, vec4(1.0)).rgb;
    float ao = OCCLUSION_MAP ? sample_slot(m.occlusion_tex, SLOT_OCCLUSION, uvs, vec4(1.0)).r : 1.0;
    s.occlusion = 1.0 + m.params.z * (ao - 1.0);
    s.normal_texel = NORMAL_MAP ? sample_slot(m.normal_tex, SLOT_NORMAL, uvs, vec4(0.5, 0.5, 1.0, 1.0)).xyz
                                : vec3(0.5, 0.5, 1.0);
    s.height_slope = height_slope(m, uvs);
    s.solid_height_gradient = vec3(0.0);
    return s;
}

// The shading normal with the normal texture's texel (Surface.normal_texel) applied (glTF:
// tangent-space, scaled in xy). n, t unit; t.w the bitangent sign. Without a texture or a
// tangent, n itself.
vec3 apply_normal_texture(Material m, vec3 normal_texel, vec3 n, vec4 t) {
    if (!NORMAL_MAP || m.normal_tex.index_uv.x == NO_TEXTURE || dot(t.xyz, t.xyz) == 0.0) {
        return n;
    }
    vec3 tangent = safe_normalize(t.xyz - n * dot(n, t.xyz));
    vec3 bitangent = cross(n, tangent) * (t.w < 0.0 ? -1.0 : 1.0);
    vec3 tn = normal_texel * 2.0 - 1.0;
    tn.xy *= m.emissive_normal_scale.w;
    return safe_normalize(tangent * tn.x + bitangent * tn.y + n * tn.z);
}

#endif

// A solid texture's effect on the surface (scene::solid): kd becomes the ramp's colour at t,
// ks is scaled by t where the material asks, and the bump's height gradient is kept for
// the shading normal. `solid`: (t, dt/dp in object space); `normal_matrix` takes object-space
// gradients to world space (they transform as normals do).
void apply_solid(Material m, vec4 solid, mat3 normal_matrix, inout Surface s) {
    s.coefficients.kd.rgb = solid_ramp(m, solid.x);
    if (m.solid_info.w != 0u) {
        s.coefficients.ks_shininess.rgb *= solid.x;
    }
    s.solid_height_gradient = m.solid_shape.y == 0.0 ? vec3(0.0) : m.solid_shape.y * (normal_matrix * solid.yzw);
}

// The normal bumped by a height whose world gradient is g: n - (g - n (n . g)), normalised
// (Blinn's bump of a height defined in space, first order).
vec3 apply_solid_bump(vec3 n, vec3 g) {
    if (!SOLID || g == vec3(0.0)) {
        return n;
    }
    return safe_normalize(n - (g - n * dot(n, g)));
}
