// Solid textures (scene::solid): a pattern value t in 0..1 from improved noise at the
// object-space point times the material's scale, and its gradient in object space, as
// reference::solid computes them in f64. `footprint` is one pixel's extent in pattern units;
// with NOISE_AA the octaves it cannot resolve fade out (noise.glsl).
#ifndef BLINN_SOLID_GLSL
#define BLINN_SOLID_GLSL

// The forward shaders read the permutation from the frame; a compute shader defines its own.
#ifndef NOISE_TABLE
#define NOISE_TABLE frame.noise_permutation
#endif
#include "noise.glsl"

// Whether the pipeline's material has a solid texture (else the code goes).
layout(constant_id = SPEC_SOLID) const bool SOLID = false;
// --noise-aa clamp: octaves fade at the footprint.
layout(constant_id = SPEC_NOISE_AA) const bool NOISE_AA = true;

// (t, dt/dp) at object-space point p.
vec4 solid_pattern(Material m, vec3 p, float footprint) {
    float s = m.solid_noise.x;
    vec3 q = p * s;
    uint count = m.solid_info.z;
    float lacunarity = m.solid_noise.y;
    float gain = m.solid_noise.z;
    float f = m.solid_noise.w;
    float a = m.solid_shape.x;
    float fp = NOISE_AA ? footprint : 0.0;
    vec4 r;
    uint pattern = m.solid_info.y;
    if (pattern == SOLID_MARBLE) {
        vec4 turb = noise_octaves(q, count, lacunarity, gain, true, fp);
        float u = f * q.x + a * turb.x;
        r = vec4(0.5 + 0.5 * sin(u), 0.5 * cos(u) * (vec3(f, 0.0, 0.0) + a * turb.yzw));
    } else if (pattern == SOLID_WOOD) {
        vec4 n = noise_octaves(q, count, lacunarity, gain, false, fp);
        float radius = length(q.xz);
        vec3 radial = radius > 0.0 ? vec3(q.x, 0.0, q.z) / radius : vec3(0.0);
        float ring = f * radius + a * n.x;
        r = vec4(ring - floor(ring), radial * f + a * n.yzw);
    } else if (pattern == SOLID_GRANITE) {
        vec4 turb = noise_octaves(q, count, lacunarity, gain, true, fp);
        float t = 2.0 * turb.x;
        r = t < 1.0 ? vec4(t, 2.0 * turb.yzw) : vec4(1.0, vec3(0.0));
    } else {
        vec4 n = noise_octaves(q, count, lacunarity, gain, false, fp);
        float t = 0.5 + 0.5 * n.x;
        r = (t >= 0.0 && t <= 1.0) ? vec4(t, 0.5 * n.yzw) : vec4(clamp(t, 0.0, 1.0), vec3(0.0));
    }
    r.yzw *= s;
    return r;
}

#if HAS_SOLID_VOLUMES
// --solid baked: each baked material's (t, dt/dp) over its object-space box.
layout(constant_id = SPEC_SOLID_VOLUME_COUNT) const uint SOLID_VOLUME_COUNT = 1u;
layout(set = SET_SCENE, binding = BINDING_SOLID_VOLUMES) uniform sampler3D solid_volumes[SOLID_VOLUME_COUNT];
#endif

// (t, dt/dp) at object-space point p: the baked volume's trilinear sample where the material
// has one (Material.solid_box_min.w), else the pattern computed here.
vec4 solid_value(Material m, vec3 p, float footprint) {
#if HAS_SOLID_VOLUMES
    uint volume = uint(m.solid_box_min.w);
    if (volume > 0u && volume <= SOLID_VOLUME_COUNT) {
        vec3 at = (p - m.solid_box_min.xyz) / m.solid_box_size.xyz;
        return textureLod(solid_volumes[volume - 1u], at, 0.0);
    }
#endif
    return solid_pattern(m, p, footprint);
}

// The ramp's colour at t: piecewise linear between equally spaced entries.
vec3 solid_ramp(Material m, float t) {
    int n = int(m.solid_shape.z);
    if (n <= 1) {
        return n == 1 ? m.solid_ramp[0].rgb : vec3(1.0);
    }
    float x = clamp(t, 0.0, 1.0) * float(n - 1);
    int i = min(int(floor(x)), n - 2);
    return mix(m.solid_ramp[i].rgb, m.solid_ramp[i + 1].rgb, x - float(i));
}

#endif
