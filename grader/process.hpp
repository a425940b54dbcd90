// Running untrusted programs (student compiles and probes) with limits, and naming the outcome.
//
//   grader::Limits lim;                 // CPU 10 s, wall 20 s, 2 GiB address space, ...
//   grader::Jail jail;                  // what the child may see (bubblewrap), if it works here
//   jail.enabled = grader::jail_works();
//   jail.read_only = {"/path/bin", ...}, jail.writable = {"run-folder"};
//   grader::RunResult r = grader::run({"/path/probe", "--case", "c.json"}, "run-folder", {}, lim, jail);
//   if (r.verdict != grader::Verdict::ok) std::cout << grader::describe(r, lim);
//
// The child gets its own process group (the whole group is killed on timeout), rlimits set
// before exec (CPU, address space, file size, processes, open files, no core dumps), stdin
// from /dev/null, and stdout+stderr captured to an unlinked file of which the head and the
// tail are kept. With a jail it runs inside bubblewrap: no network, a read-only /usr, only the
// listed paths, a private /tmp, an unprivileged uid of its own (docs/grader.md, "The sandbox").
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace grader {

struct Limits {
    double cpu_seconds = 10;
    double wall_seconds = 20;
    long long address_space_bytes = 2LL << 30;  // llvmpipe needs a few hundred MiB
    long long file_size_bytes = 64LL << 20;
    long long processes = 256;  // counted per uid: a jailed child gets a uid of its own
    long long open_files = 256;
    std::size_t output_keep_bytes = 8192;  // head and tail, each half of this
    double idle_seconds = 20;  // with a progress counter: killed when it stays still this long
};

// The filesystem and network view of a jailed child: nothing of the host's filesystem exists
// there except /usr (read-only), the loader's files and /etc/alternatives, a private /tmp
// (tmp_bytes), a minimal /dev and /proc, and the paths below. A grading's children get theirs
// from a grader::View (grader/view.hpp), which binds one folder of its own at /bumplab.
struct Jail {
    bool enabled = false;                   // bubblewrap; otherwise limits (and the uid) only
    std::vector<std::string> read_only;     // files or folders, bound read-only at the same place
    std::vector<std::string> writable;      // folders, bound read-write at the same place
    // (place inside, host path): bound at another place, read-only or read-write.
    std::vector<std::pair<std::string, std::string>> read_only_at, writable_at;
    // Student code: as root, a uid of its own (child_uid()), with or without bubblewrap, which
    // owns the writable folders. The reference's own runs keep the grader's uid.
    bool own_uid = false;
    long long disk_bytes = 256LL << 20;     // all writable folders together, watched (jail or not)
    long long tmp_bytes = 128LL << 20;      // the private /tmp (memory)
};

// The uid a child started from this thread runs as (root: 1000000 + the thread's id, which
// is unique among live threads; otherwise the grader's own uid). A View gives that uid, as
// its group, the right to read its folder.
unsigned child_uid();

// Whether bubblewrap works here: checked once per process by running /usr/bin/true through a
// jail. BUMPLAB_SANDBOX=rlimits forces the fallback (limits and process groups only).
bool jail_works();
// One sentence for the report: which sandbox the probes ran in, and why.
std::string sandbox_note();

// BUMPLAB_PROBE_LIMITS="cpu=2,wall=4,memory=768" (seconds, seconds, MiB) sets the probes'
// limits (the hostile corpus uses it, so its endless loops and memory hogs end sooner; this
// machine touches memory at about 250 MiB/s); unset, the limits stay as given.
void apply_limit_overrides(Limits& limits);

enum class Verdict { ok, failed_exit, crashed, timed_out_cpu, timed_out_wall, out_of_memory, output_too_large, could_not_start };

struct RunResult {
    Verdict verdict = Verdict::could_not_start;
    int exit_code = -1;
    int signal = 0;
    bool over_disk_quota = false;  // output_too_large because its folder grew past disk_bytes
    double wall_seconds = 0;
    std::string output;  // head ... tail of stdout and stderr together
};

// The whole environment of every child the grader starts, compiles and probes, the
// reference's and the student's alike: nothing of the grader's own environment is inherited,
// so student code cannot read a token, a key or the instructor's paths (HOME, PWD) from it,
// and the reference and the student's runs see the same. It is PATH=/usr/bin:/bin,
// LANG=C.UTF-8, HOME=/tmp and TMPDIR=/tmp; then, from the grader's environment, only the
// variables that choose the renderer (BUMPLAB_BACKEND, BUMPLAB_EGL_PLATFORM: a course that
// picks one gets it in every run, docs/architecture.md); then `extra` ("NAME=value", which
// replaces a variable of the same name).
std::vector<std::string> child_environment(const std::vector<std::string>& extra);

// Runs argv[0] with child_environment(env) in `workdir`. With a
// `progress` counter (polled every 10 ms: a batch of probes counts the cases it finished),
// the child is also stopped as timed out when the counter stays still for idle_seconds.
RunResult run(const std::vector<std::string>& argv, const std::string& workdir,
              const std::vector<std::string>& env, const Limits& limits, const Jail& jail = {},
              const std::function<long()>& progress = {});

// The verdict of a child that exited with `exit_code` (or was killed by `signal`, non-zero),
// given whether it ran past its wall-clock limit; result.wall_seconds and over_disk_quota
// are read. Shared by run() and the probes' batches (grader_main.cpp), whose parent reports
// each case's end in the same terms.
void classify(RunResult& result, int exit_code, int signal, bool wall_timeout, const Limits& limits,
              bool start_failed = false);

// "crashed (SIGSEGV, segmentation fault)", "timed out (CPU limit 10 s)", ...
std::string describe(const RunResult& r, const Limits& limits);

// The first and last `keep / 2` bytes of the file open as `fd` (the elision marked), read
// without loading a flood into memory: a child's captured output.
std::string read_head_tail(int fd, std::size_t keep);

// Keeps the first and last `keep / 2` bytes of `text`, marking what was elided.
std::string head_tail(const std::string& text, std::size_t keep);

}  // namespace grader
