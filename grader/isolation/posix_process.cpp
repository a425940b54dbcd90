// run_process() on POSIX (grader/isolation/process.hpp): vfork and execve with the rlimits,
// a session of its own, output into an unlinked file; both sandboxes' on Linux, the direct
// one's on macOS. Windows has its own (windows_process.cpp).
#include "grader/isolation/process.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

namespace fs = std::filesystem;

namespace grader::isolation {

std::string read_head_tail(int fd, std::size_t keep) {
    struct stat st {};
    if (fstat(fd, &st) != 0) return "";
    const std::size_t size = std::size_t(st.st_size), half = keep / 2;
    auto read_at = [&](std::size_t offset, std::size_t n) {
        std::string s(n, '\0');
        const ssize_t got = pread(fd, s.data(), n, off_t(offset));
        s.resize(got > 0 ? std::size_t(got) : 0);
        return s;
    };
    if (size <= keep) return read_at(0, size);
    return read_at(0, half) + "\n[... " + std::to_string(size - 2 * half) + " bytes elided ...]\n" +
           read_at(size - half, half);
}

// --- one process -------------------------------------------------------------------------------

namespace {

void set_limit(int resource, long long soft, long long hard) {
    struct rlimit r;
    r.rlim_cur = rlim_t(soft), r.rlim_max = rlim_t(hard);
    setrlimit(resource, &r);
}

// What the child of run_process() needs, made before it starts.
struct Spawn {
    const char* dir;  // where it starts
    int log_fd;       // its stdout and stderr
    long long cpu;    // RLIMIT_CPU, seconds
    const Limits* lim;
    bool own_uid;  // the fallback's: run as `uid` (the jail's setpriv does it there)
    uid_t uid;
    gid_t group;
    char* const* argv;
    char* const* envp;
};

// Starts the child: the pid, or -1 (errno says why). vfork: the child shares the grader's
// memory until its execve, so nothing is copied (a fork of the grader, with its threads and
// the images it holds, cost more kernel time than many a probe run: docs/performance.md). So
// the child writes no memory of the grader's and makes system calls only; the credentials
// change through the raw calls, which change this task alone (glibc's wrappers would tell
// every thread of the shared process to change too). A function of its own, so that no
// variable of run_process() lives across the vfork.
__attribute__((noinline)) pid_t spawn_child(const Spawn& s) {
    const pid_t pid = vfork();
    if (pid != 0) return pid;
    // A session of its own, which is also a process group of its own (kill(-pid) ends it):
    // no controlling terminal, so student code cannot open /dev/tty or push keystrokes into
    // the instructor's shell (TIOCSTI), jailed or not.
    if (setsid() < 0) _exit(126);
    // Killed with the grader (kill -9 of a batch), jailed or not. The forking thread waits
    // for this child, so it outlives it.
#ifdef __linux__
    prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
    // In the jail, bubblewrap changes to the run's folder (a place inside); outside, here.
    if (chdir(s.dir) != 0) _exit(126);
    const int in = open("/dev/null", O_RDONLY);
    if (in < 0) _exit(126);
    dup2(in, 0), dup2(s.log_fd, 1), dup2(s.log_fd, 2);
#ifdef SYS_close_range
    syscall(SYS_close_range, 3u, ~0u, 0u);  // no descriptor of the grader's other threads
#else
    for (int fd = 3; fd < 1024; ++fd) close(fd);
#endif
    set_limit(RLIMIT_CPU, s.cpu, s.cpu + 1);  // SIGXCPU first, SIGKILL a second later
    set_limit(RLIMIT_AS, s.lim->address_space_bytes, s.lim->address_space_bytes);
    set_limit(RLIMIT_FSIZE, s.lim->file_size_bytes, s.lim->file_size_bytes);
    set_limit(RLIMIT_NPROC, s.lim->processes, s.lim->processes);
    set_limit(RLIMIT_NOFILE, s.lim->open_files, s.lim->open_files);
    set_limit(RLIMIT_CORE, 0, 0);
    // No POSIX message queue can be made (each costs bytes of this limit): a queue outlives
    // its maker, in /dev/mqueue, a channel to the next run.
#ifdef RLIMIT_MSGQUEUE
    set_limit(RLIMIT_MSGQUEUE, 0, 0);
#endif
#ifdef __linux__
    if (s.own_uid && (syscall(SYS_setgroups, 1, &s.group) != 0 || syscall(SYS_setresgid, s.uid, s.uid, s.uid) != 0 ||
                      syscall(SYS_setresuid, s.uid, s.uid, s.uid) != 0))
        _exit(126);
#else
    if (s.own_uid) _exit(126);  // only the Linux sandbox switches uids
#endif
    execve(s.argv[0], s.argv, s.envp);
    _exit(127);
}


}  // namespace

Ended run_process(const Process& p) {
    Ended end;
    const Limits& lim = *p.limits;
    // stdout and stderr go to an unlinked file: the child cannot swap it for a link to
    // something the grader would then read back into the feedback.
    std::string log_name = (fs::temp_directory_path() / "bumplab-output-XXXXXX").string();
    const int log_fd = mkostemp(log_name.data(), O_CLOEXEC);
    if (log_fd < 0) {
        end.why_not = std::string("no file for the output: ") + std::strerror(errno);
        return end;
    }
    unlink(log_name.c_str());
    std::vector<char*> cargv, cenv;
    for (const auto& a : p.argv) cargv.push_back(const_cast<char*>(a.c_str()));
    cargv.push_back(nullptr);
    for (const auto& e : p.env) cenv.push_back(const_cast<char*>(e.c_str()));
    cenv.push_back(nullptr);
    const long long cpu = (long long)(lim.cpu_seconds + 0.999);

    const auto start = std::chrono::steady_clock::now();
    const Spawn spawn{p.dir.c_str(), log_fd, cpu, &lim, p.switch_uid, p.uid, p.group, cargv.data(), cenv.data()};
    const pid_t pid = spawn_child(spawn);
    if (pid < 0) {
        end.why_not = std::string("fork failed: ") + std::strerror(errno);
        close(log_fd);
        return end;
    }
    end.started = true;
    int status = 0;
    long last_progress = p.progress ? p.progress() : 0;
    double last_progress_at = 0;
    for (int tick = 1;; ++tick) {
        const pid_t w = waitpid(pid, &status, WNOHANG);
        if (w == pid) break;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (p.progress && tick % 2 == 0) {  // every 10 ms: a batch's gate opens here (run_batch)
            const long now = p.progress();
            if (now != last_progress) last_progress = now, last_progress_at = elapsed;
            else if (elapsed - last_progress_at > lim.idle_seconds) end.idle_timeout = true;
        }
        if (elapsed > lim.wall_seconds) end.wall_timeout = true;
        // Each file is capped by RLIMIT_FSIZE, their sum here; with or without the jail (the
        // folders are the run's own either way, so the fallback keeps this limit too).
        else if (tick % 20 == 0 &&
                 tree_bytes(p.writable) + (p.bytes_elsewhere ? p.bytes_elsewhere() : 0) > lim.disk_bytes)
            end.over_disk_quota = true;
        if (end.wall_timeout || end.idle_timeout || end.over_disk_quota) {
            // The group holds bwrap; what runs inside the jail dies with it (--die-with-parent
            // and the jail's own pid namespace).
            kill(-pid, SIGKILL);
            waitpid(pid, &status, 0);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(-pid, SIGKILL);  // whatever the child left behind in its group
    // Once more now that it has ended: a child that fills its folder between two looks above
    // and exits (200,000 empty files take well under a second on an idle machine, the looks
    // are 100 ms and a walk apart) is over the quota all the same, whatever the machine's load.
    if (!end.wall_timeout && !end.idle_timeout && !end.over_disk_quota &&
        tree_bytes(p.writable) + (p.bytes_elsewhere ? p.bytes_elsewhere() : 0) > lim.disk_bytes)
        end.over_disk_quota = true;
    end.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    end.status = status;
    if (p.after) p.after();
    end.output = read_head_tail(log_fd, lim.output_keep_bytes);
    close(log_fd);
    return end;
}


}  // namespace grader::isolation
