// Lab 05: Lengyel's method, per-vertex tangents for any triangle mesh.
// A correct variant: everything in double precision, rounded to float at the end.
#include <cmath>

#include <glm/glm.hpp>

#include "lab05.hpp"

namespace lab05 {

TriangleTangents triangle_tangents(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec2 uv0,
                                   glm::vec2 uv1, glm::vec2 uv2) {
    TriangleTangents result;
    const glm::dvec3 q1 = glm::dvec3(p1) - glm::dvec3(p0), q2 = glm::dvec3(p2) - glm::dvec3(p0);
    const double s1 = double(uv1.x) - uv0.x, t1 = double(uv1.y) - uv0.y;
    const double s2 = double(uv2.x) - uv0.x, t2 = double(uv2.y) - uv0.y;
    const double det = s1 * t2 - s2 * t1;
    const double area = glm::length(glm::cross(q1, q2));
    if (!std::isfinite(det) || !std::isfinite(area) || std::abs(float(det)) == 0.0f || !(area > 0.0)) return result;
    const double r = 1.0 / det;
    const glm::dvec3 sdir = (t2 * q1 - t1 * q2) * r, tdir = (s1 * q2 - s2 * q1) * r;
    result.sdir = glm::vec3(sdir);
    result.tdir = glm::vec3(tdir);
    result.valid = std::isfinite(result.sdir.x + result.sdir.y + result.sdir.z + result.tdir.x + result.tdir.y + result.tdir.z);
    if (!result.valid) result = TriangleTangents{};
    return result;
}

Accumulated accumulate(const bumplab::Mesh& mesh) {
    std::vector<glm::dvec3> t1(mesh.positions.size(), glm::dvec3(0.0)), t2(mesh.positions.size(), glm::dvec3(0.0));
    for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
        const std::uint32_t a = mesh.indices[k], b = mesh.indices[k + 1], c = mesh.indices[k + 2];
        const TriangleTangents tt = triangle_tangents(mesh.positions[a], mesh.positions[b], mesh.positions[c],
                                                      mesh.texcoords[a], mesh.texcoords[b], mesh.texcoords[c]);
        if (!tt.valid) continue;
        for (std::uint32_t v : {a, b, c}) {
            t1[v] += glm::dvec3(tt.sdir);
            t2[v] += glm::dvec3(tt.tdir);
        }
    }
    Accumulated acc;
    for (std::size_t i = 0; i < t1.size(); ++i) {
        acc.tan1.push_back(glm::vec3(t1[i]));
        acc.tan2.push_back(glm::vec3(t2[i]));
    }
    return acc;
}

glm::vec4 vertex_tangent(glm::vec3 nf, glm::vec3 tf, glm::vec3 bf) {
    glm::dvec3 n(nf), t(tf), b(bf);
    const double nl = glm::length(n);
    n = nl > 0 && std::isfinite(nl) ? n / nl : glm::dvec3(0, 0, 1);
    const glm::dvec3 ortho = t - n * glm::dot(n, t);
    const double len = glm::length(ortho);
    if (!(len > 1e-6 * glm::length(t)) || !std::isfinite(len)) {
        const glm::dvec3 axis = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
        return glm::vec4(glm::vec3(glm::normalize(axis - n * glm::dot(n, axis))), 1.0f);
    }
    const glm::dvec3 T = ortho / len;
    return glm::vec4(glm::vec3(T), glm::dot(glm::cross(n, T), b) < 0.0 ? -1.0f : 1.0f);
}

}  // namespace lab05
