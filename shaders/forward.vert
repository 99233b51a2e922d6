#version 460
// variants: HAS_SHADOW_ATLAS=0,1 LIGHT_LOOPS=LIGHT_LOOPS_NONE,LIGHT_LOOPS_ONE
// Forward pass vertex shader. SHADING selects the shading frequency of the lecture notes:
//   0 flat:    one face normal per triangle, lit once at the face centre (non-indexed draw);
//   1 gouraud: lit per vertex, the light sums interpolated;
//   2 phong:   position and normal interpolated, lit per pixel in forward.frag.
// Flat and Gouraud compute the light sums here (for both faces of double-sided materials);
// the fragment shader multiplies them by the textured kd and ks.
#include "scene.glsl"

layout(constant_id = SPEC_SHADING) const uint SHADING = SHADING_PHONG;
// Debug view (DEBUG_* in interface.glsl); the barycentric view pulls whole triangles like flat.
layout(constant_id = SPEC_DEBUG) const uint DEBUG = DEBUG_NONE;
// False when no material of the scene has a texture (as in surface.glsl): no slot UVs.
layout(constant_id = SPEC_TEXTURED) const bool TEXTURED = true;

layout(location = VARYING_WORLD_POS) out vec3 out_world_pos;
layout(location = VARYING_NORMAL) out vec3 out_normal;
layout(location = VARYING_TANGENT) out vec4 out_tangent;
layout(location = VARYING_UV) out vec4 out_uv;
layout(location = VARYING_COLOR) out vec4 out_color;
layout(location = VARYING_DIFFUSE_FRONT) out vec3 out_diffuse_front;
layout(location = VARYING_SPECULAR_FRONT) out vec3 out_specular_front;
layout(location = VARYING_DIFFUSE_BACK) out vec3 out_diffuse_back;
layout(location = VARYING_SPECULAR_BACK) out vec3 out_specular_back;
layout(location = VARYING_FLAT_DIFFUSE_FRONT) flat out vec3 out_flat_diffuse_front;
layout(location = VARYING_FLAT_SPECULAR_FRONT) flat out vec3 out_flat_specular_front;
layout(location = VARYING_FLAT_DIFFUSE_BACK) flat out vec3 out_flat_diffuse_back;
layout(location = VARYING_FLAT_SPECULAR_BACK) flat out vec3 out_flat_specular_back;
layout(location = VARYING_BARYCENTRIC) out vec3 out_barycentric;
// Each texture slot's UV, transformed here (see surface.glsl): base colour and
// metallic-roughness, normal and emissive, occlusion.
layout(location = VARYING_SLOT_UV) out vec4 out_slot_uv[3];
// The vertex in the object's own coordinates, where solid textures are evaluated.
layout(location = VARYING_OBJECT_POS) out vec3 out_object_pos;
layout(location = VARYING_VERTEX_AO) out float out_vertex_ao;
layout(location = VARYING_DRAW) flat out uint out_draw;

vec3 to_world(Draw d, vec3 p) {
    return (d.model * vec4(p, 1.0)).xyz;
}

vec3 normal_to_world(Draw d, vec3 n) {
    return safe_normalize(mat3(d.normal_matrix) * n);
}

void main() {
    // Instance k of an instanced draw reads the draw constants k after the first's; the
    // fragment shader is told which (solid textures need its normal matrix).
    uint draw = push.draw_index + uint(gl_InstanceIndex);
    Draw d = draws[draw];
    out_draw = draw;
    Material m = material;
    bool two_sided = m.flags.z != 0u;
    float shininess = factor_coefficients(m).ks_shininess.w;
    LightSums none = LightSums(vec3(0.0), vec3(0.0));
    uint vertex_id;
    LightSums flat_front = none;
    LightSums flat_back = none;
    // The corner of the triangle this vertex is, for the barycentric view: (1,0,0), (0,1,0), (0,0,1).
    uint corner = uint(gl_VertexIndex) % 3u;
    out_barycentric = vec3(corner == 0u, corner == 1u, corner == 2u);
    if (SHADING == SHADING_FLAT || DEBUG == DEBUG_BARYCENTRIC) {
        // Non-indexed draw over 3 * triangles: fetch this vertex's triangle from the index buffer.
        uint first = push.first_index + (uint(gl_VertexIndex) / 3u) * 3u;
        vec3 a = vertices[int(indices[first]) + push.base_vertex].position.xyz;
        vec3 b = vertices[int(indices[first + 1u]) + push.base_vertex].position.xyz;
        vec3 c = vertices[int(indices[first + 2u]) + push.base_vertex].position.xyz;
        vertex_id = uint(int(indices[push.first_index + uint(gl_VertexIndex)]) + push.base_vertex);
        // The normal matrix maps the object-space face normal to the world-space normal of
        // the front face, mirrored transforms included (their front faces are clockwise).
        vec3 face_n = normal_to_world(d, cross(b - a, c - a));
        vec3 face_center = to_world(d, (a + b + c) / 3.0);
        flat_front = light_sums(face_center, face_n, shininess);
        flat_back = two_sided ? light_sums(face_center, -face_n, shininess) : none;
    } else {
        vertex_id = uint(gl_VertexIndex);
    }
    out_flat_diffuse_front = flat_front.diffuse;
    out_flat_specular_front = flat_front.specular;
    out_flat_diffuse_back = flat_back.diffuse;
    out_flat_specular_back = flat_back.specular;

    Vertex vtx = vertices[vertex_id];
    vec3 world = to_world(d, vtx.position.xyz);
    vec3 n = normal_to_world(d, vtx.normal.xyz);
    out_world_pos = world;
    out_object_pos = vtx.position.xyz;
    out_vertex_ao = vtx.normal.w;
    out_normal = n;
    // A mirroring transform flips the bitangent's handedness.
    float mirror = d.info.y != 0u ? -1.0 : 1.0;
    out_tangent = vec4(safe_normalize(mat3(d.model) * vtx.tangent.xyz), vtx.tangent.w * mirror);
    out_uv = vtx.uv;
    if (TEXTURED) {
        out_slot_uv[0] = vec4(slot_uv(m.base_color_tex, vtx.uv), slot_uv(m.metal_rough_tex, vtx.uv));
        out_slot_uv[1] = vec4(slot_uv(m.normal_tex, vtx.uv), slot_uv(m.emissive_tex, vtx.uv));
        out_slot_uv[2] = vec4(slot_uv(m.occlusion_tex, vtx.uv), slot_uv(m.height_tex, vtx.uv));
    } else {
        out_slot_uv = vec4[3](vec4(0.0), vec4(0.0), vec4(0.0));
    }
    out_color = vtx.color;

    LightSums front = none;
    LightSums back = none;
    if (SHADING == SHADING_GOURAUD) {
        front = light_sums(world, n, shininess);
        back = two_sided ? light_sums(world, -n, shininess) : none;
    }
    out_diffuse_front = front.diffuse;
    out_specular_front = front.specular;
    out_diffuse_back = back.diffuse;
    out_specular_back = back.specular;
    gl_Position = frame.view_proj * vec4(world, 1.0);
}
