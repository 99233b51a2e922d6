// Elliptical weighted average (EWA) texture filtering on a mip chain.
//
// The method is Heckbert's: P. S. Heckbert, "Fundamentals of Texture Mapping and Image
// Warping", MS thesis, UC Berkeley, 1989, after N. Greene and P. S. Heckbert,
// "Creating Raster Omnimax Images from Multiple Perspective Views Using the Elliptical Weighted
// Average Filter", IEEE CG&A 6(6), 1986. The screen-space filter is a circularly symmetric
// Gaussian; mapped to the texture through the Jacobian J = [ddx ddy] (in texels) it becomes an
// ellipse, Q(du, dv) = A du^2 + B du dv + C dv^2 < F, with A = vx^2 + vy^2,
// B = -2 (ux vx + uy vy), C = ux^2 + uy^2, F = (ux vy - uy vx)^2 when the circle has radius 1.
// Here the same conic is written as q(d) = d^T S^-1 d < 1, with S the ellipse's covariance
// matrix (S^-1 = [A B/2; B/2 C] / F), because S is what the steps below modify.
//
// Constants and rules (src/reference/ewa.rs implements the same in f64; tests/ewa.rs checks
// the constants agree):
// - Footprint: S0 = EWA_RADIUS^2 J J^T in level-0 texels, i.e. the ellipse is the image of a
//   screen-space circle of EWA_RADIUS = 1 pixel.
// - Weight: w = exp(-EWA_ALPHA q) - exp(-EWA_ALPHA) for q < 1, else 0, EWA_ALPHA = 2: a
//   Gaussian of standard deviation 1 / sqrt(2 EWA_ALPHA) = 0.5 pixel, truncated at 2 sigma
//   (the radius) and shifted so that it reaches 0 there (continuous at the ellipse's edge).
// - Eccentricity: the ratio major/minor semi-axis is at most EWA_MAX_ECCENTRICITY = 16; a
//   longer ellipse gets its minor axis enlarged (S0 += delta e_min e_min^T).
// - Level: lod = log2(minor semi-axis of S0 in level-0 texels), at least 0. Levels
//   floor(lod) and floor(lod) + 1 are filtered and blended by fract(lod) (as trilinear
//   filtering blends bilinear lookups), so the result is continuous in the derivatives. At
//   level floor(lod) the footprint's minor semi-axis is 1 to 2 texels.
// - Reconstruction: at each level a unit circle (radius 1 texel of that level) is added to
//   the ellipse, S_k = D S0 D + I with D = diag(size_k / size_0): the resampling filter is the
//   reconstruction filter convolved with the warped prefilter (Heckbert's resampling theory;
//   covariances add under convolution). In conic terms A += 1, C += 1, as pbrt's EWA does.
//   This makes magnification and zero derivatives a Gaussian interpolation of the nearest
//   texels and guarantees that the texel nearest to the centre has q <= 1/2, weight >= 0.23.
//   With it, the minor axis at level floor(lod) spans 2.8 to 4.5 texels.
// - Taps: each level visits the texels whose centres lie in the ellipse, row by row of its
//   bounding box (rows |dv| < sqrt(S_vv), per row the exact interval of u). The count at one
//   level is at most N_k = pi sqrt(det S_k) + 2 sqrt(det S_k / S_vv) + 2 sqrt(S_vv) + 1
//   (area + longest row + number of rows). While N_k + N_k+1 > MAX_EWA_TAPS - 2 -
//   EWA_TAP_MARGIN, both levels move up one (coarser), keeping the blend fraction.
//   Hard bound: ewa_sample calls texelFetch at most MAX_EWA_TAPS = 256 times. The two levels'
//   loops share MAX_EWA_TAPS - 2 fetches and stop there whatever the estimate said; at most
//   two single fetches follow (the nearest-texel fallbacks or the 1x1 level). With 256 the
//   estimate never moves a level up for eccentricities up to 9.5; at 16 it does when the fine
//   level's minor semi-axis is above 1.45 texels (the upper 46% of each octave), which blurs
//   the minor axis one level more.
// - At or beyond the last level (huge derivatives), the result is the 1x1 level's texel.
// - Degenerate input: a NaN derivative component counts as 0; derivative components are
//   clamped to +-2^20 level-0 texels (so Inf means "beyond the coarsest level"); a non-finite
//   uv component counts as 0. For repeat (mirrored repeat) uv is first reduced modulo 1 (2),
//   which is exact in floating point, so |uv| = 1e6 loses nothing; for clamp to edge the
//   centre is clamped to just beyond the edge of the ellipse's reach, which leaves the result
//   unchanged (every tap past the edge reads the edge texel). A total weight below 1e-4
//   (not reachable with finite input, see above) falls back to the nearest texel.
//
// uv, ddx, ddy are in normalized texture coordinates (as for textureGrad). wrap.x and wrap.y
// are the wrap modes of s and t, EWA_WRAP_* of interface.glsl: repeat, mirrored repeat, clamp
// to edge (Vulkan's definitions, applied to integer texel coordinates).
#ifndef BLINN_EWA_GLSL
#define BLINN_EWA_GLSL

#include "interface.glsl"

#define EWA_RADIUS 1.0
#define EWA_ALPHA 2.0
#define EWA_MAX_ECCENTRICITY 16.0
#define MAX_EWA_TAPS 256
// Derivative components, in level-0 texels, are clamped to this (2^20).
#define EWA_MAX_TEXELS 1048576.0
// Squared minor semi-axis below which the footprint counts as a point (log2 of 0).
#define EWA_MIN_VARIANCE 1e-30
// Total weight below which the nearest texel is used instead.
#define EWA_MIN_WEIGHT 1e-4
// Safety margin, in taps, on the estimate N_k + N_k+1 (f32 rounding of the bound).
#define EWA_TAP_MARGIN 2.0

// Bit tests, so that they hold whatever the implementation does with NaN in comparisons.
bool ewa_is_nan(float x) {
    return (floatBitsToUint(x) & 0x7fffffffu) > 0x7f800000u;
}

bool ewa_is_finite(float x) {
    return (floatBitsToUint(x) & 0x7f800000u) != 0x7f800000u;
}

// i mod n in [0, n) for any sign of i (GLSL leaves % undefined for negative operands).
int ewa_pmod(int i, int n) {
    return i >= 0 ? i % n : n - 1 - ((-i - 1) % n);
}

int ewa_wrap(int i, int n, uint mode) {
    if (mode == EWA_WRAP_CLAMP_TO_EDGE) {
        return clamp(i, 0, n - 1);
    }
    if (mode == EWA_WRAP_MIRRORED_REPEAT) {
        int m = ewa_pmod(i, 2 * n);
        return m < n ? m : 2 * n - 1 - m;
    }
    return ewa_pmod(i, n);
}

// The centre coordinate before scaling to texels: reduced by the wrap period (exact).
float ewa_reduce(float x, uint mode) {
    if (!ewa_is_finite(x)) {
        return 0.0;
    }
    if (mode == EWA_WRAP_CLAMP_TO_EDGE) {
        return x;
    }
    if (mode == EWA_WRAP_MIRRORED_REPEAT) {
        return x - 2.0 * floor(0.5 * x);
    }
    return x - floor(x);
}

// A derivative component in level-0 texels: NaN counts as 0, the magnitude is clamped.
float ewa_texels(float d, float size) {
    return ewa_is_nan(d) ? 0.0 : clamp(d * size, -EWA_MAX_TEXELS, EWA_MAX_TEXELS);
}

// The ellipse at one level: covariance S_k = [p r; r s] and its determinant.
struct EwaEllipse {
    float p;
    float r;
    float s;
    float det;
};

// The upper bound N_k on the texels one level visits (see the header).
float ewa_tap_bound(EwaEllipse e) {
    return 3.14159265 * sqrt(e.det) + 2.0 * sqrt(e.det / e.s) + 2.0 * sqrt(e.s) + 1.0;
}

// S_k = D S0 D + I, with its determinant computed from det S0 (no cancellation).
EwaEllipse ewa_ellipse_at(vec3 s0, float det0, vec2 scale) {
    float p = scale.x * scale.x * s0.x;
    float s = scale.y * scale.y * s0.z;
    float d = scale.x * scale.y;
    return EwaEllipse(p + 1.0, d * s0.y, s + 1.0, d * d * det0 + p + s + 1.0);
}

// The size of a mip level, max(1, floor(size0 / 2^level)) as Vulkan defines it. Computed
// rather than queried: llvmpipe's textureSize(tex, lod) answers every invocation with the
// first active invocation's lod, which is wrong as soon as neighbouring lookups choose
// different levels.
ivec2 ewa_level_size(ivec2 size0, int level) {
    return max(size0 >> level, ivec2(1));
}

// The weighted average over one level's ellipse. `taps` counts texelFetch calls; the loops
// stop at `limit`.
vec4 ewa_level(sampler2D tex, int level, vec2 uvr, uvec2 wrap, EwaEllipse e, int limit, inout int taps) {
    ivec2 size = ewa_level_size(textureSize(tex, 0), level);
    vec2 c = uvr * vec2(size);
    vec2 reach = vec2(sqrt(e.p), sqrt(e.s));
    if (wrap.x == EWA_WRAP_CLAMP_TO_EDGE) {
        c.x = clamp(c.x, -reach.x - 2.0, float(size.x) + reach.x + 2.0);
    }
    if (wrap.y == EWA_WRAP_CLAMP_TO_EDGE) {
        c.y = clamp(c.y, -reach.y - 2.0, float(size.y) + reach.y + 2.0);
    }
    int j0 = int(ceil(c.y - reach.y - 0.5));
    int j1 = int(floor(c.y + reach.y - 0.5));
    float inv_det = 1.0 / e.det;
    float edge = exp(-EWA_ALPHA);
    vec4 sum = vec4(0.0);
    float total = 0.0;
    for (int j = j0; j <= j1 && taps < limit; ++j) {
        float dv = float(j) + 0.5 - c.y;
        float t = e.s - dv * dv;
        if (t <= 0.0) {
            continue;
        }
        // Row j: d^T S^-1 d < 1  <=>  |du - r dv / s| < sqrt(det (s - dv^2)) / s.
        float half_width = sqrt(e.det * t) / e.s;
        float mid = c.x + e.r * dv / e.s;
        int i0 = int(ceil(mid - half_width - 0.5));
        int i1 = int(floor(mid + half_width - 0.5));
        int y = ewa_wrap(j, size.y, wrap.y);
        for (int i = i0; i <= i1 && taps < limit; ++i) {
            float du = float(i) + 0.5 - c.x;
            float q = (e.s * du * du - 2.0 * e.r * du * dv + e.p * dv * dv) * inv_det;
            float w = max(exp(-EWA_ALPHA * q) - edge, 0.0);
            sum += w * texelFetch(tex, ivec2(ewa_wrap(i, size.x, wrap.x), y), level);
            total += w;
            ++taps;
        }
    }
    if (total < EWA_MIN_WEIGHT) {
        ++taps;
        ivec2 nearest = ivec2(ewa_wrap(int(floor(c.x)), size.x, wrap.x), ewa_wrap(int(floor(c.y)), size.y, wrap.y));
        return texelFetch(tex, nearest, level);
    }
    return sum / total;
}

// ewa_sample with what it did: info.x the number of texelFetch calls, info.y the finer level
// filtered (the last level when only the 1x1 level was read), lod the level position blended
// (floor: the finer level, fract: the weight of the coarser one).
vec4 ewa_sample_info(sampler2D tex, vec2 uv, vec2 ddx, vec2 ddy, uvec2 wrap, out uvec2 info, out float lod) {
    int last = textureQueryLevels(tex) - 1;
    ivec2 isize0 = textureSize(tex, 0);
    vec2 size0 = vec2(isize0);
    // The Jacobian in level-0 texels.
    float ux = ewa_texels(ddx.x, size0.x);
    float vx = ewa_texels(ddx.y, size0.y);
    float uy = ewa_texels(ddy.x, size0.x);
    float vy = ewa_texels(ddy.y, size0.y);
    float r2 = EWA_RADIUS * EWA_RADIUS;
    // S0 = r^2 J J^T as (uu, uv, vv); det S0 = r^4 (ux vy - uy vx)^2.
    vec3 s0 = r2 * vec3(ux * ux + uy * uy, ux * vx + uy * vy, vx * vx + vy * vy);
    float jac = ux * vy - uy * vx;
    float det0 = r2 * r2 * jac * jac;
    float half_diff = 0.5 * (s0.x - s0.z);
    float lambda_max = 0.5 * (s0.x + s0.z) + sqrt(half_diff * half_diff + s0.y * s0.y);
    float lambda_min = lambda_max > 0.0 ? min(det0 / lambda_max, lambda_max) : 0.0;
    // Eccentricity: enlarge the minor axis so that major / minor <= EWA_MAX_ECCENTRICITY.
    float floor_min = lambda_max / (EWA_MAX_ECCENTRICITY * EWA_MAX_ECCENTRICITY);
    if (lambda_min < floor_min) {
        // e_min e_min^T = (lambda_max I - S0) / (lambda_max - lambda_min); here lambda_max > 0.
        float k = (floor_min - lambda_min) / (lambda_max - lambda_min);
        s0 += k * vec3(lambda_max - s0.x, -s0.y, lambda_max - s0.z);
        lambda_min = floor_min;
        det0 = lambda_max * lambda_min;
    }
    lod = max(0.5 * log2(max(lambda_min, EWA_MIN_VARIANCE)), 0.0);
    info = uvec2(1u, uint(last));
    if (lod >= float(last)) {
        lod = float(last);
        return texelFetch(tex, ivec2(0), last);
    }
    int fine = int(floor(lod));
    float blend = lod - float(fine);
    // Move up while the two levels' taps would exceed the budget.
    EwaEllipse e0;
    EwaEllipse e1;
    for (;; ++fine) {
        if (fine >= last) {
            lod = float(last);
            return texelFetch(tex, ivec2(0), last);
        }
        e0 = ewa_ellipse_at(s0, det0, vec2(ewa_level_size(isize0, fine)) / size0);
        e1 = ewa_ellipse_at(s0, det0, vec2(ewa_level_size(isize0, fine + 1)) / size0);
        float need = ewa_tap_bound(e0) + (fine + 1 < last ? ewa_tap_bound(e1) : 0.0);
        if (need <= float(MAX_EWA_TAPS - 2) - EWA_TAP_MARGIN) {
            break;
        }
    }
    lod = float(fine) + blend;
    vec2 uvr = vec2(ewa_reduce(uv.x, wrap.x), ewa_reduce(uv.y, wrap.y));
    int taps = 0;
    int limit = MAX_EWA_TAPS - 2;
    vec4 result = ewa_level(tex, fine, uvr, wrap, e0, limit, taps);
    if (blend > 0.0) {
        vec4 coarse;
        if (fine + 1 >= last) {
            ++taps;
            coarse = texelFetch(tex, ivec2(0), last);
        } else {
            coarse = ewa_level(tex, fine + 1, uvr, wrap, e1, limit, taps);
        }
        result = mix(result, coarse, blend);
    }
    info = uvec2(uint(taps), uint(fine));
    return result;
}

vec4 ewa_sample(sampler2D tex, vec2 uv, vec2 ddx, vec2 ddy, uvec2 wrap) {
    uvec2 info;
    float lod;
    return ewa_sample_info(tex, uv, ddx, ddy, wrap, info, lod);
}

#endif
