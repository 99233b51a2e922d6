// Shadow maps in the lighting: the fraction of a light that reaches a point, from depth
// comparisons in the light's tiles of the shadow atlas (rendered by shadow.vert, matrices
// from src/shadow/views.rs; src/gpu_scene/shadow_maps.rs says why an atlas read with
// texelFetch and gathers rather than a comparison sampler). Depth is reversed as in the main
// pass: a stored texel holds the nearest caster (the largest depth), and a point is lit when
// it is at least as near. Each tile has a guard ring of 2 texels (src/shadow/atlas.rs's
// GUARD) that holds the depths past its edge, so the filters below read up to 2 texels past
// it without a clamp (tests/shadow_filters.rs fails if one reads further).
#ifndef BLINN_SHADOW_GLSL
#define BLINN_SHADOW_GLSL

#include "bindings.glsl"

// --shadows: SHADOW_OFF when no shadow map runs, else SHADOW_HARD, SHADOW_BILINEAR,
// SHADOW_PCF3, SHADOW_PCF5 (a PCF kernel's value is its width) or SHADOW_PCSS.
layout(constant_id = SPEC_SHADOW_KERNEL) const uint SHADOW_KERNEL = SHADOW_OFF;
// HAS_SHADOW_ATLAS (a variant macro, see build.rs): 1 when the scene's descriptor set has
// the atlas, that is when some light casts. Without it nothing below reads a texture.
#ifndef HAS_SHADOW_ATLAS
#define HAS_SHADOW_ATLAS 0
#endif
#if HAS_SHADOW_ATLAS
layout(set = SET_SCENE, binding = BINDING_SHADOW_ATLAS) uniform sampler2D shadow_atlas;
#endif

// PCSS: the widest blocker search and penumbra, in texels (what bounds its cost), and the
// samples of each, a square grid (settings::PcssConstants; defaults 24, 5 and 8). The reach
// is a whole number of texels because a float conversion cannot be a specialization
// constant's own operation in a shader module; the macro converts where it is used.
layout(constant_id = SPEC_PCSS_MAX_TEXELS) const int PCSS_MAX_TEXELS_WHOLE = 24;
layout(constant_id = SPEC_PCSS_FILTER_GRID) const int PCSS_GRID = 5;
layout(constant_id = SPEC_PCSS_SEARCH_GRID) const int PCSS_SEARCH_GRID = 8;
#define PCSS_MAX_TEXELS float(PCSS_MAX_TEXELS_WHOLE)

// Where direction r lands on Vulkan's cube-map face `face` (+X, -X, +Y, -Y, +Z, -Z): its
// coordinates sc and tc and its major axis ma, as src/shadow/views.rs's CUBE_FACES. (A
// switch rather than constant arrays indexed by the face: with those, llvmpipe's LLVM 15
// crashed compiling the textured forward shader.)
vec3 cube_coords(uint face, vec3 r) {
    switch (face) {
    case 0u: return vec3(-r.z, -r.y, r.x);
    case 1u: return vec3(r.z, -r.y, -r.x);
    case 2u: return vec3(r.x, r.z, r.y);
    case 3u: return vec3(r.x, -r.z, -r.y);
    case 4u: return vec3(r.x, -r.y, r.z);
    default: return vec3(-r.x, -r.y, -r.z);
    }
}

// The face a direction falls in: the largest component wins, ties to x, then y.
uint cube_face(vec3 r) {
    vec3 a = abs(r);
    if (a.x >= a.y && a.x >= a.z) {
        return r.x >= 0.0 ? 0u : 1u;
    }
    if (a.y >= a.z) {
        return r.y >= 0.0 ? 2u : 3u;
    }
    return r.z >= 0.0 ? 4u : 5u;
}

// Where q lands in the light's map: clip coordinates (x, y, depth, w) before the divide,
// and the tile (a point light's cube face) among the light's own.
#if HAS_SHADOW_ATLAS
vec4 shadow_clip(Light light, vec3 q, out uint face) {
    face = 0u;
    if (is_point(light)) {
        vec3 r = q - light.position.xyz;
        face = cube_face(r);
        vec3 stm = cube_coords(face, r);
        return vec4(stm.xy, light.shadow.y, stm.z);
    }
    return light.shadow_view_proj * vec4(q, 1.0);
}

// One shadow map (a tile) of the atlas: where it starts and its side, in texels.
struct Tile {
    ivec2 origin;
    int size;
};

// A point light's faces each have their own tile (src/shadow/atlas.rs, sized by
// src/shadow/coverage.rs), packed as origin x | y << 14 | log2(side) << 28; the selects
// stand for an index, which llvmpipe's LLVM 15 has crashed on (see cube_coords).
Tile light_tile(Light light, uint face) {
    if (!is_point(light)) {
        return Tile(light.tile.xy, light.tile.z);
    }
    uvec4 a = light.point_faces[0];
    uvec2 b = light.point_faces[1].xy;
    uint p = face < 4u ? (face < 2u ? (face == 0u ? a.x : a.y) : (face == 2u ? a.z : a.w)) : (face == 4u ? b.x : b.y);
    return Tile(ivec2(p & 0x3FFFu, (p >> 14) & 0x3FFFu), 1 << (p >> 28));
}

// One texel's world size at distance 1 from a perspective light (or its size for an
// orthographic view) in `tile`: a point light's faces span 90 degrees each at their own side.
float texel_unit(Light light, Tile tile) {
    return is_point(light) ? 2.0 / float(tile.size) : light.shadow.x;
}

// The depth a tile stores at a texel; texels past its edge clamp to it (the PCSS blocker
// search, which reaches further than the guard ring).
float stored_depth(Tile tile, ivec2 texel) {
    return texelFetch(shadow_atlas, tile.origin + clamp(texel, ivec2(0), ivec2(tile.size - 1)), 0).r;
}

// 1 when a point of depth `depth` is lit by the texel's caster, 0 when shadowed; the texel
// lies within the tile's guard ring.
float lit_at(Tile tile, ivec2 texel, float depth) {
    return depth >= texelFetch(shadow_atlas, tile.origin + texel, 0).r ? 1.0 : 0.0;
}

// The comparisons of the 2x2 texels from `first` (within the tile's guard ring), read with
// one gather: x (first.x, first.y + 1), y (+1, +1), z (+1, first.y), w (first). The gather's
// coordinates are the corner the four share.
vec4 lit_quad(Tile tile, ivec2 first, float depth) {
    vec2 corner = vec2(tile.origin + first + 1) / vec2(textureSize(shadow_atlas, 0));
    return step(textureGather(shadow_atlas, corner, 0), vec4(depth));
}

// The four comparisons around x (in texels, centres at i + 0.5), bilinearly weighted.
float lit_bilinear(Tile tile, vec2 x, float depth) {
    vec2 s = x - 0.5;
    vec2 f = s - floor(s);
    vec4 lit = lit_quad(tile, ivec2(floor(s)), depth);
    return mix(mix(lit.w, lit.z, f.x), mix(lit.x, lit.y, f.x), f.y);
}

// PCF: the mean of the (2r + 1)^2 comparisons around texel `centre`, read 2x2 at a time by
// gather. The last gather of a row (and of a column) reaches one texel past the kernel,
// whose comparisons it leaves out. A gather costs llvmpipe about what one texel fetch does,
// so PCF 3x3 reads four instead of nine (docs/performance.md, "Shadow lookups by gather").
float lit_box(Tile tile, ivec2 centre, float depth, int r) {
    float lit = 0.0;
    for (int j = 0; j <= 2 * r; j += 2) {
        for (int i = 0; i <= 2 * r; i += 2) {
            vec4 quad = lit_quad(tile, centre - r + ivec2(i, j), depth);
            float column = i < 2 * r ? 1.0 : 0.0;
            float row = j < 2 * r ? 1.0 : 0.0;
            lit += quad.w + column * quad.z + row * (quad.x + column * quad.y);
        }
    }
    return lit / float((2 * r + 1) * (2 * r + 1));
}

// The distance from the light (perspective views: along the view's axis) of depth d.
float light_distance(Light light, float d) {
    return perspective_shadow(light) ? light.shadow.y / max(d, 1e-30) : (1.0 - d) * light.shadow.y;
}

// The filter `kernel` (SHADOW_HARD, SHADOW_BILINEAR or a PCF kernel's width) at x, in texels
// of the tile, for a receiver at `depth`. x reaches the tile's far edge where the point is on
// it (ndc 1): the texel there is the last.
float lit_filtered(Tile tile, vec2 x, float depth, uint kernel) {
    if (kernel == SHADOW_BILINEAR) {
        return lit_bilinear(tile, x, depth);
    }
    ivec2 centre = min(ivec2(floor(x)), ivec2(tile.size - 1));
    if (kernel == SHADOW_HARD) {
        return lit_at(tile, centre, depth);
    }
    return lit_box(tile, centre, depth, int(kernel / 2u));
}

// Percentage-closer soft shadows, step 1: the penumbra's radius in texels for a point at
// x (texels) with depth `depth` and distance z from the light, or -1 when the blocker search
// finds nothing (fully lit). The light is a disk (radius light.shadow.z), or for a
// directional light a cone (tan of its half-angle): a blocker at distance zb hides part of
// it from the point when it lies within (z - zb) * size / zb (perspective) or (z - zb) *
// size (directional) of the line to the light's centre, which sets both the search area and
// the penumbra.
float pcss_radius(Light light, Tile tile, vec2 x, float depth, float z) {
    bool persp = perspective_shadow(light);
    // One texel's world size at the receiver; the search assumes the nearest blockers halfway
    // to a perspective light (nearer ones are found if within reach).
    float texel_at_z = texel_unit(light, tile) * (persp ? z : 1.0);
    float reach = persp ? light.shadow.z / texel_at_z : z * light.shadow.z / texel_at_z;
    float search = clamp(reach, 1.0, PCSS_MAX_TEXELS);
    float blockers = 0.0;
    float blocker_z = 0.0;
    for (int j = 0; j < PCSS_SEARCH_GRID; ++j) {
        for (int i = 0; i < PCSS_SEARCH_GRID; ++i) {
            vec2 o = (vec2(i, j) / float(PCSS_SEARCH_GRID - 1) * 2.0 - 1.0) * search;
            float stored = stored_depth(tile, ivec2(floor(x + o)));
            if (stored > depth) {
                blockers += 1.0;
                blocker_z += light_distance(light, stored);
            }
        }
    }
    if (blockers == 0.0) {
        return -1.0;
    }
    float zb = blocker_z / blockers;
    float penumbra_world = persp ? (z - zb) * light.shadow.z / max(zb, 1e-30) : (z - zb) * light.shadow.z;
    return clamp(penumbra_world / texel_at_z, 0.5, PCSS_MAX_TEXELS);
}

// Step 2: the mean of PCSS_GRID^2 bilinear comparisons spread over the radius.
float pcss_filter(Tile tile, vec2 x, float depth, float radius) {
    float lit = 0.0;
    for (int j = 0; j < PCSS_GRID; ++j) {
        for (int i = 0; i < PCSS_GRID; ++i) {
            vec2 o = (vec2(i, j) / float(PCSS_GRID - 1) * 2.0 - 1.0) * radius;
            // Held to the tile's outer texel centres: past them the edge texel counts, as
            // a clamped lookup gives (the kernel reaches further than the guard ring).
            lit += lit_bilinear(tile, clamp(x + o, vec2(0.5), vec2(float(tile.size) - 0.5)), depth);
        }
    }
    return lit / float(PCSS_GRID * PCSS_GRID);
}

// Where the point p, moved `offset` world units along n (toward the light's side), lands in
// the light's map: its tile, texel position and depth. False outside the map (lit).
bool shadow_lookup(Light light, vec3 p, vec3 n, float offset, out Tile tile, out vec2 x, out float depth, out float w) {
    uint face;
    vec4 c = shadow_clip(light, p + n * offset, face);
    w = c.w;
    if (!(c.w > 0.0)) {
        return false; // behind a perspective view: outside what the light's map can say
    }
    vec3 ndc = c.xyz / c.w;
    if (!(abs(ndc.x) <= 1.0 && abs(ndc.y) <= 1.0)) {
        return false; // outside the map (NaN included)
    }
    tile = light_tile(light, face);
    x = (ndc.xy * 0.5 + 0.5) * float(tile.size);
    depth = ndc.z;
    return true;
}

#endif

// 1 fully lit, 0 fully shadowed, for a point p with unit normal n.
float shadow_factor(Light light, vec3 p, vec3 n) {
#if !HAS_SHADOW_ATLAS
    return 1.0;
#else
    if (SHADOW_KERNEL == SHADOW_OFF || light.kind.y == NO_SHADOW_MAP) {
        return 1.0;
    }
    vec3 to_light = is_directional(light) ? light.direction.xyz : light.position.xyz - p;
    float side = dot(n, to_light) >= 0.0 ? 1.0 : -1.0;
    // A texel's world size: constant for an orthographic view. For a perspective one it grows
    // with the distance along the view's axis (clip w), and off the axis by 1 / cos^2 of the
    // angle to it (nearly 3 at a cube face's corner): |r|^2 / w with r from the light. The
    // axis distance is the spot's direction or a cube face's major axis, found without the
    // light-space position (on llvmpipe that projection cost 10-20 ms a light at 1280x720).
    vec3 from_light = p - light.position.xyz;
    float unit = light.shadow.x;
    float axis_distance = 1.0;
    if (is_point(light)) {
        unit = texel_unit(light, light_tile(light, cube_face(from_light)));
        vec3 a = abs(from_light);
        axis_distance = max(a.x, max(a.y, a.z));
    } else if (perspective_shadow(light)) {
        axis_distance = dot(from_light, light.direction.xyz);
    }
    float texel = unit * (perspective_shadow(light) ? dot(from_light, from_light) / max(axis_distance, 1e-30) : 1.0);
    // The normal offset: light.shadow.w texels toward the side the light is on.
    Tile tile;
    vec2 x;
    float depth;
    float w;
    if (!shadow_lookup(light, p, n, side * light.shadow.w * texel, tile, x, depth, w)) {
        return 1.0;
    }
    if (SHADOW_KERNEL == SHADOW_PCSS) {
        float z = perspective_shadow(light) ? w : (1.0 - depth) * light.shadow.y;
        float radius = pcss_radius(light, tile, x, depth, z);
        if (radius < 0.0) {
            return 1.0;
        }
        // A kernel r texels wide compares the receiver with depths up to r texels away,
        // which a sloped receiver's own surface can pass: widen the normal offset by the
        // radius. Near contacts, where the offset would open a gap, the radius is small.
        if (!shadow_lookup(light, p, n, side * (light.shadow.w + radius) * texel, tile, x, depth, w)) {
            return 1.0;
        }
        return pcss_filter(tile, x, depth, radius);
    }
    return lit_filtered(tile, x, depth, SHADOW_KERNEL);
#endif
}

#endif
