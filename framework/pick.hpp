// Picking a vertex: the ray through a window pixel against a mesh's triangles, and what the
// mesh holds at that vertex (the window's panel shows it, panel.hpp).
//
//   const glm::vec2 ndc = bumplab::pixel_to_ndc({x, y}, width, height);
//   if (auto p = bumplab::pick_vertex(mesh, projection * view * model, ndc)) {
//       bumplab::VertexFrame f = bumplab::vertex_frame(mesh, p->vertex);
//       float degrees = bumplab::angle_degrees(f.normal, reference.normal);
//   }
//
// Pure (no GL): a CPU ray test of every triangle, fine at the labs' sizes (the torus's 2,304
// triangles, the vase's few thousand; a million-triangle glTF takes some milliseconds a click).
#pragma once
#include <cstdint>
#include <optional>

#include <glm/glm.hpp>

#include "framework/mesh.hpp"

namespace bumplab {

// A window pixel (x right, y down from the top row; the pixel's centre is x + 0.5) in
// normalized device coordinates (x right, y up, both -1..1 across the viewport).
glm::vec2 pixel_to_ndc(glm::vec2 pixel, int width, int height);

// The window pixel (the inverse of pixel_to_ndc, continuous) where the object-space point p
// lands under mvp; nothing when it lies behind the eye.
std::optional<glm::vec2> project_to_pixel(const glm::mat4& mvp, glm::vec3 p, int width, int height);

struct VertexPick {
    std::uint32_t vertex;    // index into the mesh's vertex arrays
    std::uint32_t triangle;  // the triangle the ray met first
    glm::vec3 hit;           // where, in object space
};

// The ray from the near to the far plane through ndc, taken into object space by the inverse
// of mvp (projection * view * model), against every triangle, either face: the nearest
// triangle it meets and, of that triangle's corners, the one nearest the hit point.
// Nothing when it meets none (or the mesh has no triangles).
std::optional<VertexPick> pick_vertex(const Mesh& mesh, const glm::mat4& mvp, glm::vec2 ndc);

// What a mesh holds at one vertex; the bitangent is glTF's cross(N, T.xyz) * w. An array the
// mesh lacks (no tangents: a stub's mesh) leaves its has_ flag false and its value zero.
struct VertexFrame {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f};
    glm::vec4 tangent{0.0f};
    glm::vec3 bitangent{0.0f};
    glm::vec2 texcoord{0.0f};
    bool has_normal = false, has_tangent = false, has_texcoord = false;
};
VertexFrame vertex_frame(const Mesh& mesh, std::uint32_t vertex);  // vertex < positions.size()

// The angle between two directions in degrees (0..180); NaN when either has no length.
float angle_degrees(glm::vec3 a, glm::vec3 b);

}  // namespace bumplab
