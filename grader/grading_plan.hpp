// Grading, step 1 of 4: the plan of one lab's grading (grader/grading_plan.cpp; its tests in
// grading_plan_test.cpp). Pure functions of the rubric's tests: which tests share a probe run,
// which render cases are views of one run, in which wave each test runs, and how a wave's
// cases are dealt into batches. Then run (grading_grade.cpp, LabGrading: the batches and the
// probes), score (grading_score.hpp: metrics against the rubric) and report (report.hpp).
//
//   const auto folder = grader::run_folders(tests);            // test name -> its run's folder
//   const auto views = grader::group_views(tests, folder);     // render cases made as views
//   const auto wave = grader::waves(tests, at_hand);           // 0, 1, ...: inputs before users
//   for (const auto& b : grader::deal(jobs.size(), gated.size(), 2)) ...  // two batches
#pragma once
#include <cstddef>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/error.hpp"

namespace grader {

// One test of a lab's rubric, as load_rubric (grading_config.cpp) checked it.
struct RubricTest {
    nlohmann::json spec;
    std::string name, visibility, run_with;
    std::string quantity;  // what its output is and whose code makes it (a failure says it first)
    double points = 0;
};

// "L02.T2 normal map of the bricks" -> "L02.T2-normal-map-of-the-bricks" (grading_config.cpp)
std::string slug(const std::string& name);

// The folder of the run each test is judged on (by test name): tests that run the same case on
// the same code (the same case and "run_with": several comparisons of one run's outputs) share
// one run, in the first such test's folder (its slug).
std::map<std::string, std::string> run_folders(const std::vector<RubricTest>& tests);

// Render cases of one lab that differ only in what a scene's draw() reads (size, toggles,
// camera, time), with the same inputs, parameters and code ("run_with"), made by one run of
// the probe: one context, one init, a picture per view (framework/runner.hpp,
// render_offscreen_views). `run_folder`: each test's run folder (run_folders).
// `enabled` false (BUMPLAB_VIEWS=0) turns it off (every render case a run of its own).
struct ViewGroups {
    struct Member {
        std::string group;  // the shared run's folder
        int view = 0;       // its output "render-<view>" is this case's "render"
    };
    std::map<std::string, Member> of;             // a case's run folder -> its place in a group
    std::map<std::string, nlohmann::json> cases;  // a group's folder -> its case ("views": [...])
};
ViewGroups group_views(const std::vector<RubricTest>& tests, const std::map<std::string, std::string>& run_folder,
                       bool enabled = true);

// Whether a test's case is given any of the reference's outputs (an input "from": "reference"):
// such a case comes behind its batch's gate (grading_probes.cpp, run_batch).
bool given_reference_data(const RubricTest& t);

// The wave of each test (by index): a test that takes another test's outputs runs in a later
// wave than that test, but for the reference's outputs `at_hand` (named by their test: read
// before the first wave), which make it wait for nothing. Inputs that name no test, or a
// cycle, stop at the tests' count.
std::vector<int> waves(const std::vector<RubricTest>& tests, const std::set<std::string>& at_hand);

// A wave's cases of one kind, `size` of them, and `gated` cases given the reference's data
// (only the submission's), dealt round-robin into min(jobs, size + gated) batches: batch b
// holds cases b, b + n, ... of each, the gated ones after its gate.
struct DealtBatch {
    std::vector<std::size_t> cases;  // indexes of the first kind
    std::vector<std::size_t> gated;  // indexes of the gated ones, behind the gate
};
std::vector<DealtBatch> deal(std::size_t size, std::size_t gated, int jobs);

// Tasks 0..n-1 on `threads` threads (bumplab::parallel_for's), each started once every task
// in its `after` list has ended: a free thread takes the lowest-numbered task that is ready,
// so the order of the list is the order of preference. A task may wait only for tasks before
// it (else std::invalid_argument, before any runs). A task that throws ends like any other
// (its dependants still run); the exception of the lowest-numbered one that threw is rethrown
// once all have ended. grade() runs a grading's compiles and its labs' gradings this way: a lab
// is graded while the other labs still compile.
void run_when_ready(std::size_t n, const std::vector<std::vector<std::size_t>>& after, int threads,
                    const std::function<void(std::size_t)>& body);

}  // namespace grader
