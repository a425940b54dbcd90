// instructor-only: its test against MikkTSpace's WebAssembly build
// generate_mikktspace (mikktspace.hpp) against real MikkTSpace: the npm package `mikktspace`
// (the reference implementation's Rust port, in WebAssembly), run under node by
// tools/mikktspace-peer/peer.js on the same unindexed corners. On the Khronos tangent models
// (where ../shared/assets/gltf has them), the labs' meshes (lab 05's vase, lab 04's torus and
// gluSphere, as the solutions export them) and generated ones (a mirror seam with shared
// vertices, a mirrored sheet like lab 05's, uneven and flipped UVs, degenerate UVs): the angle
// between our tangent and the peer's per corner (median, 99th percentile, max) and the w
// mismatches. Then the same with the angle weighting off and with the seam split off, which
// must break the thresholds on named meshes; NormalTangentMirrorTest against its own tangents;
// the vertex splits; the thread count. Without node or the package: "bumplab-skip: ...".
#include "framework/mikktspace.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "framework/build_paths.hpp"
#include "framework/error.hpp"
#include "framework/meshio.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSource = BUMPLAB_SOURCE_DIR;
const std::string kAssets = BUMPLAB_GLTF_ASSETS;
const std::string kMeshes = BUMPLAB_LAB_MESHES;  // cmake/ExportMeshes.cmake writes them
const std::string kNode = BUMPLAB_NODE;  // empty: node was not found at configure time
const std::string kPeer = kSource + "/tools/mikktspace-peer";

// Why the peer cannot run here, or "".
std::string peer_missing() {
    if (kNode.empty() || !fs::exists(kNode))
        return "node is not installed, so MikkTSpace's WebAssembly peer cannot run (apt-get install nodejs npm, then ./bumplab build)";
    if (!fs::exists(kPeer + "/node_modules/mikktspace"))
        return "the npm package mikktspace is not installed in tools/mikktspace-peer/node_modules (./bumplab build installs it with npm ci)";
    return "";
}

// A height field z = h(x, y) over [x0, x1] x [-1, 1], cols x rows cells, exact normals, the
// texture coordinates uv(x, y) and grid_indices's triangles.
template <typename UV>
bumplab::Mesh height_field(float x0, float x1, int cols, int rows, UV uv) {
    bumplab::Mesh m;
    for (int j = 0; j <= rows; ++j)
        for (int i = 0; i <= cols; ++i) {
            const float x = x0 + (x1 - x0) * i / cols, y = -1.0f + 2.0f * j / rows;
            const float z = 0.3f * std::sin(2.0f * x) * std::cos(1.5f * y);
            const float zx = 0.6f * std::cos(2.0f * x) * std::cos(1.5f * y);
            const float zy = -0.45f * std::sin(2.0f * x) * std::sin(1.5f * y);
            m.positions.emplace_back(x, y, z);
            m.normals.push_back(glm::normalize(glm::vec3(-zx, -zy, 1.0f)));
            m.texcoords.push_back(uv(x, y));
        }
    m.indices = bumplab::grid_indices(cols, rows);
    return m;
}

// The generated meshes: each stresses one rule of the method.
std::vector<std::pair<std::string, bumplab::Mesh>> generated_meshes() {
    std::vector<std::pair<std::string, bumplab::Mesh>> out;
    // A mirror seam through shared vertices: s = |x|, so the UV area's sign flips at x = 0 and
    // the vertices on that column get one frame per side (the seam split).
    out.emplace_back("mirror seam (shared vertices)",
                     height_field(-1, 1, 16, 12, [](float x, float y) {
                         return glm::vec2(std::fabs(x) + 0.1f * y * y, 0.5f * y);
                     }));
    // NormalTangentMirrorTest's idea, as lab 05's mirrored sheet: the right half reuses the left
    // half's texture mirrored in s, with vertices of its own along the mirror line. Those have
    // the left's position, normal and (s, t), so MikkTSpace welds them: the seam split matters.
    {
        bumplab::Mesh m = height_field(-1, 0, 10, 16, [](float x, float y) { return glm::vec2(x + 1, 0.5f * y + 0.5f); });
        const bumplab::Mesh right = height_field(0, 1, 10, 16, [](float x, float y) { return glm::vec2(1 - x, 0.5f * y + 0.5f); });
        const std::uint32_t base = std::uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), right.positions.begin(), right.positions.end());
        m.normals.insert(m.normals.end(), right.normals.begin(), right.normals.end());
        m.texcoords.insert(m.texcoords.end(), right.texcoords.begin(), right.texcoords.end());
        for (const std::uint32_t i : right.indices) m.indices.push_back(base + i);
        out.emplace_back("mirrored sheet", m);
    }
    // Uneven triangles: texture coordinates jittered, some cells' UVs flipped, so faces around
    // a vertex differ in direction and angle (the angle weighting).
    {
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> u(-0.3f, 0.3f);
        bumplab::Mesh m = height_field(-1, 1, 14, 10, [](float x, float y) {
            return glm::vec2(0.8f * x + 0.2f * y * y, 0.6f * y + 0.1f * x * y);
        });
        for (glm::vec2& t : m.texcoords) t += glm::vec2(0.05f * u(rng), 0.05f * u(rng));
        // Shift columns of vertices sideways: skinny and wide triangles next to each other.
        for (std::size_t v = 0; v < m.positions.size(); ++v) m.positions[v].x += 0.04f * u(rng);
        out.emplace_back("uneven jittered UVs", m);
    }
    // Degenerate UVs: one cell's corners share a texture coordinate (zero UV area), a row of
    // cells has all its UVs on a line (zero UV determinant), a triangle repeats a position (no
    // area), one vertex is reached only by degenerate triangles.
    {
        bumplab::Mesh m = height_field(-1, 1, 10, 8, [](float x, float y) {
            return glm::vec2(0.5f * x + 0.5f, 0.5f * y + 0.5f);
        });
        const std::uint32_t cols = 11;
        m.texcoords[cols * 3 + 4] = m.texcoords[cols * 3 + 5] = m.texcoords[cols * 4 + 5] =
            m.texcoords[cols * 4 + 4];
        for (std::uint32_t i = 0; i < cols; ++i) m.texcoords[cols * 7 + i].y = m.texcoords[cols * 6 + i].y;
        m.indices.insert(m.indices.end(), {20, 20, 21});   // repeated corner
        m.positions.push_back(m.positions[30]);            // a new vertex at vertex 30's place
        m.normals.push_back(m.normals[30]);
        m.texcoords.emplace_back(0.9f, 0.1f);
        const std::uint32_t lone = std::uint32_t(m.positions.size() - 1);
        m.indices.insert(m.indices.end(), {30, lone, 31});  // no area: two corners at one place
        out.emplace_back("degenerate UVs and triangles", m);
    }
    return out;
}

// The meshes compared: Khronos models and the labs' meshes as the solutions export them (the
// fixture lab_meshes, scenes/CMakeLists.txt and cmake/ExportMeshes.cmake) where present,
// then the generated ones (a mirror seam, degenerate triangles).
std::vector<std::pair<std::string, bumplab::Mesh>> meshes() {
    std::vector<std::pair<std::string, bumplab::Mesh>> out;
    const std::pair<const char*, std::string> files[] = {
        {"NormalTangentTest", kAssets + "/NormalTangentTest/NormalTangentTest.gltf"},
        {"NormalTangentMirrorTest", kAssets + "/NormalTangentMirrorTest/NormalTangentMirrorTest.gltf"},
        {"vase", kMeshes + "/vase.gltf"},
        {"torus 48x96", kMeshes + "/torus.gltf"},
        {"gluSphere(1, 32, 16)", kMeshes + "/sphere.gltf"},
    };
    for (const auto& [name, path] : files) {
        if (!fs::exists(path)) {
            MESSAGE(path << " is absent: not compared");
            continue;
        }
        bumplab::Mesh m = bumplab::read_mesh(path);
        m.tangents.clear();
        out.emplace_back(name, m);
    }
    for (auto& g : generated_meshes()) out.push_back(std::move(g));
    return out;
}

// This process's scratch folder: ctest -j runs the test cases as processes side by side.
fs::path scratch() {
    const fs::path dir = fs::path(BUMPLAB_TEST_TMP) / "mikktspace_peer" / std::to_string(::getpid());
    fs::create_directories(dir);
    return dir;
}

// The peer's tangents for each mesh's corners, one node run for all of them.
std::vector<std::vector<glm::vec4>> peer_tangents(
    const std::vector<std::pair<std::string, bumplab::Mesh>>& list) {
    const fs::path dir = scratch();
    std::string cmd = "'" + kNode + "' '" + kPeer + "/peer.js'";
    for (std::size_t k = 0; k < list.size(); ++k) {
        const bumplab::Mesh& m = list[k].second;
        const std::uint32_t n = std::uint32_t(m.indices.size());
        std::vector<float> data;
        data.reserve(8 * n);
        for (std::uint32_t i : m.indices) data.insert(data.end(), {m.positions[i].x, m.positions[i].y, m.positions[i].z});
        for (std::uint32_t i : m.indices) data.insert(data.end(), {m.normals[i].x, m.normals[i].y, m.normals[i].z});
        for (std::uint32_t i : m.indices) data.insert(data.end(), {m.texcoords[i].x, m.texcoords[i].y});
        std::ofstream f(dir / ("in" + std::to_string(k) + ".bin"), std::ios::binary);
        f.write(reinterpret_cast<const char*>(&n), 4);
        f.write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size() * 4));
        cmd += " '" + (dir / ("in" + std::to_string(k) + ".bin")).string() + "' '" +
               (dir / ("out" + std::to_string(k) + ".bin")).string() + "'";
    }
    REQUIRE_MESSAGE(std::system(cmd.c_str()) == 0, cmd);
    std::vector<std::vector<glm::vec4>> out;
    for (std::size_t k = 0; k < list.size(); ++k) {
        std::vector<glm::vec4> t(list[k].second.indices.size());
        std::ifstream f(dir / ("out" + std::to_string(k) + ".bin"), std::ios::binary);
        f.read(reinterpret_cast<char*>(t.data()), std::streamsize(t.size() * sizeof(glm::vec4)));
        REQUIRE(f.gcount() == std::streamsize(t.size() * sizeof(glm::vec4)));
        out.push_back(std::move(t));
    }
    for (std::size_t k = 0; k < list.size(); ++k) {
        fs::remove(dir / ("in" + std::to_string(k) + ".bin"));
        fs::remove(dir / ("out" + std::to_string(k) + ".bin"));
    }
    std::error_code ec;
    fs::remove(dir, ec);  // when empty
    return out;
}

struct Agreement {
    double median_deg = 0, p99_deg = 0, max_deg = 0;
    std::size_t w_mismatches = 0;
    std::size_t zero_mismatches = 0;  // one side's xyz is zero, the other's is not
    std::size_t corners = 0;
};

double angle_deg(glm::vec3 a, glm::vec3 b) {
    const glm::dvec3 x(a), y(b);
    return glm::degrees(std::atan2(glm::length(glm::cross(x, y)), glm::dot(x, y)));
}

Agreement compare(const std::vector<glm::vec4>& ours, const std::vector<glm::vec4>& theirs) {
    Agreement a;
    a.corners = ours.size();
    std::vector<double> angles;
    for (std::size_t c = 0; c < ours.size(); ++c) {
        const glm::vec3 x(ours[c]), y(theirs[c]);
        const bool zx = glm::dot(x, x) == 0.0f, zy = glm::dot(y, y) == 0.0f;
        if (zx != zy) ++a.zero_mismatches;
        if (!zx && !zy) angles.push_back(angle_deg(x, y));
        if (ours[c].w != theirs[c].w) ++a.w_mismatches;
    }
    if (angles.empty()) return a;
    std::sort(angles.begin(), angles.end());
    a.median_deg = angles[angles.size() / 2];
    a.p99_deg = angles[std::min(angles.size() - 1, std::size_t(0.99 * angles.size()))];
    a.max_deg = angles.back();
    return a;
}

// The thresholds (issue 14's aims), for every mesh: median and 99th percentile of the angle,
// and no w or zero-tangent mismatch. What they absorb: float rounding in another order and
// another compiler (the peer is Rust compiled to WebAssembly, without fused multiply-adds;
// ours is GCC's x86-64 code, the acos from glibc). Measured (docs/performance.md): every mesh
// here within 1e-5 degrees at the 99th percentile and at most, so the thresholds leave three
// orders of magnitude; a missing rule of the method costs tenths of a degree to 180 degrees
// (the two tests below).
constexpr double kMedianDeg = 0.01, kP99Deg = 0.1;
// The largest single corner: a group whose faces point nearly opposite ways would lose digits
// to cancellation; 1 degree is far above any measured max (1e-5) and below what a wrong group
// (a seam not split: up to 180 degrees) or a missing weight (1.1 to 6.3 on these meshes) gives.
constexpr double kMaxDeg = 1.0;

bool within(const Agreement& a) {
    return a.median_deg < kMedianDeg && a.p99_deg < kP99Deg && a.max_deg < kMaxDeg &&
           a.w_mismatches == 0 && a.zero_mismatches == 0;
}

std::string describe(const std::string& name, const Agreement& a) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "%-32s %7zu corners: median %.2e, p99 %.2e, max %.2e deg, w mismatches %zu, "
                  "zero mismatches %zu",
                  name.c_str(), a.corners, a.median_deg, a.p99_deg, a.max_deg, a.w_mismatches,
                  a.zero_mismatches);
    return line;
}

// Ours with `options` against the peer on every mesh: name -> agreement.
std::map<std::string, Agreement> against_peer(const bumplab::MikkTSpaceOptions& options,
                                              bool print) {
    const auto list = meshes();
    const auto theirs = peer_tangents(list);
    std::map<std::string, Agreement> out;
    for (std::size_t k = 0; k < list.size(); ++k) {
        const Agreement a = compare(bumplab::mikktspace_corner_tangents(list[k].second, options), theirs[k]);
        if (print) std::cout << describe(list[k].first, a) << "\n";
        out[list[k].first] = a;
    }
    return out;
}

bumplab::MikkTSpaceOptions forced_threads(unsigned n) {
    bumplab::MikkTSpaceOptions o;
    o.threads = n;
    o.min_triangles_per_thread = 1;
    return o;
}

}  // namespace

TEST_CASE("mikktspace matches MikkTSpace's WebAssembly build on the Khronos models, the labs' meshes and mirrored and degenerate ones") {
    if (const std::string why = peer_missing(); !why.empty()) {
        std::cout << "bumplab-skip: " << why << "\n";
        return;
    }
    for (unsigned threads : {1u, 2u}) {
        CAPTURE(threads);
        for (const auto& [name, a] : against_peer(forced_threads(threads), threads == 1)) {
            INFO(describe(name, a));
            CHECK(within(a));
        }
    }
}

TEST_CASE("mikktspace without the angle weighting is caught: the vase, the uneven and mirror-seam meshes and NormalTangentTest break the thresholds") {
    if (const std::string why = peer_missing(); !why.empty()) {
        std::cout << "bumplab-skip: " << why << "\n";
        return;
    }
    bumplab::MikkTSpaceOptions off = forced_threads(2);
    off.angle_weighting = false;
    const auto result = against_peer(off, true);
    // Measured with it off: the vase's p99 0.51 degrees, the uneven mesh's median 0.78 and p99
    // 3.3, the shared-vertex mirror seam's median 0.011 and p99 0.28, NormalTangentTest's median
    // 0.14 and p99 3.4. (Lab 04's torus does not notice: on a regular grid of a surface of
    // revolution the faces around a vertex project to one direction, whatever their weights.)
    for (const char* name : {"vase", "uneven jittered UVs", "mirror seam (shared vertices)",
                             "NormalTangentTest"}) {
        if (!result.count(name)) continue;  // the Khronos model is absent
        INFO(describe(name, result.at(name)));
        CHECK_FALSE(within(result.at(name)));
    }
}

TEST_CASE("mikktspace without the seam split is caught: the mirror seam and a mirrored sheet like lab 05's break the thresholds") {
    if (const std::string why = peer_missing(); !why.empty()) {
        std::cout << "bumplab-skip: " << why << "\n";
        return;
    }
    bumplab::MikkTSpaceOptions off = forced_threads(2);
    off.orientation_split = false;
    const auto result = against_peer(off, true);
    // Measured with it off: both meshes' p99 about 177 degrees (the two sides' tangents, one
    // +s and one -s, summed into one frame and the w of one side), 36 and 48 w mismatches.
    // (NormalTangentMirrorTest does not notice: its mirror seams are UV seams too, so its
    // corners there are never welded into one vertex.)
    for (const char* name : {"mirror seam (shared vertices)", "mirrored sheet"}) {
        INFO(describe(name, result.at(name)));
        CHECK_FALSE(within(result.at(name)));
        CHECK(result.at(name).w_mismatches > 0);
    }
}

TEST_CASE("mikktspace on NormalTangentMirrorTest against the tangents the file ships (Blender's MikkTSpace)") {
    const std::string path = kAssets + "/NormalTangentMirrorTest/NormalTangentMirrorTest.gltf";
    if (!fs::exists(path)) {
        std::cout << "bumplab-skip: " << path << " is absent (the Khronos assets live outside the repository)\n";
        return;
    }
    const bumplab::Mesh m = bumplab::read_mesh(path);
    REQUIRE(m.tangents.size() == m.positions.size());
    std::vector<glm::vec4> shipped;
    for (std::uint32_t i : m.indices) shipped.push_back(m.tangents[i]);
    const Agreement a = compare(bumplab::mikktspace_corner_tangents(m), shipped);
    std::cout << describe("NormalTangentMirrorTest vs its own TANGENT", a) << "\n";
    // Measured: median 7.0e-5, p99 1.6e-3, max 2.9e-3 degrees, no w mismatch (Lengyel's, lab
    // 05: median 0.09, up to about 10 degrees). The file's tangents were computed by Blender
    // from its mesh before export, whose positions, normals and UVs the file stores rounded
    // to floats after a transform, so they agree to that rounding, not to the peer's 1e-5
    // degrees. The thresholds are issue 14's aims (median 0.01, p99 0.1) and 0.05 degrees at
    // most, 17 times the measured max and 200 times below Lengyel's worst.
    CHECK(a.w_mismatches == 0);
    CHECK(a.median_deg < 0.01);
    CHECK(a.p99_deg < 0.1);
    CHECK(a.max_deg < 0.05);
}

TEST_CASE("mikktspace splits a vertex whose corners get two frames, and only then") {
    // Two quads side by side sharing the middle column of vertices, s = |2a - 1|: it runs
    // backwards (along -x) on the left, forwards on the right, so the middle vertices get
    // -x, w = -1 from the left and +x, w = +1 from the right, and each is split into two
    // vertices; the others are not.
    bumplab::Mesh m = bumplab::make_grid({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, 2, 1);
    m.tangents.clear();
    for (glm::vec2& t : m.texcoords) t.x = std::fabs(2.0f * t.x - 1.0f);
    bumplab::MikkTSpaceStats st;
    bumplab::generate_mikktspace(m, {}, &st);
    CHECK(st.added_vertices == 2);  // the two middle vertices, once each
    REQUIRE(m.positions.size() == 8);
    REQUIRE(m.tangents.size() == 8);
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = m.indices[3 * t + k];
            const glm::vec3 p = m.positions[v];
            // Right cells' corners: T = +x, w = +1; left ones': T = -x, w = -1 (t runs along
            // +y on both sides, so B = cross(N, T) w = +y on both).
            const bool right = (m.positions[m.indices[3 * t]].x + m.positions[m.indices[3 * t + 1]].x +
                                m.positions[m.indices[3 * t + 2]].x) > 0.0f;
            CAPTURE(p.x);
            CHECK(m.tangents[v].x == doctest::Approx(right ? 1.0f : -1.0f));
            CHECK(m.tangents[v].w == (right ? 1.0f : -1.0f));
            CHECK(glm::length(bumplab::bitangent(m, v) - glm::vec3(0, 1, 0)) < 1e-6f);
        }
}

TEST_CASE("mikktspace gives the same bits on 1, 2 and 3 threads, and unit tangents with w = +-1") {
    for (auto& [name, mesh] : meshes()) {
        CAPTURE(name);
        const auto one = bumplab::mikktspace_corner_tangents(mesh, forced_threads(1));
        for (unsigned n : {2u, 3u}) {
            bumplab::MikkTSpaceStats st;
            const auto more = bumplab::mikktspace_corner_tangents(mesh, forced_threads(n), &st);
            CHECK(st.threads == n);
            REQUIRE(more.size() == one.size());
            CHECK(std::memcmp(more.data(), one.data(), one.size() * sizeof(glm::vec4)) == 0);
        }
        bumplab::Mesh m = mesh;
        bumplab::generate_mikktspace(m);
        CHECK(bumplab::validate_mesh(m, name).empty());
        for (const glm::vec4& t : m.tangents) {
            CHECK(std::fabs(glm::length(glm::vec3(t)) - 1.0f) < 1e-5f);
            CHECK(std::fabs(t.w) == 1.0f);
        }
    }
}

TEST_CASE("mikktspace refuses a mesh without normals or texture coordinates, or with a bad index") {
    bumplab::Mesh m = bumplab::make_grid({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1, 1);
    bumplab::Mesh no_uv = m;
    no_uv.texcoords.clear();
    CHECK_THROWS_AS(bumplab::generate_mikktspace(no_uv), bumplab::Error);
    bumplab::Mesh bad = m;
    bad.indices[2] = 99;
    CHECK_THROWS_AS(bumplab::generate_mikktspace(bad), bumplab::Error);
}

TEST_CASE("mikktspace's glTF output (what tangents --method mikktspace writes: split vertices, written, read back) matches the reference per corner") {
    if (const std::string why = peer_missing(); !why.empty()) {
        std::cout << "bumplab-skip: " << why << "\n";
        return;
    }
    auto list = meshes();
    const auto theirs = peer_tangents(list);
    const fs::path dir = scratch();
    for (std::size_t k = 0; k < list.size(); ++k) {
        const std::string& name = list[k].first;
        CAPTURE(name);
        bumplab::Mesh m = list[k].second;
        bumplab::generate_mikktspace(m);
        const std::string path = (dir / ("written" + std::to_string(k) + ".gltf")).string();
        bumplab::write_gltf(path, m);
        const bumplab::Mesh back = bumplab::read_mesh(path);
        // The triangles keep their order and corners; only indices into split vertices change.
        REQUIRE(back.indices.size() == list[k].second.indices.size());
        std::vector<glm::vec4> ours;
        for (std::uint32_t i : back.indices) ours.push_back(back.tangents[i]);
        const Agreement a = compare(ours, theirs[k]);
        INFO(describe(name, a));
        CHECK(within(a));
        fs::remove(path);
    }
    std::error_code ec;
    fs::remove(dir, ec);
}
