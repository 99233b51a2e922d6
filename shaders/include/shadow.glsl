// Shadow maps in the lighting: the fraction of a light that reaches a point, from depth
// comparisons in the light's shadow map (rendered by shadow.vert, matrices from
// src/shadow/views.rs). Depth is reversed as in the main pass: a stored texel holds the
// nearest caster (the largest depth), and a point is lit when it is at least as near.
#ifndef BLINN_SHADOW_GLSL
#define BLINN_SHADOW_GLSL

#include "bindings.glsl"

// --shadows: the comparison kernel's width (1 hard, 3 and 5 PCF), 0 when no shadow maps run.
layout(constant_id = 5) const uint SHADOW_KERNEL = 0u;
// The number of shadow maps (at least 1: a placeholder when there are none).
layout(constant_id = 6) const uint SHADOW_MAP_COUNT = 1u;
layout(set = SET_SCENE, binding = BINDING_SHADOW_MAPS) uniform sampler2D shadow_maps[SHADOW_MAP_COUNT];

// The point is moved this many shadow texels along its normal before the lookup (normal
// offset): with the depth bias of the shadow pass, what keeps lit surfaces from shadowing
// themselves (acne), while moving the shadow's start by at most that much (peter-panning).
const float NORMAL_OFFSET_TEXELS = 1.5;

// 1 fully lit, 0 fully shadowed, for a point p with unit normal n.
float shadow_factor(Light light, vec3 p, vec3 n) {
    if (SHADOW_KERNEL == 0u || light.kind.y == NO_SHADOW_MAP) {
        return 1.0;
    }
    vec3 to_light = light.kind.x == LIGHT_DIRECTIONAL ? light.direction.xyz : light.position.xyz - p;
    float side = dot(n, to_light) >= 0.0 ? 1.0 : -1.0;
    // A texel's world size: constant for an orthographic view, growing with the distance
    // along the view's axis (clip w) for a perspective one.
    vec4 c0 = light.shadow_view_proj * vec4(p, 1.0);
    float texel = light.shadow.x * (light.kind.z == 1u ? max(c0.w, 0.0) : 1.0);
    vec4 c = light.shadow_view_proj * vec4(p + n * (side * NORMAL_OFFSET_TEXELS * texel), 1.0);
    if (!(c.w > 0.0)) {
        return 1.0; // behind a perspective view: outside what the light's map can say
    }
    vec3 ndc = c.xyz / c.w;
    if (!(abs(ndc.x) <= 1.0 && abs(ndc.y) <= 1.0)) {
        return 1.0; // outside the map (NaN included)
    }
    uint map = light.kind.y;
    ivec2 size = textureSize(shadow_maps[map], 0);
    ivec2 centre = ivec2(floor((ndc.xy * 0.5 + 0.5) * vec2(size)));
    int r = int(SHADOW_KERNEL / 2u);
    float lit = 0.0;
    for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
            ivec2 t = clamp(centre + ivec2(dx, dy), ivec2(0), size - 1);
            lit += ndc.z >= texelFetch(shadow_maps[map], t, 0).r ? 1.0 : 0.0;
        }
    }
    return lit / float(SHADOW_KERNEL * SHADOW_KERNEL);
}

#endif
