// generate_tangents (tangents.hpp) against lab 05's reference, lab05::compute_tangents from
// solutions/05-lengyel, on the labs' meshes, the grader's test meshes and meshes with
// degenerate triangles, for 1, 2 and 3 threads; its determinism; its spill lists and their
// rescan fallback; its errors. The comparisons with the reference are compiled where the
// solutions are (BUMPLAB_LAB_REFERENCE, tangents/CMakeLists.txt); the rest always.
#include "tangents/tangents.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "framework/build_paths.hpp"
#include "framework/error.hpp"
#include "framework/meshio.hpp"

#if BUMPLAB_LAB_REFERENCE
#include "lab04.hpp"
#include "lab05.hpp"
#include "lab06.hpp"
#include "vase.hpp"
#endif

namespace {

// Threads are forced on small meshes: one triangle per thread is enough.
bumplab::Mesh with_tangents(bumplab::Mesh mesh, unsigned threads,
                            bumplab::TangentStats* stats = nullptr) {
    bumplab::TangentOptions options;
    options.threads = threads;
    options.min_triangles_per_thread = 1;
    bumplab::TangentStats s;
    bumplab::generate_tangents(mesh, options, s);
    if (stats) *stats = s;
    CHECK(s.threads ==
          std::min<std::size_t>(threads, std::max<std::size_t>(1, mesh.triangle_count())));
    return mesh;
}

bool same_bits(const bumplab::Mesh& a, const bumplab::Mesh& b) {
    return a.tangents.size() == b.tangents.size() &&
           std::memcmp(a.tangents.data(), b.tangents.data(),
                       a.tangents.size() * sizeof(glm::vec4)) == 0;
}

// A grid with every kind of bad triangle of lab 05's L05.T5 in it: zero area (two corners at
// one point, or repeated indices), zero UV determinant (UVs on a line), a determinant so small
// that 1/det is infinite, and vertex 0 touched only by degenerate triangles; and a vertex in no
// triangle, with a normal along x (the fallback's other axis).
bumplab::Mesh degenerate_mesh() {
    bumplab::Mesh m = bumplab::make_grid({-1, -1, 0}, {2, 0, 0}, {0, 2, 0.3f}, 12, 9, {3, 2});
    m.tangents.clear();
    const std::uint32_t cols = 13;  // vertices per row
    // Cell 0's triangles (0, 1, cols + 1) and (0, cols + 1, cols): the first loses its area,
    // the second its UV extent.
    m.positions[1] = m.positions[0];
    m.texcoords[cols] = m.texcoords[0];
    m.texcoords[cols + 1] = m.texcoords[0];
    // Repeated indices; three corners whose UVs lie on a line.
    m.texcoords[22] = m.texcoords[20] + 2.0f * (m.texcoords[21] - m.texcoords[20]);
    m.indices.insert(m.indices.end(), {5, 5, 6, 20, 21, 22});
    // det = 1e-20 * 1e-19 = 1e-39, a float subnormal: 1/det overflows to infinity.
    const auto v = static_cast<std::uint32_t>(m.positions.size());
    m.positions.insert(m.positions.end(), {{3, 0, 0}, {4, 0, 0}, {3, 1, 0}});
    m.normals.insert(m.normals.end(), 3, glm::vec3(0, 0, 1));
    m.texcoords.insert(m.texcoords.end(), {{0, 0}, {1e-20f, 0}, {0, 1e-19f}});
    m.indices.insert(m.indices.end(), {v, v + 1, v + 2});
    // A vertex in no triangle at all.
    m.positions.emplace_back(9, 9, 9);
    m.normals.emplace_back(1, 0, 0);
    m.texcoords.emplace_back(0, 0);
    return m;
}

// The same mesh with its triangles in a random order: the triangle ranges of the threads then
// have nothing to do with the vertex ranges, so the spill lists fill and the rescan runs.
bumplab::Mesh shuffled(bumplab::Mesh m) {
    std::vector<std::size_t> order(m.triangle_count());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), std::mt19937(5));
    std::vector<std::uint32_t> indices;
    for (std::size_t t : order)
        indices.insert(indices.end(), m.indices.begin() + 3 * t, m.indices.begin() + 3 * t + 3);
    m.indices = indices;
    return m;
}

bumplab::Mesh torus(int rings, int sides) {
    bumplab::Mesh m;
    for (int j = 0; j <= sides; ++j)
        for (int i = 0; i <= rings; ++i) {
            const float s = float(i) / rings, t = float(j) / sides;
            const float a = 6.2831853f * s, b = 6.2831853f * t, r = 3 + std::cos(b);
            m.positions.emplace_back(r * std::cos(a), r * std::sin(a), std::sin(b));
            m.normals.emplace_back(std::cos(b) * std::cos(a), std::cos(b) * std::sin(a),
                                   std::sin(b));
            m.texcoords.emplace_back(6 * s, 2 * t);
        }
    m.indices = bumplab::grid_indices(rings, sides);
    return m;
}

}  // namespace

TEST_CASE("tangents: the same bits for the same thread count, run after run") {
    for (const bumplab::Mesh& mesh : {torus(64, 32), degenerate_mesh(), shuffled(torus(40, 20))})
        for (unsigned threads : {1u, 2u, 3u, 5u}) {
            CAPTURE(threads);
            const bumplab::Mesh a = with_tangents(mesh, threads);
            CHECK(same_bits(a, with_tangents(mesh, threads)));
            CHECK(same_bits(a, with_tangents(a, threads)));  // tangents already there: reused
        }
}

TEST_CASE("tangents: every thread count agrees with one thread within 1e-5, w identical") {
    for (const bumplab::Mesh& mesh : {torus(64, 32), degenerate_mesh(), shuffled(torus(40, 20))}) {
        const bumplab::Mesh one = with_tangents(mesh, 1);
        for (unsigned threads : {2u, 3u, 4u, 7u}) {
            CAPTURE(threads);
            const bumplab::Mesh many = with_tangents(mesh, threads);
            float worst = 0;
            int w_differ = 0;
            for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
                worst = std::max(worst, glm::length(glm::vec3(one.tangents[i] - many.tangents[i])));
                w_differ += one.tangents[i].w != many.tangents[i].w;
            }
            CHECK(worst <= 1e-5f);
            CHECK(w_differ == 0);
        }
    }
}

TEST_CASE("tangents: spill lists along the cuts, and the rescan when a list is full") {
    bumplab::TangentStats stats;
    with_tangents(torus(64, 32), 2, &stats);
    // Row after row: only the triangles of the cell rows on either side of the cut spill.
    CHECK(stats.spilled > 0);
    CHECK(stats.spilled <= 4 * 64);
    CHECK(stats.rescanned == 0);
    with_tangents(shuffled(torus(64, 32)), 3, &stats);
    CHECK(stats.rescanned > 0);
    with_tangents(torus(64, 32), 1, &stats);
    CHECK(stats.spilled + stats.rescanned == 0);
}

TEST_CASE("tangents: fewer threads than asked for on a small mesh, as many as asked on a big one") {
    bumplab::Mesh mesh = torus(64, 32);  // 4096 triangles
    bumplab::TangentOptions options;
    options.threads = 4;
    options.min_triangles_per_thread = 2000;
    bumplab::TangentStats stats;
    bumplab::generate_tangents(mesh, options, stats);
    CHECK(stats.threads == 2);
    options.min_triangles_per_thread = 1;
    bumplab::generate_tangents(mesh, options, stats);
    CHECK(stats.threads == 4);
}

TEST_CASE("tangents: no triangles: every vertex gets the fallback, unit and finite") {
    bumplab::Mesh mesh = torus(8, 4);
    mesh.indices.clear();
    const bumplab::Mesh out = with_tangents(mesh, 2);
    for (std::size_t i = 0; i < out.vertex_count(); ++i) {
        CHECK(std::abs(glm::length(glm::vec3(out.tangents[i])) - 1.0f) < 1e-6f);
        CHECK(std::abs(glm::dot(glm::vec3(out.tangents[i]), out.normals[i])) < 1e-6f);
        CHECK(out.tangents[i].w == 1.0f);
    }
}

TEST_CASE("tangents: errors name the problem: no normals, an index out of range") {
    bumplab::Mesh mesh = torus(16, 8);
    mesh.normals.pop_back();
    CHECK_THROWS_AS(with_tangents(mesh, 1), bumplab::Error);
    for (unsigned threads : {1u, 2u, 3u}) {
        bumplab::Mesh bad = torus(16, 8);
        bad.indices[bad.indices.size() / 2] = std::uint32_t(bad.vertex_count());
        CHECK_THROWS_WITH_AS(with_tangents(bad, threads), doctest::Contains("out of range"),
                             bumplab::Error);
        bumplab::TangentOptions options;
        options.threads = threads;
        options.min_triangles_per_thread = 1;
        CHECK_THROWS(bumplab::generate_tangents(bad, options));
        CHECK(bad.tangents.empty());
        bad.indices.pop_back();
        CHECK_THROWS_WITH_AS(with_tangents(bad, threads), doctest::Contains("multiple of 3"),
                             bumplab::Error);
    }
}

#if BUMPLAB_LAB_REFERENCE

namespace {

bumplab::Mesh reference(bumplab::Mesh mesh) {
    lab05::compute_tangents(mesh);
    return mesh;
}

// Float rounding: with one thread the sums are the reference's own, in its order (0 in
// practice); with more, a vertex on a cut between two threads adds its triangles in another
// order, a few ulps of a sum of unit-scale terms. 1e-5 is lab 05's tolerance for "the same
// operations in another order" (lab05_test.cpp, kEps).
void check_against_reference(const std::string& what, const bumplab::Mesh& mesh) {
    const bumplab::Mesh want = reference(mesh);
    for (unsigned threads : {1u, 2u, 3u}) {
        CAPTURE(what);
        CAPTURE(threads);
        const bumplab::Mesh got = with_tangents(mesh, threads);
        REQUIRE(got.tangents.size() == want.tangents.size());
        float worst = 0;
        int w_differ = 0;
        for (std::size_t i = 0; i < want.tangents.size(); ++i) {
            worst = std::max(worst, glm::length(glm::vec3(got.tangents[i] - want.tangents[i])));
            w_differ += got.tangents[i].w != want.tangents[i].w;
        }
        CHECK(worst <= 1e-5f);
        CHECK(w_differ == 0);
    }
}

std::string root() { return std::string(BUMPLAB_SOURCE_DIR); }

}  // namespace

TEST_CASE("tangents: equal to lab 05's reference on the labs' meshes, 1, 2 and 3 threads") {
    check_against_reference("lab 05's vase", lab05::make_vase(48, 24));
    check_against_reference("lab 05's vase, fine", lab05::make_vase(300, 160));
    lab04::TorusParams params;
    params.rings = 96;
    params.sides = 48;
    check_against_reference("lab 04's torus", lab04::torus_mesh(params));
    // gluSphere's mesh has the pole vertices lab 05's fallback is for.
    check_against_reference("lab 06's gluSphere", lab06::glu_sphere(1.0, 32, 16));
    check_against_reference("lab 06's gluSphere, fine", lab06::glu_sphere(2.0, 200, 100));
    check_against_reference("a flat grid",
                            bumplab::make_grid({-7, -7, 0}, {14, 0, 0}, {0, 14, 0}, 40, 30));
    check_against_reference("a torus, triangles shuffled", shuffled(torus(64, 32)));
}

TEST_CASE("tangents: one thread gives the reference's bits (no FMA contraction)") {
    // The same operations in the same order, the last pass four vertices at a time with SSE:
    // bit for bit the reference's, unless the compiler fuses multiply-adds on one side only.
#ifndef __FP_FAST_FMAF
    for (const bumplab::Mesh& mesh :
         {lab05::make_vase(48, 24), lab06::glu_sphere(1.0, 32, 16), degenerate_mesh()})
        CHECK(same_bits(with_tangents(mesh, 1), reference(mesh)));
#endif
}

TEST_CASE("tangents: equal to lab 05's reference on meshes with degenerate triangles") {
    const bumplab::Mesh mesh = degenerate_mesh();
    check_against_reference("every kind of degenerate triangle", mesh);
    check_against_reference("the same, shuffled", shuffled(mesh));
    // The vertices only degenerate triangles touch get the fallback, here as there.
    const bumplab::Mesh got = with_tangents(mesh, 2);
    CHECK(got.tangents[0] == glm::vec4(1, 0, 0, 1));
    CHECK(got.tangents.back() == glm::vec4(0, 1, 0, 1));
}

TEST_CASE("tangents: equal to lab 05's reference on the labs' and Khronos' mesh files") {
    namespace fs = std::filesystem;
    int files = 0;
    // The labs' meshes as the solutions export them (the fixture lab_meshes,
    // cmake/ExportMeshes.cmake): the vase, tori and gluSpheres of two sizes each.
    for (const auto& entry : fs::directory_iterator(BUMPLAB_LAB_MESHES)) {
        if (entry.path().extension() != ".gltf") continue;
        check_against_reference(entry.path().stem().string(), bumplab::read_mesh(entry.path().string()));
        ++files;
    }
    CHECK(files == 5);
    for (const char* model : {"NormalTangentTest", "NormalTangentMirrorTest"}) {
        const fs::path file =
            fs::path(BUMPLAB_GLTF_ASSETS) / model / (std::string(model) + ".gltf");
        if (!fs::exists(file)) {
            MESSAGE("skipped: " << model << " is not in the shared assets");
            continue;
        }
        check_against_reference(model, bumplab::read_mesh(file.string()));
    }
}

#endif  // BUMPLAB_LAB_REFERENCE
