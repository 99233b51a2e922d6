// The varyings forward.vert writes, as the tessellation stages pass them on: one macro lists
// them so that forward.tesc and forward.tese declare the same locations (flat shading and
// Gouraud's light sums are not tessellated: displacement needs Phong, and they stay zero).
#ifndef BLINN_TESS_IO_GLSL
#define BLINN_TESS_IO_GLSL

#define TESS_VARYINGS(DIR, PREFIX, ARRAY)                       \
    layout(location = VARYING_WORLD_POS) DIR vec3 PREFIX##world_pos ARRAY;      \
    layout(location = VARYING_NORMAL) DIR vec3 PREFIX##normal ARRAY;         \
    layout(location = VARYING_TANGENT) DIR vec4 PREFIX##tangent ARRAY;        \
    layout(location = VARYING_UV) DIR vec4 PREFIX##uv ARRAY;             \
    layout(location = VARYING_COLOR) DIR vec4 PREFIX##color ARRAY;          \
    layout(location = VARYING_BARYCENTRIC) DIR vec3 PREFIX##barycentric ARRAY;   \
    layout(location = VARYING_SLOT_UV) DIR vec4 PREFIX##slot_uv ARRAY[3];    \
    layout(location = VARYING_OBJECT_POS) DIR vec3 PREFIX##object_pos ARRAY;     \
    layout(location = VARYING_VERTEX_AO) DIR float PREFIX##vertex_ao ARRAY;     \
    layout(location = VARYING_DRAW) flat DIR uint PREFIX##draw ARRAY;

#endif
