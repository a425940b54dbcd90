#include "grader/metrics.hpp"
#include "grader/metrics_util.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>

namespace grader {

using namespace metrics_detail;


namespace {

// Per group (e.g. per cube map face) of compare_vectors: which groups fail, and how.
void vector_groups(const nlohmann::json& spec, const Output& groups, const std::vector<Vec>& s, const std::vector<Vec>& r,
                   const std::vector<char>& ok, int dir, double cos_tol, Comparison& c) {
    const std::size_t n = s.size();
    const auto names = spec.value("group_names", std::vector<std::string>{});
    std::map<int, std::vector<std::size_t>> members;
    for (std::size_t i = 0; i < n; ++i) members[int(groups.data[i])].push_back(i);
    for (const auto& [g, items] : members) {
        std::size_t good = 0;
        for (std::size_t i : items) good += ok[i];
        const std::string gname = g >= 0 && g < int(names.size()) ? names[g] : "group " + std::to_string(g);
        c.group_results.emplace_back(gname, good >= spec.value("pass_fraction", 1.0) * double(items.size()));
        if (good >= 0.99 * items.size()) continue;
        std::string d = gname + ": " + percent(double(good) / items.size()) + " within tolerance";
        // Where (which group) is a measurement; a cause only where the group's vectors are
        // the reference's rearranged.
        bool cause = false;
        if (dir >= 3) {
            const auto [t, f] = best_rearrangement(s, r, items, cos_tol);
            if (f > 0.9) d += "; it matches the reference as " + t.name() + ": that face's table row is wrong", cause = true;
        }
        (cause ? c.diagnostics : c.metrics).push_back(d);
    }
}

Comparison compare_vectors(const nlohmann::json& spec, const Output& st, const Output& ref, const Output* groups) {
    Comparison c;
    const int comps = ref.components;
    const int dir = std::min(comps, 3);  // the direction part; a 4th component is handedness
    const double tol_deg = spec.value("angle_deg", 0.5);
    const double cos_tol = std::cos(tol_deg * M_PI / 180.0);
    const bool unit = spec.value("unit", false);
    const double unit_tol = spec.value("unit_tolerance", 1e-3);
    const std::size_t n = ref.count;
    std::vector<Vec> s(n), r(n);
    std::size_t nonfinite = 0, zero = 0, within = 0, negated = 0, not_unit = 0, w_flipped = 0, dir_ok = 0;
    std::size_t w_bad = 0, w_zero = 0;
    double worst_deg = 0;
    std::vector<char> ok(n, 0);
    std::size_t angles_measured = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const float* sv = &st.data[i * comps];
        const float* rv = &ref.data[i * comps];
        for (int k = 0; k < comps; ++k) s[i].x[k] = sv[k], r[i].x[k] = rv[k];
        if (!all_finite(sv, comps)) {
            ++nonfinite;
            continue;
        }
        const double len = length3(s[i], dir);
        if (len < 1e-6) ++zero;
        const double ca = cos_angle(s[i], r[i], dir);
        if (ca <= -cos_tol) ++negated;
        const bool angle_ok = ca >= cos_tol;
        if (ca > -2) worst_deg = std::max(worst_deg, std::acos(ca) * 180.0 / M_PI), ++angles_measured;
        const bool unit_ok = !unit || std::abs(len - 1.0) <= unit_tol;
        if (angle_ok && !unit_ok) ++not_unit;
        // w is +1 or -1 (a handedness), of the reference's sign; "flipped" only when it is
        // one of the two, the other one.
        const bool w_pm1 = comps < 4 || std::abs(std::abs(double(s[i].x[3])) - 1.0) <= 1e-3;
        const bool w_ok = comps < 4 || (w_pm1 && (s[i].x[3] > 0) == (r[i].x[3] > 0));
        if (comps == 4 && !w_pm1) ++w_bad, w_zero += s[i].x[3] == 0.0f;
        if (angle_ok && unit_ok && w_pm1 && !w_ok) ++w_flipped;
        if (angle_ok) ++dir_ok;
        ok[i] = angle_ok && unit_ok && w_ok;
        within += ok[i];
    }
    c.fraction = n ? double(within) / n : 0;
    c.passed = c.fraction >= spec.value("pass_fraction", 1.0);
    c.metrics.push_back(percent(c.fraction) + " of " + std::to_string(n) + " vectors within " +
                        num(tol_deg) + " degrees" + (unit ? " and unit length" : "") +
                        (comps == 4 ? " with the right handedness" : "") +
                        (angles_measured ? "; largest angle " + num(worst_deg, 4) + " degrees"
                                         : "; no angle measurable (zero vectors)"));
    if (c.passed) return c;
    if (spec.value("matrix_rows", false) && comps == 3 && transposed_matrices(st.data, ref.data, 1e-4))
        c.diagnostics.push_back(kTransposed);
    const double fn = double(n);
    if (nonfinite) c.diagnostics.push_back(std::to_string(nonfinite) + " of " + std::to_string(n) +
                                           " vectors are NaN or infinite (a division by zero?)");
    if (zero > 0.99 * fn) {
        stub_output(c, "all vectors are zero: the stub is still in place (the TODO is not done)");
        return c;
    }
    if (zero > 0.01 * fn) c.diagnostics.push_back(std::to_string(zero) + " vectors are zero-length");
    if (negated > 0.9 * fn)
        c.diagnostics.push_back("the vectors are the negation of the reference on " + percent(negated / fn));
    if (not_unit > 0.1 * fn)
        c.diagnostics.push_back("right directions but not unit length on " + percent(not_unit / fn) +
                                ": a normalize() is missing");
    if (w_flipped > 0.5 * fn)
        c.diagnostics.push_back("handedness (w) flipped on " + percent(w_flipped / fn));
    if (w_bad > 0.01 * fn)
        c.diagnostics.push_back(w_zero == w_bad ? "w is 0 on " + percent(w_bad / fn) + ": it must be +1 or -1 (the handedness)"
                                                : "w is not +1 or -1 on " + percent(w_bad / fn) + ": it is a sign, +1 or -1");
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    if (dir >= 3 && negated <= 0.9 * fn && dir_ok < 0.9 * fn) {
        const auto [t, f] = best_rearrangement(s, r, all, cos_tol);
        if (f > 0.9)
            c.diagnostics.push_back("the vectors are the reference's with the components rearranged as " +
                                    t.name() + " on " + percent(f));
    }
    // Per group (e.g. per cube map face): which groups fail, and how.
    if (groups && groups->count == n && groups->components == 1) vector_groups(spec, *groups, s, r, ok, dir, cos_tol, c);
    return c;
}

// --- scalars ---------------------------------------------------------------------------------

Comparison compare_scalars(const nlohmann::json& spec, const Output& st, const Output& ref) {
    Comparison c;
    const double tol = spec.value("tolerance", 1e-4);
    const std::size_t n = st.data.size();  // every component of every item
    std::size_t within = 0, nonfinite = 0, zero = 0, inverted = 0;
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double a = st.data[i], b = ref.data[i];
        if (!std::isfinite(a)) {
            ++nonfinite;
            continue;
        }
        zero += a == 0.0;
        inverted += std::abs(a - (1.0 - b)) <= tol;
        worst = std::max(worst, std::abs(a - b));
        within += std::abs(a - b) <= tol;
    }
    c.fraction = n ? double(within) / n : 0;
    c.passed = c.fraction >= spec.value("pass_fraction", 1.0);
    c.metrics.push_back(percent(c.fraction) + " of " + std::to_string(n) + " values within " + num(tol) +
                        "; largest difference " + num(worst, 4));
    if (c.passed) return c;
    if (st.components == 9 && transposed_matrices(st.data, ref.data, tol)) c.diagnostics.push_back(kTransposed);
    if (nonfinite) c.diagnostics.push_back(std::to_string(nonfinite) + " values are NaN or infinite");
    if (zero == n) stub_output(c, "all values are zero: the stub is still in place (the TODO is not done)");
    else if (inverted > 0.9 * n) c.diagnostics.push_back("the values are 1 - the reference's: high and low are swapped");
    else {
        // Per component, is it the reference's times a constant (a sign, a missing factor)?
        // Fitted by least squares, then checked item by item at the test's tolerance.
        const int comps = std::max(1, st.components);
        const std::size_t items = n / comps;
        for (int k = 0; k < comps; ++k) {
            double sr = 0, rr = 0;
            for (std::size_t i = 0; i < items; ++i) {
                const double a = st.data[i * comps + k], b = ref.data[i * comps + k];
                if (std::isfinite(a)) sr += a * b, rr += b * b;
            }
            if (rr == 0) continue;
            const double scale = sr / rr;
            std::size_t fits = 0, exact = 0;
            for (std::size_t i = 0; i < items; ++i) {
                const double a = st.data[i * comps + k], b = ref.data[i * comps + k];
                fits += std::abs(a - scale * b) <= tol * std::max(1.0, std::abs(scale));
                exact += std::abs(a - b) <= tol;
            }
            if (fits < 0.99 * items || exact >= 0.99 * items || std::abs(scale) < 1e-6) continue;
            const std::string which = comps == 1 ? "the values are" : "component " + std::to_string(k + 1) + " of " +
                                                                          std::to_string(comps) + " is";
            if (std::abs(scale + 1) < 1e-3)
                c.diagnostics.push_back(which + " the negation of the reference's: a sign is wrong");
            else
                c.diagnostics.push_back(which + " the reference's times " + num(scale, 4) + ": a factor is wrong or missing");
        }
    }
    return c;
}

// --- texels ----------------------------------------------------------------------------------

int texel_diff(const bumplab::Image& a, int ax, int ay, const bumplab::Image& b, int bx, int by) {
    int d = 0;
    for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(a.at(ax, ay)[k]) - int(b.at(bx, by)[k])));
    return d;
}

// Fraction of texels of an x0..x0+w, y0..y0+h window of `s` matching `r`'s window at
// (rx0, ry0) under a mapping (flip s, flip t, transpose) within lsb.
double window_match(const bumplab::Image& s, int y0, const bumplab::Image& r, int ry0, int size, int mapping, int lsb) {
    std::size_t ok = 0;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            int rx = x, ry = y;
            if (mapping & 4) std::swap(rx, ry);
            if (mapping & 1) rx = size - 1 - rx;
            if (mapping & 2) ry = size - 1 - ry;
            ok += texel_diff(s, x, y0 + y, r, rx, ry0 + ry) <= lsb;
        }
    return double(ok) / (double(size) * size);
}

std::string mapping_name(int m) {
    std::vector<std::string> parts;
    if (m & 4) parts.push_back("s and t swapped");
    if (m & 1) parts.push_back("flipped in s");
    if (m & 2) parts.push_back("flipped in t");
    std::string out;
    for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? ", " : "") + parts[i];
    return out;
}

// Channels of the texture that are the reference's inverted (255 - b): a component's sign.
void inverted_channels(const std::array<std::size_t, 8>& inverted, std::size_t n, Comparison& c) {
    const char* channel[3] = {"red (x)", "green (y)", "blue (z)"};
    for (int mask = 1; mask < 8; ++mask) {
        if (inverted[mask] <= 0.9 * n) continue;
        std::vector<std::string> names;
        for (int k = 0; k < 3; ++k)
            if (mask >> k & 1) names.push_back(channel[k]);
        if (names.size() == 1)
            c.diagnostics.push_back("the " + names[0] + " channel is inverted: that component has the wrong sign");
        else
            c.diagnostics.push_back("the " + names[0] + " and " + names[1] + (names.size() == 3 ? " and " + names[2] : "") +
                                    " channels are inverted: those components have the wrong sign" +
                                    (mask == 3 ? " (a normal map's n = (-dh/dx, -dh/dy, 1))" : ""));
    }
}

// Each cube map face (or a square texture) that is the reference's mirrored, turned or
// another face's.
void orientation_diagnostics(const nlohmann::json& spec, const bumplab::Image& s, const bumplab::Image& r, int lsb,
                             Comparison& c) {
    const bool faces = spec.value("faces", false) && s.height == 6 * s.width;
    const int size = faces ? s.width : 0;
    if (faces) {
        const char* names[6] = {"POSITIVE_X", "NEGATIVE_X", "POSITIVE_Y", "NEGATIVE_Y", "POSITIVE_Z", "NEGATIVE_Z"};
        for (int f = 0; f < 6; ++f) {
            if (window_match(s, f * size, r, f * size, size, 0, lsb) >= 0.99) continue;
            std::string d = std::string("face ") + names[f] + " is wrong";
            bool explained = false;
            for (int m = 1; m < 8 && !explained; ++m)
                if (window_match(s, f * size, r, f * size, size, m, lsb) >= 0.95) {
                    d = std::string("face ") + names[f] + " oriented wrongly (" + mapping_name(m) + ")";
                    explained = true;
                }
            for (int g = 0; g < 6 && !explained; ++g)
                if (g != f && window_match(s, f * size, r, g * size, size, 0, lsb) >= 0.95) {
                    d = std::string("face ") + names[f] + " holds the reference's " + names[g] + ": the faces are out of GL order";
                    explained = true;
                }
            c.diagnostics.push_back(d);
        }
    } else if (s.width == s.height) {
        for (int m = 1; m < 8; ++m)
            if (window_match(s, 0, r, 0, s.width, m, lsb) >= 0.95) {
                c.diagnostics.push_back("the texture matches the reference " + mapping_name(m));
                break;
            }
    }
}

Comparison compare_texels(const nlohmann::json& spec, const Output& st, const Output& ref) {
    Comparison c;
    const bumplab::Image& s = st.image;
    const bumplab::Image& r = ref.image;
    const int lsb = spec.value("lsb", 1);
    if (s.width != r.width || s.height != r.height) {
        c.diagnostics.push_back("the texture is " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                                ", the reference " + std::to_string(r.width) + "x" + std::to_string(r.height));
        return c;
    }
    std::size_t within = 0, black = 0, off_by_one = 0, off_by_more = 0;
    std::size_t can_rise = 0, rose = 0, can_fall = 0, fell = 0;
    std::array<std::size_t, 8> inverted{};  // by mask of the channels inverted (1 red, 2 green, 4 blue)
    const std::size_t n = std::size_t(s.width) * s.height;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const int d = texel_diff(s, x, y, r, x, y);
            within += d <= lsb;
            off_by_one += d == 1;
            off_by_more += d > 1;
            const std::uint8_t* sp = s.at(x, y);
            const std::uint8_t* rp = r.at(x, y);
            black += sp[0] == 0 && sp[1] == 0 && sp[2] == 0;
            for (int k = 0; k < 3; ++k) {  // bytes that an offset of +1 (-1) could move, and those it did
                const int diff = int(sp[k]) - int(rp[k]);
                if (rp[k] < 255) ++can_rise, rose += diff == 1;
                if (rp[k] > 0) ++can_fall, fell += diff == -1;
            }
            for (int mask = 1; mask < 8; ++mask) {
                bool match = true;
                for (int k = 0; k < 3; ++k) {
                    // Inverting a range-compressed component: 255 - b, or 256 - b for floor(128 + 127 n).
                    const int want = (mask >> k & 1) ? 255 - int(rp[k]) : int(rp[k]);
                    match = match && std::abs(int(sp[k]) - want) <= ((mask >> k & 1) ? lsb + 1 : lsb);
                }
                inverted[mask] += match;
            }
        }
    c.fraction = double(within) / n;
    c.passed = c.fraction >= spec.value("pass_fraction", 1.0);
    c.metrics.push_back(percent(c.fraction) + " of " + std::to_string(n) + " texels within " +
                        std::to_string(lsb) + " of the reference's bytes");
    // The byte tolerance is for rounding conventions, which differ on some bytes only (floor or
    // round of 128 + 127 n: about half; 255 (n + 1) / 2: the flat texels' x and y). Every byte
    // one too high (or low) is an offset in the formula, not a convention.
    const bool risen = 3 * n > 0 && can_rise > 3 * n / 2 && rose >= 0.99 * double(can_rise);
    const bool fallen = 3 * n > 0 && can_fall > 3 * n / 2 && fell >= 0.99 * double(can_fall);
    if (lsb >= 1 && (risen || fallen)) {
        c.passed = false;
        c.diagnostics.push_back(std::string("every byte is one ") + (risen ? "too high" : "too low") +
                                ": an offset in the byte formula floor(128 + 127 n) (a rounding convention moves some bytes, never all)");
        return c;
    }
    // The rounding hint only when rounding is all that differs: no texel off by more than 1.
    if (off_by_one > 0.1 * n && off_by_more == 0)
        c.diagnostics.push_back(percent(double(off_by_one) / n) +
                                " of texels differ by exactly 1, and none by more: the reference rounds as floor(128 + 127 n)");
    if (c.passed) return c;
    if (black > 0.99 * n) {
        stub_output(c, "the texture is all black: the stub is still in place (the TODO is not done)");
        return c;
    }
    inverted_channels(inverted, n, c);
    orientation_diagnostics(spec, s, r, lsb, c);
    return c;
}

// --- images ----------------------------------------------------------------------------------

double luminance(const std::uint8_t* p) { return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]; }

// Pixels of either image with no pixel within `radius` in the other image within `tol` (the
// 3x3-neighbourhood minimum difference, both ways, for radius 1).
std::size_t neighbourhood_over(const bumplab::Image& a, const bumplab::Image& b, int tol, int radius) {
    std::size_t over = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            bool a_found = false, b_found = false;
            for (int dy = -radius; dy <= radius && !(a_found && b_found); ++dy)
                for (int dx = -radius; dx <= radius; ++dx) {
                    const int qx = x + dx, qy = y + dy;
                    if (qx < 0 || qy < 0 || qx >= a.width || qy >= a.height) continue;
                    a_found = a_found || texel_diff(a, x, y, b, qx, qy) <= tol;
                    b_found = b_found || texel_diff(b, x, y, a, qx, qy) <= tol;
                }
            over += !(a_found && b_found);
        }
    return over;
}

// Where two renders of a lit scene differ, by what the reference's own picture shows there:
// the colour of its corners is the background (the clear colour); on the object, its darkest
// colour is the ambient term alone, where the surface faces away from the light (every lab's
// shader adds the diffuse and specular terms to a constant ambient); its brightest tenth,
// when the picture has any range, the highlights; the rest, the lit surface. A pixel that is
// background in one picture only is at the silhouette. Says the share of each among the
// pixels that differ by more than `tol`, and a likely cause only where one region holds 70%
// of them (the evidence: a mistake of one term moves the pixels that term lights).
void where_they_differ(const nlohmann::json& spec, const bumplab::Image& s, const bumplab::Image& r, int tol, Comparison& c) {
    // The background: the colour three or four of the reference's corners share (an object
    // that fills the picture to a corner leaves no background to tell).
    const int cx[4] = {0, r.width - 1, 0, r.width - 1}, cy[4] = {0, 0, r.height - 1, r.height - 1};
    int bx = -1, by = -1;
    for (int k = 0; k < 4 && bx < 0; ++k) {
        int same = 0;
        for (int j = 0; j < 4; ++j) same += texel_diff(r, cx[k], cy[k], r, cx[j], cy[j]) <= 2;
        if (same >= 3) bx = cx[k], by = cy[k];
    }
    const auto background = [&](const bumplab::Image& img, int x, int y) {
        return bx >= 0 && texel_diff(img, x, y, r, bx, by) <= 2;
    };
    double lmin = 1e9, lmax = -1e9;
    int ax = -1, ay = -1;  // a pixel of the reference's darkest colour on the object: the ambient term's
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x)
            if (!background(r, x, y)) {
                const double l = luminance(r.at(x, y));
                if (l < lmin) lmin = l, ax = x, ay = y;
                lmax = std::max(lmax, l);
            }
    if (lmax < lmin) return;  // the reference drew nothing: nothing to place
    const bool has_highlights = lmax - lmin > 30;
    enum { silhouette, ambient, highlight, lit, kinds };
    std::size_t count[kinds] = {}, total = 0;
    std::size_t yours_brighter_unlit = 0;  // yours brighter where the reference has the ambient term alone
    std::size_t yours_unlit = 0;           // yours the ambient colour alone where the reference is lit
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            if (texel_diff(s, x, y, r, x, y) <= tol) continue;
            const bool rb = background(r, x, y);
            const double l = luminance(r.at(x, y));
            const int k = rb != background(s, x, y) || rb ? silhouette
                          : l <= lmin + 2                  ? ambient
                          : has_highlights && l >= lmin + 0.9 * (lmax - lmin) ? highlight
                                                                              : lit;
            ++count[k], ++total;
            yours_brighter_unlit += k == ambient && luminance(s.at(x, y)) > l;
            yours_unlit += !rb && k != ambient && texel_diff(s, x, y, r, ax, ay) <= 2;
        }
    if (!total) return;
    // The regions that hold a tenth or more of the differing pixels, the largest first.
    const char* names[kinds] = {"at the silhouette (the object's outline)",
                                "where the reference shows the ambient term alone (the surface faces away from the light)",
                                "in the reference's highlights (its brightest pixels)", "on the lit surface"};
    std::vector<int> order = {silhouette, ambient, highlight, lit};
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return count[a] > count[b]; });
    std::string where;
    for (int k : order)
        if (count[k] >= 0.1 * total) where += (where.empty() ? "" : ", ") + percent(double(count[k]) / total) + " " + names[k];
    // What the regions show goes on the "where they differ" line; the likely mistake is the
    // cause alone, which a rubric may give in its own task's words (compare.causes).
    const auto most = [&](int k) { return count[k] >= 0.7 * total; };
    std::string seen, key;
    if (most(ambient) && yours_brighter_unlit >= 0.7 * count[ambient])
        seen = "yours is lit where the reference shows the ambient term alone (N.L <= 0)", key = "lit_facing_away";
    else if (most(ambient))
        seen = "yours differs where the reference shows the ambient term alone (N.L <= 0)", key = "ambient";
    else if (yours_unlit >= 0.7 * total)
        seen = "yours is unlit (N.L <= 0) where the reference is lit", key = "unlit";
    else if (most(highlight))
        seen = "most of it in the highlights", key = "highlights";
    else if (most(silhouette))
        seen = "the object's outline is not the reference's", key = "outline";
    c.metrics.push_back("where they differ: " + where + (seen.empty() ? "" : "; " + seen));
    if (!key.empty()) c.diagnostics.push_back(cause(spec, key));
}

Comparison compare_image(const nlohmann::json& spec, const Output& st, const Output& ref) {
    Comparison c;
    const bumplab::Image& s = st.image;
    const bumplab::Image& r = ref.image;
    if (s.width != r.width || s.height != r.height) {
        c.diagnostics.push_back("the render is " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                                ", the reference " + std::to_string(r.width) + "x" + std::to_string(r.height));
        return c;
    }
    const int tol = spec.value("pixel_tolerance", 8);
    const double max_fraction = spec.value("max_fraction", 0.005);
    const int radius = spec.value("neighbourhood", 0);
    bumplab::ImageDiff d = bumplab::compare_images(s, r, tol);
    // The same picture (most renders of a correct lab): every pixel matches itself, the SSIM
    // of an image with itself is exactly 1 (each window's ratio has one product for both of its
    // terms: metrics_test.cpp), the heat map all black; so none of them is computed.
    c.identical = s.channels == r.channels && s.pixels == r.pixels;
    if (radius > 0 && !c.identical) {
        // A pixel counts as differing only if no pixel within `radius` of it in the other image
        // matches it, both ways: lines and edges that two rasterizers place one pixel apart
        // are absorbed, a missing or wrong line is not.
        const std::size_t over = neighbourhood_over(s, r, tol, radius);
        d.pixels_over = over;
        d.fraction_over = double(over) / (double(s.width) * s.height);
    }
    c.ssim = c.identical ? 1.0 : mean_ssim(s, r);
    c.diff = c.identical ? bumplab::Image(s.width, s.height, 3) : heat_map(s, r);
    c.fraction = 1.0 - d.fraction_over;
    c.passed = d.fraction_over <= max_fraction && c.ssim >= spec.value("min_ssim", 0.0);
    c.metrics.push_back(percent(d.fraction_over) + " of pixels differ by more than " + std::to_string(tol) +
                        "/255" + (radius > 0 ? " from every pixel within " + std::to_string(radius) + " of them" : "") +
                        " (allowed: " + percent(max_fraction) + "); largest difference " +
                        std::to_string(d.max_abs) + "/255; mean SSIM " + num(c.ssim, 4));
    if (c.passed) return c;
    double ls = 0, lr = 0;
    const std::size_t n = std::size_t(s.width) * s.height;
    std::size_t same_as_corner = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            ls += luminance(s.at(x, y));
            lr += luminance(r.at(x, y));
            same_as_corner += texel_diff(s, x, y, s, 0, 0) <= 2;
        }
    ls /= n, lr /= n;
    if (same_as_corner <= 0.999 * n && spec.value("regions", "lit") == "lit" && radius == 0) where_they_differ(spec, s, r, tol, c);
    if (same_as_corner > 0.999 * n) c.diagnostics.push_back("the render is one flat colour: nothing was drawn or lit");
    else if (ls < 0.8 * lr) c.diagnostics.push_back("the render is darker than the reference (mean luminance " + num(ls) + " vs " + num(lr) + ")");
    else if (ls > 1.25 * lr) c.diagnostics.push_back("the render is brighter than the reference (mean luminance " + num(ls) + " vs " + num(lr) + ")");
    return c;
}

}  // namespace

double mean_ssim(const bumplab::Image& a, const bumplab::Image& b) {
    const double C1 = std::pow(0.01 * 255, 2), C2 = std::pow(0.03 * 255, 2);
    const int win = 8;
    double sum = 0;
    int windows = 0;
    for (int y0 = 0; y0 + win <= a.height; y0 += win / 2)
        for (int x0 = 0; x0 + win <= a.width; x0 += win / 2) {
            double ma = 0, mb = 0;
            for (int y = y0; y < y0 + win; ++y)
                for (int x = x0; x < x0 + win; ++x) ma += luminance(a.at(x, y)), mb += luminance(b.at(x, y));
            const double N = win * win;
            ma /= N, mb /= N;
            double va = 0, vb = 0, cov = 0;
            for (int y = y0; y < y0 + win; ++y)
                for (int x = x0; x < x0 + win; ++x) {
                    const double da = luminance(a.at(x, y)) - ma, db = luminance(b.at(x, y)) - mb;
                    va += da * da, vb += db * db, cov += da * db;
                }
            va /= N - 1, vb /= N - 1, cov /= N - 1;
            sum += ((2 * ma * mb + C1) * (2 * cov + C2)) / ((ma * ma + mb * mb + C1) * (va + vb + C2));
            ++windows;
        }
    return windows ? sum / windows : 1.0;
}

bumplab::Image heat_map(const bumplab::Image& a, const bumplab::Image& b, int full_scale) {
    bumplab::Image h(a.width, a.height, 3);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const double t = std::min(1.0, texel_diff(a, x, y, b, x, y) / double(full_scale));
            std::uint8_t* p = h.at(x, y);
            // black -> red -> yellow -> white, so one level of difference is still visible
            p[0] = std::uint8_t(t > 0 ? 80 + 175 * std::min(1.0, t * 2) : 0);
            p[1] = std::uint8_t(255 * std::clamp(t * 2 - 1, 0.0, 1.0));
            p[2] = std::uint8_t(t >= 1 ? 255 : 0);
        }
    return h;
}

Comparison compare(const nlohmann::json& spec, const Output& st, const Output& ref, const Output* groups,
                   const Context& context) {
    const std::string metric = spec.value("metric", "");
    // A mesh is several outputs of one run: "output" names one of them, the others come by name.
    if (metric == "mesh") return compare_mesh(spec, context);
    if (st.type != ref.type)
        return Comparison{0, false, {}, {"the output has type " + st.type + ", expected " + ref.type}, {}, -1, false, false, {}};
    if (metric == "image") return compare_image(spec, st, ref);
    if (metric == "texels") return compare_texels(spec, st, ref);
    if (st.count != ref.count || st.components != ref.components) {
        Comparison c;
        c.diagnostics.push_back("expected " + std::to_string(ref.count) + " items of " + std::to_string(ref.components) +
                                " values, got " + std::to_string(st.count) + " of " + std::to_string(st.components));
        return c;
    }
    if (metric == "vectors") return compare_vectors(spec, st, ref, groups);
    if (metric == "scalars") return compare_scalars(spec, st, ref);
    if (metric == "tangents") return compare_tangents(spec, st, ref, groups, context);
    return Comparison{0, false, {}, {"rubric error: unknown metric '" + metric + "'"}, {}, -1, false, false, {}};
}

std::set<std::string> reference_outputs_read(const nlohmann::json& spec) {
    std::set<std::string> names = {spec.value("output", "")};
    // The spec keys that name another output of the reference's run (compare_tangents' normals
    // and bitangents, the groups of the per-group diagnostics, compare_mesh's arguments).
    for (const char* key : {"groups", "normals", "bitangents", "args"})
        if (spec.contains(key) && spec.at(key).is_string()) names.insert(spec.at(key).get<std::string>());
    // compare_mesh reads the whole mesh by its prefix (mesh_view).
    if (spec.value("metric", "") == "mesh" && spec.contains("mesh"))
        for (const char* part : {"positions", "normals", "texcoords", "indices"})
            names.insert(spec.at("mesh").get<std::string>() + "." + part);
    names.erase("");
    return names;
}

}  // namespace grader
