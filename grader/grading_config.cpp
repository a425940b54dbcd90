#include "grader/grading.hpp"

namespace grader {

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body) {
    std::atomic<std::size_t> next{0};
    std::mutex mutex;
    std::exception_ptr failure;
    auto worker = [&] {
        for (std::size_t k; (k = next++) < n;) {
            try {
                body(k);
            } catch (...) {
                std::lock_guard<std::mutex> lock(mutex);
                if (!failure) failure = std::current_exception();
            }
        }
    };
    std::vector<std::thread> pool;
    for (int j = 1; j < std::min<int>(threads, int(n)); ++j) pool.emplace_back(worker);
    worker();
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);
}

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

std::string disk_full(const fs::path& dir) {
    struct statvfs st {};
    if (::statvfs(dir.c_str(), &st) != 0) return "";
    const unsigned long long free_bytes = (unsigned long long)st.f_bavail * st.f_frsize;
    if (free_bytes < (1ull << 20)) return "the disk holding " + dir.string() + " is full (" + std::to_string(free_bytes) + " bytes free)";
    if (st.f_files > 0 && st.f_favail == 0) return "the disk holding " + dir.string() + " has no free inodes";
    return "";
}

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

bool self_checkable(const RubricTest& t) {
    return t.visibility == "visible" && t.run_with != "reference" && !t.spec.at("case").contains("inputs");
}

// --- staging and compiling -------------------------------------------------------------------

}  // namespace grader
