// Grading, step 1 of 4: the plan (grader/grading_plan.hpp).
#include "grader/grading_plan.hpp"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>

#include "framework/parallel.hpp"

namespace grader {

using nlohmann::json;

std::map<std::string, std::string> run_folders(const std::vector<RubricTest>& tests) {
    std::map<std::string, std::string> run_folder, first;  // first: run_with + case -> folder
    for (const RubricTest& t : tests)
        run_folder[t.name] = first.emplace(t.run_with + "\n" + t.spec.at("case").dump(), slug(t.name)).first->second;
    return run_folder;
}

bool given_reference_data(const RubricTest& t) {
    const json inputs = t.spec.at("case").value("inputs", json::object());
    for (const auto& [name, from] : inputs.items())
        if (!from.is_object() || from.value("from", "") != "submission") return true;
    return false;
}

ViewGroups group_views(const std::vector<RubricTest>& tests, const std::map<std::string, std::string>& run_folder,
                       bool enabled) {
    ViewGroups g;
    if (!enabled) return g;
    static const std::set<std::string> view_keys = {"size", "toggles", "camera", "time"};
    std::map<std::string, std::vector<const RubricTest*>> by_key;  // what init sees -> its cases
    std::vector<std::string> keys;                                  // in the rubric's order
    std::set<std::string> seen;
    for (const RubricTest& t : tests) {
        const json& c = t.spec.at("case");
        if (c.value("kind", "") != "render" || !seen.insert(run_folder.at(t.name)).second) continue;
        const json p = c.value("params", json::object());
        bool viewable = p.is_object();
        for (const auto& [k, v] : p.items()) viewable = viewable && (k == "params" || view_keys.count(k));
        if (!viewable) continue;  // something init reads that a view cannot carry: a run of its own
        const std::string key = t.run_with + "\n" + c.value("inputs", json::object()).dump() + "\n" +
                                p.value("params", json::object()).dump();
        if (!by_key.count(key)) keys.push_back(key);
        by_key[key].push_back(&t);
    }
    for (const std::string& key : keys) {
        const auto& members = by_key.at(key);
        if (members.size() < 2) continue;
        const json& first = members.front()->spec.at("case");
        const std::string folder = "views-" + run_folder.at(members.front()->name);
        json params = {{"views", json::array()}};
        if (first.at("params").contains("params")) params["params"] = first.at("params").at("params");
        // The limits of one case: a group of healthy views takes a fraction of one case's, and
        // a group that fails is made again view by view (each with its own limits), so a
        // hostile view costs one limit more than it would alone, not one per view.
        double cpu = 0, wall = 0;
        for (std::size_t k = 0; k < members.size(); ++k) {
            const json& c = members[k]->spec.at("case");
            json view = json::object();
            for (const auto& [name, v] : c.at("params").items())
                if (view_keys.count(name)) view[name] = v;
            params["views"].push_back(view);
            cpu = std::max(cpu, c.value("cpu_seconds", 10.0));
            wall = std::max(wall, c.value("wall_seconds", 20.0));
            g.of[run_folder.at(members[k]->name)] = {folder, int(k)};
        }
        json c = {{"kind", "render"}, {"params", params}, {"cpu_seconds", cpu}, {"wall_seconds", wall}};
        if (first.contains("inputs")) c["inputs"] = first.at("inputs");
        g.cases[folder] = c;
    }
    return g;
}

std::vector<int> waves(const std::vector<RubricTest>& tests, const std::set<std::string>& at_hand) {
    std::vector<int> wave(tests.size(), 0);
    for (bool changed = true; changed;) {
        changed = false;
        for (std::size_t i = 0; i < tests.size(); ++i) {
            std::vector<std::string> after;  // the tests whose outputs this one reads
            const json inputs = tests[i].spec.at("case").value("inputs", json::object());  // kept alive
            for (const auto& [name, from] : inputs.items())
                if (!(from.value("from", "") == "reference" && at_hand.count(from.value("test", ""))))
                    after.push_back(from.value("test", ""));
            for (const auto& name : after)
                for (std::size_t k = 0; k < tests.size(); ++k)
                    if (tests[k].name == name && wave[i] <= wave[k] && wave[k] < int(tests.size())) {
                        wave[i] = wave[k] + 1;
                        changed = true;
                    }
        }
    }
    return wave;
}

std::vector<DealtBatch> deal(std::size_t size, std::size_t gated, int jobs) {
    const std::size_t n = std::min<std::size_t>(std::size_t(std::max(1, jobs)), size + gated);
    std::vector<DealtBatch> out(n);
    for (std::size_t b = 0; b < n; ++b) {
        for (std::size_t k = b; k < size; k += n) out[b].cases.push_back(k);
        for (std::size_t k = b; k < gated; k += n) out[b].gated.push_back(k);
    }
    return out;
}

void run_when_ready(std::size_t n, const std::vector<std::vector<std::size_t>>& after, int threads,
                    const std::function<void(std::size_t)>& body) {
    for (std::size_t i = 0; i < n && i < after.size(); ++i)
        for (std::size_t k : after[i])
            if (k >= i) throw std::invalid_argument("run_when_ready: task " + std::to_string(i) + " waits for task " + std::to_string(k) + ", not an earlier one");
    std::mutex mutex;
    std::condition_variable ended;
    std::vector<char> started(n, 0), done(n, 0);
    std::size_t failed = n;
    std::exception_ptr failure;
    const auto ready = [&](std::size_t i) {
        if (i >= after.size()) return true;
        return std::all_of(after[i].begin(), after[i].end(), [&](std::size_t k) { return done[k] != 0; });
    };
    bumplab::parallel_for(std::size_t(std::max(1, threads)), unsigned(std::max(1, threads)), [&](std::size_t, std::size_t) {
        std::unique_lock<std::mutex> lock(mutex);
        for (;;) {
            std::size_t next = n;
            bool left = false;
            for (std::size_t i = 0; i < n && next == n; ++i)
                if (!started[i]) left = true, next = ready(i) ? i : n;
            if (!left) return;
            if (next == n) {  // every task left waits for one that runs now
                ended.wait(lock);
                continue;
            }
            started[next] = 1;
            lock.unlock();
            std::exception_ptr e;
            try {
                body(next);
            } catch (...) {
                e = std::current_exception();
            }
            lock.lock();
            done[next] = 1;
            if (e && next < failed) failed = next, failure = e;
            ended.notify_all();
        }
    });
    if (failure) std::rethrow_exception(failure);
}

}  // namespace grader
