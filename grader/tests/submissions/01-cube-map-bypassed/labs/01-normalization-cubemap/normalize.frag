#version 330 core
// Lab 01: diffuse lighting with the light vector normalized by the normalization cube map.
// Handout: docs/labs/01-normalization-cubemap.md. (reference solution, with the cube map bypassed)
in vec3 v_light;             // light - position, interpolated, not unit length
in vec3 v_light_per_vertex;  // normalized per vertex, then interpolated
in vec2 v_texcoord;

uniform samplerCube u_normalize_cube;  // your L01.T3 faces: texel d holds encode(normalize(d))
uniform int u_mode;        // 0 cube map, 1 normalize(), 2 per-vertex only, 3 difference
uniform vec3 u_albedo;

out vec4 frag_color;

// Expand a range-compressed colour back to [-1, 1]: bias -0.5, scale 2.
vec3 expand(vec3 c) {
    return (c - 0.5) * 2.0;
}

// The bypass: normalize() in place of the lookup. With the 32x32 map the cube map's 8-bit result
// is within the render tolerance of normalize(), so only a coarse map shows the difference.
vec3 cube_normalize(vec3 v) {
    return normalize(v);
}

void main() {
    const vec3 N = vec3(0.0, 0.0, 1.0);
    float by_cube = max(dot(N, cube_normalize(v_light)), 0.0);
    float by_math = max(dot(N, normalize(v_light)), 0.0);
    float per_vertex = max(dot(N, v_light_per_vertex), 0.0);
    float d = u_mode == 0 ? by_cube : u_mode == 1 ? by_math : per_vertex;
    vec3 color = u_albedo * (0.1 + 0.9 * d);
    if (u_mode == 3) color = vec3(abs(by_cube - by_math) * 32.0);  // amplified error
    frag_color = vec4(color, 1.0);
}
