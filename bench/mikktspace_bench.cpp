// MikkTSpace's cost (framework/mikktspace.hpp) on one generated mesh, beside our Lengyel
// generator (tangents/tangents.hpp) on the same mesh, and the mesh's corners written for the
// WebAssembly peer (tools/mikktspace-peer/peer.js --time), which bench/mikktspace.py times in
// the same run. Plain timings, the best of REPEATS calls (the least disturbed on a shared
// machine); one JSON object on stdout:
//   {"triangles": T, "vertices": V, "threads": N, "lengyel_1": s, "lengyel_n": s,
//    "mikk_corners_1": s, "mikk_corners_n": s, "mikk_1": s, "mikk_n": s, "added_vertices": A}
// mikk_corners is mikktspace_corner_tangents (per corner, what the peer returns too); mikk is
// generate_mikktspace (the corners, then the per-vertex tangents with the splits).
//
//   mikktspace_bench [--shape grid|torus|sphere] [--triangles T] [--repeats R] [--dump FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "framework/mikktspace.hpp"
#include "tangents/tangents.hpp"
#include "meshes.hpp"

namespace {

template <typename F>
double best_of(int repeats, F f) {
    double best = 1e30;
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
}

// peer.js's input: the corner count, then per corner the positions, normals and texcoords.
void dump(const bumplab::Mesh& m, const std::string& path) {
    const std::uint32_t n = std::uint32_t(m.indices.size());
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(&n), 4);
    std::vector<float> buf;
    buf.reserve(3 * std::size_t(n));
    for (std::uint32_t i : m.indices) buf.insert(buf.end(), {m.positions[i].x, m.positions[i].y, m.positions[i].z});
    f.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(buf.size() * 4));
    buf.clear();
    for (std::uint32_t i : m.indices) buf.insert(buf.end(), {m.normals[i].x, m.normals[i].y, m.normals[i].z});
    f.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(buf.size() * 4));
    buf.clear();
    for (std::uint32_t i : m.indices) buf.insert(buf.end(), {m.texcoords[i].x, m.texcoords[i].y});
    f.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(buf.size() * 4));
    if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
    std::string shape = "grid", out;
    std::size_t triangles = 2'000'000;
    int repeats = 3;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--shape" && i + 1 < argc) shape = argv[++i];
        else if (a == "--triangles" && i + 1 < argc) triangles = std::stoul(argv[++i]);
        else if (a == "--repeats" && i + 1 < argc) repeats = std::max(1, std::stoi(argv[++i]));
        else if (a == "--dump" && i + 1 < argc) out = argv[++i];
        else {
            std::cerr << "mikktspace_bench: unexpected argument '" << a << "'\n";
            return 2;
        }
    }
    const bumplab::Mesh mesh = bench::make_mesh(shape, triangles);
    const unsigned n = std::max(1u, std::thread::hardware_concurrency());
    auto lengyel = [&](unsigned threads) {
        return best_of(repeats, [&] {
            bumplab::Mesh m = mesh;
            bumplab::TangentOptions o;
            o.threads = threads;
            bumplab::generate_tangents(m, o);
        });
    };
    // The copies are made outside the timed part where the method does not need one.
    auto corners = [&](unsigned threads) {
        bumplab::MikkTSpaceOptions o;
        o.threads = threads;
        return best_of(repeats, [&] { (void)bumplab::mikktspace_corner_tangents(mesh, o); });
    };
    bumplab::MikkTSpaceStats stats;
    auto full = [&](unsigned threads) {
        bumplab::MikkTSpaceOptions o;
        o.threads = threads;
        double best = 1e30;
        for (int r = 0; r < repeats; ++r) {
            bumplab::Mesh m = mesh;
            const auto t0 = std::chrono::steady_clock::now();
            bumplab::generate_mikktspace(m, o, &stats);
            best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        return best;
    };
    const double l1 = lengyel(1), ln = lengyel(n), c1 = corners(1), cn = corners(n), f1 = full(1),
                 fn = full(n);
    if (!out.empty()) dump(mesh, out);
    std::printf("{\"shape\": \"%s\", \"triangles\": %zu, \"vertices\": %zu, \"threads\": %u, "
                "\"lengyel_1\": %.6f, \"lengyel_n\": %.6f, \"mikk_corners_1\": %.6f, "
                "\"mikk_corners_n\": %.6f, \"mikk_1\": %.6f, \"mikk_n\": %.6f, \"added_vertices\": %zu}\n",
                shape.c_str(), mesh.triangle_count(), mesh.vertex_count(), n, l1, ln, c1, cn, f1, fn,
                stats.added_vertices);
    return 0;
}
