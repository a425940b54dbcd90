// instructor-only: the MikkTSpace generator, instructors' code beside the fast Lengyel one
// MikkTSpace tangents: the method glTF 2.0 names for files without TANGENT and that Blender,
// Substance and xNormal bake normal maps against, written here from Morten Mikkelsen's thesis
// ("Simulation of Wrinkled Surfaces Revisited", 2008) and the documented behaviour of his
// reference implementation, so that a normal map baked with MikkTSpace is decoded with the
// tangent frames it was encoded with. Instructors' copy only, like tangents/tangents.hpp.
//
//   bumplab::Mesh m = bumplab::read_mesh("scan.glb");
//   bumplab::generate_mikktspace(m);           // may add vertices (see "Splits" below)
//   bumplab::write_gltf("scan.gltf", m);
//
//   std::vector<glm::vec4> c = bumplab::mikktspace_corner_tangents(m);  // 3 per triangle
//
// The method, per triangle corner (lab 05's Lengyel method sums per vertex instead):
//  1. Weld: corners whose position, normal and texture coordinate are exactly equal are one
//     vertex (whatever their indices), as the reference sees an unindexed mesh.
//  2. Degenerate triangles: one whose corners repeat a position is set aside (step 6).
//  3. Per face: the directions of +s and +t across it, Lengyel's numerators
//     Os = t31 d1 - t21 d2, Ot = s21 d2 - s31 d1 (d1 = P1 - P0, d2 = P2 - P0), each normalized
//     and multiplied by the sign of the UV area (s21 t31 - t21 s31): the face's orientation.
//     A face with zero UV area or a zero Os or Ot (|x| <= FLT_MIN) is "unoriented": it joins
//     any group, takes the orientation of the first group it joins, and adds nothing.
//  4. Groups: starting at each corner not yet grouped, in triangle order, a depth-first walk
//     over the faces around that corner's vertex through their shared edges (the edge after
//     the corner first, then the one before), taking faces of the group's orientation only.
//     So a vertex where the texture is mirrored (the UV area's sign flips) gets two tangent
//     frames, one per side of the seam: the seam split.
//  5. A group's tangent: the sum over its oriented faces of the face's Os projected onto the
//     corner's normal plane and normalized, weighted by the corner's angle (between its two
//     edges, each projected onto that plane), normalized; w = +1 for a group of positive UV
//     area, else -1. (The reference also splits a group into subgroups whose tangents point
//     exactly opposite, with its default 180-degree threshold; that is not done here.)
//  6. A degenerate triangle's corner copies the frame of the first good corner (triangle
//     order) at its vertex; one with none gets T = (1, 0, 0), w = -1, as the reference.
//     A group whose faces are all unoriented (no direction to sum) gets the reference's
//     initial frame, T = (1, 0, 0), w = -1, whatever its orientation (as the WebAssembly
//     build answers; measured in mikktspace_test.cpp).
// The output is per corner: bitangent = cross(N, T.xyz) * w (glTF's convention, the lab's
// (s, t), t = 1 - glTF's v), T always of unit length.
//
// Splits: two corners of one vertex may get different frames (a mirror seam, or a vertex
// whose faces are connected through no shared edge). generate_mikktspace then appends a copy
// of the vertex (position, normal, texture coordinate) per extra frame and points those
// corners' indices at it; other vertices keep their index. A vertex no triangle uses gets
// lab 05's fallback (x made perpendicular to N, or y when |N.x| > 0.9, w = +1).
//
// Threads: the per-face directions, and the walk with its sums (most of the arithmetic) run
// on `threads` threads, the latter by ranges of vertices when the mesh has no unoriented face
// (then no group depends on another; with one, the walk is sequential, in triangle order, as
// the method's order dependence needs). The weld and the edge pairing are sequential. The
// result does not depend on the thread count (to the bit; mikktspace_test.cpp checks it).
#pragma once
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "framework/mesh.hpp"

namespace bumplab {

struct MikkTSpaceOptions {
    // Worker threads, the calling thread included; 0: std::thread::hardware_concurrency().
    unsigned threads = 0;
    // Fewer threads are used when a thread would get fewer triangles than this.
    std::size_t min_triangles_per_thread = 16384;
    // For tests only: each off removes one part of the method, to show that the comparison
    // with the reference notices. angle_weighting = false: every face weighs 1;
    // orientation_split = false: faces of either orientation share a group.
    bool angle_weighting = true;
    bool orientation_split = true;
};

struct MikkTSpaceStats {
    unsigned threads = 0;
    std::size_t welded_vertices = 0;       // distinct (position, normal, texcoord)
    std::size_t groups = 0;                // tangent frames computed
    std::size_t degenerate_triangles = 0;  // a repeated position
    std::size_t unoriented_triangles = 0;  // zero UV area or no direction (step 3)
    std::size_t added_vertices = 0;        // by generate_mikktspace's splits
};

// One tangent per corner, in the order of mesh.indices. Needs normals and texture coordinates
// for every vertex and indices in range, else throws Error.
std::vector<glm::vec4> mikktspace_corner_tangents(const Mesh& mesh,
                                                  const MikkTSpaceOptions& options = {},
                                                  MikkTSpaceStats* stats = nullptr);

// Fills mesh.tangents per vertex from the corner tangents, splitting vertices (above).
void generate_mikktspace(Mesh& mesh, const MikkTSpaceOptions& options = {},
                         MikkTSpaceStats* stats = nullptr);

}  // namespace bumplab
