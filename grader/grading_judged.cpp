// A lab's judged results kept in the stored runs (grader/grading.hpp, "the stored runs"): when
// everything a lab's results depend on is what an earlier grading had (its code and files, the
// reference's, the rubric, the grader, the renderer and the settings), its results and pictures
// are that grading's, taken from the store instead of judged again. A class's byte-identical
// labs (the untouched stub, the solution a student handed in whole) are then judged once per
// rubric, and a regrade after a rubric change judges each distinct lab once.
#include "grader/grading.hpp"

namespace grader {

namespace {

// Strings as hex: a test's log is whatever a submission printed, not always UTF-8, and the
// results must come back byte for byte.
std::string to_hex(const std::string& s) {
    static const char* digits = "0123456789abcdef";
    std::string out;
    out.reserve(2 * s.size());
    for (unsigned char c : s) out += digits[c >> 4], out += digits[c & 15];
    return out;
}

std::string from_hex(const std::string& h) {
    if (h.size() % 2 || h.find_first_not_of("0123456789abcdef") != std::string::npos)
        throw bumplab::Error("a stored lab result is malformed");
    std::string out;
    for (std::size_t i = 0; i < h.size(); i += 2) out += char(std::stoi(h.substr(i, 2), nullptr, 16));
    return out;
}

json strings_to_json(const std::vector<std::string>& v) {
    json a = json::array();
    for (const auto& s : v) a.push_back(to_hex(s));
    return a;
}

std::vector<std::string> strings_from_json(const json& a) {
    std::vector<std::string> v;
    for (const auto& s : a) v.push_back(from_hex(s.get<std::string>()));
    return v;
}

json result_to_json(const TestResult& r) {
    json j = {{"score", r.score}, {"max_score", r.max_score}, {"passed", r.passed},
              {"metrics", strings_to_json(r.metrics)}, {"diagnostics", strings_to_json(r.diagnostics)}};
    const std::vector<std::pair<const char*, const std::string*>> text = {
        {"name", &r.name}, {"lab", &r.lab}, {"visibility", &r.visibility}, {"verdict", &r.verdict},
        {"quantity", &r.quantity}, {"log", &r.log}, {"image_student", &r.image_student},
        {"image_reference", &r.image_reference}, {"image_diff", &r.image_diff},
        {"renderer_student", &r.renderer_student}, {"renderer_reference", &r.renderer_reference}};
    for (const auto& [k, v] : text) j[k] = to_hex(*v);
    return j;
}

TestResult result_from_json(const json& j) {
    TestResult r;
    r.score = j.at("score"), r.max_score = j.at("max_score"), r.passed = j.at("passed");
    r.metrics = strings_from_json(j.at("metrics")), r.diagnostics = strings_from_json(j.at("diagnostics"));
    const std::vector<std::pair<const char*, std::string*>> text = {
        {"name", &r.name}, {"lab", &r.lab}, {"visibility", &r.visibility}, {"verdict", &r.verdict},
        {"quantity", &r.quantity}, {"log", &r.log}, {"image_student", &r.image_student},
        {"image_reference", &r.image_reference}, {"image_diff", &r.image_diff},
        {"renderer_student", &r.renderer_student}, {"renderer_reference", &r.renderer_reference}};
    for (const auto& [k, v] : text) *v = from_hex(j.at(k).get<std::string>());
    return r;
}

// The folders whose files a lab's runs read: the submission's staged lab and the labs it uses,
// and the solution's.
std::vector<const LabInfo*> with_uses(const Config& cfg, const LabInfo& lab) {
    std::vector<const LabInfo*> labs = {&lab};
    for (const auto& u : lab.uses)
        for (const auto& other : cfg.labs)
            if (other.id == u) labs.push_back(&other);
    return labs;
}

}  // namespace

std::string lab_key(Work& w, const LabInfo& lab, const std::vector<RubricTest>& tests, const std::string& compile_error) {
    if (!w.store->enabled()) return "";
    const Config& cfg = w.cfg;
    const Settings& s = w.settings;
    KeyBuilder k("bumplab-lab-3");
    k.add("grader", grader_identity(w)).add("renderer", renderer_identity(w)).add("build", build_identity(w, lab));
    k.add("sandbox", w.sandbox.kind()).add("views", s.views ? "1" : "0");
    k.add("limits", std::to_string(s.probe_cpu) + " " + std::to_string(s.probe_wall) + " " + std::to_string(s.probe_memory_mib));
    for (const RubricTest& t : tests) k.add("test", t.spec.dump());
    // The lab's compile's words; a lab it uses by its library (the submission's where it
    // compiled, else the stub's), which is all of that compile its runs see.
    k.add("compile", compile_error.empty() ? std::string("ok") : "error " + compile_error);
    for (const LabInfo* l : with_uses(cfg, lab)) {
        const std::string name = code_library(l->id);
        for (const fs::path& dir : {w.root / "lib", fs::path(cfg.student_lib_dir)})
            if (fs::is_regular_file(dir / name)) {
                k.add("library " + name, std::string(dir == w.root / "lib" ? "submission " : "stub ") + file_digest(w, dir / name));
                break;
            }
        for (const auto& f : l->files) {
            const fs::path mine = w.root / "labs" / l->folder / f, theirs = fs::path(cfg.source_dir) / "solutions" / l->folder / f;
            k.add("file " + f, fs::is_regular_file(mine) ? sha256_hex(read_file(mine)) : std::string("none"));
            k.add("solution file " + f, fs::is_regular_file(theirs) ? file_digest(w, theirs) : std::string("none"));
            // The shipped stub: what the given code is (a diagnosis names its changed functions).
            const fs::path stub = fs::path(cfg.source_dir) / "labs" / l->folder / f;
            k.add("stub file " + f, fs::is_regular_file(stub) ? file_digest(w, stub) : std::string("none"));
        }
    }
    return k.hex();
}

std::optional<std::vector<TestResult>> stored_results(Work& w, const std::string& key, const fs::path& out) {
    if (key.empty()) return std::nullopt;
    const fs::path got = w.root / ("stored-lab-" + key.substr(0, 16));
    std::error_code ec;
    fs::remove_all(got, ec);
    if (!w.store->fetch("labs", key, got)) return std::nullopt;
    try {
        std::vector<TestResult> results;
        const json stored = json::parse(read_file(got / "results.json"));  // kept alive through the loop
        for (const json& j : stored.at("tests")) results.push_back(result_from_json(j));
        // Its pictures, as the grading that judged them wrote them.
        for (const TestResult& r : results)
            for (const std::string* image : {&r.image_student, &r.image_reference, &r.image_diff})
                if (!image->empty()) {
                    const fs::path name = fs::path(*image).filename();
                    if (name.empty() || name.string()[0] == '.' || *image != "images/" + name.string())
                        throw bumplab::Error("a stored lab result names a picture outside images/");
                    // Moved where it can be (the scratch folder and the output on one file
                    // system), else copied: a lab's pictures are megabytes.
                    std::error_code moved;
                    fs::rename(got / "images" / name, out / "images" / name, moved);
                    const bool gone = moved && !fs::exists(got / "images" / name) && fs::exists(out / "images" / name);
                    if (moved && !gone)  // (gone: moved already, for another test that shows it)
                        fs::copy_file(got / "images" / name, out / "images" / name, fs::copy_options::overwrite_existing);
                }
        fs::remove_all(got, ec);
        std::lock_guard<std::mutex> lock(w.timings.mutex);
        w.timings.labs_reused += 1;
        return results;
    } catch (const std::exception&) {
        fs::remove_all(got, ec);
        return std::nullopt;  // judged again
    }
}

void store_results(Work& w, const std::string& key, const std::vector<TestResult>& results, const fs::path& out) {
    if (key.empty() || !w.may_store()) return;
    // A result of the grader's own failing, or one read near the grading's cap on the
    // submission's outputs (which labs graded side by side reach in no fixed order), is not kept.
    if (w.outputs_spent.load() > untrusted::Caps{}.grading_bytes / 4) return;
    // Nor one whose words name this grading's scratch folder (another's, read back).
    const std::string scratch = w.root.string();
    for (const TestResult& r : results) {
        if (r.verdict.rfind("grader error", 0) == 0) return;
        std::vector<std::string> words = {r.verdict, r.log};
        words.insert(words.end(), r.metrics.begin(), r.metrics.end());
        words.insert(words.end(), r.diagnostics.begin(), r.diagnostics.end());
        for (const auto& text : words)
            if (text.find(scratch) != std::string::npos) return;
    }
    const fs::path made = w.root / ("lab-to-store-" + key.substr(0, 16));
    std::error_code ec;
    fs::remove_all(made, ec);
    fs::create_directories(made / "images");
    json tests = json::array();
    for (const TestResult& r : results) {
        tests.push_back(result_to_json(r));
        for (const std::string* image : {&r.image_student, &r.image_reference, &r.image_diff})
            if (!image->empty()) {
                // Linked where it can be (the grader's own file; put() copies it into the store),
                // else copied.
                const fs::path to = made / "images" / fs::path(*image).filename();
                std::error_code linked;
                fs::create_hard_link(out / *image, to, linked);
                if (linked) fs::copy_file(out / *image, to, ec);
            }
    }
    if (!ec) {
        write_text(made / "results.json", json{{"tests", tests}}.dump() + "\n");
        w.store->put("labs", key, made);
    }
    fs::remove_all(made, ec);
}

}  // namespace grader
