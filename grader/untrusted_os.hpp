// Inside grader/untrusted.cpp: the operating system's part of reading what a child left, one
// name at a time below a folder the grader holds open. untrusted_posix.cpp does it with
// O_PATH descriptors and openat(O_NOFOLLOW) (Linux and macOS); untrusted_windows.cpp with
// handles opened with FILE_FLAG_OPEN_REPARSE_POINT (a symbolic link, a junction or any other
// reparse point is opened as itself, never followed) and no FILE_SHARE_DELETE, so that no
// folder on the way can be renamed or replaced while the grader is below it. untrusted.cpp
// keeps the rules (which kinds are refused, the caps, the messages) the same on both.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "grader/untrusted.hpp"

namespace grader::untrusted::os {

// An open folder or file: a descriptor on POSIX; on Windows a handle, the path it was opened
// by, and the folder above it, held open as long as it is.
struct Node {
    std::intptr_t handle = -1;
    std::filesystem::path path{};
    std::shared_ptr<const Node> parent{};
    Node() = default;
    Node(Node&& o) noexcept;
    Node& operator=(Node&& o) noexcept;
    Node(const Node&) = delete;
    ~Node();
    bool ok() const { return handle != -1; }
};

struct Stat {
    Kind kind = Kind::missing;
    std::uint64_t size = 0;
    std::uint64_t id[2] = {0, 0};  // the same file: (device, inode) or (volume, file index)
};

// The root folder (the grader made it), not followed if it is a link. Throws Refused.
Node open_root(const std::filesystem::path& root);
// What `name` in `dir` is, without opening it for reading (no FIFO's open, no device's).
Stat stat_at(const Node& dir, const std::string& name);
// The folder `name` in `dir`, entered without following a link; !ok() when it cannot be.
// `dir` is given up (kept as the parent where the system needs it).
Node enter(Node dir, const std::string& name);
// The regular file `name` in `dir`, opened for reading without following a link, and checked
// again once open (`again`: what it is then). !ok() and `why` when it cannot be opened.
Node open_file(const Node& dir, const std::string& name, Stat* again, std::string* why);
// Up to n bytes at `offset`.
std::string read_at(const Node& file, std::uint64_t offset, std::size_t n);
// The entries of `dir` (not "." or ".."), at most max_entries + 1 of them; false and `why`
// when it cannot be listed.
struct Named {
    std::string name;  // UTF-8 (Windows' UTF-16 names converted), bytes as they are on POSIX
    Stat st;
};
bool list(const Node& dir, std::size_t max_entries, std::vector<Named>& out, std::string* why);
// What the link `name` in `dir` points at (read, never followed); "" when it is no link.
std::string link_target(const Node& dir, const std::string& name);
// A new file at `to` (never an existing one, never through a link) holding `data`.
bool write_new(const std::filesystem::path& to, const std::string& data);
// At `to`, an entry that a reader refuses as `kind` refuses it: a link with `target` (a
// link), else a FIFO; false where the system cannot make one (Windows has no FIFO in its
// file system: there a special entry ends the copy).
bool make_special(const std::filesystem::path& to, Kind kind, const std::string& target);

}  // namespace grader::untrusted::os
