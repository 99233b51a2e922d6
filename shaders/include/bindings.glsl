// Set and binding numbers and the struct layouts shared with src/gpu_scene/layout.rs.
// The host side asserts the same sizes and offsets at compile time.
#ifndef BLINN_BINDINGS_GLSL
#define BLINN_BINDINGS_GLSL

#define SET_SCENE 0
#define BINDING_FRAME 0
#define BINDING_LIGHTS 1
#define BINDING_DRAWS 2
#define BINDING_VERTICES 3
#define BINDING_INDICES 4

#define LIGHT_POINT 0u
#define LIGHT_DIRECTIONAL 1u

// One light. For a point light `position.xyz` is its position; for a directional light it
// is the unit direction *toward* the light. `radiance.rgb` is I = colour * intensity.
struct Light {
    vec4 position;
    vec4 radiance;
    uvec4 kind; // x: LIGHT_POINT or LIGHT_DIRECTIONAL
};

// Blinn-Phong coefficients; ks_shininess.w is the exponent p.
struct Material {
    vec4 ka;
    vec4 kd;
    vec4 ks_shininess;
};

// One draw: object-to-world transform, its inverse transpose for normals, and the material.
struct Draw {
    mat4 model;
    mat4 normal_matrix;
    Material material;
};

// Vertices are pulled from a storage buffer (flat shading needs whole triangles).
struct Vertex {
    vec4 position; // xyz, w unused
    vec4 normal;   // xyz, w unused
};

struct Frame {
    mat4 view_proj;
    vec4 eye;      // xyz: camera position in world space
    vec4 ambient;  // rgb: Ia
    uvec4 counts;  // x: number of lights
};

#endif
