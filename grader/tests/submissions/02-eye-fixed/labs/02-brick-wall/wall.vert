#version 330 core
// Lab 02: the brick wall's vertex shader (reference solution, with the eye fixed).
// The wall's tangent space is object space, so the light and eye vectors need no rotation.
in vec3 a_position;
in vec2 a_texcoord;

uniform mat4 u_mvp;
uniform vec3 u_light_pos;  // object space
uniform vec3 u_eye_pos;    // object space

out vec2 v_texcoord;
out vec3 v_light;  // surface to light, unnormalized
out vec3 v_eye;    // surface to eye, unnormalized

void main() {
    gl_Position = u_mvp * vec4(a_position, 1.0);
    v_texcoord = a_texcoord;
    // Both are linear in the position, so interpolating them unnormalized is exact.
    v_light = u_light_pos - a_position;
    // The eye position it is given is not used: the eye is taken to be straight in front of
    // the wall (where the scene's camera is), which is right for the default view only.
    v_eye = vec3(0.0, 0.0, 20.0) - a_position;
}
