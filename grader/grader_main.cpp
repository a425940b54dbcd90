// bumplab_grader: grades a submission against the reference solutions (see docs/grader.md).
//
//   bumplab_grader --config build/grader/config.json grade SUBMISSION --out DIR [--labs 01,02]
//   bumplab_grader --config ... check [LAB]            the public tests, shipped reference data
//   bumplab_grader --config ... reference --out DIR    reference data from solutions/
//
// One tangent's trip: the submission's manifest files are staged, each lab is compiled into
// its own shared library (a compile error ends that lab only), the lab's probe runs each test
// case in its own limited process, and the outputs are read back as untrusted data and
// compared with the reference's. Nothing of the student's runs in this process.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <mutex>
#include <sstream>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <thread>
#include <fcntl.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "framework/error.hpp"
#include "framework/image.hpp"
#include "grader/metrics.hpp"
#include "grader/outputs.hpp"
#include "grader/process.hpp"
#include "grader/report.hpp"
#include "grader/view.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct LabInfo {
    std::string folder, id, scene_dir, probe, probe_lib;  // probe_lib: liblabNN_probe.so
    std::vector<std::string> files, uses;
};

struct Config {
    std::string source_dir, build_dir, cxx, core_lib, solution_lib_dir, student_lib_dir, rubric_dir;
    std::string pch;  // grader/student_pch.hpp as built, with its .gch beside it (empty: none)
    std::vector<std::string> include_dirs;
    std::vector<LabInfo> labs;
};

Config load_config(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw bumplab::Error(path + ": cannot open the grader's configuration", "build first: ./bumplab build");
    const json j = json::parse(in);
    Config c;
    c.source_dir = j.at("source_dir"), c.build_dir = j.at("build_dir"), c.cxx = j.at("cxx");
    c.core_lib = j.at("core_lib"), c.solution_lib_dir = j.at("solution_lib_dir");
    c.pch = j.value("pch", "");
    if (!c.pch.empty() && !fs::exists(c.pch + ".gch")) c.pch.clear();
    c.student_lib_dir = j.at("student_lib_dir"), c.rubric_dir = j.at("rubric_dir");
    c.include_dirs = j.at("include_dirs").get<std::vector<std::string>>();
    for (const auto& l : j.at("labs")) {
        LabInfo lab;
        lab.folder = l.at("folder"), lab.id = l.at("id"), lab.scene_dir = l.at("scene_dir"), lab.probe = l.at("probe");
        lab.probe_lib = l.at("probe_lib");
        lab.files = l.at("files").get<std::vector<std::string>>();
        lab.uses = l.value("uses", std::vector<std::string>{});
        c.labs.push_back(lab);
    }
    return c;
}

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_text(const fs::path& p, const std::string& text) { bumplab::write_file_atomic(p.string(), text.data(), text.size()); }

// The grading's scratch folder, in the system's temporary folder (mode 0711: a student uid
// of the fallback can reach the folders below that are its own, and list none): the staged
// submission, the compiles, the probes' views and run folders. Student processes see only
// their views, and the paths they see name no folder of the instructor's. Made by main(),
// removed when it ends (kept with BUMPLAB_KEEP_WORK=1, and then named on stderr).
struct Scratch {
    fs::path root;
    std::atomic<long> views{0};
    fs::path next_view(const std::string& what) { return root / "views" / (what + "-" + std::to_string(views++)); }
} scratch;

// Without the jail, /tmp is the machine's, shared by every run: a child gets a temporary
// folder (and HOME) of its own in the scratch folder instead, writable by it alone. In the
// jail, /tmp is private already. Returns the variables that say so.
std::vector<std::string> private_tmp(grader::View& v) {
    if (v.jailed()) return {};
    const std::string t = v.writable("tmp", scratch.root / "tmp" / v.folder().filename());
    chmod((scratch.root / "tmp").c_str(), 0711);
    return {"TMPDIR=" + t, "HOME=" + t};
}

// "" when the file system holding `dir` has room left, else what is wrong with it. Graded on
// a full disk, a compile or a probe fails for want of space (ENOSPC, or a file it could not
// finish) and the verdict would blame the student: such a result is refused as a whole.
std::string disk_full(const fs::path& dir) {
    struct statvfs st {};
    if (::statvfs(dir.c_str(), &st) != 0) return "";
    const unsigned long long free_bytes = (unsigned long long)st.f_bavail * st.f_frsize;
    if (free_bytes < (1ull << 20)) return "the disk holding " + dir.string() + " is full (" + std::to_string(free_bytes) + " bytes free)";
    if (st.f_files > 0 && st.f_favail == 0) return "the disk holding " + dir.string() + " has no free inodes";
    return "";
}

// FNV-1a, 64 bits: a stable cache key (not a security measure: the cache is the grader's own).
std::uint64_t fnv(const std::string& s, std::uint64_t h = 1469598103934665603ull) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return h;
}

std::string hex(std::uint64_t v) {
    std::ostringstream s;
    s << std::hex << v;
    return s.str();
}

// "L02.T2 normal map of the bricks" -> "L02.T2-normal-map-of-the-bricks"
std::string slug(const std::string& name) {
    std::string out;
    for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' ? c : '-';
    return out;
}

struct RubricTest {
    json spec;
    std::string name, visibility, run_with;
    double points = 0;
};

// A rubric that cannot be used: the instructor's file, not the submission. The grader exits
// 2 for it (a usage error), naming the file, the test and what is wrong.
struct RubricError : bumplab::InputError {
    using bumplab::InputError::InputError;
};

// Reads and checks a lab's rubric (docs/grader.md, "Rubrics"): every key the grader reads is
// checked here for presence and type, so that a mistake in the file stops grading at once with
// its place named, instead of turning into a "grader error" for every submission.
std::vector<RubricTest> load_rubric(const Config& cfg, const LabInfo& lab) {
    const fs::path path = fs::path(cfg.rubric_dir) / (lab.folder + ".json");
    if (!fs::exists(path)) return {};
    const std::string hint = "fix the rubric file (docs/grader.md, \"Rubrics\", lists the keys)";
    json j;
    {
        std::ifstream in(path);
        if (!in) throw RubricError(path.string() + ": cannot read the rubric (" + std::strerror(errno) + ")", hint);
        try {
            j = json::parse(in);
        } catch (const std::exception& e) {
            throw RubricError(path.string() + ": not valid JSON: " + e.what(), hint);
        }
    }
    if (!j.is_object() || !j.contains("tests") || !j["tests"].is_array())
        throw RubricError(path.string() + ": the rubric must be an object with a \"tests\" array", hint);
    std::vector<RubricTest> tests;
    static const std::set<std::string> visibilities = {"visible", "hidden", "after_due_date", "after_published"};
    static const std::set<std::string> metrics = {"vectors", "scalars", "texels", "image", "tangents", "mesh"};
    std::set<std::string> names;
    for (const auto& t : j["tests"]) {
        const std::string where = path.string() + ": test " + std::to_string(tests.size() + 1) +
                                  (t.is_object() && t.contains("name") && t["name"].is_string()
                                       ? " ('" + t["name"].get<std::string>() + "')"
                                       : std::string());
        const auto bad = [&](const std::string& what) { throw RubricError(where + ": " + what, hint); };
        // Key `key` of object `o` (named `at`): present unless optional, and of the type wanted.
        const auto want = [&](const json& o, const char* at, const char* key, json::value_t type, bool optional) {
            if (!o.contains(key)) {
                if (!optional) bad(std::string(at) + "\"" + key + "\" is missing");
                return;
            }
            const json& v = o[key];
            const bool ok = type == json::value_t::number_float ? v.is_number() : v.type() == type;
            if (!ok)
                bad(std::string(at) + "\"" + key + "\" must be " +
                    (type == json::value_t::string   ? "a string"
                     : type == json::value_t::object ? "an object"
                                                     : "a number") +
                    ", not " + v.type_name());
        };
        if (!t.is_object()) bad(std::string("must be an object, not ") + t.type_name());
        want(t, "", "name", json::value_t::string, false);
        want(t, "", "points", json::value_t::number_float, false);
        want(t, "", "visibility", json::value_t::string, true);
        want(t, "", "run_with", json::value_t::string, true);
        want(t, "", "case", json::value_t::object, false);
        want(t, "", "compare", json::value_t::object, false);
        const json& c = t["case"];
        want(c, "case.", "kind", json::value_t::string, false);
        want(c, "case.", "params", json::value_t::object, true);
        want(c, "case.", "inputs", json::value_t::object, true);
        want(c, "case.", "cpu_seconds", json::value_t::number_float, true);
        want(c, "case.", "wall_seconds", json::value_t::number_float, true);
        const json inputs = c.value("inputs", json::object());  // value() returns a copy: keep it alive
        for (const auto& [name, from] : inputs.items()) {
            const std::string at = "case.inputs." + name + ".";
            if (!from.is_object()) bad(at.substr(0, at.size() - 1) + " must be an object");
            for (const char* key : {"from", "test", "output"}) want(from, at.c_str(), key, json::value_t::string, false);
            if (from["from"] != "reference" && from["from"] != "submission")
                bad(at + "from must be \"reference\" or \"submission\"");
        }
        const json& cmp = t["compare"];
        want(cmp, "compare.", "output", json::value_t::string, false);
        want(cmp, "compare.", "metric", json::value_t::string, false);
        want(cmp, "compare.", "groups", json::value_t::string, true);
        want(cmp, "compare.", "distinctive_input", json::value_t::object, true);
        want(cmp, "compare.", "failure_hint", json::value_t::string, true);
        want(cmp, "compare.", "hint_baseline", json::value_t::string, true);
        if (cmp.contains("distinctive_input"))
            for (const char* key : {"baseline", "input", "with"})
                want(cmp["distinctive_input"], "compare.distinctive_input.", key, json::value_t::string, false);
        if (!metrics.count(cmp["metric"].get<std::string>()))
            bad("compare.metric '" + cmp["metric"].get<std::string>() +
                "' is not one of vectors, scalars, texels, image, tangents, mesh");
        RubricTest r;
        r.spec = t;
        r.name = t["name"], r.points = t["points"], r.visibility = t.value("visibility", "visible");
        r.run_with = t.value("run_with", "submission");
        if (!(r.points >= 0)) bad("points must be 0 or more");
        if (r.run_with != "submission" && r.run_with != "reference")
            bad("run_with '" + r.run_with + "' is not one of submission, reference");
        if (!visibilities.count(r.visibility))
            bad("visibility '" + r.visibility + "' is not one of visible, hidden, after_due_date, after_published");
        if (r.name.rfind("L" + lab.id + ".T", 0) != 0) bad("the name does not start with a task ID of lab " + lab.id + " (L" + lab.id + ".T...)");
        if (!names.insert(r.name).second) bad("two tests are named '" + r.name + "'");
        tests.push_back(r);
    }
    // An input taken from another test must name one (a typo would leave every submission's
    // test "not run").
    for (const RubricTest& r : tests) {
        const json inputs = r.spec["case"].value("inputs", json::object());  // a copy: keep it alive
        for (const auto& [name, from] : inputs.items())
            if (!names.count(from["test"].get<std::string>()))
                throw RubricError(path.string() + ": test '" + r.name + "': case.inputs." + name + ".test names no test of this rubric ('" +
                                      from["test"].get<std::string>() + "')",
                                  hint);
        const json& cmp = r.spec["compare"];
        if (cmp.contains("hint_baseline") && !names.count(cmp["hint_baseline"].get<std::string>()))
            throw RubricError(path.string() + ": test '" + r.name + "': compare.hint_baseline names no test of this rubric ('" +
                                  cmp["hint_baseline"].get<std::string>() + "')",
                              hint);
        if (cmp.contains("distinctive_input") && !names.count(cmp["distinctive_input"]["baseline"].get<std::string>()))
            throw RubricError(path.string() + ": test '" + r.name + "': compare.distinctive_input.baseline names no test of this rubric ('" +
                                  cmp["distinctive_input"]["baseline"].get<std::string>() + "')",
                              hint);
    }
    return tests;
}

// The tests a student's self-check can run: public, run on the student's code, and needing no
// other test's outputs (their reference data is shipped in grader/reference).
bool self_checkable(const RubricTest& t) {
    return t.visibility == "visible" && t.run_with != "reference" && !t.spec.at("case").contains("inputs");
}

// --- staging and compiling -------------------------------------------------------------------

struct Stage {
    std::map<std::string, std::string> compile_error;  // lab folder -> message
    std::vector<std::string> ignored;
    std::size_t taken = 0;  // files taken from the submission (0: an empty submission)
};

// A submission the grader cannot read is refused as a whole: graded, its unreadable files
// would count as the stubs and the student would get a silent zero.
[[noreturn]] void unreadable(const fs::path& p, const std::string& why) {
    throw bumplab::Error(p.string() + ": cannot be read (" + why + ")",
                         "make the submission readable by the grader (chmod -R a+rX) and grade again");
}

fs::path find_labs_root(const fs::path& submission) {
    if (fs::is_directory(submission / "labs")) return submission / "labs";
    return submission;
}

// The headers a lab's compile may include, relative to source_dir: the lab's header
// (scenes/NN-topic/labNN.hpp), those of the labs it uses and the precompiled header's
// (grader/student_pch.hpp), and what they include, found as the compiler would; nothing else
// of the repository. framework/tangents.hpp and mikktspace.hpp (the reference's generators,
// which the student kit leaves out) are not among them: no lab header includes them.
std::vector<std::string> compile_headers(const Config& cfg, const LabInfo& lab) {
    const fs::path src = fs::path(cfg.source_dir);
    std::vector<fs::path> search = {src, src / "scenes", fs::path(lab.scene_dir)};
    std::vector<fs::path> todo = {fs::path(lab.scene_dir) / ("lab" + lab.id + ".hpp"), src / "grader" / "student_pch.hpp"};
    for (const auto& u : lab.uses)
        for (const auto& other : cfg.labs)
            if (other.id == u) {
                search.push_back(other.scene_dir);
                todo.push_back(fs::path(other.scene_dir) / ("lab" + other.id + ".hpp"));
            }
    std::set<std::string> seen;
    while (!todo.empty()) {
        const fs::path f = todo.back();
        todo.pop_back();
        std::error_code ec;
        const std::string rel = fs::relative(f, src, ec).generic_string();
        if (ec || rel.rfind("..", 0) == 0 || !fs::is_regular_file(f, ec) || !seen.insert(rel).second) continue;
        std::ifstream in(f);
        for (std::string line; std::getline(in, line);) {
            const auto hash = line.find_first_not_of(" \t");
            if (hash == std::string::npos || line.compare(hash, 1, "#") != 0) continue;
            const auto inc = line.find("include", hash), q1 = line.find('"', hash), q2 = line.rfind('"');
            if (inc == std::string::npos || q1 == std::string::npos || q2 <= q1) continue;
            const std::string name = line.substr(q1 + 1, q2 - q1 - 1);
            std::vector<fs::path> where = {f.parent_path()};
            where.insert(where.end(), search.begin(), search.end());
            for (const auto& d : where)
                if (fs::is_regular_file(d / name, ec)) {
                    todo.push_back(fs::weakly_canonical(d / name));
                    break;
                }
        }
    }
    std::vector<std::string> out;
    for (const auto& rel : seen)
        if (rel.rfind("framework/", 0) == 0 || rel.rfind("scenes/", 0) == 0) out.push_back(rel);
    return out;
}

Stage stage_and_compile(const Config& cfg, const std::vector<LabInfo>& labs, const fs::path& submission,
                        const fs::path& work, int jobs) {
    Stage st;
    const fs::path root = find_labs_root(submission);
    // Ignored means named by no lab's manifest (not merely outside the labs graded now).
    std::set<std::string> wanted;
    for (const auto& lab : cfg.labs)
        for (const auto& f : lab.files) wanted.insert(lab.folder + "/" + f);
    // Everything else under labs/ is listed, not used, by its path in the submission. Beside a
    // labs/ folder (a student's whole copy of the project, often) only what looks misplaced is
    // listed: a file at the top with the name of a lab's file.
    std::error_code ec;
    if (::access(root.c_str(), R_OK | X_OK) != 0) unreadable(root, std::strerror(errno));
    const bool nested = root != submission;
    const std::string prefix = nested ? "labs/" : "";
    try {
        for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
            if (!it->is_regular_file(ec) && !it->is_symlink(ec)) continue;
            const std::string rel = fs::relative(it->path(), root, ec).generic_string();
            if (!wanted.count(rel)) st.ignored.push_back(prefix + rel);
        }
        if (nested) {
            std::map<std::string, std::string> lab_file;  // file name -> its place in labs/
            for (const auto& lab : cfg.labs)
                for (const auto& f : lab.files) lab_file.emplace(fs::path(f).filename().string(), lab.folder + "/" + f);
            for (const auto& e : fs::directory_iterator(submission)) {
                const auto found = lab_file.find(e.path().filename().string());
                if (found != lab_file.end() && (e.is_regular_file(ec) || e.is_symlink(ec)))
                    st.ignored.push_back(found->first + " (beside labs/: only labs/" + found->second + " is graded)");
            }
        }
    } catch (const fs::filesystem_error& e) {
        unreadable(e.path1().empty() ? root : e.path1(), e.code().message());
    }
    std::sort(st.ignored.begin(), st.ignored.end());

    // The staged files and the compiled libraries are the grader's: the probes get theirs in
    // their views (hard links), and no student uid of the fallback reads these folders.
    for (const char* d : {"lib", "labs"}) {
        fs::create_directories(work / d);
        chmod((work / d).c_str(), 0700);
    }
    for (const auto& lab : labs) {
        const fs::path dst = work / "labs" / lab.folder;
        fs::create_directories(dst);
        for (const auto& f : lab.files) {
            const fs::path src = root / lab.folder / f;
            const auto status = fs::symlink_status(src, ec);
            if (ec && ec != std::errc::no_such_file_or_directory) unreadable(src, ec.message());
            const bool usable = fs::is_regular_file(status) && fs::file_size(src, ec) <= (1u << 20);
            if (usable && !std::ifstream(src, std::ios::binary)) unreadable(src, std::strerror(errno));
            st.taken += usable;
            // A missing (or unusable) file counts as the shipped stub.
            fs::copy_file(usable ? src : fs::path(cfg.source_dir) / "labs" / lab.folder / f, dst / f,
                          fs::copy_options::overwrite_existing);
        }
    }
    grader::Limits compile_limits;
    compile_limits.cpu_seconds = 60;
    compile_limits.wall_seconds = 120;
    compile_limits.address_space_bytes = 4LL << 30;
    std::mutex mutex;
    auto compile = [&](const LabInfo& lab) {
        // The compile's sandbox (grader/view.hpp): a view holding the lab's staged .cpp files,
        // the headers a lab may include (compile_headers), the precompiled header and the
        // core library, each under /bumplab; it writes only its build folder. Not solutions/,
        // the rubrics, the output, the build, nor any source file of the framework or the
        // scenes (the framework's tangents.cpp would be lab 05's answer).
        grader::View view(scratch.next_view("compile-" + lab.id));
        const fs::path src(cfg.source_dir);
        auto in_src = [&](const fs::path& p) {
            return view.at("src/" + fs::relative(p, src).generic_string());
        };
        for (const auto& h : compile_headers(cfg, lab)) view.file("src/" + h, src / h);
        // A compiler outside /usr (a course's wrapper) is given to the compile as one file.
        const std::string cxx = cfg.cxx.rfind("/usr/", 0) == 0
                                    ? cfg.cxx
                                    : view.file("bin/" + fs::path(cfg.cxx).filename().string(), cfg.cxx);
        std::vector<std::string> cmd = {cxx, "-std=c++17", "-O1", "-fPIC", "-shared", "-fdiagnostics-color=never"};
        // The precompiled common headers (grader/student_pch.hpp); -Winvalid-pch says so if
        // GCC cannot use them, and the compile goes on without.
        if (!cfg.pch.empty()) {
            view.file("pch/student_pch.hpp.gch", cfg.pch + ".gch");
            cmd.insert(cmd.end(), {"-Winvalid-pch", "-include", view.file("pch/student_pch.hpp", cfg.pch)});
        }
        cmd.push_back("-I" + in_src(lab.scene_dir));
        for (const auto& inc : cfg.include_dirs) cmd.push_back("-I" + in_src(inc));
        for (const auto& u : lab.uses)
            for (const auto& other : cfg.labs)
                if (other.id == u) cmd.push_back("-I" + in_src(other.scene_dir));
        for (const auto& f : lab.files)
            if (f.size() > 4 && f.substr(f.size() - 4) == ".cpp") {
                // Compiled from the view's root, so messages name labs/NN-topic/file.cpp:LINE:COL
                // as the student knows it.
                const std::string place = "labs/" + lab.folder + "/" + f;
                view.file(place, work / place);
                cmd.push_back(place);
            }
        cmd.push_back(view.file("lib/libbumplab_core.a", cfg.core_lib));
        // The library is built in a folder of this lab's own (the only one the compile may
        // write) and moved into lib/ afterwards.
        const fs::path build_dir = work / ("build-" + lab.id), library = "liblab" + lab.id + "_code.so";
        cmd.push_back("-o");
        cmd.push_back(view.writable("build", build_dir) + "/" + library.string());
        const grader::RunResult r = grader::run(cmd, view.at(""), private_tmp(view), compile_limits, view.jail(true));
        std::error_code ec;
        if (r.verdict == grader::Verdict::ok) fs::rename(build_dir / library, work / "lib" / library, ec);
        if (r.verdict != grader::Verdict::ok) {
            const std::string msg = r.output;
            const std::string text = r.verdict == grader::Verdict::failed_exit
                                               ? msg
                                               : "the compiler " + grader::describe(r, compile_limits) + "\n" + msg;
            std::lock_guard<std::mutex> lock(mutex);
            st.compile_error[lab.folder] = text;
        }
    };
    // Labs compile independently (a lab's library finds the labs it uses when it is loaded).
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t k; (k = next++) < labs.size();) compile(labs[k]);
    };
    std::vector<std::thread> pool;
    for (int j = 1; j < std::min<int>(jobs, int(labs.size())); ++j) pool.emplace_back(worker);
    worker();
    for (auto& th : pool) th.join();
    return st;
}

// --- running probes --------------------------------------------------------------------------

struct ProbeRun {
    bool ok = false;
    std::string verdict, log;
    grader::ProbeOutputs outputs;
    fs::path dir;
};

// Where one grading's time went, written to OUT/timings.json (docs/performance.md): seconds
// per stage, and how the probes ran.
struct Timings {
    std::mutex mutex;
    std::map<std::string, double> seconds;  // "unpack", "compile", "lab 01", "report", ...
    int batches = 0, cases_in_batches = 0, cases_alone = 0;
    void add(const std::string& stage, double s) {
        std::lock_guard<std::mutex> lock(mutex);
        seconds[stage] += s;
    }
} timings;

double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// One probe run: a test case of a lab, for a tree (its lab folder and libraries), into `dir`.
struct ProbeJob {
    const LabInfo* lab = nullptr;
    json case_spec;
    std::string lab_dir;
    std::vector<std::string> lib_dirs;
    std::map<std::string, std::string> inputs;
    fs::path dir;
    std::vector<std::string> extra_env;
    bool untrusted = false;  // the submission's code runs in it (not the reference's)
};

grader::Limits probe_limits(const ProbeJob& job) {
    grader::Limits lim;
    lim.cpu_seconds = job.case_spec.value("cpu_seconds", 10.0);
    lim.wall_seconds = job.case_spec.value("wall_seconds", 20.0);
    grader::apply_limit_overrides(lim);  // BUMPLAB_PROBE_LIMITS, for the hostile corpus only
    return lim;
}

// A scene folder's run-time files (shaders, textures), relative to it: not its sources.
std::vector<std::string> scene_files(const fs::path& dir) {
    static const std::set<std::string> sources = {".cpp", ".hpp", ".h", ".txt", ".cmake", ".py", ".md"};
    std::vector<std::string> out;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
        if (it->is_regular_file(ec) && !sources.count(it->path().extension().string()))
            out.push_back(fs::relative(it->path(), dir).generic_string());
    std::sort(out.begin(), out.end());
    return out;
}

// One probe process (a case, or a batch of one tree's cases) staged in a view of its own
// (grader/view.hpp): what it sees, and how it is started.
struct ProbeStage {
    std::unique_ptr<grader::View> view;
    std::string probe;             // the probe executable, as the child knows it
    std::vector<std::string> env;  // its environment (grader::child_environment adds the rest)
    std::vector<std::string> dirs; // each job's run folder, as the child knows it
    bool untrusted = false;
};

// The sandbox of a probe (docs/grader.md, "The sandbox"): /bumplab/probe and, in
// /bumplab/lib, the probe's library and the lab's code (for each lab it loads, from the first
// of the job's library folders that has it: the submission's, then the stubs'); its scenes'
// run-time files in /bumplab/scenes/NN-topic; the lab folder's files in /bumplab/lab; job
// K's input files in /bumplab/in/K and its run folder, the only one it writes, at
// /bumplab/run/K. Nothing else of the build, the repository or the output.
ProbeStage stage_probe(const Config& cfg, const std::vector<ProbeJob>& jobs) {
    const ProbeJob& first = jobs.front();
    const LabInfo& lab = *first.lab;
    ProbeStage st;
    st.view = std::make_unique<grader::View>(scratch.next_view("probe-" + lab.id));
    grader::View& v = *st.view;
    st.probe = v.file("probe", lab.probe);
    v.file("lib/liblab" + lab.id + "_probe.so", lab.probe_lib);
    std::vector<const LabInfo*> loaded = {&lab};
    for (const auto& u : lab.uses)
        for (const auto& other : cfg.labs)
            if (other.id == u) loaded.push_back(&other);
    for (const LabInfo* l : loaded) {
        const std::string name = "liblab" + l->id + "_code.so";
        for (const auto& d : first.lib_dirs)
            if (fs::is_regular_file(fs::path(d) / name)) {
                v.file("lib/" + name, fs::path(d) / name);
                break;
            }
        for (const auto& f : scene_files(l->scene_dir)) v.file("scenes/" + l->folder + "/" + f, fs::path(l->scene_dir) / f);
    }
    const fs::path common = fs::path(lab.scene_dir).parent_path() / "common";
    for (const auto& f : scene_files(common)) v.file("scenes/common/" + f, common / f);
    for (const auto& f : lab.files)
        if (fs::is_regular_file(fs::path(first.lab_dir) / f)) v.file("lab/" + f, fs::path(first.lab_dir) / f);
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        const ProbeJob& job = jobs[k];
        fs::remove_all(job.dir);
        const std::string run = v.writable("run/" + std::to_string(k), job.dir);
        // The folders above a run folder: passable, not listable, by a fallback student uid.
        chmod(job.dir.parent_path().c_str(), 0711), chmod(job.dir.parent_path().parent_path().c_str(), 0711);
        fs::create_directories(job.dir / "out");
        json inputs = json::object();
        for (const auto& [name, file] : job.inputs)
            inputs[name] = v.file("in/" + std::to_string(k) + "/" + name + fs::path(file).extension().string(), file);
        const json c = {{"kind", job.case_spec.at("kind")}, {"params", job.case_spec.value("params", json::object())},
                        {"lab_dir", v.at("lab")}, {"inputs", inputs}};
        write_text(job.dir / "case.json", c.dump());
        st.dirs.push_back(run);
        st.untrusted = st.untrusted || job.untrusted;
    }
    // No shader cache: Mesa would keep one in $HOME/.cache, and a cache that one run writes
    // and another reads is a way for student code to change the reference's pictures.
    st.env = {"LD_LIBRARY_PATH=" + v.at("lib"), "BUMPLAB_SCENES=" + v.at("scenes"), "LD_BIND_NOW=1", "LP_NUM_THREADS=1",
              "MESA_SHADER_CACHE_DISABLE=true"};
    for (const auto& e : private_tmp(v)) st.env.push_back(e);
    st.env.insert(st.env.end(), first.extra_env.begin(), first.extra_env.end());  // later entries win
    return st;
}

// "your code tried to run a program (execve): not allowed while grading", from the line
// the probe's system call filter writes (grader/probe_launcher.cpp); "" when there is none.
std::string blocked_call_verdict(const std::string& log) {
    const std::string marker = "bumplab-blocked: ";
    const auto at = log.find(marker);
    if (at == std::string::npos) return "";
    std::string call = log.substr(at + marker.size(), log.find('\n', at) - at - marker.size());
    call.erase(std::remove_if(call.begin(), call.end(), [](char c) { return !std::isalnum((unsigned char)c) && c != '_' && c != ' ' && c != '(' && c != ')'; }),
               call.end());
    call = call.substr(0, 40);
    std::string what = "made a system call";
    if (call == "execve" || call == "execveat") what = "tried to run a program";
    else if (call == "fork" || call == "vfork") what = "tried to start a process";
    else if (call == "ptrace" || call.rfind("process_vm", 0) == 0) what = "tried to look into another process";
    else if (call == "socket") what = "tried to open a network connection";
    else if (call == "mount" || call == "umount2" || call == "unshare" || call == "setns" || call == "pivot_root" ||
             call == "chroot" || call.rfind("clone", 0) == 0)
        what = "tried to change what it can see (namespaces, mounts)";
    return "your code " + what + " (" + call + "): not allowed while grading";
}

// How the probe ended, in the feedback's words, and its outputs read back as untrusted data.
ProbeRun finish_probe(const ProbeJob& job, const grader::RunResult& r, const grader::Limits& lim) {
    ProbeRun pr;
    pr.dir = job.dir;
    pr.log = r.output;
    // A call the filter blocked is named as such, whatever the process did next.
    if (const std::string blocked = blocked_call_verdict(r.output); !blocked.empty()) {
        pr.verdict = blocked;
        return pr;
    }
    // Killed by SIGSYS without the line: the filter's signal arrived while signals were
    // blocked (posix_spawn, behind system() and popen(), blocks them all), so the kernel
    // ended the process. Nothing else sends SIGSYS.
    if (r.verdict == grader::Verdict::crashed && r.signal == SIGSYS) {
        pr.verdict = "your code made a system call that is not allowed while grading (SIGSYS): starting a process "
                     "or a program (system(), popen(), fork()), a network socket, ptrace, namespaces";
        return pr;
    }
    if (r.verdict != grader::Verdict::ok) {
        pr.verdict = grader::describe(r, lim);
        if (r.verdict == grader::Verdict::failed_exit && r.exit_code == 3)
            pr.verdict = r.output.find("shader compile error") != std::string::npos
                             ? "compile error: a shader does not compile"
                             : "your code threw an error";
        if (r.output.find("symbol lookup error") != std::string::npos ||
            r.output.find("undefined symbol") != std::string::npos)
            pr.verdict = "link error: a function the lab needs is missing";
        // Not the student's doing: the probe itself could not be started (a broken build, a
        // sandbox that failed). Named so, and counted, so that a batch grades this one again.
        if (r.verdict == grader::Verdict::could_not_start) pr.verdict = "grader error: the probe " + pr.verdict;
        return pr;
    }
    pr.outputs = grader::read_outputs((job.dir / "out").string());
    if (!pr.outputs.error.empty()) {
        pr.verdict = "bad output: " + pr.outputs.error;
        return pr;
    }
    pr.ok = true;
    return pr;
}

// BUMPLAB_PROBE_BATCH=0: every case in a probe process of its own, as before batches
// (the baseline of ./bumplab bench; the verdicts are the same).
bool probe_batches_enabled() {
    const char* v = std::getenv("BUMPLAB_PROBE_BATCH");
    return !(v && std::string(v) == "0");
}

// Probe runs done ahead, in batches (run_batch), by their folder; a run found here is
// not run again.
using Prefetched = std::map<std::string, grader::RunResult>;

ProbeRun run_probe(const Config& cfg, const ProbeJob& job, const Prefetched* done = nullptr) {
    const grader::Limits lim = probe_limits(job);
    if (done) {
        const auto it = done->find(job.dir.string());
        if (it != done->end()) return finish_probe(job, it->second, lim);
    }
    const ProbeStage st = stage_probe(cfg, {job});
    const grader::RunResult r = grader::run({st.probe, "--case", "case.json", "--out", "out"}, st.dirs[0], st.env, lim,
                                            st.view->jail(st.untrusted));
    {
        std::lock_guard<std::mutex> lock(timings.mutex);
        timings.cases_alone += 1;
    }
    return finish_probe(job, r, lim);
}

ProbeRun run_probe(const Config& cfg, const LabInfo& lab, const json& case_spec, const std::string& lab_dir,
                   const std::vector<std::string>& lib_dirs, const std::map<std::string, std::string>& inputs,
                   const fs::path& dir, const std::vector<std::string>& extra_env = {}) {
    return run_probe(cfg, ProbeJob{&lab, case_spec, lab_dir, lib_dirs, inputs, dir, extra_env});
}

// Runs `jobs` (one lab, one tree: the same probe, libraries and environment) in one probe
// process, each case in a child of its own (probe_main.cpp, --batch): the libraries load
// once instead of once per case, which is most of a probe's start-up. Each case keeps its
// own CPU, memory and wall-clock limits and its own folder, log and verdict; the batch as a
// whole runs in one jail that sees what all its cases see and writes only their folders.
// A case the batch did not finish (the probe process died, or stopped making progress) is
// not in the result: the caller runs it on its own, as before.
void run_batch(const Config& cfg, const std::vector<ProbeJob>& jobs, Prefetched& done,
               std::mutex& mutex) {
    if (jobs.empty()) return;
    grader::Limits batch_lim;
    batch_lim.wall_seconds = 5, batch_lim.cpu_seconds = 1, batch_lim.idle_seconds = 0;
    json cases = json::array();
    const ProbeStage st = stage_probe(cfg, jobs);
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        const grader::Limits lim = probe_limits(jobs[k]);
        cases.push_back({{"dir", st.dirs[k]}, {"cpu_seconds", lim.cpu_seconds},
                         {"wall_seconds", lim.wall_seconds}, {"memory_bytes", double(lim.address_space_bytes)}});
        batch_lim.wall_seconds += lim.wall_seconds;
        batch_lim.cpu_seconds = std::max(batch_lim.cpu_seconds, lim.cpu_seconds);
        batch_lim.address_space_bytes = std::max(batch_lim.address_space_bytes, lim.address_space_bytes);
        batch_lim.idle_seconds = std::max(batch_lim.idle_seconds, lim.wall_seconds + 5);
    }
    const std::string batch = st.view->text("batch.json", json{{"cases", cases}}.dump());
    auto finished = [&] {
        long n = 0;
        std::error_code ec;
        for (const ProbeJob& job : jobs) n += fs::exists(job.dir / "status.json", ec) ? 1 : 0;
        return n;
    };
    grader::run({st.probe, "--batch", batch}, st.dirs[0], st.env, batch_lim, st.view->jail(st.untrusted), finished);
    {
        std::lock_guard<std::mutex> lock(timings.mutex);
        timings.batches += 1;
        timings.cases_in_batches += int(jobs.size());
    }
    for (const ProbeJob& job : jobs) {
        // status.json and log.txt come from the probe process, which ran the lab's code:
        // untrusted, and read as such (a file that does not parse is a case not run).
        // Links are not followed: the grader, outside the jail, would read their target.
        if (fs::is_symlink(job.dir / "status.json")) continue;
        std::ifstream in(job.dir / "status.json");
        if (!in) continue;
        const json st = json::parse(in, nullptr, false);
        if (st.is_discarded() || !st.is_object()) continue;
        const int exit_code = st.value("exit_code", -1), signal = st.value("signal", 0);
        if (exit_code == 126 || (exit_code < 0 && signal == 0)) continue;  // the child could not set up
        const grader::Limits lim = probe_limits(job);
        grader::RunResult r;
        r.wall_seconds = st.value("wall_seconds", 0.0);
        const int log = open((job.dir / "log.txt").c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
        if (log >= 0) r.output = grader::read_head_tail(log, lim.output_keep_bytes), close(log);
        grader::classify(r, exit_code, signal, st.value("wall_timeout", false), lim);
        std::lock_guard<std::mutex> lock(mutex);
        done[job.dir.string()] = r;
    }
}

std::string renderer_identity(const Config& cfg) {
    static std::string id;
    if (!id.empty()) return id;
    const fs::path tmp = fs::temp_directory_path() / ("bumplab-grader-info-" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    grader::Limits lim;
    const grader::RunResult r = grader::run({cfg.build_dir + "/bin/lab01", "--info"}, tmp.string(), {}, lim);
    fs::remove_all(tmp);
    id = r.output;
    return id;
}

// What else makes a lab's reference outputs, besides the solution's files: the probe (the
// framework and the scene's code are linked into it), the solution libraries it loads (its
// lab's and those of the labs it uses) and the files its scenes read at run time (shaders,
// textures), as a hash. A course that edits a scene or the framework gets new references, not
// a cache entry that the students' renders, made by the new probe, no longer match.
std::string build_identity(const Config& cfg, const LabInfo& lab) {
    static std::mutex mutex;
    static std::map<std::string, std::string> known;
    std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = known.find(lab.folder); it != known.end()) return it->second;
    std::uint64_t h = fnv(read_file(lab.probe_lib), fnv(read_file(lab.probe)));
    std::set<fs::path> scene_dirs{fs::path(lab.scene_dir), fs::path(lab.scene_dir).parent_path() / "common"};
    std::vector<std::string> ids{lab.id};
    for (const auto& used : lab.uses)
        for (const auto& other : cfg.labs)
            if (other.id == used) ids.push_back(other.id), scene_dirs.insert(other.scene_dir);
    for (const auto& id : ids) h = fnv(read_file(fs::path(cfg.solution_lib_dir) / ("liblab" + id + "_code.so")), h);
    for (const auto& dir : scene_dirs) {
        std::error_code ec;
        std::vector<fs::path> files;
        for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
             it.increment(ec))
            if (it->is_regular_file(ec)) files.push_back(it->path());
        std::sort(files.begin(), files.end());
        for (const auto& f : files) h = fnv(f.filename().string() + read_file(f), h);
    }
    return known[lab.folder] = hex(h);
}

// The reference outputs of one test: from the shipped data (check), or computed from
// solutions/ and cached by a hash of the solution files, the probe and its scenes' files, the
// case and the renderer.
struct Reference {
    const Config& cfg;
    fs::path shipped;  // non-empty: use grader/reference data only
    fs::path cache;

    // The cache entry of a test's reference run (its key: the renderer, the probe and what it
    // loads and reads (build_identity), the case, the solution's files and the inputs' bytes).
    fs::path dir_for(const LabInfo& lab, const RubricTest& t, const std::map<std::string, std::string>& inputs) const {
        std::string key = renderer_identity(cfg) + build_identity(cfg, lab) + t.spec.at("case").dump();
        for (const auto& f : lab.files) key += read_file(fs::path(cfg.source_dir) / "solutions" / lab.folder / f);
        for (const auto& [k, v] : inputs) key += k + read_file(v);
        return cache / lab.folder / (slug(t.name) + "-" + hex(fnv(key)));
    }

    // Whether get() would run the reference's probe (no usable cache entry).
    bool needs_run(const LabInfo& lab, const RubricTest& t, const std::map<std::string, std::string>& inputs) const {
        return shipped.empty() && !fs::exists(dir_for(lab, t, inputs) / "out" / "manifest.json");
    }

    // The run get() makes when the cache has no entry: in a private folder, renamed into place.
    ProbeJob job(const LabInfo& lab, const RubricTest& t, const std::map<std::string, std::string>& inputs) const {
        const fs::path tmp = dir_for(lab, t, inputs).string() + ".tmp." + std::to_string(::getpid());
        return ProbeJob{&lab, t.spec.at("case"), cfg.source_dir + "/solutions/" + lab.folder, {cfg.solution_lib_dir}, inputs, tmp, {}};
    }

    ProbeRun get(const LabInfo& lab, const RubricTest& t, const std::map<std::string, std::string>& inputs,
                 const Prefetched* done = nullptr) {
        if (!shipped.empty()) {
            ProbeRun pr;
            pr.dir = shipped / lab.folder / slug(t.name);
            pr.outputs = grader::read_outputs((pr.dir / "out").string());
            pr.ok = pr.outputs.error.empty();
            pr.verdict = pr.ok ? "" : "the shipped reference data is missing or broken: " + pr.outputs.error +
                                           " (regenerate it with ./bumplab reference)";
            return pr;
        }
        const fs::path dir = dir_for(lab, t, inputs);
        if (fs::exists(dir / "out" / "manifest.json")) {
            ProbeRun pr;
            pr.dir = dir;
            pr.outputs = grader::read_outputs((dir / "out").string());
            pr.ok = pr.outputs.error.empty();
            if (pr.ok) return pr;
        }
        // Computed in a private folder and renamed into place, so graders running side by side
        // (a batch, ctest -j) never see half an entry.
        ProbeRun pr = run_probe(cfg, job(lab, t, inputs), done);
        const fs::path tmp = pr.dir;
        if (!pr.ok) {
            pr.verdict = "the reference itself failed (" + pr.verdict + "): " + pr.log;
            fs::remove_all(tmp);
            return pr;
        }
        std::error_code ec;
        fs::rename(tmp, dir, ec);
        if (ec) fs::remove_all(tmp);  // another grader was first: its entry is the same
        pr.dir = dir;
        pr.outputs = grader::read_outputs((dir / "out").string());
        pr.ok = pr.outputs.error.empty();
        return pr;
    }
};

// --- grading ---------------------------------------------------------------------------------

struct Options {
    std::string config, submission, out;
    std::set<std::string> labs;  // empty: all
    bool public_only = false;
    int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
    std::string shipped_reference;
};

bool selected(const Options& o, const LabInfo& lab) {
    return o.labs.empty() || o.labs.count(lab.id) || o.labs.count(lab.folder);
}

grader::Report grade(const Config& cfg, const Options& opt) {
    const auto start = std::chrono::steady_clock::now();
    grader::Report report;
    report.title = opt.public_only ? std::string("bumplab self-check (public tests)")
                                   : "bumplab: " + fs::path(opt.submission).filename().string();
    const fs::path out = fs::absolute(opt.out);
    const fs::path work = scratch.root;  // the grading's own scratch folder (main() makes it)
    fs::create_directories(out / "images");
    std::vector<LabInfo> labs;
    for (const auto& lab : cfg.labs)
        if (selected(opt, lab)) labs.push_back(lab);
    const Stage st = stage_and_compile(cfg, labs, fs::absolute(opt.submission), work, std::max(1, opt.jobs));
    timings.add("compile", since(start));
    report.ignored_files = st.ignored;
    if (st.taken == 0 && !opt.public_only) {
        const std::string note = "The submission holds none of the files the labs ask for (labs/NN-topic/..., "
                                 "see the handouts): every lab was graded as the shipped stubs.";
        report.notes.push_back(note);
        std::cerr << "bumplab_grader: " << fs::path(opt.submission).string() << ": " << note << "\n";
    }
    // BUMPLAB_REFERENCE_CACHE: another cache folder (./bumplab bench times a cold one).
    const char* cache_env = std::getenv("BUMPLAB_REFERENCE_CACHE");
    Reference ref{cfg, opt.shipped_reference,
                  cache_env && *cache_env ? fs::path(cache_env) : fs::path(cfg.build_dir) / "grader" / "reference-cache"};
    if (opt.shipped_reference.empty()) renderer_identity(cfg);  // once, before the threads start
    report.notes.push_back(grader::sandbox_note());  // which sandbox: bubblewrap, or limits only
    // An instructor grading others' code is told on the terminal, not only in the report (a
    // student's self-check runs the student's own code).
    if (!opt.public_only && !grader::jail_works())
        std::cerr << "bumplab_grader: warning: " << grader::sandbox_note()
                  << " Grade untrusted submissions where bubblewrap works (docs/grader.md, \"The sandbox\").\n";

    std::mutex mutex;  // guards the maps of finished runs below
    // Labs are graded side by side (up to `jobs` at once, each with its share of the jobs):
    // a lab's later waves often hold a case or two, and another lab's cases fill the gap.
    // The compiles are all done, so a lab that uses another's library finds it.
    const int lab_threads = std::max(1, std::min<int>(std::max(1, opt.jobs), int(labs.size())));
    const int jobs = std::max(1, std::max(1, opt.jobs) / lab_threads);
    std::vector<std::vector<grader::TestResult>> lab_results(labs.size());
    auto grade_lab = [&](std::size_t lab_index) {
        const LabInfo& lab = labs[lab_index];
        const auto lab_start = std::chrono::steady_clock::now();
        std::vector<RubricTest> tests;
        for (const RubricTest& t : load_rubric(cfg, lab))
            if (!opt.public_only || self_checkable(t)) tests.push_back(t);
        std::map<std::string, ProbeRun> student_runs, reference_runs;  // by test name
        auto publish = [&](std::map<std::string, ProbeRun>& runs, const std::string& name, const ProbeRun& run) {
            std::lock_guard<std::mutex> lock(mutex);
            runs[name] = run;
        };
        const std::vector<std::string> student_libs = {(work / "lib").string(), cfg.student_lib_dir};
        // Inputs: another test's output from the reference or from this submission (runs of
        // earlier waves, read under the lock); `missing` says what is not there.
        auto gather = [&](const RubricTest& t, std::string& missing) {
            std::map<std::string, std::string> inputs;
            const json wanted_inputs = t.spec.at("case").value("inputs", json::object());
            std::lock_guard<std::mutex> lock(mutex);
            for (const auto& [name, from] : wanted_inputs.items()) {
                const std::string test = from.at("test"), output = from.at("output");
                auto& runs = from.at("from") == "reference" ? reference_runs : student_runs;
                auto it = runs.find(test);
                if (it == runs.end() || !it->second.ok || !it->second.outputs.items.count(output)) {
                    missing = "it needs the output '" + output + "' of \"" + test + "\", which is missing";
                    break;
                }
                const std::string type = it->second.outputs.items.at(output).type;
                inputs[name] = (it->second.dir / "out" / (output + "." + type)).string();
            }
            return inputs;
        };
        // The run that is judged: the submission's code, or for a test run "with the
        // reference", the reference's code on the submission's data.
        auto student_job = [&](const RubricTest& t, const std::map<std::string, std::string>& inputs) {
            const fs::path dir = work / "runs" / lab.folder / slug(t.name);
            if (t.run_with == "reference")
                return ProbeJob{&lab, t.spec.at("case"), cfg.source_dir + "/solutions/" + lab.folder, {cfg.solution_lib_dir}, inputs, dir, {}};
            return ProbeJob{&lab, t.spec.at("case"), (work / "labs" / lab.folder).string(), student_libs, inputs, dir, {}, true};
        };
        Prefetched done;  // this wave's runs, made ahead in batches
        // A test with a distinctive input (compare.distinctive_input: {"baseline": TEST,
        // "input": "u_normalize_cube", "with": "a 2x2 cube map"}) renders what the baseline
        // test renders, but with an input under which the reference's picture changes. If the
        // submission's picture did not change while the reference's did, the shader ignores
        // that input: the diagnostic names it. "" when that is not what happened.
        // Whether the submission passed test `name` (by its outputs, judged again; "" counts
        // as passed).
        auto baseline_passed = [&](const std::string& name) {
            if (name.empty()) return true;
            const auto t = std::find_if(tests.begin(), tests.end(), [&](const RubricTest& x) { return x.name == name; });
            if (t == tests.end()) return false;
            ProbeRun mine, theirs;
            {
                std::lock_guard<std::mutex> lock(mutex);
                const auto s = student_runs.find(name), r = reference_runs.find(name);
                if (s == student_runs.end() || r == reference_runs.end()) return false;
                mine = s->second, theirs = r->second;
            }
            const json& cmp = t->spec.at("compare");
            const std::string output = cmp.at("output");
            if (!mine.ok || !theirs.ok || !mine.outputs.items.count(output) || !theirs.outputs.items.count(output)) return false;
            return grader::compare(cmp, mine.outputs.items.at(output), theirs.outputs.items.at(output), nullptr, {}).passed;
        };
        auto ignored_input = [&](const json& cmp, const grader::Output& mine, const grader::Output& theirs) -> std::string {
            const json& d = cmp.at("distinctive_input");
            const std::string baseline = d.at("baseline");
            ProbeRun my_base, their_base;
            {
                std::lock_guard<std::mutex> lock(mutex);
                const auto s = student_runs.find(baseline), r = reference_runs.find(baseline);
                if (s == student_runs.end() || r == reference_runs.end()) return "";
                my_base = s->second, their_base = r->second;
            }
            const std::string output = cmp.at("output");
            if (!my_base.ok || !their_base.ok || !my_base.outputs.items.count(output) || !their_base.outputs.items.count(output))
                return "";
            const bool mine_same = grader::compare(cmp, mine, my_base.outputs.items.at(output), nullptr, {}).passed;
            const bool theirs_same = grader::compare(cmp, theirs, their_base.outputs.items.at(output), nullptr, {}).passed;
            if (!mine_same || theirs_same) return "";
            const std::string with = d.at("with"), input = d.at("input");
            return "with " + with + " the reference's picture changes and yours does not: your shader does not use " +
                   input + " (compare with \"" + baseline + "\")";
        };
        auto grade_test = [&](const RubricTest& t) -> grader::TestResult {
            grader::TestResult r;
            r.name = t.name, r.lab = lab.folder, r.max_score = t.points, r.visibility = t.visibility;
            const bool by_reference = t.run_with == "reference";
            if (st.compile_error.count(lab.folder) && !by_reference) {
                r.verdict = "compile error";
                r.log = grader::head_tail(st.compile_error.at(lab.folder), 6000);
                r.diagnostics.push_back("your code for this lab does not compile; fix the first error shown");
                return r;
            }
            std::string missing;
            const std::map<std::string, std::string> inputs = gather(t, missing);
            if (!missing.empty() && !by_reference) {
                r.verdict = "not run";
                r.diagnostics.push_back(missing);
                return r;
            }
            ProbeRun reference = ref.get(lab, t, by_reference ? std::map<std::string, std::string>{} : inputs, &done);
            publish(reference_runs, t.name, reference);
            if (!reference.ok) {
                r.verdict = "grader error";
                r.log = reference.verdict;
                return r;
            }
            ProbeRun student;
            if (by_reference) {
                // The reference's code on the submission's data: that data alone is judged.
                if (!missing.empty()) {
                    r.verdict = "not run";
                    r.diagnostics.push_back(missing);
                    return r;
                }
            }
            student = run_probe(cfg, student_job(t, inputs), &done);
            publish(student_runs, t.name, student);
            if (!student.ok) {
                r.verdict = student.verdict;
                r.log = grader::head_tail(student.log, 4000);
                return r;
            }
            const json& cmp = t.spec.at("compare");
            const std::string output = cmp.at("output");
            const auto s_it = student.outputs.items.find(output);
            const auto r_it = reference.outputs.items.find(output);
            if (r_it == reference.outputs.items.end()) {
                r.verdict = "grader error";
                r.log = "the reference wrote no output '" + output + "'";
                return r;
            }
            if (s_it == student.outputs.items.end()) {
                r.verdict = "bad output: no '" + output + "' was written";
                return r;
            }
            const grader::Output* groups = nullptr;
            if (cmp.contains("groups") && reference.outputs.items.count(cmp.at("groups")))
                groups = &reference.outputs.items.at(cmp.at("groups"));
            const grader::Comparison c = grader::compare(cmp, s_it->second, r_it->second, groups,
                                                         {&student.outputs.items, &reference.outputs.items});
            r.metrics = c.metrics;
            r.diagnostics = c.diagnostics;
            r.passed = c.passed;
            // Partial credit by the fraction within tolerance, for numeric outputs only, and
            // never for output the stubs give (all zero, all black): that is work not done.
            bool stub_like = false;
            for (const auto& d : c.diagnostics) stub_like = stub_like || d.find("the stub is still in place") != std::string::npos;
            const bool partial = cmp.value("partial_credit", true) && cmp.at("metric") != "image" && !stub_like;
            r.score = c.passed ? t.points : partial ? std::floor(t.points * c.fraction * 100) / 100 : 0.0;
            r.verdict = c.passed ? "passed" : "failed";
            if (s_it->second.type == "png") {
                r.renderer_student = student.outputs.renderer;
                r.renderer_reference = reference.outputs.renderer;
                const std::string base = "images/" + slug(lab.folder) + "--" + slug(t.name);
                bumplab::write_png((out / (base + "-yours.png")).string(), s_it->second.image);
                bumplab::write_png((out / (base + "-reference.png")).string(), r_it->second.image);
                r.image_student = base + "-yours.png";
                r.image_reference = base + "-reference.png";
                if (!c.diff.empty()) {
                    bumplab::write_png((out / (base + "-diff.png")).string(), c.diff);
                    r.image_diff = base + "-diff.png";
                }
            }
            return r;
        };
        // Tests run in waves: a test that takes another test's outputs runs in a later wave
        // than that test; within a wave, `jobs` probes run side by side.
        std::vector<int> wave(tests.size(), 0);
        for (bool changed = true; changed;) {
            changed = false;
            for (std::size_t i = 0; i < tests.size(); ++i) {
                std::vector<std::string> after;  // the tests whose outputs this one reads
                const json inputs = tests[i].spec.at("case").value("inputs", json::object());  // kept alive
                for (const auto& [name, from] : inputs.items()) after.push_back(from.value("test", ""));
                for (const auto& name : after)
                    for (std::size_t k = 0; k < tests.size(); ++k)
                        if (tests[k].name == name && wave[i] <= wave[k] && wave[k] < int(tests.size())) {
                            wave[i] = wave[k] + 1;
                            changed = true;
                        }
            }
        }
        std::vector<grader::TestResult> results(tests.size());
        const int last_wave = tests.empty() ? -1 : *std::max_element(wave.begin(), wave.end());
        for (int w = 0; w <= last_wave; ++w) {
            std::vector<std::size_t> todo;
            for (std::size_t i = 0; i < tests.size(); ++i)
                if (wave[i] == w) todo.push_back(i);
            // The wave's probe runs, made ahead: the references the cache lacks, then the
            // submission's runs, each tree's cases in `jobs` batches side by side.
            std::vector<std::vector<ProbeJob>> batches;
            if (probe_batches_enabled()) {
                std::vector<ProbeJob> reference_jobs, student_jobs, by_reference_jobs;
                for (std::size_t i : todo) {
                    const RubricTest& t = tests[i];
                    const bool by_reference = t.run_with == "reference";
                    std::string missing;
                    const auto inputs = gather(t, missing);
                    if (!missing.empty()) continue;
                    const auto ref_inputs = by_reference ? std::map<std::string, std::string>{} : inputs;
                    if (ref.needs_run(lab, t, ref_inputs)) reference_jobs.push_back(ref.job(lab, t, ref_inputs));
                    if (st.compile_error.count(lab.folder) && !by_reference) continue;
                    (by_reference ? by_reference_jobs : student_jobs).push_back(student_job(t, inputs));
                }
                for (auto* group : {&reference_jobs, &by_reference_jobs, &student_jobs}) {
                    const std::size_t n = std::min<std::size_t>(std::size_t(jobs), group->size());
                    for (std::size_t b = 0; b < n; ++b) {
                        batches.emplace_back();
                        for (std::size_t k = b; k < group->size(); k += n) batches.back().push_back((*group)[k]);
                    }
                }
            }
            {
                std::atomic<std::size_t> next_batch{0};
                auto batch_worker = [&] {
                    for (std::size_t k; (k = next_batch++) < batches.size();) {
                        run_batch(cfg, batches[k], done, mutex);
                    }
                };
                std::vector<std::thread> pool;
                for (int j = 1; j < std::min<int>(jobs, int(batches.size())); ++j) pool.emplace_back(batch_worker);
                batch_worker();
                for (auto& th : pool) th.join();
            }
            std::atomic<std::size_t> next{0};
            auto worker = [&] {
                for (std::size_t k; (k = next++) < todo.size();) {
                    const RubricTest& t = tests[todo[k]];
                    try {
                        results[todo[k]] = grade_test(t);
                    } catch (const std::exception& e) {
                        // A grader or rubric problem costs this test only, and says so.
                        grader::TestResult r;
                        r.name = t.name, r.lab = lab.folder, r.max_score = t.points, r.visibility = t.visibility;
                        r.verdict = "grader error";
                        r.log = e.what();
                        results[todo[k]] = r;
                    }
                }
            };
            std::vector<std::thread> pool;
            for (int j = 1; j < std::min<int>(jobs, int(todo.size())); ++j) pool.emplace_back(worker);
            worker();
            for (auto& th : pool) th.join();
        }
        // Diagnostics that compare a test with another (its baseline), made once every wave
        // has run, so that they add no wave: compare.distinctive_input (the input ignored) and
        // compare.failure_hint, given when compare.hint_baseline passed.
        for (std::size_t i = 0; i < tests.size(); ++i) {
            grader::TestResult& r = results[i];
            const json& cmp = tests[i].spec.at("compare");
            if (r.passed || r.verdict != "failed") continue;
            if (cmp.contains("failure_hint") && baseline_passed(cmp.value("hint_baseline", "")))
                r.diagnostics.push_back(cmp.at("failure_hint").get<std::string>());
            if (!cmp.contains("distinctive_input")) continue;
            const auto s = student_runs.find(tests[i].name), ref_run = reference_runs.find(tests[i].name);
            const std::string output = cmp.at("output");
            if (s == student_runs.end() || ref_run == reference_runs.end() || !s->second.outputs.items.count(output) ||
                !ref_run->second.outputs.items.count(output))
                continue;
            const std::string why = ignored_input(cmp, s->second.outputs.items.at(output), ref_run->second.outputs.items.at(output));
            if (!why.empty()) r.diagnostics.insert(r.diagnostics.begin(), why);
        }
        lab_results[lab_index] = std::move(results);
        timings.add("lab " + lab.id, since(lab_start));
    };
    {
        std::atomic<std::size_t> next_lab{0};
        std::exception_ptr failure;
        auto lab_worker = [&] {
            for (std::size_t k; (k = next_lab++) < labs.size();) {
                try {
                    grade_lab(k);
                } catch (...) {
                    std::lock_guard<std::mutex> lock(mutex);
                    if (!failure) failure = std::current_exception();
                }
            }
        };
        std::vector<std::thread> pool;
        for (int j = 1; j < lab_threads; ++j) pool.emplace_back(lab_worker);
        lab_worker();
        for (auto& th : pool) th.join();
        if (failure) std::rethrow_exception(failure);
    }
    for (auto& results : lab_results)
        for (auto& r : results) report.tests.push_back(std::move(r));
    report.renderers = grader::renderer_lines(report.tests);
    report.execution_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string full = disk_full(work);  // measured before main() removes the scratch folder
    if (!full.empty())
        throw bumplab::Error(full + " after grading: compiles and probes may have failed for want of space, so no verdict is given",
                             "free space there, or grade into a folder on another disk (--out), and grade again");
    return report;
}

void write_reports(const grader::Report& report, const fs::path& out) {
    // results.json last: it is what Gradescope and grade-batch read, so it exists only when
    // the report beside it was written in full.
    write_text(out / "report.html", grader::report_html(report, out.string()));
    write_text(out / "results.json", grader::results_json(report));
    std::cout << grader::summary_text(report);
    std::cout << "report: " << (out / "report.html").string() << "\n";
}

// Runs every test's reference case from solutions/ and copies the outputs into DIR (the
// shipped reference data for the students' self-check).
int make_reference(const Config& cfg, const fs::path& out_dir) {
    Reference ref{cfg, {}, fs::path(cfg.build_dir) / "grader" / "reference-cache"};
    fs::create_directories(out_dir);
    int count = 0;
    for (const auto& lab : cfg.labs) {
        fs::remove_all(out_dir / lab.folder);
        for (const auto& t : load_rubric(cfg, lab)) {
            if (!self_checkable(t)) continue;
            ProbeRun pr = ref.get(lab, t, {});
            if (!pr.ok) throw bumplab::Error(lab.folder + ": " + t.name + ": " + pr.verdict);
            const fs::path dst = out_dir / lab.folder / slug(t.name) / "out";
            fs::create_directories(dst);
            fs::copy(pr.dir / "out", dst, fs::copy_options::overwrite_existing | fs::copy_options::recursive);
            ++count;
        }
    }
    std::cout << count << " reference outputs written to " << out_dir.string() << "\n";
    return 0;
}

// Measures what the render thresholds must absorb: each render test's reference against the
// same reference drawn with other llvmpipe thread counts and with softpipe (another
// rasterizer of the same Mesa), at the test's own pixel tolerance and at zero.
int calibrate(const Config& cfg) {
    const fs::path work = fs::temp_directory_path() / ("bumplab-calibrate-" + std::to_string(::getpid()));
    const std::vector<std::pair<std::string, std::vector<std::string>>> variants = {
        {"LP_NUM_THREADS=2", {"LP_NUM_THREADS=2"}},
        {"LP_NUM_THREADS=8", {"LP_NUM_THREADS=8"}},
        {"softpipe", {"GALLIUM_DRIVER=softpipe"}},
    };
    std::cout << "test | variant | pixels over the test's tolerance | pixels differing at all | largest difference | mean SSIM | verdict\n";
    for (const auto& lab : cfg.labs)
        for (const auto& t : load_rubric(cfg, lab)) {
            const json& cmp = t.spec.at("compare");
            if (cmp.at("metric") != "image" || t.spec.at("case").contains("inputs")) continue;
            const std::string sol = cfg.source_dir + "/solutions/" + lab.folder;
            ProbeRun base = run_probe(cfg, lab, t.spec.at("case"), sol, {cfg.solution_lib_dir}, {}, work / "base");
            if (!base.ok) throw bumplab::Error(t.name + ": " + base.verdict + "\n" + base.log);
            const grader::Output& b = base.outputs.items.at(cmp.at("output"));
            for (const auto& [name, env] : variants) {
                ProbeRun v = run_probe(cfg, lab, t.spec.at("case"), sol, {cfg.solution_lib_dir}, {}, work / "variant", env);
                if (!v.ok) throw bumplab::Error(t.name + " (" + name + "): " + v.verdict);
                const grader::Output& o = v.outputs.items.at(cmp.at("output"));
                const int tol = cmp.value("pixel_tolerance", 8);
                const bumplab::ImageDiff exact = bumplab::compare_images(o.image, b.image, 0);
                // The test's own metric decides, as it would for a student's render.
                const grader::Comparison verdict = grader::compare(cmp, o, b);
                std::cout << t.name << " | " << name << " | " << (1.0 - verdict.fraction) * 100 << "% over "
                          << tol << "/255" << (cmp.value("neighbourhood", 0) ? " (neighbourhood)" : "") << " | "
                          << exact.fraction_over * 100 << "% | " << exact.max_abs << " | " << verdict.ssim << " | "
                          << (verdict.passed ? "passes" : "FAILS") << "\n";
            }
        }
    fs::remove_all(work);
    return 0;
}

// Whether every folder from / down to `dir` lets other users pass (o+x).
bool passable_by_others(const fs::path& dir) {
    std::error_code ec;
    fs::path p = fs::absolute(dir, ec);
    for (;; p = p.parent_path()) {
        struct stat st {};
        if (stat(p.c_str(), &st) != 0 || !(st.st_mode & S_IXOTH)) return false;
        if (p == p.root_path()) return true;
    }
}

int usage() {
    std::cerr << "usage: bumplab_grader --config FILE grade SUBMISSION --out DIR [--labs 01,02]\n"
                 "       bumplab_grader --config FILE check [LAB] [--out DIR]\n"
                 "       bumplab_grader --config FILE reference --out DIR\n"
                 "       bumplab_grader --config FILE sandbox      (which sandbox; exit 0 with the jail, 1 without)\n";
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    Options opt;
    std::string command, given_submission;
    std::vector<std::string> positional;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= args.size()) throw bumplab::Error(a + " needs a value");
            return args[++i];
        };
        try {
            if (a == "--config") opt.config = value();
            else if (a == "--out") opt.out = value();
            else if (a == "--public") opt.public_only = true;
            else if (a == "--jobs") opt.jobs = std::stoi(value());
            else if (a == "--reference-data") opt.shipped_reference = value();
            else if (a == "--labs") {
                std::stringstream s(value());
                for (std::string l; std::getline(s, l, ',');) opt.labs.insert(l);
            } else if (command.empty()) command = a;
            else positional.push_back(a);
        } catch (const std::exception& e) {
            std::cerr << "bumplab_grader: " << e.what() << "\n";
            return 2;
        }
    }
    try {
        if (opt.config.empty() || command.empty()) return usage();
        const Config cfg = load_config(opt.config);
        // The scratch folder (struct Scratch), removed however main() ends. Without the jail,
        // as root, student code runs as other uids, which must pass through every folder above
        // it: a private TMPDIR (mode 0700) would shut them out of their own views.
        fs::path temp = fs::temp_directory_path();
        if (geteuid() == 0 && !grader::jail_works() && !passable_by_others(temp)) {
            if (!passable_by_others("/tmp"))
                throw bumplab::Error(temp.string() + " and /tmp are closed to other users, and without bubblewrap student code runs as a uid of its own",
                                     "set TMPDIR to a folder every user may pass through (chmod o+x), such as /tmp");
            std::cerr << "bumplab_grader: " << temp.string() << " is closed to other users; the scratch folder goes into /tmp\n";
            temp = "/tmp";
        }
        std::string tmpl = (temp / "bumplab-grade-XXXXXX").string();
        if (!mkdtemp(tmpl.data()))
            throw bumplab::Error(std::string("no scratch folder in the temporary folder: ") + std::strerror(errno),
                                 "make room in " + fs::temp_directory_path().string() + " (or set TMPDIR)");
        scratch.root = tmpl;
        chmod(tmpl.c_str(), 0711);
        struct RemoveScratch {
            ~RemoveScratch() {
                std::error_code ec;
                if (std::getenv("BUMPLAB_KEEP_WORK")) std::cerr << "bumplab_grader: kept the work folder " << scratch.root.string() << "\n";
                else fs::remove_all(scratch.root, ec);
            }
        } remove_scratch;
        if (command == "calibrate") return calibrate(cfg);
        if (command == "sandbox") {  // the test corpus asks before it runs what only the jail stops
            std::cout << grader::sandbox_note() << "\n";
            return grader::jail_works() ? 0 : 1;
        }
        if (command == "reference") {
            if (opt.out.empty()) return usage();
            return make_reference(cfg, opt.out);
        }
        if (command == "grade") {
            if (positional.size() != 1 || opt.out.empty()) return usage();
            opt.submission = positional[0];
            given_submission = fs::absolute(opt.submission).string();
            if (fs::is_regular_file(opt.submission)) {
                // An archive: unpacked safely (grader/unpack.py) in a sandbox of its own, which
                // sees the archive and unpack.py and writes only the unpacked folder.
                const auto unpack_start = std::chrono::steady_clock::now();
                const fs::path unpacked = scratch.root / "unpacked";
                grader::Limits lim;
                lim.cpu_seconds = 60, lim.wall_seconds = 120;
                grader::View view(scratch.next_view("unpack"));
                const std::vector<std::string> cmd = {
                    "/usr/bin/python3", view.file("unpack.py", fs::path(cfg.source_dir) / "grader" / "unpack.py"),
                    view.file("in/" + fs::path(opt.submission).filename().string(), fs::absolute(opt.submission)),
                    view.writable("out", unpacked) + "/submission"};
                const grader::RunResult r = grader::run(cmd, view.at("out"), private_tmp(view), lim, view.jail(true));
                if (r.verdict != grader::Verdict::ok) {
                    fs::remove_all(unpacked);  // whatever it unpacked before it was refused
                    throw bumplab::Error(opt.submission + ": the archive cannot be used: " + r.output,
                                         "submit a .zip or .tar.gz of your labs/ folder");
                }
                opt.submission = (unpacked / "submission").string();
                timings.add("unpack", since(unpack_start));
                // A single top-level folder (labs-main/...) is looked into.
                std::vector<fs::path> top;
                for (const auto& e : fs::directory_iterator(opt.submission)) top.push_back(e.path());
                const std::string name = top.size() == 1 ? top[0].filename().string() : "";
                const bool lab_folder = name.size() > 3 && std::isdigit((unsigned char)name[0]) &&
                                        std::isdigit((unsigned char)name[1]) && name[2] == '-';
                if (top.size() == 1 && fs::is_directory(top[0]) && !lab_folder) opt.submission = top[0].string();
            }
            if (!fs::is_directory(opt.submission))
                throw bumplab::Error(opt.submission + ": not a folder or an archive",
                                     "give the submission's folder (holding labs/ or the lab folders), or a .zip / .tar.gz of it");
        } else if (command == "check") {
            opt.submission = cfg.source_dir;
            opt.public_only = true;
            opt.shipped_reference = cfg.source_dir + "/grader/reference";
            if (!positional.empty()) opt.labs.insert(positional[0]);
            if (opt.out.empty()) opt.out = cfg.source_dir + "/out/check";
        } else {
            return usage();
        }
        for (const auto& l : opt.labs) {
            bool known = false;
            for (const auto& lab : cfg.labs) known = known || l == lab.id || l == lab.folder;
            if (!known) throw bumplab::Error("no lab '" + l + "' with a grader probe");
        }
        // Every rubric first: a broken one stops grading before anything is compiled.
        for (const auto& lab : cfg.labs)
            if (selected(opt, lab)) load_rubric(cfg, lab);
        fs::create_directories(opt.out);
        // An earlier run's reports must not outlive a run that fails (a full disk).
        for (const char* stale : {"results.json", "report.html"}) fs::remove(fs::path(opt.out) / stale);
        // The fallback (no bubblewrap, as root): student code runs as a uid of its own, and
        // these trees are closed to it (grader/view.hpp).
        for (const auto& t : grader::protect_trees({cfg.source_dir, cfg.build_dir, fs::absolute(opt.out).string(), given_submission}))
            std::cerr << "bumplab_grader: without bubblewrap, " << t
                      << " is closed to other users now: student code runs as a uid of its own\n";
        grader::Report report = grade(cfg, opt);
        const auto report_start = std::chrono::steady_clock::now();
        write_reports(report, fs::absolute(opt.out));
        timings.add("report", since(report_start));
        {
            json t = {{"seconds", timings.seconds}, {"total", report.execution_time + since(report_start)},
                      {"probe_batches", timings.batches}, {"cases_in_batches", timings.cases_in_batches},
                      {"cases_alone", timings.cases_alone}, {"jobs", opt.jobs}};
            write_text(fs::path(opt.out) / "timings.json", t.dump(2) + "\n");
        }
        // Exit 3: graded, but some tests could not be judged for reasons of the grader's own
        // (their verdict starts "grader error"); results.json is complete and says which.
        for (const auto& t : report.tests)
            if (t.verdict.rfind("grader error", 0) == 0) return 3;
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "bumplab_grader: " << e.what() << "\n";
        // A broken rubric is the instructor's usage error (2); anything else failed grading (1).
        const int status = dynamic_cast<const RubricError*>(&e) ? 2 : 1;
        if (!opt.out.empty()) {
            // Gradescope needs a valid results.json whatever happened.
            grader::Report r;
            r.title = "bumplab: grading failed";
            grader::TestResult t;
            t.name = "grader", t.lab = "grader", t.verdict = std::string("the grader could not run: ") + e.what();
            r.tests.push_back(t);
            const fs::path results = fs::path(opt.out) / "results.json";
            try {
                fs::create_directories(opt.out);
                write_text(results, grader::results_json(r));
            } catch (const std::exception& again) {
                // Not even that fits: then no results.json at all, rather than an old one.
                std::error_code ec;
                fs::remove(results, ec);
                std::cerr << "bumplab_grader: could not write " << results.string() << " either: " << again.what() << "\n";
            }
        }
        return status;
    }
}
