// The direct sandbox (grader/isolation/isolation.hpp): the child runs as the grader's own
// user, with the limits, a session of its own, the fixed environment and its view's folder,
// and nothing more: no jail, no uid of its own, nothing closed. It is the self-check's where
// the Linux sandbox is not built (a student's Windows or macOS machine): the student's own
// code on the student's own machine, which can read what the student can anyway. Its
// verdicts are the Linux sandbox's: the same limits, the same exit statuses and the same
// classify(); the probes' system call filter is the probe's own (syscall_filter.hpp), where
// the probe was built with it.
#include <csignal>
#ifndef _WIN32
#include <sys/wait.h>
#endif

#include "framework/platform.hpp"
#include "grader/isolation/process.hpp"

namespace fs = std::filesystem;

namespace grader::isolation {

namespace {

// The verdict of the ended child, from waitpid's status on POSIX. On Windows from its exit
// code and the limits run_process() enforced: a process that an exception ended exits with
// the exception's NTSTATUS (0xC0000005, an access violation, is SIGSEGV's case), which is
// named by the signal POSIX would have sent. abort() in Windows' C runtime exits with status
// 3, which is a failed exit there, not a crash.
void judge(RunResult& result, const Ended& end, const Limits& limits) {
    const bool timed_out = end.wall_timeout || end.idle_timeout;
#ifdef _WIN32
    const unsigned long code = end.exit_code_windows;
    int signal = 0;
    if (code == 0xC0000005ul || code == 0xC00000FDul || code == 0xC0000006ul) signal = SIGSEGV;
    else if (code == 0xC000001Dul || code == 0xC0000096ul) signal = SIGILL;
    else if (code == 0xC0000094ul || (code >= 0xC000008Dul && code <= 0xC0000093ul)) signal = SIGFPE;
    else if (code == 0xC0000409ul || code == 0x40000015ul) signal = SIGABRT;  // fast fail, abort's
    else if (code >= 0xC0000000ul) signal = SIGSEGV;  // any other exception: a crash
    classify(result, signal ? -1 : int(code & 0xFF), signal, timed_out, limits);
    if (timed_out) return;
    if (end.cpu_timeout) result.verdict = Verdict::timed_out_cpu;
    else if (end.out_of_memory) result.verdict = Verdict::out_of_memory;
    else if (end.file_too_large) result.verdict = Verdict::output_too_large;
    if (end.cpu_timeout || end.out_of_memory || end.file_too_large) result.signal = 0, result.exit_code = -1;
#else
    const int signal = WIFSIGNALED(end.status) ? WTERMSIG(end.status) : 0;
    classify(result, signal ? -1 : WEXITSTATUS(end.status), signal, timed_out, limits);
#endif
}

class Direct final : public Sandbox {
public:
    std::string kind() const override { return "direct"; }
    bool isolates() const override { return false; }
    std::string note() const override {
        return "Compiles and probes ran directly, as your own user, with per-test CPU, wall-clock, memory and "
               "file-size limits, each in its own process group (no sandbox: the code is your own).";
    }
    fs::path scratch_place(const fs::path& temp, const std::vector<std::string>&, std::vector<std::string>&) override {
        return temp;
    }
    void protect(const std::vector<std::string>&, std::vector<std::string>&) override {}
    void scratch_made(const fs::path& scratch) override { scratch_ = scratch; }
    std::unique_ptr<View> view(const fs::path& folder) override { return std::make_unique<View>(folder, ""); }

    RunResult run(const Child& child) override {
        RunResult result;
        std::vector<std::string> env = child.env;
        Process p;
        p.limits = &child.limits;
        if (child.view) {
            // A temporary folder and HOME of its own, in the scratch folder: the machine's /tmp
            // is shared with everything else the user runs.
            const fs::path tmp = scratch_ / "tmp" / child.view->folder().filename();
            std::error_code ec;
            fs::create_directories(tmp, ec);
            const std::string own = bumplab::utf8_from_path(tmp);  // UTF-8 on Windows too
            env.insert(env.begin(), {"TMPDIR=" + own, "HOME=" + own});
#ifdef _WIN32
            env.insert(env.begin(), {"TEMP=" + own, "TMP=" + own});
#endif
            for (const auto& [place, host] : child.view->writable_folders()) p.writable.push_back(host);
            p.writable.push_back(own);
        }
        p.argv = child.argv;
        p.dir = child.workdir;
        p.env = child_environment(env);
        p.progress = child.progress;
        const Ended end = run_process(p);
        result.output = end.started ? end.output : end.why_not;
        if (!end.started) return result;
        result.wall_seconds = end.wall_seconds;
        result.over_disk_quota = end.over_disk_quota;
        judge(result, end, child.limits);
        return result;
    }

private:
    fs::path scratch_;
};

}  // namespace

std::unique_ptr<Sandbox> make_direct_sandbox() { return std::make_unique<Direct>(); }

}  // namespace grader::isolation
