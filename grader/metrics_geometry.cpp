// The metric of meshes (grader/metrics.hpp: compare_mesh) and the vector helpers the tangents
// metric shares (metrics_tangents.cpp).
#include "grader/metrics_util.hpp"

namespace grader::metrics_detail {

// --- helpers (metrics_util.hpp) ---------------------------------------------------------------

// An output of one run named by a spec key, when it has `count` items of `comps` values.
const Output* named_output(const nlohmann::json& spec, const char* key, const std::map<std::string, Output>* outputs,
                           std::size_t count, int comps) {
    if (!outputs || !spec.contains(key) || !spec.at(key).is_string()) return nullptr;
    const auto it = outputs->find(spec.at(key).get<std::string>());
    if (it == outputs->end() || it->second.type != "f32" || it->second.count != count ||
        it->second.components != comps)
        return nullptr;
    return &it->second;
}

Vec vec_at(const Output& o, std::size_t i) {
    Vec v;
    for (int k = 0; k < std::min(o.components, 4); ++k) v.x[k] = o.data[i * o.components + k];
    return v;
}

Vec cross3(const Vec& a, const Vec& b) {
    Vec c;
    c.x[0] = a.x[1] * b.x[2] - a.x[2] * b.x[1];
    c.x[1] = a.x[2] * b.x[0] - a.x[0] * b.x[2];
    c.x[2] = a.x[0] * b.x[1] - a.x[1] * b.x[0];
    return c;
}

double dot3(const Vec& a, const Vec& b) { return a.x[0] * b.x[0] + a.x[1] * b.x[1] + a.x[2] * b.x[2]; }

// --- meshes ----------------------------------------------------------------------------------

struct MeshView {
    const Output *positions = nullptr, *normals = nullptr, *texcoords = nullptr, *indices = nullptr;
};

MeshView mesh_view(const std::map<std::string, Output>* outputs, const std::string& prefix) {
    MeshView v;
    if (!outputs) return v;
    auto get = [&](const std::string& name, int comps) -> const Output* {
        const auto it = outputs->find(prefix + "." + name);
        return it != outputs->end() && it->second.type == "f32" && it->second.components == comps ? &it->second : nullptr;
    };
    v.positions = get("positions", 3), v.normals = get("normals", 3), v.texcoords = get("texcoords", 2);
    v.indices = get("indices", 3);
    return v;
}

using Tri = std::array<long long, 3>;

// The triangle with its smallest index first, its orientation kept.
Tri canonical(long long a, long long b, long long c) {
    if (b < a && b < c) return {b, c, a};
    if (c < a && c < b) return {c, a, b};
    return {a, b, c};
}

// What compare_mesh's parts share: the two meshes, the vertex count, the reference's size and
// GLU's arguments as the reference took them.
struct MeshPair {
    MeshView s, r;
    std::size_t n = 0;
    double fn = 0, size = 0, pass = 1;
    int slices = 0, stacks = 0;
};

// Positions that are the reference's with the axes exchanged or negated: the poles on another
// axis, or theta starting or turning the wrong way.
void position_transform_diagnostic(const MeshPair& m, double tol, Comparison& c) {
    Transform best{};
    double best_f = 0;
    for (const Transform& t : signed_permutations()) {
        if (t.identity()) continue;
        std::size_t k = 0;
        for (std::size_t i = 0; i < m.n; ++i) {
            const Vec a = vec_at(*m.s.positions, i), b = vec_at(*m.r.positions, i);
            double d = 0;
            for (int q = 0; q < 3; ++q) d = std::max(d, std::abs(a.x[q] - t.sign[q] * b.x[t.axis[q]]));
            k += d <= tol;
        }
        if (k / m.fn > best_f) best_f = k / m.fn, best = t;
    }
    if (best_f <= 0.9) return;
    int pole_axis = 2;
    for (int q = 0; q < 3; ++q)
        if (best.axis[q] == 2) pole_axis = q;
    const std::string axis_name(1, "xyz"[pole_axis]);
    if (pole_axis != 2)
        c.diagnostics.push_back("poles on the " + axis_name + " axis instead of z: your positions are the "
                                "reference's as " + best.name() + " (GLU: (r sin rho sin theta, r sin rho cos theta, r cos rho))");
    else
        c.diagnostics.push_back("the positions are the reference's as " + best.name() + " on " + percent(best_f) +
                                ": theta starts or turns the wrong way");
}

// Positions within the tolerance, and which axes they are on when they are not.
double mesh_positions(const nlohmann::json& spec, const MeshPair& m, Comparison& c) {
    const MeshView &s = m.s, &r = m.r;
    const std::size_t n = m.n;
    const double fn = m.fn;
    const double tol = spec.value("position_tolerance", 1e-5) * std::max(m.size, 1e-6);
    std::size_t good = 0, nonfinite = 0;
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec a = vec_at(*s.positions, i), b = vec_at(*r.positions, i);
        if (!all_finite(&s.positions->data[i * 3], 3)) {
            ++nonfinite;
            continue;
        }
        double d = 0;
        for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(a.x[k] - b.x[k]));
        worst = std::max(worst, d);
        good += d <= tol;
    }
    c.metrics.push_back("positions: " + percent(good / fn) + " of " + std::to_string(n) + " within " + num(tol) +
                        "; largest difference " + num(worst, 4));
    if (nonfinite) c.diagnostics.push_back(std::to_string(nonfinite) + " positions are NaN or infinite");
    std::size_t zero = 0;
    for (float v : s.positions->data) zero += v == 0.0f;
    if (zero == s.positions->data.size() && m.size > 0)
        stub_output(c, "all positions are zero: the stub is still in place (the TODO is not done)");
    if (good < m.pass * fn) position_transform_diagnostic(m, tol, c);
    return good / fn;
}

double mesh_normals(const nlohmann::json& spec, const MeshPair& m, Comparison& c) {
    const MeshView &s = m.s, &r = m.r;
    const std::size_t n = m.n;
    const double fn = m.fn;
    const double cos_tol = std::cos(spec.value("angle_deg", 0.01) * M_PI / 180.0);
    std::size_t good = 0, inward = 0, not_unit = 0, missing = !s.normals || s.normals->count != n;
    if (!missing)
        for (std::size_t i = 0; i < n; ++i) {
            const Vec a = vec_at(*s.normals, i), b = vec_at(*r.normals, i);
            const double ca = cos_angle(a, b, 3);
            const bool unit_ok = std::abs(length3(a, 3) - 1.0) <= 1e-4;
            good += ca >= cos_tol && unit_ok && all_finite(&s.normals->data[i * 3], 3);
            inward += ca > -2 && ca <= -cos_tol;
            not_unit += ca >= cos_tol && !unit_ok;
        }
    c.metrics.push_back("normals: " + percent(good / fn) + " within " + num(spec.value("angle_deg", 0.01)) +
                        " degrees and unit length");
    if (missing) c.diagnostics.push_back("no normals, or not one per vertex");
    if (inward > 0.9 * fn) c.diagnostics.push_back("the normals point inwards (GLU_INSIDE's), GLU_OUTSIDE's point out");
    if (not_unit > 0.1 * fn) c.diagnostics.push_back("the normals are not unit length on " + percent(not_unit / fn));
    return good / fn;
}

double mesh_texcoords(const nlohmann::json& spec, const MeshPair& m, Comparison& c) {
    const MeshView &s = m.s, &r = m.r;
    const std::size_t n = m.n;
    const double fn = m.fn;
    const double tol = spec.value("texcoord_tolerance", 1e-5);
    std::size_t good = 0, s_ok = 0, t_ok = 0, s_flip = 0, t_flip = 0;
    const bool missing = !s.texcoords || s.texcoords->count != n;
    if (!missing)
        for (std::size_t i = 0; i < n; ++i) {
            const double ss = s.texcoords->data[i * 2], st = s.texcoords->data[i * 2 + 1];
            const double rs = r.texcoords->data[i * 2], rt = r.texcoords->data[i * 2 + 1];
            const bool a = std::abs(ss - rs) <= tol, b = std::abs(st - rt) <= tol;
            s_ok += a, t_ok += b, good += a && b;
            s_flip += std::abs(ss - (1 - rs)) <= tol;
            t_flip += std::abs(st - (1 - rt)) <= tol;
        }
    c.metrics.push_back("texture coordinates: " + percent(good / fn) + " within " + num(tol) + " (s " +
                        percent(s_ok / fn) + ", t " + percent(t_ok / fn) + ")");
    if (missing) c.diagnostics.push_back("no texture coordinates, or not one per vertex");
    if (s_ok < 0.9 * fn && s_flip > 0.9 * fn)
        c.diagnostics.push_back("texture s runs the wrong way: yours is 1 - the reference's (GLU: s = 1 - i / slices)");
    if (t_ok < 0.9 * fn && t_flip > 0.9 * fn)
        c.diagnostics.push_back("sphere texture t runs the wrong way: yours is 1 - the reference's (GLU: t = 1 - j / "
                                "stacks, 1 at the north pole)");
    return good / fn;
}

// The student's triangles sorted against the reference's: found, reversed, wrapped past the
// seam, degenerate, out of range.
struct TriangleCounts {
    std::size_t same = 0, reversed = 0, seam = 0, degenerate = 0, out_of_range = 0, student = 0, reference = 0;
};

TriangleCounts count_triangles(const MeshPair& m) {
    const MeshView &s = m.s, &r = m.r;
    std::set<Tri> ref_tris;
    for (std::size_t t = 0; t < r.indices->count; ++t) {
        const float* v = &r.indices->data[t * 3];
        ref_tris.insert(canonical((long long)v[0], (long long)v[1], (long long)v[2]));
    }
    TriangleCounts k;
    k.reference = ref_tris.size();
    k.student = s.indices ? s.indices->count : 0;
    std::set<Tri> matched;
    const auto same_point = [&](long long p, long long q) {
        const Vec x = vec_at(*r.positions, std::size_t(p)), y = vec_at(*r.positions, std::size_t(q));
        return x.x[0] == y.x[0] && x.x[1] == y.x[1] && x.x[2] == y.x[2];
    };
    for (std::size_t t = 0; t < k.student; ++t) {
        const float* v = &s.indices->data[t * 3];
        long long a[3];
        bool in_range = true;
        for (int q = 0; q < 3; ++q) {
            in_range = in_range && std::isfinite(v[q]) && v[q] >= 0 && v[q] < m.fn;
            a[q] = in_range ? (long long)v[q] : 0;
        }
        if (!in_range) {
            ++k.out_of_range;
            continue;
        }
        const Tri key = canonical(a[0], a[1], a[2]);
        if (ref_tris.count(key)) {
            k.same += matched.insert(key).second;
            continue;
        }
        if (ref_tris.count(canonical(a[0], a[2], a[1]))) {
            ++k.reversed;
            continue;
        }
        // Wrapped to column 0 instead of the seam copy, column `slices`?
        if (m.slices > 0) {
            long long b[3];
            for (int q = 0; q < 3; ++q) b[q] = a[q] % (m.slices + 1) == 0 ? a[q] + m.slices : a[q];
            const bool uses_zero = b[0] != a[0] || b[1] != a[1] || b[2] != a[2];
            if (uses_zero && ref_tris.count(canonical(b[0], b[1], b[2]))) {
                ++k.seam;
                continue;
            }
        }
        k.degenerate += same_point(a[0], a[1]) || same_point(a[1], a[2]) || same_point(a[0], a[2]);
    }
    return k;
}

double mesh_triangles(const MeshPair& m, Comparison& c) {
    const TriangleCounts k = count_triangles(m);
    const std::size_t sn = k.student;
    const double denom = double(std::max(k.reference, sn));
    c.metrics.push_back("triangles: " + std::to_string(k.same) + " of the reference's " + std::to_string(k.reference) +
                        " found among your " + std::to_string(sn) + " (same corners, same winding)");
    if (sn == 0) stub_output(c, "no triangles: the stub is still in place (the TODO is not done)");
    if (k.reversed > 0.5 * sn)
        c.diagnostics.push_back("winding reversed on " + std::to_string(k.reversed) + " of " + std::to_string(sn) +
                                " triangles: clockwise seen from outside, so they are culled as back faces");
    if (k.seam > 0)
        c.diagnostics.push_back("seam vertices missing from " + std::to_string(k.seam) + " triangles: they wrap to "
                                "column i = 0 instead of the seam copy i = slices (s jumps from 1/slices to 1)");
    if (k.degenerate > 0)
        c.diagnostics.push_back(std::to_string(k.degenerate) + " degenerate triangles (two corners at the same point, "
                                "the poles) are not left out");
    if (k.out_of_range) c.diagnostics.push_back(std::to_string(k.out_of_range) + " triangles have an index out of range");
    if (sn != k.reference && sn > 0)
        c.diagnostics.push_back(std::to_string(sn) + " triangles, the reference has " + std::to_string(k.reference));
    return denom > 0 ? k.same / denom : 1.0;
}

Comparison compare_mesh(const nlohmann::json& spec, const Context& ctx) {
    Comparison c;
    const std::string prefix = spec.value("mesh", "");
    MeshPair m;
    m.s = mesh_view(ctx.student, prefix), m.r = mesh_view(ctx.reference, prefix);
    if (!m.r.positions || !m.r.indices) {
        c.diagnostics.push_back("rubric error: the reference wrote no mesh '" + prefix + "'");
        return c;
    }
    const auto checks = spec.value("check", std::vector<std::string>{"counts", "positions", "normals", "texcoords", "triangles"});
    auto wants = [&](const char* part) { return std::find(checks.begin(), checks.end(), part) != checks.end(); };
    m.pass = spec.value("pass_fraction", 1.0);
    // GLU's arguments as the reference took them: [radius, slices, stacks, error].
    if (ctx.reference && spec.contains("args") && ctx.reference->count(spec.value("args", ""))) {
        const Output& a = ctx.reference->at(spec.value("args", ""));
        if (a.data.size() >= 3) m.slices = int(a.data[1]), m.stacks = int(a.data[2]);
    }
    m.n = m.r.positions->count, m.fn = double(m.n);
    if (!m.s.positions || m.s.positions->count != m.n) {
        const std::size_t got = m.s.positions ? m.s.positions->count : 0;
        if (m.slices > 0 && got == std::size_t(m.slices) * (m.stacks + 1))
            c.diagnostics.push_back("seam vertices missing: " + std::to_string(got) + " vertices, slices (stacks + 1); GLU "
                                    "copies the seam column i = 0 as i = slices: (slices + 1)(stacks + 1) = " +
                                    std::to_string(m.n));
        else
            c.diagnostics.push_back("the mesh has " + std::to_string(got) + " vertices, the reference " + std::to_string(m.n));
        c.metrics.push_back("vertex count " + std::to_string(got) + ", expected " + std::to_string(m.n));
        return c;
    }
    for (std::size_t i = 0; i < m.n; ++i) m.size = std::max(m.size, length3(vec_at(*m.r.positions, i), 3));
    std::vector<double> fractions;
    if (wants("positions")) fractions.push_back(mesh_positions(spec, m, c));
    if (wants("normals")) fractions.push_back(mesh_normals(spec, m, c));
    if (wants("texcoords")) fractions.push_back(mesh_texcoords(spec, m, c));
    if (wants("triangles")) fractions.push_back(mesh_triangles(m, c));
    bool passed = true;
    double sum = 0;
    for (double f : fractions) sum += f, passed = passed && f >= m.pass;
    c.fraction = fractions.empty() ? 1.0 : sum / fractions.size();
    c.passed = passed;
    if (c.passed) c.diagnostics.clear();
    return c;
}

}  // namespace grader::metrics_detail
