// Forward pass fragment shader: the material's textures per pixel, then Blinn-Phong with the
// light sums of the chosen frequency (per face, per vertex, or computed here for Phong), then
// the environment's reflection.
#include "surface.glsl"
#include "env_lookup.glsl"

layout(constant_id = SPEC_SHADING) const uint SHADING = SHADING_PHONG;
layout(constant_id = SPEC_DEBUG) const uint DEBUG = DEBUG_NONE;
// Whether this pipeline's material reflects the environment (which ENV_SOURCE reads).
layout(constant_id = SPEC_REFLECTS) const bool REFLECTS = false;
// How environment_reflection picks its level (BLUR_*), and levels added to it: the renderer
// always uses the default; `blinn study reflection` prices the others.
layout(constant_id = SPEC_REFLECTION_BLUR) const uint REFLECTION_BLUR = BLUR_LOBE_AND_FOOTPRINT;
layout(constant_id = SPEC_REFLECTION_BIAS) const int REFLECTION_BIAS = 0;
const bool REFLECTION = ENV_SOURCE != ENV_NONE && REFLECTS;
// The geometry is displaced by tessellation (a material with HeightMode displacement or both).
layout(constant_id = SPEC_DISPLACED) const bool DISPLACED = false;
// What scales the ambient term (--ao), and whether this is the SSAO pre-pass's pipeline.
layout(constant_id = SPEC_AO_SOURCE) const uint AO_SOURCE = AO_SOURCE_MAP;
layout(constant_id = SPEC_AO_PREPASS) const bool AO_PREPASS = false;
// Whether the pipeline's materials are alpha-tested (without, the discard goes), and whether
// some mesh of the scene has vertex colours or per-vertex AO: without, those inputs are 1 at
// every vertex (gpu_scene::draws), and the shader does not read them.
layout(constant_id = SPEC_ALPHA_TEST) const bool ALPHA_TEST = true;
layout(constant_id = SPEC_VERTEX_COLORS) const bool VERTEX_COLORS = true;
layout(constant_id = SPEC_VERTEX_AO) const bool VERTEX_AO = true;
#if HAS_SSAO
layout(set = SET_SCENE, binding = BINDING_SSAO) uniform sampler2D ssao_image;
#endif

layout(location = VARYING_WORLD_POS) in vec3 in_world_pos;
layout(location = VARYING_NORMAL) in vec3 in_normal;
layout(location = VARYING_TANGENT) in vec4 in_tangent;
layout(location = VARYING_UV) in vec4 in_uv;
layout(location = VARYING_COLOR) in vec4 in_color;
layout(location = VARYING_DIFFUSE_FRONT) in vec3 in_diffuse_front;
layout(location = VARYING_SPECULAR_FRONT) in vec3 in_specular_front;
layout(location = VARYING_DIFFUSE_BACK) in vec3 in_diffuse_back;
layout(location = VARYING_SPECULAR_BACK) in vec3 in_specular_back;
layout(location = VARYING_FLAT_DIFFUSE_FRONT) flat in vec3 in_flat_diffuse_front;
layout(location = VARYING_FLAT_SPECULAR_FRONT) flat in vec3 in_flat_specular_front;
layout(location = VARYING_FLAT_DIFFUSE_BACK) flat in vec3 in_flat_diffuse_back;
layout(location = VARYING_FLAT_SPECULAR_BACK) flat in vec3 in_flat_specular_back;
layout(location = VARYING_BARYCENTRIC) in vec3 in_barycentric;
layout(location = VARYING_SLOT_UV) in vec4 in_slot_uv[3];
layout(location = VARYING_OBJECT_POS) in vec3 in_object_pos;
// Baked per-vertex ambient occlusion (the mesh's _AO attribute; 1 where it has none).
layout(location = VARYING_VERTEX_AO) in float in_vertex_ao;
// Which draw constants this fragment's instance has (forward.vert).
layout(location = VARYING_DRAW) flat in uint in_draw;

layout(location = OUTPUT_COLOR) out vec4 out_color;

// A continuous ramp for the mip level D: blue at 0 through cyan, green, yellow to red at 8.
vec3 level_colour(float d) {
    float t = clamp(d / 8.0, 0.0, 1.0);
    return clamp(vec3(1.5 - abs(4.0 * t - 3.0), 1.5 - abs(4.0 * t - 2.0), 1.5 - abs(4.0 * t - 1.0)), 0.0, 1.0);
}

// The debug views: colour from one quantity instead of the shading.
// The normal shadow lookups offset along: the shading normal, except on displaced geometry
// with a bump on top ("both"), whose interpolated normal is the undisplaced patch's and would
// offset the lookup off the surface that casts; there it is the generated triangle's own
// (from the position's screen derivatives, on n's side). Displaced geometry without a bump
// keeps its interpolated normal, the displaced surface's at the vertices: closer to the true
// surface's than the flat triangles' own (blinn study surface: 0.61% of pixels misclassified
// at level 1 against 0.78%).
vec3 shadow_normal(vec3 n, vec3 pos_dx, vec3 pos_dy) {
    vec3 f = cross(pos_dx, pos_dy);
    if (!(DISPLACED && BUMP_MAP) || !(dot(f, f) > 0.0)) {
        return n;
    }
    f = normalize(f);
    return dot(f, n) < 0.0 ? -f : f;
}

vec3 debug_colour(Material m, Uvs uvs, vec3 n, vec3 pos_dx, vec3 pos_dy) {
    if (DEBUG == DEBUG_UV) {
        return vec3(fract(in_uv.xy), 0.0);
    }
    if (DEBUG == DEBUG_NORMALS_GEOMETRIC) {
        return n * 0.5 + 0.5;
    }
    if (DEBUG == DEBUG_BARYCENTRIC) {
        return in_barycentric;
    }
    if (DEBUG == DEBUG_NOISE) {
        return SOLID && m.solid_info.x != 0u ? vec3(noise(in_object_pos * m.solid_noise.x)) : vec3(0.0);
    }
    if (DEBUG == DEBUG_SHADOW_FACTOR) {
        // frame.counts.y: the light shown; a light without a shadow map shows 1.
        vec3 offset = shadow_normal(n, pos_dx, pos_dy);
        return frame.counts.y < frame.counts.x ? vec3(shadow_factor(lights[frame.counts.y], in_world_pos, offset)) : vec3(1.0);
    }
    // Mip level D = log2 of the footprint in texels of the base-colour texture (the notes'
    // L from the screen-space derivatives); grey where there is no texture.
    TextureSlot s = m.base_color_tex;
#if HAS_TEXTURES == TEXTURES_NONE
    return vec3(0.5);
#else
    if (!TEXTURED || s.index_uv.x == NO_TEXTURE) {
        return vec3(0.5);
    }
    vec2 size = vec2(textureSize(textures[s.index_uv.x], 0));
    vec2 dx = uvs.ddx[0].xy * size;
    vec2 dy = uvs.ddy[0].xy * size;
    float l = max(length(dx), length(dy));
    return level_colour(log2(max(l, 1e-6)));
#endif
}

// The ambient term's occlusion: the map's and the baked vertex AO's product, or the blurred
// screen-space AO at this pixel (frame.counts.wz: the frame's width and height; a
// half-resolution AO image is upsampled bilinearly).
float ambient_occlusion(Surface s) {
    if (AO_SOURCE == AO_SOURCE_MAP) {
        return VERTEX_AO ? s.occlusion * in_vertex_ao : s.occlusion;
    }
#if HAS_SSAO
    if (AO_SOURCE == AO_SOURCE_SSAO) {
        return textureLod(ssao_image, gl_FragCoord.xy / vec2(frame.counts.wz), 0.0).r;
    }
#endif
    return 1.0;
}

// The pre-pass's output: the triangle's own normal (from the position's screen derivatives),
// turned towards the eye, as n * 0.5 + 0.5 with alpha 1. The AO's truth is the geometric
// surface's, and an interpolated normal would tilt the hemisphere into the facet.
vec4 prepass_normal(vec3 pos_dx, vec3 pos_dy) {
    vec3 f = cross(pos_dx, pos_dy);
    f = dot(f, f) > 0.0 ? normalize(f) : safe_normalize(in_normal);
    if (dot(f, view_vector(in_world_pos)) < 0.0) {
        f = -f;
    }
    return vec4(f * 0.5 + 0.5, 1.0);
}

// reflectivity * E(reflect(-v, n)). Reflectivity: the material's extras, else ks for
// metallic-roughness materials, else none. Rougher surfaces read blurrier levels: a
// Blinn-Phong lobe of exponent p is about 2 / sqrt(p) radians wide around the mirror
// direction, and a texel of level L of an N-texel face spans (pi / 2) 2^L / N, so
// L = log2(4 N / (pi sqrt(p))) (level 0 once p >= (4 N / pi)^2). A curved mirror also
// spreads each pixel over many directions: the level is at least the footprint's.
// `footprint`: env_footprint_lod of the reflected ray, taken at the start of main.
vec3 environment_reflection(Material m, Surface s, vec3 n, float footprint) {
    vec3 r = reflect(-view_vector(in_world_pos), n);
    vec3 reflectivity = m.reflectivity.w > 0.5 ? m.reflectivity.rgb
                      : (is_metal_rough(m) ? s.coefficients.ks_shininess.rgb : vec3(0.0));
    if (!any(greaterThan(reflectivity, vec3(0.0)))) {
        return vec3(0.0);
    }
    float p = max(s.coefficients.ks_shininess.w, 1e-6);
    float lobe = log2(4.0 * env_face_size() / (ENV_PI * sqrt(p)));
    float lod = REFLECTION_BLUR == BLUR_LOBE_AND_FOOTPRINT ? max(lobe, footprint)
              : REFLECTION_BLUR == BLUR_LOBE ? lobe
              : REFLECTION_BLUR == BLUR_FOOTPRINT ? footprint
              : 0.0;
    lod += float(REFLECTION_BIAS);
    return reflectivity * environment_radiance(r, clamp(lod, 0.0, env_levels() - 1.0));
}

// The normal Phong shading lights with: the interpolated one (flipped for a double-sided
// back face), then the normal texture, then the height map's bump.
vec3 shading_normal(Material m, Surface s, Uvs uvs, bool back, vec3 pos_dx, vec3 pos_dy) {
    vec3 n = safe_normalize(in_normal);
    vec3 geometric = n;
    vec4 t = in_tangent;
    if (back) {
        n = -n;
        t = -t; // tangent and bitangent flip with the normal
    }
    n = apply_normal_texture(m, s.normal_texel, n, t);
    n = apply_bump(n, t, s.height_slope, uv_lengths(uvs, pos_dx, pos_dy, geometric));
    return apply_solid_bump(n, s.solid_height_gradient);
}

void main() {
    Uvs uvs = uvs_at(in_slot_uv);
    // Taken here, in uniform control flow, for bump mapping's UV frame.
    vec3 pos_dx = dFdx(in_world_pos);
    vec3 pos_dy = dFdy(in_world_pos);
    // And for a solid texture's footprint: one pixel's extent in object space, the square
    // root of its area (the geometric mean of its two sides). On a plane seen towards the
    // horizon, against 64 samples a pixel, that left an RMSE of 0.051 where the longer side
    // left 0.073 (over-blurred across) and the shorter 0.049, with 0.082 unfiltered
    // (tests/solid.rs, noise_aa_clamp_removes_the_aliasing_off_shows); the mean is the safer
    // of the two close ones, as the shorter side lets the longer direction alias.
    float object_footprint = sqrt(length(dFdx(in_object_pos)) * length(dFdy(in_object_pos)));
    Material m = material;
    if (DEBUG != DEBUG_NONE && DEBUG != DEBUG_NORMALS) {
        out_color = vec4(debug_colour(m, uvs, safe_normalize(in_normal), pos_dx, pos_dy), 1.0);
        return;
    }
    // Before any branch that depends on the pixel (the alpha test's discard included):
    // implicit derivatives need all four lanes of the quad. The interpolated normal stands
    // in for the normal-mapped one.
    float env_footprint = REFLECTION
        ? env_footprint_lod(reflect(-view_vector(in_world_pos), safe_normalize(in_normal)))
        : 0.0;
    Surface s = evaluate_surface(m, uvs, VERTEX_COLORS ? in_color : vec4(1.0));
    if (SOLID && m.solid_info.x != 0u) {
        vec4 solid = solid_value(m, in_object_pos, object_footprint * abs(m.solid_noise.x));
        apply_solid(m, solid, mat3(draws[in_draw].normal_matrix), s);
    }
    if (ALPHA_TEST && m.flags.y == ALPHA_MASK && s.alpha < m.params.w) {
        discard;
    }
    if (AO_PREPASS) {
        out_color = prepass_normal(pos_dx, pos_dy);
        return;
    }
    // Double-sided materials shade back faces with the normal flipped.
    bool back = m.flags.z != 0u && !gl_FrontFacing;
    if (DEBUG == DEBUG_NORMALS) {
        vec3 n = SHADING == SHADING_PHONG ? shading_normal(m, s, uvs, back, pos_dx, pos_dy)
                                          : safe_normalize(in_normal) * (back ? -1.0 : 1.0);
        out_color = vec4(n * 0.5 + 0.5, 1.0);
        return;
    }
    LightSums sums;
    // The normal the environment is reflected about: per pixel in every shading mode.
    vec3 n_reflect = safe_normalize(in_normal) * (back ? -1.0 : 1.0);
    if (SHADING == SHADING_FLAT) {
        sums = back ? LightSums(in_flat_diffuse_back, in_flat_specular_back)
                    : LightSums(in_flat_diffuse_front, in_flat_specular_front);
    } else if (SHADING == SHADING_GOURAUD) {
        sums = back ? LightSums(in_diffuse_back, in_specular_back) : LightSums(in_diffuse_front, in_specular_front);
    } else {
        // Interpolated normals are shorter than unit: renormalise before lighting.
        vec3 n = shading_normal(m, s, uvs, back, pos_dx, pos_dy);
        n_reflect = n;
        sums = light_sums_offset(in_world_pos, n, shadow_normal(n, pos_dx, pos_dy), s.coefficients.ks_shininess.w);
    }
    vec3 color = combine(s.coefficients, sums, ambient_occlusion(s)) + s.emission;
    if (REFLECTION) {
        color += environment_reflection(m, s, n_reflect, env_footprint);
    }
    out_color = vec4(color, m.flags.y == ALPHA_BLEND ? s.alpha : 1.0);
}
