#version 330 core
// Lab 05's scene: diffuse and specular lighting with the brick normal map in tangent space
// (lab 02's lighting: half-angle vector, exponent 8), or the tangents shown as colours, or the
// angle between the lab's tangents and MikkTSpace's (scene.cpp passes it in the texcoords).
in vec2 v_texcoord;
in vec3 v_light;
in vec3 v_eye;
in vec3 v_tangent;

uniform sampler2D u_normal_map;  // range-compressed tangent-space normals
uniform bool u_bump;             // off: the interpolated vertex normal, (0, 0, 1) in tangent space
uniform bool u_show_tangents;    // colour = T * 0.5 + 0.5
uniform bool u_show_angle;       // v_texcoord = (angle in degrees, 1 where w differs)
uniform vec3 u_ambient;
uniform vec3 u_diffuse_color;
uniform vec3 u_specular_color;

out vec4 frag_color;

vec3 expand(vec3 c) { return (c - 0.5) * 2.0; }

void main() {
    if (u_show_angle) {
        // Log scale: 0.01 degrees or less black, 0.1 green, 1 yellow, 10 or more red.
        float f = clamp(log(max(v_texcoord.x, 1e-6) / 0.01) / log(1000.0), 0.0, 1.0);
        vec3 c = f < 1.0 / 3.0 ? mix(vec3(0.0), vec3(0.0, 0.8, 0.0), 3.0 * f)
               : f < 2.0 / 3.0 ? mix(vec3(0.0, 0.8, 0.0), vec3(1.0, 0.9, 0.0), 3.0 * f - 1.0)
                               : mix(vec3(1.0, 0.9, 0.0), vec3(1.0, 0.0, 0.0), 3.0 * f - 2.0);
        frag_color = vec4(mix(c, vec3(1.0), clamp(v_texcoord.y, 0.0, 1.0)), 1.0);
        return;
    }
    if (u_show_tangents) {
        frag_color = vec4(v_tangent * 0.5 + 0.5, 1.0);
        return;
    }
    vec3 N = u_bump ? normalize(expand(texture(u_normal_map, v_texcoord).rgb)) : vec3(0.0, 0.0, 1.0);
    // A zero tangent frame (unfinished tasks) gives zero vectors: light it as ambient only.
    vec3 L = length(v_light) > 0.0 ? normalize(v_light) : vec3(0.0);
    vec3 E = length(v_eye) > 0.0 ? normalize(v_eye) : vec3(0.0);
    vec3 H = length(L + E) > 0.0 ? normalize(L + E) : vec3(0.0);
    float diffuse = max(dot(N, L), 0.0);
    float specular = diffuse > 0.0 ? pow(max(dot(N, H), 0.0), 8.0) : 0.0;
    frag_color = vec4(u_ambient + u_diffuse_color * diffuse + u_specular_color * specular, 1.0);
}
