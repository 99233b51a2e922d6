// The varyings forward.vert writes, as the tessellation stages pass them on: one macro lists
// them so that forward.tesc and forward.tese declare the same locations (flat shading and
// Gouraud's light sums are not tessellated: displacement needs Phong, and they stay zero).
#ifndef BLINN_TESS_IO_GLSL
#define BLINN_TESS_IO_GLSL

#define TESS_VARYINGS(DIR, PREFIX, ARRAY)                       \
    layout(location = 0) DIR vec3 PREFIX##world_pos ARRAY;      \
    layout(location = 1) DIR vec3 PREFIX##normal ARRAY;         \
    layout(location = 2) DIR vec4 PREFIX##tangent ARRAY;        \
    layout(location = 3) DIR vec4 PREFIX##uv ARRAY;             \
    layout(location = 4) DIR vec4 PREFIX##color ARRAY;          \
    layout(location = 13) DIR vec3 PREFIX##barycentric ARRAY;   \
    layout(location = 14) DIR vec4 PREFIX##slot_uv ARRAY[3];    \
    layout(location = 17) DIR vec3 PREFIX##object_pos ARRAY;     \
    layout(location = 18) DIR float PREFIX##vertex_ao ARRAY;

#endif
