// Blinn-Phong, exactly as the lecture notes write it:
//   L = ka*Ia + sum over lights [ kd*(I/r^2)*max(0, n.l) + ks*(I/r^2)*max(0, n.h)^p ]
// with the edge cases defined so that nothing can produce NaN or Inf:
//   - a zero-length vector normalises to zero (safe_normalize): a degenerate normal gets
//     ambient only, a light exactly at the shaded point contributes nothing;
//   - where n.l <= 0 the light adds nothing, specular included;
//   - where |v+l|^2 <= HALF_VECTOR_EPS2 (v = -l) the specular term is zero;
//   - p = 0 gives a specular factor of exactly 1 where n.l > 0 (pow(0,0) is undefined in GLSL);
//   - r^2 is clamped from below by R2_MIN (point lights only; directional lights have no falloff).
// src/reference/blinn_phong.rs implements the same rules in f64.
#ifndef BLINN_PHONG_GLSL
#define BLINN_PHONG_GLSL

#include "bindings.glsl"

const float R2_MIN = 1e-8;
const float HALF_VECTOR_EPS2 = 1e-8;

vec3 safe_normalize(vec3 x) {
    float len2 = dot(x, x);
    return len2 > 1e-30 ? x * inversesqrt(len2) : vec3(0.0);
}

// The unit direction toward the light, l, and the light's I/r^2 at point p, with the
// KHR_lights_punctual range window (1 - (r/range)^4, clamped) and spot cone (t clamped,
// squared) where the light has them.
void light_incidence(Light light, vec3 p, out vec3 l, out vec3 irradiance) {
    if (is_directional(light)) {
        l = light.direction.xyz;
        irradiance = light.radiance.rgb;
        return;
    }
    vec3 d = light.position.xyz - p;
    float r2 = dot(d, d);
    l = safe_normalize(d);
    // radiance.w: 1 for a light without 1/r^2 falloff (extras.blinn.falloff "none").
    float falloff = light.radiance.w > 0.5 ? 1.0 : 1.0 / max(r2, R2_MIN);
    float range = light.position.w;
    if (range > 0.0) {
        float x = r2 / (range * range); // (r/range)^2
        falloff *= clamp(1.0 - x * x, 0.0, 1.0);
    }
    if (is_spot(light)) {
        float t = clamp(dot(light.direction.xyz, -l) * light.spot.x + light.spot.y, 0.0, 1.0);
        falloff *= t * t;
    }
    irradiance = light.radiance.rgb * falloff;
}

// max(0, n.h)^p for unit n and h, p > 0. Computed from d = 1 - n.h = |n - h|^2 / 2 instead of
// from n.h: near the highlight centre n.h rounds to within one f32 ulp (6e-8) of 1, and pow
// amplifies that by p (6% at p = 1e6). |n - h|^2 carries the rounding of n and h as a
// relative error in d, so the factor exp(p*log(1 - d)) stays accurate for any p.
float specular_factor(vec3 n, vec3 h, float p) {
    vec3 n_minus_h = n - h;
    float d = 0.5 * dot(n_minus_h, n_minus_h);
    if (!(d < 1.0)) {
        return 0.0; // n.h <= 0
    }
    // log2(1 - d) without losing d to rounding: log2(u) * (-d) / (u - 1), u = 1 - d, is exact
    // up to the error of log2 itself (Goldberg's log1p), and -d/ln 2 where u rounds to 1.
    float u = 1.0 - d;
    float log2_u = u == 1.0 ? -d * 1.4426950408889634 : log2(u) * (-d / (u - 1.0));
    return exp2(p * log2_u);
}

// The two factors of one light's term: x = max(0, n.l), y = max(0, n.h)^p, both zero where
// n.l <= 0, y zero where |v+l|^2 <= HALF_VECTOR_EPS2 and one where p = 0.
vec2 light_factors(vec3 n, vec3 v, vec3 l, float p) {
    float n_dot_l = dot(n, l);
    if (!(n_dot_l > 0.0)) {
        return vec2(0.0);
    }
    vec3 v_plus_l = v + l;
    float len2 = dot(v_plus_l, v_plus_l);
    float spec = 0.0;
    if (len2 > HALF_VECTOR_EPS2) {
        spec = p == 0.0 ? 1.0 : specular_factor(n, v_plus_l * inversesqrt(len2), p);
    }
    return vec2(n_dot_l, spec);
}

// kd*(I/r^2)*max(0, n.l) + ks*(I/r^2)*max(0, n.h)^p for one light; n, v, l unit (or zero).
vec3 blinn_phong_light(vec3 n, vec3 v, vec3 l, vec3 irradiance, BlinnPhong m) {
    vec2 f = light_factors(n, v, l, m.ks_shininess.w);
    return m.kd.rgb * irradiance * f.x + m.ks_shininess.rgb * irradiance * f.y;
}

#endif
