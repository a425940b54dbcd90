// The grader's environment, read once into its options (grader/grading.hpp, Settings).
#include "grader/grading.hpp"

namespace grader {

namespace {

// "cpu=2,wall=12,memory=768" -> the three numbers (0 where not given).
void parse_probe_limits(const std::string& spec, Settings& s) {
    std::stringstream in(spec);
    for (std::string item; std::getline(in, item, ',');) {
        const auto eq = item.find('=');
        const std::string key = item.substr(0, eq);
        char* end = nullptr;
        const double v = eq == std::string::npos ? 0 : std::strtod(item.c_str() + eq + 1, &end);
        if (eq == std::string::npos || end == item.c_str() + eq + 1 || *end != '\0' || !(v > 0) ||
            (key != "cpu" && key != "wall" && key != "memory"))
            throw bumplab::Error("BUMPLAB_PROBE_LIMITS=" + spec + ": '" + item + "' is not a limit",
                                 "give cpu=SECONDS,wall=SECONDS,memory=MIB (each a number over 0), or unset it");
        (key == "cpu" ? s.probe_cpu : key == "wall" ? s.probe_wall : s.probe_memory_mib) = v;
    }
}

bool flag(const char* name, const char* value, bool unset) {
    if (!value) return unset;
    const std::string v = value;
    if (v == "0") return false;
    if (v == "1") return true;
    throw bumplab::Error(std::string(name) + "=" + v + ": not 0 or 1", std::string("set ") + name + "=0 or 1, or unset it");
}

}  // namespace

Settings read_settings(const std::function<const char*(const char*)>& get) {
    Settings s;
    auto text = [&](const char* name) {
        const char* v = get(name);
        return std::string(v ? v : "");
    };
    s.sandbox = text("BUMPLAB_SANDBOX");
    if (!s.sandbox.empty() && s.sandbox != "rlimits" && s.sandbox != "direct")
        throw bumplab::Error("BUMPLAB_SANDBOX=" + s.sandbox + ": no such sandbox",
                             "unset it (the best one here), or set it to rlimits (the Linux sandbox without bubblewrap) or direct");
    if (const char* limits = get("BUMPLAB_PROBE_LIMITS")) parse_probe_limits(limits, s);
    // BUMPLAB_KEEP_WORK: set at all keeps the work (any value, as before).
    s.keep_work = get("BUMPLAB_KEEP_WORK") != nullptr;
    s.reference_cache = text("BUMPLAB_REFERENCE_CACHE");
    s.run_store = text("BUMPLAB_RUN_STORE");
    if (!s.run_store.empty() && s.run_store != "off" && s.run_store[0] != '/')
        throw bumplab::Error("BUMPLAB_RUN_STORE=" + s.run_store + ": not an absolute path",
                             "give the stored runs' folder as an absolute path, set it to off (no stored runs), or unset it "
                             "(build/grader/run-store)");
    s.views = flag("BUMPLAB_VIEWS", get("BUMPLAB_VIEWS"), true);
    s.grade_submission = text("BUMPLAB_GRADE_SUBMISSION");
    s.grade_out = text("BUMPLAB_GRADE_OUT");
    s.grade_list = text("BUMPLAB_GRADE_LIST");
    return s;
}

}  // namespace grader
