// grader/untrusted_os.hpp through grader/untrusted.hpp, on every system it is built for: the same
// refusals on POSIX (untrusted_posix.cpp) and Windows (untrusted_windows.cpp, run under Wine by
// tools/windows-check). What only POSIX can leave (a FIFO, a socket, a sparse file of 64 GiB)
// is untrusted_test.cpp's; here: regular files and their caps, folders in a file's place,
// links to a file and to a folder outside, paths that climb, names that are not ASCII, and on
// Windows the names that name a device or a stream.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#ifdef _WIN32
#include <windows.h>
#endif

#include "framework/platform.hpp"
#include "grader/untrusted.hpp"

namespace fs = std::filesystem;
namespace u = grader::untrusted;

namespace {

struct Folder {
    fs::path root;
    Folder() {
        static int made = 0;
        root = fs::temp_directory_path() /
               ("bumplab-untrusted-portable-" + std::to_string(bumplab::process_id()) + "-" +
                std::to_string(++made));
        fs::remove_all(root);
        fs::create_directories(root / "run" / "out");
    }
    ~Folder() {
        std::error_code ec;
        fs::remove_all(root, ec);
    }
    fs::path run() const { return root / "run"; }
    void put(const std::string& rel, const std::string& text) const {
        std::ofstream(run() / bumplab::path_from_utf8(rel), std::ios::binary) << text;
    }
};

// A symbolic link at `at` to `target` (MinGW's std::filesystem makes none: "Function not
// implemented"; CreateSymbolicLinkW does, in developer mode or as an administrator, and
// under Wine).
void make_link(const fs::path& target, const fs::path& at, bool folder, std::error_code& ec) {
#ifdef _WIN32
    const DWORD flags = 0x2 /* SYMBOLIC_LINK_FLAG_ALLOW_UNPRIVILEGED_CREATE */ |
                        (folder ? SYMBOLIC_LINK_FLAG_DIRECTORY : 0);
    if (!CreateSymbolicLinkW(at.c_str(), target.c_str(), flags))
        ec = std::error_code(int(GetLastError()), std::system_category());
#else
    if (folder)
        fs::create_directory_symlink(target, at, ec);
    else
        fs::create_symlink(target, at, ec);
#endif
}

std::string refusal(const std::function<void()>& f) {
    try {
        f();
    } catch (const u::Refused& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("regular files: read whole, capped before a byte is read, head and tail, missing") {
    Folder f;
    f.put("out/manifest.json", "{\"outputs\": []}");
    CHECK(u::read(f.run(), "out/manifest.json", 100) == "{\"outputs\": []}");
    CHECK(refusal([&] {
              u::read(f.run(), "out/manifest.json", 4);
          }).find("more than the 4 bytes") != std::string::npos);
    f.put("log.txt", std::string(10000, 'a') + "END");
    const std::string log = u::head_tail(f.run(), "log.txt", 64);
    CHECK(log.rfind("aaaa", 0) == 0);
    CHECK(log.find("bytes elided") != std::string::npos);
    CHECK(log.substr(log.size() - 3) == "END");
    CHECK(!u::read_if_present(f.run(), "absent.json", 100));
    CHECK(refusal([&] { u::read(f.run(), "absent.json", 100); }).find("is missing") !=
          std::string::npos);
    CHECK(u::head_tail(f.run(), "absent.txt", 64).empty());
}

TEST_CASE("a folder in a file's place, a file in a folder's place, paths that climb") {
    Folder f;
    fs::create_directory(f.run() / "status.json");
    CHECK(refusal([&] { u::read(f.run(), "status.json", 100); }).find("a folder at status.json") !=
          std::string::npos);
    f.put("plain", "x");
    CHECK(refusal([&] {
              u::read(f.run(), "plain/manifest.json", 100);
          }).find("a regular file at plain, where the grader expects a folder") !=
          std::string::npos);
    CHECK(refusal([&] { u::read(f.run(), "../secret", 100); }).find("not a plain path") !=
          std::string::npos);
    CHECK(refusal([&] { u::read(f.run(), "out//x", 100); }).find("not a plain path") !=
          std::string::npos);
    CHECK(u::kind_of(f.run(), "status.json") == u::Kind::folder);
    CHECK(u::kind_of(f.run(), "plain") == u::Kind::regular);
    CHECK(u::kind_of(f.run(), "nothing") == u::Kind::missing);
}

// The links to read through: in BUMPLAB_HOSTILE_FOLDER where it is set (tools/windows-check
// makes them there with ln -s: Wine's CreateSymbolicLinkW says yes and makes nothing), else
// made here. Each must exist, or the test fails: it never passes without its input.
fs::path hostile_links(const Folder& f) {
    if (const char* given = std::getenv("BUMPLAB_HOSTILE_FOLDER"))
        return bumplab::path_from_utf8(given) / "run";
    std::ofstream(f.root / "secret.txt") << "the solution";
    fs::create_directories(f.root / "elsewhere");
    std::ofstream(f.root / "elsewhere" / "manifest.json") << "{}";
    std::error_code ec, ec2;
    make_link(f.root / "secret.txt", f.run() / "status.json", false, ec);
    fs::remove_all(f.run() / "out");
    make_link(f.root / "elsewhere", f.run() / "out", true, ec2);
    // Windows lets a user make links only in developer mode.
    REQUIRE_MESSAGE(!ec, "could not make a symbolic link to test with: ", ec.message());
    REQUIRE_MESSAGE(!ec2, "could not make a folder link to test with: ", ec2.message());
    return f.run();
}

TEST_CASE("links to a file and to a folder outside are refused by name, their targets not read") {
    Folder f;
    const fs::path run = hostile_links(f);
    REQUIRE_MESSAGE(fs::exists(run / "status.json"), "no link at ", run / "status.json",
                    ": set BUMPLAB_HOSTILE_FOLDER");
    REQUIRE_MESSAGE(fs::exists(run / "out" / "manifest.json"), "no folder link at ", run / "out");
    CHECK(refusal([&] { u::read(run, "status.json", 100); }).find("symbolic link at status.json") !=
          std::string::npos);
    CHECK(refusal([&] {
              u::read(run, "out/manifest.json", 100);
          }).find("symbolic link at out, where the grader expects a folder") != std::string::npos);
    CHECK(u::kind_of(run, "out") == u::Kind::link);
    CHECK(u::kind_of(run, "status.json") == u::Kind::link);
    const std::vector<u::Entry> entries = u::list(run, "", 10);
    REQUIRE(entries.size() == 2);
    CHECK(entries[0].kind == u::Kind::link);
    CHECK(entries[1].kind == u::Kind::link);
}

TEST_CASE("a folder's listing: sorted, kinds and sizes, capped; names that are not ASCII") {
    Folder f;
    f.put("out/b.f32", std::string(12, '\0'));
    f.put("out/Grüße aus Köln.png", "png");
    fs::create_directory(f.run() / "out" / "a folder");
    const std::vector<u::Entry> entries = u::list(f.run(), "out", 10);
    REQUIRE(entries.size() == 3);
    CHECK(entries[0].name == "Grüße aus Köln.png");
    CHECK(entries[0].kind == u::Kind::regular);
    CHECK(entries[0].size == 3);
    CHECK(entries[1].name == "a folder");
    CHECK(entries[1].kind == u::Kind::folder);
    CHECK(entries[2].size == 12);
    CHECK(u::read(f.run(), "out/Grüße aus Köln.png", 10) == "png");
    CHECK(refusal([&] { u::list(f.run(), "out", 2); }).find("holds more than 2 entries") !=
          std::string::npos);
    CHECK(refusal([&] { u::list(f.run(), "missing", 2); }).find("is missing") != std::string::npos);
}

TEST_CASE("copy_tree copies files and folders") {
    Folder f;
    f.put("out/one.txt", "1");
    fs::create_directory(f.run() / "out" / "deeper");
    f.put("out/deeper/two.txt", "22");
    const fs::path copy = f.root / "copy";
    REQUIRE(u::copy_tree(f.run(), "out", copy, 100, 1 << 20));
    CHECK(u::read(copy, "one.txt", 10) == "1");
    CHECK(u::read(copy, "deeper/two.txt", 10) == "22");
    CHECK_FALSE(u::copy_tree(f.run(), "out", f.root / "small", 100, 2));  // over its byte cap
    CHECK_FALSE(fs::exists(f.root / "small"));
}

#ifdef _WIN32
TEST_CASE("Windows: a name that is a device or a stream is never opened") {
    Folder f;
    for (const char* name : {"NUL", "con.txt", "COM1", "lpt1.json", "status.json:hidden"})
        CHECK_MESSAGE(!u::read_if_present(f.run(), name, 100), name);
}
#endif
