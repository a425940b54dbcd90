// The stored runs (grader/grading_store.cpp; its tests in grading_store_test.cpp): each probe
// case's run folder and each lab's compile, kept under a key that says exactly what made
// them, so that a regrade after a rubric change (a tolerance, points, a hint, a test added)
// and a class's byte-identical submissions reuse them instead of running again. The keys are
// the grader's own (grading_probes.cpp, run_key; grading_stage.cpp, compile_key); this unit
// only frames and hashes what it is given, and keeps the folders.
//
//   grader::KeyBuilder k("bumplab-run-1");
//   k.add("case", spec.dump());  k.add("input normal_map", bytes);
//   grader::RunStore store(build / "grader" / "run-store");
//   if (!store.fetch("runs", k.hex(), run_dir)) { ...run it...; store.put("runs", k.hex(), run_dir); }
//
// Only the grader writes the store, after the child has ended, from its own copy; no child's
// view holds any of it. An entry is a folder DIR/KIND/AB/KEY (AB: the key's first two digits)
// holding entry.json (its key, checked when read) and data/ (the copy); it is made in a private
// folder beside it and renamed into place, so a reader never sees half of one. Read back, an
// entry is copied through the untrusted reader (no link followed, caps), and one that is not
// a folder of the grader's own, or whose entry.json names another key, counts as none.
#pragma once
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace grader {

// SHA-256 (FIPS 180-4) of `data`, as 64 hex digits. The keys must not collide even where a
// submission chooses its bytes (its sources, its outputs given to a later case), so not FNV.
std::string sha256_hex(std::string_view data);

// A key from labelled fields: each field's label and value framed by their lengths, so that
// no two different lists of fields give the same bytes ("ab" + "c" is not "a" + "bc").
class KeyBuilder {
public:
    explicit KeyBuilder(std::string_view format) { add("format", format); }
    KeyBuilder& add(std::string_view label, std::string_view value);
    std::string hex() const { return sha256_hex(framed_); }

private:
    std::string framed_;
};

class RunStore {
public:
    // The store in `dir` (made, mode 0700, where it is missing). A store that is not the
    // grader's to trust (a link, another owner's folder, one that others may write) is off:
    // enabled() false, why_off() says why, and nothing is read or written there.
    explicit RunStore(std::filesystem::path dir);
    // A store that is off from the start (BUMPLAB_RUN_STORE=off, or a sandbox that leaves
    // student code the grader's reach), saying why.
    static RunStore off(std::string why);

    bool enabled() const { return why_off_.empty(); }
    const std::string& why_off() const { return why_off_; }
    const std::filesystem::path& dir() const { return dir_; }

    // The entry KEY of KIND copied into `dst` (which must not exist): true when there was one.
    // Its entry.json's time is touched, so that prune() removes the entries least used.
    bool fetch(std::string_view kind, const std::string& key, const std::filesystem::path& dst) const;
    // A copy of the folder `src` stored as the entry KEY of KIND. Only a plain tree is stored
    // (regular files and folders, at most 4096 entries and 256 MiB): false, and nothing kept,
    // for anything else, or when the entry is there already.
    bool put(std::string_view kind, const std::string& key, const std::filesystem::path& src) const;

private:
    std::filesystem::path dir_;
    std::string why_off_;
    std::filesystem::path entry(std::string_view kind, const std::string& key) const;
};

// Removes every entry (./bumplab grade-store clear): the folder stays, empty. Returns how many.
std::size_t clear_store(const std::filesystem::path& dir);
// Removes the entries least recently used until the store holds at most max_bytes, and the
// unfinished ones (a grader killed while storing) older than an hour. Returns how many.
std::size_t prune_store(const std::filesystem::path& dir, std::uint64_t max_bytes);
// prune_store, at most once per `every` (the time of DIR/pruned says when it last was): what
// keeps a store that only `grade` fills (no grade-batch's prune at its end) within its size.
// Returns whether it pruned.
bool prune_now_and_then(const std::filesystem::path& dir, std::uint64_t max_bytes, std::chrono::seconds every);
// The size a store is pruned to when nothing else is said (2 GiB).
constexpr std::uint64_t kStoreBytes = 2048ull << 20;

}  // namespace grader
