// The stored runs (grader/grading_store.hpp): SHA-256, the keys' framing, the store's entries.
#include "grader/grading_store.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#ifndef _WIN32
#include <unistd.h>
#endif
#include <vector>

#include "framework/image.hpp"
#include "framework/platform.hpp"
#include "grader/untrusted.hpp"

namespace grader {

namespace fs = std::filesystem;

namespace {

constexpr std::array<std::uint32_t, 64> kRound = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

std::uint32_t rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

// One 64-byte block into the state (FIPS 180-4, 6.2.2).
void compress(std::array<std::uint32_t, 8>& h, const unsigned char* block) {
    std::uint32_t w[64];
    for (int t = 0; t < 16; ++t)
        w[t] = std::uint32_t(block[4 * t]) << 24 | std::uint32_t(block[4 * t + 1]) << 16 |
               std::uint32_t(block[4 * t + 2]) << 8 | std::uint32_t(block[4 * t + 3]);
    for (int t = 16; t < 64; ++t) {
        const std::uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
        const std::uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
        w[t] = w[t - 16] + s0 + w[t - 7] + s1;
    }
    std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], k = h[7];
    for (int t = 0; t < 64; ++t) {
        const std::uint32_t t1 = k + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + kRound[t] + w[t];
        const std::uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
        k = g, g = f, f = e, e = d + t1, d = c, c = b, b = a, a = t1 + t2;
    }
    h[0] += a, h[1] += b, h[2] += c, h[3] += d, h[4] += e, h[5] += f, h[6] += g, h[7] += k;
}

bool is_key(const std::string& key) {
    return key.size() == 64 && key.find_first_not_of("0123456789abcdef") == std::string::npos;
}

bool is_kind(std::string_view kind) {
    return !kind.empty() && kind.size() < 32 &&
           std::all_of(kind.begin(), kind.end(), [](char c) { return std::islower((unsigned char)c); });
}

// Whether `p` is a folder of this process's user that no one else may write, itself and not
// through a link.
// (On Windows, whose folders have owners and ACLs instead of modes: a folder, not a link; the
// store is the grader's own there, on the student's own machine.)
#ifdef _WIN32
bool own_folder(const fs::path& p) {
    std::error_code ec;
    return fs::is_directory(fs::symlink_status(p, ec));
}

bool make_private(const fs::path& p) {
    std::error_code ec;
    fs::create_directory(p, ec);
    return own_folder(p);
}
#else
bool own_folder(const fs::path& p) {
    struct stat st {};
    return ::lstat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode) && st.st_uid == ::geteuid() &&
           (st.st_mode & (S_IWGRP | S_IWOTH)) == 0;
}

// A new folder of ours, mode 0700 (only the grader's user may list or enter it).
bool make_private(const fs::path& p) {
    if (::mkdir(p.c_str(), 0700) != 0 && errno != EEXIST) return false;
    return own_folder(p);
}
#endif

constexpr std::size_t kMaxFiles = 4096;
constexpr std::uint64_t kMaxBytes = 256ull << 20;

}  // namespace

std::string sha256_hex(std::string_view data) {
    std::array<std::uint32_t, 8> h = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                      0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
    std::size_t i = 0;
    for (; i + 64 <= data.size(); i += 64) compress(h, reinterpret_cast<const unsigned char*>(data.data()) + i);
    // The last block(s): the rest, a 1 bit, zeros, and the length in bits (big-endian).
    unsigned char tail[128] = {};
    const std::size_t rest = data.size() - i;
    std::memcpy(tail, data.data() + i, rest);
    tail[rest] = 0x80;
    const std::size_t blocks = rest + 9 <= 64 ? 1 : 2;
    const std::uint64_t bits = std::uint64_t(data.size()) * 8;
    for (int b = 0; b < 8; ++b) tail[blocks * 64 - 1 - b] = (unsigned char)(bits >> (8 * b));
    for (std::size_t b = 0; b < blocks; ++b) compress(h, tail + 64 * b);
    static const char* digits = "0123456789abcdef";
    std::string out;
    for (std::uint32_t v : h)
        for (int s = 28; s >= 0; s -= 4) out += digits[(v >> s) & 15];
    return out;
}

KeyBuilder& KeyBuilder::add(std::string_view label, std::string_view value) {
    for (std::string_view part : {label, value}) {
        framed_ += std::to_string(part.size());
        framed_ += ':';
        framed_.append(part.data(), part.size());
    }
    return *this;
}

RunStore::RunStore(fs::path dir) : dir_(std::move(dir)) {
    std::error_code ec;
    fs::create_directories(dir_.parent_path(), ec);
    if (!make_private(dir_))
        why_off_ = dir_.string() + " is not a folder of the grader's own that only it may write (a link, another "
                                   "user's, or writable by others): the stored runs are not used";
}

RunStore RunStore::off(std::string why) {
    RunStore s{fs::path()};
    s.why_off_ = std::move(why);
    return s;
}

fs::path RunStore::entry(std::string_view kind, const std::string& key) const {
    return dir_ / std::string(kind) / key.substr(0, 2) / key;
}

bool RunStore::fetch(std::string_view kind, const std::string& key, const fs::path& dst) const {
    if (!enabled() || !is_kind(kind) || !is_key(key)) return false;
    const fs::path e = entry(kind, key);
    for (const fs::path& p : {dir_ / std::string(kind), e.parent_path(), e})
        if (!own_folder(p)) return false;
    try {
        // The entry says which key it is: a folder moved or copied under another name is none.
        if (untrusted::read(e, "entry.json", 4096).find("\"key\":\"" + key + "\"") == std::string::npos) return false;
    } catch (const std::exception&) {
        return false;
    }
    std::vector<std::string> skipped;
    if (!untrusted::copy_tree(e, "data", dst, kMaxFiles, kMaxBytes, &skipped) || !skipped.empty()) {
        std::error_code ec;
        fs::remove_all(dst, ec);
        return false;
    }
    // Used now (the least used are pruned first).
#ifdef _WIN32
    std::error_code ec;
    if (!fs::is_symlink(e / "entry.json", ec)) fs::last_write_time(e / "entry.json", fs::file_time_type::clock::now(), ec);
#else
    ::utimensat(AT_FDCWD, (e / "entry.json").c_str(), nullptr, AT_SYMLINK_NOFOLLOW);
#endif
    return true;
}

bool RunStore::put(std::string_view kind, const std::string& key, const fs::path& src) const {
    if (!enabled() || !is_kind(kind) || !is_key(key)) return false;
    const fs::path e = entry(kind, key);
    std::error_code ec;
    if (!make_private(dir_ / std::string(kind)) || !make_private(e.parent_path()) || fs::exists(e, ec)) return false;
    // Made beside its place, under a name no other grader uses, and renamed into it.
    const fs::path tmp = e.string() + ".tmp." + std::to_string(bumplab::process_id()) + "." +
                         std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
    bool ok = make_private(tmp);
    std::vector<std::string> skipped;
    ok = ok && untrusted::copy_tree(src, "", tmp / "data", kMaxFiles, kMaxBytes, &skipped) && skipped.empty();
    if (ok) {
        try {
            const std::string text = "{\"key\":\"" + key + "\",\"kind\":\"" + std::string(kind) + "\"}\n";
            bumplab::write_file_atomic((tmp / "entry.json").string(), text.data(), text.size());
            fs::rename(tmp, e, ec);  // another grader's entry of the same key may be first: the same
            ok = !ec;
        } catch (const std::exception&) {
            ok = false;
        }
    }
    if (!ok) fs::remove_all(tmp, ec);
    return ok;
}

namespace {

struct Found {
    fs::path path;
    std::uint64_t bytes = 0;
    fs::file_time_type used{};
    bool unfinished = false;
};

// Every entry of the store (DIR/KIND/AB/KEY), with its size and when it was last used.
std::vector<Found> entries(const fs::path& dir) {
    std::vector<Found> out;
    std::error_code ec;
    for (const auto& kind : fs::directory_iterator(dir, ec)) {
        if (!own_folder(kind.path())) continue;
        std::error_code ec2;
        for (const auto& ab : fs::directory_iterator(kind.path(), ec2)) {
            if (!own_folder(ab.path())) continue;
            std::error_code ec3;
            for (const auto& e : fs::directory_iterator(ab.path(), ec3)) {
                Found f{e.path()};
                f.unfinished = e.path().filename().string().find(".tmp.") != std::string::npos;
                std::error_code ec4;
                f.used = fs::last_write_time(e.path() / "entry.json", ec4);
                if (ec4) f.used = fs::last_write_time(e.path(), ec4);
                for (auto it = fs::recursive_directory_iterator(e.path(), ec4); !ec4 && it != fs::recursive_directory_iterator();
                     it.increment(ec4))
                    if (it->is_regular_file(ec4) && !it->is_symlink(ec4)) f.bytes += it->file_size(ec4);
                out.push_back(f);
            }
        }
    }
    return out;
}

}  // namespace

std::size_t clear_store(const fs::path& dir) {
    std::size_t removed = 0;
    for (const Found& f : entries(dir)) {
        std::error_code ec;
        fs::remove_all(f.path, ec);
        removed += !ec;
    }
    return removed;
}

std::size_t prune_store(const fs::path& dir, std::uint64_t max_bytes) {
    std::vector<Found> all = entries(dir);
    std::sort(all.begin(), all.end(), [](const Found& a, const Found& b) { return a.used > b.used; });  // newest first
    const auto hour_ago = fs::file_time_type::clock::now() - std::chrono::hours(1);
    std::uint64_t kept = 0;
    std::size_t removed = 0;
    bool full = false;  // once one entry does not fit, every older one goes too
    for (const Found& f : all) {
        const bool stale = f.unfinished && f.used < hour_ago;
        if (!f.unfinished && !full && kept + f.bytes <= max_bytes) {
            kept += f.bytes;
            continue;
        }
        full = full || !f.unfinished;
        if (f.unfinished && !stale) continue;  // another grader may be storing it now
        std::error_code ec;
        fs::remove_all(f.path, ec);
        removed += !ec;
    }
    return removed;
}

bool prune_now_and_then(const fs::path& dir, std::uint64_t max_bytes, std::chrono::seconds every) {
    const fs::path mark = dir / "pruned";
    std::error_code ec;
    const auto last = fs::last_write_time(mark, ec);
    if (!ec && fs::file_time_type::clock::now() - last < every) return false;
    try {
        bumplab::write_file_atomic(mark.string(), "", 0);
    } catch (const std::exception&) {
        return false;  // a store that cannot be written to is not pruned either
    }
    prune_store(dir, max_bytes);
    return true;
}

}  // namespace grader
