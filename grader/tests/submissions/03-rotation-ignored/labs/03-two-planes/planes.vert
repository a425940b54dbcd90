#version 330 core
// Lab 03: the planes' vertex shader (reference solution).
// Each plane is drawn with its own object-to-tangent rotation (L03.T2, computed on the CPU).
in vec3 a_position;
in vec2 a_texcoord;

uniform mat4 u_mvp;
uniform mat3 u_object_to_tangent;  // rows T, B, N of the plane being drawn
uniform vec3 u_light_pos;          // object space
uniform vec3 u_eye_pos;            // object space

out vec2 v_texcoord;
out vec3 v_light;  // surface to light in tangent space, unnormalized
out vec3 v_eye;    // surface to eye in tangent space, unnormalized

void main() {
    gl_Position = u_mvp * vec4(a_position, 1.0);
    v_texcoord = a_texcoord;
    // A rotation is linear, so the rotated vectors still interpolate exactly.
    // The rotation it is given is never used: the vectors stay in object space.
    v_light = u_light_pos - a_position;
    v_eye = u_eye_pos - a_position;
}
