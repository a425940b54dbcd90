// Tangents at scale: Lengyel's per-vertex tangents for meshes of millions of triangles, on
// several threads, with the same results as lab 05's reference (solutions/05-lengyel).
//
//   bumplab::Mesh m = bumplab::read_mesh("scan.glb");
//   bumplab::TangentOptions options;
//   options.threads = 4;                              // 0 (the default): every core
//   bumplab::generate_tangents(m, options);
//   bumplab::write_gltf("scan.gltf", m);
//
// The method is the lab's (docs/labs/05-lengyel.md): each triangle's sdir and tdir from the 2x2
// inverse of its texture-coordinate differences, summed at its three vertices; then per vertex
// Gram-Schmidt against the normal and the handedness w = sign(dot(cross(n, T), b)). The rules
// are the reference's too: a triangle whose UV determinant or area is zero or not finite (or
// whose sdir or tdir is not finite) adds nothing; a vertex left without a usable sum gets the x
// axis made perpendicular to its normal (the y axis when |n.x| > 0.9) and w = +1.
//
// Memory: the output (mesh.tangents, 16 bytes a vertex) and one accumulator per vertex (12
// bytes): T is summed in the output's xyz, B in the accumulator. Nothing is copied per thread.
//
// Threads. The triangles are cut into one contiguous range per thread, and the vertices into
// one contiguous range per thread, starting where that thread's first triangle starts. A
// thread adds to the vertices it owns; a triangle that also touches another thread's vertices
// is recorded in a spill list, which the owner goes through once every thread is done. The list is
// kept in the w slots of the thread's own output vertices, unused until the last pass, so it costs
// no memory; when it is full (an index buffer whose order has little to do with the vertices'
// order) the owners rescan the rest of that thread's triangles instead. No atomics, no locks
// on the adds. A vertex's sum is in a fixed order for a given mesh and thread count, so the
// results are deterministic; with one thread the order, and so every bit, is the reference's
// (where the compiler fuses no multiply-adds: GCC's default for -std=c++17).
// With more, a vertex whose triangles belong to two threads adds them in another order (its
// own thread's first), which changes its sums by float rounding only (about 1e-7 relative).
#pragma once
#include <cstddef>

#include "framework/mesh.hpp"

namespace bumplab {

struct TangentOptions {
    // Worker threads, the calling thread included; 0: std::thread::hardware_concurrency().
    unsigned threads = 0;
    // Fewer threads are used when a thread would get fewer triangles than this (starting a
    // thread costs about as much as a few thousand triangles). Tests set 1 to force threads.
    std::size_t min_triangles_per_thread = 16384;
};

// Fills mesh.tangents (one per vertex; reused when it already has the right size). Needs
// normals and texture coordinates for every vertex and indices in range, else throws Error
// (and leaves mesh.tangents empty when an index is out of range);
// values are not re-checked for being finite (read_mesh and check_mesh do that): a non-finite
// triangle adds nothing and a non-finite normal is taken as +z, as in the reference.
void generate_tangents(Mesh& mesh, const TangentOptions& options = {});

// What generate_tangents did, for the benchmarks and tests: the threads it used, the triangles
// that went through a spill list, and those rescanned because a list was full.
struct TangentStats {
    unsigned threads = 0;
    std::size_t spilled = 0;
    std::size_t rescanned = 0;
};
void generate_tangents(Mesh& mesh, const TangentOptions& options, TangentStats& stats);

}  // namespace bumplab
