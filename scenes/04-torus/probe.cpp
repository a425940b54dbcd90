// Lab 04's probe: what the grader asks of the lab's code (see grader/probe/probe.hpp).
//
// Case kinds (params "tori": a list of [M, N]; "grid": the (s, t) samples per side):
//   surface   L04.T1, L04.T2: positions and partial derivatives over a grid of (s, t) that
//             includes the seam (s, t = 0 and 1), for every (M, N)
//   frames    L04.T3: surface_frame of the exact partials (computed here in double precision,
//             so a mistake of L04.T2 does not count again), and of random pairs of vectors
//   mesh      L04.T4, L04.T5: torus_mesh(M, N, sides, rings) through Writer::mesh: the arrays
//             "mesh.positions", ".normals", ".texcoords", ".tangents", ".indices" and, when
//             the mesh is valid, "mesh" as glTF, which the scene takes as its input "mesh"
//   render    the scene (probe::render_case); "noise_normal_map" {"seed", "size",
//             "max_tilt_deg"}: with random normals in place of the bricks' normal map
#include <algorithm>
#include <cmath>

#include "common/common.hpp"
#include "framework/error.hpp"
#include "grader/probe/draw.hpp"
#include "grader/probe/probe.hpp"
#include "lab04.hpp"

namespace {

constexpr double kPi2 = 6.283185307179586;

std::vector<glm::vec2> tori(const nlohmann::json& params) {
    std::vector<glm::vec2> out;
    for (const auto& mn : params.value("tori", nlohmann::json::array({{6.0, 2.0}})))
        out.emplace_back(mn.at(0).get<float>(), mn.at(1).get<float>());
    return out;
}

// (s, t) on a grid of n x n points from 0 to 1 inclusive, t slowest.
std::vector<glm::vec2> grid(int n) {
    std::vector<glm::vec2> out;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) out.emplace_back(float(i) / float(n - 1), float(j) / float(n - 1));
    return out;
}

// L04.T1, L04.T2: positions and partials over the grid, for every (M, N).
void surface_case(const probe::Case& c, probe::Writer& out) {
    const int n = c.params.value("grid", 17);
    std::vector<glm::vec3> positions, ds, dt;
    for (const glm::vec2 mn : tori(c.params))
        for (const glm::vec2 st : grid(n)) {
            positions.push_back(lab04::torus_position(st.x, st.y, mn.x, mn.y));
            const lab04::Partials d = lab04::torus_partials(st.x, st.y, mn.x, mn.y);
            ds.push_back(d.ds);
            dt.push_back(d.dt);
        }
    out.vec3s("positions", positions);
    out.vec3s("ds", ds);
    out.vec3s("dt", dt);
}

// L04.T3: surface_frame of the exact partials and of random pairs of vectors.
void frames_case(const probe::Case& c, probe::Writer& out) {
    const int n = c.params.value("grid", 17);
    std::vector<glm::vec3> normals;
    std::vector<glm::vec4> tangents;
    auto add = [&](glm::vec3 a, glm::vec3 b) {
        const lab04::SurfaceFrame f = lab04::surface_frame(a, b);
        normals.push_back(f.normal);
        tangents.push_back(f.tangent);
    };
    for (const glm::vec2 mn : tori(c.params))
        for (const glm::vec2 st : grid(n)) {
            const double a = kPi2 * st.x, b = kPi2 * st.y, r = mn.x + mn.y * std::cos(b);
            add(glm::vec3(kPi2 * glm::dvec3(-r * std::sin(a), r * std::cos(a), 0.0)),
                glm::vec3(kPi2 * mn.y * glm::dvec3(-std::sin(b) * std::cos(a), -std::sin(b) * std::sin(a), std::cos(b))));
        }
    // Any two independent vectors, of any lengths and not perpendicular.
    probe::Draw draw(c.params.value("seed", 1u));
    for (int k = 0; k < c.params.value("random", 100); ++k) {
        const glm::vec3 a = draw.uniform3(-20.0f, 20.0f), b = draw.uniform3(-20.0f, 20.0f);
        if (glm::length(glm::cross(a, b)) < 1e-2f * glm::length(a) * glm::length(b)) continue;
        add(a, b);
    }
    out.vec3s("normals", normals);
    out.vec4s("tangents", tangents);
}

// The triangles, judged by what does not depend on their order, on where each starts or on
// which diagonal splits a cell: each triangle is assigned to the grid cell whose corners it
// uses (vertex v is (i, j) = (v % (rings + 1), v / (rings + 1)), lab04.hpp), and a cell's
// triangles' cross products (p1 - p0) x (p2 - p0) summed, which for two triangles covering the
// cell is half the cross product of its diagonals whichever way it is split: outward when they
// are counter-clockwise seen from outside.
void write_grid_cells(const lab04::TorusParams& p, const bumplab::Mesh& m, probe::Writer& out) {
    const int cols = p.rings + 1;
    std::vector<glm::dvec3> cell(std::size_t(p.rings) * p.sides, glm::dvec3(0.0));
    std::vector<int> per_cell(cell.size(), 0);
    std::size_t triangles = 0, stray = 0;
    for (std::size_t k = 0; k + 2 < m.indices.size(); k += 3, ++triangles) {
        const std::uint32_t v[3] = {m.indices[k], m.indices[k + 1], m.indices[k + 2]};
        if (v[0] >= m.positions.size() || v[1] >= m.positions.size() || v[2] >= m.positions.size() ||
            v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
            ++stray;
            continue;
        }
        int i0 = 1 << 30, j0 = 1 << 30, i1 = -1, j1 = -1;
        for (std::uint32_t x : v) {
            const int i = int(x) % cols, j = int(x) / cols;
            i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j), j1 = std::max(j1, j);
        }
        if (i1 - i0 > 1 || j1 - j0 > 1 || i0 >= p.rings || j0 >= p.sides) {
            ++stray;
            continue;
        }
        const glm::dvec3 p0(m.positions[v[0]]), p1(m.positions[v[1]]), p2(m.positions[v[2]]);
        cell[std::size_t(j0) * p.rings + i0] += glm::cross(p1 - p0, p2 - p0);
        ++per_cell[std::size_t(j0) * p.rings + i0];
    }
    std::vector<glm::vec3> cell_normals;
    std::size_t not_two = 0;
    for (std::size_t c = 0; c < cell.size(); ++c) {
        cell_normals.push_back(glm::vec3(cell[c]));
        not_two += per_cell[c] != 2;
    }
    out.vec3s("cell_normals", cell_normals);
    // The triangle count, the triangles that are no grid cell's, the cells not covered by
    // exactly two triangles.
    out.floats("triangles", {float(triangles), float(stray), float(not_two)}, 3);
}

// L04.T4, L04.T5: torus_mesh's mesh, and its triangles by grid cell.
void mesh_case(const probe::Case& c, probe::Writer& out) {
    lab04::TorusParams p;
    p.M = c.params.value("M", p.M);
    p.N = c.params.value("N", p.N);
    p.sides = c.params.value("sides", p.sides);
    p.rings = c.params.value("rings", p.rings);
    bumplab::Mesh m = lab04::torus_mesh(p);
    // turn_tangents_deg: each tangent turned about its normal (w kept): a render input
    // whose frames differ from the surface's own, so that a shader must use the ones it is
    // given, not frames it derives.
    if (const double deg = c.params.value("turn_tangents_deg", 0.0); deg != 0.0 && m.normals.size() == m.tangents.size()) {
        const float a = glm::radians(float(deg));
        for (std::size_t v = 0; v < m.tangents.size(); ++v) {
            const glm::vec3 n = m.normals[v], t = glm::vec3(m.tangents[v]);
            m.tangents[v] = glm::vec4(std::cos(a) * t + std::sin(a) * glm::cross(n, t), m.tangents[v].w);
        }
    }
    out.mesh("mesh", m);
    write_grid_cells(p, m, out);
}

// The scene; with "noise_normal_map", random normals in place of the bricks' normal map.
void render_with_noise_map(const probe::Case& c, probe::Writer& out) {
    // "noise_normal_map": {"seed", "size", "max_tilt_deg"}: the render uses a normal map of
    // random normals (scenes/common) in place of the bricks', written beside the outputs.
    if (!c.params.contains("noise_normal_map")) return probe::render_case(c, out);
    const nlohmann::json& noise = c.params.at("noise_normal_map");
    probe::Case with_map = c;
    with_map.inputs["normal_map"] = out.dir() + "/given-normal-map.png";
    bumplab::write_png(with_map.inputs["normal_map"],
                       common::noise_normal_map_image(noise.value("seed", 1u), noise.value("size", 64),
                                                      noise.value("max_tilt_deg", 75.0f)));
    probe::render_case(with_map, out);
}

}  // namespace

void lab_probe(const probe::Case& c, probe::Writer& out) {
    if (c.kind == "surface") return surface_case(c, out);
    if (c.kind == "frames") return frames_case(c, out);
    if (c.kind == "mesh") return mesh_case(c, out);
    if (c.kind == "render") return render_with_noise_map(c, out);
    throw bumplab::Error("lab 04 probe: unknown case kind '" + c.kind + "'");
}
