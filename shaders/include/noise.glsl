// Ken Perlin's improved noise (2002) in float32: the same permutation, fade and twelve
// gradients as src/reference/noise.rs, whose f64 values it matches within float rounding
// (tests/noise.rs measures the bound). noise_grad returns the value and its analytic gradient;
// a caller that needs only the value lets the compiler drop the gradient's arithmetic.
//
// Coordinates: the cell is floor(p) and the fraction p - floor(p), both exact in float32 for
// every finite p; the hash takes the cell's low eight bits, worked out in float (exact too),
// so no integer conversion can overflow. Where float32 has no fractional part (|p| >= 2^23)
// every point is a lattice point and the noise is 0; for |p| near 1e4 the fraction keeps 10
// bits. A caller that knows more than float32 can hold (a cell computed in integers on the
// CPU) calls noise_cell with the cell and the fraction separately. Non-finite input gives 0.
#ifndef BLINN_NOISE_GLSL
#define BLINN_NOISE_GLSL

// The permutation comes from a uniform buffer, four entries a word, the first in the low
// byte (scene::noise_table::packed_words): the includer defines NOISE_TABLE as its
// `uvec4[16]`. A constant array indexed per pixel compiles, on llvmpipe, into a chain of
// selects per lookup, many times slower than the buffer's load.
#ifndef NOISE_TABLE
#error "noise.glsl needs NOISE_TABLE, the packed permutation's uvec4[16]"
#endif

uint noise_perm(uint i) {
    uint index = i & 255u;
    return (NOISE_TABLE[index >> 4u][(index >> 2u) & 3u] >> (8u * (index & 3u))) & 255u;
}

float noise_fade(float t) {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

float noise_fade_derivative(float t) {
    float s = t * (t - 1.0);
    return 30.0 * s * s;
}

// The gradient the hash's low four bits pick: u is x for h < 8, else y; v is y for h < 4, x
// for 12 and 14, else z; bit 0 negates u and bit 1 negates v.
vec3 noise_gradient(uint hash) {
    uint h = hash & 15u;
    vec3 u = h < 8u ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
    vec3 v = h < 4u ? vec3(0.0, 1.0, 0.0) : (h == 12u || h == 14u) ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 0.0, 1.0);
    return ((h & 1u) == 0u ? u : -u) + ((h & 2u) == 0u ? v : -v);
}

// value, and the derivative, of lerp(t, a, b) with t the fade of axis `axis` (dt its
// derivative): the product rule on vec4(value, gradient).
vec4 noise_mix(vec4 a, vec4 b, float t, float dt, int axis) {
    vec4 r = a + t * (b - a);
    r[1 + axis] += (b.x - a.x) * dt;
    return r;
}

// Noise and gradient in the cell whose corner has low eight bits `cell`, at fraction f.
vec4 noise_cell(uvec3 cell, vec3 f) {
    uint x = cell.x & 255u;
    uint y = cell.y & 255u;
    uint z = cell.z & 255u;
    uint a = noise_perm(x) + y;
    uint aa = noise_perm(a) + z;
    uint ab = noise_perm(a + 1u) + z;
    uint b = noise_perm(x + 1u) + y;
    uint ba = noise_perm(b) + z;
    uint bb = noise_perm(b + 1u) + z;
    uint hashes[8] = uint[8](noise_perm(aa), noise_perm(ba), noise_perm(ab), noise_perm(bb),
                             noise_perm(aa + 1u), noise_perm(ba + 1u), noise_perm(ab + 1u), noise_perm(bb + 1u));
    vec4 corners[8];
    for (int i = 0; i < 8; i++) {
        vec3 offset = vec3(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1));
        vec3 g = noise_gradient(hashes[i]);
        corners[i] = vec4(dot(g, f - offset), g);
    }
    vec3 t = vec3(noise_fade(f.x), noise_fade(f.y), noise_fade(f.z));
    vec3 dt = vec3(noise_fade_derivative(f.x), noise_fade_derivative(f.y), noise_fade_derivative(f.z));
    vec4 x00 = noise_mix(corners[0], corners[1], t.x, dt.x, 0);
    vec4 x10 = noise_mix(corners[2], corners[3], t.x, dt.x, 0);
    vec4 x01 = noise_mix(corners[4], corners[5], t.x, dt.x, 0);
    vec4 x11 = noise_mix(corners[6], corners[7], t.x, dt.x, 0);
    return noise_mix(noise_mix(x00, x10, t.y, dt.y, 1), noise_mix(x01, x11, t.y, dt.y, 1), t.z, dt.z, 2);
}

// Noise and gradient at p (see the coordinates note above).
vec4 noise_grad(vec3 p) {
    if (any(isinf(p)) || any(isnan(p))) {
        return vec4(0.0);
    }
    vec3 c = floor(p);
    vec3 low = c - 256.0 * floor(c / 256.0);
    return noise_cell(uvec3(low), p - c);
}

float noise(vec3 p) {
    return noise_grad(p).x;
}

// How much of an octave is kept when one pixel spans `cycles` of its lattice cells: all of it
// up to a quarter cell, none from half a cell (its Nyquist limit), linearly between
// (reference::noise::octave_fade).
float noise_octave_fade(float cycles) {
    return clamp(2.0 - 4.0 * cycles, 0.0, 1.0);
}

// Fractal sums: octave i is noise at p lacunarity^i weighted gain^i, with its gradient (the
// chain rule brings lacunarity^i). Turbulence sums |noise|, whose gradient is sign(noise)
// times noise's. High octaves whose points pass 2^23 add 0 (see the coordinates note).
// `footprint`: one pixel's extent in units of p, which fades each octave by
// noise_octave_fade; 0 keeps them all.
vec4 noise_octaves(vec3 p, uint count, float lacunarity, float gain, bool turbulence, float footprint) {
    vec4 total = vec4(0.0);
    float frequency = 1.0;
    float weight = 1.0;
    for (uint i = 0u; i < count; i++) {
        float fade = noise_octave_fade(frequency * footprint);
        // The octaves only grow finer: once one is faded out, so are the rest (lacunarity > 1).
        if (fade == 0.0 && lacunarity > 1.0) {
            break;
        }
        vec4 n = noise_grad(p * frequency);
        n.yzw *= frequency;
        if (turbulence && n.x < 0.0) {
            n = -n;
        }
        total += weight * fade * n;
        frequency *= lacunarity;
        weight *= gain;
    }
    return total;
}

#endif
