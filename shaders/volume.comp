#version 460
// The volume pass: each pixel's view ray marched through one volume's box after the opaque
// geometry, stopping at the opaque surface the depth buffer holds, and composited over the
// HDR target (premultiplied: colour = volume + (1 - volume alpha) * colour). The same march
// as src/reference/volume.rs: samples every `step` world units from the box's near side
// (front to back, stopping once alpha passes the cutoff) or its far side (back to front,
// sum = mix(sum, tf, a)), each the transfer function of the trilinear or nearest value
// (the sampler decides), its opacity tf.a * density, optionally corrected for the step, and
// its colour optionally lit by the scene's lights (Blinn-Phong, the value's gradient as the
// normal; reference::volume::shade_sample).
// variants: TARGET_RGBA32F=0,1
#include "interface.glsl"

// Whether the samples are lit, and the scene's light kinds: specialization constants, so that
// an unlit volume's pipeline has no lighting code (llvmpipe runs the code of a branch no
// invocation takes) and a lit one only its kinds'.
layout(constant_id = SPEC_VOLUME_SHADED) const bool SHADED = false;
layout(constant_id = SPEC_LIGHT_KINDS) const uint LIGHT_KINDS = ALL_LIGHT_KINDS;
#define LIGHT_KINDS_PRESENT LIGHT_KINDS
// How many lights the scene has: the light array's size and the light loop's bound.
layout(constant_id = SPEC_LIGHT_COUNT) const uint LIGHT_COUNT = 0u;
const uint LIGHT_SLOTS = LIGHT_COUNT > 0u ? LIGHT_COUNT : 1u; // an array cannot be empty

#include "bindings.glsl"
#include "blinn_phong.glsl"
#include "volume.glsl"

layout(set = SET_COMPUTE, binding = BINDING_VOLUME_LIGHTS, std140) uniform LightBlock { Light lights[LIGHT_SLOTS]; };

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(set = SET_COMPUTE, binding = BINDING_VOLUME_FRAME, std140) uniform FrameBlock { Frame frame; };
layout(set = SET_COMPUTE, binding = BINDING_VOLUME_DEPTH) uniform sampler2D depth_buffer;
layout(set = SET_COMPUTE, binding = BINDING_VOLUME_DATA) uniform sampler3D volume;
// Per block of VOLUME_BLOCK^3 voxels: 1 where the transfer function shows something (its
// voxels and a one-voxel apron), 0 where every sample would be transparent.
layout(set = SET_COMPUTE, binding = BINDING_VOLUME_OCCUPANCY) uniform sampler3D occupancy;
#if TARGET_RGBA32F
layout(set = SET_COMPUTE, binding = BINDING_COMPUTE_TARGET, rgba32f) uniform image2D target;
#else
layout(set = SET_COMPUTE, binding = BINDING_COMPUTE_TARGET, rgba16f) uniform image2D target;
#endif

// The transfer function's RGBA at texture coordinate t, and the sample's opacity.
vec4 lookup(vec3 t, out float alpha) {
    vec4 c;
    if (params.counts.w == 1u) {
        // Before interpolation: the transfer function of each of the eight voxels, mixed.
        vec3 u = t * vec3(params.dims.xyz) - 0.5;
        vec3 base = floor(u);
        vec3 f = u - base;
        c = vec4(0.0);
        for (int k = 0; k < 8; ++k) {
            vec3 corner = vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
            vec3 w3 = mix(1.0 - f, f, corner);
            vec3 voxel = clamp(base + corner, vec3(0.0), vec3(params.dims.xyz) - 1.0);
            float v = texelFetch(volume, ivec3(voxel), 0).r;
            c += w3.x * w3.y * w3.z * transfer((v - params.look.z) * params.look.w);
        }
    } else {
        float v = textureLod(volume, t, 0.0).r;
        c = transfer((v - params.look.z) * params.look.w);
    }
    alpha = c.a * params.look.x;
    if (params.march.z > 0.0) {
        alpha = 1.0 - pow(1.0 - clamp(alpha, 0.0, 1.0), params.march.x / params.march.z);
    }
    return c;
}

// The value's gradient at texture coordinate t, per world unit: central differences one voxel
// apart along each texture axis, through the transpose of the world-to-box matrix.
vec3 value_gradient(vec3 t) {
    vec3 dims = vec3(params.dims.xyz);
    vec3 g;
    for (int k = 0; k < 3; ++k) {
        vec3 h = vec3(0.0);
        h[k] = 1.0 / dims[k];
        g[k] = (textureLod(volume, t + h, 0.0).r - textureLod(volume, t - h, 0.0).r) * dims[k] * 0.5;
    }
    return transpose(mat3(params.world_to_box)) * g;
}

// A sample's lit colour at world point p: ka = kd = rgb, ks grey; the normal the gradient's
// opposite turned to face the viewer (two-sided), none (ambient only) where it is zero.
vec3 shade_sample(vec3 rgb, vec3 gradient, vec3 p, vec3 v) {
    vec3 n = safe_normalize(-gradient);
    if (dot(n, v) < 0.0) {
        n = -n;
    }
    vec3 lit = rgb * frame.ambient.rgb;
    for (uint i = 0u; i < LIGHT_COUNT; ++i) {
        vec3 l;
        vec3 irradiance;
        light_incidence(lights[i], p, l, irradiance);
        vec2 f = light_factors(n, v, l, params.shading.y);
        lit += irradiance * (rgb * f.x + params.shading.x * f.y);
    }
    return lit;
}

vec3 world_at(vec2 uv, float d) {
    vec4 w = frame.inv_view_proj * vec4(uv * 2.0 - 1.0, d, 1.0);
    return w.xyz / w.w;
}

// A blue-noise-like offset in [0, 1) per pixel: interleaved gradient noise (Jimenez 2014).
float pixel_jitter(vec2 p) {
    return fract(52.9829189 * fract(dot(p, vec2(0.06711056, 0.00583715))));
}

void main() {
    ivec2 size = imageSize(target);
    ivec2 id = ivec2(gl_GlobalInvocationID.xy);
    if (id.x >= size.x || id.y >= size.y) {
        return;
    }
    vec2 uv = (vec2(id) + 0.5) / vec2(size);
    // The ray from the near plane (reverse-Z: depth 1) through the pixel.
    vec3 origin = world_at(uv, 1.0);
    vec3 dir = normalize(world_at(uv, 0.5) - origin);
    float d = textureLod(depth_buffer, uv, 0.0).r;
    float t_opaque = d > 0.0 ? dot(world_at(uv, d) - origin, dir) : 3.4e38;
    // The box interval, in the unit cube's coordinates (slabs).
    vec3 o = (params.world_to_box * vec4(origin, 1.0)).xyz;
    vec3 v = (params.world_to_box * vec4(dir, 0.0)).xyz;
    float near = 0.0;
    float far = 3.4e38;
    for (int k = 0; k < 3; ++k) {
        if (v[k] == 0.0) {
            if (o[k] < 0.0 || o[k] > 1.0) {
                return;
            }
            continue;
        }
        float a = (0.0 - o[k]) / v[k];
        float b = (1.0 - o[k]) / v[k];
        near = max(near, min(a, b));
        far = min(far, max(a, b));
    }
    far = min(far, t_opaque);
    if (!(far > near)) {
        return;
    }
    float step = params.march.x;
    float jitter = params.march.w > 0.5 ? pixel_jitter(vec2(id)) * step : 0.0;
    uint max_steps = params.counts.x;
    vec4 sum = vec4(0.0);
    // As the reference (and CUDA's volumeRender): sample, then step, and stop past the end.
    // Sample i is at near + jitter + i step (or far - jitter - i step), computed from i and
    // not accumulated, so that skipping empty blocks (whole steps at a time, past samples
    // whose alpha is exactly 0) leaves every other sample, and the image, bit for bit as
    // without it.
    bool skipping = params.dims.w == 1u;
    float sign = params.counts.z == 0u ? 1.0 : -1.0;
    float start = params.counts.z == 0u ? near + jitter : far - jitter;
    for (uint i = 0u; i < max_steps;) {
        float t = start + sign * float(i) * step;
        if (sign > 0.0 ? t > far : t < near) {
            break;
        }
        vec3 p = o + v * t;
        if (skipping) {
            vec3 grid = vec3(textureSize(occupancy, 0));
            vec3 block = min(floor(clamp(p, 0.0, 1.0) * vec3(params.dims.xyz) / float(VOLUME_BLOCK)), grid - 1.0);
            if (texelFetch(occupancy, ivec3(block), 0).r == 0.0) {
                // Leave the block: the t where the ray crosses its far face (near face going
                // back to front), in whole steps.
                vec3 lo = block * float(VOLUME_BLOCK) / vec3(params.dims.xyz);
                vec3 hi = (block + 1.0) * float(VOLUME_BLOCK) / vec3(params.dims.xyz);
                float exit = 3.4e38;
                for (int k = 0; k < 3; ++k) {
                    float vk = v[k] * sign;
                    if (vk != 0.0) {
                        exit = min(exit, ((vk > 0.0 ? hi[k] : lo[k]) - p[k]) / vk);
                    }
                }
                i += uint(max(1.0, ceil(exit / step)));
                continue;
            }
        }
        float a;
        vec4 c = lookup(p, a);
        if (SHADED && a != 0.0) {
            c.rgb = shade_sample(c.rgb, value_gradient(p), origin + dir * t, -dir);
        }
        if (params.counts.z == 0u) {
            sum += vec4(c.rgb * a, a) * (1.0 - sum.a);
            if (sum.a > params.march.y) {
                break;
            }
        } else {
            sum = mix(sum, c, a);
        }
        ++i;
    }
    sum *= params.look.y;
    vec4 under = imageLoad(target, id);
    imageStore(target, id, vec4(sum.rgb + (1.0 - clamp(sum.a, 0.0, 1.0)) * under.rgb, max(under.a, clamp(sum.a, 0.0, 1.0))));
}
