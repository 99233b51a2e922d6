#version 460
// --debug overdraw, the count: each fragment adds 1 (the pipeline blends additively).
#include "interface.glsl"

layout(location = OUTPUT_COLOR) out vec4 out_count;

void main() {
    out_count = vec4(1.0);
}
