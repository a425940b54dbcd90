// Lab 04: the torus by differential geometry. Handout: docs/labs/04-torus.md
// Declarations (do not edit): scenes/04-torus/lab04.hpp
#include <cmath>

#include "lab04.hpp"

namespace lab04 {

glm::vec3 torus_position(float s, float t, float M, float N) {
    const float u = kTwoPi * s, v = kTwoPi * t;
    return glm::vec3(std::cos(u), std::sin(u), 0.0f) * (M + N * std::cos(v)) + glm::vec3(0.0f, 0.0f, N * std::sin(v));
}

Partials torus_partials(float s, float t, float M, float N) {
    const float u = kTwoPi * s, v = kTwoPi * t;
    const glm::vec3 radial(std::cos(u), std::sin(u), 0.0f), around(-std::sin(u), std::cos(u), 0.0f);
    Partials d;
    d.ds = kTwoPi * (M + N * std::cos(v)) * around;
    d.dt = kTwoPi * N * (-std::sin(v) * radial + glm::vec3(0.0f, 0.0f, std::cos(v)));
    return d;
}

SurfaceFrame surface_frame(glm::vec3 dp_ds, glm::vec3 dp_dt) {
    SurfaceFrame f;
    const glm::vec3 n = glm::cross(dp_ds, dp_dt);
    f.normal = n / glm::length(n);
    f.tangent = glm::vec4(dp_ds / glm::length(dp_ds), 1.0f);
    return f;
}

// Vertices filled in by index, ring by ring (i outer); the unit normal and tangent in closed
// form, (cos 2πs cos 2πt, sin 2πs cos 2πt, sin 2πt) and (-sin 2πs, cos 2πs, 0); triangles
// emitted column by column and split along the other diagonal.
bumplab::Mesh torus_mesh(const TorusParams& p) {
    bumplab::Mesh m;
    const int count = (p.rings + 1) * (p.sides + 1);
    m.positions.resize(count);
    m.normals.resize(count);
    m.texcoords.resize(count);
    m.tangents.resize(count);
    const auto at = [&](int i, int j) { return std::uint32_t(j * (p.rings + 1) + i); };
    for (int i = 0; i <= p.rings; ++i)
        for (int j = 0; j <= p.sides; ++j) {
            const float s = float(i) / float(p.rings), t = float(j) / float(p.sides);
            const float u = kTwoPi * s, v = kTwoPi * t;
            m.positions[at(i, j)] = torus_position(s, t, p.M, p.N);
            m.normals[at(i, j)] = glm::vec3(std::cos(u) * std::cos(v), std::sin(u) * std::cos(v), std::sin(v));
            m.texcoords[at(i, j)] = glm::vec2(6.0f * s, 2.0f * t);
            m.tangents[at(i, j)] = glm::vec4(-std::sin(u), std::cos(u), 0.0f, 1.0f);
        }
    for (int i = 0; i < p.rings; ++i)
        for (int j = 0; j < p.sides; ++j)
            m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i, j + 1),
                                               at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
    return m;
}

}  // namespace lab04
