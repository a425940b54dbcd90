#include "grader/untrusted.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace grader::untrusted {

namespace {

// An open descriptor, closed when it goes.
struct Fd {
    int fd = -1;
    explicit Fd(int f = -1) : fd(f) {}
    Fd(Fd&& o) noexcept : fd(o.fd) { o.fd = -1; }
    Fd& operator=(Fd&& o) noexcept {
        std::swap(fd, o.fd);
        return *this;
    }
    Fd(const Fd&) = delete;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

Kind kind_of_mode(mode_t m) {
    if (S_ISREG(m)) return Kind::regular;
    if (S_ISDIR(m)) return Kind::folder;
    if (S_ISLNK(m)) return Kind::link;
    if (S_ISFIFO(m)) return Kind::fifo;
    if (S_ISSOCK(m)) return Kind::socket;
    if (S_ISCHR(m) || S_ISBLK(m)) return Kind::device;
    return Kind::other;
}

// The components of `rel`: plain names only (no "", ".", ".." and no NUL).
std::vector<std::string> components(std::string_view rel) {
    std::vector<std::string> out;
    std::size_t at = 0;
    while (at <= rel.size() && !rel.empty()) {
        const std::size_t slash = std::min(rel.find('/', at), rel.size());
        const std::string part(rel.substr(at, slash - at));
        if (part.empty() || part == "." || part == ".." || part.find('\0') != std::string::npos)
            throw Refused("'" + line(rel) + "' is not a plain path below its folder");
        out.push_back(part);
        at = slash + 1;
    }
    return out;
}

std::string shown(std::string_view rel) { return rel.empty() ? std::string("its folder") : line(rel); }

// The root, opened as a folder without following a link in its last component (the grader
// made every folder above it).
Fd open_root(const fs::path& root) {
    Fd fd(::open(root.c_str(), O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (fd.fd < 0)
        throw Refused("its folder cannot be opened (" + std::string(std::strerror(errno)) + ")");
    return fd;
}

// What one name in the open folder `dir` is: lstat-like, through an O_PATH descriptor that
// opens nothing (no FIFO's open, no device's).
Kind kind_at(int dir, const std::string& name, struct stat* st) {
    Fd p(::openat(dir, name.c_str(), O_PATH | O_NOFOLLOW | O_CLOEXEC));
    if (p.fd < 0) return Kind::missing;
    if (::fstat(p.fd, st) != 0) return Kind::missing;
    return kind_of_mode(st->st_mode);
}

// Walks the folders of `parts` but the last from `root`, each checked to be a folder (not a
// link) before it is entered. Returns the last folder's descriptor; `found` says what stood in
// the way when the walk could not go on.
Fd walk(const fs::path& root, const std::vector<std::string>& parts, std::size_t upto, Kind* blocked,
        std::string* where) {
    Fd dir = open_root(root);
    std::string path;
    for (std::size_t i = 0; i < upto; ++i) {
        path += (path.empty() ? "" : "/") + parts[i];
        struct stat st {};
        const Kind k = kind_at(dir.fd, parts[i], &st);
        if (k != Kind::folder) {
            *blocked = k, *where = path;
            return Fd();
        }
        // O_PATH: passing through a folder needs only the right to search it, as for any path.
        Fd next(::openat(dir.fd, parts[i].c_str(), O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
        if (next.fd < 0) {
            *blocked = Kind::other, *where = path;
            return Fd();
        }
        dir = std::move(next);
    }
    return dir;
}

std::string refusal(Kind k, const std::string& where) {
    return "your code left " + std::string(kind_name(k)) + " at " + line(where) + ", where the grader reads a " +
           (k == Kind::folder ? "file" : "regular file or folder");
}

// Opens the regular file `rel` for reading: its descriptor and size, or nothing when it is
// missing. Refused when anything on the way is not what it should be.
std::optional<std::pair<Fd, std::uint64_t>> open_regular(const fs::path& root, std::string_view rel) {
    const std::vector<std::string> parts = components(rel);
    if (parts.empty()) throw Refused("no file named");
    Kind blocked = Kind::missing;
    std::string where;
    Fd dir = walk(root, parts, parts.size() - 1, &blocked, &where);
    if (dir.fd < 0) {
        if (blocked == Kind::missing) return std::nullopt;
        throw Refused("your code left " + std::string(kind_name(blocked)) + " at " + line(where) +
                      ", where the grader expects a folder");
    }
    struct stat st {};
    const Kind k = kind_at(dir.fd, parts.back(), &st);
    if (k == Kind::missing) return std::nullopt;
    if (k != Kind::regular) throw Refused(refusal(k, std::string(rel)));
    // Opened for reading only now that it is known to be a regular file; O_NONBLOCK and a
    // second fstat in case it was swapped meanwhile (same device and inode, still regular).
    Fd f(::openat(dir.fd, parts.back().c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC));
    if (f.fd < 0) throw Refused(line(rel) + " cannot be opened (" + std::strerror(errno) + ")");
    struct stat again {};
    if (::fstat(f.fd, &again) != 0 || !S_ISREG(again.st_mode) || again.st_dev != st.st_dev || again.st_ino != st.st_ino)
        throw Refused(line(rel) + " changed while the grader opened it");
    return std::make_pair(std::move(f), std::uint64_t(again.st_size));
}

std::string read_fd(int fd, std::uint64_t offset, std::size_t n) {
    std::string s(n, '\0');
    std::size_t got = 0;
    while (got < n) {
        const ssize_t r = ::pread(fd, s.data() + got, n - got, off_t(offset + got));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) break;
        got += std::size_t(r);
    }
    s.resize(got);
    return s;
}

std::string size_text(std::uint64_t n) {
    if (n >= (1ull << 20)) return std::to_string(n >> 20) + " MiB";
    if (n >= 1024) return std::to_string(n >> 10) + " KiB";
    return std::to_string(n) + " bytes";
}

// One code point from `s` at `i` (strict UTF-8: no overlong forms, no surrogates, at most
// U+10FFFF): its value and length, or length 0 for an invalid sequence.
std::pair<char32_t, std::size_t> decode(std::string_view s, std::size_t i) {
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned c = b(i);
    if (c < 0x80) return {c, 1};
    std::size_t n = 0;
    char32_t cp = 0, min = 0;
    if ((c & 0xE0) == 0xC0) n = 2, cp = c & 0x1F, min = 0x80;
    else if ((c & 0xF0) == 0xE0) n = 3, cp = c & 0x0F, min = 0x800;
    else if ((c & 0xF8) == 0xF0) n = 4, cp = c & 0x07, min = 0x10000;
    else return {0, 0};
    if (i + n > s.size()) return {0, 0};
    for (std::size_t k = 1; k < n; ++k) {
        if ((b(i + k) & 0xC0) != 0x80) return {0, 0};
        cp = (cp << 6) | (b(i + k) & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return {0, 0};
    return {cp, n};
}

// Characters shown escaped: controls (C0, DEL, C1) and those that move or reorder text.
bool escaped(char32_t cp, bool keep_lines) {
    if (keep_lines && (cp == '\n' || cp == '\t')) return false;
    if (cp < 0x20 || cp == 0x7F || (cp >= 0x80 && cp <= 0x9F)) return true;
    return cp == 0x061C || cp == 0x200E || cp == 0x200F || (cp >= 0x2028 && cp <= 0x202E) ||
           (cp >= 0x2066 && cp <= 0x2069) || cp == 0xFEFF;
}

std::string hex_escape(char32_t cp) {
    char buf[16];
    if (cp == '\n') return "\\n";
    if (cp == '\t') return "\\t";
    if (cp == '\r') return "\\r";
    if (cp < 0x80) std::snprintf(buf, sizeof buf, "\\x%02x", unsigned(cp));
    else std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(cp));
    return buf;
}

std::string clean(std::string_view s, std::size_t max_bytes, bool keep_lines) {
    std::string out;
    out.reserve(std::min(s.size(), max_bytes) + 16);
    for (std::size_t i = 0; i < s.size();) {
        if (out.size() >= max_bytes) {
            out += " [... " + std::to_string(s.size() - i) + " more bytes]";
            break;
        }
        const auto [cp, n] = decode(s, i);
        if (n == 0) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02X", unsigned(static_cast<unsigned char>(s[i])));
            out += buf;
            ++i;
            continue;
        }
        if (escaped(cp, keep_lines)) out += hex_escape(cp);
        else out.append(s.substr(i, n));
        i += n;
    }
    return out;
}

// What the link `rel` below `root` points at (read, never followed); "" when it is no link.
std::string link_target(const fs::path& root, const std::string& rel) {
    const std::vector<std::string> parts = components(rel);
    Kind blocked = Kind::missing;
    std::string where;
    Fd dir = walk(root, parts, parts.size() - 1, &blocked, &where);
    if (dir.fd < 0) return "";
    char buf[4096];
    const ssize_t n = ::readlinkat(dir.fd, parts.back().c_str(), buf, sizeof buf);
    return n > 0 ? std::string(buf, std::size_t(n)) : "";
}

}  // namespace

const char* kind_name(Kind k) {
    switch (k) {
        case Kind::missing: return "nothing";
        case Kind::regular: return "a regular file";
        case Kind::folder: return "a folder";
        case Kind::link: return "a symbolic link";
        case Kind::fifo: return "a FIFO (named pipe)";
        case Kind::socket: return "a socket";
        case Kind::device: return "a device file";
        case Kind::other: return "something that is neither a file nor a folder";
    }
    return "?";
}

Kind kind_of(const fs::path& root, std::string_view rel) {
    const std::vector<std::string> parts = components(rel);
    if (parts.empty()) return Kind::folder;
    Kind blocked = Kind::missing;
    std::string where;
    Fd dir = walk(root, parts, parts.size() - 1, &blocked, &where);
    if (dir.fd < 0) return blocked;
    struct stat st {};
    return kind_at(dir.fd, parts.back(), &st);
}

std::optional<std::string> read_if_present(const fs::path& root, std::string_view rel, std::size_t max_bytes) {
    auto f = open_regular(root, rel);
    if (!f) return std::nullopt;
    if (f->second > max_bytes)
        throw Refused(line(rel) + " holds " + size_text(f->second) + ", more than the " + size_text(max_bytes) +
                      " the grader reads of it");
    std::string bytes = read_fd(f->first.fd, 0, std::size_t(f->second));
    if (bytes.size() != f->second) throw Refused(line(rel) + " could not be read whole");
    return bytes;
}

std::string read(const fs::path& root, std::string_view rel, std::size_t max_bytes) {
    auto bytes = read_if_present(root, rel, max_bytes);
    if (!bytes) throw Refused(line(rel) + " is missing");
    return std::move(*bytes);
}

std::string head_tail(const fs::path& root, std::string_view rel, std::size_t keep) {
    auto f = open_regular(root, rel);
    if (!f) return "";
    const std::uint64_t size = f->second, half = keep / 2;
    if (size <= keep) return read_fd(f->first.fd, 0, std::size_t(size));
    return read_fd(f->first.fd, 0, std::size_t(half)) + "\n[... " + std::to_string(size - 2 * half) +
           " bytes elided ...]\n" + read_fd(f->first.fd, size - half, std::size_t(half));
}

std::vector<Entry> list(const fs::path& root, std::string_view rel, std::size_t max_entries) {
    const std::vector<std::string> parts = components(rel);
    Kind blocked = Kind::missing;
    std::string where;
    Fd dir = walk(root, parts, parts.size(), &blocked, &where);
    if (dir.fd < 0) {
        if (blocked == Kind::missing) throw Refused(shown(rel) + " is missing");
        throw Refused("your code left " + std::string(kind_name(blocked)) + " at " + line(where) +
                      ", where the grader expects a folder");
    }
    const int listing = ::openat(dir.fd, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (listing < 0) throw Refused(shown(rel) + " cannot be listed (" + std::strerror(errno) + ")");
    DIR* d = ::fdopendir(listing);
    if (!d) {
        ::close(listing);
        throw Refused(shown(rel) + " cannot be listed");
    }
    std::vector<Entry> out;
    while (dirent* e = ::readdir(d)) {
        const std::string name = e->d_name;
        if (name == "." || name == "..") continue;
        if (out.size() >= max_entries) {
            ::closedir(d);
            throw Refused(shown(rel) + " holds more than " + std::to_string(max_entries) + " entries");
        }
        struct stat st {};
        Entry en{name, kind_at(dir.fd, name, &st), 0};
        if (en.kind == Kind::regular) en.size = std::uint64_t(st.st_size);
        out.push_back(std::move(en));
    }
    ::closedir(d);
    std::sort(out.begin(), out.end(), [](const Entry& a, const Entry& b) { return a.name < b.name; });
    return out;
}

bool copy_tree(const fs::path& root, std::string_view rel, const fs::path& dst, std::size_t max_files,
               std::uint64_t max_bytes, std::vector<std::string>* skipped) {
    std::size_t files = 0;
    std::uint64_t bytes = 0;
    std::error_code ec;
    // Depth first, by relative paths: each folder listed through list(), each file read
    // through read() (the same checks as every other read).
    struct Pending {
        std::string rel;
        fs::path to;
    };
    std::vector<Pending> todo{{std::string(rel), dst}};
    try {
        while (!todo.empty()) {
            const Pending p = todo.back();
            todo.pop_back();
            if (!fs::create_directory(p.to, ec) || ec) throw Refused("");
            for (const Entry& e : list(root, p.rel, max_files)) {
                const std::string child = p.rel.empty() ? e.name : p.rel + "/" + e.name;
                if (++files > max_files) throw Refused("");
                if (e.kind == Kind::folder) {
                    // Each folder is walked to from the root again: a tree nested thousands deep
                    // would cost the square of its depth. No run writes deeper than a few.
                    if (std::count(child.begin(), child.end(), '/') >= 16) throw Refused("");
                    todo.push_back({child, p.to / e.name});
                } else if (e.kind == Kind::regular) {
                    bytes += e.size;
                    if (bytes > max_bytes) throw Refused("");
                    const std::string data = read(root, child, std::size_t(max_bytes));
                    const fs::path to = p.to / e.name;
                    const int out = ::open(to.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
                    if (out < 0) throw Refused("");
                    std::size_t put = 0;
                    while (put < data.size()) {
                        const ssize_t w = ::write(out, data.data() + put, data.size() - put);
                        if (w < 0 && errno == EINTR) continue;
                        if (w <= 0) break;
                        put += std::size_t(w);
                    }
                    const bool ok = put == data.size() && ::close(out) == 0;
                    if (!ok) throw Refused("");
                } else {
                    // Kept as what they are, so that a reader of the copy refuses them by name
                    // as it would have refused the original: a link with the same target (never
                    // followed), a FIFO for a FIFO or any other special file.
                    const fs::path to = p.to / e.name;
                    const std::string target = e.kind == Kind::link ? link_target(root, child) : "";
                    const bool made = e.kind == Kind::link && !target.empty() ? ::symlink(target.c_str(), to.c_str()) == 0
                                                                              : ::mkfifo(to.c_str(), 0600) == 0;
                    if (!made) throw Refused("");
                    if (skipped) skipped->push_back(line(child) + ": " + kind_name(e.kind));
                }
            }
        }
    } catch (const Refused&) {
        fs::remove_all(dst, ec);
        return false;
    }
    return true;
}

std::string line(std::string_view bytes, std::size_t max_bytes) { return clean(bytes, max_bytes, false); }
std::string text(std::string_view bytes, std::size_t max_bytes) { return clean(bytes, max_bytes, true); }
bool is_clean_line(std::string_view bytes) { return line(bytes, bytes.size() + 1) == bytes; }

}  // namespace grader::untrusted

namespace grader {

std::optional<BatchStatus> parse_batch_status(const std::string& text) {
    const nlohmann::json st = nlohmann::json::parse(text, nullptr, false);
    if (st.is_discarded() || !st.is_object()) return std::nullopt;
    BatchStatus s;
    auto integer = [&](const char* key, int fallback, int lo, int hi) -> std::optional<int> {
        if (!st.contains(key)) return fallback;
        const nlohmann::json& v = st.at(key);
        if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi) return std::nullopt;
        return int(v.get<long long>());
    };
    const auto exit_code = integer("exit_code", -1, -1, 255), signal = integer("signal", 0, 0, 64);
    if (!exit_code || !signal) return std::nullopt;
    s.exit_code = *exit_code, s.signal = *signal;
    if (st.contains("wall_seconds")) {
        const nlohmann::json& w = st.at("wall_seconds");
        if (!w.is_number() || !(w.get<double>() >= 0 && w.get<double>() < 1e6)) return std::nullopt;
        s.wall_seconds = w.get<double>();
    }
    if (st.contains("wall_timeout")) {
        if (!st.at("wall_timeout").is_boolean()) return std::nullopt;
        s.wall_timeout = st.at("wall_timeout").get<bool>();
    }
    if (s.exit_code == 126 || (s.exit_code < 0 && s.signal == 0)) return std::nullopt;  // the child could not set up
    return s;
}

std::optional<BatchStatus> read_batch_status(const std::filesystem::path& run_dir) {
    try {
        const auto text = untrusted::read_if_present(run_dir, "status.json", untrusted::Caps{}.status_bytes);
        if (!text) return std::nullopt;
        return parse_batch_status(*text);
    } catch (const untrusted::Refused&) {
        return std::nullopt;
    }
}

std::string read_log(const std::filesystem::path& run_dir, std::size_t keep) {
    try {
        return untrusted::head_tail(run_dir, "log.txt", keep);
    } catch (const untrusted::Refused& e) {
        return std::string("(the grader did not read the log: ") + e.what() + ")";
    }
}

}  // namespace grader
