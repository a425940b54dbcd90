// Lab 05: Lengyel's method, tangents for an arbitrary triangle mesh. The functions a student
// writes, declared here and defined in labs/05-lengyel/tangents.cpp (do not edit this header).
//
// For a triangle P0 P1 P2 with texture coordinates (u, v): Q1 = P1 - P0, Q2 = P2 - P0,
// (s1, t1) = uv1 - uv0, (s2, t2) = uv2 - uv0, and
//   [T; B] = 1 / (s1 t2 - s2 t1) * [[t2, -t1], [-s2, s1]] * [Q1; Q2].
// The per-triangle result is neither normalized nor smooth across the mesh, hence the
// per-vertex accumulation and orthonormalization below.
#pragma once
#include <vector>

#include <glm/glm.hpp>

#include "framework/error.hpp"
#include "framework/mesh.hpp"

namespace lab05 {

struct TriangleTangents {
    glm::vec3 sdir{0.0f};  // T: the direction of +u across the triangle (not normalized)
    glm::vec3 tdir{0.0f};  // B: the direction of +v
    bool valid = false;    // false when the UV determinant or the area is zero (or not finite)
};

// L05.T1: the slide's formula through the 2x2 inverse. L05.T5: valid = false (and nothing
// else computed) when the UV determinant s1 t2 - s2 t1 or the area |Q1 x Q2| is zero or not
// finite, three.js's rule: such a triangle fixes no direction.
TriangleTangents triangle_tangents(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec2 uv0,
                                   glm::vec2 uv1, glm::vec2 uv2);

// Per-vertex sums of the valid triangles' sdir and tdir.
struct Accumulated {
    std::vector<glm::vec3> tan1;  // sum of sdir over the triangles around each vertex
    std::vector<glm::vec3> tan2;  // sum of tdir
};

// L05.T2: every valid triangle adds its sdir and tdir to its three vertices (one entry per
// vertex, zero for a vertex no valid triangle touches).
Accumulated accumulate(const bumplab::Mesh& mesh);

// L05.T3 and L05.T4: one vertex's tangent from its normal n and its sums: Gram-Schmidt,
// T = normalize(t - n (n . t)) (L05.T3), and the handedness
// w = dot(cross(n, T), b) < 0 ? -1 : 1 (L05.T4).
// L05.T5: when t is zero or parallel to n (only degenerate triangles around the vertex), a
// fallback: any unit vector perpendicular to n, w = +1, never NaN. (The reference takes the
// x axis made perpendicular to n, or the y axis when n is close to x.)
glm::vec4 vertex_tangent(glm::vec3 n, glm::vec3 t, glm::vec3 b);

// Given: Lengyel's method on a whole mesh. Needs normals and texcoords; fills mesh.tangents.
inline void compute_tangents(bumplab::Mesh& mesh) {
    bumplab::check_mesh(mesh, "compute_tangents");
    if (mesh.normals.size() != mesh.positions.size() || mesh.texcoords.size() != mesh.positions.size())
        throw bumplab::Error("compute_tangents: the mesh needs normals and texture coordinates");
    // The tangents are computed, never taken: whatever the mesh carried (a file's TANGENT, a
    // mesh the grader hands in) is gone before the lab's functions see it.
    mesh.tangents.clear();
    const Accumulated acc = accumulate(mesh);
    if (acc.tan1.size() != mesh.positions.size() || acc.tan2.size() != mesh.positions.size())
        throw bumplab::Error("compute_tangents: accumulate must return one sum per vertex",
                             "see L05.T2 in labs/05-lengyel/tangents.cpp");
    mesh.tangents.resize(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        mesh.tangents[i] = vertex_tangent(mesh.normals[i], acc.tan1[i], acc.tan2[i]);
}

}  // namespace lab05
