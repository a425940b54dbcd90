// Everything a child left behind, read as hostile data: the one place the grader opens a file,
// lists a folder or shows a string that a student's process could have made, named, replaced
// or written (docs/threat-model.md).
//
//   const std::string status = grader::untrusted::read(run_dir, "status.json", 4096);
//   // throws untrusted::Refused("your code left a FIFO at status.json") and the like
//   const std::string shown = grader::untrusted::line(name);   // valid UTF-8, no controls
//
// A path is a `root` the grader made (trusted: its own run folder) and a relative path below
// it, every component of which is opened with O_NOFOLLOW and checked with fstat before the
// next: a symbolic link anywhere, a FIFO, a socket or a device is refused by name, never
// followed or opened for reading (a FIFO would block the grader for ever), and a file larger
// than its cap is refused before a byte of it is read.
#pragma once
#include <cstddef>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace grader::untrusted {

// A malformed item a child left: that one test's verdict, never an error of the grading. The
// text names the item by its path below the root ("out/render.png") and what is wrong.
struct Refused : std::runtime_error {
    using std::runtime_error::runtime_error;
};

enum class Kind { missing, regular, folder, link, fifo, socket, device, other };
// "a regular file", "a FIFO (named pipe)", "a symbolic link", ...
const char* kind_name(Kind k);

// What `rel` below `root` is, without following a link anywhere (missing when any component
// is absent; a link or a special file where a folder should be is that kind).
Kind kind_of(const std::filesystem::path& root, std::string_view rel);

// The bytes of the regular file `rel` below `root`: refused when any component is a link,
// when it is not a regular file, or when it holds more than max_bytes.
std::string read(const std::filesystem::path& root, std::string_view rel, std::size_t max_bytes);
// The same, but nothing (no exception) when the file does not exist.
std::optional<std::string> read_if_present(const std::filesystem::path& root, std::string_view rel,
                                           std::size_t max_bytes);

// The first and last keep / 2 bytes of the regular file `rel` (the elision marked), however
// large it is: a child's log. "" when it is missing; refused when it is not a regular file.
std::string head_tail(const std::filesystem::path& root, std::string_view rel, std::size_t keep);

struct Entry {
    std::string name;  // bytes as the file system has them: show them through line()
    Kind kind = Kind::other;
    std::uint64_t size = 0;
};
// The entries of the folder `rel` below `root` ("" is the root), sorted by name; refused when
// the folder is a link or holds more than max_entries.
std::vector<Entry> list(const std::filesystem::path& root, std::string_view rel, std::size_t max_entries);

// Copies the folder `rel` below `root` into the new folder `dst`: regular files and folders,
// read through read(); a link is made again as a link with the same target (read, never
// followed) and any other special file as a FIFO, so that a reader of the copy refuses it by
// name as it would have the original (`skipped` gets each one's path and kind). At most
// max_files entries, max_bytes in all and 16 folders deep; false (and `dst` removed) when a cap is reached or a
// write fails.
bool copy_tree(const std::filesystem::path& root, std::string_view rel, const std::filesystem::path& dst,
               std::size_t max_files, std::uint64_t max_bytes, std::vector<std::string>* skipped = nullptr);

// Text that cannot lie, for results.json, the report, stdout and a terminal: valid UTF-8 (each
// byte of an invalid sequence shown as \xHH), every control character shown escaped (\x1b,
// \u009b), and so are the characters that reorder or break a line (U+2028, U+2029, the bidi
// overrides and isolates), and it is cut at max_bytes (marked). line() escapes newlines and
// tabs too: one line whatever it holds. text() keeps newlines and tabs.
std::string line(std::string_view bytes, std::size_t max_bytes = 1024);
std::string text(std::string_view bytes, std::size_t max_bytes = 1 << 16);
// Whether `bytes` is already what line() would make of it (nothing escaped, nothing cut).
bool is_clean_line(std::string_view bytes);

// Caps on what one case's outputs may hold (outputs.cpp), chosen well above what any rubric's
// reference writes and small enough that a whole grading's untrusted data stays bounded. The
// largest of the 214 reference cases (measured on 2026-12-21 over the reference cache): 8
// outputs, 394,044 bytes of arrays, 262,144 pixels (one 512 x 512 render); a view group's run
// holds up to 6 pictures of 256 x 256. So every cap is at least ten times what is needed.
struct Caps {
    std::size_t manifest_bytes = 1 << 20;    // manifest.json
    std::size_t status_bytes = 4096;         // a batch's status.json
    std::size_t outputs = 64;                // entries of one manifest
    std::uint64_t data_bytes = 32ull << 20;  // all .f32 files of one case together
    std::uint64_t pixels = 4ull << 20;       // decoded pixels of all images of one case
    int image_side = 4096;                   // either side of one image
    std::uint64_t png_bytes = 16ull << 20;   // one PNG file
    // The submission's outputs in one grading, all cases together (arrays' bytes plus 3 bytes a
    // pixel), counted where they are read: past it, every later output is refused as too much.
    // A full submission reads less than the 214 cases of the reference cache hold together (44
    // MiB: arrays and pictures, measured on 2026-12-21).
    std::uint64_t grading_bytes = 256ull << 20;
    std::atomic<std::uint64_t>* spent = nullptr;  // the grading's count; none: no grading cap
};

}  // namespace grader::untrusted

namespace grader {

// A batch case's status.json (grader/probe/probe_main.cpp writes it; the case's process, which ran
// the lab's code, could have rewritten it): every field of the type and range it must have, or
// nothing, and then the case runs again on its own.
struct BatchStatus {
    int exit_code = -1, signal = 0;
    double wall_seconds = 0;
    bool wall_timeout = false;
};
std::optional<BatchStatus> parse_batch_status(const std::string& text);
// RUN_DIR/status.json through untrusted::read (4 KiB at most).
std::optional<BatchStatus> read_batch_status(const std::filesystem::path& run_dir);
// The head and tail of RUN_DIR/log.txt (untrusted::head_tail); what the grader did not read,
// and why, when it is not a regular file.
std::string read_log(const std::filesystem::path& run_dir, std::size_t keep);

}  // namespace grader
