#include "grader/view.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <algorithm>
#include <cstdint>
#include <sys/stat.h>
#include <unistd.h>

#include "framework/error.hpp"

namespace fs = std::filesystem;

namespace grader {

namespace {

const char* const kInside = "/bumplab";

// `place` is the view's own naming: relative, no "..", no empty part.
void check_place(const std::string& place) {
    const fs::path p(place);
    bool ok = !place.empty() && p.is_relative();
    for (const auto& part : p) ok = ok && part != ".." && part != "." && !part.empty();
    if (!ok) throw bumplab::Error("view: '" + place + "' is not a place inside a view");
}

}  // namespace

View::View(fs::path folder) : folder_(std::move(folder)), jailed_(jail_works()) {
    fs::create_directories(folder_.parent_path());
    chmod(folder_.parent_path().c_str(), 0711);  // the views' folder: no one else lists it
    if (!fs::create_directory(folder_)) throw bumplab::Error(folder_.string() + ": the view's folder exists already");
    chmod(folder_.c_str(), 0750);
}

std::string View::at(const std::string& place) const {
    if (place.empty()) return jailed_ ? kInside : folder_.string();
    for (const auto& [p, host] : writable_)
        if (!jailed_ && p == place) return host;
    return ((jailed_ ? fs::path(kInside) : folder_) / place).string();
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
    if (jailed_) fs::create_directories(folder_ / place);
    writable_.emplace_back(place, fs::absolute(dir).string());
    return at(place);
}

Jail View::jail(bool untrusted) const {
    Jail j;
    j.enabled = jailed_;
    j.own_uid = untrusted;
    if (jailed_) {
        j.read_only_at.emplace_back(kInside, folder_.string());
        for (const auto& [place, host] : writable_) j.writable_at.emplace_back(std::string(kInside) + "/" + place, host);
    } else {
        for (const auto& [place, host] : writable_) j.writable.push_back(host);
    }
    // The child's uid (as root), new for this run (new_child_uid), is the view's group: it may
    // read the view, and change nothing in it (the folders are root's, mode 0750; the files
    // keep their own modes). A file that others may not read (a solutions/ kept 0600, an
    // output its student's code made 0600 and another run is given) is replaced by a copy of
    // root's that they may: the child must read what its view holds, the reference's code
    // run on a student's data with that student's own protections included.
    if (geteuid() == 0 && (jailed_ || untrusted)) {
        j.uid = new_child_uid();
        const gid_t group = gid_t(j.uid);
        std::error_code ec;
        if (chown(folder_.c_str(), 0, group) == 0)
            for (auto it = fs::recursive_directory_iterator(folder_, ec); !ec && it != fs::recursive_directory_iterator();
                 it.increment(ec)) {
                struct stat st {};
                if (lstat(it->path().c_str(), &st) != 0) continue;
                if (S_ISDIR(st.st_mode)) {
                    if (chown(it->path().c_str(), 0, group) != 0) break;
                    chmod(it->path().c_str(), 0750);
                } else if (S_ISREG(st.st_mode) && !(st.st_mode & S_IROTH)) {
                    const fs::path copy = it->path().string() + ".readable";
                    std::error_code e2;
                    fs::copy_file(it->path(), copy, fs::copy_options::overwrite_existing, e2);
                    if (!e2 && chmod(copy.c_str(), (st.st_mode & 0111) ? 0755 : 0644) == 0) fs::rename(copy, it->path(), e2);
                    if (e2) fs::remove(copy, e2);
                }
            }
    }
    return j;
}

std::vector<std::string> protect_trees(const std::vector<std::string>& trees) {
    std::vector<std::string> changed;
    if (geteuid() != 0 || jail_works()) return changed;
    for (const auto& t : trees) {
        if (t.empty()) continue;
        std::error_code ec;
        const fs::path p = fs::canonical(t, ec);
        // Never the system's shared folders: only a tree of bumplab's own (or the output).
        if (ec || p == "/" || p == "/tmp" || p == "/home" || p == "/root" || p == "/usr" || p == "/var" ||
            p == fs::temp_directory_path())
            continue;
        struct stat st {};
        if (stat(p.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || (st.st_mode & S_IRWXO) == 0) continue;
        // An ACL entry for the student group, which no one else has: the tree stays as open
        // to everyone else as it was. Only where the file system has no ACLs, the "other"
        // bits go (and stay gone).
        if (set_student_group_acl(p.string(), 0)) continue;
        if (chmod(p.c_str(), st.st_mode & 07770) == 0) changed.push_back(p.string() + " (no ACLs there: closed to all other users)");
    }
    return changed;
}

}  // namespace grader
