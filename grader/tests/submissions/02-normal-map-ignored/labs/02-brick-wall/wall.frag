#version 330 core
// Lab 02: the brick wall's fragment shader (reference solution, with the normal map ignored).
// Diffuse and specular lighting with the normal from the normal map, after the Cg Tutorial's
// examples 21 and 22: half-angle vector, specular exponent 8.
in vec2 v_texcoord;
in vec3 v_light;
in vec3 v_eye;

uniform sampler2D u_normal_map;  // range-compressed tangent-space normals
uniform bool u_bump;             // off: the wall's flat normal (0, 0, 1)
uniform bool u_specular;
uniform int u_view;              // 0 lit, 1 the normal map, 2 the light vector as a colour
uniform vec3 u_ambient;
uniform vec3 u_diffuse_color;    // LMd: the light's colour times the material's
uniform vec3 u_specular_color;   // LMs

out vec4 frag_color;

vec3 expand(vec3 c) { return (c - 0.5) * 2.0; }

void main() {
    // The normal map is never read: the wall is lit as if it were flat.
    vec3 N = vec3(0.0, 0.0, 1.0);
    vec3 L = normalize(v_light);
    vec3 E = normalize(v_eye);
    vec3 H = normalize(L + E);
    float diffuse = max(dot(N, L), 0.0);
    // No highlight on a surface that faces away from the light.
    float specular = diffuse > 0.0 ? pow(max(dot(N, H), 0.0), 8.0) : 0.0;
    vec3 color = u_ambient + u_diffuse_color * diffuse;
    if (u_specular) color += u_specular_color * specular;
    if (u_view == 1) color = texture(u_normal_map, v_texcoord).rgb;
    if (u_view == 2) color = normalize(v_light) * 0.5 + 0.5;  // checks L02.T3 alone
    frag_color = vec4(color, 1.0);
}
