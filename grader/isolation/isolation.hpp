// Isolation: how the grader runs a child (a compile, a probe, the archive's reader) that it
// does not trust, and the one thing the rest of the grader knows of it. Run this child, with
// this view and these limits; then read what it left (grader/untrusted.hpp).
//
//   auto sandbox = grader::isolation::make_sandbox({"", scratch_parent});   // the best one here
//   std::unique_ptr<grader::isolation::View> v = sandbox->view(scratch / "views" / "probe-7");
//   const std::string probe = v->file("probe", cfg_probe);              // "/bumplab/probe"
//   const std::string run = v->writable("run/0", run_folder);           // "/bumplab/run/0"
//   grader::isolation::Child c{{probe, "--case", "case.json"}, v.get(), run};
//   c.limits.cpu_seconds = 10;
//   const grader::isolation::RunResult r = sandbox->run(c);
//   if (r.verdict != grader::isolation::Verdict::ok) std::cout << describe(r, c.limits);
//
// Two implementations (docs/grader.md, "The sandbox"):
// - the Linux sandbox (linux_sandbox.cpp; built with -DBUMPLAB_LINUX_SANDBOX=ON, the default
//   on Linux): bubblewrap's jail where it works, else limits, a uid of its own and closed
//   trees as root; the probes' system call filter (syscall_filter.hpp) belongs to it;
// - direct (direct.cpp, everywhere): the child runs as the grader's own user, with the same
//   limits, sessions, fixed environment and views (the view's folder where it is), and nothing
//   more. It is the self-check's on a machine without the Linux sandbox: the student's own code
//   on the student's own machine. It gives the same verdicts; it keeps no student from another's
//   files, so `grade` refuses it for others' code unless told (--no-sandbox).
#pragma once
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace grader::isolation {

struct Limits {
    double cpu_seconds = 10;
    double wall_seconds = 20;
    long long address_space_bytes = 2LL << 30;  // llvmpipe needs a few hundred MiB
    long long file_size_bytes = 64LL << 20;
    long long processes = 256;  // counted per uid: a jailed child gets a uid of its own
    long long open_files = 256;
    std::size_t output_keep_bytes = 8192;  // head and tail, each half of this
    double idle_seconds = 20;  // with a progress counter: killed when it stays still this long
    long long disk_bytes = 256LL << 20;  // all the folders it writes together, watched
};

enum class Verdict { ok, failed_exit, crashed, timed_out_cpu, timed_out_wall, out_of_memory, output_too_large, could_not_start };

struct RunResult {
    Verdict verdict = Verdict::could_not_start;
    int exit_code = -1;
    int signal = 0;
    bool over_disk_quota = false;  // output_too_large because its folders grew past disk_bytes
    double wall_seconds = 0;
    std::string output;  // head ... tail of stdout and stderr together
};

// The verdict of a child that exited with `exit_code` (or was killed by `signal`, non-zero),
// given whether it ran past its wall-clock limit; result.wall_seconds and over_disk_quota
// are read. Shared by every Sandbox's run() and the probes' batches, whose parent reports
// each case's end in the same terms.
void classify(RunResult& result, int exit_code, int signal, bool wall_timeout, const Limits& limits,
              bool start_failed = false);

// "crashed (SIGSEGV, segmentation fault)", "timed out (CPU limit 10 s)", ...
std::string describe(const RunResult& r, const Limits& limits);

// Keeps the first and last `keep / 2` bytes of `text`, marking what was elided.
std::string head_tail(const std::string& text, std::size_t keep);

// What one child sees of bumplab: a folder of its own that holds exactly the files it needs,
// each under a neutral name, and the folders it writes. Made by Sandbox::view. The files are
// hard links to their sources where the file system allows, copies where not (made once per
// grading, in the scratch folder's copies/). In the jail the folder is bound read-only at
// /bumplab and each writable folder at its place inside; elsewhere the child uses the folder
// where it is.
class View {
public:
    // `folder` must not exist yet: it is made here (its parent too). `inside`: the place the
    // child knows the folder by ("/bumplab" in a jail; "" for the folder itself).
    View(std::filesystem::path folder, std::string inside);

    // Puts `source` at `place` (a relative path: "lib/liblab05_code.so") and returns the path
    // the child knows it by. A source that cannot be read is an error naming it.
    std::string file(const std::string& place, const std::filesystem::path& source);
    // Writes `text` as the file at `place` (a batch's list of cases); returns the child's path.
    std::string text(const std::string& place, const std::string& text);
    // The host's folder `dir` (made if missing), which the child writes, at `place`.
    std::string writable(const std::string& place, const std::filesystem::path& dir);
    // The path the child knows `place` by ("" for the view's root).
    std::string at(const std::string& place) const;
    const std::filesystem::path& folder() const { return folder_; }
    // (place, host folder) of each writable folder, in the order given.
    const std::vector<std::pair<std::string, std::string>>& writable_folders() const { return writable_; }
    const std::string& inside() const { return inside_; }

private:
    std::filesystem::path folder_;
    std::string inside_;
    std::vector<std::pair<std::string, std::string>> writable_;
};

// One child to run.
struct Child {
    std::vector<std::string> argv{};  // argv[0]: a file of the view (View::file), or a system program
    View* view = nullptr;             // what it sees; nullptr: a program of the grader's own (no view)
    std::string workdir{};            // where it starts, as the child knows it (View::at)
    std::vector<std::string> env{};   // "NAME=value", added to the fixed environment (replacing)
    Limits limits{};
    // Student code, or the reference's code run on a student's data: its protections (as root
    // in the Linux sandbox, a uid of its own and what it leaves in shared folders removed).
    bool untrusted = true;
    // Polled every 10 ms while the child runs (a batch counts its finished cases, and opens its
    // gate there): the child is stopped as timed out when the count stays still idle_seconds.
    std::function<long()> progress{};
};


class Sandbox {
public:
    virtual ~Sandbox() = default;
    // "bubblewrap", "limits" (the Linux sandbox without a jail) or "direct".
    virtual std::string kind() const = 0;
    // Whether the children of one grading are kept from the instructor's files and from each
    // other's: false for direct, whose children run as the grader's user with its reach.
    virtual bool isolates() const = 0;
    // One sentence for the report: which sandbox the children ran in, and why.
    virtual std::string note() const = 0;
    // Where to make the grading's scratch folder, given the system's temporary folder `temp`
    // and `trees`, the instructor's (repository, build, output, submission): `temp`, or another
    // where that one would not do (what was done is added to `said`, for stderr). Throws
    // bumplab::Error where no folder will do.
    virtual std::filesystem::path scratch_place(const std::filesystem::path& temp, const std::vector<std::string>& trees,
                                                std::vector<std::string>& said) = 0;
    // The scratch folder, made in scratch_place()'s folder: the sandbox sets its mode, and
    // puts the children's temporary folders in it.
    virtual void scratch_made(const std::filesystem::path& scratch) = 0;
    // Once, before the first child that runs student code: closes `trees` (as above) and the
    // machine's shared folders to it where the sandbox does so (what was done added to `said`).
    virtual void protect(const std::vector<std::string>& trees, std::vector<std::string>& said) = 0;
    // A new view in `folder` (which must not exist yet).
    virtual std::unique_ptr<View> view(const std::filesystem::path& folder) = 0;
    // Runs the child: its own session and process group, the limits, stdin /dev/null, stdout
    // and stderr captured (head and tail), the fixed environment plus child.env, the view; the
    // whole group killed at the end. Never throws for what the child does.
    virtual RunResult run(const Child& child) = 0;
};

// Which sandbox: "" the best one built and working here (the Linux sandbox where it is built,
// else direct), "rlimits" the Linux sandbox without its jail, "direct". BUMPLAB_SANDBOX's value.
struct Choice {
    std::string name;
};
// Throws bumplab::Error for a name it does not know, or the Linux sandbox where it is not built.
std::unique_ptr<Sandbox> make_sandbox(const Choice& choice);

// What a folder a child wrote counts against its disk quota (Limits::disk_bytes): its files'
// bytes, every entry at least a 4 KiB block. For a batch's case, whose status says it ended
// while the batch's folders were looked at only now and then.
long long folder_bytes(const std::string& dir);
// Whether this grader was built with the Linux sandbox.
bool linux_sandbox_built();

// The whole environment of every child: nothing of the grader's own is inherited, so student
// code cannot read a token, a key or the instructor's paths (HOME, PWD), and the reference's
// and the student's runs see the same. PATH=/usr/bin:/bin, LANG=C.UTF-8, HOME=/tmp and
// TMPDIR=/tmp; then `renderer` (the grader's BUMPLAB_BACKEND, BUMPLAB_EGL_PLATFORM and GALLIUM_DRIVER, where
// set: a course that picks one gets it in every run); then `extra` ("NAME=value", which
// replaces a variable of the same name).
std::vector<std::string> child_environment(const std::vector<std::string>& extra);

// The first and last `keep / 2` bytes of the file open as `fd` (the elision marked), read
// without loading a flood into memory: a child's captured output.
std::string read_head_tail(int fd, std::size_t keep);

}  // namespace grader::isolation
