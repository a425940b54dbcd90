// Lengyel's tangents on several threads: see tangents.hpp for the method, the memory and the
// scheme. Three phases, each a parallel loop over the threads' shares with a join between:
//   1. accumulate: thread k zeroes its vertices' sums and adds its triangles to the corners it
//      owns; a triangle with a corner owned by another thread goes on k's spill list;
//   2. resolve:    thread j adds the spilled (and, past a full list, the rescanned) triangles
//      of every other thread, in thread order, to the corners j owns;
//   3. finish:     thread k turns its vertices' sums into tangents (Gram-Schmidt, w), four
//                  vertices at a time with SSE2 (x86-64's baseline) where there is SSE2.
// The join between 2 and 3 is needed because phase 3 overwrites the w slots holding the lists.
#include "tangents/tangents.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "framework/error.hpp"
#include "framework/parallel.hpp"

namespace bumplab {

namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Lab 05's triangle rule (solutions/05-lengyel/tangents.cpp, triangle_tangents), the same
// operations in the same order so that the sums match it bit for bit. |Q1 x Q2| > 0 and
// finite is tested on its square: glm::length is sqrt(dot(c, c)), and the square root keeps
// "positive" and "finite" as they are, so the reference's sqrt is not needed. r = 1/det is
// not tested apart: when it is not finite, sdir and tdir are not either.
inline bool triangle_dirs(const glm::vec3* pos, const glm::vec2* uv, std::uint32_t a,
                          std::uint32_t b, std::uint32_t c, glm::vec3& sdir, glm::vec3& tdir) {
    const glm::vec3 p0 = pos[a];
    const glm::vec3 q1 = pos[b] - p0, q2 = pos[c] - p0;
    const glm::vec2 uv0 = uv[a], uv1 = uv[b], uv2 = uv[c];
    const float s1 = uv1.x - uv0.x, t1 = uv1.y - uv0.y;
    const float s2 = uv2.x - uv0.x, t2 = uv2.y - uv0.y;
    const float det = s1 * t2 - s2 * t1;
    const glm::vec3 n = glm::cross(q1, q2);
    const float area2 = glm::dot(n, n);  // (twice the area)^2
    if (det == 0.0f || !std::isfinite(det) || !(area2 > 0.0f) || !std::isfinite(area2))
        return false;
    const float r = 1.0f / det;
    sdir = (t2 * q1 - t1 * q2) * r;
    tdir = (s1 * q2 - s2 * q1) * r;
    return finite(sdir) && finite(tdir);
}

// Lab 05's vertex_tangent, the same operations: T = normalize(t - n (n . t)), w the sign of
// dot(cross(n, T), b), and the fallback when t leaves no direction perpendicular to n.
inline glm::vec4 vertex_tangent(glm::vec3 n, glm::vec3 t, glm::vec3 b) {
    const float n_len = glm::length(n);
    n = n_len > 0.0f && std::isfinite(n_len) ? n / n_len : glm::vec3(0, 0, 1);
    const glm::vec3 ortho = t - n * glm::dot(n, t);
    const float len = glm::length(ortho);
    if (!(len > 1e-6f * glm::length(t)) || !std::isfinite(len)) {
        const glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
        return glm::vec4(glm::normalize(axis - n * glm::dot(n, axis)), 1.0f);
    }
    const glm::vec3 T = ortho / len;
    const float w = glm::dot(glm::cross(n, T), b) < 0.0f ? -1.0f : 1.0f;
    return glm::vec4(T, w);
}

// A spill list entry is a triangle number kept in the w slot (a float) of one of the owner's
// own output vertices: its bits, copied, never used as a number.
inline void put_entry(glm::vec4& slot, std::uint32_t triangle) {
    std::memcpy(&slot.w, &triangle, 4);
}
inline std::uint32_t get_entry(const glm::vec4& slot) {
    std::uint32_t triangle;
    std::memcpy(&triangle, &slot.w, 4);
    return triangle;
}

struct Share {
    std::size_t tri_begin = 0, tri_end = 0;  // this thread's triangles
    std::size_t vtx_begin = 0, vtx_end = 0;  // the vertices it owns
    std::size_t spilled = 0;                 // entries on its spill list
    std::size_t overflow = 0;                // first triangle not listed (tri_end: none)
    bool bad_index = false;
};

struct Job {
    const glm::vec3* pos;
    const glm::vec3* nrm;
    const glm::vec2* uv;
    const std::uint32_t* idx;
    glm::vec4* tan;  // T summed in xyz, then the tangents
    glm::vec3* bit;  // B summed
    std::size_t vertices;
    std::vector<Share> shares;
};

inline void add(Job& job, std::uint32_t v, glm::vec3 sdir, glm::vec3 tdir) {
    glm::vec4& t = job.tan[v];
    t.x += sdir.x;
    t.y += sdir.y;
    t.z += sdir.z;
    job.bit[v] += tdir;
}

void accumulate_share(Job& job, std::size_t k) {
    Share& sh = job.shares[k];
    const std::size_t lo = sh.vtx_begin, owned = sh.vtx_end - sh.vtx_begin, V = job.vertices;
    for (std::size_t v = lo; v < sh.vtx_end; ++v) {
        job.tan[v] = glm::vec4(0.0f);
        job.bit[v] = glm::vec3(0.0f);
    }
    sh.spilled = 0;
    sh.overflow = sh.tri_end;
    for (std::size_t t = sh.tri_begin; t < sh.tri_end; ++t) {
        const std::uint32_t a = job.idx[3 * t], b = job.idx[3 * t + 1], c = job.idx[3 * t + 2];
        if (std::max({a, b, c}) >= V) {
            sh.bad_index = true;
            continue;
        }
        glm::vec3 sdir, tdir;
        if (!triangle_dirs(job.pos, job.uv, a, b, c, sdir, tdir)) continue;
        // v - lo < owned as unsigned: lo <= v < vtx_end in one comparison.
        const bool own_a = a - lo < owned, own_b = b - lo < owned, own_c = c - lo < owned;
        if (own_a) add(job, a, sdir, tdir);
        if (own_b) add(job, b, sdir, tdir);
        if (own_c) add(job, c, sdir, tdir);
        if (own_a && own_b && own_c) continue;
        if (sh.spilled < owned)
            put_entry(job.tan[lo + sh.spilled++], static_cast<std::uint32_t>(t));
        else if (sh.overflow == sh.tri_end)
            sh.overflow = t;
    }
}

// Adds triangle t's sums to those of its corners that thread j owns.
inline void add_owned(Job& job, const Share& mine, std::size_t t) {
    const std::uint32_t a = job.idx[3 * t], b = job.idx[3 * t + 1], c = job.idx[3 * t + 2];
    const std::size_t lo = mine.vtx_begin, owned = mine.vtx_end - mine.vtx_begin;
    const bool own_a = a - lo < owned, own_b = b - lo < owned, own_c = c - lo < owned;
    if (!(own_a || own_b || own_c) || std::max({a, b, c}) >= job.vertices) return;
    glm::vec3 sdir, tdir;
    if (!triangle_dirs(job.pos, job.uv, a, b, c, sdir, tdir)) return;
    if (own_a) add(job, a, sdir, tdir);
    if (own_b) add(job, b, sdir, tdir);
    if (own_c) add(job, c, sdir, tdir);
}

void resolve_share(Job& job, std::size_t j) {
    const Share& mine = job.shares[j];
    if (mine.vtx_begin == mine.vtx_end) return;
    for (std::size_t k = 0; k < job.shares.size(); ++k) {
        if (k == j) continue;
        const Share& other = job.shares[k];
        for (std::size_t e = 0; e < other.spilled; ++e)
            add_owned(job, mine, get_entry(job.tan[other.vtx_begin + e]));
        for (std::size_t t = other.overflow; t < other.tri_end; ++t) add_owned(job, mine, t);
    }
}

#if defined(__SSE2__)
// vertex_tangent on four vertices at once, the same operations in the same order in each lane
// (SSE's add, mul, div and sqrt are IEEE's, as the scalar ones are), so the same bits; both
// branches are computed and the fallback's lanes picked by a mask.
inline __m128 select(__m128 mask, __m128 a, __m128 b) {
    return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
}

void finish_four(Job& job, std::size_t v) {
    alignas(16) float c[9][4];  // n.xyz, t.xyz, b.xyz of the four vertices, one row per component
    for (int i = 0; i < 4; ++i) {
        const glm::vec3 n = job.nrm[v + i], b = job.bit[v + i];
        const glm::vec4 t = job.tan[v + i];
        c[0][i] = n.x, c[1][i] = n.y, c[2][i] = n.z;
        c[3][i] = t.x, c[4][i] = t.y, c[5][i] = t.z;
        c[6][i] = b.x, c[7][i] = b.y, c[8][i] = b.z;
    }
    __m128 nx = _mm_load_ps(c[0]), ny = _mm_load_ps(c[1]), nz = _mm_load_ps(c[2]);
    const __m128 tx = _mm_load_ps(c[3]), ty = _mm_load_ps(c[4]), tz = _mm_load_ps(c[5]);
    const __m128 bx = _mm_load_ps(c[6]), by = _mm_load_ps(c[7]), bz = _mm_load_ps(c[8]);
    const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f),
                 fmax = _mm_set1_ps(3.40282347e38f);
    auto dot = [](__m128 ax, __m128 ay, __m128 az, __m128 bx_, __m128 by_, __m128 bz_) {
        return _mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, bx_), _mm_mul_ps(ay, by_)),
                          _mm_mul_ps(az, bz_));
    };
    // n = |n| > 0 and finite ? n / |n| : +z  (finite: <= FLT_MAX, which NaN is not)
    const __m128 n_len = _mm_sqrt_ps(dot(nx, ny, nz, nx, ny, nz));
    const __m128 n_ok = _mm_and_ps(_mm_cmpgt_ps(n_len, zero), _mm_cmple_ps(n_len, fmax));
    nx = select(n_ok, _mm_div_ps(nx, n_len), zero);
    ny = select(n_ok, _mm_div_ps(ny, n_len), zero);
    nz = select(n_ok, _mm_div_ps(nz, n_len), one);
    // ortho = t - n (n . t); usable when |ortho| > 1e-6 |t| and finite
    const __m128 nt = dot(nx, ny, nz, tx, ty, tz);
    const __m128 ox = _mm_sub_ps(tx, _mm_mul_ps(nx, nt)), oy = _mm_sub_ps(ty, _mm_mul_ps(ny, nt)),
                 oz = _mm_sub_ps(tz, _mm_mul_ps(nz, nt));
    const __m128 len = _mm_sqrt_ps(dot(ox, oy, oz, ox, oy, oz));
    const __m128 t_len = _mm_sqrt_ps(dot(tx, ty, tz, tx, ty, tz));
    const __m128 ok = _mm_and_ps(_mm_cmpgt_ps(len, _mm_mul_ps(_mm_set1_ps(1e-6f), t_len)),
                                 _mm_cmple_ps(len, fmax));
    // T = ortho / |ortho|, w = dot(cross(n, T), b) < 0 ? -1 : 1
    const __m128 Tx = _mm_div_ps(ox, len), Ty = _mm_div_ps(oy, len), Tz = _mm_div_ps(oz, len);
    const __m128 cx = _mm_sub_ps(_mm_mul_ps(ny, Tz), _mm_mul_ps(Ty, nz));
    const __m128 cy = _mm_sub_ps(_mm_mul_ps(nz, Tx), _mm_mul_ps(Tz, nx));
    const __m128 cz = _mm_sub_ps(_mm_mul_ps(nx, Ty), _mm_mul_ps(Tx, ny));
    const __m128 w =
        select(_mm_cmplt_ps(dot(cx, cy, cz, bx, by, bz), zero), _mm_set1_ps(-1.0f), one);
    // The fallback: axis = |n.x| < 0.9 ? x : y, normalize(axis - n (n . axis)), w = +1
    const __m128 near_x = _mm_cmplt_ps(_mm_and_ps(nx, _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff))),
                                       _mm_set1_ps(0.9f));
    const __m128 ax = select(near_x, one, zero), ay = select(near_x, zero, one);
    const __m128 na = dot(nx, ny, nz, ax, ay, zero);
    const __m128 fx = _mm_sub_ps(ax, _mm_mul_ps(nx, na)), fy = _mm_sub_ps(ay, _mm_mul_ps(ny, na)),
                 fz = _mm_sub_ps(zero, _mm_mul_ps(nz, na));
    const __m128 inv = _mm_div_ps(one, _mm_sqrt_ps(dot(fx, fy, fz, fx, fy, fz)));
    __m128 rx = select(ok, Tx, _mm_mul_ps(fx, inv)), ry = select(ok, Ty, _mm_mul_ps(fy, inv)),
           rz = select(ok, Tz, _mm_mul_ps(fz, inv)), rw = select(ok, w, one);
    _MM_TRANSPOSE4_PS(rx, ry, rz, rw);  // rows of components -> one vec4 per vertex
    _mm_storeu_ps(&job.tan[v].x, rx);
    _mm_storeu_ps(&job.tan[v + 1].x, ry);
    _mm_storeu_ps(&job.tan[v + 2].x, rz);
    _mm_storeu_ps(&job.tan[v + 3].x, rw);
}
#endif

void finish_share(Job& job, std::size_t k) {
    const Share& sh = job.shares[k];
    std::size_t v = sh.vtx_begin;
#if defined(__SSE2__)
    for (; v + 4 <= sh.vtx_end; v += 4) finish_four(job, v);
#endif
    for (; v < sh.vtx_end; ++v)
        job.tan[v] = vertex_tangent(job.nrm[v], glm::vec3(job.tan[v]), job.bit[v]);
}

// Runs fn(job, k) for every share k, each on a thread of its own, share 0 on the calling
// thread (parallel_for with one index a range). Shares are independent within a phase, so one
// that gets no thread (std::thread failed) runs on the calling thread afterwards.
template <typename Fn>
void run_shares(Job& job, Fn fn) {
    const std::size_t n = job.shares.size();
    parallel_for(n, unsigned(n), [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) fn(job, k);
    });
}

}  // namespace

void generate_tangents(Mesh& mesh, const TangentOptions& options, TangentStats& stats) {
    const std::size_t V = mesh.positions.size(), T = mesh.indices.size() / 3;
    if (mesh.normals.size() != V || mesh.texcoords.size() != V)
        throw Error(
            "generate_tangents: the mesh needs a normal and a texture coordinate per vertex",
            "read it with read_mesh, or fill mesh.normals and mesh.texcoords");
    if (mesh.indices.size() % 3 != 0)
        throw Error("generate_tangents: the index count (" + std::to_string(mesh.indices.size()) +
                    ") is not a multiple of 3");
    if (T > 0xffffffffu) throw Error("generate_tangents: more than 2^32 - 1 triangles");

    unsigned threads = options.threads ? options.threads : std::thread::hardware_concurrency();
    const std::size_t per_thread = std::max<std::size_t>(1, options.min_triangles_per_thread);
    threads =
        static_cast<unsigned>(std::clamp<std::size_t>(T / per_thread, 1, std::max(1u, threads)));

    mesh.tangents.resize(V);
    // Default-initialized (glm's vec3 has a trivial constructor): each thread zeroes the sums it
    // owns, so the pages are first touched by the thread that uses them.
    std::unique_ptr<glm::vec3[]> bitangents(new glm::vec3[V]);
    Job job{mesh.positions.data(),
            mesh.normals.data(),
            mesh.texcoords.data(),
            mesh.indices.data(),
            mesh.tangents.data(),
            bitangents.get(),
            V,
            std::vector<Share>(threads)};

    // Triangles in equal shares; thread k owns the vertices from the lowest corner of its first
    // triangle on (kept increasing), which for an index buffer in the vertices' order (grids,
    // files written by most exporters) leaves only the triangles along a cut on spill lists.
    for (unsigned k = 0; k < threads; ++k) {
        Share& sh = job.shares[k];
        sh.tri_begin = T * k / threads;
        sh.tri_end = T * (k + 1) / threads;
        if (k == 0) continue;
        const std::uint32_t* tri = job.idx + 3 * sh.tri_begin;
        const std::size_t first = std::min<std::size_t>(std::min({tri[0], tri[1], tri[2]}), V);
        sh.vtx_begin = std::max(first, job.shares[k - 1].vtx_begin);
        job.shares[k - 1].vtx_end = sh.vtx_begin;
    }
    job.shares.back().vtx_end = V;

    run_shares(job, accumulate_share);
    for (const Share& sh : job.shares)
        if (sh.bad_index) {
            mesh.tangents.clear();  // half-made sums and spill lists: no tangents at all
            throw Error(
                "generate_tangents: an index is out of range (" + std::to_string(V) + " vertices)",
                "check the mesh with check_mesh");
        }
    if (threads > 1) run_shares(job, resolve_share);
    run_shares(job, finish_share);

    stats = TangentStats{threads, 0, 0};
    for (const Share& sh : job.shares) {
        stats.spilled += sh.spilled;
        stats.rescanned += sh.tri_end - sh.overflow;
    }
}

void generate_tangents(Mesh& mesh, const TangentOptions& options) {
    TangentStats stats;
    generate_tangents(mesh, options, stats);
}

}  // namespace bumplab
