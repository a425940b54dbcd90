// instructor-only: the MikkTSpace generator, instructors' code beside the fast Lengyel one
// MikkTSpace tangents (mikktspace.hpp): the steps numbered there, in that order. Written from
// the method's description; floats throughout, as the reference computes, so that the
// comparison with it (mikktspace_test.cpp) is limited by rounding, not by precision.
#include "framework/mikktspace.hpp"

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <thread>

#include "framework/error.hpp"
#include "framework/parallel.hpp"

namespace bumplab {
namespace {

constexpr std::uint32_t kNone = 0xffffffffu;

// The reference's test for "not zero": larger in magnitude than the smallest normal float.
inline bool not_zero(float x) { return std::fabs(x) > FLT_MIN; }
inline bool not_zero(glm::vec3 v) { return not_zero(v.x) || not_zero(v.y) || not_zero(v.z); }
inline glm::vec3 normalized(glm::vec3 v) { return v * (1.0f / glm::length(v)); }
// v without its component along n, normalized when anything is left of it.
inline glm::vec3 project(glm::vec3 v, glm::vec3 n) {
    v = v - n * glm::dot(n, v);
    return not_zero(v) ? normalized(v) : v;
}

// Step 1. rep[v]: the first vertex with exactly v's position, normal and texture coordinate
// (float equality: -0 equals +0, so both hash as +0). An open-addressing table of vertex
// numbers, twice the vertex count or more.
std::vector<std::uint32_t> weld(const Mesh& m) {
    const std::size_t V = m.positions.size();
    auto key = [&](std::size_t v, std::uint32_t out[8]) {
        const float f[8] = {m.positions[v].x, m.positions[v].y, m.positions[v].z,
                            m.normals[v].x,   m.normals[v].y,   m.normals[v].z,
                            m.texcoords[v].x, m.texcoords[v].y};
        for (int i = 0; i < 8; ++i) {
            const float x = f[i] == 0.0f ? 0.0f : f[i];
            std::memcpy(&out[i], &x, 4);
        }
    };
    std::size_t size = 16;
    while (size < 2 * V) size *= 2;
    std::vector<std::uint32_t> table(size, kNone), rep(V);
    for (std::size_t v = 0; v < V; ++v) {
        std::uint32_t k[8];
        key(v, k);
        std::uint64_t h = 0x9e3779b97f4a7c15ull;
        for (std::uint32_t x : k) h = (h ^ x) * 0xff51afd7ed558ccdull, h ^= h >> 32;
        for (std::size_t s = h & (size - 1);; s = (s + 1) & (size - 1)) {
            const std::uint32_t u = table[s];
            if (u == kNone) {
                table[s] = static_cast<std::uint32_t>(v);
                rep[v] = static_cast<std::uint32_t>(v);
                break;
            }
            std::uint32_t ku[8];
            key(u, ku);
            if (std::memcmp(k, ku, sizeof k) == 0) {
                rep[v] = u;
                break;
            }
        }
    }
    return rep;
}

// Step 3's per-face data.
struct Face {
    glm::vec3 os{0.0f};     // direction of +s across the face, unit (or zero)
    bool positive = false;  // UV area > 0 (changed in the walk for an unoriented face)
    bool unoriented = true;
};

Face face_of(const glm::vec3 p[3], const glm::vec2 uv[3]) {
    Face f;
    const float s21 = uv[1].x - uv[0].x, t21 = uv[1].y - uv[0].y;
    const float s31 = uv[2].x - uv[0].x, t31 = uv[2].y - uv[0].y;
    const glm::vec3 d1 = p[1] - p[0], d2 = p[2] - p[0];
    const float area = s21 * t31 - t21 * s31;  // twice the signed UV area
    const glm::vec3 os = t31 * d1 - t21 * d2;  // Lengyel's sdir times the area
    const glm::vec3 ot = s21 * d2 - s31 * d1;  // tdir times the area
    f.positive = area > 0.0f;
    if (not_zero(area)) {
        const float sign = f.positive ? 1.0f : -1.0f, abs_area = std::fabs(area);
        const float len_s = glm::length(os), len_t = glm::length(ot);
        if (not_zero(len_s)) f.os = os * (sign / len_s);
        // The magnitudes |Os| / |area| and |Ot| / |area| (the lengths of Lengyel's sdir and
        // tdir): a face with either zero fixes no frame.
        f.unoriented = !(not_zero(len_s / abs_area) && not_zero(len_t / abs_area));
    }
    return f;
}

// Step 2: degenerate faces (two corners at one position) go to the end, by the reference's
// swaps (a later good face takes a degenerate one's place), which fixes the order of the good
// ones for step 4's walk and step 6's "first good corner". slot[f]: the face in slot f; the
// first `good` slots hold the good faces.
struct Slots {
    std::vector<std::uint32_t> slot;
    std::size_t good = 0;
};

Slots order_faces(const Mesh& m) {
    const std::size_t T = m.indices.size() / 3;
    const std::uint32_t* idx = m.indices.data();
    auto degenerate = [&](std::size_t t) {
        const glm::vec3 &a = m.positions[idx[3 * t]], &b = m.positions[idx[3 * t + 1]],
                        &c = m.positions[idx[3 * t + 2]];
        return a == b || a == c || b == c;
    };
    Slots s;
    s.slot.resize(T);
    std::vector<char> bad(T);
    for (std::size_t t = 0; t < T; ++t) s.slot[t] = std::uint32_t(t), bad[t] = degenerate(t);
    std::size_t next = 0;
    s.good = T;
    for (std::size_t t = 0; t < T; ++t) {
        if (!bad[s.slot[t]]) {
            next = std::max(next, t + 2);
            continue;
        }
        while (next < T && bad[s.slot[next]]) ++next;
        if (next >= T) {
            s.good = t;
            break;
        }
        std::swap(s.slot[t], s.slot[next++]);
    }
    return s;
}

// The good faces' corners (3f + k, f a slot) by welded vertex: around[start[v] ..
// start[v + 1]) are vertex v's, in slot order. Edge neighbours: across[3f + k] is the good
// face on the other side of face f's edge from corner k to corner k + 1, found among the
// faces at the edge's end vertex that have the same edge the other way round (consistently
// wound neighbours only); the first unpaired one in slot order where an edge has more than
// two faces.
struct Adjacency {
    std::vector<std::uint32_t> start, around, across;
};

Adjacency pair_edges(const std::vector<std::uint32_t>& sv, std::size_t V, std::size_t good) {
    Adjacency a;
    a.start.assign(V + 1, 0);
    a.around.resize(3 * good);
    for (std::size_t c = 0; c < 3 * good; ++c) ++a.start[sv[c] + 1];
    for (std::size_t v = 0; v < V; ++v) a.start[v + 1] += a.start[v];
    {
        std::vector<std::uint32_t> fill(a.start.begin(), a.start.end() - 1);
        for (std::size_t c = 0; c < 3 * good; ++c) a.around[fill[sv[c]]++] = std::uint32_t(c);
    }
    a.across.assign(3 * good, kNone);
    for (std::size_t f = 0; f < good; ++f)
        for (int k = 0; k < 3; ++k) {
            if (a.across[3 * f + k] != kNone) continue;
            const std::uint32_t p = sv[3 * f + k], q = sv[3 * f + (k + 1) % 3];
            for (std::uint32_t i = a.start[q]; i < a.start[q + 1]; ++i) {
                const std::uint32_t r = a.around[i], g = r / 3, j = r % 3;
                if (g == f || a.across[r] != kNone || sv[3 * g + (j + 1) % 3] != p) continue;
                a.across[3 * f + k] = g;
                a.across[r] = std::uint32_t(f);
                break;
            }
        }
    return a;
}

// Steps 4 and 5: the groups of corners around each vertex, and each group's frame, written
// to every corner of the group (out: three per face, in the mesh's face order).
struct Groups {
    const Mesh& m;
    const MikkTSpaceOptions& options;
    const std::uint32_t* idx;
    const std::vector<std::uint32_t>& slot;
    const std::vector<std::uint32_t>& sv;  // welded vertex of each slot's corners
    std::vector<Face>& faces;
    const Adjacency& adj;
    std::vector<glm::vec4>& out;
    std::vector<std::uint32_t> group_of = std::vector<std::uint32_t>(adj.across.size(), kNone);  // a group's first corner

    // Step 4: a group, walked from corner k of face f: its corners (3g + j) in `members`.
    // The walk takes a face's corner at the start corner's vertex, then goes on through the
    // edge after that corner and, once that side is done, through the edge before it, keeping
    // to faces of the group's orientation. Returns the group's orientation.
    bool walk(std::uint32_t f, int k, std::vector<std::uint32_t>& members, std::vector<std::uint32_t>& stack) {
        const std::uint32_t id = 3 * f + k, vertex = sv[id];
        const bool positive = faces[f].positive;
        members.clear();
        auto take = [&](std::uint32_t g, int j) {
            members.push_back(3 * g + j);
            group_of[3 * g + j] = id;
            if (adj.across[3 * g + (j + 2) % 3] != kNone) stack.push_back(adj.across[3 * g + (j + 2) % 3]);
            if (adj.across[3 * g + j] != kNone) stack.push_back(adj.across[3 * g + j]);
        };
        take(f, k);
        while (!stack.empty()) {
            const std::uint32_t g = stack.back();
            stack.pop_back();
            const int j = sv[3 * g] == vertex ? 0 : sv[3 * g + 1] == vertex ? 1 : 2;
            if (group_of[3 * g + j] != kNone) continue;
            Face& face = faces[g];
            // An unoriented face takes the orientation of the first group to reach it.
            if (face.unoriented && group_of[3 * g] == kNone && group_of[3 * g + 1] == kNone &&
                group_of[3 * g + 2] == kNone)
                face.positive = positive;
            if (options.orientation_split && face.positive != positive) continue;
            take(g, j);
        }
        return positive;
    }

    // Step 5: a group's tangent.
    glm::vec4 frame_of(const std::vector<std::uint32_t>& members, bool positive) const {
        glm::vec3 sum(0.0f);
        for (const std::uint32_t member : members) {
            const std::uint32_t f = member / 3, j = member % 3;
            if (faces[f].unoriented) continue;
            const std::uint32_t* c = idx + 3 * slot[f];
            const glm::vec3 n = m.normals[c[j]];
            float weight = 1.0f;
            if (options.angle_weighting) {
                const glm::vec3 p = m.positions[c[j]];
                const glm::vec3 e1 = project(m.positions[c[(j + 2) % 3]] - p, n);
                const glm::vec3 e2 = project(m.positions[c[(j + 1) % 3]] - p, n);
                weight = std::acos(std::clamp(glm::dot(e1, e2), -1.0f, 1.0f));
            }
            sum += weight * project(faces[f].os, n);
        }
        // No direction (every face unoriented): the reference's initial frame, x, w = -1.
        return not_zero(sum) ? glm::vec4(normalized(sum), positive ? 1.0f : -1.0f)
                             : glm::vec4(1.0f, 0.0f, 0.0f, -1.0f);
    }

    void emit(const std::vector<std::uint32_t>& members, glm::vec4 frame) {
        for (const std::uint32_t member : members) out[3 * slot[member / 3] + member % 3] = frame;
    }

    // Every group, made and written; returns how many there are.
    std::size_t make(unsigned threads, bool any_unoriented) {
        const std::size_t good = adj.across.size() / 3;
        if (threads > 1 && !any_unoriented) {
            // Without unoriented faces no group's walk depends on another's, so the vertices are
            // cut into ranges, one per thread, each walking its vertices' corners in slot order:
            // the groups the sequential loop below would make, in the same order at each vertex.
            std::atomic<std::size_t> groups{0};
            parallel_for(adj.start.size() - 1, threads, [&](std::size_t lo, std::size_t hi) {
                std::vector<std::uint32_t> members, stack;
                std::size_t made = 0;
                for (std::size_t v = lo; v < hi; ++v)
                    for (std::uint32_t i = adj.start[v]; i < adj.start[v + 1]; ++i) {
                        const std::uint32_t q = adj.around[i];
                        if (group_of[q] != kNone) continue;
                        const bool positive = walk(q / 3, int(q % 3), members, stack);
                        emit(members, frame_of(members, positive));
                        ++made;
                    }
                groups += made;
            });
            return groups;
        }
        // In slot order, corner by corner: an unoriented face's orientation is that of the
        // first group to reach it, which makes the order part of the method.
        std::vector<std::uint32_t> members, stack;
        std::size_t groups = 0;
        for (std::size_t f = 0; f < good; ++f)
            for (int k = 0; k < 3; ++k) {
                if (group_of[3 * f + k] != kNone) continue;
                const bool positive = walk(std::uint32_t(f), k, members, stack);
                emit(members, frame_of(members, positive));
                ++groups;
            }
        return groups;
    }
};

// Step 6: a degenerate face's corner copies the first good corner at its vertex.
void copy_to_degenerate(const Slots& s, const std::vector<std::uint32_t>& sv, std::size_t V,
                        std::vector<glm::vec4>& out) {
    const std::size_t T = s.slot.size(), good = s.good;
    if (good == T) return;
    std::vector<std::uint32_t> first(V, kNone);
    for (std::size_t c = 0; c < 3 * good; ++c)
        if (first[sv[c]] == kNone) first[sv[c]] = std::uint32_t(c);
    for (std::size_t c = 3 * good; c < 3 * T; ++c) {
        const std::uint32_t src = first[sv[c]];
        out[3 * s.slot[c / 3] + c % 3] = src != kNone ? out[3 * s.slot[src / 3] + src % 3]
                                                      : glm::vec4(1.0f, 0.0f, 0.0f, -1.0f);
    }
}

}  // namespace

std::vector<glm::vec4> mikktspace_corner_tangents(const Mesh& m, const MikkTSpaceOptions& options,
                                                  MikkTSpaceStats* stats) {
    const std::size_t V = m.positions.size(), T = m.indices.size() / 3;
    if (m.normals.size() != V || m.texcoords.size() != V)
        throw Error("mikktspace: the mesh needs a normal and a texture coordinate per vertex",
                    "compute normals first, or give the mesh TEXCOORD_0");
    if (m.indices.size() % 3 != 0) throw Error("mikktspace: the index count is not a multiple of 3");
    for (std::uint32_t i : m.indices)
        if (i >= V) throw Error("mikktspace: an index is out of range (" + std::to_string(i) + ")");
    MikkTSpaceStats st;
    unsigned threads = options.threads ? options.threads : std::thread::hardware_concurrency();
    threads = unsigned(std::max<std::size_t>(
        1, std::min<std::size_t>(std::max(1u, threads),
                                 T / std::max<std::size_t>(1, options.min_triangles_per_thread))));
    st.threads = threads;

    // Step 1: welded vertex per corner.
    const std::vector<std::uint32_t> rep = weld(m);
    // Step 2: the good faces first.
    const Slots slots = order_faces(m);
    const std::vector<std::uint32_t>& slot = slots.slot;
    const std::size_t good = slots.good;
    st.degenerate_triangles = T - good;
    // Welded vertex of each slot's corners.
    const std::uint32_t* idx = m.indices.data();
    std::vector<std::uint32_t> sv(3 * T);
    parallel_for(T, threads, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t f = lo; f < hi; ++f)
            for (int k = 0; k < 3; ++k) sv[3 * f + k] = rep[idx[3 * slot[f] + k]];
    });

    // Step 3, on threads.
    std::vector<Face> faces(good);
    parallel_for(good, threads, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t f = lo; f < hi; ++f) {
            const std::uint32_t* c = idx + 3 * slot[f];
            const glm::vec3 p[3] = {m.positions[c[0]], m.positions[c[1]], m.positions[c[2]]};
            const glm::vec2 uv[3] = {m.texcoords[c[0]], m.texcoords[c[1]], m.texcoords[c[2]]};
            faces[f] = face_of(p, uv);
        }
    });
    for (const Face& f : faces) st.unoriented_triangles += f.unoriented;

    // Steps 4 and 5 over the edge neighbours, then step 6.
    const Adjacency adj = pair_edges(sv, V, good);
    std::vector<glm::vec4> out(3 * T);
    Groups groups{m, options, idx, slot, sv, faces, adj, out};
    st.groups = groups.make(threads, st.unoriented_triangles != 0);
    copy_to_degenerate(slots, sv, V, out);
    if (stats) *stats = st;
    return out;
}

void generate_mikktspace(Mesh& m, const MikkTSpaceOptions& options, MikkTSpaceStats* stats) {
    MikkTSpaceStats st;
    const std::vector<glm::vec4> corners = mikktspace_corner_tangents(m, options, &st);
    const std::size_t V = m.positions.size();
    // An unused vertex: lab 05's fallback (x made perpendicular to n, y when |n.x| > 0.9).
    auto fallback = [](glm::vec3 n) {
        const glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
        const glm::vec3 x = axis - n * glm::dot(n, axis);
        return glm::vec4(not_zero(x) ? normalized(x) : glm::vec3(1, 0, 0), 1.0f);
    };
    m.tangents.assign(V, glm::vec4(0.0f));
    std::vector<char> set(V, 0);
    std::vector<std::uint32_t> copy(V, kNone);  // the next copy of a vertex, a chain
    for (std::size_t c = 0; c < m.indices.size(); ++c) {
        const std::uint32_t v = m.indices[c];
        const glm::vec4 t = corners[c];
        if (!set[v]) {
            m.tangents[v] = t;
            set[v] = 1;
            continue;
        }
        for (std::uint32_t u = v;; u = copy[u]) {
            if (m.tangents[u] == t) {
                m.indices[c] = u;
                break;
            }
            if (copy[u] == kNone) {
                const std::uint32_t added = std::uint32_t(m.positions.size());
                m.positions.push_back(m.positions[v]);
                m.normals.push_back(m.normals[v]);
                m.texcoords.push_back(m.texcoords[v]);
                m.tangents.push_back(t);
                copy.push_back(kNone);
                copy[u] = added;
                m.indices[c] = added;
                break;
            }
        }
    }
    for (std::size_t v = 0; v < V; ++v)
        if (!set[v]) m.tangents[v] = fallback(m.normals[v]);
    st.added_vertices = m.positions.size() - V;
    if (stats) *stats = st;
}

}  // namespace bumplab
