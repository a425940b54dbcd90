// Lab 05: Lengyel's method, per-vertex tangents for any triangle mesh.
// A correct variant: the 2x2 inverse as a glm::mat2, the triangles visited last to first,
// another fallback (n crossed with the axis least aligned with it).
#include <cmath>

#include <glm/glm.hpp>

#include "lab05.hpp"

namespace lab05 {

TriangleTangents triangle_tangents(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec2 uv0,
                                   glm::vec2 uv1, glm::vec2 uv2) {
    TriangleTangents out;
    const glm::vec3 e1 = p1 - p0, e2 = p2 - p0;
    const glm::mat2 uv(uv1 - uv0, uv2 - uv0);  // columns (s1, t1), (s2, t2)
    const float det = glm::determinant(uv);
    const float area = glm::length(glm::cross(e1, e2));
    if (!std::isfinite(det) || det == 0.0f || !std::isfinite(area) || area <= 0.0f) return out;
    // [Q1 Q2] = [T B] * uv, so [T B] = [Q1 Q2] * inverse(uv).
    const glm::mat2 inv = glm::inverse(uv);
    out.sdir = e1 * inv[0][0] + e2 * inv[0][1];
    out.tdir = e1 * inv[1][0] + e2 * inv[1][1];
    const glm::vec3 all = out.sdir + out.tdir;
    out.valid = std::isfinite(all.x) && std::isfinite(all.y) && std::isfinite(all.z);
    if (!out.valid) out = TriangleTangents{};
    return out;
}

Accumulated accumulate(const bumplab::Mesh& mesh) {
    Accumulated acc;
    acc.tan1.assign(mesh.positions.size(), glm::vec3(0.0f));
    acc.tan2.assign(mesh.positions.size(), glm::vec3(0.0f));
    for (std::size_t k = mesh.indices.size() / 3; k-- > 0;) {
        const std::uint32_t* i = &mesh.indices[3 * k];
        const TriangleTangents tt = triangle_tangents(mesh.positions[i[0]], mesh.positions[i[1]], mesh.positions[i[2]],
                                                      mesh.texcoords[i[0]], mesh.texcoords[i[1]], mesh.texcoords[i[2]]);
        if (!tt.valid) continue;
        for (int c = 2; c >= 0; --c) {
            acc.tan1[i[c]] += tt.sdir;
            acc.tan2[i[c]] += tt.tdir;
        }
    }
    return acc;
}

glm::vec4 vertex_tangent(glm::vec3 n, glm::vec3 t, glm::vec3 b) {
    n = glm::normalize(n);
    const glm::vec3 ortho = t - glm::dot(t, n) * n;
    const float len = glm::length(ortho);
    if (!std::isfinite(len) || len <= 1e-6f * glm::length(t)) {
        const glm::vec3 a = glm::abs(n);
        const glm::vec3 axis = a.x <= a.y && a.x <= a.z ? glm::vec3(1, 0, 0) : a.y <= a.z ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
        return glm::vec4(glm::normalize(glm::cross(n, axis)), 1.0f);
    }
    const glm::vec3 T = glm::normalize(ortho);
    const float w = glm::dot(glm::cross(n, T), b) >= 0.0f ? 1.0f : -1.0f;
    return glm::vec4(T, w);
}

}  // namespace lab05
