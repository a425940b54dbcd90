// The isolation module's portable half (grader/isolation/isolation.hpp): the verdicts' words,
// the fixed environment and views. POSIX and Windows; run_process(), which both sandboxes
// start their children with, is posix_process.cpp's or windows_process.cpp's. Nothing here
// knows of bubblewrap, uids of students or ACLs (linux_*.cpp).
#include "grader/isolation/process.hpp"

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <sys/stat.h>

#include "framework/error.hpp"
#include "framework/platform.hpp"

namespace fs = std::filesystem;

namespace grader::isolation {

namespace {

#ifdef _WIN32
// The signals that exist on Windows (its C runtime's), and the ones POSIX's limits send, which
// Windows never does: run_process() says those limits outright (Ended::cpu_timeout, ...).
constexpr int kCpuSignal = -1, kFileSizeSignal = -2, kKillSignal = -3;
void chmod_folder(const fs::path&, int) {}  // Windows' folders have ACLs, not modes
const char* signal_name(int sig) {
    switch (sig) {
        case SIGSEGV: return "SEGV";
        case SIGILL: return "ILL";
        case SIGFPE: return "FPE";
        case SIGABRT: return "ABRT";
        default: return "?";
    }
}
const char* signal_text(int sig) {
    switch (sig) {
        case SIGSEGV: return "segmentation fault";
        case SIGILL: return "illegal instruction";
        case SIGFPE: return "floating-point exception";
        case SIGABRT: return "aborted";
        default: return "unknown signal";
    }
}
#else
constexpr int kCpuSignal = SIGXCPU, kFileSizeSignal = SIGXFSZ, kKillSignal = SIGKILL;
void chmod_folder(const fs::path& p, int mode) { chmod(p.c_str(), mode_t(mode)); }
const char* signal_name(int sig) { return sigabbrev_np(sig); }
const char* signal_text(int sig) { return strsignal(sig); }
#endif

}  // namespace

void classify(RunResult& result, int exit_code, int signal, bool wall_timeout, const Limits& lim, bool start_failed) {
    if (wall_timeout) {
        result.verdict = Verdict::timed_out_wall;
    } else if (result.over_disk_quota) {
        result.verdict = Verdict::output_too_large;
    } else if (signal) {
        result.signal = signal;
        result.verdict = signal == kCpuSignal        ? Verdict::timed_out_cpu
                         : signal == kFileSizeSignal ? Verdict::output_too_large
                         : signal == kKillSignal && result.wall_seconds >= lim.cpu_seconds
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
            s << "crashed (SIG" << signal_name(r.signal) << ", " << signal_text(r.signal) << ")";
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



std::string head_tail(const std::string& text, std::size_t keep) {
    if (text.size() <= keep) return text;
    const std::size_t half = keep / 2;
    return text.substr(0, half) + "\n[... " + std::to_string(text.size() - 2 * half) +
           " bytes elided ...]\n" + text.substr(text.size() - half);
}

std::vector<std::string> child_environment(const std::vector<std::string>& extra) {
#ifdef _WIN32
    // Windows' own folders, which its DLLs are loaded from, and SystemRoot, without which some
    // of them fail; a program's own DLLs lie beside it (the loader looks there first). TEMP and
    // TMP are the child's own folder (direct.cpp), or the system's where it has none.
    const char* root = std::getenv("SystemRoot");
    const std::string system_root = root ? root : "C:\\Windows";
    const char* temp = std::getenv("TEMP");
    const std::string tmp = temp ? temp : system_root + "\\Temp";
    std::vector<std::string> env = {"PATH=" + system_root + "\\System32;" + system_root, "SystemRoot=" + system_root,
                                    "LANG=C.UTF-8", "HOME=" + tmp, "TEMP=" + tmp, "TMP=" + tmp, "TMPDIR=" + tmp};
#else
    std::vector<std::string> env = {"PATH=/usr/bin:/bin", "LANG=C.UTF-8", "HOME=/tmp", "TMPDIR=/tmp"};
#endif
    // GALLIUM_DRIVER picks Mesa's rasterizer (llvmpipe, softpipe): the render tolerances'
    // measurement across rasterizers (docs/platforms.md) runs the self-check with it; Mesa's
    // version overrides cap it at macOS's OpenGL 4.1 (the macOS profile's self-check).
    for (const char* name : {"BUMPLAB_BACKEND", "BUMPLAB_EGL_PLATFORM", "GALLIUM_DRIVER", "MESA_GL_VERSION_OVERRIDE",
                             "MESA_GLSL_VERSION_OVERRIDE"})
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
        for (auto it = fs::recursive_directory_iterator(bumplab::path_from_utf8(d), fs::directory_options::skip_permission_denied, ec);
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
    chmod_folder(folder_.parent_path(), 0711);  // the views' folder: no one else lists it
    if (!fs::create_directory(folder_)) throw bumplab::Error(folder_.string() + ": the view's folder exists already");
    chmod_folder(folder_, 0750);
}

std::string View::at(const std::string& place) const {
    const bool jailed = !inside_.empty();
    // UTF-8 (utf8_from_path): on Windows a path's own narrow string is not (platform.hpp).
    if (place.empty()) return jailed ? inside_ : bumplab::utf8_from_path(folder_);
    for (const auto& [p, host] : writable_)
        if (!jailed && p == place) return host;
    return bumplab::utf8_from_path((jailed ? fs::path(inside_) : folder_) / place);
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
                                std::to_string(static_cast<long long>(fs::last_write_time(source, e2).time_since_epoch().count()));
        const fs::path store = folder_.parent_path().parent_path() / "copies";
        std::lock_guard<std::mutex> lock(mutex);
        auto it = copies.find(key);
        if (it == copies.end() || !fs::exists(it->second, e2)) {
            fs::create_directories(store);
            chmod_folder(store, 0700);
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
    writable_.emplace_back(place, bumplab::utf8_from_path(fs::absolute(dir)));
    return at(place);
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
