// The plan of a lab's grading (grader/grading_plan.hpp): pure functions of the rubric's tests.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "grader/grading_plan.hpp"

using nlohmann::json;

namespace {

grader::RubricTest test(const std::string& name, const json& c, const std::string& run_with = "submission") {
    grader::RubricTest t;
    t.name = name, t.run_with = run_with, t.visibility = "visible", t.points = 1;
    t.spec = {{"name", name}, {"case", c}, {"compare", {{"output", "render"}, {"metric", "image"}}}};
    return t;
}

json render(const json& params, const json& inputs = nullptr) {
    json c = {{"kind", "render"}, {"params", params}};
    if (!inputs.is_null()) c["inputs"] = inputs;
    return c;
}

json input(const std::string& from, const std::string& test, const std::string& output = "out") {
    return {{"from", from}, {"test", test}, {"output", output}};
}

}  // namespace

TEST_CASE("tests of one case on the same code share a run; another run_with is another run") {
    const json c = {{"kind", "grid"}, {"params", {{"n", 4}}}};
    const auto folder = grader::run_folders({test("L04.T1 positions", c), test("L04.T2 partials", c),
                                             test("L04.T3 on the reference", c, "reference"),
                                             test("L04.T4 other grid", {{"kind", "grid"}, {"params", {{"n", 8}}}})});
    CHECK(folder.at("L04.T1 positions") == "L04.T1-positions");
    CHECK(folder.at("L04.T2 partials") == "L04.T1-positions");
    CHECK(folder.at("L04.T3 on the reference") == "L04.T3-on-the-reference");
    CHECK(folder.at("L04.T4 other grid") == "L04.T4-other-grid");
}

TEST_CASE("render cases that differ only in what draw() reads are views of one run") {
    const std::vector<grader::RubricTest> tests = {
        test("A", render({{"camera", {0, 10, 3}}})),
        test("B", render({{"camera", {90, 10, 3}}, {"toggles", {{"bump", false}}}})),
        test("C", render({{"size", {64, 64}}, {"params", {{"sides", 8}}}})),     // init reads sides: its own key
        test("D", render({{"mesh", "vase"}})),                                   // not a view key: alone
        test("E", render({{"time", 1.5}}), "reference"),                         // other code: other group
    };
    const auto folder = grader::run_folders(tests);
    const grader::ViewGroups g = grader::group_views(tests, folder);
    REQUIRE(g.cases.size() == 1);
    const auto& group = g.cases.begin()->first;
    CHECK(group == "views-A");
    CHECK(g.of.at("A").group == group);
    CHECK(g.of.at("A").view == 0);
    CHECK(g.of.at("B").view == 1);
    CHECK_FALSE(g.of.count("C"));
    CHECK_FALSE(g.of.count("D"));
    CHECK_FALSE(g.of.count("E"));
    const json& views = g.cases.at(group).at("params").at("views");
    CHECK(views.size() == 2);
    CHECK(views[1].at("toggles").at("bump") == false);
    CHECK(g.cases.at(group).at("cpu_seconds") == 10.0);  // one case's limits
    CHECK(grader::group_views(tests, folder, false).cases.empty());  // BUMPLAB_VIEWS=0
}

TEST_CASE("a case is given the reference's data when any input is not the submission's") {
    CHECK_FALSE(grader::given_reference_data(test("A", render({}))));
    CHECK_FALSE(grader::given_reference_data(test("B", render({}, {{"cube", input("submission", "A")}}))));
    CHECK(grader::given_reference_data(test("C", render({}, {{"cube", input("reference", "A")}}))));
    CHECK(grader::given_reference_data(
        test("D", render({}, {{"a", input("submission", "A")}, {"b", input("reference", "A")}}))));
}

TEST_CASE("waves: a test after the tests whose outputs it takes, but for the reference's at hand") {
    const std::vector<grader::RubricTest> tests = {
        test("A", {{"kind", "map"}}),
        test("B", render({}, {{"map", input("submission", "A")}})),
        test("C", render({}, {{"map", input("reference", "B")}})),
        test("D", render({}, {{"map", input("reference", "A")}})),
    };
    CHECK(grader::waves(tests, {}) == std::vector<int>{0, 1, 2, 1});
    CHECK(grader::waves(tests, {"A"}) == std::vector<int>{0, 1, 2, 0});  // A's reference output read already
    // A cycle (a rubric error load_rubric refuses) ends, at the tests' count.
    const std::vector<grader::RubricTest> cycle = {test("X", render({}, {{"m", input("submission", "Y")}})),
                                                   test("Y", render({}, {{"m", input("submission", "X")}}))};
    for (int w : grader::waves(cycle, {})) CHECK(w <= 3);
}

TEST_CASE("deal: round robin into at most `jobs` batches, the gated cases behind each gate") {
    auto two = grader::deal(5, 0, 2);
    REQUIRE(two.size() == 2);
    CHECK(two[0].cases == std::vector<std::size_t>{0, 2, 4});
    CHECK(two[1].cases == std::vector<std::size_t>{1, 3});
    CHECK(two[0].gated.empty());
    auto gated = grader::deal(1, 3, 2);
    REQUIRE(gated.size() == 2);
    CHECK(gated[0].cases == std::vector<std::size_t>{0});
    CHECK(gated[0].gated == std::vector<std::size_t>{0, 2});
    CHECK(gated[1].cases.empty());
    CHECK(gated[1].gated == std::vector<std::size_t>{1});
    CHECK(grader::deal(3, 0, 0).size() == 1);  // at least one batch
    CHECK(grader::deal(0, 0, 2).empty());
    CHECK(grader::deal(1, 0, 8).size() == 1);  // no empty batch
}

TEST_CASE("run_when_ready: each task after its prerequisites, the lowest ready one first") {
    // Two threads; task 2 waits for 0, task 3 for 1: 3 may start before 2 ends, never before 1.
    std::mutex m;
    std::vector<std::string> log;
    auto note = [&](const std::string& s) {
        std::lock_guard<std::mutex> lock(m);
        log.push_back(s);
    };
    grader::run_when_ready(4, {{}, {}, {0}, {1}}, 2, [&](std::size_t k) {
        note("start " + std::to_string(k));
        note("end " + std::to_string(k));
    });
    auto at = [&](const std::string& s) { return std::find(log.begin(), log.end(), s) - log.begin(); };
    REQUIRE(log.size() == 8);
    CHECK(at("end 0") < at("start 2"));
    CHECK(at("end 1") < at("start 3"));

    // One thread: the order of the list, but a task waits for its prerequisite.
    log.clear();
    grader::run_when_ready(3, {{}, {}, {0, 1}}, 1, [&](std::size_t k) { note(std::to_string(k)); });
    CHECK(log == std::vector<std::string>{"0", "1", "2"});

    // A task given while another thread is blocked on its prerequisite: the free thread takes
    // the ready task further down the list instead of waiting (the labs graded while a compile
    // goes on).
    log.clear();
    std::atomic<bool> slow_may_end{false};
    grader::run_when_ready(4, {{}, {}, {0}, {1}}, 2, [&](std::size_t k) {
        if (k == 0)
            while (!slow_may_end) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        if (k == 3) slow_may_end = true;  // reached only if 3 ran while 0 had not ended
        note(std::to_string(k));
    });
    CHECK(at("3") < at("0"));
    CHECK(at("0") < at("2"));
}

TEST_CASE("run_when_ready: a task that throws ends; its dependants run; the lowest exception is rethrown") {
    std::vector<int> ran(3, 0);
    CHECK_THROWS_WITH(grader::run_when_ready(3, {{}, {0}, {}}, 2,
                                             [&](std::size_t k) {
                                                 ran[k] = 1;
                                                 if (k != 1) throw std::runtime_error("task " + std::to_string(k));
                                             }),
                      "task 0");
    CHECK(ran == std::vector<int>{1, 1, 1});
    // A prerequisite that comes later could never end first: refused before anything runs.
    CHECK_THROWS_AS(grader::run_when_ready(2, {{1}, {}}, 2, [&](std::size_t) { ran[0] = 5; }), std::invalid_argument);
    CHECK(ran[0] == 1);
    int count = 0;
    grader::run_when_ready(0, {}, 2, [&](std::size_t) { ++count; });  // nothing to do
    CHECK(count == 0);
}
