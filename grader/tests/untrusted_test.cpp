// grader/untrusted: what a child leaves, read as hostile data. Each case makes the thing a
// student's process could leave (a FIFO, a link in any component, a socket, a huge sparse
// file, bytes that are not text) in a real folder and holds the reader to its refusal.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "grader/outputs.hpp"
#include "grader/untrusted.hpp"

namespace fs = std::filesystem;
namespace u = grader::untrusted;

namespace {

struct Folder {
    fs::path root;
    Folder() {
        std::string t = (fs::temp_directory_path() / "bumplab-untrusted-XXXXXX").string();
        REQUIRE(mkdtemp(t.data()));
        root = t;
        fs::create_directories(root / "run" / "out");
    }
    ~Folder() { fs::remove_all(root); }
    fs::path run() const { return root / "run"; }
    void put(const std::string& rel, const std::string& text) const { std::ofstream(run() / rel, std::ios::binary) << text; }
};

std::string refusal(const std::function<void()>& f) {
    try {
        f();
    } catch (const u::Refused& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("a FIFO is refused by name at once, never opened for reading") {
    Folder f;
    REQUIRE(mkfifo((f.run() / "log.txt").c_str(), 0644) == 0);
    const auto start = std::chrono::steady_clock::now();
    CHECK(refusal([&] { u::read(f.run(), "log.txt", 100); }) ==
          "your code left a FIFO (named pipe) at log.txt, where the grader reads a regular file or folder");
    CHECK(refusal([&] { u::head_tail(f.run(), "log.txt", 100); }).find("FIFO") != std::string::npos);
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(1));
}

TEST_CASE("a link is refused in any component of the path, and its target is not read") {
    Folder f;
    std::ofstream(f.root / "secret.txt") << "the solution";
    fs::create_symlink(f.root / "secret.txt", f.run() / "status.json");
    CHECK(refusal([&] { u::read(f.run(), "status.json", 100); }).find("symbolic link at status.json") != std::string::npos);
    fs::remove_all(f.run() / "out");
    fs::create_directories(f.root / "elsewhere");
    std::ofstream(f.root / "elsewhere" / "manifest.json") << "{}";
    fs::create_directory_symlink(f.root / "elsewhere", f.run() / "out");
    CHECK(refusal([&] { u::read(f.run(), "out/manifest.json", 100); }).find("symbolic link at out, where the grader expects a folder") !=
          std::string::npos);
    const grader::ProbeOutputs o = grader::read_outputs((f.run() / "out").string());
    CHECK(o.error.find("symbolic link at out") != std::string::npos);
}

TEST_CASE("a socket, a folder in a file's place, a size over the cap, a path that climbs") {
    Folder f;
    const int s = socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::snprintf(a.sun_path, sizeof a.sun_path, "%s", (f.run() / "sock").c_str());
    REQUIRE(bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    close(s);
    CHECK(refusal([&] { u::read(f.run(), "sock", 100); }).find("a socket at sock") != std::string::npos);
    fs::create_directory(f.run() / "status.json");
    CHECK(refusal([&] { u::read(f.run(), "status.json", 100); }).find("a folder at status.json") != std::string::npos);
    // A sparse file of 64 GiB: refused from its size, without a byte read.
    const int fd = open((f.run() / "big.f32").c_str(), O_CREAT | O_WRONLY, 0644);
    REQUIRE(ftruncate(fd, 64ll << 30) == 0);
    close(fd);
    CHECK(refusal([&] { u::read(f.run(), "big.f32", 1 << 20); }).find("64 GiB") == std::string::npos);
    CHECK(refusal([&] { u::read(f.run(), "big.f32", 1 << 20); }).find("more than the 1 MiB") != std::string::npos);
    CHECK(u::head_tail(f.run(), "big.f32", 64).find("bytes elided") != std::string::npos);
    CHECK(refusal([&] { u::read(f.run(), "../secret", 100); }).find("not a plain path") != std::string::npos);
    CHECK(refusal([&] { u::read(f.run(), "/etc/passwd", 100); }).find("not a plain path") != std::string::npos);
    CHECK(!u::read_if_present(f.run(), "absent.json", 100));
}

TEST_CASE("the manifest: one file listed twice, too many pixels, a glTF never read but re-encoded") {
    Folder f;
    bumplab::write_png((f.run() / "out" / "a.png").string(), bumplab::Image(2048, 1024, 3), bumplab::PngSpeed::fast);
    f.put("out/manifest.json", R"({"outputs": {"a": {"type": "png", "file": "a.png"}, "b": {"type": "png", "file": "a.png"}}})");
    CHECK(grader::read_outputs((f.run() / "out").string()).error.find("a.png is listed twice") != std::string::npos);
    bumplab::write_png((f.run() / "out" / "b.png").string(), bumplab::Image(2048, 1024, 3), bumplab::PngSpeed::fast);
    bumplab::write_png((f.run() / "out" / "c.png").string(), bumplab::Image(2048, 1024, 3), bumplab::PngSpeed::fast);
    f.put("out/manifest.json", R"({"outputs": {"a": {"type": "png", "file": "a.png"}, "b": {"type": "png", "file": "b.png"},)"
                               R"( "c": {"type": "png", "file": "c.png"}}})");
    CHECK(grader::read_outputs((f.run() / "out").string()).error.find("more than 4 Mpixels") != std::string::npos);
    f.put("out/manifest.json", R"({"outputs": {"a": {"type": "f32", "file": "a.f32", "count": "3", "components": 1}}})");
    CHECK(grader::read_outputs((f.run() / "out").string()).error.find("\"count\" is not a whole number") != std::string::npos);
    f.put("out/manifest.json", std::string(100, '[') + std::string(100, ']'));
    CHECK(grader::read_outputs((f.run() / "out").string()).error.find("nests") != std::string::npos);
    // A triangle's arrays and a .gltf whose buffer names another file: the mesh comes from the
    // arrays, and write_input writes it anew; the file is never opened.
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0}, nrm[9] = {0, 0, 1, 0, 0, 1, 0, 0, 1}, uv[6] = {0, 0, 1, 0, 0, 1},
                tan[12] = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1}, idx[3] = {0, 1, 2};
    auto raw = [&](const char* name, const float* v, std::size_t n) {
        f.put(std::string("out/") + name, std::string(reinterpret_cast<const char*>(v), n * sizeof(float)));
    };
    raw("m.positions.f32", pos, 9), raw("m.normals.f32", nrm, 9), raw("m.texcoords.f32", uv, 6);
    raw("m.tangents.f32", tan, 12), raw("m.indices.f32", idx, 3);
    f.put("out/m.gltf", R"({"buffers": [{"uri": "../../lab/solution.cpp", "byteLength": 4}]})");
    f.put("out/manifest.json", R"({"outputs": {)"
                               R"("m.positions": {"type": "f32", "file": "m.positions.f32", "count": 3, "components": 3},)"
                               R"("m.normals": {"type": "f32", "file": "m.normals.f32", "count": 3, "components": 3},)"
                               R"("m.texcoords": {"type": "f32", "file": "m.texcoords.f32", "count": 3, "components": 2},)"
                               R"("m.tangents": {"type": "f32", "file": "m.tangents.f32", "count": 3, "components": 4},)"
                               R"("m.indices": {"type": "f32", "file": "m.indices.f32", "count": 1, "components": 3},)"
                               R"("m": {"type": "gltf", "file": "m.gltf"}}})");
    const grader::ProbeOutputs o = grader::read_outputs((f.run() / "out").string());
    REQUIRE(o.error.empty());
    REQUIRE(o.items.at("m").mesh);
    grader::write_input(o.items.at("m"), (f.root / "given.gltf").string());
    std::ifstream in(f.root / "given.gltf");
    const std::string given((std::istreambuf_iterator<char>(in)), {});
    CHECK(given.find("solution.cpp") == std::string::npos);
    CHECK(given.find("data:application/octet-stream;base64,") != std::string::npos);
}

TEST_CASE("the grading's cap: what one grading reads of a submission's outputs is counted once, and refused past it") {
    Folder f;
    f.put("out/a.f32", std::string(4096, '\0'));
    f.put("out/manifest.json", R"({"outputs": {"a": {"type": "f32", "file": "a.f32", "count": 1024, "components": 1}}})");
    std::atomic<std::uint64_t> spent{0};
    u::Caps caps;
    caps.grading_bytes = 10000, caps.spent = &spent;
    CHECK(grader::read_outputs((f.run() / "out").string(), caps).error.empty());
    CHECK(grader::read_outputs((f.run() / "out").string(), caps).error.empty());
    CHECK(spent == 8192);
    CHECK(grader::read_outputs((f.run() / "out").string(), caps).error.find("more than 0 MiB together") != std::string::npos);
}

TEST_CASE("text that cannot lie: UTF-8 kept, bytes and controls escaped, lines kept single") {
    CHECK(u::line("plain, caf\xc3\xa9") == "plain, caf\xc3\xa9");
    CHECK(u::line("a\nLEAKED") == "a\\nLEAKED");
    CHECK(u::text("a\nb\tc") == "a\nb\tc");
    CHECK(u::text("\x1b[2J\r") == "\\x1b[2J\\r");
    CHECK(u::line("\xff\xfe") == "\\xFF\\xFE");
    CHECK(u::line("\xc2\x9b") == "\\u009b");          // C1 CSI
    CHECK(u::line("\xe2\x80\xae") == "\\u202e");      // right-to-left override
    CHECK(u::line("\xed\xa0\x80") == "\\xED\\xA0\\x80");  // a surrogate: invalid
    CHECK(u::line("\xc0\xaf") == "\\xC0\\xAF");       // overlong
    CHECK(u::line(std::string(50, 'x'), 10).find("40 more bytes") != std::string::npos);
    CHECK(u::is_clean_line("render-3"));
    CHECK(!u::is_clean_line("render\n"));
}

TEST_CASE("copy_tree keeps files, and links and FIFOs as what they are") {
    Folder f;
    f.put("out/a.f32", "abcd");
    fs::create_symlink("/etc/passwd", f.run() / "out" / "link");
    REQUIRE(mkfifo((f.run() / "log.txt").c_str(), 0644) == 0);
    std::vector<std::string> skipped;
    REQUIRE(u::copy_tree(f.run(), "", f.root / "copy", 100, 1 << 20, &skipped));
    CHECK(u::read(f.root / "copy", "out/a.f32", 10) == "abcd");
    CHECK(fs::is_symlink(fs::symlink_status(f.root / "copy" / "out" / "link")));
    CHECK(u::kind_of(f.root / "copy", "log.txt") == u::Kind::fifo);
    CHECK(skipped.size() == 2);
    CHECK(!u::copy_tree(f.run(), "", f.root / "copy2", 1, 1 << 20));  // over the count cap
    CHECK(!fs::exists(f.root / "copy2"));
    fs::path deep = f.run();
    for (int k = 0; k < 20; ++k) deep /= "d";
    fs::create_directories(deep);
    CHECK(!u::copy_tree(f.run(), "", f.root / "copy3", 100, 1 << 20));  // deeper than 16
    CHECK(!fs::exists(f.root / "copy3"));
}
