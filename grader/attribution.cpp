#include "grader/attribution.hpp"

#include <regex>

namespace grader {

namespace {

bool is_task_id(const std::string& s) {
    static const std::regex id(R"(L\d\d\.T\d+)");
    return std::regex_match(s, id);
}

}  // namespace

std::set<std::string> tasks_named(const std::string& quantity) {
    static const std::regex range(R"((L\d\d)\.T(\d+) to (L\d\d)\.T(\d+))"), single(R"(L\d\d\.T\d+)");
    std::set<std::string> out;
    std::string rest;
    std::sregex_iterator end;
    for (std::sregex_iterator m(quantity.begin(), quantity.end(), range); m != end; ++m) {
        if ((*m)[1] != (*m)[3]) continue;  // a range within one lab only
        const int from = std::stoi((*m)[2]), to = std::stoi((*m)[4]);
        for (int k = from; k <= to && k - from < 100; ++k) out.insert((*m)[1].str() + ".T" + std::to_string(k));
    }
    for (std::sregex_iterator m(quantity.begin(), quantity.end(), single); m != end; ++m) out.insert(m->str());
    return out;
}

std::string own_task(const std::string& test_name) {
    const std::string first = test_name.substr(0, test_name.find(' '));
    return is_task_id(first) ? first : "";
}

void attribute_upstream(std::vector<TestResult>& lab_results) {
    // The tasks that fail on their own: in the tasks' order, a task with a failing test of its
    // own that runs no later task's code and whose earlier tasks (lab 05's sums run its L05.T1)
    // do not fail. So a failing L05.T2 test marks L05.T2 only while L05.T1's own tests pass.
    std::set<std::string> failing_alone;
    std::set<std::string> owns;
    for (const TestResult& t : lab_results)
        if (!own_task(t.name).empty()) owns.insert(own_task(t.name));
    for (const std::string& task : owns)  // "L05.T1" < "L05.T2" < ... (one digit a task here)
        for (const TestResult& t : lab_results) {
            if (own_task(t.name) != task || !failed_on_result(t)) continue;
            std::set<std::string> others = tasks_named(t.quantity);
            others.erase(task);
            // A test that also runs a later task's code (lab 05's "L05.T3 tangents of the vase",
            // L05.T1 to L05.T4) may fail for that task's mistake: it says nothing of this one.
            bool later = false;
            for (const std::string& o : others) later = later || o > task;
            if (later) continue;
            bool upstream_fails = false;
            for (const std::string& o : others) upstream_fails = upstream_fails || failing_alone.count(o);
            if (!upstream_fails) failing_alone.insert(task);
        }
    for (TestResult& t : lab_results) {
        if (!failed_on_result(t)) continue;
        const std::set<std::string> tasks = tasks_named(t.quantity);
        if (tasks.size() < 2) continue;
        const std::string own = own_task(t.name);
        std::vector<std::string> upstream;
        for (const std::string& task : tasks)
            if (task != own && failing_alone.count(task)) upstream.push_back(task);
        if (upstream.empty()) continue;
        std::string which;
        for (std::size_t k = 0; k < upstream.size(); ++k)
            which += (k == 0 ? "" : k + 1 == upstream.size() ? " and " : ", ") + upstream[k];
        // What this test's own metric recognised stays, as something seen in its output, not
        // as the likely mistake: that is the earlier task's.
        for (const std::string& d : t.diagnostics) t.metrics.push_back("seen here: " + d);
        t.diagnostics = {"your " + which + " code fails " + (upstream.size() == 1 ? "its own test" : "their own tests") +
                         " too, and this test runs " + (upstream.size() == 1 ? "it" : "them") +
                         ": fix that first; this failure may be only its consequence"};
    }
}

}  // namespace grader
