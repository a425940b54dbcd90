// Benchmarks of bumplab::generate_tangents (tangents/tangents.hpp) with Google Benchmark, and
// in the same run its two baselines on the same meshes:
//   straightforward/MESH        lab 05's reference (solutions/05-lengyel): lab05::accumulate,
//                               then lab05::vertex_tangent per vertex, one thread
//   fast/MESH/threads:N         generate_tangents on N threads
//   floor/MESH/threads:N        memcpy of (R + W) / 2 bytes on N threads, R the bytes the
//                               method must read (indices, positions, texture coordinates,
//                               normals) and W those it must write (the tangents): the same
//                               traffic, at the memory's speed, with nothing computed
// MESH is grid|torus|sphere/SIZE (generated, bench/meshes.hpp) or file/NAME (--mesh FILE,
// and NAME*K: K copies of it). Each benchmark reports in counters what bench/tangents.py
// turns into rows: triangles, and for fast/ the largest difference from the straightforward
// result, w mismatches, the bytes allocated in one call against the output plus one
// accumulator per vertex, and the spill-list statistics.
//
//   tangents_bench [--quick] [--mesh [NAME=]FILE]... [Google Benchmark flags]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "framework/error.hpp"
#include "framework/meshio.hpp"
#include "framework/parallel.hpp"
#include "tangents/tangents.hpp"
#include "meshes.hpp"
#if BUMPLAB_BENCH_STRAIGHTFORWARD
#include "lab05.hpp"
#endif

// ---- Counting allocations: the bytes live at once, and their peak -----------------------

namespace {
std::atomic<std::size_t> g_live{0}, g_peak{0};
constexpr std::size_t kHeader = alignof(std::max_align_t);

void note_alloc(std::size_t n) {
    const std::size_t now = g_live.fetch_add(n) + n;
    std::size_t peak = g_peak.load();
    while (now > peak && !g_peak.compare_exchange_weak(peak, now)) {
    }
}
}  // namespace

void* operator new(std::size_t n) {
    void* p = std::malloc(n + kHeader);
    if (!p) throw std::bad_alloc();
    std::memcpy(p, &n, sizeof n);
    note_alloc(n);
    return static_cast<char*>(p) + kHeader;
}
void operator delete(void* p) noexcept {
    if (!p) return;
    char* base = static_cast<char*>(p) - kHeader;
    std::size_t n;
    std::memcpy(&n, base, sizeof n);
    g_live.fetch_sub(n);
    std::free(base);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete[](void* p) noexcept { operator delete(p); }
void operator delete[](void* p, std::size_t) noexcept { operator delete(p); }

namespace {

// The peak of the bytes allocated while fn runs, above those live before it.
template <typename Fn>
std::size_t peak_bytes(Fn fn) {
    const std::size_t before = g_live.load();
    g_peak.store(before);
    fn();
    return g_peak.load() - before;
}

// ---- The meshes, made when first asked for; one at a time is kept -------------------------

// What is measured once per mesh and thread count, not in every run: accuracy and memory.
struct Checked {
    double max_diff = -1, w_mismatch = 0, alloc_bytes = 0;
};

struct Case {
    std::string name;
    bumplab::Mesh mesh;
    std::vector<glm::vec4> straightforward;  // the reference's tangents, for max_diff
    std::map<unsigned, Checked> checked;     // by thread count (0: the straightforward)
};

struct Source {
    std::string name;  // grid/2M, file/Model, file/Model*64
    std::function<bumplab::Mesh()> make;
};

Case& get_case(const Source& source) {
    static std::unique_ptr<Case> current;
    if (current && current->name == source.name) return *current;
    current.reset();
    auto c = std::make_unique<Case>();
    c->name = source.name;
    c->mesh = source.make();
#if BUMPLAB_BENCH_STRAIGHTFORWARD
    bumplab::Mesh ref = c->mesh;
    lab05::compute_tangents(ref);
    c->straightforward = std::move(ref.tangents);
#endif
    bumplab::generate_tangents(c->mesh);  // tangents in place: every run overwrites them
    current = std::move(c);
    return *current;
}

void set_common(benchmark::State& state, const bumplab::Mesh& m) {
    state.counters["triangles"] = double(m.triangle_count());
    state.counters["vertices"] = double(m.vertex_count());
}

#if BUMPLAB_BENCH_STRAIGHTFORWARD
// The slide's formula as lab 05's reference writes it: accumulate, then orthonormalize each
// vertex (compute_tangents without its check_mesh pass, which generate_tangents does not do).
void straightforward(bumplab::Mesh& mesh) {
    const lab05::Accumulated acc = lab05::accumulate(mesh);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        mesh.tangents[i] = lab05::vertex_tangent(mesh.normals[i], acc.tan1[i], acc.tan2[i]);
}

void bm_straightforward(benchmark::State& state, const Source& source) {
    Case& c = get_case(source);
    for (auto _ : state) {
        straightforward(c.mesh);
        benchmark::ClobberMemory();
    }
    set_common(state, c.mesh);
    if (!c.checked.count(0)) {
        bumplab::Mesh fresh = c.mesh;
        fresh.tangents.clear();
        fresh.tangents.shrink_to_fit();
        c.checked[0].alloc_bytes = double(peak_bytes([&] {
            fresh.tangents.resize(fresh.positions.size());
            straightforward(fresh);
        }));
    }
    state.counters["alloc_bytes"] = c.checked[0].alloc_bytes;
}
#endif

void bm_fast(benchmark::State& state, const Source& source, unsigned threads) {
    Case& c = get_case(source);
    bumplab::TangentOptions options;
    options.threads = threads;
    bumplab::TangentStats stats;
    for (auto _ : state) {
        bumplab::generate_tangents(c.mesh, options, stats);
        benchmark::ClobberMemory();
    }
    set_common(state, c.mesh);
    state.counters["threads_used"] = stats.threads;
    state.counters["spilled"] = double(stats.spilled);
    state.counters["rescanned"] = double(stats.rescanned);
    if (!c.checked.count(threads)) {
        Checked& k = c.checked[threads];
        // Accuracy: against the reference's tangents.
        double worst = 0;
        for (std::size_t i = 0; i < c.straightforward.size(); ++i) {
            worst = std::max(
                worst, double(glm::length(glm::vec3(c.mesh.tangents[i] - c.straightforward[i]))));
            k.w_mismatch += c.mesh.tangents[i].w != c.straightforward[i].w;
        }
        k.max_diff = c.straightforward.empty() ? -1.0 : worst;
        // Memory: one call on a mesh without tangents, so that the output is allocated too.
        bumplab::Mesh fresh = c.mesh;
        fresh.tangents.clear();
        fresh.tangents.shrink_to_fit();
        k.alloc_bytes = double(peak_bytes([&] { bumplab::generate_tangents(fresh, options); }));
    }
    const Checked& k = c.checked[threads];
    state.counters["max_diff"] = k.max_diff;
    state.counters["w_mismatch"] = k.w_mismatch;
    state.counters["alloc_bytes"] = k.alloc_bytes;
    state.counters["budget_bytes"] =
        double(c.mesh.vertex_count() * (sizeof(glm::vec4) + sizeof(glm::vec3)));
}

// The bytes generate_tangents must move: R read, W written.
std::size_t traffic_bytes(const bumplab::Mesh& m) {
    const std::size_t V = m.vertex_count();
    return m.indices.size() * sizeof(std::uint32_t) +
           V * (sizeof(glm::vec3) + sizeof(glm::vec2) + sizeof(glm::vec3)) + V * sizeof(glm::vec4);
}

void bm_floor(benchmark::State& state, const Source& source, unsigned asked) {
    Case& c = get_case(source);
    // As many threads as generate_tangents would use on this mesh.
    const unsigned threads = static_cast<unsigned>(std::clamp<std::size_t>(
        c.mesh.triangle_count() / bumplab::TangentOptions{}.min_triangles_per_thread, 1, asked));
    const std::size_t bytes = traffic_bytes(c.mesh) / 2;  // a memcpy reads and writes each byte
    std::vector<char> from(bytes, 1), to(bytes, 0);
    for (auto _ : state) {
        // Part k = [bytes k / threads, bytes (k + 1) / threads) on thread k, as generate_tangents
        // cuts its triangles.
        bumplab::parallel_for(bytes, threads, [&](std::size_t begin, std::size_t end) {
            std::memcpy(to.data() + begin, from.data() + begin, end - begin);
        });
        benchmark::ClobberMemory();
    }
    set_common(state, c.mesh);
    state.counters["bytes"] = double(2 * bytes);
    state.counters["threads_used"] = threads;
}

const char* size_name(std::size_t n) {
    static std::vector<std::string> names;
    names.push_back(n >= 1000000 ? std::to_string(n / 1000000) + "M"
                                 : std::to_string(n / 1000) + "k");
    return names.back().c_str();
}

void register_mesh(const Source& source, const std::vector<unsigned>& threads) {
#if BUMPLAB_BENCH_STRAIGHTFORWARD
    benchmark::RegisterBenchmark(("straightforward/" + source.name).c_str(), bm_straightforward,
                                 source)
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
#endif
    for (unsigned n : threads)
        benchmark::RegisterBenchmark(
            ("fast/" + source.name + "/threads:" + std::to_string(n)).c_str(), bm_fast, source, n)
            ->MeasureProcessCPUTime()
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
    for (unsigned n : {1u, 2u})
        benchmark::RegisterBenchmark(
            ("floor/" + source.name + "/threads:" + std::to_string(n)).c_str(), bm_floor, source, n)
            ->MeasureProcessCPUTime()
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
    // --benchmark_min_time=SECONDS as this Google Benchmark wants it (bench/CMakeLists.txt).
    std::vector<std::string> with_unit;
#if BUMPLAB_BENCHMARK_MIN_TIME_UNIT
    with_unit.reserve(std::size_t(argc));
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a.rfind("--benchmark_min_time=", 0) == 0 && a.find_last_of("0123456789") == a.size() - 1) {
            with_unit.push_back(a + "s");
            argv[i] = with_unit.back().data();
        }
    }
#endif
    benchmark::Initialize(&argc, argv);
    bool quick = false;
    std::vector<std::string> files;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--quick")
            quick = true;
        else if (a == "--mesh" && i + 1 < argc)
            files.push_back(argv[++i]);
        else {
            std::cerr << "tangents_bench: unexpected argument '" << a
                      << "' (--quick, --mesh FILE, or Google Benchmark's --benchmark_* flags)\n";
            return 2;
        }
    }

    // The size curve on the grid (quick: the sizes of the target rows, 2M, and of the
    // linearity figure, 1M and 4M), the other shapes at fewer sizes (quick: 2M); 3 and 4
    // threads (more than this machine's cores, maybe) at 2M only.
    const std::vector<std::size_t> curve =
        quick ? std::vector<std::size_t>{1000000, 2000000, 4000000}
              : std::vector<std::size_t>{10000, 40000, 100000, 250000, 1000000, 2000000, 4000000};
    const std::vector<std::size_t> others =
        quick ? std::vector<std::size_t>{2000000} : curve;
    for (const char* shape : {"grid", "torus", "sphere"})
        for (std::size_t n : std::string(shape) == "grid" ? curve : others) {
            std::vector<unsigned> threads{1, 2};
            if (!quick && n == 2000000) threads = {1, 2, 3, 4};
            const std::string s = shape;
            register_mesh({s + "/" + size_name(n), [s, n] { return bench::make_mesh(s, n); }},
                          threads);
        }

    for (const std::string& arg : files) {
        const std::size_t eq = arg.find('=');
        const std::string file = eq == std::string::npos ? arg : arg.substr(eq + 1);
        const std::string name = eq == std::string::npos
                                     ? std::filesystem::path(file).stem().string()
                                     : arg.substr(0, eq);
        bumplab::Mesh probe;
        try {
            probe = bumplab::read_mesh(file);
        } catch (const bumplab::Error& e) {
            std::cerr << "tangents_bench: " << e.what() << "\n";
            return 2;
        }
        register_mesh({"file/" + name, [file] { return bumplab::read_mesh(file); }}, {1, 2});
        // The same file tiled up to about 2M triangles: its own vertex and triangle order at scale.
        const int copies = int(
            std::max<std::size_t>(1, 2000000 / std::max<std::size_t>(1, probe.triangle_count())));
        if (!quick && copies > 1)
            register_mesh({"file/" + name + "*" + std::to_string(copies),
                           [file, copies] {
                               return bench::tile_mesh(bumplab::read_mesh(file), copies, 10.0f);
                           }},
                          {1, 2});
    }

    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
