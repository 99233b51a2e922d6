#version 460
// --debug overdraw, the heat map: each pixel's fragment count as a colour on a log2 scale,
// 0 black, 1 blue, 2 cyan, 4 green, 8 yellow, 16 red, 32 and more white, linear in log2
// between; the count itself goes to alpha (an EXR keeps it).
#include "interface.glsl"

layout(set = SET_OVERDRAW, binding = BINDING_OVERDRAW_COUNTS) uniform sampler2D counts;

layout(location = OUTPUT_COLOR) out vec4 out_color;

const vec3 RAMP[6] = vec3[6](
    vec3(0.0, 0.0, 1.0), // 1
    vec3(0.0, 1.0, 1.0), // 2
    vec3(0.0, 1.0, 0.0), // 4
    vec3(1.0, 1.0, 0.0), // 8
    vec3(1.0, 0.0, 0.0), // 16
    vec3(1.0, 1.0, 1.0)  // 32
);

vec3 heat(float count) {
    if (count < 0.5) {
        return vec3(0.0);
    }
    float t = clamp(log2(count), 0.0, 5.0);
    int i = min(int(t), 4);
    return mix(RAMP[i], RAMP[i + 1], t - float(i));
}

void main() {
    float count = texelFetch(counts, ivec2(gl_FragCoord.xy), 0).r;
    out_color = vec4(heat(count), count);
}
