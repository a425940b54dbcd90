// What a child left, read as hostile data (grader/untrusted.hpp): the rules, the caps and the
// messages; the system's calls are untrusted_posix.cpp's or untrusted_windows.cpp's
// (grader/untrusted_os.hpp).
#include "grader/untrusted.hpp"

#include <algorithm>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "grader/untrusted_os.hpp"

namespace fs = std::filesystem;

namespace grader::untrusted {

namespace {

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

// Walks the folders of `parts` but the last from `root`, each checked to be a folder (not a
// link) before it is entered. Returns the last folder; `blocked` and `where` say what stood
// in the way when the walk could not go on.
os::Node walk(const fs::path& root, const std::vector<std::string>& parts, std::size_t upto, Kind* blocked,
              std::string* where) {
    os::Node dir = os::open_root(root);
    std::string path;
    for (std::size_t i = 0; i < upto; ++i) {
        path += (path.empty() ? "" : "/") + parts[i];
        const Kind k = os::stat_at(dir, parts[i]).kind;
        if (k != Kind::folder) {
            *blocked = k, *where = path;
            return os::Node();
        }
        os::Node next = os::enter(std::move(dir), parts[i]);
        if (!next.ok()) {
            *blocked = Kind::other, *where = path;
            return os::Node();
        }
        dir = std::move(next);
    }
    return dir;
}

std::string refusal(Kind k, const std::string& where) {
    return "your code left " + std::string(kind_name(k)) + " at " + line(where) + ", where the grader reads a " +
           (k == Kind::folder ? "file" : "regular file or folder");
}

// Opens the regular file `rel` for reading: the open file and its size, or nothing when it is
// missing. Refused when anything on the way is not what it should be.
std::optional<std::pair<os::Node, std::uint64_t>> open_regular(const fs::path& root, std::string_view rel) {
    const std::vector<std::string> parts = components(rel);
    if (parts.empty()) throw Refused("no file named");
    Kind blocked = Kind::missing;
    std::string where;
    os::Node dir = walk(root, parts, parts.size() - 1, &blocked, &where);
    if (!dir.ok()) {
        if (blocked == Kind::missing) return std::nullopt;
        throw Refused("your code left " + std::string(kind_name(blocked)) + " at " + line(where) +
                      ", where the grader expects a folder");
    }
    const os::Stat st = os::stat_at(dir, parts.back());
    if (st.kind == Kind::missing) return std::nullopt;
    if (st.kind != Kind::regular) throw Refused(refusal(st.kind, std::string(rel)));
    // Opened for reading only now that it is known to be a regular file, and looked at again
    // in case it was swapped meanwhile (the same file, still regular).
    os::Stat again;
    std::string why;
    os::Node f = os::open_file(dir, parts.back(), &again, &why);
    if (!f.ok()) throw Refused(line(rel) + " cannot be opened (" + why + ")");
    if (again.kind != Kind::regular || again.id[0] != st.id[0] || again.id[1] != st.id[1])
        throw Refused(line(rel) + " changed while the grader opened it");
    return std::make_pair(std::move(f), again.size);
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
    os::Node dir = walk(root, parts, parts.size() - 1, &blocked, &where);
    return dir.ok() ? os::link_target(dir, parts.back()) : "";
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
    os::Node dir = walk(root, parts, parts.size() - 1, &blocked, &where);
    if (!dir.ok()) return blocked;
    return os::stat_at(dir, parts.back()).kind;
}

std::optional<std::string> read_if_present(const fs::path& root, std::string_view rel, std::size_t max_bytes) {
    auto f = open_regular(root, rel);
    if (!f) return std::nullopt;
    if (f->second > max_bytes)
        throw Refused(line(rel) + " holds " + size_text(f->second) + ", more than the " + size_text(max_bytes) +
                      " the grader reads of it");
    std::string bytes = os::read_at(f->first, 0, std::size_t(f->second));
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
    if (size <= keep) return os::read_at(f->first, 0, std::size_t(size));
    return os::read_at(f->first, 0, std::size_t(half)) + "\n[... " + std::to_string(size - 2 * half) +
           " bytes elided ...]\n" + os::read_at(f->first, size - half, std::size_t(half));
}

std::vector<Entry> list(const fs::path& root, std::string_view rel, std::size_t max_entries) {
    const std::vector<std::string> parts = components(rel);
    Kind blocked = Kind::missing;
    std::string where;
    os::Node dir = walk(root, parts, parts.size(), &blocked, &where);
    if (!dir.ok()) {
        if (blocked == Kind::missing) throw Refused(shown(rel) + " is missing");
        throw Refused("your code left " + std::string(kind_name(blocked)) + " at " + line(where) +
                      ", where the grader expects a folder");
    }
    std::vector<os::Named> named;
    std::string why;
    if (!os::list(dir, max_entries, named, &why)) throw Refused(shown(rel) + " cannot be listed (" + why + ")");
    if (named.size() > max_entries)
        throw Refused(shown(rel) + " holds more than " + std::to_string(max_entries) + " entries");
    std::vector<Entry> out;
    for (os::Named& n : named) out.push_back({std::move(n.name), n.st.kind, n.st.kind == Kind::regular ? n.st.size : 0});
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
                    if (!os::write_new(to, data)) throw Refused("");
                } else {
                    // Kept as what they are, so that a reader of the copy refuses them by name
                    // as it would have refused the original: a link with the same target (never
                    // followed), a FIFO for a FIFO or any other special file.
                    const fs::path to = p.to / e.name;
                    const std::string target = e.kind == Kind::link ? link_target(root, child) : "";
                    if (!os::make_special(to, e.kind, target)) throw Refused("");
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
