// Which task a failure belongs to (grader/attribution.hpp): a later task's test that fails with
// an earlier task's own test says so and drops its likely mistakes; nothing else changes.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "grader/attribution.hpp"

namespace {

grader::TestResult test(const std::string& name, const std::string& quantity, bool passed,
                        const std::string& verdict = "") {
    grader::TestResult t;
    t.name = name, t.quantity = quantity, t.passed = passed;
    t.verdict = verdict.empty() ? (passed ? "passed" : "failed") : verdict;
    if (!passed) t.diagnostics = {"not orthogonal to N: Gram-Schmidt missing"};
    return t;
}

}  // namespace

TEST_CASE("the tasks a quantity names, ranges included") {
    using S = std::set<std::string>;
    CHECK(grader::tasks_named("the tangents of your compute_tangents (L05.T1 to L05.T4) on the vase") ==
          S{"L05.T1", "L05.T2", "L05.T3", "L05.T4"});
    CHECK(grader::tasks_named("the scene's rotations (L03.T1, L03.T2)") == S{"L03.T1", "L03.T2"});
    CHECK(grader::tasks_named("sdir of your triangle_tangents (L05.T1)") == S{"L05.T1"});
    CHECK(grader::tasks_named("no task here").empty());
    CHECK(grader::own_task("L05.T3 tangents of the vase") == "L05.T3");
    CHECK(grader::own_task("tangents of the vase").empty());
}

TEST_CASE("a later test failing with an earlier task's own test names that task, not its own cause") {
    std::vector<grader::TestResult> r = {
        test("L05.T1 per-triangle sdir", "sdir of your triangle_tangents (L05.T1)", false),
        test("L05.T3 Gram-Schmidt for given n, t, b", "the tangents of your vertex_tangent (L05.T3)", true),
        test("L05.T3 tangents of the vase", "the tangents of your compute_tangents (L05.T1 to L05.T4)", false),
    };
    grader::attribute_upstream(r);
    REQUIRE(r[2].diagnostics.size() == 1);
    CHECK(r[2].diagnostics[0].find("your L05.T1 code fails its own test too") == 0);
    // What its metric saw stays, as a measurement.
    CHECK(r[2].metrics == std::vector<std::string>{"seen here: not orthogonal to N: Gram-Schmidt missing"});
    // The earlier task's own test keeps its own words.
    CHECK(r[0].diagnostics == std::vector<std::string>{"not orthogonal to N: Gram-Schmidt missing"});
}

TEST_CASE("nothing changes where the earlier tasks pass, or the failure is not the result's") {
    std::vector<grader::TestResult> r = {
        test("L05.T1 per-triangle sdir", "sdir of your triangle_tangents (L05.T1)", true),
        test("L05.T3 tangents of the vase", "the tangents of your compute_tangents (L05.T1 to L05.T4)", false),
    };
    grader::attribute_upstream(r);
    CHECK(r[1].diagnostics == std::vector<std::string>{"not orthogonal to N: Gram-Schmidt missing"});
    // A compile error of the earlier test is not a failing result of it.
    std::vector<grader::TestResult> c = {
        test("L05.T1 per-triangle sdir", "sdir of your triangle_tangents (L05.T1)", false, "compile error"),
        test("L05.T3 tangents of the vase", "the tangents of your compute_tangents (L05.T1 to L05.T4)", false),
    };
    grader::attribute_upstream(c);
    CHECK(c[1].diagnostics == std::vector<std::string>{"not orthogonal to N: Gram-Schmidt missing"});
    // The test's own task failing alone is no other task's cause.
    std::vector<grader::TestResult> own = {
        test("L05.T3 Gram-Schmidt for given n, t, b", "the tangents of your vertex_tangent (L05.T3)", false),
        test("L05.T3 tangents of the vase", "the tangents of your compute_tangents (L05.T1 to L05.T4)", false),
    };
    grader::attribute_upstream(own);
    CHECK(own[1].diagnostics == std::vector<std::string>{"not orthogonal to N: Gram-Schmidt missing"});
}

TEST_CASE("two earlier tasks failing are both named") {
    std::vector<grader::TestResult> r = {
        test("L04.T2 dP/ds", "dP/ds of your torus_partials (L04.T2)", false),
        test("L04.T3 normals", "the normals of your surface_frame (L04.T3)", false),
        test("L04.T4 the mesh's normals", "the vertex normals of your torus_mesh (L04.T2 to L04.T4)", false),
    };
    grader::attribute_upstream(r);
    REQUIRE(r[2].diagnostics.size() == 1);
    CHECK(r[2].diagnostics[0].find("your L04.T2 and L04.T3 code fails their own tests too") == 0);
}

TEST_CASE("a task whose test runs an earlier task fails on its own when the earlier one passes") {
    std::vector<grader::TestResult> r = {
        test("L05.T1 per-triangle sdir", "sdir of your triangle_tangents (L05.T1)", true),
        test("L05.T2 per-vertex sums of sdir", "the per-vertex sums of sdir from your accumulate (L05.T1, L05.T2)", false),
        test("L05.T3 tangents of the vase", "the tangents of your compute_tangents (L05.T1 to L05.T4)", false),
    };
    grader::attribute_upstream(r);
    // L05.T2's test keeps its own words (L05.T1 passes), and the vase names L05.T2.
    CHECK(r[1].diagnostics == std::vector<std::string>{"not orthogonal to N: Gram-Schmidt missing"});
    REQUIRE(r[2].diagnostics.size() == 1);
    CHECK(r[2].diagnostics[0].find("your L05.T2 code fails its own test too") == 0);
    // With L05.T1 failing too, the sums' test is L05.T1's consequence, and the vase names L05.T1 only.
    r[0] = test("L05.T1 per-triangle sdir", "sdir of your triangle_tangents (L05.T1)", false);
    r[1] = test("L05.T2 per-vertex sums of sdir", "the per-vertex sums of sdir from your accumulate (L05.T1, L05.T2)", false);
    r[2] = test("L05.T3 tangents of the vase", "the tangents of your compute_tangents (L05.T1 to L05.T4)", false);
    grader::attribute_upstream(r);
    CHECK(r[1].diagnostics[0].find("your L05.T1 code fails its own test too") == 0);
    CHECK(r[2].diagnostics[0].find("your L05.T1 code fails its own test too") == 0);
}

TEST_CASE("a test that also runs a later task fails for that task, not for its own (05-w-zero)") {
    std::vector<grader::TestResult> r = {
        test("L05.T3 Gram-Schmidt for given n, t, b", "the tangents of your vertex_tangent (L05.T3)", true),
        test("L05.T4 handedness for given n, t, b", "the handedness w of your vertex_tangent (L05.T3, L05.T4)", false),
        test("L05.T3 tangents of the vase", "the tangents of your compute_tangents (L05.T1 to L05.T4)", false),
    };
    grader::attribute_upstream(r);
    // L05.T4's own test keeps its cause: L05.T3 does not fail on its own, though a test named
    // L05.T3 fails (it runs L05.T4's code too).
    CHECK(r[1].diagnostics == std::vector<std::string>{"not orthogonal to N: Gram-Schmidt missing"});
    REQUIRE(r[2].diagnostics.size() == 1);
    CHECK(r[2].diagnostics[0].find("your L05.T4 code fails its own test too") == 0);
}
