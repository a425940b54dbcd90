// The stored runs (grader/grading_store.hpp): the hash, the keys' framing, and the store's
// entries: kept, read back, refused when planted, moved, linked or not the grader's own, cleared
// and pruned.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

#include "grader/grading_store.hpp"

namespace fs = std::filesystem;

namespace {

void write(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
}

std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// A fresh folder of the test's own, removed when it ends.
struct Scratch {
    fs::path dir = fs::temp_directory_path() / ("bumplab-store-test-" + std::to_string(::getpid()));
    Scratch() {
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~Scratch() { fs::remove_all(dir); }
};

// A run folder as a batch leaves it.
fs::path run_folder(const fs::path& at, const std::string& what) {
    write(at / "status.json", "{\"exit\":0}");
    write(at / "log.txt", what);
    write(at / "out" / "manifest.json", "{\"outputs\":{}}");
    return at;
}

const std::string kKey = grader::KeyBuilder("t").add("case", "1").hex();

}  // namespace

TEST_CASE("SHA-256 of FIPS 180-4's examples, and across a block's end") {
    CHECK(grader::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    CHECK(grader::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    CHECK(grader::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
          "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    CHECK(grader::sha256_hex(std::string(1000000, 'a')) ==
          "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("a key's fields are framed: moving bytes from one field to another changes it") {
    using grader::KeyBuilder;
    CHECK(KeyBuilder("f").add("a", "bc").hex() != KeyBuilder("f").add("ab", "c").hex());
    CHECK(KeyBuilder("f").add("a", "b").add("c", "d").hex() != KeyBuilder("f").add("a", "b3:c1:d").hex());
    CHECK(KeyBuilder("f").add("a", "b").hex() == KeyBuilder("f").add("a", "b").hex());
    CHECK(KeyBuilder("f").add("a", "b").hex() != KeyBuilder("g").add("a", "b").hex());
    CHECK(kKey.size() == 64);
}

TEST_CASE("an entry is stored, read back as it was, and only under its own key") {
    Scratch s;
    const grader::RunStore store(s.dir / "store");
    REQUIRE(store.enabled());
    CHECK((fs::status(s.dir / "store").permissions() & fs::perms::all) == fs::perms::owner_all);
    CHECK_FALSE(store.fetch("runs", kKey, s.dir / "back"));
    CHECK(store.put("runs", kKey, run_folder(s.dir / "run", "first")));
    CHECK_FALSE(store.put("runs", kKey, run_folder(s.dir / "run2", "second")));  // there already: kept
    REQUIRE(store.fetch("runs", kKey, s.dir / "back"));
    CHECK(read(s.dir / "back" / "log.txt") == "first");
    CHECK(read(s.dir / "back" / "out" / "manifest.json") == "{\"outputs\":{}}");
    CHECK_FALSE(store.fetch("compiles", kKey, s.dir / "other-kind"));
    CHECK_FALSE(store.fetch("runs", "../" + kKey.substr(3), s.dir / "bad-key"));
    CHECK_FALSE(store.put("runs", "not-a-key", s.dir / "run"));
}

TEST_CASE("a run folder holding a link or a FIFO is not stored") {
    Scratch s;
    const grader::RunStore store(s.dir / "store");
    const fs::path run = run_folder(s.dir / "run", "x");
    fs::create_symlink("/etc/passwd", run / "out" / "render.png");
    CHECK_FALSE(store.put("runs", kKey, run));
    fs::remove(run / "out" / "render.png");
    REQUIRE(::mkfifo((run / "pipe").c_str(), 0600) == 0);
    CHECK_FALSE(store.put("runs", kKey, run));
    CHECK_FALSE(store.fetch("runs", kKey, s.dir / "back"));
}

TEST_CASE("a planted, moved or linked entry is none") {
    Scratch s;
    const grader::RunStore store(s.dir / "store");
    const std::string other = grader::KeyBuilder("t").add("case", "2").hex();
    REQUIRE(store.put("runs", kKey, run_folder(s.dir / "run", "mine")));
    // Another key's folder made by copying an entry (its entry.json names the first key).
    const fs::path at = s.dir / "store" / "runs";
    fs::create_directories(at / other.substr(0, 2));
    fs::copy(at / kKey.substr(0, 2) / kKey, at / other.substr(0, 2) / other, fs::copy_options::recursive);
    CHECK_FALSE(store.fetch("runs", other, s.dir / "moved"));
    // A link in the entry's place.
    fs::remove_all(at / other.substr(0, 2) / other);
    fs::create_directory_symlink(at / kKey.substr(0, 2) / kKey, at / other.substr(0, 2) / other);
    CHECK_FALSE(store.fetch("runs", other, s.dir / "linked"));
    // An entry others may write is not the grader's to believe.
    fs::permissions(at / kKey.substr(0, 2) / kKey, fs::perms::others_write, fs::perm_options::add);
    CHECK_FALSE(store.fetch("runs", kKey, s.dir / "writable"));
}

TEST_CASE("a store that is a link, or that others may write, is off") {
    Scratch s;
    fs::create_directories(s.dir / "real");
    fs::create_directory_symlink(s.dir / "real", s.dir / "link");
    const grader::RunStore linked(s.dir / "link");
    CHECK_FALSE(linked.enabled());
    CHECK(linked.why_off().find("not a folder of the grader's own") != std::string::npos);
    CHECK_FALSE(linked.put("runs", kKey, run_folder(s.dir / "run", "x")));
    fs::create_directories(s.dir / "open");
    fs::permissions(s.dir / "open", fs::perms::all);
    CHECK_FALSE(grader::RunStore(s.dir / "open").enabled());
    CHECK_FALSE(grader::RunStore::off("told so").enabled());
}

TEST_CASE("cleared, the store is empty; pruned, it keeps the entries used last within its size") {
    Scratch s;
    const grader::RunStore store(s.dir / "store");
    std::vector<std::string> keys;
    for (int i = 0; i < 4; ++i) {
        keys.push_back(grader::KeyBuilder("t").add("i", std::to_string(i)).hex());
        REQUIRE(store.put("runs", keys.back(), run_folder(s.dir / ("run" + std::to_string(i)), std::string(1000, 'x'))));
        const fs::path e = s.dir / "store" / "runs" / keys.back().substr(0, 2) / keys.back() / "entry.json";
        fs::last_write_time(e, fs::file_time_type::clock::now() - std::chrono::minutes(10 - i));
    }
    CHECK(store.fetch("runs", keys[0], s.dir / "used"));  // used now: the newest
    CHECK(grader::prune_store(s.dir / "store", 2500) == 2);
    CHECK(store.fetch("runs", keys[0], s.dir / "again"));
    CHECK(store.fetch("runs", keys[3], s.dir / "again3"));
    CHECK_FALSE(store.fetch("runs", keys[1], s.dir / "gone"));
    CHECK(grader::clear_store(s.dir / "store") == 2);
    CHECK_FALSE(store.fetch("runs", keys[0], s.dir / "cleared"));
    CHECK(fs::is_directory(s.dir / "store"));
}

TEST_CASE("pruned now and then: once, then not again within the interval") {
    Scratch s;
    const grader::RunStore store(s.dir / "store");
    CHECK(grader::prune_now_and_then(s.dir / "store", grader::kStoreBytes, std::chrono::hours(1)));
    CHECK_FALSE(grader::prune_now_and_then(s.dir / "store", grader::kStoreBytes, std::chrono::hours(1)));
    CHECK(grader::prune_now_and_then(s.dir / "store", grader::kStoreBytes, std::chrono::seconds(0)));
}
