// The isolation module's portable half (grader/isolation/isolation.hpp): the verdicts' words,
// the fixed environment, views, and run_process(), which both sandboxes start their children
// with. POSIX; nothing here knows of bubblewrap, uids of students or ACLs (linux_*.cpp).
#include "grader/isolation/process.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include "framework/error.hpp"

namespace fs = std::filesystem;

namespace grader::isolation {

void classify(RunResult& result, int exit_code, int signal, bool wall_timeout, const Limits& lim, bool start_failed) {
    if (wall_timeout) {
        result.verdict = Verdict::timed_out_wall;
    } else if (result.over_disk_quota) {
        result.verdict = Verdict::output_too_large;
    } else if (signal) {
        result.signal = signal;
        result.verdict = signal == SIGXCPU   ? Verdict::timed_out_cpu
                         : signal == SIGXFSZ ? Verdict::output_too_large
                         : signal == SIGKILL && result.wall_seconds >= lim.cpu_seconds
                             ? Verdict::timed_out_cpu  // the hard CPU limit ends in SIGKILL
                             : Verdict::crashed;
    } else {
        result.exit_code = exit_code;
        result.verdict = exit_code == 0                    ? Verdict::ok
                         : exit_code == 127 || start_failed ? Verdict::could_not_start
                         : exit_code == 4                  ? Verdict::out_of_memory  // probe_main's code
                                                           : Verdict::failed_exit;
    }
}

std::string describe(const RunResult& r, const Limits& lim) {
    std::ostringstream s;
    switch (r.verdict) {
        case Verdict::ok: return "ran to the end";
        case Verdict::failed_exit: s << "exited with status " << r.exit_code; break;
        case Verdict::crashed:
            s << "crashed (SIG" << sigabbrev_np(r.signal) << ", " << strsignal(r.signal) << ")";
            if (r.signal == SIGABRT) s << ": abort(), a failed assert, or an exception nothing caught";
            break;
        case Verdict::timed_out_cpu: s << "timed out (CPU limit " << lim.cpu_seconds << " s): an endless loop?"; break;
        case Verdict::timed_out_wall: s << "timed out (wall-clock limit " << lim.wall_seconds << " s): an endless loop, or waiting forever?"; break;
        case Verdict::out_of_memory: s << "out of memory (limit " << (lim.address_space_bytes >> 20) << " MiB)"; break;
        case Verdict::output_too_large:
            if (r.over_disk_quota) s << "output too large (its folder grew past the disk quota)";
            else s << "output too large (limit " << (lim.file_size_bytes >> 20) << " MiB per file, output included)";
            break;
        case Verdict::could_not_start: s << "could not start"; break;
    }
    return s.str();
}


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

std::string head_tail(const std::string& text, std::size_t keep) {
    if (text.size() <= keep) return text;
    const std::size_t half = keep / 2;
    return text.substr(0, half) + "\n[... " + std::to_string(text.size() - 2 * half) +
           " bytes elided ...]\n" + text.substr(text.size() - half);
}

std::vector<std::string> child_environment(const std::vector<std::string>& extra) {
    std::vector<std::string> env = {"PATH=/usr/bin:/bin", "LANG=C.UTF-8", "HOME=/tmp", "TMPDIR=/tmp"};
    // GALLIUM_DRIVER picks Mesa's rasterizer (llvmpipe, softpipe): the render tolerances'
    // measurement across rasterizers (docs/platforms.md) runs the self-check with it.
    for (const char* name : {"BUMPLAB_BACKEND", "BUMPLAB_EGL_PLATFORM", "GALLIUM_DRIVER"})
        if (const char* v = std::getenv(name)) env.push_back(std::string(name) + "=" + v);
    for (const std::string& e : extra) {
        const std::string name = e.substr(0, e.find('=') + 1);
        env.erase(std::remove_if(env.begin(), env.end(), [&](const std::string& x) { return x.rfind(name, 0) == 0; }),
                  env.end());
        env.push_back(e);
    }
    return env;
}



// Bytes of all files under `dirs` (a disk filler's folder is watched while it runs).
// Every entry counts as at least one 4 KiB block, as on disk: a million empty files (which
// would cost the grader the walk here and the removal after) is over the quota too, at 65,536
// entries for 256 MiB. Links are not followed.
long long tree_bytes(const std::vector<std::string>& dirs) {
    constexpr long long kBlock = 4096;
    long long total = 0;
    std::error_code ec;
    for (const auto& d : dirs)
        for (auto it = fs::recursive_directory_iterator(d, fs::directory_options::skip_permission_denied, ec);
             !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
            std::error_code e2;
            const bool regular = fs::is_regular_file(it->symlink_status(e2));
            total += regular ? std::max(kBlock, (long long)it->file_size(e2)) : kBlock;
        }
    return total;
}


// --- views ------------------------------------------------------------------------------------

namespace {

// `place` is the view's own naming: relative, no "..", no empty part.
void check_place(const std::string& place) {
    const fs::path p(place);
    bool ok = !place.empty() && p.is_relative();
    for (const auto& part : p) ok = ok && part != ".." && part != "." && !part.empty();
    if (!ok) throw bumplab::Error("view: '" + place + "' is not a place inside a view");
}

}  // namespace

View::View(fs::path folder, std::string inside) : folder_(std::move(folder)), inside_(std::move(inside)) {
    fs::create_directories(folder_.parent_path());
    chmod(folder_.parent_path().c_str(), 0711);  // the views' folder: no one else lists it
    if (!fs::create_directory(folder_)) throw bumplab::Error(folder_.string() + ": the view's folder exists already");
    chmod(folder_.c_str(), 0750);
}

std::string View::at(const std::string& place) const {
    const bool jailed = !inside_.empty();
    if (place.empty()) return jailed ? inside_ : folder_.string();
    for (const auto& [p, host] : writable_)
        if (!jailed && p == place) return host;
    return ((jailed ? fs::path(inside_) : folder_) / place).string();
}

std::string View::file(const std::string& place, const fs::path& source) {
    check_place(place);
    const fs::path dst = folder_ / place;
    fs::create_directories(dst.parent_path());
    std::error_code ec;
    // A hard link costs nothing. Across file systems (a build on disk, /tmp in memory) the
    // file is copied once per grading into the scratch folder's copies/ (the grader's own,
    // mode 0700) and linked from there, so a probe's 40 MB of precompiled header or 1 MB of
    // probe is not copied again for every view.
    fs::create_hard_link(source, dst, ec);
    if (ec) {
        static std::mutex mutex;
        static std::map<std::string, fs::path> copies;
        std::error_code e2;
        const std::string key = fs::absolute(source).string() + "|" + std::to_string(fs::file_size(source, e2)) + "|" +
                                std::to_string(fs::last_write_time(source, e2).time_since_epoch().count());
        const fs::path store = folder_.parent_path().parent_path() / "copies";
        std::lock_guard<std::mutex> lock(mutex);
        auto it = copies.find(key);
        if (it == copies.end() || !fs::exists(it->second, e2)) {
            fs::create_directories(store);
            chmod(store.c_str(), 0700);
            const fs::path copy = store / std::to_string(copies.size());
            fs::copy_file(source, copy, fs::copy_options::overwrite_existing, e2);
            if (e2) {
                fs::remove(copy, ec);
                // Nearly always a scratch folder on a small disk (a tmpfs /tmp): said so.
                throw bumplab::Error("the disk holding " + store.parent_path().string() + " is full, or failing: " +
                                         source.string() + " could not be copied there (" + e2.message() + ")",
                                     "free space there, or set TMPDIR to a folder on a disk with room, and grade again");
            }
            it = copies.insert_or_assign(key, copy).first;
        }
        fs::create_hard_link(it->second, dst, e2);
        if (e2) fs::copy_file(it->second, dst, fs::copy_options::overwrite_existing, e2);
        if (e2) throw bumplab::Error(source.string() + ": cannot be given to the child (" + e2.message() + ")");
    }
    return at(place);
}

std::string View::text(const std::string& place, const std::string& text) {
    check_place(place);
    const fs::path dst = folder_ / place;
    fs::create_directories(dst.parent_path());
    std::ofstream out(dst, std::ios::binary);
    out << text;
    if (!out.flush()) throw bumplab::Error(dst.string() + ": cannot be written");
    return at(place);
}

std::string View::writable(const std::string& place, const fs::path& dir) {
    check_place(place);
    fs::create_directories(dir);
    // The mount point: nothing can be made inside the read-only bind of the folder later.
    if (!inside_.empty()) fs::create_directories(folder_ / place);
    writable_.emplace_back(place, fs::absolute(dir).string());
    return at(place);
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

bool linux_sandbox_built() {
#ifdef BUMPLAB_LINUX_SANDBOX
    return true;
#else
    return false;
#endif
}

long long folder_bytes(const std::string& dir) { return tree_bytes({dir}); }

std::unique_ptr<Sandbox> make_sandbox(const Choice& choice) {
    if (choice.name == "direct") return make_direct_sandbox();
    if (choice.name.empty() || choice.name == "rlimits") {
#ifdef BUMPLAB_LINUX_SANDBOX
        return grader::make_linux_sandbox(choice.name != "rlimits");
#else
        if (choice.name.empty()) return make_direct_sandbox();
        throw bumplab::Error("BUMPLAB_SANDBOX=rlimits: this grader was built without the Linux sandbox",
                             "unset BUMPLAB_SANDBOX, or build on Linux with -DBUMPLAB_LINUX_SANDBOX=ON");
#endif
    }
    throw bumplab::Error("BUMPLAB_SANDBOX=" + choice.name + ": no such sandbox",
                         "unset it (the best one here), or set it to rlimits (the Linux sandbox without bubblewrap) or direct");
}

}  // namespace grader::isolation
