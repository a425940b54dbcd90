// The metric of tangents (grader/metrics.hpp: compare_tangents), in its steps: the settings
// read from the spec, each item judged and counted, the measurement, the likely mistakes, the
// recognised missing accumulation and degenerate triangles, the groups.
#include "grader/metrics_util.hpp"

namespace grader::metrics_detail {

namespace {

// What the spec asks, and the other outputs it names (normals, bitangents, the mesh).
struct TangentSettings {
    std::size_t n = 0;
    int comps = 0;
    double tol_deg = 0.5, cos_tol = 1, unit_tol = 1e-3, length_tol = -1, orth_tol = 1e-3;
    bool unit = true, handedness = true, match = true, ref_normals = false;
    std::string what;
    const Output* s_normals = nullptr;
    const Output* r_normals = nullptr;
    const Output* r_bitangents = nullptr;
    const Output* s_indices = nullptr;
    const Output* s_positions = nullptr;
    const Output* s_texcoords = nullptr;
    double zero_len = 1e-12;  // "zero": relative to the scale of the reference's vectors
};

TangentSettings tangent_settings(const nlohmann::json& spec, const Output& ref, const Context& ctx) {
    TangentSettings s;
    s.n = ref.count, s.comps = ref.components;
    s.tol_deg = spec.value("angle_deg", 0.5);
    s.cos_tol = std::cos(s.tol_deg * M_PI / 180.0);
    s.unit = spec.value("unit", true);
    s.unit_tol = spec.value("unit_tolerance", 1e-3);
    s.length_tol = spec.value("length_tolerance", -1.0);
    s.handedness = s.comps == 4 && spec.value("handedness", true);
    s.match = spec.value("match_reference", true);
    s.orth_tol = spec.value("orthogonal_tolerance", 1e-3);
    s.what = spec.value("items", std::string("vertices"));
    // The normals T must be perpendicular to: the student's own (lab 05: its input), or with
    // "normals_from": "reference" the reference's, so a wrong normal costs its own task only.
    s.ref_normals = spec.value("normals_from", std::string("submission")) == "reference";
    s.s_normals = named_output(spec, "normals", s.ref_normals ? ctx.reference : ctx.student, s.n, 3);
    s.r_normals = named_output(spec, "normals", ctx.reference, s.n, 3);
    s.r_bitangents = named_output(spec, "bitangents", ctx.reference, s.n, 3);
    s.s_indices = ctx.student && spec.contains("indices") ? named_output(spec, "indices", ctx.student,
        ctx.student->count(spec.value("indices", "")) ? ctx.student->at(spec.value("indices", "")).count : 0, 3) : nullptr;
    s.s_positions = named_output(spec, "positions", ctx.student, s.n, 3);
    s.s_texcoords = named_output(spec, "texcoords", ctx.student, s.n, 2);
    double scale = 0;
    for (std::size_t i = 0; i < s.n; ++i) scale = std::max(scale, length3(vec_at(ref, i), 3));
    s.zero_len = std::max(1e-6 * scale, 1e-12);
    return s;
}

// What the items showed: how many were right, and each kind of wrong.
struct TangentCounts {
    std::size_t within = 0, nonfinite = 0, zero = 0, negated = 0, swapped = 0, not_unit = 0, not_orth = 0,
                w_flipped = 0, w_bad = 0, w_zero = 0, zero_wrong = 0, w_always_plus = 0, wrong_length = 0;
    double worst_deg = 0, worst_dot = 0, min_len = 1e300, max_len = 0;
    std::size_t angles_measured = 0, dots_measured = 0;
    std::vector<char> ok, wrong_dir;
};

// The direction of item i against the reference's (r): right, negated, or T and B swapped.
bool judge_direction(const TangentSettings& s, std::size_t i, const Vec& v, const Vec& r, double len, double rlen,
                     TangentCounts& c) {
    if (rlen < s.zero_len) return len < s.zero_len;
    const double ca = cos_angle(v, r, 3);
    const bool d_ok = ca >= s.cos_tol;
    if (ca > -2) c.worst_deg = std::max(c.worst_deg, std::acos(ca) * 180.0 / M_PI), ++c.angles_measured;
    if (ca > -2 && s.tol_deg < 90 && ca <= -s.cos_tol) ++c.negated;
    Vec b;
    bool have_b = false;
    if (s.r_bitangents) {
        b = vec_at(*s.r_bitangents, i), have_b = true;
    } else if (s.comps == 4 && s.r_normals) {
        b = cross3(vec_at(*s.r_normals, i), r);
        for (int k = 0; k < 3; ++k) b.x[k] *= r.x[3] < 0 ? -1 : 1;
        have_b = true;
    }
    // A swap is recognised within 5 degrees: the summed tdir made perpendicular to n is only
    // close to cross(n, T) w where the texture mapping is not orthogonal.
    if (!d_ok && have_b && cos_angle(v, b, 3) >= std::cos(std::max(s.tol_deg, 5.0) * M_PI / 180.0)) ++c.swapped;
    return d_ok;
}

// Whether item i's w is right (+-1, the reference's sign, or the fallback's), counting why not.
bool judge_w(const nlohmann::json& spec, const TangentSettings& s, double w, double rw, bool d_ok, bool unit_ok,
             TangentCounts& c) {
    if (s.comps != 4) return true;
    const bool pm1 = std::abs(std::abs(w) - 1.0) <= 1e-3;
    c.w_bad += !pm1;
    c.w_zero += w == 0.0;
    bool w_ok = true;
    if (!s.match) w_ok = pm1;  // no reference direction: only w = +-1 (the fallback's +1 below)
    else if (s.handedness) {
        w_ok = pm1 && (w > 0) == (rw > 0);
        if (d_ok && unit_ok && pm1 && !w_ok) {
            ++c.w_flipped;
            c.w_always_plus += w > 0;
        }
    }
    if (!s.match && spec.value("fallback_w", 0.0) != 0.0) w_ok = w_ok && w == spec.value("fallback_w", 0.0);
    return w_ok;
}

// Item i judged whole: direction, length, orthogonality to N, w.
void judge_item(const nlohmann::json& spec, const TangentSettings& s, const Output& st, const Output& ref, std::size_t i,
                TangentCounts& c) {
    if (!all_finite(&st.data[i * s.comps], s.comps)) {
        ++c.nonfinite;
        return;
    }
    const Vec v = vec_at(st, i), r = vec_at(ref, i);
    const double len = length3(v, 3), rlen = length3(r, 3);
    if (len < s.zero_len) ++c.zero;
    // A zero tangent is a mistake only where the reference's is not zero too.
    if (len < s.zero_len && !(s.match && rlen < s.zero_len)) ++c.zero_wrong;
    const bool d_ok = !s.match || judge_direction(s, i, v, r, len, rlen, c);
    c.wrong_dir[i] = !d_ok && len >= s.zero_len;
    const bool unit_ok = !s.unit || std::abs(len - 1.0) <= s.unit_tol;
    if (s.unit && len >= s.zero_len) {
        c.min_len = std::min(c.min_len, len), c.max_len = std::max(c.max_len, len);
        c.not_unit += !unit_ok;
    }
    const bool length_ok = s.length_tol < 0 || std::abs(len - rlen) <= s.length_tol * std::max(rlen, s.zero_len);
    if (d_ok && !length_ok) ++c.wrong_length;
    bool orth_ok = true;
    if (s.s_normals && len >= s.zero_len) {
        const Vec nv = vec_at(*s.s_normals, i);
        const double nl = length3(nv, 3);
        if (nl > 0) {
            const double d = std::abs(dot3(v, nv)) / (len * nl);
            orth_ok = d <= s.orth_tol;
            c.worst_dot = std::max(c.worst_dot, d);
            ++c.dots_measured;
            c.not_orth += !orth_ok;
        }
    }
    const bool w_ok = judge_w(spec, s, v.x[3], r.x[3], d_ok, unit_ok, c);
    c.ok[i] = d_ok && unit_ok && length_ok && orth_ok && w_ok && len >= s.zero_len * (s.match && rlen < s.zero_len ? 0 : 1);
    c.within += c.ok[i];
}

// The measurement line: how many right, within what, the largest angle and |T.N|.
std::string tangent_measurement(const TangentSettings& s, const TangentCounts& c, double fraction) {
    std::string m = percent(fraction) + " of " + std::to_string(s.n) + " " + s.what + " right";
    if (s.match) m += " (within " + num(s.tol_deg) + " degrees of the reference" + (s.handedness ? ", w included" : "") + ")";
    if (s.unit) m += ", unit length within " + num(s.unit_tol);
    if (s.s_normals) m += ", |T.N| within " + num(s.orth_tol);
    // Zero vectors have no angle: a largest angle of 0 over none measured would read as perfect.
    if (s.match) m += c.angles_measured ? "; largest angle " + num(c.worst_deg, 4) + " degrees" : "; no angle measurable (zero vectors)";
    if (s.s_normals && c.dots_measured) m += "; largest |T.N| " + num(c.worst_dot, 3);
    return m;
}

// A finding of the counts: what was seen goes on a measurement line ("found: ..."), its cause
// alone is the likely mistake (compare.causes gives it in the test's own task's words); a
// finding with no cause to name is a likely mistake itself.
void finding(const nlohmann::json& spec, Comparison& out, const std::string& seen, const std::string& key) {
    const std::string why = key.empty() ? "" : cause(spec, key);
    if (why.empty()) {
        out.diagnostics.push_back(seen);
        return;
    }
    out.metrics.push_back("found: " + seen);
    out.diagnostics.push_back(why);
}

// Not orthogonal to N: Gram-Schmidt missing, unless the normals themselves are not the reference's.
void orthogonality_finding(const nlohmann::json& spec, const TangentSettings& s, const TangentCounts& c, Comparison& out) {
    const double fn = double(s.n);
    std::size_t normals_differ = 0;
    if (s.s_normals && s.r_normals && !s.ref_normals)
        for (std::size_t i = 0; i < s.n; ++i)
            normals_differ += cos_angle(vec_at(*s.s_normals, i), vec_at(*s.r_normals, i), 3) < std::cos(0.1 * M_PI / 180.0);
    if (normals_differ > 0.1 * fn)
        finding(spec, out, "not orthogonal to your normals on " + percent(c.not_orth / fn) + " of " + s.what +
                               ", and the normals differ from the reference's on " + percent(normals_differ / fn), "normals_differ");
    else
        finding(spec, out, "not orthogonal to N on " + percent(c.not_orth / fn) + " of " + s.what + " (largest |T.N| " +
                               num(c.worst_dot, 3) + ")", "not_orthogonal");
}

// The likely mistakes the counts show. False when the stub is still in place (nothing else said).
bool tangent_diagnostics(const nlohmann::json& spec, const TangentSettings& s, const TangentCounts& c, Comparison& out) {
    const double fn = double(s.n);
    const std::string N = std::to_string(s.n), &what = s.what;
    // Raw directions (sdir, tdir, their sums) are never normalized, and are no tangents yet.
    const bool raw = !spec.value("unit", true);
    if (c.nonfinite)
        finding(spec, out, std::to_string(c.nonfinite) + " of " + N + " tangents are NaN or infinite", raw ? "nonfinite_raw" : "nonfinite");
    if (c.zero > 0.99 * fn) {
        stub_output(out, "all tangents are zero: the stub is still in place (the TODO is not done)");
        return false;
    }
    if (c.zero_wrong > 0)
        finding(spec, out, std::to_string(c.zero_wrong) + " of " + N + (raw ? " directions are zero" : " tangents are zero vectors") +
                               " where the reference's are not", "zero");
    if (c.negated > 0.1 * fn)
        finding(spec, out, "tangents are the negation of the reference on " + percent(c.negated / fn) + " of " + what, "negated");
    if (c.swapped > 0.5 * fn)
        finding(spec, out, "T and B swapped on " + percent(c.swapped / fn) + " of " + what, "swapped");
    if (c.not_orth > 0.1 * fn) orthogonality_finding(spec, s, c, out);
    if (c.not_unit > 0.1 * fn)
        finding(spec, out, "not unit length on " + percent(c.not_unit / fn) + " of " + what + " (lengths " + num(c.min_len, 3) +
                               " to " + num(c.max_len, 3) + ")", "not_unit");
    if (c.wrong_length > 0.1 * fn)
        finding(spec, out, "right directions but other lengths on " + percent(c.wrong_length / fn) + " of " + what, "wrong_length");
    if (c.w_flipped > 0.05 * fn) {
        const std::string seen = "handedness flipped on " + percent(c.w_flipped / fn) + " of " + what;
        if (c.w_always_plus == c.w_flipped) finding(spec, out, seen, "w_always_plus");
        else if (c.w_always_plus == 0) finding(spec, out, seen, "w_reversed");
        else finding(spec, out, seen, "");
    }
    if (c.w_bad > 0.01 * fn) {
        if (c.w_zero == c.w_bad) finding(spec, out, "w is 0 on " + percent(c.w_bad / fn) + " of " + what, "w_not_pm1");
        else finding(spec, out, "w is not +1 or -1 on " + percent(c.w_bad / fn) + " of " + what, "w_not_pm1");
    }
    return true;
}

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

// The vertices at a corner of a triangle with no area or no UV determinant.
std::vector<char> degenerate_corners(const TangentSettings& s) {
    std::vector<char> corner(s.n, 0);
    const Output& idx = *s.s_indices;
    for (std::size_t t = 0; t < idx.count; ++t) {
        std::size_t v[3];
        bool in_range = true;
        for (int k = 0; k < 3; ++k) {
            const double f = idx.data[t * 3 + k];
            in_range = in_range && f >= 0 && f < double(s.n);
            v[k] = in_range ? std::size_t(f) : 0;
        }
        if (!in_range) continue;
        const Vec p0 = vec_at(*s.s_positions, v[0]), p1 = vec_at(*s.s_positions, v[1]), p2 = vec_at(*s.s_positions, v[2]);
        const Vec w0 = vec_at(*s.s_texcoords, v[0]), w1 = vec_at(*s.s_texcoords, v[1]), w2 = vec_at(*s.s_texcoords, v[2]);
        Vec q1, q2;
        for (int k = 0; k < 3; ++k) q1.x[k] = p1.x[k] - p0.x[k], q2.x[k] = p2.x[k] - p0.x[k];
        const double det = (w1.x[0] - w0.x[0]) * (w2.x[1] - w0.x[1]) - (w2.x[0] - w0.x[0]) * (w1.x[1] - w0.x[1]);
        if (det == 0 || length3(cross3(q1, q2), 3) == 0)
            for (std::size_t k : v) corner[k] = 1;
    }
    return corner;
}

// Missing accumulation (a wrong vertex whose tangent is one of its own triangles' directions)
// and degenerate triangles not skipped (wrong only at their corners), from the student's mesh.
void mesh_diagnostics(const nlohmann::json& spec, const TangentSettings& s, const Output& st, const TangentCounts& c,
                      Comparison& out) {
    const double fn = double(s.n);
    const auto around = per_triangle_directions(*s.s_positions, *s.s_texcoords, *s.s_indices, spec.value("tdir", false));
    std::size_t wrong = 0, one_triangle = 0;
    for (std::size_t i = 0; i < s.n; ++i) {
        if (!c.wrong_dir[i] || around[i].size() < 2) continue;
        ++wrong;
        const Vec v = vec_at(st, i);
        for (Vec d : around[i]) {
            if (s.unit && s.s_normals) {  // made perpendicular to n, as the student's Gram-Schmidt would
                const Vec nv = vec_at(*s.s_normals, i);
                const double nn = dot3(nv, nv), k = nn > 0 ? dot3(d, nv) / nn : 0;
                for (int q = 0; q < 3; ++q) d.x[q] -= k * nv.x[q];
            }
            if (cos_angle(v, d, 3) >= std::cos(0.05 * M_PI / 180.0)) {
                ++one_triangle;
                break;
            }
        }
    }
    const std::vector<char> degenerate_corner = degenerate_corners(s);
    std::size_t bad = 0, bad_at_degenerate = 0, corners = 0;
    for (std::size_t i = 0; i < s.n; ++i) {
        corners += degenerate_corner[i];
        if (c.ok[i]) continue;
        ++bad;
        bad_at_degenerate += degenerate_corner[i];
    }
    if (corners > 0 && bad > 0 && bad_at_degenerate > 0.9 * bad)
        out.diagnostics.push_back("wrong only at corners of degenerate triangles (no area or no UV determinant): " +
                                  std::to_string(bad_at_degenerate) + " of their " + std::to_string(corners) +
                                  " vertices; such a triangle must be skipped (valid = false), or its NaN or infinite "
                                  "direction spoils its neighbours' sums");
    if (wrong > 0.02 * fn && one_triangle > 0.8 * wrong)
        out.diagnostics.push_back("constant across each triangle: per-vertex accumulation missing (on " +
                                  percent(double(one_triangle) / fn) + " of " + s.what +
                                  " the tangent is one adjacent triangle's own direction, not the sum of all of them)");
}

// Per group (the rubric's group_names): pass or fail each, and where the wrong items are.
void group_results(const nlohmann::json& spec, const TangentSettings& s, const Output& st, const Output& groups,
                   const TangentCounts& c, Comparison& out) {
    const auto names = spec.value("group_names", std::vector<std::string>{});
    std::map<int, std::vector<std::size_t>> members;
    for (std::size_t i = 0; i < s.n; ++i) members[int(groups.data[i])].push_back(i);
    for (const auto& [g, items] : members) {
        std::size_t good = 0, bad_values = 0;
        for (std::size_t i : items) {
            good += c.ok[i];
            bad_values += !all_finite(&st.data[i * s.comps], s.comps) || length3(vec_at(st, i), 3) < s.zero_len;
        }
        const std::string gname = g >= 0 && g < int(names.size()) ? names[g] : "group " + std::to_string(g);
        out.group_results.emplace_back(gname, good >= spec.value("pass_fraction", 1.0) * double(items.size()));
        if (good >= 0.99 * items.size()) continue;
        std::string d = gname + ": " + percent(double(good) / items.size()) + " of " + std::to_string(items.size()) + " right";
        if (bad_values) d += ", " + std::to_string(bad_values) + " NaN, infinite or zero";
        out.metrics.push_back(d);  // where (which group): a measurement, not a cause
    }
}

}  // namespace

Comparison compare_tangents(const nlohmann::json& spec, const Output& st, const Output& ref, const Output* groups,
                            const Context& ctx) {
    Comparison c;
    if (ref.components < 3 || ref.components > 4) {
        c.diagnostics.push_back("rubric error: the tangents metric needs 3 or 4 components");
        return c;
    }
    const TangentSettings s = tangent_settings(spec, ref, ctx);
    if (spec.contains("normals") && !s.s_normals)
        c.metrics.push_back("(your run wrote no usable '" + spec.value("normals", "") + "': orthogonality not checked)");
    TangentCounts counts;
    counts.ok.assign(s.n, 0), counts.wrong_dir.assign(s.n, 0);
    for (std::size_t i = 0; i < s.n; ++i) judge_item(spec, s, st, ref, i, counts);
    c.fraction = s.n ? double(counts.within) / s.n : 0;
    c.passed = c.fraction >= spec.value("pass_fraction", 1.0);
    c.metrics.push_back(tangent_measurement(s, counts, c.fraction));
    if (c.passed) return c;
    if (!tangent_diagnostics(spec, s, counts, c)) return c;
    if (s.match && s.s_indices && s.s_positions && s.s_texcoords) mesh_diagnostics(spec, s, st, counts, c);
    if (groups && groups->count == s.n && groups->components == 1) group_results(spec, s, st, *groups, counts, c);
    return c;
}

}  // namespace grader::metrics_detail
