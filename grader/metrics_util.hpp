// What the metrics share (grader/metrics.cpp, metrics_tangents.cpp, metrics_geometry.cpp): formatting, finite
// checks and 3-vectors. Internal to the grader's metrics.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "grader/metrics.hpp"
#include "grader/rubric_schema.hpp"

namespace grader::metrics_detail {


// The output is what the stubs give: said so, and flagged (no partial credit for it).
inline void stub_output(Comparison& c, const char* what) {
    c.diagnostics.push_back(what);
    c.stub_like = true;
}

// The likely cause a test names for a finding `key` (compare.causes), or the metric's general
// one (rubric_schema.cpp, cause_keys: the one place both are written).
inline std::string cause(const nlohmann::json& spec, const std::string& key) {
    if (spec.contains("causes") && spec["causes"].contains(key)) return spec["causes"][key].get<std::string>();
    for (const rubric_schema::Key& k : *rubric_schema::cause_keys(spec.value("metric", std::string())))
        if (k.name == key) return k.default_value;
    return "";
}

inline std::string percent(double f) {
    std::ostringstream s;
    s.precision(f > 0.999 && f < 1.0 ? 4 : 3);
    s << f * 100.0 << "%";
    return s.str();
}

inline std::string num(double v, int precision = 3) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    return s.str();
}

inline bool all_finite(const float* v, int n) {
    for (int k = 0; k < n; ++k)
        if (!std::isfinite(v[k])) return false;
    return true;
}

// --- vectors ---------------------------------------------------------------------------------

struct Vec {
    double x[4] = {0, 0, 0, 0};
};

inline double length3(const Vec& v, int n) {
    double s = 0;
    for (int k = 0; k < n; ++k) s += v.x[k] * v.x[k];
    return std::sqrt(s);
}

inline double cos_angle(const Vec& a, const Vec& b, int n) {
    const double la = length3(a, n), lb = length3(b, n);
    if (la == 0 || lb == 0) return -2;  // no direction
    double d = 0;
    for (int k = 0; k < n; ++k) d += a.x[k] * b.x[k];
    return std::clamp(d / (la * lb), -1.0, 1.0);
}

// The 48 signed permutations of three axes, as (axis, sign) per output component.
struct Transform {
    int axis[3];
    int sign[3];
    std::string name() const {
        const char* names = "xyz";
        std::string s = "(";
        for (int k = 0; k < 3; ++k) {
            if (k) s += ", ";
            if (sign[k] < 0) s += "-";
            s += names[axis[k]];
        }
        return s + ")";
    }
    bool identity() const {
        return axis[0] == 0 && axis[1] == 1 && axis[2] == 2 && sign[0] > 0 && sign[1] > 0 && sign[2] > 0;
    }
};

inline std::vector<Transform> signed_permutations() {
    std::vector<Transform> out;
    int p[3] = {0, 1, 2};
    do {
        for (int s = 0; s < 8; ++s)
            out.push_back({{p[0], p[1], p[2]}, {(s & 1) ? -1 : 1, (s & 2) ? -1 : 1, (s & 4) ? -1 : 1}});
    } while (std::next_permutation(p, p + 3));
    return out;
}

// Among the signed permutations, the one under which the most student vectors (of the given
// item indices) match the reference: a swapped or flipped axis shows up as one of them.
inline std::pair<Transform, double> best_rearrangement(const std::vector<Vec>& s, const std::vector<Vec>& r,
                                                const std::vector<std::size_t>& items, double cos_tol) {
    Transform best{};
    double best_fraction = -1;
    for (const Transform& t : signed_permutations()) {
        if (t.identity()) continue;
        std::size_t ok = 0;
        for (std::size_t i : items) {
            Vec m;
            for (int k = 0; k < 3; ++k) m.x[k] = t.sign[k] * r[i].x[t.axis[k]];
            ok += cos_angle(s[i], m, 3) >= cos_tol;
        }
        const double f = items.empty() ? 0 : double(ok) / items.size();
        if (f > best_fraction) best_fraction = f, best = t;
    }
    return {best, best_fraction};
}

// Whether the data, read as 3x3 matrices (9 floats each, or 3 consecutive rows of 3), is the
// transpose of the reference's on at least 90% of the matrices.
inline bool transposed_matrices(const std::vector<float>& s, const std::vector<float>& r, double tol) {
    const std::size_t m = s.size() / 9;
    if (m == 0 || s.size() != r.size() || s.size() % 9 != 0) return false;
    std::size_t hits = 0, symmetric = 0;
    for (std::size_t k = 0; k < m; ++k) {
        bool t = true, sym = true;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                t = t && std::abs(s[k * 9 + i * 3 + j] - r[k * 9 + j * 3 + i]) <= tol;
                sym = sym && std::abs(r[k * 9 + i * 3 + j] - r[k * 9 + j * 3 + i]) <= tol;
            }
        hits += t && !sym;
        symmetric += sym;
    }
    return m > symmetric && hits >= 0.9 * double(m - symmetric);
}

inline const char* const kTransposed =
    "the matrices are the transposes of the reference's: rows and columns swapped (glm::mat3(a, b, c) takes columns)";


// grader/metrics_geometry.cpp: helpers of both geometry metrics
// An output of one run named by a spec key, when it has `count` items of `comps` values.
const Output* named_output(const nlohmann::json& spec, const char* key, const std::map<std::string, Output>* outputs,
                           std::size_t count, int comps);
Vec vec_at(const Output& o, std::size_t i);
Vec cross3(const Vec& a, const Vec& b);
double dot3(const Vec& a, const Vec& b);

// grader/metrics_tangents.cpp
Comparison compare_tangents(const nlohmann::json& spec, const Output& st, const Output& ref, const Output* groups,
                            const Context& context);
// grader/metrics_geometry.cpp
Comparison compare_mesh(const nlohmann::json& spec, const Context& ctx);

}  // namespace grader::metrics_detail
