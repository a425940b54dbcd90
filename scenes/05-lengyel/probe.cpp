// Lab 05's probe: what the grader asks of the lab's code (see grader/probe/probe.hpp). Every mesh and
// every triangle is made here, from the case's parameters, so both trees get the same input.
#include <cmath>

#include "framework/error.hpp"
#include "grader/probe/draw.hpp"
#include "grader/probe/probe.hpp"
#include "lab05.hpp"
#include "vase.hpp"

namespace {

constexpr float kPi = 3.14159265f;

// Two meshes as one: b's indices shifted past a's vertices.
void append(bumplab::Mesh& a, const bumplab::Mesh& b) {
    const auto base = std::uint32_t(a.positions.size());
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
    a.texcoords.insert(a.texcoords.end(), b.texcoords.begin(), b.texcoords.end());
    for (std::uint32_t i : b.indices) a.indices.push_back(base + i);
}

// A height field z = h(x, y) over [x0, x0 + w] x [-1, 1] with its exact normals and texture
// coordinates uv(x, y): smooth, curved, with triangles of many shapes.
template <class H, class UV>
bumplab::Mesh height_field(float x0, float w, int cols, int rows, H h, UV uv) {
    bumplab::Mesh m;
    for (int j = 0; j <= rows; ++j)
        for (int i = 0; i <= cols; ++i) {
            const float x = x0 + w * i / cols, y = -1.0f + 2.0f * j / rows, e = 1e-3f;
            const float hx = (h(x + e, y) - h(x - e, y)) / (2 * e), hy = (h(x, y + e) - h(x, y - e)) / (2 * e);
            m.positions.emplace_back(x, y, h(x, y));
            m.normals.push_back(glm::normalize(glm::vec3(-hx, -hy, 1.0f)));
            m.texcoords.push_back(uv(x, y));
        }
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < cols; ++i) {
            const auto at = [cols](int a, int b) { return std::uint32_t(b * (cols + 1) + a); };
            // Alternate the diagonal, so vertices see different numbers of triangles.
            if ((i + j) % 2 == 0)
                m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
            else
                m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

float bumps(float x, float y) { return 0.2f * std::sin(3.0f * x) * std::cos(2.0f * y); }

// A torus (M = 1, N = 0.4) with texture coordinates (3 s, t): exact normals, a seam each way.
bumplab::Mesh torus(int cols, int rows) {
    bumplab::Mesh m;
    for (int j = 0; j <= rows; ++j)
        for (int i = 0; i <= cols; ++i) {
            const float s = float(i) / cols, t = float(j) / rows, a = 2 * kPi * s, b = 2 * kPi * t;
            m.positions.emplace_back((1.0f + 0.4f * std::cos(b)) * std::cos(a), (1.0f + 0.4f * std::cos(b)) * std::sin(a),
                                     0.4f * std::sin(b));
            m.normals.emplace_back(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b));
            m.texcoords.emplace_back(3.0f * s, t);
        }
    m.indices = bumplab::grid_indices(cols, rows);
    return m;
}

// The mesh a case names, without tangents; `groups` labels its vertices where that helps.
bumplab::Mesh make_mesh(const nlohmann::json& p, std::vector<float>& groups) {
    const std::string shape = p.value("shape", "vase");
    bumplab::Mesh m;
    if (shape == "vase") {
        m = lab05::make_vase(p.value("slices", 48), p.value("stacks", 24));
    } else if (shape == "bumps") {  // a curved sheet, texture coordinates sheared and uneven
        m = height_field(-1.0f, 2.0f, p.value("cols", 20), p.value("rows", 14), bumps, [](float x, float y) {
            return glm::vec2(0.5f * x + 0.08f * std::sin(2.0f * y), 0.7f * y + 0.05f * x * x);
        });
    } else if (shape == "torus") {
        m = torus(p.value("cols", 32), p.value("rows", 12));
    } else if (shape == "mirrored") {
        // NormalTangentMirrorTest's idea: the right half reuses the left half's texture
        // mirrored in s, with its own vertices along the mirror line (w = -1 there).
        const auto left = [](float x, float y) { return glm::vec2(x + 1.0f, 0.5f * y + 0.5f); };
        const auto right = [](float x, float y) { return glm::vec2(1.0f - x, 0.5f * y + 0.5f); };
        m = height_field(-1.0f, 1.0f, 10, 16, bumps, left);
        groups.assign(m.positions.size(), 0.0f);
        append(m, height_field(0.0f, 1.0f, 10, 16, bumps, right));
        groups.resize(m.positions.size(), 1.0f);
    } else if (shape == "overflow") {
        // A sheet with three more triangles on vertices of their own whose sdir overflows to
        // infinity in one component each (x, y, z): Q1 = 1e20 along one axis, Q2 = 0.01 along
        // the next, (s1, t1) = (1e-19, 0), (s2, t2) = (0, 1): the determinant 1e-19, 1/det and
        // the area 1e18 are all finite and not zero (|Q1 x Q2|^2 = 1e36 stays a float), but
        // sdir = Q1 / s1 = 1e39 along Q1. No infinity may reach the sums.
        m = height_field(-1.0f, 2.0f, 8, 8, bumps, [](float x, float y) { return glm::vec2(x, y); });
        const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        for (int k = 0; k < 3; ++k) {
            const auto base = std::uint32_t(m.positions.size());
            const glm::vec3 o(0.0f, 0.0f, 3.0f + float(k));
            m.positions.insert(m.positions.end(), {o, o + 1e20f * axes[k], o + 0.01f * axes[(k + 1) % 3]});
            m.normals.insert(m.normals.end(), 3, glm::normalize(glm::cross(axes[k], axes[(k + 1) % 3])));
            m.texcoords.insert(m.texcoords.end(), {glm::vec2(0.0f), glm::vec2(1e-19f, 0.0f), glm::vec2(0.0f, 1.0f)});
            m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
        }
    } else if (shape == "degenerate") {
        // A sheet with extra triangles that fix no direction: a repeated corner (no area, no
        // UV extent) and three corners of one row (one v: no UV determinant). Every vertex
        // also lies in a good triangle, so every tangent is defined.
        m = height_field(-1.0f, 2.0f, 8, 8, bumps, [](float x, float y) { return glm::vec2(x, y); });
        for (std::uint32_t k = 0; k < 7; ++k) {
            m.indices.insert(m.indices.end(), {k * 9 + k, k * 9 + k, k * 9 + k + 1});
            m.indices.insert(m.indices.end(), {k * 9, k * 9 + 1, k * 9 + 2});
        }
    } else {
        throw bumplab::Error("lab 05 probe: unknown shape '" + shape + "'");
    }
    m.tangents.clear();
    return m;
}

// The cases' random numbers come from one generator seeded by the case's "seed" (1 when it
// has none), made afresh for each case.

// L05.T1: hand-made triangles, then random ones of any orientation.
void triangles_case(const probe::Case& c, probe::Writer& out) {
    const auto& p = c.params;
    probe::Draw draw(p.value("seed", 1u));
    struct Tri { glm::vec3 p[3]; glm::vec2 uv[3]; };
    std::vector<Tri> tris = {
        {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0}, {1, 0}, {0, 1}}},          // T = x, B = y
        {{{0, 0, 0}, {2, 0, 0}, {0, 3, 0}}, {{0, 0}, {1, 0}, {0, 1}}},          // not normalized
        {{{1, 2, 3}, {3, 2, 4}, {1, 5, 3}}, {{0.2f, 0.1f}, {0.6f, 0.3f}, {0.1f, 0.9f}}},  // sheared
        {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{1, 0}, {0, 0}, {1, 1}}},          // mirrored in s
        {{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{0, 0}, {0, 2}, {-3, 0}}},         // s along -y
    };
    for (int k = 0; k < p.value("random", 40); ++k) {
        Tri t;
        for (int q = 0; q < 3; ++q) t.p[q] = 2.0f * draw.uniform3(-1.0f, 1.0f), t.uv[q] = {draw.uniform(-1.0f, 1.0f), draw.uniform(-1.0f, 1.0f)};
        const glm::vec2 a = t.uv[1] - t.uv[0], b = t.uv[2] - t.uv[0];
        if (std::abs(a.x * b.y - b.x * a.y) < 0.05f) continue;  // keep the well-conditioned ones
        tris.push_back(t);
    }
    std::vector<glm::vec3> sdir, tdir;
    for (const Tri& t : tris) {
        const lab05::TriangleTangents r = lab05::triangle_tangents(t.p[0], t.p[1], t.p[2], t.uv[0], t.uv[1], t.uv[2]);
        sdir.push_back(r.sdir);
        tdir.push_back(r.tdir);
    }
    out.vec3s("sdir", sdir);
    out.vec3s("tdir", tdir);
}

// L05.T5: which triangles fix no direction.
void degenerate_case(probe::Writer& out) {
    const glm::vec3 a(0, 0, 0), b(1, 0, 0), d(0, 1, 0);
    const float nan = std::nanf("");
    std::vector<float> valid;
    auto add = [&](glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec2 w0, glm::vec2 w1, glm::vec2 w2) {
        valid.push_back(lab05::triangle_tangents(p0, p1, p2, w0, w1, w2).valid ? 1.0f : 0.0f);
    };
    add(a, b, d, {0, 0}, {1, 0}, {0, 1});                    // good
    add(a, b, d, {0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f});  // one texel
    add(a, b, d, {0, 0}, {1, 1}, {2, 2});                    // UV on a line
    add(a, b, 2.0f * b, {0, 0}, {1, 0}, {0, 1});             // positions on a line
    add(a, a, a, {0, 0}, {1, 0}, {0, 1});                    // one point
    add(a, b, d, {0, 0}, {1, 0}, {nan, 1});                  // a NaN texture coordinate
    add(a, b, d, {0, 0}, {1e-30f, 0}, {0, 1e-30f});          // det underflows to 0
    // A tdir that overflows while sdir does not: no infinity may reach the sums (lab05.hpp),
    // in float or in double (whose tdir, 1e39, is infinite as a float too). A determinant
    // or an area that overflows, or 1 / det that does, is infinite in float only: a double
    // precision solution (allowed) finds a direction there (tools/coverage/exceptions.json).
    add(a, b, 1e9f * d, {0, 0}, {1e30f, 0}, {0, 1e-30f});    // det 1, tdir 1e39: infinite
    add(a, b, d, {0.1f, 0.2f}, {0.4f, 0.1f}, {0.3f, 0.8f});  // good
    out.floats("valid", valid, 1);
}

// L05.T2: the per-vertex sums on a mesh.
void accumulate_case(const probe::Case& c, probe::Writer& out) {
    const auto& p = c.params;
    std::vector<float> groups;
    const bumplab::Mesh m = make_mesh(p, groups);
    const lab05::Accumulated acc = lab05::accumulate(m);
    out.mesh("mesh", m);
    out.vec3s("tan1", acc.tan1);
    out.vec3s("tan2", acc.tan2);
}

// L05.T3, T4: one vertex's tangent from (n, t, b).
void vertex_case(const probe::Case& c, probe::Writer& out) {
    const auto& p = c.params;
    probe::Draw draw(p.value("seed", 1u));
    std::vector<glm::vec3> normals;
    std::vector<glm::vec4> tangents;
    // "normal_length": [lo, hi]: n handed in with a random length in that range (the
    // handout: normalize n first); "zero_b_every": k: every k-th b is zero, so the dot of
    // the handedness rule is 0 and w must be +1 (w = dot(...) < 0 ? -1 : 1).
    const bool scale_n = p.contains("normal_length");
    const float n_lo = scale_n ? p.at("normal_length").at(0).get<float>() : 1.0f;
    const float n_hi = scale_n ? p.at("normal_length").at(1).get<float>() : 1.0f;
    const int zero_b_every = p.value("zero_b_every", 0);
    for (int k = 0; k < p.value("count", 200); ++k) {
        glm::vec3 n = draw.direction();
        // t well away from n (its perpendicular part at least a fifth of it), any length.
        glm::vec3 t;
        do t = draw.direction();
        while (glm::length(glm::cross(t, n)) < 0.2f);
        t *= draw.uniform(0.2f, 5.0f);
        glm::vec3 b = draw.direction();
        b *= draw.uniform(0.2f, 5.0f);
        if (scale_n) n *= draw.uniform(n_lo, n_hi);
        if (zero_b_every > 0 && k % zero_b_every == 0) b = glm::vec3(0.0f);
        normals.push_back(n);
        tangents.push_back(lab05::vertex_tangent(n, t, b));
    }
    out.vec3s("normals", normals);
    out.vec4s("tangents", tangents);
}

// L05.T5: t zero or parallel to n.
void fallback_case(const probe::Case& c, probe::Writer& out) {
    const auto& p = c.params;
    probe::Draw draw(p.value("seed", 1u));
    std::vector<glm::vec3> normals;
    std::vector<glm::vec4> tangents;
    const std::vector<glm::vec3> axes = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
    // "normals": the case's own normals (normalized here) in place of the axes and random
    // ones: normals between the axes, where a fallback axis of (1, 1, 0) or (1, 0, 1)
    // would be parallel to n.
    std::vector<glm::vec3> given;
    for (const auto& v : p.value("normals", nlohmann::json::array()))
        given.push_back(glm::normalize(glm::vec3(v.at(0).get<float>(), v.at(1).get<float>(), v.at(2).get<float>())));
    const int count = given.empty() ? 36 : int(given.size()) * 3;
    for (int k = 0; k < count; ++k) {
        const glm::vec3 n = !given.empty() ? given[std::size_t(k / 3)] : k < 6 ? axes[k] : draw.direction();
        const glm::vec3 t = k % 3 == 0 ? glm::vec3(0.0f) : n * (k % 3 == 1 ? 2.5f : -0.01f);
        normals.push_back(n);
        tangents.push_back(lab05::vertex_tangent(n, t, draw.direction()));
    }
    out.vec3s("normals", normals);
    out.vec4s("tangents", tangents);
}

// Whole meshes through the given compute_tangents.
void mesh_case(const probe::Case& c, probe::Writer& out) {
    const auto& p = c.params;
    std::vector<float> groups;
    bumplab::Mesh m = make_mesh(p, groups);
    lab05::compute_tangents(m);
    out.mesh("mesh", m);
    if (!groups.empty()) out.floats("mesh.groups", groups, 1);
}

}  // namespace

void lab_probe(const probe::Case& c, probe::Writer& out) {
    if (c.kind == "triangles") return triangles_case(c, out);
    if (c.kind == "degenerate") return degenerate_case(out);
    if (c.kind == "accumulate") return accumulate_case(c, out);
    if (c.kind == "vertex") return vertex_case(c, out);
    if (c.kind == "fallback") return fallback_case(c, out);
    if (c.kind == "mesh") return mesh_case(c, out);
    if (c.kind == "render") return probe::render_case(c, out);
    throw bumplab::Error("lab 05 probe: unknown case kind '" + c.kind + "'");
}
