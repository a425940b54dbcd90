// The body of every lab's probe: one test case in, plain data files out. It lives in the
// probe library (liblabNN_probe.so), which the probe's main() (grader/probe/probe_launcher.cpp)
// loads once the system call filter is in place.
//
//   lab02_probe --case case.json --out DIR
//   lab02_probe --batch batch.json          (several cases, each in a child of its own)
//
// case.json: {"kind": ..., "params": {...}, "lab_dir": ..., "inputs": {"normal_map": "x.png"}}.
// Exit 0 with DIR/manifest.json written, or non-zero with the reason on stderr. The lab's
// code comes from the shared library the loader finds (LD_LIBRARY_PATH): the grader points it
// at the submission's or the reference's build.
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <initializer_list>
#ifndef _WIN32
#include <sched.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#endif

#include "framework/error.hpp"
#include "framework/image.hpp"
#include "grader/probe/probe.hpp"
#ifdef BUMPLAB_SYSCALL_FILTER
#include "grader/isolation/syscall_filter.hpp"
#endif

namespace {

#ifdef _WIN32
// On Windows the grader's runner watches the probe's memory (a Job Object and a look at its
// commit charge: grader/isolation/windows_process.cpp) and names "out of memory" itself.
void catch_memory_faults() {}
#else
// A memory hog that ignores malloc's NULL dies by SIGSEGV once the address space (RLIMIT_AS)
// is used up. This handler tells that apart from an ordinary crash: if the process's size
// (/proc/self/statm, in pages) is within 64 MiB of the limit, the probe exits with 4, the
// grader's "out of memory"; otherwise the default action follows (SA_RESETHAND) and the
// grader reports the signal. Only async-signal-safe calls here; it runs on its own stack.
void on_fault(int) {
    struct rlimit lim;
    if (getrlimit(RLIMIT_AS, &lim) != 0 || lim.rlim_cur == RLIM_INFINITY) return;
    const int fd = open("/proc/self/statm", O_RDONLY);
    if (fd < 0) return;
    char text[64] = {0};
    const ssize_t n = read(fd, text, sizeof text - 1);
    close(fd);
    unsigned long long pages = 0;
    for (ssize_t i = 0; i < n && text[i] >= '0' && text[i] <= '9'; ++i) pages = pages * 10 + (text[i] - '0');
    const unsigned long long bytes = pages * (unsigned long long)sysconf(_SC_PAGESIZE);
    if (bytes + (64ull << 20) >= lim.rlim_cur) {
        static const char msg[] = "probe: out of memory (the address space is used up)\n";
        (void)!write(2, msg, sizeof msg - 1);
        _exit(4);
    }
}

void catch_memory_faults() {
    static char stack[64 * 1024];  // the fault may be a stack overflow: the handler needs its own
    stack_t ss{};
    ss.ss_sp = stack, ss.ss_size = sizeof stack;
    sigaltstack(&ss, nullptr);
    struct sigaction sa {};
    sa.sa_handler = on_fault;
    sa.sa_flags = SA_ONSTACK | SA_RESETHAND;
    sigaction(SIGSEGV, &sa, nullptr);
    sigaction(SIGBUS, &sa, nullptr);
}
#endif

// One case: case.json in, `out_dir` written. Returns the exit status: 0 done, 3 the lab's code
// (or the case) threw, 4 out of memory.
int run_case(const std::string& case_path, const std::string& out_dir) {
    try {
        std::ifstream in(case_path);
        if (!in) throw bumplab::Error(case_path + ": cannot open");
        const nlohmann::json j = nlohmann::json::parse(in);
        probe::Case c;
        c.kind = j.at("kind").get<std::string>();
        c.params = j.value("params", nlohmann::json::object());
        c.lab_dir = j.at("lab_dir").get<std::string>();
        const nlohmann::json inputs = j.value("inputs", nlohmann::json::object());
        for (const auto& [k, v] : inputs.items())
            c.inputs[k] = v.get<std::string>();
        probe::Writer out(out_dir);
        lab_probe(c, out);
        out.finish();
        return 0;
    } catch (const std::bad_alloc&) {
        std::cerr << "probe: out of memory\n";
        return 4;  // the grader's "out of memory" verdict
    } catch (const std::exception& e) {
        std::cerr << "probe: " << e.what() << "\n";
        return 3;
    } catch (...) {
        std::cerr << "probe: your code threw something that is not a std::exception\n";
        return 3;
    }
}

// The second system call filter, for the process of one case (grader/isolation/
// syscall_filter.hpp): no new process. None where the probe was built without the Linux
// sandbox. Returns false when it could not be installed (the case is not run).
bool forbid_new_processes() {
#ifdef BUMPLAB_SYSCALL_FILTER
    if (grader::isolation::forbid_new_processes()) return true;
    std::cerr << "probe: the case's system call filter could not be installed\n";
    return false;
#else
    return true;
#endif
}

#ifdef _WIN32
// Windows has no fork(): the grader runs each case of a batch as a probe of its own there
// (grading_probes.cpp, run_batch), and never asks for --batch.
int run_batch(const std::string& batch_path) {
    std::cerr << "probe: " << batch_path << ": no batches on Windows (no fork): run each case with --case\n";
    return 2;
}
#else
// Whether DIR/case.json is a render case (one that draws with Mesa).
bool is_render_case(const std::string& case_path) {
    std::ifstream in(case_path);
    const nlohmann::json c = nlohmann::json::parse(in, nullptr, false);
    return !c.is_discarded() && c.is_object() && c.value("kind", "") == "render";
}

void lower_limit(int resource, double value) {
    struct rlimit r;
    if (getrlimit(resource, &r) != 0) return;
    const rlim_t want = rlim_t(value);
    if (r.rlim_max != RLIM_INFINITY && want > r.rlim_max) return;  // never above what the grader set
    r.rlim_cur = want;
    setrlimit(resource, &r);
}

// The forked process of one batch case, in its folder `dir`: a process group of its own, its
// output in log.txt, its own CPU and memory limits (as the grader sets them for a probe of its
// own), the batch's shader cache copy where `cache` names one, the second system call filter;
// then the case. Never returns.
[[noreturn]] void run_forked_case(const std::string& dir, double cpu, double memory, const std::string& cache) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    const int log = open((dir + "/log.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log < 0 || chdir(dir.c_str()) != 0) _exit(126);
    dup2(log, 1), dup2(log, 2);
    lower_limit(RLIMIT_CPU, std::ceil(cpu));
    lower_limit(RLIMIT_AS, memory);
    if (!cache.empty()) {
        setenv("MESA_SHADER_CACHE_DISABLE", "false", 1);
        setenv("MESA_SHADER_CACHE_DIR", cache.c_str(), 1);
    }
    if (!forbid_new_processes()) _exit(126);
    const int code = run_case("case.json", "out");
    // _exit: the libraries' static destructors (LLVM's are many) would cost more than the case;
    // the outputs are closed files already.
    std::cout.flush(), std::cerr.flush(), std::fflush(nullptr);
    _exit(code);
}

struct CaseEnd {
    int status = 0;  // waitpid's
    bool timed_out = false;
    double seconds = 0;
};

// Waits for the case's process `pid`, killed (its whole group) at its wall-clock limit, and
// whatever it left behind in its group after it.
CaseEnd wait_for_case(pid_t pid, std::chrono::steady_clock::time_point start, double wall) {
    CaseEnd end;
    for (;;) {
        const pid_t w = waitpid(pid, &end.status, WNOHANG);
        end.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (w == pid) break;
        if (w < 0 && errno != EINTR) break;
        if (end.seconds > wall) {
            end.timed_out = true;
            kill(-pid, SIGKILL);
            waitpid(pid, &end.status, 0);
            break;
        }
        usleep(2000);
    }
    kill(-pid, SIGKILL);
    return end;
}

// --batch FILE: {"cases": [{"dir": D, "cpu_seconds": c, "wall_seconds": w, "memory_bytes": m}]}.
// Each case runs in a child forked from this process after the libraries are loaded (loading
// Mesa and LLVM is most of a probe's start-up), as if it were a probe of its own: in D, with
// D/case.json, D/out, stdout and stderr in D/log.txt, its own CPU and memory limits, its own
// wall-clock limit kept here; nothing of one case's state reaches the next. D/status.json
// says how it ended; the grader judges it exactly as a run of its own (grader/isolation/isolation.hpp).
int run_batch(const std::string& batch_path) {
    std::ifstream in(batch_path);
    if (!in) {
        std::cerr << "probe: " << batch_path << ": cannot open\n";
        return 2;
    }
    const nlohmann::json batch = nlohmann::json::parse(in, nullptr, false);
    if (batch.is_discarded() || !batch.contains("cases")) {
        std::cerr << "probe: " << batch_path << ": not a batch\n";
        return 2;
    }
    std::cout.flush(), std::cerr.flush(), std::fflush(nullptr);
    // Mesa's shader cache, for the render cases: the first that ends well leaves its cache as
    // the batch's template, and each later one starts from a fresh copy of it in its own
    // folder, so its shaders are not compiled again (most of a render's CPU) and what it writes
    // into its own cache reaches no later case. The batch is one tree's (the reference's or a
    // submission's, never both), so a case reads only what its own tree compiled: the batch's
    // jail lets its cases reach each other's folders anyway, so the cache gives the tree's code
    // no reach it did not have. Removed at the end (and by the grader after the batch): run
    // folders are kept (the reference cache), their shader caches are not.
    std::string shader_template;
    std::vector<std::string> shader_caches;
    // The gate (grader/grading.hpp, run_batch): the cases from gate.case on are given the
    // reference's data, which the grader puts in place, with gate.file, once every earlier case
    // has ended. Not there in 30 s: the batch ends, and the grader runs the rest one by one.
    const nlohmann::json gate = batch.value("gate", nlohmann::json::object());
    const std::size_t gate_case = gate.value("case", std::size_t(-1));
    std::size_t index = 0;
    for (const auto& entry : batch.at("cases")) {
        if (index++ == gate_case) {
            const std::string file = gate.at("file");
            const auto asked = std::chrono::steady_clock::now();
            while (::access(file.c_str(), F_OK) != 0) {
                if (std::chrono::steady_clock::now() - asked > std::chrono::seconds(30)) {
                    std::cerr << "probe: batch: the gate did not open\n";
                    return 2;
                }
                usleep(1000);
            }
        }
        const std::string dir = entry.at("dir");
        const bool render = is_render_case(dir + "/case.json");
        const std::string cache = dir + "/shader-cache";
        if (render) {
            std::error_code ec;
            std::filesystem::remove_all(cache, ec);
            if (!shader_template.empty())
                std::filesystem::copy(shader_template, cache, std::filesystem::copy_options::recursive, ec);
            shader_caches.push_back(cache);
        }
        const double cpu = entry.value("cpu_seconds", 10.0), wall = entry.value("wall_seconds", 20.0);
        const double memory = entry.value("memory_bytes", 2.0 * (1 << 30));
        const auto start = std::chrono::steady_clock::now();
        const pid_t pid = fork();
        if (pid < 0) {
            std::cerr << "probe: fork failed: " << std::strerror(errno) << "\n";
            return 2;  // the grader runs the remaining cases one by one
        }
        if (pid == 0) run_forked_case(dir, cpu, memory, render ? cache : "");
        setpgid(pid, pid);
        const CaseEnd end = wait_for_case(pid, start, wall);
        const nlohmann::json st = {{"exit_code", WIFEXITED(end.status) ? WEXITSTATUS(end.status) : -1},
                                   {"signal", WIFSIGNALED(end.status) ? WTERMSIG(end.status) : 0},
                                   {"wall_seconds", end.seconds},
                                   {"wall_timeout", end.timed_out}};
        const std::string text = st.dump();
        bumplab::write_file_atomic(dir + "/status.json", text.data(), text.size());
        if (render && shader_template.empty() && !end.timed_out && WIFEXITED(end.status) && WEXITSTATUS(end.status) == 0 &&
            std::filesystem::is_directory(cache))
            shader_template = cache;
    }
    for (const auto& cache : shader_caches) {
        std::error_code ec;
        std::filesystem::remove_all(cache, ec);
    }
    return 0;
}
#endif

}  // namespace

extern "C" int bumplab_probe_main(int argc, char** argv) {
    catch_memory_faults();
    std::string case_path, out_dir, batch_path;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--case") case_path = argv[i + 1];
        else if (a == "--out") out_dir = argv[i + 1];
        else if (a == "--batch") batch_path = argv[i + 1];
    }
    if (!batch_path.empty()) {
        try {
            return run_batch(batch_path);
        } catch (const std::exception& e) {
            std::cerr << "probe: batch: " << e.what() << "\n";
            return 2;
        }
    }
    if (case_path.empty() || out_dir.empty()) {
        std::cerr << "usage: " << argv[0] << " --case case.json --out DIR\n"
                  << "       " << argv[0] << " --batch batch.json\n";
        return 2;
    }
    if (!forbid_new_processes()) return 126;
    return run_case(case_path, out_dir);
}
