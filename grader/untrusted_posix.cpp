// grader/untrusted_os.hpp on POSIX: O_PATH descriptors (which open nothing: no FIFO's open,
// no device's), openat with O_NOFOLLOW, and fstat before each step.
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "grader/untrusted_os.hpp"

namespace fs = std::filesystem;

namespace grader::untrusted::os {

Node::Node(Node&& o) noexcept : handle(o.handle) { o.handle = -1; }
Node& Node::operator=(Node&& o) noexcept {
    std::swap(handle, o.handle);
    return *this;
}
Node::~Node() {
    if (handle >= 0) ::close(int(handle));
}

namespace {

Node node(int fd) {
    Node n;
    n.handle = fd < 0 ? -1 : fd;
    return n;
}
int fd(const Node& n) { return int(n.handle); }

Kind kind_of_mode(mode_t m) {
    if (S_ISREG(m)) return Kind::regular;
    if (S_ISDIR(m)) return Kind::folder;
    if (S_ISLNK(m)) return Kind::link;
    if (S_ISFIFO(m)) return Kind::fifo;
    if (S_ISSOCK(m)) return Kind::socket;
    if (S_ISCHR(m) || S_ISBLK(m)) return Kind::device;
    return Kind::other;
}

Stat stat_of(const struct stat& st) {
    Stat s;
    s.kind = kind_of_mode(st.st_mode);
    s.size = s.kind == Kind::regular ? std::uint64_t(st.st_size) : 0;
    s.id[0] = std::uint64_t(st.st_dev), s.id[1] = std::uint64_t(st.st_ino);
    return s;
}

}  // namespace

Node open_root(const fs::path& root) {
    Node n = node(::open(root.c_str(), O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (!n.ok())
        throw Refused("its folder cannot be opened (" + std::string(std::strerror(errno)) + ")");
    return n;
}

Stat stat_at(const Node& dir, const std::string& name) {
    const Node p = node(::openat(fd(dir), name.c_str(), O_PATH | O_NOFOLLOW | O_CLOEXEC));
    struct stat st {};
    if (!p.ok() || ::fstat(fd(p), &st) != 0) return Stat{};
    return stat_of(st);
}

Node enter(Node dir, const std::string& name) {
    // O_PATH: passing through a folder needs only the right to search it, as for any path.
    return node(::openat(fd(dir), name.c_str(), O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
}

Node open_file(const Node& dir, const std::string& name, Stat* again, std::string* why) {
    // O_NONBLOCK: a FIFO swapped in since the look does not block the grader.
    Node f = node(
        ::openat(fd(dir), name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC));
    if (!f.ok()) {
        *why = std::strerror(errno);
        return f;
    }
    struct stat st {};
    if (::fstat(fd(f), &st) != 0) {
        *why = std::strerror(errno);
        return Node();
    }
    *again = stat_of(st);
    return f;
}

std::string read_at(const Node& file, std::uint64_t offset, std::size_t n) {
    std::string s(n, '\0');
    std::size_t got = 0;
    while (got < n) {
        const ssize_t r = ::pread(fd(file), s.data() + got, n - got, off_t(offset + got));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) break;
        got += std::size_t(r);
    }
    s.resize(got);
    return s;
}

bool list(const Node& dir, std::size_t max_entries, std::vector<Named>& out, std::string* why) {
    const int listing = ::openat(fd(dir), ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (listing < 0) {
        *why = std::strerror(errno);
        return false;
    }
    DIR* d = ::fdopendir(listing);
    if (!d) {
        ::close(listing);
        *why = "fdopendir failed";
        return false;
    }
    while (dirent* e = ::readdir(d)) {
        const std::string name = e->d_name;
        if (name == "." || name == "..") continue;
        out.push_back({name, stat_at(dir, name)});
        if (out.size() > max_entries) break;
    }
    ::closedir(d);
    return true;
}

std::string link_target(const Node& dir, const std::string& name) {
    char buf[4096];
    const ssize_t n = ::readlinkat(fd(dir), name.c_str(), buf, sizeof buf);
    return n > 0 ? std::string(buf, std::size_t(n)) : "";
}

bool write_new(const fs::path& to, const std::string& data) {
    const int out = ::open(to.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (out < 0) return false;
    std::size_t put = 0;
    while (put < data.size()) {
        const ssize_t w = ::write(out, data.data() + put, data.size() - put);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) break;
        put += std::size_t(w);
    }
    return ::close(out) == 0 && put == data.size();
}

bool make_special(const fs::path& to, Kind kind, const std::string& target) {
    return kind == Kind::link && !target.empty() ? ::symlink(target.c_str(), to.c_str()) == 0
                                                 : ::mkfifo(to.c_str(), 0600) == 0;
}

}  // namespace grader::untrusted::os
