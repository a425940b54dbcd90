// Inside the isolation module (grader/isolation/isolation.hpp): starting one process with
// limits and waiting for it, as both sandboxes do (direct.cpp around it, the Linux sandbox
// with its jail's command line, its uid and its sweeps). POSIX (posix_process.cpp) and
// Windows (windows_process.cpp: a Job Object, for the direct sandbox alone).
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <sys/types.h>
#include <vector>

#include "grader/isolation/isolation.hpp"

#ifdef _WIN32
using uid_t = unsigned;  // never switched on Windows (switch_uid is the Linux sandbox's)
using gid_t = unsigned;
#endif

namespace grader::isolation {

struct Process {
    std::vector<std::string> argv;  // argv[0]: the program's path on the host
    std::string dir;                // where it starts, on the host
    std::vector<std::string> env;   // its whole environment
    const Limits* limits = nullptr;
    // As root: the uid (and group `group` besides) it runs as; the jail's setpriv does it there.
    bool switch_uid = false;
    uid_t uid = 0;
    gid_t group = 0;
    std::vector<std::string> writable;                  // its folders, watched against disk_bytes
    std::function<long long()> bytes_elsewhere;         // its bytes outside them (shared folders)
    std::function<long()> progress;                     // Child::progress
    std::function<void()> after;                        // once its group is killed, before its output is read
};

struct Ended {
    bool started = false;
    std::string why_not;  // when not started
    int status = 0;       // waitpid's (POSIX)
    bool wall_timeout = false, idle_timeout = false, over_disk_quota = false;
    // Windows: GetExitCodeProcess's, and the limits that the rlimits' signals say on POSIX
    // (the CPU time, the memory, a file's size), each found and enforced by run_process.
    unsigned long exit_code_windows = 0;
    bool cpu_timeout = false, out_of_memory = false, file_too_large = false;
    double wall_seconds = 0;
    std::string output;  // head ... tail
};

// Starts p in a session and process group of its own (no controlling terminal), stdin from
// /dev/null, stdout and stderr into an unlinked file, every descriptor of the grader closed,
// with the limits (CPU, address space, file size, processes, open files, no core dumps, no
// message queues); polls it every 5 ms (the progress every 10 ms, the disk quota every 100 ms)
// and kills its group at the wall-clock, idle or disk limit, and at the end.
Ended run_process(const Process& p);

// Bytes of all files under `dirs`, every entry counted as at least one 4 KiB block (as on
// disk: a million empty files is over the quota too, at 65,536 entries for 256 MiB); links
// are not followed.
long long tree_bytes(const std::vector<std::string>& dirs);

// The direct sandbox (direct.cpp).
std::unique_ptr<Sandbox> make_direct_sandbox();

}  // namespace grader::isolation

namespace grader {
// The Linux sandbox (linux_sandbox.cpp, where it is built): `jail` false keeps it off the
// jail (BUMPLAB_SANDBOX=rlimits).
std::unique_ptr<isolation::Sandbox> make_linux_sandbox(bool jail);
}  // namespace grader
