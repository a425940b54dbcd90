#include <algorithm>

#include "framework/parallel.hpp"
#include "grader/grading.hpp"
#include "grader/rubric_schema.hpp"

namespace grader {

// The framework's pool (framework/parallel.hpp), one index a call: a lab's grading or a batch
// of probes costs what it costs, so each thread takes the next one not yet taken.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body) {
    bumplab::parallel_for(
        n, unsigned(std::max(1, threads)),
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t k = begin; k < end; ++k) body(k);
        },
        bumplab::Chunks::single);
}

#ifdef _WIN32
// A UTF-8 path of the configuration as the grader's strings hold paths on Windows. The grader
// passes paths around as std::string, and MinGW's libstdc++ makes a std::filesystem::path of a
// narrow string byte by byte, not as UTF-8 (framework/platform.hpp): a folder named
// "Kit für Studierende" would be another folder to it. So a path with a non-ASCII letter is
// given by its short (8.3) name, which is ASCII and names the same file, up to its last
// non-ASCII component (which must exist; the rest, an output folder not made yet among them,
// is appended as it is). Where the file system keeps no short names the path stays as it was,
// and a file beyond it fails to open, named.
std::string native_path(const std::string& utf8) {
    auto ascii = [](const std::string& t) {
        return std::all_of(t.begin(), t.end(), [](char c) { return (unsigned char)c < 0x80; });
    };
    if (ascii(utf8)) return utf8;
    // The path up to its last component with a non-ASCII letter by its short name; the rest as
    // it is (a file's own name kept: the probe's library is looked for by it).
    fs::path head, rest;
    const fs::path full = fs::absolute(bumplab::path_from_utf8(utf8));
    std::vector<fs::path> parts(full.begin(), full.end());
    std::size_t last = 0;
    for (std::size_t k = 0; k < parts.size(); ++k)
        if (!ascii(bumplab::utf8_from_path(parts[k]))) last = k;
    for (std::size_t k = 0; k < parts.size(); ++k) (k > last ? rest : head) /= parts[k];
    std::wstring shorter(32768, L'\0');
    const DWORD n = GetShortPathNameW(head.c_str(), shorter.data(), DWORD(shorter.size()));
    if (n == 0 || n >= shorter.size()) return utf8;  // not there, or no short names here
    shorter.resize(n);
    const std::string made = bumplab::utf8_from_path(rest.empty() ? fs::path(shorter) : fs::path(shorter) / rest);
    return ascii(made) ? made : utf8;
}

// Every path of the configuration so (native_path).
void native_paths(Config& c) {
    for (std::string* p : {&c.source_dir, &c.build_dir, &c.cxx, &c.core_lib, &c.solution_lib_dir, &c.student_lib_dir,
                           &c.pch})
        if (!p->empty()) *p = native_path(*p);
    for (auto& d : c.include_dirs) d = native_path(d);
    for (auto& l : c.core_link)
        if (l.rfind("-", 0) != 0) l = native_path(l);
    for (auto& lab : c.labs)
        for (std::string* p : {&lab.scene_dir, &lab.probe, &lab.probe_lib, &lab.code_import, &lab.rubric})
            if (!p->empty()) *p = native_path(*p);
}
#else
std::string native_path(const std::string& path) { return path; }
#endif

Config load_config(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw bumplab::Error(path + ": cannot open the grader's configuration", "build first: ./bumplab build");
    const json j = json::parse(in);
    Config c;
    c.source_dir = j.at("source_dir"), c.build_dir = j.at("build_dir"), c.cxx = j.at("cxx");
    c.core_lib = j.at("core_lib"), c.solution_lib_dir = j.at("solution_lib_dir");
    c.core_link = j.value("core_link", std::vector<std::string>{});
    c.link_flags = j.value("link_flags", std::vector<std::string>{});
    c.pch = j.value("pch", "");
    c.student_lib_dir = j.at("student_lib_dir");
    c.include_dirs = j.at("include_dirs").get<std::vector<std::string>>();
    c.system_include_flags = j.value("system_include_flags", std::vector<std::string>{});
    c.cxx_flags = j.value("cxx_flags", std::vector<std::string>{});
    for (const auto& l : j.at("labs")) {
        LabInfo lab;
        lab.folder = l.at("folder"), lab.id = l.at("id"), lab.scene_dir = l.at("scene_dir"), lab.probe = l.at("probe");
        lab.probe_lib = l.at("probe_lib"), lab.rubric = l.at("rubric");
        lab.files = l.at("files").get<std::vector<std::string>>();
        lab.uses = l.value("uses", std::vector<std::string>{});
        lab.code_import = l.value("code_import", "");
        c.labs.push_back(lab);
    }
#ifdef _WIN32
    native_paths(c);  // before anything is looked for by these paths
#endif
    if (!c.pch.empty() && !fs::exists(c.pch + ".gch")) c.pch.clear();
    return c;
}

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_text(const fs::path& p, const std::string& text) { bumplab::write_file_atomic(p.string(), text.data(), text.size()); }

bool private_folder(const fs::path& dir, int mode) {
#ifdef _WIN32
    (void)dir, (void)mode;
    return true;
#else
    return ::chmod(dir.c_str(), mode_t(mode)) == 0;
#endif
}

std::vector<std::string> windows_path(const Config& cfg) {
#ifdef _WIN32
    const char* root = std::getenv("SystemRoot");
    const std::string system_root = root ? root : "C:\\Windows";
    const fs::path compiler = bumplab::path_from_utf8(cfg.cxx).parent_path().make_preferred();
    return {"PATH=" + bumplab::utf8_from_path(compiler) + ";" + system_root + "\\System32;" + system_root};
#else
    (void)cfg;
    return {};
#endif
}

#ifdef _WIN32
// Windows has no inodes to run out of: the free bytes alone (GetDiskFreeSpaceEx, through
// std::filesystem::space).
std::string disk_full(const fs::path& dir) {
    std::error_code ec;
    const fs::space_info sp = fs::space(dir, ec);
    if (ec) return "";
    const unsigned long long free_bytes = sp.available;
    if (free_bytes < (1ull << 20)) return "the disk holding " + bumplab::utf8_from_path(dir) + " is full (" + std::to_string(free_bytes) + " bytes free)";
    return "";
}
#else
std::string disk_full(const fs::path& dir) {
    struct statvfs st {};
    if (::statvfs(dir.c_str(), &st) != 0) return "";
    const unsigned long long free_bytes = (unsigned long long)st.f_bavail * st.f_frsize;
    if (free_bytes < (1ull << 20)) return "the disk holding " + dir.string() + " is full (" + std::to_string(free_bytes) + " bytes free)";
    if (st.f_files > 0 && st.f_favail == 0) return "the disk holding " + dir.string() + " has no free inodes";
    return "";
}
#endif

std::uint64_t fnv(const std::string& s, std::uint64_t h) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return h;
}

std::string hex(std::uint64_t v) {
    std::ostringstream s;
    s << std::hex << v;
    return s.str();
}

std::string slug(const std::string& name) {
    std::string out;
    for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' ? c : '-';
    return out;
}

// What is wrong with a case's student_files, or "": the submission's shaders among the
// reference's only in a run of the reference's code (the submission's code must never run
// beside a solution's file), and only files read at run time, never sources (the reference's
// library is compiled from its own).
static std::string student_files_fault(const json& t, const json& c, const LabInfo& lab) {
    for (const auto& f : c.value("student_files", json::array())) {
        if (t.value("run_with", "submission") != "reference")
            return "case.student_files needs \"run_with\": \"reference\" (the submission's code must not run beside the reference's files)";
        if (!f.is_string() || std::find(lab.files.begin(), lab.files.end(), f.get<std::string>()) == lab.files.end())
            return "case.student_files: " + f.dump() + " is not one of lab " + lab.folder + "'s files";
        if (const std::string ext = fs::path(f.get<std::string>()).extension().string(); ext == ".cpp" || ext == ".hpp")
            return "case.student_files: " + f.dump() + " is a source file; only files read at run time (shaders) may be swapped";
    }
    return "";
}

namespace {

const char* const kRubricHint = "fix the rubric file (docs/grader.md, \"Rubrics\", lists the keys)";

// A rubric's tests from its file's bytes, checked (load_rubric).
std::vector<RubricTest> rubric_from(const LabInfo& lab, const fs::path& path, const std::string& text) {
    const std::string hint = kRubricHint;
    json j;
    try {
        j = json::parse(text);
    } catch (const std::exception& e) {
        throw RubricError(path.string() + ": not valid JSON: " + e.what(), hint);
    }
    if (!j.is_object() || !j.contains("tests") || !j["tests"].is_array())
        throw RubricError(path.string() + ": the rubric must be an object with a \"tests\" array", hint);
    namespace schema = rubric_schema;
    if (const std::string f = schema::fault(j, schema::rubric_keys(), "the rubric", "a rubric"); !f.empty())
        throw RubricError(path.string() + ": " + f, hint);
    if (j.contains("lab") && j["lab"] != lab.folder)
        throw RubricError(path.string() + ": \"lab\" is '" + j["lab"].get<std::string>() + "', but the file is lab " + lab.folder + "'s",
                          hint);
    std::vector<RubricTest> tests;
    std::set<std::string> names;
    for (const auto& t : j["tests"]) {
        const std::string where = path.string() + ": test " + std::to_string(tests.size() + 1) +
                                  (t.is_object() && t.contains("name") && t["name"].is_string()
                                       ? " ('" + t["name"].get<std::string>() + "')"
                                       : std::string());
        const auto bad = [&](const std::string& what) { throw RubricError(where + ": " + what, hint); };
        // Each part against its keys (grader/rubric_schema.cpp): a key no code reads is refused
        // by name, so a misspelt tolerance cannot grade silently with the default.
        const auto check = [&](const json& o, const std::vector<schema::Key>& keys, const std::string& at,
                               const std::string& owner) {
            if (const std::string f = schema::fault(o, keys, at, owner); !f.empty()) bad(f);
        };
        if (!t.is_object()) bad(std::string("must be an object, not ") + t.type_name());
        check(t, schema::test_keys(), "the test", "a test");
        const json& c = t["case"];
        check(c, schema::case_keys(), "case", "a case");
        const json inputs = c.value("inputs", json::object());  // value() returns a copy: keep it alive
        for (const auto& [name, from] : inputs.items()) {
            const std::string at = "case.inputs." + name;
            if (!from.is_object()) bad(at + " must be an object");
            check(from, schema::input_keys(), at, "an input");
        }
        if (const std::string f = student_files_fault(t, c, lab); !f.empty()) bad(f);
        const json& cmp = t["compare"];
        if (!cmp.contains("metric")) bad("compare.\"metric\" is missing");
        if (!cmp["metric"].is_string()) bad(std::string("compare.\"metric\" must be a string, not ") + cmp["metric"].type_name());
        const std::string metric = cmp["metric"];
        const std::vector<schema::Key>* keys = schema::compare_keys(metric);
        if (!keys) bad("compare.metric '" + metric + "' is not one of vectors, scalars, texels, image, tangents, mesh");
        check(cmp, *keys, "compare", "the metric '" + metric + "'");
        if (cmp.contains("causes"))
            check(cmp["causes"], *schema::cause_keys(metric), "compare.causes", "causes");
        if (cmp.contains("distinctive_input"))
            check(cmp["distinctive_input"], schema::distinctive_input_keys(), "compare.distinctive_input", "distinctive_input");
        if (cmp.contains("hint_baseline") && !cmp.contains("failure_hint"))
            bad("compare.hint_baseline is given without a failure_hint (it says when the hint is given)");
        if (cmp.value("partial_credit", false) == true &&
            (!cmp.contains("groups") || cmp.value("partial_credit_note", std::string()).empty()))
            bad("compare.partial_credit is true without groups and a partial_credit_note: partial credit is by "
                "named groups only (compare.groups), and the note says why they are scored apart");
        if (const std::string f = schema::note_fault(cmp, *keys); !f.empty()) bad(f);
        RubricTest r;
        r.spec = t;
        r.name = t["name"], r.points = t["points"], r.visibility = t.value("visibility", "visible");
        r.run_with = t.value("run_with", "submission");
        r.quantity = t["quantity"];
        if (!(r.points >= 0)) bad("points must be 0 or more");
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

}  // namespace

std::vector<RubricTest> load_rubric(const LabInfo& lab) {
    const fs::path path = lab.rubric;
    if (!fs::exists(path)) return {};
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    if (!in || !(bytes << in.rdbuf()))
        throw RubricError(path.string() + ": cannot read the rubric (" + std::strerror(errno) + ")", kRubricHint);
    const std::string text = bytes.str();
    // Checked once per process and file content: a grading reads each rubric twice, and
    // grade-stored grades a class in one process.
    static std::mutex mutex;
    static std::map<std::string, std::pair<std::string, std::vector<RubricTest>>> known;  // "lab path" -> (bytes, tests)
    const std::string name = lab.folder + " " + path.string();
    {
        std::lock_guard<std::mutex> lock(mutex);
        if (const auto it = known.find(name); it != known.end() && it->second.first == text) return it->second.second;
    }
    std::vector<RubricTest> tests = rubric_from(lab, path, text);
    std::lock_guard<std::mutex> lock(mutex);
    known[name] = {text, tests};
    return tests;
}

bool self_checkable(const RubricTest& t) {
    return t.visibility == "visible" && t.run_with != "reference" && !t.spec.at("case").contains("inputs");
}

// --- staging and compiling -------------------------------------------------------------------

}  // namespace grader
