#include "grader/process.hpp"
#include "grader/view.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <cstdint>
#include <dirent.h>
#include <sstream>
#include <stdexcept>
#include <sys/file.h>
#include <sys/ipc.h>
#include <sys/msg.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/sem.h>
#include <sys/shm.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <sys/xattr.h>
#include <grp.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace grader {

namespace {

const char* const kBwrap = "/usr/bin/bwrap";
const char* const kSetpriv = "/usr/bin/setpriv";

void set_limit(int resource, long long soft, long long hard) {
    struct rlimit r;
    r.rlim_cur = rlim_t(soft), r.rlim_max = rlim_t(hard);
    setrlimit(resource, &r);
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

// Where new_child_uid() keeps its counter: the first of these folders that is root's, or
// can be made so. /var/lib outlives a reboot, so a uid is not handed out again after one
// either (a file a killed grader's child left would otherwise be the next child's).
const char* const kUidFolders[] = {"/var/lib/bumplab", "/run/bumplab"};
constexpr unsigned kFirstChildUid = 1000000;
constexpr unsigned long long kChildUids = 1ull << 30;

// Every host folder the child may write, whatever place it has inside.
std::vector<std::string> writable_dirs(const Jail& jail) {
    std::vector<std::string> dirs = jail.writable;
    for (const auto& [inside, host] : jail.writable_at) dirs.push_back(host);
    return dirs;
}

// Whether any process (zombies included) has real uid `uid`: /proc/PID/status, "Uid:" line.
bool uid_has_processes(uid_t uid) {
    const std::string want = "Uid:\t" + std::to_string(uid) + "\t";
    std::error_code ec;
    for (auto it = fs::directory_iterator("/proc", ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
        const int fd = open((it->path() / "status").c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) continue;  // gone meanwhile
        char buf[2048];
        const ssize_t n = read(fd, buf, sizeof buf - 1);
        close(fd);
        if (n > 0 && std::string(buf, std::size_t(n)).find(want) != std::string::npos) return true;
    }
    return false;
}

// Kills every process of `uid` and waits until none is left (root only). bubblewrap's init
// in the jail's pid namespace does not always die with bubblewrap (a fork bomb's thousand
// children were seen running on after it), and whatever is left counts against the uid's
// process limit: the next run on this thread, with the same uid, could not even execve
// (EAGAIN). A child that becomes `uid` can signal exactly that uid's processes with
// kill(-1); fork() cannot outrun it, as a process with SIGKILL pending forks no more.
// kill(-1) succeeds whenever any process exists, so /proc tells when they are gone.
void sweep_uid(uid_t uid) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (uid_has_processes(uid) && std::chrono::steady_clock::now() < deadline) {
        const pid_t sweeper = fork();
        if (sweeper < 0) return;
        if (sweeper == 0) {
            if (setresgid(uid, uid, uid) != 0 || setresuid(uid, uid, uid) != 0) _exit(1);
            kill(-1, SIGKILL);
            _exit(0);
        }
        int status = 0;
        while (waitpid(sweeper, &status, 0) < 0 && errno == EINTR) {
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));  // zombies wait for their reaper
    }
}

// bubblewrap's command line around `argv`. See docs/grader.md, "The sandbox".
std::vector<std::string> jail_argv(const std::vector<std::string>& argv, const std::string& workdir,
                                   const Jail& jail, uid_t uid) {
    const bool root = geteuid() == 0;
    std::vector<std::string> a = {kBwrap, "--die-with-parent", "--new-session"};
    if (root)  // no user namespace: setpriv below drops to `uid`, so RLIMIT_NPROC binds
        a.insert(a.end(), {"--unshare-ipc", "--unshare-pid", "--unshare-net", "--unshare-uts", "--unshare-cgroup-try"});
    else
        a.insert(a.end(), {"--unshare-all", "--uid", "65534", "--gid", "65534"});
    a.insert(a.end(), {"--ro-bind", "/usr", "/usr"});
    // /bin, /lib, ... as the host has them: merged-/usr symlinks, or folders bound read-only.
    for (const char* top : {"/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"}) {
        std::error_code ec;
        const auto st = fs::symlink_status(top, ec);
        if (fs::is_symlink(st)) a.insert(a.end(), {"--symlink", fs::read_symlink(top, ec).string(), top});
        else if (fs::is_directory(st)) a.insert(a.end(), {"--ro-bind", top, top});
    }
    // /etc: only what the loader and the compiler driver need (c++ -> /etc/alternatives), in a
    // folder the child may pass through (bwrap would make it root's, 0700, and the loader
    // would not find its cache).
    a.insert(a.end(), {"--perms", "0755", "--dir", "/etc"});
    for (const char* etc : {"/etc/ld.so.cache", "/etc/ld.so.conf", "/etc/ld.so.conf.d", "/etc/alternatives"})
        a.insert(a.end(), {"--ro-bind-try", etc, etc});
    a.insert(a.end(), {"--proc", "/proc", "--dev", "/dev", "--perms", "01777", "--size", std::to_string(jail.tmp_bytes),
                       "--tmpfs", "/tmp"});
    // The folders above each bound path exist inside only as empty folders; bwrap would make
    // them 0700 (root's), which the child's uid could not pass through.
    std::vector<std::string> parents;
    std::vector<std::string> places = jail.read_only;
    places.insert(places.end(), jail.writable.begin(), jail.writable.end());
    for (const auto& [inside, host] : jail.read_only_at) places.push_back(inside);
    for (const auto& p : places)
        for (fs::path d = fs::path(p).parent_path(); d.has_relative_path(); d = d.parent_path())
            if (d != "/tmp" && std::find(parents.begin(), parents.end(), d.string()) == parents.end())
                parents.push_back(d.string());
    std::sort(parents.begin(), parents.end());  // a folder before the folders inside it
    for (const auto& d : parents) a.insert(a.end(), {"--perms", "0755", "--dir", d});
    for (const auto& p : jail.read_only) a.insert(a.end(), {"--ro-bind", p, p});
    for (const auto& p : jail.writable) a.insert(a.end(), {"--bind", p, p});
    // Bound elsewhere: a View's folder at /bumplab, then its run folders inside it (their
    // mount points exist in the folder: nothing can be made inside a read-only bind).
    for (const auto& [inside, host] : jail.read_only_at) a.insert(a.end(), {"--ro-bind", host, inside});
    for (const auto& [inside, host] : jail.writable_at) a.insert(a.end(), {"--bind", host, inside});
    a.insert(a.end(), {"--setenv", "TMPDIR", "/tmp", "--chdir", workdir, "--"});
    if (root)
        a.insert(a.end(), {kSetpriv, "--reuid", std::to_string(uid), "--regid", std::to_string(uid), "--clear-groups",
                           "--inh-caps=-all", "--bounding-set=-all", "--"});
    a.insert(a.end(), argv.begin(), argv.end());
    return a;
}

struct JailCheck {
    bool works = false;
    std::string why;
};

JailCheck check_jail() {
    const char* forced = std::getenv("BUMPLAB_SANDBOX");
    if (forced && std::string(forced) == "rlimits") return {false, "BUMPLAB_SANDBOX=rlimits is set"};
    if (access(kBwrap, X_OK) != 0) return {false, "bubblewrap is not installed (apt-get install bubblewrap)"};
    if (geteuid() == 0 && access(kSetpriv, X_OK) != 0) return {false, "setpriv (util-linux) is missing"};
    std::string tmpl = (fs::temp_directory_path() / "bumplab-jail-check-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) return {false, "no temporary folder for the check"};
    Jail jail;
    jail.enabled = true;
    jail.writable = {tmpl};
    const RunResult r = run({"/usr/bin/true"}, tmpl, {}, Limits{}, jail);
    std::error_code ec;
    fs::remove_all(tmpl, ec);
    if (r.verdict == Verdict::ok) return {true, ""};
    std::string first = r.output.substr(0, r.output.find('\n'));
    return {false, "bubblewrap does not work here (" + (first.empty() ? describe(r, Limits{}) : first) + ")"};
}

const JailCheck& jail_check() {
    static const JailCheck check = check_jail();  // once per process; thread-safe initialisation
    return check;
}

}  // namespace

bool jail_works() { return jail_check().works; }

unsigned new_child_uid() {
    if (geteuid() != 0) return geteuid();
    std::string why;
    for (const char* dir : kUidFolders) {
        mkdir(dir, 0700);
        struct stat st {};
        if (lstat(dir, &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != 0) {
            why += std::string(why.empty() ? "" : "; ") + dir + ": not a folder of root's";
            continue;
        }
        if ((st.st_mode & 077) != 0) chmod(dir, 0700);
        const std::string file = std::string(dir) + "/child-uids";
        const int fd = open(file.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0600);
        struct stat fst {};
        if (fd < 0 || fstat(fd, &fst) != 0 || !S_ISREG(fst.st_mode) || fst.st_uid != 0) {
            why += std::string(why.empty() ? "" : "; ") + file + ": " + (fd < 0 ? std::strerror(errno) : "not root's file");
            if (fd >= 0) close(fd);
            continue;
        }
        while (flock(fd, LOCK_EX) != 0 && errno == EINTR) {
        }
        char buf[32] = {};
        const ssize_t got = pread(fd, buf, sizeof buf - 1, 0);
        const unsigned long long n = got > 0 ? std::strtoull(buf, nullptr, 10) : 0;
        const std::string next = std::to_string(n + 1) + "\n";
        const bool written = pwrite(fd, next.data(), next.size(), 0) == ssize_t(next.size()) &&
                             ftruncate(fd, off_t(next.size())) == 0;
        close(fd);  // and the lock with it
        if (!written) {
            why += std::string(why.empty() ? "" : "; ") + file + ": cannot be written";
            continue;
        }
        return kFirstChildUid + unsigned(n % kChildUids);
    }
    throw std::runtime_error("no uid of its own for a child: " + why);
}

namespace {

// POSIX ACLs as the kernel stores them (the "system.posix_acl_access" attribute,
// linux/posix_acl_xattr.h): a version, then (tag, permissions, id) entries sorted by tag and id.
constexpr std::uint32_t kAclVersion = 2;
constexpr std::uint16_t kUserObj = 0x01, kUser = 0x02, kGroupObj = 0x04, kGroup = 0x08, kMask = 0x10, kOther = 0x20;
struct AclEntry {
    std::uint16_t tag, perm;
    std::uint32_t id;
};

}  // namespace

bool set_student_group_acl(const std::string& dir, unsigned perm) {
    struct stat st {};
    if (stat(dir.c_str(), &st) != 0) return false;
    std::vector<AclEntry> acl;
    std::vector<unsigned char> buf(4096);
    const ssize_t n = getxattr(dir.c_str(), "system.posix_acl_access", buf.data(), buf.size());
    if (n >= 4) {
        for (ssize_t at = 4; at + 8 <= n; at += 8) {
            AclEntry e;
            std::memcpy(&e.tag, &buf[std::size_t(at)], 2), std::memcpy(&e.perm, &buf[std::size_t(at) + 2], 2),
                std::memcpy(&e.id, &buf[std::size_t(at) + 4], 4);
            acl.push_back(e);
        }
    } else {  // none yet: the one the mode stands for
        acl = {{kUserObj, std::uint16_t((st.st_mode >> 6) & 7), 0xFFFFFFFFu},
               {kGroupObj, std::uint16_t((st.st_mode >> 3) & 7), 0xFFFFFFFFu},
               {kOther, std::uint16_t(st.st_mode & 7), 0xFFFFFFFFu}};
    }
    for (const AclEntry& e : acl)
        if (e.tag == kGroup && e.id == kStudentGroup && e.perm == perm) return true;  // there already
    acl.erase(std::remove_if(acl.begin(), acl.end(), [](const AclEntry& e) { return e.tag == kGroup && e.id == kStudentGroup; }),
              acl.end());
    acl.push_back({kGroup, std::uint16_t(perm & 7), kStudentGroup});
    // A named entry needs a mask; one that lets the owning group keep what it has (and lets
    // the student group's entry mean what it says).
    if (std::none_of(acl.begin(), acl.end(), [](const AclEntry& e) { return e.tag == kMask; })) {
        std::uint16_t mask = 0;
        for (const AclEntry& e : acl)
            if (e.tag == kGroupObj || e.tag == kGroup || e.tag == kUser) mask |= e.perm;
        acl.push_back({kMask, mask, 0xFFFFFFFFu});
    }
    std::sort(acl.begin(), acl.end(), [](const AclEntry& a, const AclEntry& b) {
        return a.tag != b.tag ? a.tag < b.tag : a.id < b.id;
    });
    std::vector<unsigned char> out(4 + 8 * acl.size());
    std::memcpy(out.data(), &kAclVersion, 4);
    for (std::size_t i = 0; i < acl.size(); ++i) {
        std::memcpy(&out[4 + 8 * i], &acl[i].tag, 2), std::memcpy(&out[4 + 8 * i + 2], &acl[i].perm, 2),
            std::memcpy(&out[4 + 8 * i + 4], &acl[i].id, 4);
    }
    // The kernel sets the mode's permission bits from the ACL and keeps the sticky bit (/tmp's).
    return setxattr(dir.c_str(), "system.posix_acl_access", out.data(), out.size(), 0) == 0;
}

namespace {

struct SharedFolders {
    std::vector<std::string> all;   // each once (/var/lock is /run/lock's link)
    std::vector<std::string> open;  // not closed by an ACL: watched while a child runs
};

SharedFolders find_shared_folders() {
    SharedFolders f;
    std::vector<std::pair<dev_t, ino_t>> seen;
    for (const char* d : {"/tmp", "/var/tmp", "/dev/shm", "/run/lock", "/var/lock", "/dev/mqueue"}) {
        struct stat st {};
        if (stat(d, &st) != 0 || !S_ISDIR(st.st_mode) || !(st.st_mode & S_IWOTH)) continue;
        if (std::find(seen.begin(), seen.end(), std::make_pair(st.st_dev, st.st_ino)) != seen.end()) continue;
        seen.emplace_back(st.st_dev, st.st_ino);
        f.all.push_back(d);
    }
    if (geteuid() != 0 || jail_works()) return f;
    for (const auto& d : f.all) {
        // 1: pass through (the scratch folder below is the children's way to their own
        // folders), list nothing, create nothing. The world-writable folders right inside
        // (/tmp/.X11-unix, ...) get the same.
        bool closed = set_student_group_acl(d, 1);
        std::error_code ec;
        for (auto it = fs::directory_iterator(d, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
            struct stat st {};
            if (lstat(it->path().c_str(), &st) == 0 && S_ISDIR(st.st_mode) && (st.st_mode & S_IWOTH))
                closed = set_student_group_acl(it->path().string(), 1) && closed;
        }
        if (!closed) f.open.push_back(d);
    }
    return f;
}

const SharedFolders& shared_folders() {
    static const SharedFolders folders = find_shared_folders();  // once per process
    return folders;
}

// A walk of the shared folders for what one uid owns there, following no link and
// crossing into no other file system, each folder opened relative to the one above it
// (O_NOFOLLOW), so that a link put in place meanwhile by another run leads nowhere.
struct OwnedWalk {
    uid_t uid;
    bool remove;  // remove what the uid owns; otherwise count its bytes
    std::vector<std::pair<dev_t, ino_t>> skip;  // the run's own folders, which are its uid's too
    std::chrono::steady_clock::time_point deadline;
    long long bytes = 0;
    bool late() const { return std::chrono::steady_clock::now() > deadline; }
};

// Calls f(name, stat) for each entry of the folder open as `dirfd`; with `folders_only`, for
// its folders only (and entries of unknown type), which saves a stat per file.
template <class F>
void each_entry(int dirfd, F&& f, bool folders_only = false) {
    const int fd = openat(dirfd, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    DIR* d = fdopendir(fd);
    if (!d) {
        close(fd);
        return;
    }
    while (const dirent* e = readdir(d)) {
        if (std::strcmp(e->d_name, ".") == 0 || std::strcmp(e->d_name, "..") == 0) continue;
        if (folders_only && e->d_type != DT_DIR && e->d_type != DT_UNKNOWN) continue;
        struct stat st {};
        if (fstatat(dirfd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0) continue;
        if (!f(e->d_name, st)) break;
    }
    closedir(d);
}

// Removes everything inside the folder open as `dirfd` (the uid's own folder: all of it goes).
void empty_folder(int dirfd, dev_t dev, OwnedWalk& w, int depth) {
    each_entry(dirfd, [&](const char* name, const struct stat& st) {
        if (S_ISDIR(st.st_mode)) {
            if (st.st_dev != dev || depth > 64) return true;  // a mount point: left alone
            const int fd = openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
            if (fd >= 0) empty_folder(fd, dev, w, depth + 1), close(fd);
            unlinkat(dirfd, name, AT_REMOVEDIR);
        } else {
            unlinkat(dirfd, name, 0);
        }
        return !w.late();
    });
}

// `writable`: whether others may write the folder open as `dirfd`. In one they may not, the
// uid can have made nothing (an entry is made, linked or renamed only where one may write), so
// only its folders are looked at, for the writable ones below: most of a /tmp is files.
void walk_owned(int dirfd, dev_t dev, bool writable, OwnedWalk& w, int depth) {
    each_entry(dirfd, [&](const char* name, const struct stat& st) {
        if (std::find(w.skip.begin(), w.skip.end(), std::make_pair(st.st_dev, st.st_ino)) != w.skip.end()) return true;
        const bool owned = st.st_uid == w.uid;
        if (owned && w.remove) {
            if (S_ISDIR(st.st_mode)) {
                const int fd = openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
                if (fd >= 0) empty_folder(fd, dev, w, depth + 1), close(fd);
                unlinkat(dirfd, name, AT_REMOVEDIR);
            } else {
                unlinkat(dirfd, name, 0);
            }
        } else if (S_ISREG(st.st_mode) && owned) {
            w.bytes += (long long)st.st_size;
        } else if (S_ISDIR(st.st_mode) && st.st_dev == dev && depth < 32 && (owned || (st.st_mode & S_IXOTH))) {
            // A folder every user may pass through may hold one the uid could write.
            const int fd = openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
            if (fd >= 0) walk_owned(fd, dev, owned || (st.st_mode & S_IWOTH), w, depth + 1), close(fd);
        }
        return !w.late();
    }, !writable);
}

void walk_shared(const std::vector<std::string>& roots, OwnedWalk& w) {
    for (const auto& root : roots) {
        const int fd = open(root.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        struct stat st {};
        if (fd < 0) continue;
        if (fstat(fd, &st) == 0) walk_owned(fd, st.st_dev, true, w, 0);
        close(fd);
    }
}

// The (device, inode) of each folder, to leave out of a walk.
std::vector<std::pair<dev_t, ino_t>> identities(const std::vector<std::string>& dirs) {
    std::vector<std::pair<dev_t, ino_t>> ids;
    for (const auto& d : dirs) {
        struct stat st {};
        if (lstat(d.c_str(), &st) == 0) ids.emplace_back(st.st_dev, st.st_ino);
    }
    return ids;
}

// System V shared memory, message queues and semaphores of `uid`: they outlive their
// processes, in no folder (/proc/sysvipc lists them). The jail has an IPC namespace of its own.
void remove_ipc(uid_t uid) {
    for (const char* kind : {"shm", "msg", "sem"}) {
        std::ifstream in(std::string("/proc/sysvipc/") + kind);
        std::string header;
        if (!std::getline(in, header)) continue;
        std::vector<std::string> names;
        std::stringstream hs(header);
        for (std::string w; hs >> w;) names.push_back(w);
        auto column = [&](const std::string& name) {
            return std::size_t(std::find(names.begin(), names.end(), name) - names.begin());
        };
        const std::size_t id_at = 1, uid_at = column("uid"), cuid_at = column("cuid");
        for (std::string line; std::getline(in, line);) {
            std::vector<std::string> f;
            std::stringstream ls(line);
            for (std::string w; ls >> w;) f.push_back(w);
            if (f.size() != names.size()) continue;
            if (f[uid_at] != std::to_string(uid) && f[cuid_at] != std::to_string(uid)) continue;
            const int id = std::atoi(f[id_at].c_str());
            if (kind[1] == 'h') shmctl(id, IPC_RMID, nullptr);
            else if (kind[0] == 'm') msgctl(id, IPC_RMID, nullptr);
            else semctl(id, 0, IPC_RMID);
        }
    }
}

// Gives what `uid` owns in the folders back to the grader (root), the folders mode 0700:
// after a run of the reference's own code in the jail, whose folders are the reference cache's.
void give_back(const std::vector<std::string>& dirs, uid_t uid) {
    std::function<void(int, dev_t, int)> walk = [&](int dirfd, dev_t dev, int depth) {
        each_entry(dirfd, [&](const char* name, const struct stat& st) {
            if (st.st_uid == uid) (void)!fchownat(dirfd, name, geteuid(), getegid(), AT_SYMLINK_NOFOLLOW);
            if (S_ISDIR(st.st_mode) && st.st_dev == dev && depth < 64) {
                const int fd = openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
                if (fd >= 0) walk(fd, dev, depth + 1), close(fd);
            }
            return true;
        });
    };
    for (const auto& d : dirs) {
        const int fd = open(d.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (fd < 0) continue;
        struct stat st {};
        if (fstat(fd, &st) == 0) {
            (void)!fchown(fd, geteuid(), getegid());
            (void)!fchmod(fd, 0700);
            walk(fd, st.st_dev, 0);
        }
        close(fd);
    }
}

// The bytes `uid` has in the folders that no ACL closed (none where every one is closed).
long long shared_bytes(const std::vector<std::string>& unclosed, uid_t uid, const std::vector<std::string>& writable) {
    if (unclosed.empty()) return 0;
    OwnedWalk w{uid, false, identities(writable), std::chrono::steady_clock::now() + std::chrono::milliseconds(200)};
    walk_shared(unclosed, w);
    return w.bytes;
}

}  // namespace

const std::vector<std::string>& open_shared_folders() { return shared_folders().open; }

std::string sandbox_note() {
    const std::string limits = "per-test CPU, wall-clock, memory, file-size and process limits, each in its own process group";
    if (jail_works())
        return "Compiles and probes ran in a bubblewrap sandbox (no network; read-only system folders; only the "
               "lab's own files, the probe and its libraries visible; only the test's own folder writable; an "
               "unprivileged uid) with " + limits + ".";
    return "Probes ran with " + limits + ", without a filesystem or network sandbox: " + jail_check().why + ".";
}

void apply_limit_overrides(Limits& lim) {
    const char* spec = std::getenv("BUMPLAB_PROBE_LIMITS");
    if (!spec) return;
    std::stringstream s(spec);
    for (std::string item; std::getline(s, item, ',');) {
        const auto eq = item.find('=');
        if (eq == std::string::npos) continue;
        const std::string key = item.substr(0, eq);
        const double v = std::atof(item.c_str() + eq + 1);
        if (v <= 0) continue;
        if (key == "cpu") lim.cpu_seconds = v;
        else if (key == "wall") lim.wall_seconds = v;
        else if (key == "memory") lim.address_space_bytes = (long long)(v * (1 << 20));  // MiB
    }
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
    for (const char* name : {"BUMPLAB_BACKEND", "BUMPLAB_EGL_PLATFORM"})
        if (const char* v = std::getenv(name)) env.push_back(std::string(name) + "=" + v);
    for (const std::string& e : extra) {
        const std::string name = e.substr(0, e.find('=') + 1);
        env.erase(std::remove_if(env.begin(), env.end(), [&](const std::string& x) { return x.rfind(name, 0) == 0; }),
                  env.end());
        env.push_back(e);
    }
    return env;
}

namespace {

// What the child of run() needs, made before it starts.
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
// variable of run() lives across the vfork.
__attribute__((noinline)) pid_t spawn_child(const Spawn& s) {
    const pid_t pid = vfork();
    if (pid != 0) return pid;
    // A session of its own, which is also a process group of its own (kill(-pid) ends it):
    // no controlling terminal, so student code cannot open /dev/tty or push keystrokes into
    // the instructor's shell (TIOCSTI), jailed or not.
    if (setsid() < 0) _exit(126);
    // Killed with the grader (kill -9 of a batch), jailed or not. The forking thread waits
    // for this child, so it outlives it.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    // In the jail, bubblewrap changes to the run's folder (a place inside); outside, here.
    if (chdir(s.dir) != 0) _exit(126);
    const int in = open("/dev/null", O_RDONLY);
    if (in < 0) _exit(126);
    dup2(in, 0), dup2(s.log_fd, 1), dup2(s.log_fd, 2);
    syscall(SYS_close_range, 3u, ~0u, 0u);  // no descriptor of the grader's other threads
    set_limit(RLIMIT_CPU, s.cpu, s.cpu + 1);  // SIGXCPU first, SIGKILL a second later
    set_limit(RLIMIT_AS, s.lim->address_space_bytes, s.lim->address_space_bytes);
    set_limit(RLIMIT_FSIZE, s.lim->file_size_bytes, s.lim->file_size_bytes);
    set_limit(RLIMIT_NPROC, s.lim->processes, s.lim->processes);
    set_limit(RLIMIT_NOFILE, s.lim->open_files, s.lim->open_files);
    set_limit(RLIMIT_CORE, 0, 0);
    // No POSIX message queue can be made (each costs bytes of this limit): a queue outlives
    // its maker, in /dev/mqueue, a channel to the next run.
    set_limit(RLIMIT_MSGQUEUE, 0, 0);
    if (s.own_uid && (syscall(SYS_setgroups, 1, &s.group) != 0 || syscall(SYS_setresgid, s.uid, s.uid, s.uid) != 0 ||
                      syscall(SYS_setresuid, s.uid, s.uid, s.uid) != 0))
        _exit(126);
    execve(s.argv[0], s.argv, s.envp);
    _exit(127);
}

}  // namespace

RunResult run(const std::vector<std::string>& argv0, const std::string& workdir,
              const std::vector<std::string>& env, const Limits& lim, const Jail& jail,
              const std::function<long()>& progress) {
    RunResult result;
    // As root, student code runs as a uid of its own, jailed or not: in the fallback that uid
    // is what keeps it out of the build and the instructor's files (grader/view.hpp).
    const bool switch_uid = geteuid() == 0 && (jail.enabled || jail.own_uid);
    uid_t uid = geteuid();
    if (switch_uid) {
        try {
            uid = jail.uid ? uid_t(jail.uid) : uid_t(new_child_uid());
        } catch (const std::exception& e) {
            result.output = e.what();
            return result;
        }
    }
    // Without the jail the child sees the machine's shared folders: closed to it where an ACL
    // could do it (open_shared_folders), watched where not, and emptied of its files after it.
    const bool shared = switch_uid && !jail.enabled && jail.own_uid;
    const std::vector<std::string> unclosed = shared ? open_shared_folders() : std::vector<std::string>{};
    const std::vector<std::string> writable = writable_dirs(jail);
    const gid_t student_group = kStudentGroup;  // grader/view.hpp: the trees refuse it
    if (switch_uid) {
        // The writable folders belong to the child's own uid (it runs as nobody else), and
        // only to it (mode 0700: no other run's uid reads them).
        std::error_code ec;
        for (const auto& d : writable) {
            chmod(d.c_str(), 0700);
            if (chown(d.c_str(), uid, uid) != 0) continue;
            for (auto it = fs::recursive_directory_iterator(d, ec); !ec && it != fs::recursive_directory_iterator();
                 it.increment(ec))
                if (lchown(it->path().c_str(), uid, uid) != 0) break;
        }
    }
    const std::vector<std::string> argv = jail.enabled ? jail_argv(argv0, workdir, jail, uid) : argv0;
    // stdout and stderr go to an unlinked file: the child cannot swap it for a link to
    // something the grader would then read back into the feedback.
    std::string log_name = (fs::temp_directory_path() / "bumplab-output-XXXXXX").string();
    const int log_fd = mkostemp(log_name.data(), O_CLOEXEC);
    if (log_fd < 0) {
        result.output = std::string("no file for the output: ") + std::strerror(errno);
        return result;
    }
    unlink(log_name.c_str());
    const std::vector<std::string> envs = child_environment(env);
    std::vector<char*> cargv, cenv;
    for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
    cargv.push_back(nullptr);
    for (const auto& e : envs) cenv.push_back(const_cast<char*>(e.c_str()));
    cenv.push_back(nullptr);
    const long long cpu = (long long)(lim.cpu_seconds + 0.999);

    const auto start = std::chrono::steady_clock::now();
    const Spawn spawn{jail.enabled ? "/" : workdir.c_str(), log_fd, cpu, &lim, switch_uid && !jail.enabled, uid,
                      student_group, cargv.data(), cenv.data()};
    const pid_t pid = spawn_child(spawn);
    if (pid < 0) {
        result.output = std::string("fork failed: ") + std::strerror(errno);
        close(log_fd);
        return result;
    }
    int status = 0;
    bool wall_timeout = false, idle_timeout = false;
    long last_progress = progress ? progress() : 0;
    double last_progress_at = 0;
    for (int tick = 1;; ++tick) {
        const pid_t w = waitpid(pid, &status, WNOHANG);
        if (w == pid) break;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (progress && tick % 2 == 0) {  // every 10 ms: a batch's gate opens here (run_batch)
            const long now = progress();
            if (now != last_progress) last_progress = now, last_progress_at = elapsed;
            else if (elapsed - last_progress_at > lim.idle_seconds) idle_timeout = true;
        }
        if (elapsed > lim.wall_seconds) wall_timeout = true;
        // Each file is capped by RLIMIT_FSIZE, their sum here; with or without the jail (the
        // folders are the run's own either way, so the fallback keeps this limit too).
        else if (tick % 20 == 0 && tree_bytes(writable) + shared_bytes(unclosed, uid, writable) > jail.disk_bytes)
            result.over_disk_quota = true;
        if (wall_timeout || idle_timeout || result.over_disk_quota) {
            // The group holds bwrap; what runs inside the jail dies with it (--die-with-parent
            // and the jail's own pid namespace).
            kill(-pid, SIGKILL);
            waitpid(pid, &status, 0);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(-pid, SIGKILL);  // whatever the child left behind in its group
    result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (switch_uid) sweep_uid(uid);  // and in the jail (or the fallback), under its uid
    // Now that nothing of the uid runs: what it left in the shared folders goes (at most
    // 5 s of it: the writes were refused or counted against the quota), and with it its
    // System V objects. A run of the reference's own code that had a uid only for the jail
    // gives its folders (the reference cache's entries) back to the grader.
    if (shared) {
        OwnedWalk w{uid, true, identities(writable), std::chrono::steady_clock::now() + std::chrono::seconds(5)};
        walk_shared(shared_folders().all, w);
        remove_ipc(uid);
    }
    if (switch_uid && !jail.own_uid) give_back(writable, uid);

    result.output = read_head_tail(log_fd, lim.output_keep_bytes);
    close(log_fd);

    int signal = 0;
    if (WIFSIGNALED(status)) signal = WTERMSIG(status);
    else if (jail.enabled && WEXITSTATUS(status) > 128 && WEXITSTATUS(status) < 128 + 65)
        signal = WEXITSTATUS(status) - 128;  // bubblewrap reports its child's death by signal N as 128 + N
    const bool jail_failed = jail.enabled && (result.output.rfind("bwrap: ", 0) == 0 || result.output.rfind("setpriv: ", 0) == 0);
    classify(result, signal ? -1 : WEXITSTATUS(status), signal, wall_timeout || idle_timeout, lim, jail_failed);
    return result;
}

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

}  // namespace grader
