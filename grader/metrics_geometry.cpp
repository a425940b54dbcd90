// The metrics of tangents and meshes (grader/metrics.hpp: compare_tangents, compare_mesh).
#include "grader/metrics_util.hpp"

namespace grader::metrics_detail {

// --- tangents --------------------------------------------------------------------------------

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

// Each triangle's own Lengyel directions (sdir, tdir), in double, from the mesh the student's
// run used, listed per vertex: what a vertex's tangent is when nothing was accumulated.
std::vector<std::vector<Vec>> per_triangle_directions(const Output& positions, const Output& texcoords,
                                                      const Output& indices, bool tdir) {
    std::vector<std::vector<Vec>> around(positions.count);
    for (std::size_t t = 0; t < indices.count; ++t) {
        std::size_t v[3];
        bool in_range = true;
        for (int k = 0; k < 3; ++k) {
            const double f = indices.data[t * 3 + k];
            in_range = in_range && f >= 0 && f < double(positions.count);
            v[k] = in_range ? std::size_t(f) : 0;
        }
        if (!in_range) continue;
        const Vec p0 = vec_at(positions, v[0]), p1 = vec_at(positions, v[1]), p2 = vec_at(positions, v[2]);
        const Vec w0 = vec_at(texcoords, v[0]), w1 = vec_at(texcoords, v[1]), w2 = vec_at(texcoords, v[2]);
        Vec q1, q2;
        for (int k = 0; k < 3; ++k) q1.x[k] = p1.x[k] - p0.x[k], q2.x[k] = p2.x[k] - p0.x[k];
        const double s1 = w1.x[0] - w0.x[0], t1 = w1.x[1] - w0.x[1];
        const double s2 = w2.x[0] - w0.x[0], t2 = w2.x[1] - w0.x[1];
        const double det = s1 * t2 - s2 * t1;
        if (det == 0 || length3(cross3(q1, q2), 3) == 0) continue;
        Vec d;
        for (int k = 0; k < 3; ++k)
            d.x[k] = tdir ? (s1 * q2.x[k] - s2 * q1.x[k]) / det : (t2 * q1.x[k] - t1 * q2.x[k]) / det;
        for (std::size_t k : v) around[k].push_back(d);
    }
    return around;
}

Comparison compare_tangents(const nlohmann::json& spec, const Output& st, const Output& ref, const Output* groups,
                            const Context& ctx) {
    Comparison c;
    const std::size_t n = ref.count;
    const int comps = ref.components;
    if (comps < 3 || comps > 4) {
        c.diagnostics.push_back("rubric error: the tangents metric needs 3 or 4 components");
        return c;
    }
    const double fn = double(n);
    const double tol_deg = spec.value("angle_deg", 0.5);
    const double cos_tol = std::cos(tol_deg * M_PI / 180.0);
    const bool unit = spec.value("unit", true);
    const double unit_tol = spec.value("unit_tolerance", 1e-3);
    const double length_tol = spec.value("length_tolerance", -1.0);
    const bool handedness = comps == 4 && spec.value("handedness", true);
    const bool match = spec.value("match_reference", true);
    const double orth_tol = spec.value("orthogonal_tolerance", 1e-3);
    const std::string what = spec.value("items", std::string("vertices"));
    // The normals T must be perpendicular to: the student's own (lab 05: its input), or with
    // "normals_from": "reference" the reference's, so a wrong normal costs its own task only.
    const bool ref_normals = spec.value("normals_from", std::string("submission")) == "reference";
    const Output* s_normals = named_output(spec, "normals", ref_normals ? ctx.reference : ctx.student, n, 3);
    const Output* r_normals = named_output(spec, "normals", ctx.reference, n, 3);
    const Output* r_bitangents = named_output(spec, "bitangents", ctx.reference, n, 3);
    const Output* s_indices = ctx.student && spec.contains("indices") ? named_output(spec, "indices", ctx.student,
        ctx.student->count(spec.value("indices", "")) ? ctx.student->at(spec.value("indices", "")).count : 0, 3) : nullptr;
    const Output* s_positions = named_output(spec, "positions", ctx.student, n, 3);
    const Output* s_texcoords = named_output(spec, "texcoords", ctx.student, n, 2);
    if (spec.contains("normals") && !s_normals)
        c.metrics.push_back("(your run wrote no usable '" + spec.value("normals", "") + "': orthogonality not checked)");

    // The scale of the reference's vectors, for "zero" when the reference is zero too.
    double scale = 0;
    for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, length3(vec_at(ref, i), 3));
    const double zero_len = std::max(1e-6 * scale, 1e-12);

    std::size_t within = 0, nonfinite = 0, zero = 0, negated = 0, swapped = 0, not_unit = 0, not_orth = 0,
                w_flipped = 0, w_bad = 0, w_zero = 0, zero_wrong = 0, w_always_plus = 0, wrong_length = 0;
    double worst_deg = 0, worst_dot = 0, min_len = 1e300, max_len = 0;
    std::vector<char> ok(n, 0), wrong_dir(n, 0);
    std::size_t angles_measured = 0, dots_measured = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const float* sv = &st.data[i * comps];
        if (!all_finite(sv, comps)) {
            ++nonfinite;
            continue;
        }
        const Vec s = vec_at(st, i), r = vec_at(ref, i);
        const double len = length3(s, 3), rlen = length3(r, 3);
        if (len < zero_len) ++zero;
        // A zero tangent is a mistake only where the reference's is not zero too.
        if (len < zero_len && !(match && rlen < zero_len)) ++zero_wrong;
        bool d_ok = true;
        if (match) {
            if (rlen < zero_len) {
                d_ok = len < zero_len;
            } else {
                const double ca = cos_angle(s, r, 3);
                d_ok = ca >= cos_tol;
                if (ca > -2) worst_deg = std::max(worst_deg, std::acos(ca) * 180.0 / M_PI), ++angles_measured;
                if (ca > -2 && tol_deg < 90 && ca <= -cos_tol) ++negated;
                Vec b;
                bool have_b = false;
                if (r_bitangents) {
                    b = vec_at(*r_bitangents, i), have_b = true;
                } else if (comps == 4 && r_normals) {
                    b = cross3(vec_at(*r_normals, i), r);
                    for (int k = 0; k < 3; ++k) b.x[k] *= r.x[3] < 0 ? -1 : 1;
                    have_b = true;
                }
                // A swap is recognised within 5 degrees: the summed tdir made perpendicular to
                // n is only close to cross(n, T) w where the texture mapping is not orthogonal.
                if (!d_ok && have_b && cos_angle(s, b, 3) >= std::cos(std::max(tol_deg, 5.0) * M_PI / 180.0)) ++swapped;
            }
        }
        wrong_dir[i] = !d_ok && len >= zero_len;
        const bool unit_ok = !unit || std::abs(len - 1.0) <= unit_tol;
        if (unit && len >= zero_len) {
            min_len = std::min(min_len, len), max_len = std::max(max_len, len);
            not_unit += !unit_ok;
        }
        const bool length_ok = length_tol < 0 || std::abs(len - rlen) <= length_tol * std::max(rlen, zero_len);
        if (d_ok && !length_ok) ++wrong_length;
        bool orth_ok = true;
        if (s_normals && len >= zero_len) {
            const Vec nv = vec_at(*s_normals, i);
            const double nl = length3(nv, 3);
            if (nl > 0) {
                const double d = std::abs(dot3(s, nv)) / (len * nl);
                orth_ok = d <= orth_tol;
                worst_dot = std::max(worst_dot, d);
                ++dots_measured;
                not_orth += !orth_ok;
            }
        }
        bool w_ok = true;
        if (comps == 4) {
            const double w = s.x[3];
            const bool pm1 = std::abs(std::abs(w) - 1.0) <= 1e-3;
            w_bad += !pm1;
            w_zero += w == 0.0;
            if (!match) w_ok = pm1;  // no reference direction: only w = +-1 (the fallback's +1 below)
            else if (handedness) {
                w_ok = pm1 && (w > 0) == (r.x[3] > 0);
                if (d_ok && unit_ok && pm1 && !w_ok) {
                    ++w_flipped;
                    w_always_plus += w > 0;
                }
            }
            if (!match && spec.value("fallback_w", 0.0) != 0.0) w_ok = w_ok && w == spec.value("fallback_w", 0.0);
        }
        ok[i] = d_ok && unit_ok && length_ok && orth_ok && w_ok && len >= zero_len * (match && rlen < zero_len ? 0 : 1);
        within += ok[i];
    }
    c.fraction = n ? double(within) / n : 0;
    c.passed = c.fraction >= spec.value("pass_fraction", 1.0);
    std::string m = percent(c.fraction) + " of " + std::to_string(n) + " " + what + " right";
    if (match) m += " (within " + num(tol_deg) + " degrees of the reference" + (handedness ? ", w included" : "") + ")";
    if (unit) m += ", unit length within " + num(unit_tol);
    if (s_normals) m += ", |T.N| within " + num(orth_tol);
    // Zero vectors have no angle: a largest angle of 0 over none measured would read as perfect.
    if (match) m += angles_measured ? "; largest angle " + num(worst_deg, 4) + " degrees" : "; no angle measurable (zero vectors)";
    if (s_normals && dots_measured) m += "; largest |T.N| " + num(worst_dot, 3);
    c.metrics.push_back(m);
    if (c.passed) return c;

    const std::string N = std::to_string(n);
    if (nonfinite)
        // Raw directions (sdir, tdir, their sums) are never normalized: only the triangle can be.
        c.diagnostics.push_back(std::to_string(nonfinite) + " of " + N + " tangents are NaN or infinite: a degenerate "
                                "triangle not skipped" + (spec.value("unit", true) ? ", or a normalize() of a zero vector" : ""));
    if (zero > 0.99 * fn) {
        stub_output(c, "all tangents are zero: the stub is still in place (the TODO is not done)");
        return c;
    }
    if (zero_wrong > 0)
        // Raw directions (sdir, tdir, their sums) are no tangents yet: named as what they are.
        c.diagnostics.push_back(std::to_string(zero_wrong) + " of " + N +
                                (spec.value("unit", true) ? " tangents are zero vectors" : " directions are zero") +
                                " where the reference's are not");
    if (negated > 0.1 * fn)
        c.diagnostics.push_back("tangents are the negation of the reference on " + percent(negated / fn) + " of " + what +
                                " (" + cause(spec, "negated") + ")");
    if (swapped > 0.5 * fn)
        c.diagnostics.push_back("T and B swapped on " + percent(swapped / fn) + " of " + what +
                                ": the tangent is the reference's bitangent (sdir and tdir exchanged?)");
    if (not_orth > 0.1 * fn) {
        // Are the normals themselves the reference's? If not, they are the mistake.
        std::size_t normals_differ = 0;
        if (s_normals && r_normals && !ref_normals)
            for (std::size_t i = 0; i < n; ++i)
                normals_differ += cos_angle(vec_at(*s_normals, i), vec_at(*r_normals, i), 3) < std::cos(0.1 * M_PI / 180.0);
        if (normals_differ > 0.1 * fn)
            c.diagnostics.push_back("not orthogonal to your normals on " + percent(not_orth / fn) + " of " + what +
                                    ", and the normals differ from the reference's on " + percent(normals_differ / fn) +
                                    ": fix the normals first");
        else
            c.diagnostics.push_back("not orthogonal to N on " + percent(not_orth / fn) + " of " + what + " (largest |T.N| " +
                                    num(worst_dot, 3) + "): Gram-Schmidt missing, T = t - n (n . t)");
    }
    if (not_unit > 0.1 * fn)
        c.diagnostics.push_back("not unit length on " + percent(not_unit / fn) + " of " + what + " (lengths " +
                                num(min_len, 3) + " to " + num(max_len, 3) + "): normalize missing");
    if (wrong_length > 0.1 * fn)
        c.diagnostics.push_back("right directions but other lengths on " + percent(wrong_length / fn) + " of " + what +
                                " (" + cause(spec, "wrong_length") + ")");
    if (w_flipped > 0.05 * fn) {
        std::string d = "handedness flipped on " + percent(w_flipped / fn) + " of " + what;
        if (w_always_plus == w_flipped) d += ": w = +1 where the reference has -1 (is w computed at all?)";
        else if (w_always_plus == 0) d += ": w = -1 where the reference has +1 (the sign test reversed?)";
        c.diagnostics.push_back(d);
    }
    if (w_bad > 0.01 * fn)
        c.diagnostics.push_back(w_zero == w_bad ? "w is 0 on " + percent(w_bad / fn) + " of " + what + ": it must be +1 or -1 (the handedness)"
                                                : "w is not +1 or -1 on " + percent(w_bad / fn) + " of " + what);
    // Missing accumulation: a wrong vertex whose tangent is one of its own triangles' directions.
    if (match && s_indices && s_positions && s_texcoords) {
        const auto around = per_triangle_directions(*s_positions, *s_texcoords, *s_indices, spec.value("tdir", false));
        std::size_t wrong = 0, one_triangle = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (!wrong_dir[i] || around[i].size() < 2) continue;
            ++wrong;
            const Vec s = vec_at(st, i);
            for (Vec d : around[i]) {
                if (unit && s_normals) {  // made perpendicular to n, as the student's Gram-Schmidt would
                    const Vec nv = vec_at(*s_normals, i);
                    const double nn = dot3(nv, nv), k = nn > 0 ? dot3(d, nv) / nn : 0;
                    for (int q = 0; q < 3; ++q) d.x[q] -= k * nv.x[q];
                }
                if (cos_angle(s, d, 3) >= std::cos(0.05 * M_PI / 180.0)) {
                    ++one_triangle;
                    break;
                }
            }
        }
        // Wrong only at the corners of degenerate triangles: those were not skipped.
        std::vector<char> degenerate_corner(n, 0);
        for (std::size_t t = 0; t < s_indices->count; ++t) {
            std::size_t v[3];
            bool in_range = true;
            for (int k = 0; k < 3; ++k) {
                const double f = s_indices->data[t * 3 + k];
                in_range = in_range && f >= 0 && f < fn;
                v[k] = in_range ? std::size_t(f) : 0;
            }
            if (!in_range) continue;
            const Vec p0 = vec_at(*s_positions, v[0]), p1 = vec_at(*s_positions, v[1]), p2 = vec_at(*s_positions, v[2]);
            const Vec w0 = vec_at(*s_texcoords, v[0]), w1 = vec_at(*s_texcoords, v[1]), w2 = vec_at(*s_texcoords, v[2]);
            Vec q1, q2;
            for (int k = 0; k < 3; ++k) q1.x[k] = p1.x[k] - p0.x[k], q2.x[k] = p2.x[k] - p0.x[k];
            const double det = (w1.x[0] - w0.x[0]) * (w2.x[1] - w0.x[1]) - (w2.x[0] - w0.x[0]) * (w1.x[1] - w0.x[1]);
            if (det == 0 || length3(cross3(q1, q2), 3) == 0)
                for (std::size_t k : v) degenerate_corner[k] = 1;
        }
        std::size_t bad = 0, bad_at_degenerate = 0, corners = 0;
        for (std::size_t i = 0; i < n; ++i) {
            corners += degenerate_corner[i];
            if (ok[i]) continue;
            ++bad;
            bad_at_degenerate += degenerate_corner[i];
        }
        if (corners > 0 && bad > 0 && bad_at_degenerate > 0.9 * bad)
            c.diagnostics.push_back("wrong only at corners of degenerate triangles (no area or no UV determinant): " +
                                    std::to_string(bad_at_degenerate) + " of their " + std::to_string(corners) +
                                    " vertices; such a triangle must be skipped (valid = false), or its NaN or infinite "
                                    "direction spoils its neighbours' sums");
        if (wrong > 0.02 * fn && one_triangle > 0.8 * wrong)
            c.diagnostics.push_back("constant across each triangle: per-vertex accumulation missing (on " +
                                    percent(double(one_triangle) / fn) + " of " + what +
                                    " the tangent is one adjacent triangle's own direction, not the sum of all of them)");
    }
    if (groups && groups->count == n && groups->components == 1) {
        const auto names = spec.value("group_names", std::vector<std::string>{});
        std::map<int, std::vector<std::size_t>> members;
        for (std::size_t i = 0; i < n; ++i) members[int(groups->data[i])].push_back(i);
        for (const auto& [g, items] : members) {
            std::size_t good = 0, bad_values = 0;
            for (std::size_t i : items) {
                good += ok[i];
                bad_values += !all_finite(&st.data[i * comps], comps) || length3(vec_at(st, i), 3) < zero_len;
            }
            const std::string gname = g >= 0 && g < int(names.size()) ? names[g] : "group " + std::to_string(g);
            c.group_results.emplace_back(gname, good >= spec.value("pass_fraction", 1.0) * double(items.size()));
            if (good >= 0.99 * items.size()) continue;
            std::string d = gname + ": " + percent(double(good) / items.size()) + " of " +
                            std::to_string(items.size()) + " right";
            if (bad_values) d += ", " + std::to_string(bad_values) + " NaN, infinite or zero";
            c.metrics.push_back(d);  // where (which group): a measurement, not a cause
        }
    }
    return c;
}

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

Comparison compare_mesh(const nlohmann::json& spec, const Context& ctx) {
    Comparison c;
    const std::string prefix = spec.value("mesh", "");
    const MeshView s = mesh_view(ctx.student, prefix), r = mesh_view(ctx.reference, prefix);
    if (!r.positions || !r.indices) {
        c.diagnostics.push_back("rubric error: the reference wrote no mesh '" + prefix + "'");
        return c;
    }
    const auto checks = spec.value("check", std::vector<std::string>{"counts", "positions", "normals", "texcoords", "triangles"});
    auto wants = [&](const char* part) { return std::find(checks.begin(), checks.end(), part) != checks.end(); };
    const double pass = spec.value("pass_fraction", 1.0);
    // GLU's arguments as the reference took them: [radius, slices, stacks, error].
    int slices = 0, stacks = 0;
    if (ctx.reference && spec.contains("args") && ctx.reference->count(spec.value("args", ""))) {
        const Output& a = ctx.reference->at(spec.value("args", ""));
        if (a.data.size() >= 3) slices = int(a.data[1]), stacks = int(a.data[2]);
    }
    const std::size_t n = r.positions->count;
    if (!s.positions || s.positions->count != n) {
        const std::size_t got = s.positions ? s.positions->count : 0;
        if (slices > 0 && got == std::size_t(slices) * (stacks + 1))
            c.diagnostics.push_back("seam vertices missing: " + std::to_string(got) + " vertices, slices (stacks + 1); GLU "
                                    "copies the seam column i = 0 as i = slices: (slices + 1)(stacks + 1) = " +
                                    std::to_string(n));
        else
            c.diagnostics.push_back("the mesh has " + std::to_string(got) + " vertices, the reference " + std::to_string(n));
        c.metrics.push_back("vertex count " + std::to_string(got) + ", expected " + std::to_string(n));
        return c;
    }
    std::vector<double> fractions;
    bool passed = true;
    auto part = [&](double f) {
        fractions.push_back(f);
        passed = passed && f >= pass;
    };
    const double fn = double(n);
    double size = 0;
    for (std::size_t i = 0; i < n; ++i) size = std::max(size, length3(vec_at(*r.positions, i), 3));
    // Positions, and which axes they are on.
    if (wants("positions")) {
        const double tol = spec.value("position_tolerance", 1e-5) * std::max(size, 1e-6);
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
        part(good / fn);
        c.metrics.push_back("positions: " + percent(good / fn) + " of " + std::to_string(n) + " within " + num(tol) +
                            "; largest difference " + num(worst, 4));
        if (nonfinite) c.diagnostics.push_back(std::to_string(nonfinite) + " positions are NaN or infinite");
        std::size_t zero = 0;
        for (float v : s.positions->data) zero += v == 0.0f;
        if (zero == s.positions->data.size() && size > 0)
            stub_output(c, "all positions are zero: the stub is still in place (the TODO is not done)");
        if (good < pass * fn) {
            Transform best{};
            double best_f = 0;
            for (const Transform& t : signed_permutations()) {
                if (t.identity()) continue;
                std::size_t k = 0;
                for (std::size_t i = 0; i < n; ++i) {
                    const Vec a = vec_at(*s.positions, i), b = vec_at(*r.positions, i);
                    double d = 0;
                    for (int q = 0; q < 3; ++q) d = std::max(d, std::abs(a.x[q] - t.sign[q] * b.x[t.axis[q]]));
                    k += d <= tol;
                }
                if (k / fn > best_f) best_f = k / fn, best = t;
            }
            if (best_f > 0.9) {
                int pole_axis = 2;
                for (int q = 0; q < 3; ++q)
                    if (best.axis[q] == 2) pole_axis = q;
                const std::string axis_name(1, "xyz"[pole_axis]);
                if (pole_axis != 2)
                    c.diagnostics.push_back("poles on the " + axis_name + " axis instead of z: your positions are the "
                                            "reference's as " + best.name() + " (GLU: (r sin rho sin theta, r sin rho cos theta, r cos rho))");
                else
                    c.diagnostics.push_back("the positions are the reference's as " + best.name() +
                                            " on " + percent(best_f) + ": theta starts or turns the wrong way");
            }
        }
    }
    if (wants("normals")) {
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
        part(good / fn);
        c.metrics.push_back("normals: " + percent(good / fn) + " within " + num(spec.value("angle_deg", 0.01)) +
                            " degrees and unit length");
        if (missing) c.diagnostics.push_back("no normals, or not one per vertex");
        if (inward > 0.9 * fn) c.diagnostics.push_back("the normals point inwards (GLU_INSIDE's), GLU_OUTSIDE's point out");
        if (not_unit > 0.1 * fn) c.diagnostics.push_back("the normals are not unit length on " + percent(not_unit / fn));
    }
    if (wants("texcoords")) {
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
        part(good / fn);
        c.metrics.push_back("texture coordinates: " + percent(good / fn) + " within " + num(tol) + " (s " +
                            percent(s_ok / fn) + ", t " + percent(t_ok / fn) + ")");
        if (missing) c.diagnostics.push_back("no texture coordinates, or not one per vertex");
        if (s_ok < 0.9 * fn && s_flip > 0.9 * fn)
            c.diagnostics.push_back("texture s runs the wrong way: yours is 1 - the reference's (GLU: s = 1 - i / slices)");
        if (t_ok < 0.9 * fn && t_flip > 0.9 * fn)
            c.diagnostics.push_back("sphere texture t runs the wrong way: yours is 1 - the reference's (GLU: t = 1 - j / "
                                    "stacks, 1 at the north pole)");
    }
    if (wants("triangles")) {
        std::set<Tri> ref_tris;
        for (std::size_t t = 0; t < r.indices->count; ++t) {
            const float* v = &r.indices->data[t * 3];
            ref_tris.insert(canonical((long long)v[0], (long long)v[1], (long long)v[2]));
        }
        std::size_t same = 0, reversed = 0, seam = 0, degenerate = 0, out_of_range = 0;
        const std::size_t sn = s.indices ? s.indices->count : 0;
        std::set<Tri> matched;
        for (std::size_t t = 0; t < sn; ++t) {
            const float* v = &s.indices->data[t * 3];
            long long a[3];
            bool in_range = true;
            for (int k = 0; k < 3; ++k) {
                in_range = in_range && std::isfinite(v[k]) && v[k] >= 0 && v[k] < fn;
                a[k] = in_range ? (long long)v[k] : 0;
            }
            if (!in_range) {
                ++out_of_range;
                continue;
            }
            const Tri key = canonical(a[0], a[1], a[2]);
            if (ref_tris.count(key)) {
                same += matched.insert(key).second;
                continue;
            }
            if (ref_tris.count(canonical(a[0], a[2], a[1]))) {
                ++reversed;
                continue;
            }
            // Wrapped to column 0 instead of the seam copy, column `slices`?
            if (slices > 0) {
                long long b[3];
                for (int k = 0; k < 3; ++k) b[k] = a[k] % (slices + 1) == 0 ? a[k] + slices : a[k];
                const bool uses_zero = b[0] != a[0] || b[1] != a[1] || b[2] != a[2];
                if (uses_zero && ref_tris.count(canonical(b[0], b[1], b[2]))) {
                    ++seam;
                    continue;
                }
            }
            auto same_point = [&](long long p, long long q) {
                const Vec x = vec_at(*r.positions, std::size_t(p)), y = vec_at(*r.positions, std::size_t(q));
                return x.x[0] == y.x[0] && x.x[1] == y.x[1] && x.x[2] == y.x[2];
            };
            degenerate += same_point(a[0], a[1]) || same_point(a[1], a[2]) || same_point(a[0], a[2]);
        }
        const double denom = double(std::max(ref_tris.size(), sn));
        const double f = denom > 0 ? same / denom : 1.0;
        part(f);
        c.metrics.push_back("triangles: " + std::to_string(same) + " of the reference's " + std::to_string(ref_tris.size()) +
                            " found among your " + std::to_string(sn) + " (same corners, same winding)");
        if (sn == 0) stub_output(c, "no triangles: the stub is still in place (the TODO is not done)");
        if (reversed > 0.5 * sn)
            c.diagnostics.push_back("winding reversed on " + std::to_string(reversed) + " of " + std::to_string(sn) +
                                    " triangles: clockwise seen from outside, so they are culled as back faces");
        if (seam > 0)
            c.diagnostics.push_back("seam vertices missing from " + std::to_string(seam) + " triangles: they wrap to "
                                    "column i = 0 instead of the seam copy i = slices (s jumps from 1/slices to 1)");
        if (degenerate > 0)
            c.diagnostics.push_back(std::to_string(degenerate) + " degenerate triangles (two corners at the same point, "
                                    "the poles) are not left out");
        if (out_of_range) c.diagnostics.push_back(std::to_string(out_of_range) + " triangles have an index out of range");
        if (sn != ref_tris.size() && sn > 0)
            c.diagnostics.push_back(std::to_string(sn) + " triangles, the reference has " + std::to_string(ref_tris.size()));
    }
    double sum = 0;
    for (double f : fractions) sum += f;
    c.fraction = fractions.empty() ? 1.0 : sum / fractions.size();
    c.passed = passed;
    if (c.passed) c.diagnostics.clear();
    return c;
}


}  // namespace grader::metrics_detail
