// Environment maps: the lat-long convention and the cube faces, as src/scene/environment.rs
// and src/shadow/views.rs (CUBE_FACES) define them.
#ifndef BLINN_ENVIRONMENT_GLSL
#define BLINN_ENVIRONMENT_GLSL

const float ENV_PI = 3.14159265358979;

// u = 0.5 + atan2(d.x, -d.z) / (2 pi), v = acos(d.y) / pi; u = 0.5 at the poles.
vec2 lat_long_uv(vec3 d) {
    float u = (d.x == 0.0 && d.z == 0.0) ? 0.5 : 0.5 + atan(d.x, -d.z) / (2.0 * ENV_PI);
    return vec2(u, acos(clamp(d.y, -1.0, 1.0)) / ENV_PI);
}

// The direction through face `face` (+X, -X, +Y, -Y, +Z, -Z) at (s, t) in [-1, 1] (s to the
// right, t down), before normalising: Vulkan's sc = s |ma|, tc = t |ma|.
vec3 cube_face_direction(uint face, vec2 st) {
    switch (face) {
    case 0u: return vec3(1.0, -st.y, -st.x);
    case 1u: return vec3(-1.0, -st.y, st.x);
    case 2u: return vec3(st.x, 1.0, st.y);
    case 3u: return vec3(st.x, -1.0, -st.y);
    case 4u: return vec3(st.x, -st.y, 1.0);
    default: return vec3(-st.x, -st.y, -1.0);
    }
}

#endif
