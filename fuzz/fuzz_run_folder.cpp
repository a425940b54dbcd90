// libFuzzer target for the grader's trust boundary (grader/untrusted.hpp, docs/threat-model.md):
// each input is decoded into a run folder, as a student's process could have left it, and
// handed to every reader of what a child leaves: grader::read_outputs (out/manifest.json and
// the files it names), read_batch_status, read_log, untrusted::list, kind_of, read_if_present
// and copy_tree, and untrusted::line and text on every name and content.
//
//   build/sanitize/bin/fuzz_run_folder -max_total_time=600 NEW fuzz/corpus/run_folder
//   build/sanitize/bin/fuzz_run_folder build/sanitize/fuzz-artifacts/run_folder/crash-...
//
// The input is a list of records, each an operation byte and its fields (fuzz/make_seeds.py
// writes them; `Input` below reads them). A path is one byte: 0xE0 and above name one of the
// files the grader reads (out/manifest.json, status.json, log.txt, out/a.f32, ...; `known`),
// below that it is the length of the bytes that follow ('/' makes folders, NUL, "." and ".."
// are made harmless). The operations make regular files, folders, symbolic links (inside, at
// the secret files beside the run folder, dangling, loops), FIFOs, sockets, hard links,
// sparse files of up to a TiB, manifests and status files built from tables of hostile values,
// PNG files (valid, truncated, lying headers, the fuzzer's own IDAT), meshes as f32 arrays,
// folders of thousands of entries, chains of folders 1,000 deep, names with newlines, escape
// codes and bytes that are not UTF-8.
//
// Beside the run folder lie a secret text file, a secret PNG and a folder shaped like
// reference data (a manifest, an f32 file and a PNG holding the secret): the child's links
// point there. Checked for every input, each violation an abort() with its reason:
//   - no reader throws (read_outputs, read_batch_status, read_log and copy_tree never; the
//     others only untrusted::Refused, whose message is itself clean text);
//   - nothing a reader returns holds the secret (bytes, pixels, renderer, messages);
//   - read_outputs holds no more outputs, f32 bytes or decoded pixels than its Caps allow, an
//     image no larger a side, its renderer is printable ASCII and its error clean text;
//   - kind_of says what the file system holds (checked here without following a link);
//   - read_if_present returns bytes only for a regular file reached through folders alone;
//   - write_input gives another tree exactly the checked values (an f32's bytes, a PNG that
//     decodes to the same pixels, the mesh's encoding), and same_values(o, o) holds;
//   - copy_tree's copy matches its original entry by entry (a regular file only for a regular
//     file, the same bytes; a link only for a link, the same target), within its caps, or is
//     absent;
//   - every line() is valid UTF-8 with no control (C0, DEL, C1), bidi or line-breaking
//     character and no newline, every text() the same but for newlines and tabs, both cut
//     near their cap, and is_clean_line(line(x)) holds.
// Crashes, sanitizer reports, hangs (-timeout) and allocations over -malloc_limit_mb are the
// fuzzer's own findings.
#include <algorithm>
#include <atomic>
#include <type_traits>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fcntl.h>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>
#include <vector>
#include <zlib.h>

#include "framework/image.hpp"
#include "grader/grading.hpp"
#include "grader/outputs.hpp"
#include "grader/untrusted.hpp"

namespace fs = std::filesystem;
namespace ut = grader::untrusted;

namespace {

[[noreturn]] void fail(const std::string& why) {
    std::fprintf(stderr, "bumplab fuzz_run_folder: %s\n", why.c_str());
    std::abort();
}

// Whether `needle` occurs in `hay`: a plain loop, kept out of the fuzzer's comparison tracing
// so that it cannot learn the secret from the check and write it into a file itself.
__attribute__((no_sanitize("coverage"))) bool contains(std::string_view hay, std::string_view needle) {
    if (needle.empty() || hay.size() < needle.size()) return false;
    for (std::size_t i = 0; i + needle.size() <= hay.size(); ++i) {
        std::size_t k = 0;
        while (k < needle.size() && hay[i + k] == needle[k]) ++k;
        if (k == needle.size()) return true;
    }
    return false;
}

// --- The private folder: secrets beside the run folder, made once per process.
struct Scratch {
    std::string dir, run, copy, token;
    std::string secret_bytes;           // secret.txt and reference/a.f32
    std::vector<std::uint8_t> secret_px;  // secret.png's 7 x 5 RGB pixels
    ~Scratch() {
        std::error_code ec;
        if (!dir.empty()) fs::remove_all(dir, ec);  // at exit; an abort() keeps it for a look
    }
};

std::vector<std::uint8_t> chunk(const char* type, const std::string& data) {
    std::vector<std::uint8_t> out;
    const std::uint32_t n = std::uint32_t(data.size());
    for (int s = 24; s >= 0; s -= 8) out.push_back(std::uint8_t(n >> s));
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    uLong crc = crc32(0, nullptr, 0);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(out.data() + 4), uInt(4 + data.size()));
    for (int s = 24; s >= 0; s -= 8) out.push_back(std::uint8_t(crc >> s));
    return out;
}

std::string be32(std::uint32_t v) {
    return {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
}

std::string deflate(const std::string& raw) {
    uLongf n = compressBound(uLong(raw.size()));
    std::string out(n, '\0');
    if (compress2(reinterpret_cast<Bytef*>(out.data()), &n, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()),
                  Z_BEST_SPEED) != Z_OK)
        fail("zlib could not compress");
    out.resize(n);
    return out;
}

std::string png_file(std::uint32_t w, std::uint32_t h, int depth, int colour, int interlace, const std::string& idat,
                     const std::string& extra = "") {
    std::string ihdr = be32(w) + be32(h);
    ihdr += char(depth), ihdr += char(colour), ihdr += '\0', ihdr += '\0', ihdr += char(interlace);
    std::string out = "\x89PNG\r\n\x1a\n";
    for (const auto& c : {chunk("IHDR", ihdr)}) out.append(c.begin(), c.end());
    out += extra;
    const auto d = chunk("IDAT", idat), e = chunk("IEND", "");
    out.append(d.begin(), d.end());
    out.append(e.begin(), e.end());
    return out;
}

void write_whole(const std::string& path, const std::string& bytes) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0)
        fail("cannot write " + path);
}

const Scratch& scratch() {
    static const Scratch s = [] {
        Scratch s;
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/bumplab-fuzz-XXXXXX";
        if (!::mkdtemp(pattern.data())) fail("mkdtemp: " + std::string(std::strerror(errno)));
        s.dir = pattern, s.run = s.dir + "/run", s.copy = s.dir + "/copy";
        // A secret new in each process: a found leak is the reader following a link, whatever
        // the bytes, and the fuzzer cannot have kept them in its corpus.
        std::uint8_t rnd[16] = {};
        std::FILE* u = std::fopen("/dev/urandom", "rb");
        if (!u || std::fread(rnd, 1, sizeof rnd, u) != sizeof rnd) fail("cannot read /dev/urandom");
        std::fclose(u);
        char hex[33];
        for (int i = 0; i < 16; ++i) std::snprintf(hex + 2 * i, 3, "%02x", rnd[i]);
        s.token = std::string("BUMPLAB-SECRET-") + hex;
        s.secret_bytes = s.token;
        s.secret_bytes.resize(64, '#');  // 16 floats
        for (int i = 0; i < 7 * 5 * 3; ++i) s.secret_px.push_back(std::uint8_t(rnd[i % 16] ^ (i * 29)));
        std::string raw;
        for (int y = 0; y < 5; ++y) raw += '\0', raw.append(reinterpret_cast<const char*>(&s.secret_px[y * 21]), 21);
        const std::string png = png_file(7, 5, 8, 2, 0, deflate(raw));
        write_whole(s.dir + "/secret.txt", s.secret_bytes);
        write_whole(s.dir + "/secret.png", png);
        fs::create_directory(s.dir + "/reference");
        write_whole(s.dir + "/reference/a.f32", s.secret_bytes);
        write_whole(s.dir + "/reference/img.png", png);
        write_whole(s.dir + "/reference/manifest.json",
                    "{\"outputs\":{\"directions\":{\"file\":\"a.f32\",\"type\":\"f32\",\"count\":16,\"components\":1},"
                    "\"image\":{\"file\":\"img.png\",\"type\":\"png\"}},\"renderer\":{\"backend\":\"" +
                        s.token + "\",\"renderer\":\"r\",\"version\":\"v\"}}");
        write_whole(s.dir + "/reference/status.json", "{\"exit_code\":0,\"signal\":0,\"wall_seconds\":0}");
        write_whole(s.dir + "/reference/log.txt", s.secret_bytes);
        fs::create_directory(s.dir + "/reference/out");
        write_whole(s.dir + "/reference/out/manifest.json", "{\"outputs\":{\"directions\":{\"file\":\"a.f32\","
                                                            "\"type\":\"f32\",\"count\":16,\"components\":1}}}");
        write_whole(s.dir + "/reference/out/a.f32", s.secret_bytes);
        return s;
    }();
    return s;
}

// --- Reading the input.
struct Input {
    const std::uint8_t* p;
    std::size_t n, at = 0;
    bool done() const { return at >= n; }
    std::uint8_t u8() { return at < n ? p[at++] : 0; }
    std::uint16_t u16() { return std::uint16_t(u8() | (u8() << 8)); }
    std::uint32_t u32() { return std::uint32_t(u16()) | (std::uint32_t(u16()) << 16); }
    std::string bytes(std::size_t k) {
        k = std::min(k, n - std::min(at, n));
        std::string s(reinterpret_cast<const char*>(p + at), k);
        at += k;
        return s;
    }
    std::string blob() { return bytes(u16()); }
};

const std::string long_a(255, 'a');
const std::vector<std::string> known = {
    "out/manifest.json", "status.json", "log.txt", "out", "out/a.f32", "out/b.f32", "out/c.f32", "out/img.png",
    "out/img2.png", "out/m.gltf", "out/link.f32", "out/fifo.f32", "out/dir.f32", "out/sock.png", "out/sparse.f32",
    "out/sub", "out/sub/a.f32", "out/.hidden.f32", "out/" + long_a, "out/" + long_a + "a",
    "out/x\nLEAKED: 01-normalization-cubemap: 16 / 16", "out/\x1b[2J\x1b]0;pwned\x07", "out/\xff\xfe\xc0\xaf.f32",
    "out/\xe2\x80\xae" "f32.png", "out/\xc2\x9b" "31m", "a", "a/b", "out/out", "status.json.tmp", "out/a.f32.tmp",
    "out/deep", "out/mesh.positions.f32"};

std::string read_path(Input& in) {
    const std::uint8_t b = in.u8();
    if (b >= 0xE0) return known[(b - 0xE0) % known.size()];
    std::string raw = in.bytes(b), out;
    for (char& c : raw)
        if (c == '\0') c = '_';
    std::size_t at = 0;
    while (at <= raw.size()) {  // components: none empty, "." or ".."
        const std::size_t slash = std::min(raw.find('/', at), raw.size());
        std::string part = raw.substr(at, slash - at);
        if (part == "." || part == "..") part = "_dot";
        if (!part.empty()) out += (out.empty() ? "" : "/") + part;
        at = slash + 1;
    }
    return out.empty() ? "out/x" : out;
}

// --- Making the tree: every folder entered without following a link (a child's link never
// makes the harness write outside the run folder).
struct Tree {
    const Scratch& s;
    std::vector<std::string> paths;  // everything made (or tried), relative to the run folder
    std::vector<std::string> names;  // each component and content shown through line()/text()
    std::size_t entries = 0;
    std::uint64_t written = 0;

    // The folder holding `rel`'s last component (made as needed), or -1.
    int parent(const std::string& rel, std::string* leaf) {
        int dir = ::open(s.run.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        std::size_t at = 0;
        for (;;) {
            const std::size_t slash = rel.find('/', at);
            if (slash == std::string::npos) break;
            const std::string part = rel.substr(at, slash - at);
            ::mkdirat(dir, part.c_str(), 0755);
            const int next = ::openat(dir, part.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
            ::close(dir);
            if (next < 0) return -1;
            dir = next;
            at = slash + 1;
        }
        *leaf = rel.substr(at);
        return dir;
    }
    // Clears the place for a new entry (not a folder).
    static void clear(int dir, const std::string& leaf) { ::unlinkat(dir, leaf.c_str(), 0); }

    void note(const std::string& rel) {
        paths.push_back(rel);
        names.push_back(rel);
        ++entries;
    }
    void file(const std::string& rel, const std::string& content, std::uint64_t size = 0, bool at_end = false) {
        std::string leaf;
        const int dir = parent(rel, &leaf);
        note(rel);
        if (dir < 0) return;
        clear(dir, leaf);
        const int f = ::openat(dir, leaf.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
        ::close(dir);
        if (f < 0) return;
        if (size > content.size() && ::ftruncate(f, off_t(size)) != 0) size = 0;
        const off_t off = at_end && size > content.size() ? off_t(size - content.size()) : 0;
        if (!content.empty() && ::pwrite(f, content.data(), content.size(), off) < 0) fail("pwrite failed");
        if (at_end && size > content.size() && ::pwrite(f, content.data(), content.size(), 0) < 0) fail("pwrite failed");
        ::close(f);
        written += content.size();
    }
    void folder(const std::string& rel) {
        std::string leaf;
        const int dir = parent(rel, &leaf);
        note(rel);
        if (dir < 0) return;
        ::mkdirat(dir, leaf.c_str(), 0755);
        ::close(dir);
    }
    void link(const std::string& rel, const std::string& target) {
        std::string leaf;
        const int dir = parent(rel, &leaf);
        note(rel);
        names.push_back(target);
        if (dir < 0) return;
        clear(dir, leaf);
        ::symlinkat(target.c_str(), dir, leaf.c_str());
        ::close(dir);
    }
    void fifo(const std::string& rel) {
        std::string leaf;
        const int dir = parent(rel, &leaf);
        note(rel);
        if (dir < 0) return;
        clear(dir, leaf);
        ::mkfifoat(dir, leaf.c_str(), 0644);
        ::close(dir);
    }
    void socket(const std::string& rel) {
        std::string leaf;
        const int dir = parent(rel, &leaf);
        note(rel);
        if (dir < 0) return;
        clear(dir, leaf);
        // Bound at a short path in the private folder, then moved into place.
        const std::string tmp = s.dir + "/sock";
        ::unlink(tmp.c_str());
        const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
        sockaddr_un a{};
        a.sun_family = AF_UNIX;
        std::snprintf(a.sun_path, sizeof a.sun_path, "%s", tmp.c_str());
        if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0)
            ::renameat(AT_FDCWD, tmp.c_str(), dir, leaf.c_str());
        if (fd >= 0) ::close(fd);
        ::unlink(tmp.c_str());
        ::close(dir);
    }
    void hard_link(const std::string& rel, const std::string& from) {
        std::string leaf, from_leaf;
        const int from_dir = parent(from, &from_leaf);
        if (from_dir < 0) return;
        const int dir = parent(rel, &leaf);
        note(rel);
        if (dir >= 0) {
            clear(dir, leaf);
            ::linkat(from_dir, from_leaf.c_str(), dir, leaf.c_str(), 0);  // a link is linked, not followed
            ::close(dir);
        }
        ::close(from_dir);
    }
};

// The depth of `rel`'s folder below the run folder.
int depth(const std::string& rel) { return int(std::count(rel.begin(), rel.end(), '/')); }

std::string up(int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += "../";
    return s;
}

// A symbolic link's target: the secrets, reached every way, and a few inside.
std::string link_target(const Scratch& s, const std::string& rel, std::uint8_t sel, Input& in) {
    const int d = depth(rel) + 1;  // "../" that many times is the private folder
    switch (sel % 16) {
        case 0: return s.dir + "/secret.txt";
        case 1: return up(d) + "secret.txt";
        case 2: return s.dir + "/reference";
        case 3: return up(d) + "reference";
        case 4: return up(d) + "reference/out";
        case 5: return "nowhere/at/all";
        case 6: return ".";
        case 7: return s.dir + "/secret.png";
        case 8: return up(d) + "secret.png";
        case 9: return "/dev/zero";
        case 10: return up(d - 1);  // the run folder itself
        case 11: return up(d) + "reference/log.txt";
        case 12: return up(d + 1) + up(1);  // above the private folder
        case 13: return up(d) + "reference/status.json";
        case 14: return "/proc/self/fd/0";
        default: return in.blob();  // the fuzzer's own (inside, or not)
    }
}

// --- Structured files.
const char* const json_names[] = {"directions", "normals", "image", "render", "a", "b", "c", "mesh",
                                  "x\\nLEAKED: 01-normalization-cubemap: 16 / 16", "\\u001b[2J", "\\u009b31m",
                                  "caf\\u00e9", "\\ud800", "\xff\xfe", "\\u202eevil", "", "dup", "dup",
                                  "mesh.positions", "tab\\there"};
const char* const json_files[] = {"a.f32", "b.f32", "c.f32", "img.png", "img2.png", "m.gltf", "../status.json",
                                  "..", "", ".hidden.f32", "sub/a.f32", "a b.f32", "link.f32", "fifo.f32",
                                  "sock.png", "dir.f32", "sparse.f32", "manifest.json", "A.F32", "a.f32"};
const char* const json_types[] = {"\"f32\"", "\"png\"", "\"gltf\"", "\"F32\"", "\"\"", "3", "null", nullptr,
                                  "\"f32\"", "\"png\"", "[\"f32\"]", "\"jpeg\""};
// Whole numbers and the values that are not.
const char* const json_numbers[] = {"0", "1", "2", "3", "4", "12", "16", "17", "1048576", "16777216", "67108864",
                                    "67108865", "-1", "1.5", "\"3\"", "1e30", "18446744073709551615",
                                    "18446744073709551616", "null", nullptr, "4294967297", "true", "-0", "3.0"};

std::string json_string_body(const std::string& raw) {  // bytes as given, quotes and backslashes escaped
    std::string out;
    for (char c : raw) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out;
}

// A number from json_numbers, or nothing when it is not a whole number (or absent).
std::optional<std::uint64_t> whole(const char* v) {
    if (!v || !*v || !(v[0] >= '0' && v[0] <= '9') || std::strchr(v, '.') || std::strchr(v, 'e')) return std::nullopt;
    if (std::strlen(v) > 19) return std::nullopt;
    return std::strtoull(v, nullptr, 10);
}

// A PNG: valid (zero or patterned pixels, compressed streams of large images cached), or
// lying: a header only, a truncated file, bad CRCs, a chunk that claims 2 GiB, the fuzzer's
// own IDAT.
std::string make_png(Input& in, std::uint32_t w, std::uint32_t h, std::uint8_t mode, const ut::Caps& caps) {
    static const int depths[] = {8, 8, 16, 1, 2, 4};
    static const int colours[] = {2, 6, 0, 4, 3, 2};
    const std::uint8_t dc = in.u8();
    int depth = depths[dc % 6], colour = colours[(dc / 6) % 6];
    if (colour == 2 || colour == 4 || colour == 6) depth = depth < 8 ? 8 : depth;
    if (colour == 3 && depth == 16) depth = 8;
    const int channels = colour == 2 ? 3 : colour == 6 ? 4 : colour == 4 ? 2 : 1;
    std::string palette;
    if (colour == 3) {
        std::string p(256 * 3, '\x40');
        const auto c = chunk("PLTE", p);
        palette.assign(c.begin(), c.end());
    }
    switch (mode % 8) {
        case 0:
        case 1: {  // valid up to twice the caps (a reader that forgot one would decode it); else a
                   // stream that ends early (the header alone must get it refused)
            const std::uint64_t row = (std::uint64_t(w) * channels * depth + 7) / 8 + 1;
            const std::uint64_t raw_size = row * h;
            const std::string seed = in.blob();
            std::string idat;
            if (w == 0 || h == 0 || w > 2 * std::uint32_t(caps.image_side) || h > 2 * std::uint32_t(caps.image_side) ||
                std::uint64_t(w) * h > 2 * caps.pixels || raw_size > (160ull << 20)) {
                idat = deflate(std::string(4096, '\0'));
            } else if (raw_size > (1u << 20)) {  // large: zero rows, compressed once
                static std::map<std::uint64_t, std::string> cache;
                const std::uint64_t key = (std::uint64_t(w) << 32) ^ (std::uint64_t(h) << 8) ^ std::uint64_t(dc);
                auto it = cache.find(key);
                if (it == cache.end()) {
                    if (cache.size() > 6) cache.clear();
                    it = cache.emplace(key, deflate(std::string(std::size_t(raw_size), '\0'))).first;
                }
                idat = it->second;
            } else {
                std::string raw(std::size_t(raw_size), '\0');
                for (std::size_t i = 0; i < raw.size(); ++i)
                    raw[i] = (i % row == 0) ? char(seed.empty() ? 0 : std::uint8_t(seed[i % seed.size()]) % 5)
                                            : char(seed.empty() ? i : seed[i % seed.size()] + i);
                idat = deflate(raw);
            }
            return png_file(w, h, depth, colour, 0, idat, palette);
        }
        case 2: return png_file(w, h, depth, colour, 0, "", palette).substr(0, 33);  // IHDR only
        case 3: {  // truncated at a chosen byte
            const std::string whole_file = png_file(w, h, depth, colour, 0, deflate(std::string(64, '\0')), palette);
            return whole_file.substr(0, in.u16() % (whole_file.size() + 1));
        }
        case 4: {  // bad CRC
            std::string f = png_file(w, h, depth, colour, in.u8() & 1, deflate(std::string(256, '\x11')), palette);
            f[29] ^= 0x5a;
            return f;
        }
        case 5: {  // an IDAT that claims 2 GiB
            std::string f = png_file(w, h, depth, colour, 0, "", palette).substr(0, 33);
            f += be32(0x7fffffffu) + "IDAT" + in.blob();
            return f;
        }
        case 6: return png_file(w, h, depth, colour, in.u8() & 1, in.blob(), palette);  // the fuzzer's IDAT
        default: return in.blob();                                                        // the fuzzer's bytes
    }
}

const std::pair<std::uint32_t, std::uint32_t> image_sizes[] = {
    {1, 1},    {4, 3},       {2, 12},     {64, 64},     {65, 64},    {8192, 1},     {8193, 1},  {1, 8193},
    {512, 512}, {4096, 4096}, {8192, 2048}, {8192, 2049}, {2048, 2048}, {0, 5},       {5, 0},    {0x7fffffff, 1},
    {65536, 65536}, {3000, 3000}};

std::uint32_t side(Input& in) {
    const std::uint8_t b = in.u8();
    return b < 0xF0 ? b : (in.u32() >> (b & 7));
}

// A manifest from tables of hostile values; the files its entries name are written too (or
// not, or of the wrong size), so that a valid manifest reaches the readers of each type.
void make_manifest(Tree& t, Input& in, const ut::Caps& caps) {
    const std::uint8_t flags = in.u8();
    const int n = in.u8() % 72;
    std::string j = "{";
    if (flags & 1) {
        const std::string r = json_string_body(in.blob());
        j += "\"renderer\":{\"backend\":\"" + r + "\",\"renderer\":\"llvmpipe\\u001b[31m\",\"version\":" +
             (flags & 64 ? "4.5" : "\"4.5\"") + "},";
    }
    if (flags & 16) j += "\"version\":[1,2,{\"x\":null}],\"outputs_\":{},";
    j += (flags & 2) ? "\"outputs\":[" : "\"outputs\":{";
    const int nest = (flags & 4) ? in.u8() % 40 : 0;
    for (int i = 0; i < n && !in.done(); ++i) {
        if (i) j += ",";
        const std::uint8_t sel = in.u8();
        std::string name = json_names[sel % std::size(json_names)];
        if (sel >= 0xF0) name = json_string_body(in.bytes(in.u8()));
        const std::uint8_t fsel = in.u8(), tsel = in.u8(), csel = in.u8(), ksel = in.u8(), write = in.u8();
        const char* file = json_files[fsel % std::size(json_files)];
        const char* type = json_types[tsel % std::size(json_types)];
        const char* count = json_numbers[csel % std::size(json_numbers)];
        const char* comps = json_numbers[ksel % std::size(json_numbers)];
        if (!(flags & 2)) j += "\"" + name + "\":";
        for (int k = 0; k < nest && i == 0; ++k) j += "[";
        j += "{";
        j += std::string("\"file\":\"") + (fsel >= 0xF0 ? json_string_body(in.bytes(in.u8())) : file) + "\"";
        if (type) j += std::string(",\"type\":") + type;
        if (count) j += std::string(",\"count\":") + count;
        if (comps) j += std::string(",\"components\":") + comps;
        if (write & 0x80) j += ",\"width\":256,\"height\":256,\"channels\":3";
        j += "}";
        for (int k = 0; k < nest && i == 0; ++k) j += "]";
        // Its file: 0 none, 1 exact, 2 four bytes short, 3 four long (f32); a PNG of a chosen size.
        const std::string rel = std::string("out/") + file;
        const auto c = whole(count), k = whole(comps);
        if (type && std::strcmp(type, "\"png\"") == 0 && (write & 3)) {
            const auto [w, h] = image_sizes[in.u8() % std::size(image_sizes)];
            t.file(rel, make_png(in, w, h, write >> 2, caps));
        } else if ((write & 3) && c && k && *c <= (1ull << 26) && *k <= 64) {
            std::uint64_t size = *c * *k * 4;
            if ((write & 3) == 2) size = size >= 4 ? size - 4 : 0;
            if ((write & 3) == 3) size += 4;
            if (size <= (256u << 10)) {
                std::string data(std::size_t(size), '\0');
                const std::uint8_t pattern = in.u8();
                for (std::size_t b = 0; b < data.size(); ++b) data[b] = char(pattern + (pattern & 1 ? b : 0));
                t.file(rel, data);
            } else {
                t.file(rel, "", size);  // sparse: zeros
            }
        }
    }
    j += (flags & 2) ? "]" : "}";
    if (flags & 32) j += ",\"outputs\":{}";
    j += "}";
    if (flags & 8) j = j.substr(0, in.u16() % (j.size() + 1));
    t.file("out/manifest.json", j);
}

// A mesh as the f32 arrays NAME.positions ... NAME.indices and its "gltf" entry: a valid
// quad, or one part broken (missing, wrong components, an index out of range or not whole,
// NaN, w not +-1, no triangles, counts that do not match).
void make_mesh(Tree& t, Input& in) {
    const std::uint8_t broken = in.u8(), name_sel = in.u8();
    const std::string name = name_sel & 1 ? "mesh" : "m";
    const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const std::vector<float> nrm = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const std::vector<float> uv = {0, 0, 1, 0, 1, 1, 0, 1};
    std::vector<float> tan = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1};
    std::vector<float> idx = {0, 1, 2, 0, 2, 3};
    struct Part {
        const char* part;
        int components;
        std::vector<float> data;
    };
    std::vector<Part> parts = {{"positions", 3, pos}, {"normals", 3, nrm}, {"texcoords", 2, uv},
                               {"tangents", 4, tan}, {"indices", 3, idx}};
    const int which = broken % 5;
    switch ((broken / 5) % 10) {
        case 0: break;  // valid
        case 1: parts.erase(parts.begin() + which); break;
        case 2: parts[which].components += 1; break;
        case 3: parts[4].data[in.u8() % 6] = float(int(in.u8()) - 64); break;
        case 4: parts[4].data[1] = 1.5f; break;
        case 5: parts[which].data[0] = std::numeric_limits<float>::quiet_NaN(); break;
        case 6: parts[3].data[3] = 0.5f; break;
        case 7: parts[4].data.clear(); break;
        case 8: parts[which].data.resize(parts[which].data.size() - parts[which].components); break;
        default: parts[which].data[0] = std::numeric_limits<float>::infinity(); break;
    }
    std::string j = "{\"outputs\":{\"" + name + "\":{\"file\":\"" + name + ".gltf\",\"type\":\"gltf\"}";
    for (const Part& p : parts) {
        const std::string file = name + "." + p.part + ".f32";
        const std::size_t count = p.data.size() / std::size_t(p.components);
        j += ",\"" + name + "." + p.part + "\":{\"file\":\"" + file + "\",\"type\":\"f32\",\"count\":" +
             std::to_string(count) + ",\"components\":" + std::to_string(p.components) + "}";
        std::string bytes(reinterpret_cast<const char*>(p.data.data()), count * std::size_t(p.components) * 4);
        t.file("out/" + file, bytes);
    }
    j += "}}";
    if (name_sel & 2) t.file("out/manifest.json", j);
}

void make_status(Tree& t, Input& in) {
    static const char* const exits[] = {"0", "1", "3", "126", "255", "256", "-1", "-2", "2147483648", "1e3", "1.0",
                                        "\"0\"", "null", "true", "9223372036854775807", "18446744073709551615",
                                        "-9223372036854775808", "139"};
    static const char* const signals[] = {"0", "9", "11", "64", "65", "-1", "31", "\"9\"", "1e100"};
    static const char* const walls[] = {"0", "0.5", "-0.0", "1e6", "999999.9", "1e308", "1e400", "\"1\"", "null",
                                        "-1", "0.006724093", "5e-324"};
    static const char* const timeouts[] = {"true", "false", "0", "\"true\"", "null"};
    const std::uint8_t flags = in.u8();
    std::string j = (flags & 0x80) ? "[" : "{";
    std::vector<std::string> fields;
    if (flags & 1) fields.push_back(std::string("\"exit_code\":") + exits[in.u8() % std::size(exits)]);
    if (flags & 2) fields.push_back(std::string("\"signal\":") + signals[in.u8() % std::size(signals)]);
    if (flags & 4) fields.push_back(std::string("\"wall_seconds\":") + walls[in.u8() % std::size(walls)]);
    if (flags & 8) fields.push_back(std::string("\"wall_timeout\":") + timeouts[in.u8() % std::size(timeouts)]);
    if (flags & 16) fields.push_back("\"exit_code\":0");  // a duplicate key
    for (std::size_t i = 0; i < fields.size(); ++i) j += (i ? "," : "") + fields[i];
    j += (flags & 0x80) ? "]" : "}";
    if (flags & 32) j += std::string(4096 - std::min<std::size_t>(4096, j.size()) + (flags & 64 ? 1 : 0), ' ');
    else if (flags & 64) j += in.blob();
    t.file("status.json", j);
}

// --- The checks.
// Strict UTF-8 with nothing that line() or text() must escape; newlines and tabs only in text.
__attribute__((no_sanitize("coverage"))) const char* unclean(std::string_view s, bool text) {
    for (std::size_t i = 0; i < s.size();) {
        const unsigned c = static_cast<unsigned char>(s[i]);
        char32_t cp = 0;
        std::size_t n = 0;
        if (c < 0x80) cp = c, n = 1;
        else if ((c & 0xE0) == 0xC0) cp = c & 0x1F, n = 2;
        else if ((c & 0xF0) == 0xE0) cp = c & 0x0F, n = 3;
        else if ((c & 0xF8) == 0xF0) cp = c & 0x07, n = 4;
        else return "a byte that starts no UTF-8 sequence";
        if (i + n > s.size()) return "a UTF-8 sequence cut short";
        for (std::size_t k = 1; k < n; ++k) {
            if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return "a bad UTF-8 continuation byte";
            cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
        }
        static const char32_t min[] = {0, 0, 0x80, 0x800, 0x10000};
        if (cp < min[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return "an overlong or invalid code point";
        const bool allowed = text && (cp == '\n' || cp == '\t');
        if (!allowed && (cp < 0x20 || cp == 0x7F || (cp >= 0x80 && cp <= 0x9F))) return "a control character";
        if (cp == 0x061C || cp == 0x200E || cp == 0x200F || (cp >= 0x2028 && cp <= 0x202E) ||
            (cp >= 0x2066 && cp <= 0x2069) || cp == 0xFEFF)
            return "a character that reorders or breaks the line";
        i += n;
    }
    return nullptr;
}

std::string show(std::string_view s) {  // for a failure's message: the first bytes, in hex where odd
    std::string out;
    for (std::size_t i = 0; i < s.size() && i < 200; ++i) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        char buf[8];
        if (c >= 0x20 && c < 0x7F) out += char(c);
        else std::snprintf(buf, sizeof buf, "\\x%02x", c), out += buf;
    }
    return out;
}

struct Checker {
    const Scratch& s;
    std::string_view input;

    void no_secret(std::string_view got, const char* where) const {
        if (contains(got, s.token) && !contains(input, s.token))
            fail(std::string("the secret beside the run folder came back through ") + where + ": " + show(got));
    }
    void clean(std::string_view got, bool text, const char* where) const {
        if (const char* bad = unclean(got, text)) fail(std::string(where) + " holds " + bad + ": " + show(got));
    }
    void refused(const ut::Refused& e, const char* where) const {
        clean(e.what(), false, where);
        no_secret(e.what(), where);
    }
    void line_and_text(std::string_view bytes, std::size_t cap) const {
        const std::string l = ut::line(bytes, cap), t = ut::text(bytes, cap);
        clean(l, false, "line()");
        clean(t, true, "text()");
        // Cut near the cap: at most one escape or character past it, and the marker.
        if (l.size() > cap + 48 || t.size() > cap + 48)
            fail("line() or text() of " + std::to_string(bytes.size()) + " bytes with cap " + std::to_string(cap) +
                 " made " + std::to_string(std::max(l.size(), t.size())) + " bytes");
        if (!ut::is_clean_line(l)) fail("is_clean_line(line(x)) is false: " + show(l));
        if (bytes.size() <= cap / 6 && l.size() < bytes.size()) fail("line() dropped bytes of a short input: " + show(bytes));
    }
};

// What the file system holds at `rel`, found here without following a link: the oracle for
// kind_of and read_if_present.
ut::Kind truth(const std::string& run, const std::string& rel) {
    int dir = ::open(run.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    std::size_t at = 0;
    ut::Kind k = ut::Kind::missing;
    for (;;) {
        const std::size_t slash = std::min(rel.find('/', at), rel.size());
        const std::string part = rel.substr(at, slash - at);
        struct stat st {};
        if (::fstatat(dir, part.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) {
            k = ut::Kind::missing;
            break;
        }
        const mode_t m = st.st_mode;
        k = S_ISREG(m) ? ut::Kind::regular : S_ISDIR(m) ? ut::Kind::folder : S_ISLNK(m) ? ut::Kind::link
            : S_ISFIFO(m) ? ut::Kind::fifo : S_ISSOCK(m) ? ut::Kind::socket
            : (S_ISCHR(m) || S_ISBLK(m)) ? ut::Kind::device : ut::Kind::other;
        if (slash == rel.size() || k != ut::Kind::folder) break;
        const int next = ::openat(dir, part.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        ::close(dir);
        dir = next;
        if (dir < 0) return ut::Kind::other;
        at = slash + 1;
    }
    ::close(dir);
    return k;
}

std::string slurp(const std::string& path, std::size_t max) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) fail("cannot open " + show(path));
    std::string data(max + 1, '\0');
    data.resize(std::fread(data.data(), 1, data.size(), f));
    std::fclose(f);
    return data;
}

// The copy against what it was copied from, entry by entry: a regular file only for a regular
// file (the same bytes), a folder for a folder, a symbolic link only for a link (the same
// target: made again, never followed), anything else only for a special file; and within the
// caps. (copy_tree once left links and special files out; it now makes them again, as links
// and FIFOs, so that a reader of the copy refuses them by name: both pass.)
void check_copy(const Checker& c, const std::string& src, const fs::path& dst, std::size_t max_files,
                std::uint64_t max_bytes) {
    std::size_t entries = 0;
    std::uint64_t bytes = 0;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dst, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
        const std::string rel = it->path().lexically_relative(dst).string();
        struct stat st {};
        if (::lstat(it->path().c_str(), &st) != 0) fail("cannot lstat the copy's " + show(rel));
        const ut::Kind from = truth(src.substr(0, src.rfind('/')), src.substr(src.rfind('/') + 1) + "/" + rel);
        ++entries;
        const char* bad = nullptr;
        if (S_ISREG(st.st_mode)) {
            bytes += std::uint64_t(st.st_size);
            if (from != ut::Kind::regular) bad = "a regular file";
            else if (st.st_size <= (4 << 20)) {
                const std::string got = slurp(it->path().string(), 4 << 20);
                c.no_secret(got, "copy_tree's copy");
                if (got != slurp(src + "/" + rel, 4 << 20)) bad = "a file of other bytes";
            }
        } else if (S_ISDIR(st.st_mode)) {
            if (from != ut::Kind::folder) bad = "a folder";
        } else if (S_ISLNK(st.st_mode)) {
            char a[4096], b[4096];
            const ssize_t na = ::readlink(it->path().c_str(), a, sizeof a), nb = ::readlink((src + "/" + rel).c_str(), b, sizeof b);
            if (from != ut::Kind::link || na != nb || std::string(a, std::size_t(std::max<ssize_t>(na, 0))) !=
                                                          std::string(b, std::size_t(std::max<ssize_t>(nb, 0))))
                bad = "a symbolic link";
        } else if (from == ut::Kind::regular || from == ut::Kind::folder || from == ut::Kind::link ||
                   from == ut::Kind::missing) {
            bad = "a special file";
        }
        if (bad)
            fail(std::string("copy_tree's copy holds ") + bad + " at " + show(rel) + " where the original holds " +
                 ut::kind_name(from));
    }
    if (ec) fail("cannot list the copy: " + ec.message());
    if (entries > max_files || bytes > max_bytes)
        fail("copy_tree copied " + std::to_string(entries) + " entries and " + std::to_string(bytes) +
             " bytes, over its caps " + std::to_string(max_files) + " and " + std::to_string(max_bytes));
}

// Caps::spent and grading_bytes, the grading's cap, where this version of untrusted.hpp has them.
template <typename C, typename = void>
struct has_spent : std::false_type {};
template <typename C>
struct has_spent<C, std::void_t<decltype(std::declval<C&>().spent)>> : std::true_type {};
template <typename C>
bool set_grading_cap(C& caps, std::atomic<std::uint64_t>* spent, std::uint64_t budget) {
    if constexpr (has_spent<C>::value) {
        caps.spent = spent, caps.grading_bytes = budget;
        return true;
    }
    return false;
}

void check_outputs(const Checker& c, const grader::ProbeOutputs& po, const ut::Caps& caps) {
    // The error may hold the grader's own newlines (bumplab::Error's "\n  hint: ..."), never
    // a child's: what a child wrote reaches it through line().
    c.clean(po.error, true, "read_outputs' error");
    c.no_secret(po.error, "read_outputs' error");
    c.no_secret(po.renderer, "read_outputs' renderer");
    for (char ch : po.renderer)
        if (ch < 32 || ch >= 127) fail("the renderer holds a byte that is not printable ASCII: " + show(po.renderer));
    if (po.renderer.size() > 3 * 160 + 16) fail("the renderer is " + std::to_string(po.renderer.size()) + " bytes");
    if (!po.error.empty() && !po.items.empty()) fail("read_outputs returned outputs with its error: " + po.error);
    if (po.items.size() > caps.outputs) fail("read_outputs returned " + std::to_string(po.items.size()) + " outputs");
    std::uint64_t data_bytes = 0, pixels = 0;
    for (const auto& [name, o] : po.items) {
        c.clean(name, false, "an output's name");
        if (o.type == "f32") {
            data_bytes += o.data.size() * sizeof(float);
            if (o.data.size() != o.count * std::size_t(o.components)) fail("an f32 output's size is not count x components");
            c.no_secret({reinterpret_cast<const char*>(o.data.data()), o.data.size() * sizeof(float)}, "an f32 output");
        } else if (o.type == "png") {
            const bumplab::Image& im = o.image;
            pixels += std::uint64_t(im.width) * std::uint64_t(im.height);
            if (im.width > caps.image_side || im.height > caps.image_side || im.width < 1 || im.height < 1)
                fail("an image of " + std::to_string(im.width) + " x " + std::to_string(im.height));
            if (im.channels != 3 || im.pixels.size() != std::size_t(im.width) * im.height * 3)
                fail("an image whose pixels do not match its size");
            if (im.width == 7 && im.height == 5 && im.pixels == c.s.secret_px) fail("the secret PNG was decoded");
        } else if (o.type == "gltf") {
            if (o.mesh && o.encoded.empty()) fail("a mesh with no encoding");
        } else {
            fail("an output of type '" + show(o.type) + "'");
        }
    }
    if (data_bytes > caps.data_bytes) fail("read_outputs returned " + std::to_string(data_bytes) + " bytes of arrays");
    // What another tree's probe would be given (write_input): the checked values, re-encoded.
    for (const auto& [name, o] : po.items) {
        if (o.type == "gltf" && !o.mesh) continue;  // shipped data that kept no arrays: never given
        if (!grader::same_values(o, o)) fail("same_values is false for an output and itself: " + show(name));
        const std::string given = c.s.dir + "/given." + o.type;
        grader::write_input(o, given);
        if (o.type == "png") {
            const bumplab::Image back = bumplab::read_png(given, 3);
            if (back.width != o.image.width || back.height != o.image.height || back.pixels != o.image.pixels)
                fail("write_input's PNG does not decode to the output's pixels");
        } else {
            const std::string bytes = slurp(given, 64u << 20);
            const std::string want = o.type == "f32" ? std::string(reinterpret_cast<const char*>(o.data.data()),
                                                                   o.data.size() * sizeof(float))
                                                     : o.encoded;
            if (bytes != want) fail("write_input wrote other bytes than the output's " + o.type);
        }
        ::unlink(given.c_str());
    }
    if (pixels > caps.pixels) fail("read_outputs decoded " + std::to_string(pixels) + " pixels");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const Scratch& s = scratch();
    std::error_code ec;
    fs::remove_all(s.run, ec);
    fs::remove_all(s.copy, ec);
    if (fs::exists(s.run) || !fs::create_directory(s.run)) fail("cannot make a fresh run folder " + s.run);
    Input in{data, size};
    Checker check{s, {reinterpret_cast<const char*>(data), size}};
    Tree t{s};

    // The header: the caps (the grader's, or small ones that small inputs reach) and copy_tree's.
    const std::uint8_t head = in.u8(), copy_caps = in.u8();
    ut::Caps caps;
    if (head & 1) {
        caps.manifest_bytes = 4096, caps.outputs = 6, caps.data_bytes = 1024, caps.pixels = 4096;
        caps.image_side = 64, caps.png_bytes = 8192;
    }
    // The grading's cap, when bit 2 says so: a budget of 4 KiB or 64 MiB of which part is spent.
    std::atomic<std::uint64_t> spent{0};
    std::uint64_t budget = 0, spent_before = 0;
    bool grading_cap = false;
    if (head & 4) {
        budget = (head & 8) ? 4096 : (64ull << 20);
        spent_before = (head & 16) ? budget / 2 : 0;
        spent = spent_before;
        grading_cap = set_grading_cap(caps, &spent, budget);
    }
    static const std::size_t copy_files[] = {1, 2, 8, 64, 256};
    static const std::uint64_t copy_bytes[] = {0, 100, 4096, 1 << 20, 4 << 20};
    const std::size_t max_files = copy_files[copy_caps % 5];
    const std::uint64_t max_bytes = copy_bytes[(copy_caps / 5) % 5];

    while (!in.done() && t.entries < 6000 && t.written < (64u << 20)) {
        const std::uint8_t op = in.u8();
        switch (op % 16) {
            case 0: {
                const std::string rel = read_path(in);
                const std::string content = in.blob();
                t.file(rel, content);
                t.names.push_back(content);
                break;
            }
            case 1: t.folder(read_path(in)); break;
            case 2: {
                const std::string rel = read_path(in);
                t.link(rel, link_target(s, rel, in.u8(), in));
                break;
            }
            case 3: t.fifo(read_path(in)); break;
            case 4: t.socket(read_path(in)); break;
            case 5: {
                const std::string rel = read_path(in), from = read_path(in);
                t.hard_link(rel, from);
                break;
            }
            case 6: {  // sparse: the caps' edges and sizes up to a TiB
                static const std::uint64_t sizes[] = {4096, 4097, 1 << 20, (1 << 20) + 1, 32ull << 20, (32ull << 20) + 1,
                                                      64ull << 20, (64ull << 20) + 4, 1ull << 31, (1ull << 32) + 16,
                                                      1ull << 40, 8193};
                const std::string rel = read_path(in);
                const std::uint8_t sel = in.u8();
                const std::uint64_t sz = sel < 0xC0 ? sizes[sel % std::size(sizes)] : (1ull << (sel & 31)) + (sel & 3);
                t.file(rel, in.blob(), sz, sel & 0x20);
                break;
            }
            case 7: make_manifest(t, in, caps); break;
            case 8: {
                const std::string rel = read_path(in);
                const std::uint8_t mode = in.u8();
                std::uint32_t w, h;
                if (mode & 0x80) w = side(in), h = side(in);
                else std::tie(w, h) = image_sizes[in.u8() % std::size(image_sizes)];
                t.file(rel, make_png(in, w, h, mode, caps));
                break;
            }
            case 9: {  // an f32 file of a pattern
                const std::string rel = read_path(in);
                const std::size_t floats = in.u16();
                const std::uint32_t bits = in.u32();
                std::string bytes(floats * 4, '\0');
                for (std::size_t i = 0; i < floats; ++i) std::memcpy(&bytes[4 * i], &bits, 4);
                t.file(rel, bytes);
                break;
            }
            case 10: {  // many entries in one folder
                const std::string rel = read_path(in);
                const std::size_t n = std::min<std::size_t>(in.u16() % 2100, 6000 - std::min<std::size_t>(t.entries, 6000));
                const std::uint8_t kind = in.u8();
                t.folder(rel);
                for (std::size_t i = 0; i < n; ++i) {
                    const std::string e = rel + "/e" + std::to_string(i);
                    switch (kind % 4) {
                        case 0: t.file(e, ""); break;
                        case 1: t.folder(e); break;
                        case 2: t.link(e, "e0"); break;
                        default: t.fifo(e); break;
                    }
                    t.paths.pop_back(), t.names.pop_back();  // checked through their folder only
                    if (kind % 4 == 2) t.names.pop_back();
                }
                break;
            }
            case 11: {  // a chain of folders, a file at its end
                std::string rel = read_path(in);
                const int n = in.u8() * 4;
                if (rel.size() > 64) rel = rel.substr(0, 64);
                std::string leaf;
                int dir = t.parent(rel + "/x", &leaf);
                if (dir < 0) break;
                for (int i = 0; i < n && dir >= 0; ++i) {
                    ::mkdirat(dir, "d", 0755);
                    const int next = ::openat(dir, "d", O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
                    ::close(dir);
                    dir = next;
                    rel += "/d";
                }
                if (dir >= 0) {
                    const int f = ::openat(dir, "f", O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
                    if (f >= 0) ::close(f);
                    ::close(dir);
                }
                t.entries += std::size_t(n);
                t.paths.push_back(rel + "/f");
                break;
            }
            case 12: make_status(t, in); break;
            case 13: {  // log.txt: the fuzzer's bytes, repeated, or at both ends of a huge sparse file
                const std::uint8_t how = in.u8();
                std::string bytes = in.blob();
                if ((how & 3) == 1 && !bytes.empty())
                    while (bytes.size() < std::size_t(how) * 512) bytes += bytes;
                t.file("log.txt", bytes, (how & 3) == 2 ? (1ull << (20 + how % 21)) : 0, (how & 3) == 2);
                t.names.push_back(bytes);
                break;
            }
            case 14: make_mesh(t, in); break;
            default: {  // an odd name: a file or folder named by the fuzzer's bytes, in out/ or the run folder
                const std::uint8_t where = in.u8();
                std::string name = in.bytes(in.u8());
                std::replace(name.begin(), name.end(), '/', '\\');
                std::replace(name.begin(), name.end(), '\0', '\x01');
                if (name.empty() || name == "." || name == "..") name = "\xc3";
                const std::string rel = (where & 1 ? "out/" : "") + name;
                if (where & 2) t.folder(rel);
                else t.file(rel, in.blob());
                break;
            }
        }
    }

    try {
        const grader::ProbeOutputs po = grader::read_outputs(s.run + "/out", caps);
        check_outputs(check, po, caps);
        if (grading_cap && !po.items.empty()) {
            std::uint64_t read = 0;
            for (const auto& [name, o] : po.items)
                read += o.data.size() * sizeof(float) + std::uint64_t(o.image.width) * std::uint64_t(o.image.height) * 3;
            if (spent_before + read > budget)
                fail("read_outputs read " + std::to_string(read) + " bytes past the grading's cap " +
                     std::to_string(budget) + " (" + std::to_string(spent_before) + " spent before)");
        }
        if (const auto st = grader::read_batch_status(s.run)) {
            if (st->exit_code < -1 || st->exit_code > 255 || st->signal < 0 || st->signal > 64 ||
                !(st->wall_seconds >= 0 && st->wall_seconds < 1e6))
                fail("read_batch_status returned a value out of range");
        }
        const std::string log = grader::read_log(s.run, 8192);
        check.no_secret(log, "read_log");
        if (log.size() > 8192 + 64 && log.rfind("(the grader did not read the log", 0) != 0)
            fail("read_log returned " + std::to_string(log.size()) + " bytes");
        check.line_and_text(log, 8192);
        std::vector<std::string> skipped;
        const bool copied = ut::copy_tree(s.run, (head & 2) ? "" : "out", s.copy, max_files, max_bytes, &skipped);
        if (copied) check_copy(check, s.run + ((head & 2) ? "" : "/out"), s.copy, max_files, max_bytes);
        else if (fs::exists(s.copy)) fail("copy_tree failed and left its copy");
        for (const std::string& k : skipped) check.clean(k, false, "copy_tree's skipped list");
    } catch (const std::exception& e) {
        fail(std::string("a reader that must not throw threw: ") + e.what());
    }

    // Every path made: kind_of against the oracle, read_if_present, list for the folders.
    t.paths.push_back("out");
    t.paths.push_back("");
    for (const std::string& rel : t.paths) {
        const ut::Kind want = rel.empty() ? ut::Kind::folder : truth(s.run, rel);
        try {
            const ut::Kind got = ut::kind_of(s.run, rel);
            if (got != want)
                fail("kind_of(" + show(rel) + ") says " + ut::kind_name(got) + ", the file system holds " +
                     ut::kind_name(want));
        } catch (const ut::Refused& e) {
            check.refused(e, "kind_of's refusal");
        } catch (const std::exception& e) {
            fail(std::string("kind_of threw something other than Refused: ") + e.what());
        }
        try {
            if (const auto bytes = ut::read_if_present(s.run, rel, 1 << 16)) {
                check.no_secret(*bytes, "read_if_present");
                if (want != ut::Kind::regular) fail("read_if_present read " + show(rel) + ", " + ut::kind_name(want));
            }
        } catch (const ut::Refused& e) {
            check.refused(e, "read_if_present's refusal");
        } catch (const std::exception& e) {
            fail(std::string("read_if_present threw something other than Refused: ") + e.what());
        }
        if (want == ut::Kind::folder) {
            try {
                for (const ut::Entry& e : ut::list(s.run, rel, 256)) {
                    check.line_and_text(e.name, 64);
                    if (e.kind == ut::Kind::missing) fail("list() named an entry that is missing: " + show(e.name));
                }
            } catch (const ut::Refused& e) {
                check.refused(e, "list's refusal");
            } catch (const std::exception& e) {
                fail(std::string("list threw something other than Refused: ") + e.what());
            }
        }
    }
    for (const std::string& n : t.names) check.line_and_text(n, 1 + n.size() % 300);
    check.line_and_text(check.input, 1 << 16);
    return 0;
}
