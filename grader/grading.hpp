// The grader's shared types (the command line is grader_main.cpp). Grading is four steps, each
// a unit of its own with its tests beside it:
//   plan     grading_plan.hpp     which tests share a run, views, waves, batches (pure)
//   run      grading_grade.cpp    LabGrading: a lab's waves, their batches and probe runs;
//            grading_probes.cpp   one probe run or batch (views, the gate, verdicts);
//            grading_stage.cpp    staging a submission and compiling its labs;
//            grading_reference.*  the reference's outputs (shipped data, the cache)
//            grading_store.*      the stored runs (keys, entries); grading_stored.cpp and
//                                 grading_judged.cpp use them for runs, compiles, lab results
//   score    grading_score.hpp    metrics against the rubric: verdicts and points (pure)
//   report   report.hpp           results.json, report.html, the summary
// Below them: grading_config.cpp (the build's configuration and the rubrics),
// grading_settings.cpp (the environment, read once), isolation/ (how a child is run).
#pragma once
#include <cstdint>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <iostream>
#include <map>
#include <set>
#include <mutex>
#include <optional>
#include <sstream>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <sys/stat.h>
#include <thread>
#include <fcntl.h>
#ifdef _WIN32
#include <io.h>
#ifndef NOMINMAX
#define NOMINMAX  // std::min and std::max, not windows.h's macros
#endif
#include <windows.h>
#else
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>
#endif

#include <nlohmann/json.hpp>

#include "framework/error.hpp"
#include "framework/image.hpp"
#include "framework/platform.hpp"
#include "grader/metrics.hpp"
#include "grader/outputs.hpp"
#include "grader/grading_plan.hpp"
#include "grader/grading_store.hpp"
#include "grader/isolation/isolation.hpp"
#include "grader/report.hpp"
#include "grader/untrusted.hpp"

namespace grader {

namespace fs = std::filesystem;
using nlohmann::json;
// The isolation module's words (grader/isolation/isolation.hpp): how a child is run is its own.
using isolation::classify;
using isolation::describe;
using isolation::head_tail;
using isolation::Limits;
using isolation::RunResult;
using isolation::Verdict;
using isolation::View;

// body(0) ... body(n - 1) on up to `threads` threads (this one among them), each index once,
// taken in order as threads come free. The lowest index's exception, if any, is rethrown once
// every thread has stopped (the other indexes still run).
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body);

struct LabInfo {
    std::string folder, id, scene_dir, probe, probe_lib;  // probe_lib: liblabNN_probe.so (.dll)
    std::string rubric;  // scenes/NN-topic/rubric.json, or a copy a test grades with
    std::vector<std::string> files, uses;
    std::string code_import;  // Windows: the stubs' liblabNN_code.dll.a, which a lab using this one links
};

// A lab's compiled code as its probe's loader looks for it (cmake/AddLab.cmake builds the
// stubs' and the reference's, the grader a submission's), and the programs' file names:
// liblabNN_code.so on Linux; liblabNN_code.dll and NAME.exe on Windows.
#ifdef _WIN32
inline std::string code_library(const std::string& id) { return "liblab" + id + "_code.dll"; }
inline const std::string kProgramSuffix = ".exe";
#else
inline std::string code_library(const std::string& id) { return "liblab" + id + "_code.so"; }
inline const std::string kProgramSuffix = "";
#endif

// `dir` closed to other users (`mode` 0700, or 0711: passable, not listable): chmod on POSIX,
// false where it failed; on Windows nothing (folders have ACLs; there the grader's children
// are the direct sandbox's, which run as the grader's user anyway), true.
bool private_folder(const fs::path& dir, int mode);


struct Config {
    std::string source_dir, build_dir, cxx, core_lib, solution_lib_dir, student_lib_dir;
    std::vector<std::string> core_link;  // what core_lib needs, after it on the link line (-lstb, libz)
    std::vector<std::string> link_flags;  // the linker to use (-fuse-ld=gold where it works)
    std::string pch;  // grader/student_pch.hpp as built, with its .gch beside it (empty: none)
    std::vector<std::string> include_dirs;
    std::vector<std::string> system_include_flags;  // -isystem GLM's folder, where the compiler does not look itself
    std::vector<std::string> cxx_flags;  // the build's choice of C++ library (-stdlib=libc++), the probe's
    std::vector<LabInfo> labs;
};

Config load_config(const std::string& path);
// What a compile's and a probe's environment add to the fixed one (isolation.hpp,
// child_environment): on Windows PATH with the compiler's folder first, where MSYS2 keeps the
// DLLs that its g++'s programs (cc1plus.exe: libgmp, libisl...) and a build's programs
// (libstdc++, glfw3.dll) load; elsewhere nothing.
std::vector<std::string> windows_path(const Config& cfg);
// A path given to the grader (UTF-8) as its strings hold paths: itself on POSIX; on Windows
// a path with a non-ASCII letter by its short name where the file system has one
// (grading_config.cpp says why).
std::string native_path(const std::string& utf8);

// What the grader's environment says, read once (read_settings, grading_config.cpp) into the
// options of a run; nothing else of the grader reads an environment variable.
struct Settings {
    std::string sandbox;          // BUMPLAB_SANDBOX: "" (the best one here), "rlimits", "direct"
    // BUMPLAB_PROBE_LIMITS="cpu=2,wall=12,memory=768" (seconds, seconds, MiB): every probe's
    // limits (the hostile corpus, so its endless loops and memory hogs end sooner); 0: as given.
    double probe_cpu = 0, probe_wall = 0, probe_memory_mib = 0;
    bool keep_work = false;       // BUMPLAB_KEEP_WORK=1: the scratch folder and the views kept
    std::string reference_cache;  // BUMPLAB_REFERENCE_CACHE: another cache folder (the bench's cold one)
    std::string run_store;        // BUMPLAB_RUN_STORE: another folder for the stored runs, or "off"
    bool views = true;            // BUMPLAB_VIEWS=0: every render case a run of its own (test_views.py)
    std::string grade_submission, grade_out;  // BUMPLAB_GRADE_SUBMISSION, BUMPLAB_GRADE_OUT (grade-batch)
    std::string grade_list;       // BUMPLAB_GRADE_LIST: grade-stored's list of submissions (grade-batch)
};
// Reads them through `get` (std::getenv in main()); a value it cannot use is a bumplab::Error
// naming the variable and what it may be.
Settings read_settings(const std::function<const char*(const char*)>& get);

// Where one grading's time went, written to OUT/timings.json (docs/performance.md): seconds
// per stage, and how the probes ran.
struct Timings {
    std::mutex mutex;
    std::map<std::string, double> seconds;  // "unpack", "compile", "lab 01", "report", ...
    int batches = 0, cases_in_batches = 0, cases_alone = 0;
    int cases_stored = 0, cases_reused = 0, compiles_reused = 0, labs_reused = 0;  // the stored runs (grading_store.hpp)
    void add(const std::string& stage, double s) {
        std::lock_guard<std::mutex> lock(mutex);
        seconds[stage] += s;
    }
};

// One run of the grader (a grading, a self-check, the reference data): what every step is
// given, instead of globals. The scratch folder is in the system's temporary folder (mode 0711:
// a student uid of the fallback can reach the folders below that are its own, and list none):
// the staged submission, the compiles, the probes' views and run folders. Student processes
// see only their views, and the paths they see name no folder of the instructor's. Made by
// main(), removed when it ends (kept with BUMPLAB_KEEP_WORK=1, and then named on stderr).
struct Work {
    const Config& cfg;
    const Settings& settings;
    isolation::Sandbox& sandbox;
    fs::path root{};  // the scratch folder
    std::atomic<long> views{0};
    Timings timings{};
    // The submission's outputs read so far, against the grading's cap (untrusted::Caps).
    std::atomic<std::uint64_t> outputs_spent{0};
    // Asked once per run (renderer_identity, build_identity).
    std::mutex identity_mutex{};
    std::string renderer{};
    std::map<std::string, std::string> builds{};
    std::map<std::string, std::string> digests{};  // file -> its SHA-256 (file_digest)
    // The stored runs (grading_store.hpp), opened by grade(); off for the self-check.
    std::shared_ptr<const RunStore> store = std::make_shared<const RunStore>(RunStore::off("not opened"));
    // A grading from stored runs alone (grade-stored, grade-batch's regrade in one process):
    // no child runs (no compile, no probe, the reference's neither: its cache serves). One that
    // would need one sets needs_run instead, stores nothing, and is discarded: the submission
    // is graded again by a grader of its own.
    bool stored_only = false;
    std::atomic<bool> needs_run{false};
    // Whether this grading may store what it made (not once a run or compile was left out).
    bool may_store() const { return !needs_run.load(); }

    fs::path next_view(const std::string& what) { return root / "views" / (what + "-" + std::to_string(views++)); }
    std::unique_ptr<View> view(const std::string& what) { return sandbox.view(next_view(what)); }
};

std::string read_file(const fs::path& p);

void write_text(const fs::path& p, const std::string& text);

// "" when the file system holding `dir` has room left, else what is wrong with it. Graded on
// a full disk, a compile or a probe fails for want of space (ENOSPC, or a file it could not
// finish) and the verdict would blame the student: such a result is refused as a whole.
std::string disk_full(const fs::path& dir);

// FNV-1a, 64 bits: a stable cache key (not a security measure: the cache is the grader's own).
std::uint64_t fnv(const std::string& s, std::uint64_t h = 1469598103934665603ull);

std::string hex(std::uint64_t v);


// A rubric that cannot be used: the instructor's file, not the submission. The grader exits
// 2 for it (a usage error), naming the file, the test and what is wrong.
struct RubricError : bumplab::InputError {
    using bumplab::InputError::InputError;
};

// Reads and checks a lab's rubric (docs/grader.md, "Rubrics"): every key against the keys the
// grader reads (grader/rubric_schema.hpp: presence, type, allowed values; a key it does not know
// is refused by name), every threshold beside its tolerance_note, and every test a key names,
// so that a mistake in the file stops grading at once with its place named, instead of turning
// into a "grader error" for every submission or grading silently with a default.
std::vector<RubricTest> load_rubric(const LabInfo& lab);

// The tests a student's self-check can run: public, run on the student's code, and needing no
// other test's outputs (their reference data is shipped in grader/reference).
bool self_checkable(const RubricTest& t);

struct Stage {
    // lab folder -> the stub's given functions the submission changed ("main() in normalize.frag")
    std::map<std::string, std::vector<std::string>> given_changed;
    std::vector<std::string> ignored;
    std::size_t taken = 0;  // files taken from the submission (0: an empty submission)
};

// A submission the grader cannot read is refused as a whole: graded, its unreadable files
// would count as the stubs and the student would get a silent zero.
[[noreturn]] void unreadable(const fs::path& p, const std::string& why);

fs::path find_labs_root(const fs::path& submission);

// The headers a lab's compile may include, relative to source_dir: the lab's header
// (scenes/NN-topic/labNN.hpp), those of the labs it uses and the precompiled header's
// (grader/student_pch.hpp), and what they include, found as the compiler would; nothing else
// of the repository. tangents/tangents.hpp and mikktspace.hpp (the reference's generators,
// which the student kit leaves out) are not among them: no lab header includes them.
std::vector<std::string> compile_headers(const Config& cfg, const LabInfo& lab);

// Stages the submission's files of `labs` into `work` (labs/NN-topic/, the given code's
// changes, what was not taken). Then each lab is compiled (compile_staged_lab, the largest
// sources first: compile_order), and graded once its compile and those of the labs it uses
// have ended (grade() in grading_grade.cpp).
Stage stage_submission(Work& w, const std::vector<LabInfo>& labs, const fs::path& submission, const fs::path& work);
// Indexes into `labs`, the most bytes of staged .cpp first: the last compile to end is a short one.
std::vector<std::size_t> compile_order(const std::vector<LabInfo>& labs, const fs::path& work);
// The staged lab compiled in its jail into work/lib/liblabNN_code.so: "" or the compiler's words.
std::string compile_staged_lab(Work& w, const LabInfo& lab, const fs::path& work);

struct ProbeRun {
    bool ok = false;
    std::string verdict, log;
    // Shared, never copied: a run's outputs are read once (and counted once against the
    // grading's cap, untrusted::Caps), however many tests and maps hold the run.
    std::shared_ptr<const grader::ProbeOutputs> outputs = std::make_shared<const grader::ProbeOutputs>();
    fs::path dir;
    // An output read from a file of another name: a test's "render" from a run of several
    // views is that run's "render-K" (grader/grading_grade.cpp). Output -> file stem.
    std::map<std::string, std::string> renamed;
};

double since(std::chrono::steady_clock::time_point t);

// One probe run: a test case of a lab, for a tree (its lab folder and libraries), into `dir`.
struct ProbeJob {
    const LabInfo* lab = nullptr;
    json case_spec;
    std::string lab_dir;
    std::vector<std::string> lib_dirs;
    std::map<std::string, std::string> inputs;
    fs::path dir;
    std::vector<std::string> extra_env;
    bool untrusted = false;  // the submission's code runs in it (not the reference's)
    // Run-time files of the lab (name -> host path) in place of lab_dir's: a case's
    // "student_files", the submission's shaders in a run of the reference's code.
    std::map<std::string, std::string> lab_files;
};

grader::Limits probe_limits(const Work& w, const ProbeJob& job);

// A scene folder's run-time files (shaders, textures), relative to it: not its sources.
std::vector<std::string> scene_files(const fs::path& dir);

// One probe process (a case, or a batch of one tree's cases) staged in a view of its own
// (grader/isolation/isolation.hpp): what it sees, and how it is started.
struct ProbeStage {
    std::unique_ptr<grader::View> view;
    std::string probe;             // the probe executable, as the child knows it
    std::vector<std::string> env;  // its environment (grader::child_environment adds the rest)
    std::vector<std::string> dirs; // each job's run folder, as the child knows it
    bool untrusted = false;
    // The inputs of the jobs from `gate` on, put in the view only when the gate opens
    // (run_batch): (place in the view, source file).
    std::vector<std::pair<std::string, fs::path>> gated_inputs;
};

// The sandbox of a probe (docs/grader.md, "The sandbox"): /bumplab/probe and, in
// /bumplab/lib, the probe's library and the lab's code (for each lab it loads, from the first
// of the job's library folders that has it: the submission's, then the stubs'); its scenes'
// run-time files in /bumplab/scenes/NN-topic; the lab folder's files in /bumplab/lab; job
// K's input files in /bumplab/in/K and its run folder, the only one it writes, at
// /bumplab/run/K. Nothing else of the build, the repository or the output.
// The inputs of jobs from `gate` on are not put in the view yet (ProbeStage::gated_inputs).
// The environment every probe gets besides its view's paths ("NAME=value"): Mesa's settings,
// part of the reference cache's key (renderer_identity).
const std::vector<const char*>& probe_settings();
ProbeStage stage_probe(Work& w, const std::vector<ProbeJob>& jobs, std::size_t gate = SIZE_MAX);

// "your code tried to run a program (execve): not allowed while grading", from the line
// the probe's system call filter writes (grader/isolation/syscall_filter.cpp); "" when there is none.
std::string blocked_call_verdict(const std::string& log);

// How the probe ended, in the feedback's words, and its outputs read back as untrusted data.
ProbeRun finish_probe(Work& w, const ProbeJob& job, const grader::RunResult& r, const grader::Limits& lim);

// Probe runs done ahead, in batches (run_batch), by their folder; a run found here is
// not run again.
using Prefetched = std::map<std::string, grader::RunResult>;

ProbeRun run_probe(Work& w, const ProbeJob& job, const Prefetched* done = nullptr);

ProbeRun run_probe(Work& w, const LabInfo& lab, const json& case_spec, const std::string& lab_dir,
                   const std::vector<std::string>& lib_dirs, const std::map<std::string, std::string>& inputs,
                   const fs::path& dir, const std::vector<std::string>& extra_env = {});

// Runs `jobs` (one lab, one tree: the same probe, libraries and environment) in one probe
// process, each case in a child of its own (probe_main.cpp, --batch): the libraries load
// once instead of once per case, which is most of a probe's start-up. Each case keeps its
// own CPU, memory and wall-clock limits and its own folder, log and verdict; the batch as a
// whole runs in one jail that sees what all its cases see and writes only their folders.
// A case the batch did not finish (the probe process died, or stopped making progress) is
// not in the result: the caller runs it on its own, as before.
//
// `gate`: the jobs from this index on are the submission's cases given the reference's data
// (given_reference_data), the jobs before it its other cases. Every case of a batch can read
// every other's inputs and write every other's run folder (one jail, one process that loaded
// the lab's code), so the gated cases' inputs are put in the view only once every case before
// the gate has ended and its run folder has been copied out of the jail's reach; the batch's
// process waits for the gate (/bumplab/gate) before it starts the first gated case, and the
// copies are what is judged. Nothing of the reference's data reaches a case before the gate,
// nor anything a later case does its results.
void run_batch(Work& w, const std::vector<ProbeJob>& jobs, Prefetched& done,
               std::mutex& mutex, std::size_t gate = SIZE_MAX);

// How a batch's case ended, from what its run folder holds (status.json, log.txt): none when
// the status is missing or malformed, or the folder is past its quota (a case not run, which
// runs again on its own).
std::optional<grader::RunResult> batch_result(const Work& w, const ProbeJob& job);

std::string renderer_identity(Work& w);

// What else makes a lab's reference outputs, besides the solution's files: the probe (the
// framework and the scene's code are linked into it), the solution libraries it loads (its
// lab's and those of the labs it uses) and the files its scenes read at run time (shaders,
// textures), as a hash. A course that edits a scene or the framework gets new references, not
// a cache entry that the students' renders, made by the new probe, no longer match.
std::string build_identity(Work& w, const LabInfo& lab);
// What makes a lab's compile but its sources (grading_stage.cpp), asked once a process.
std::string compile_identity(Work& w, const LabInfo& lab);

struct Options;

// --- the stored runs (docs/grader.md, "Stored runs"; the store itself is grading_store.hpp) --

// The store a grading uses: BUMPLAB_RUN_STORE's folder, or build/grader/run-store; off for the
// self-check, with BUMPLAB_RUN_STORE=off, and where the sandbox leaves student code the
// grader's own reach (direct, or the Linux sandbox without the jail and not as root).
std::shared_ptr<const RunStore> open_store(const Work& w, const Options& opt);
// A file's SHA-256, read once per grading (the libraries the probes load).
std::string file_digest(Work& w, const fs::path& file);
// What the grader's own executable is (FNV of its bytes, once per grading): its code decides
// what a probe is given and how a case's folder is laid out.
std::string grader_identity(Work& w);
// The key of a probe run of the submission's (its code, or the reference's code on its data):
// the grader, the renderer, the probe and what it loads and reads (build_identity), the
// sandbox and the limits, the case, its inputs' bytes, the lab folder's files and the bytes of
// every lab library it loads. "" for a run of the reference's own (the reference cache keeps
// those) and where the store is off.
std::string run_key(Work& w, const ProbeJob& job);
// Before a batch runs: its cases whose run is stored are copied into their folders, put in
// `done` as the batch would have, and taken out of `jobs` (`gate` moved to match).
void take_stored(Work& w, std::vector<ProbeJob>& jobs, std::size_t& gate, Prefetched& done, std::mutex& mutex);
// After it: each of its cases that ended by itself (an exit or a crash: not a limit, which
// the machine's load decides) is stored, when its folder is a plain tree.
// Returns how many of the submission's cases it did not store.
int store_runs(Work& w, const std::vector<ProbeJob>& jobs, const Prefetched& done, std::mutex& mutex);
// A lab's judged results (grading_judged.cpp), stored when every one of the submission's runs of
// the lab was: the key of what they depend on (the grader, the renderer, the probe's build, the
// sandbox and settings, the rubric's tests, the compile's outcome, the libraries loaded, the
// submission's and the solution's files of the lab and the labs it uses); "" where the store is
// off. stored_results copies their pictures into OUT/images.
std::string lab_key(Work& w, const LabInfo& lab, const std::vector<RubricTest>& tests, const std::string& compile_error);
std::optional<std::vector<TestResult>> stored_results(Work& w, const std::string& key, const fs::path& out);
void store_results(Work& w, const std::string& key, const std::vector<TestResult>& results, const fs::path& out);

// --- grading ---------------------------------------------------------------------------------

struct Options {
    std::string config, submission, out;
    std::set<std::string> labs;  // empty: all
    bool public_only = false;
    bool no_sandbox = false;  // --no-sandbox: grade others' code in a sandbox that does not isolate it
    int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
    std::string shipped_reference;
};

bool selected(const Options& o, const LabInfo& lab);

grader::Report grade(Work& w, const Options& opt);


// Measures what the render thresholds must absorb: each render test's reference against the
// same reference drawn with other llvmpipe thread counts and with softpipe (another
// rasterizer of the same Mesa), at the test's own pixel tolerance and at zero.
int calibrate(Work& w);

}  // namespace grader
