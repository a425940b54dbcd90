#include "grader/view.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <algorithm>
#include <cstdint>
#include <sys/stat.h>
#include <sys/xattr.h>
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
    // The child's uid (as root) is the view's group: it may read the view, and change nothing
    // in it (the folders are root's, mode 0750; the files keep their own modes).
    if (geteuid() == 0 && (jailed_ || untrusted)) {
        const gid_t group = gid_t(child_uid());
        std::error_code ec;
        if (chown(folder_.c_str(), 0, group) == 0)
            for (auto it = fs::recursive_directory_iterator(folder_, ec); !ec && it != fs::recursive_directory_iterator();
                 it.increment(ec))
                if (it->is_directory(ec) && !it->is_symlink(ec)) {
                    if (chown(it->path().c_str(), 0, group) != 0) break;
                    chmod(it->path().c_str(), 0750);
                }
    }
    return j;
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

// Adds "group kStudentGroup: no rights" to the folder's access ACL (kept: every entry it has).
// A process in that group is then refused the folder even where "other" may read it: POSIX
// ACLs check a matching group entry and do not fall through to "other". Returns false where
// the file system has no ACLs.
bool deny_student_group(const fs::path& dir, const struct stat& st) {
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
        if (e.tag == kGroup && e.id == kStudentGroup && e.perm == 0) return true;  // there already
    acl.erase(std::remove_if(acl.begin(), acl.end(), [](const AclEntry& e) { return e.tag == kGroup && e.id == kStudentGroup; }),
              acl.end());
    acl.push_back({kGroup, 0, kStudentGroup});
    // A named entry needs a mask; one that lets the owning group keep what it has.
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
    return setxattr(dir.c_str(), "system.posix_acl_access", out.data(), out.size(), 0) == 0;
}

}  // namespace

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
        if (deny_student_group(p, st)) continue;
        if (chmod(p.c_str(), st.st_mode & 07770) == 0) changed.push_back(p.string() + " (no ACLs there: closed to all other users)");
    }
    return changed;
}

}  // namespace grader
