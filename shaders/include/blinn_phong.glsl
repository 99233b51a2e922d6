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

// The unit direction toward the light, l, and the light's I/r^2 at point p.
void light_incidence(Light light, vec3 p, out vec3 l, out vec3 irradiance) {
    if (light.kind.x == LIGHT_DIRECTIONAL) {
        l = light.position.xyz;
        irradiance = light.radiance.rgb;
    } else {
        vec3 d = light.position.xyz - p;
        float r2 = dot(d, d);
        l = safe_normalize(d);
        irradiance = light.radiance.rgb / max(r2, R2_MIN);
    }
}

// kd*(I/r^2)*max(0, n.l) + ks*(I/r^2)*max(0, n.h)^p for one light; n, v, l unit (or zero).
vec3 blinn_phong_light(vec3 n, vec3 v, vec3 l, vec3 irradiance, Material m) {
    float n_dot_l = dot(n, l);
    if (!(n_dot_l > 0.0)) {
        return vec3(0.0);
    }
    vec3 diffuse = m.kd.rgb * irradiance * n_dot_l;
    vec3 v_plus_l = v + l;
    float len2 = dot(v_plus_l, v_plus_l);
    float p = m.ks_shininess.w;
    float spec = 0.0;
    if (len2 > HALF_VECTOR_EPS2) {
        float n_dot_h = dot(n, v_plus_l * inversesqrt(len2));
        if (p == 0.0) {
            spec = 1.0;
        } else if (n_dot_h > 0.0) {
            spec = pow(n_dot_h, p);
        }
    }
    return diffuse + m.ks_shininess.rgb * irradiance * spec;
}

#endif
