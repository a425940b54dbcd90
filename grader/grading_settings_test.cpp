// read_settings (grader/grading_settings.cpp): the grader's environment, read once, and a
// clear error for a value it cannot use.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <map>

#include "grader/grading.hpp"

namespace {

grader::Settings from(const std::map<std::string, std::string>& env) {
    return grader::read_settings([&](const char* name) -> const char* {
        const auto it = env.find(name);
        return it == env.end() ? nullptr : it->second.c_str();
    });
}

}  // namespace

TEST_CASE("an empty environment: the defaults") {
    const grader::Settings s = from({});
    CHECK(s.sandbox.empty());
    CHECK(s.probe_cpu == 0);
    CHECK(s.probe_wall == 0);
    CHECK(s.probe_memory_mib == 0);
    CHECK_FALSE(s.keep_work);
    CHECK(s.views);
    CHECK(s.reference_cache.empty());
    CHECK(s.run_store.empty());
    CHECK(s.grade_submission.empty());
    CHECK(s.grade_list.empty());
}

TEST_CASE("every variable read into its field") {
    const grader::Settings s = from({{"BUMPLAB_SANDBOX", "rlimits"},
                                     {"BUMPLAB_PROBE_LIMITS", "cpu=2,wall=12.5,memory=768"},
                                     {"BUMPLAB_KEEP_WORK", ""},
                                     {"BUMPLAB_REFERENCE_CACHE", "/cache"},
                                     {"BUMPLAB_VIEWS", "0"},
                                     {"BUMPLAB_RUN_STORE", "/store"},
                                     {"BUMPLAB_GRADE_SUBMISSION", "sub"},
                                     {"BUMPLAB_GRADE_OUT", "out"},
                                     {"BUMPLAB_GRADE_LIST", "list.json"}});
    CHECK(s.sandbox == "rlimits");
    CHECK(s.probe_cpu == 2);
    CHECK(s.probe_wall == 12.5);
    CHECK(s.probe_memory_mib == 768);
    CHECK(s.keep_work);  // set at all, as before
    CHECK(s.reference_cache == "/cache");
    CHECK_FALSE(s.views);
    CHECK(s.run_store == "/store");
    CHECK(from({{"BUMPLAB_RUN_STORE", "off"}}).run_store == "off");
    CHECK(s.grade_submission == "sub");
    CHECK(s.grade_out == "out");
    CHECK(s.grade_list == "list.json");
    CHECK(from({{"BUMPLAB_PROBE_LIMITS", "wall=4"}}).probe_cpu == 0);
    CHECK(from({{"BUMPLAB_SANDBOX", "direct"}}).sandbox == "direct");
}

TEST_CASE("a value it cannot use is an error naming the variable and what it may be") {
    CHECK_THROWS_WITH(from({{"BUMPLAB_SANDBOX", "chroot"}}), doctest::Contains("BUMPLAB_SANDBOX=chroot: no such sandbox"));
    CHECK_THROWS_WITH(from({{"BUMPLAB_PROBE_LIMITS", "cpu=2,walls=3"}}), doctest::Contains("'walls=3' is not a limit"));
    CHECK_THROWS_WITH(from({{"BUMPLAB_PROBE_LIMITS", "cpu=-1"}}), doctest::Contains("BUMPLAB_PROBE_LIMITS"));
    CHECK_THROWS_WITH(from({{"BUMPLAB_PROBE_LIMITS", "cpu=2x"}}), doctest::Contains("'cpu=2x'"));
    CHECK_THROWS_WITH(from({{"BUMPLAB_VIEWS", "off"}}), doctest::Contains("BUMPLAB_VIEWS=off: not 0 or 1"));
    CHECK_THROWS_WITH(from({{"BUMPLAB_RUN_STORE", "store"}}), doctest::Contains("BUMPLAB_RUN_STORE=store: not an absolute path"));
}
