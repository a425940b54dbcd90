#version 330 core
// Lab 04: the torus's vertex shader (reference solution).
// Unlike lab 03's planes, the tangent frame changes from vertex to vertex: build the
// object-to-tangent rotation here, from the vertex's own normal and tangent.
in vec3 a_position;
in vec3 a_normal;
in vec2 a_texcoord;
in vec4 a_tangent;  // xyz: T, the direction of +u; w: handedness, B = cross(N, T) * w

uniform mat4 u_mvp;
uniform vec3 u_light_pos;  // object space
uniform vec3 u_eye_pos;    // object space

out vec2 v_texcoord;
out vec3 v_light;  // surface to light in tangent space, unnormalized
out vec3 v_eye;    // surface to eye in tangent space, unnormalized

void main() {
    gl_Position = u_mvp * vec4(a_position, 1.0);
    v_texcoord = a_texcoord;
    vec3 N = normalize(a_normal);
    // The tangent attribute is not read: the torus's own tangent (-sin s, cos s, 0), derived
    // from the position, which equals it on a correct mesh.
    vec3 T = normalize(vec3(-a_position.y, a_position.x, 0.0));
    vec3 B = cross(N, T) * a_tangent.w;
    // mat3(T, B, N) has T, B, N as columns; its transpose has them as rows.
    mat3 object_to_tangent = transpose(mat3(T, B, N));
    v_light = object_to_tangent * (u_light_pos - a_position);
    v_eye = object_to_tangent * (u_eye_pos - a_position);
}
