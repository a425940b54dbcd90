#include "framework/pick.hpp"

#include <cmath>
#include <limits>

namespace bumplab {

glm::vec2 pixel_to_ndc(glm::vec2 pixel, int width, int height) {
    return {2.0f * (pixel.x + 0.5f) / float(width) - 1.0f, 1.0f - 2.0f * (pixel.y + 0.5f) / float(height)};
}

std::optional<glm::vec2> project_to_pixel(const glm::mat4& mvp, glm::vec3 p, int width, int height) {
    const glm::vec4 clip = mvp * glm::vec4(p, 1.0f);
    if (clip.w <= 0.0f) return std::nullopt;
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return glm::vec2((ndc.x + 1.0f) * 0.5f * float(width) - 0.5f, (1.0f - ndc.y) * 0.5f * float(height) - 0.5f);
}

std::optional<VertexPick> pick_vertex(const Mesh& mesh, const glm::mat4& mvp, glm::vec2 ndc) {
    // The ray's ends on the near and far planes (z = -1, +1 in NDC), back in object space.
    const glm::mat4 inverse = glm::inverse(mvp);
    const glm::vec4 near = inverse * glm::vec4(ndc, -1.0f, 1.0f);
    const glm::vec4 far = inverse * glm::vec4(ndc, 1.0f, 1.0f);
    const glm::vec3 origin = glm::vec3(near) / near.w;
    const glm::vec3 dir = glm::vec3(far) / far.w - origin;  // t = 0 near plane, t = 1 far plane
    float best = std::numeric_limits<float>::infinity();
    std::optional<VertexPick> pick;
    const std::size_t n = mesh.positions.size();
    for (std::size_t f = 0; f + 2 < mesh.indices.size(); f += 3) {
        const std::uint32_t i[3] = {mesh.indices[f], mesh.indices[f + 1], mesh.indices[f + 2]};
        if (i[0] >= n || i[1] >= n || i[2] >= n) continue;
        const glm::vec3 a = mesh.positions[i[0]], b = mesh.positions[i[1]], c = mesh.positions[i[2]];
        // Möller and Trumbore: solve origin + t dir = a + u (b - a) + v (c - a) by Cramer's rule.
        const glm::vec3 e1 = b - a, e2 = c - a;
        const glm::vec3 p = glm::cross(dir, e2);
        const float det = glm::dot(e1, p);
        if (std::abs(det) < 1e-12f) continue;  // the ray runs along the triangle's plane, or it has no area
        const glm::vec3 s = origin - a;
        const float u = glm::dot(s, p) / det;
        if (u < 0.0f || u > 1.0f) continue;
        const glm::vec3 q = glm::cross(s, e1);
        const float v = glm::dot(dir, q) / det;
        if (v < 0.0f || u + v > 1.0f) continue;
        const float t = glm::dot(e2, q) / det;
        if (t < 0.0f || t >= best) continue;
        best = t;
        const glm::vec3 hit = origin + t * dir;
        std::uint32_t nearest = i[0];
        for (std::uint32_t k : i)
            if (glm::distance(mesh.positions[k], hit) < glm::distance(mesh.positions[nearest], hit)) nearest = k;
        pick = VertexPick{nearest, std::uint32_t(f / 3), hit};
    }
    return pick;
}

VertexFrame vertex_frame(const Mesh& mesh, std::uint32_t vertex) {
    VertexFrame f;
    f.position = mesh.positions.at(vertex);
    if (vertex < mesh.normals.size()) {
        f.normal = mesh.normals[vertex];
        f.has_normal = true;
    }
    if (vertex < mesh.texcoords.size()) {
        f.texcoord = mesh.texcoords[vertex];
        f.has_texcoord = true;
    }
    if (vertex < mesh.tangents.size()) {
        f.tangent = mesh.tangents[vertex];
        f.has_tangent = true;
        f.bitangent = glm::cross(f.normal, glm::vec3(f.tangent)) * f.tangent.w;
    }
    return f;
}

float angle_degrees(glm::vec3 a, glm::vec3 b) {
    const float la = glm::length(a), lb = glm::length(b);
    if (!(la > 0.0f) || !(lb > 0.0f)) return std::numeric_limits<float>::quiet_NaN();
    // atan2 of |a x b| and a . b: accurate at small angles, where acos of the dot is not.
    return glm::degrees(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)));
}

}  // namespace bumplab
