// The isolation module's API (grader/isolation/isolation.hpp) against real children, for every
// sandbox this build has: direct, and the Linux sandbox with and without its jail where it is
// built. Each must give a child the same verdicts (the self-check's direct run and a grading's
// sandboxed one say the same), and each view must show the child its files under their places.
// This executable is also the child (`--child WHAT`).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include "grader/isolation/isolation.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <thread>
#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#include <windows.h>
#else
#include <unistd.h>
extern char** environ;
#endif

#include "framework/platform.hpp"

namespace fs = std::filesystem;
namespace iso = grader::isolation;

namespace {

fs::path self;  // this executable, absolute (a path: its narrow string is not UTF-8 on Windows)

int child(const std::string& what, int argc, char** argv) {
#ifdef _WIN32
    _setmode(_fileno(stdout), _O_BINARY);  // "\n" as on POSIX, not "\r\n"
    char** const environment = _environ;
#else
    char** const environment = ::environ;
#endif
    if (what == "spin") {
        for (volatile unsigned long i = 0;; ++i) {
        }
    }
    if (what == "sleep") {
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    }
#ifdef _WIN32
    // raise(SIGSEGV) in Windows' C runtime exits with status 3; a crash is an exception.
    if (what == "segfault") RaiseException(EXCEPTION_ACCESS_VIOLATION, EXCEPTION_NONCONTINUABLE, 0, nullptr);
#else
    if (what == "segfault") std::raise(SIGSEGV);
#endif
    if (what == "exit-3") return 3;
    if (what == "eat") {  // memory until none is left: 4, probe_main's exit status for it
        for (int i = 0; i < 4096; ++i) {
            char* p = static_cast<char*>(std::malloc(16 << 20));
            if (!p) return 4;
            std::memset(p, 1, 16 << 20);
        }
        return 0;
    }
    if (what == "big-file" && argc == 4) {  // 4 MiB into argv[3]
        std::ofstream out(argv[3], std::ios::binary);
        for (int i = 0; i < 4 && out; ++i) out << std::string(1 << 20, 'x');
        return out ? 0 : 1;
    }
    if (what == "flood") {
        const std::string line(1000, 'x');
        for (int i = 0; i < 10000; ++i) std::printf("%05d%s\n", i, line.c_str());
        return 0;
    }
    if (what == "environment") {
        for (char** e = environment; *e; ++e) std::printf("%s\n", *e);
        return 0;
    }
    if (what == "read-write" && argc == 5) {  // read argv[3], write argv[4]
        std::ifstream in(argv[3]);
        std::string text;
        std::getline(in, text);
        std::ofstream out(argv[4]);
        out << "read: " << text << "\n";
        return in && out ? 0 : 1;
    }
    if (what == "fill" && argc == 4) {  // files in argv[3] until the quota stops it
        for (int i = 0;; ++i) {
            std::ofstream out(std::string(argv[3]) + "/f" + std::to_string(i));
            out << std::string(1 << 20, 'x');
            if (!out) return 1;
        }
    }
    return 0;
}

struct Folder {
    std::string path;
    Folder() {
        static int made = 0;
        // A space and non-ASCII letters: a student's temporary folder may have both (Windows
        // names it after the user).
        const fs::path t = fs::temp_directory_path() /
                           bumplab::path_from_utf8("bumplab-isolation-test Grüße-" + std::to_string(bumplab::process_id()) + "-" +
                                                   std::to_string(++made));
        fs::remove_all(t);
        REQUIRE(fs::create_directory(t));
#ifndef _WIN32
        chmod(t.c_str(), 0711);
#endif
        path = bumplab::utf8_from_path(t);
    }
    ~Folder() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

// Every sandbox this build has and that works here.
std::vector<std::string> choices() {
    std::vector<std::string> c = {"direct"};
    if (iso::linux_sandbox_built()) c.insert(c.end(), {"rlimits", ""});
    return c;
}

// One run of `what` through a sandbox, in a view holding this executable as "bin/child".
struct Run {
    Folder scratch;
    std::unique_ptr<iso::Sandbox> sandbox;
    std::unique_ptr<iso::View> view;
    std::string exe, out;
    explicit Run(const std::string& choice) : sandbox(iso::make_sandbox({choice})) {
        sandbox->scratch_made(bumplab::path_from_utf8(scratch.path));
        view = sandbox->view(bumplab::path_from_utf8(scratch.path) / "views" / "one");
        // A copy of this executable that a child's uid may run (the build may be closed to it).
#ifdef _WIN32
        const std::string name = "child.exe";  // CreateProcessW adds no extension
#else
        const std::string name = "child";
#endif
        const fs::path copy = bumplab::path_from_utf8(scratch.path) / name;
        fs::copy_file(self, copy);
#ifndef _WIN32
        chmod(copy.c_str(), 0755);
#endif
        exe = view->file("bin/" + name, copy);
        out = view->writable("run", bumplab::path_from_utf8(scratch.path) / "run");
    }
    iso::RunResult operator()(const std::vector<std::string>& args, const iso::Limits& lim = {}) {
        std::vector<std::string> argv = {exe, "--child"};
        argv.insert(argv.end(), args.begin(), args.end());
        return sandbox->run({argv, view.get(), out, {"BUMPLAB_TEST=1"}, lim});
    }
};

}  // namespace

TEST_CASE("every sandbox: the same verdicts for an exit status, a crash, the CPU and wall limits") {
    for (const std::string& choice : choices()) {
        CAPTURE(choice);
        Run run(choice);
        CHECK(run({"ok"}).verdict == iso::Verdict::ok);
        const iso::RunResult three = run({"exit-3"});
        CHECK(three.verdict == iso::Verdict::failed_exit);
        CHECK(three.exit_code == 3);
        const iso::RunResult crash = run({"segfault"});
        CHECK(crash.verdict == iso::Verdict::crashed);
        CHECK(crash.signal == SIGSEGV);
        CHECK(iso::describe(crash, {}).find("SIGSEGV") != std::string::npos);
        iso::Limits cpu;
        cpu.cpu_seconds = 1, cpu.wall_seconds = 10;
        CHECK(run({"spin"}, cpu).verdict == iso::Verdict::timed_out_cpu);
        iso::Limits wall;
        wall.wall_seconds = 0.5;
        const iso::RunResult slept = run({"sleep"}, wall);
        CHECK(slept.verdict == iso::Verdict::timed_out_wall);
        CHECK(slept.wall_seconds < 5);
    }
}

TEST_CASE("every sandbox: the same verdicts for the memory and file-size limits") {
    for (const std::string& choice : choices()) {
        CAPTURE(choice);
        Run run(choice);
        iso::Limits memory;
        memory.address_space_bytes = 512LL << 20;
        const iso::RunResult ate = run({"eat"}, memory);
        CHECK_MESSAGE(ate.verdict == iso::Verdict::out_of_memory, iso::describe(ate, memory));
        iso::Limits file;
        file.file_size_bytes = 1 << 20;
        const iso::RunResult wrote = run({"big-file", run.out + "/big.bin"}, file);
        CHECK_MESSAGE(wrote.verdict == iso::Verdict::output_too_large, iso::describe(wrote, file));
    }
}

TEST_CASE("every sandbox: output kept head and tail; the disk quota over all the child's folders") {
    for (const std::string& choice : choices()) {
        CAPTURE(choice);
        Run run(choice);
        iso::Limits lim;
        lim.output_keep_bytes = 4096;
        const iso::RunResult flood = run({"flood"}, lim);
        REQUIRE(flood.verdict == iso::Verdict::ok);
        CHECK(flood.output.size() < 4200);
        CHECK(flood.output.rfind("00000x", 0) == 0);
        CHECK(flood.output.find("bytes elided") != std::string::npos);
        CHECK(flood.output.find("xxxx\n") != std::string::npos);
        iso::Limits quota;
        quota.disk_bytes = 8 << 20, quota.wall_seconds = 20;
        const iso::RunResult fill = run({"fill", run.out}, quota);
        CHECK(fill.verdict == iso::Verdict::output_too_large);
        CHECK(fill.over_disk_quota);
    }
}

TEST_CASE("every sandbox: a view's files at their places, its folder writable; the fixed environment") {
    bumplab::set_environment("BUMPLAB_TEST_SECRET", "do-not-leak-4711");
    const std::string path_variable = iso::child_environment({}).front();  // PATH=/usr/bin:/bin on POSIX
    for (const std::string& choice : choices()) {
        CAPTURE(choice);
        Run run(choice);
        const fs::path given = bumplab::path_from_utf8(run.scratch.path) / "given.txt";
        std::ofstream(given) << "the task's input\n";
        const std::string in = run.view->file("in/given.txt", given);
        const iso::RunResult r = run({"read-write", in, run.out + "/answer.txt"});
        REQUIRE_MESSAGE(r.verdict == iso::Verdict::ok, iso::describe(r, {}) << ": " << r.output);
        std::ifstream answer(bumplab::path_from_utf8(run.scratch.path) / "run" / "answer.txt");
        std::string line;
        std::getline(answer, line);
        CHECK(line == "read: the task's input");
        const iso::RunResult env = run({"environment"});
        REQUIRE(env.verdict == iso::Verdict::ok);
        CAPTURE(env.output);
        CHECK(env.output.find("do-not-leak-4711") == std::string::npos);
        CHECK(env.output.find(path_variable + "\n") != std::string::npos);
        CHECK(env.output.find("BUMPLAB_TEST=1\n") != std::string::npos);
        // A temporary folder of its own where /tmp is the machine's (every sandbox but the jail).
        if (run.sandbox->kind() != "bubblewrap")
            CHECK(env.output.find("TMPDIR=" + bumplab::utf8_from_path(bumplab::path_from_utf8(run.scratch.path) / "tmp" / "")) !=
                  std::string::npos);
    }
}

TEST_CASE("direct says what it is: no isolation, so a grading of others' code must be told to use it") {
    const auto direct = iso::make_sandbox({"direct"});
    CHECK(direct->kind() == "direct");
    CHECK_FALSE(direct->isolates());
    CHECK(direct->note().find("no sandbox") != std::string::npos);
    CHECK_THROWS_WITH_AS(iso::make_sandbox({"chroot"}), doctest::Contains("no such sandbox"), std::exception);
    if (iso::linux_sandbox_built()) CHECK(iso::make_sandbox({"rlimits"})->kind() == "limits");
}

int main(int argc, char** argv) {
#ifdef _WIN32
    wchar_t module[MAX_PATH];
    GetModuleFileNameW(nullptr, module, MAX_PATH);
    self = fs::path(module);
#else
    self = fs::canonical("/proc/self/exe");
#endif
    if (argc >= 3 && std::strcmp(argv[1], "--child") == 0) return child(argv[2], argc, argv);
    doctest::Context context(argc, argv);
    return context.run();
}
