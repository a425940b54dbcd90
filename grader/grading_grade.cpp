#include "grader/grading.hpp"

#include <atomic>
#include <functional>
#include <numeric>

#include "grader/attribution.hpp"
#include "grader/given_code.hpp"
#include "grader/grading_reference.hpp"
#include "grader/grading_score.hpp"

namespace grader {

bool selected(const Options& o, const LabInfo& lab) {
    return o.labs.empty() || o.labs.count(lab.id) || o.labs.count(lab.folder);
}

namespace {

// A report's picture: a copy of the PNG file `png` where there is one, else `image` encoded.
void report_picture(const fs::path& dst, const std::string& png, const bumplab::Image& image) {
    std::error_code ec;
    const fs::path tmp = dst.string() + ".tmp";
    if (!png.empty() && fs::copy_file(png, tmp, fs::copy_options::overwrite_existing, ec) && !ec) {
        fs::rename(tmp, dst, ec);
        if (!ec) return;
    }
    fs::remove(tmp, ec);
    bumplab::write_png(dst.string(), image, bumplab::PngSpeed::fast);
}

// The heat map of two identical pictures (all black), encoded once per size.
void write_black_png(const fs::path& dst, int width, int height) {
    static std::mutex mutex;
    static std::map<std::pair<int, int>, std::vector<std::uint8_t>> encoded;
    std::vector<std::uint8_t> bytes;
    {
        std::lock_guard<std::mutex> lock(mutex);
        auto it = encoded.find({width, height});
        if (it == encoded.end())
            it = encoded.emplace(std::pair{width, height},
                                 bumplab::encode_png(bumplab::Image(width, height, 3), bumplab::PngSpeed::fast)).first;
        bytes = it->second;
    }
    bumplab::write_file_atomic(dst.string(), bytes.data(), bytes.size());
}

}  // namespace

namespace {

// Grading, step 2 of 4: run. One lab's grading, wave by wave: the wave's probe runs are made
// ahead in batches (the references the cache lacks, then the submission's), then each test of
// the wave is judged on its runs (score_test, grading_score.hpp) and its pictures written for
// the report. The plan (run folders, views, waves, batches) is grading_plan.hpp's.
class LabGrading {
public:
    // `tests`: the lab's rubric, as load_rubric read it; `compile_error`: its compile's words,
    // "" when it compiled.
    LabGrading(Work& w, const Options& opt, const Stage& st, ReferenceRuns& ref, std::mutex& mutex, const LabInfo& lab,
               std::vector<RubricTest> tests, std::string compile_error, int jobs, const fs::path& out)
        : w(w), cfg(w.cfg), opt(opt), st(st), ref(ref), mutex(mutex), lab(lab), jobs(jobs), work(w.root), out(out),
          tests(std::move(tests)), compile_error(std::move(compile_error)) {}

    std::vector<TestResult> grade();

private:
    Work& w;
    const Config& cfg;
    const Options& opt;
    const Stage& st;
    ReferenceRuns& ref;
    std::mutex& mutex;  // guards the maps of finished runs below (shared by the labs graded side by side)
    const LabInfo& lab;
    const int jobs;
    const fs::path work, out;

    std::vector<RubricTest> tests;
    const std::string compile_error;
    std::map<std::string, ProbeRun> student_runs, reference_runs;  // by test name
    std::vector<std::string> student_libs;
    // data_is_the_references, by test: the files are compared once (under `mutex`).
    std::map<std::string, std::optional<std::map<std::string, std::string>>> compared;
    std::map<std::string, std::string> run_folder;  // test name -> the folder of its run
    ViewGroups views;
    Prefetched done;  // the runs made ahead in batches
    // A run that two tests share is made once: the second test waits for the first's.
    std::map<std::string, std::shared_future<ProbeRun>> shared_runs;  // by folder, under `mutex`
    std::set<std::string> at_hand;  // reference outputs read before the first wave (by test)
    std::atomic<int> unkept{0};     // the submission's runs not in the store (run alone, or a limit's)

    using Inputs = std::map<std::string, std::string>;
    void publish(std::map<std::string, ProbeRun>& runs, const std::string& name, const ProbeRun& run) {
        std::lock_guard<std::mutex> lock(mutex);
        runs[name] = run;
    }
    Inputs gather(const RubricTest& t, std::string& missing);
    std::optional<Inputs> compare_with_references(const RubricTest& t, const Inputs& inputs);
    std::optional<Inputs> data_is_the_references(const RubricTest& t, const Inputs& inputs);
    ProbeJob job_in(const RubricTest& t, const json& case_spec, const std::string& folder, const Inputs& inputs) const;
    ProbeJob student_job(const RubricTest& t, const Inputs& inputs) const {
        return job_in(t, t.spec.at("case"), run_folder.at(t.name), inputs);
    }
    ProbeJob first_job(const RubricTest& t, const Inputs& inputs) const;
    ProbeRun run_once(const ProbeJob& job);
    void read_references_at_hand();
    ProbeRun judged_run(const RubricTest& t, const Inputs& inputs);
    TestResult grade_test(const RubricTest& t);
    void write_pictures(const RubricTest& t, const Judged& j, TestResult& r) const;
    std::vector<ProbeJob> make_batches(const std::vector<std::size_t>& todo, std::vector<std::vector<ProbeJob>>& batches,
                                       std::vector<std::size_t>& gates);
    void run_wave(const std::vector<std::size_t>& todo, std::vector<TestResult>& results);
};

// Inputs: another test's output from the reference or from this submission (runs of earlier
// waves, read under the lock); `missing` says what is not there. The reference's own outputs
// are given as its files; the submission's never are: each is written anew from the values
// the grader read and checked (write_input), into a folder of the grader's, so that no file
// the submission's process made (a glTF whose buffer URI names a solution's source, a PNG
// swapped after it was read) reaches another run.
LabGrading::Inputs LabGrading::gather(const RubricTest& t, std::string& missing) {
    Inputs inputs;
    const json wanted_inputs = t.spec.at("case").value("inputs", json::object());
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [name, from] : wanted_inputs.items()) {
        const std::string test = from.at("test"), output = from.at("output");
        const bool theirs = from.at("from") == "reference";
        auto& runs = theirs ? reference_runs : student_runs;
        auto it = runs.find(test);
        if (it == runs.end() || !it->second.ok || !it->second.outputs->items.count(output)) {
            missing = "it needs the output '" + output + "' of \"" + test + "\", which is missing";
            // Why, where it can be told: the run failed (its own test says how), or the
            // mesh's arrays are there but glTF cannot hold them (w not +-1, a zero tangent).
            if (it != runs.end() && !it->second.ok) missing += ": that test's run failed";
            else if (it != runs.end())
                if (const std::string why = grader::why_no_mesh(output, it->second.outputs->items); !why.empty())
                    missing += ": your mesh could not be written as glTF (" + why + ")";
            break;
        }
        const grader::Output& o = it->second.outputs->items.at(output);
        const auto renamed = it->second.renamed.find(output);
        const std::string file = renamed == it->second.renamed.end() ? output : renamed->second;
        if (theirs) {
            inputs[name] = (it->second.dir / "out" / (file + "." + o.type)).string();
            continue;
        }
        const fs::path given = work / "given" / lab.folder / slug(test) / (output + "." + o.type);
        std::error_code ec;
        if (!fs::exists(given, ec)) {
            try {
                fs::create_directories(given.parent_path());
                grader::write_input(o, given.string());
            } catch (const std::exception& e) {
                missing = "it needs the output '" + output + "' of \"" + test + "\", which cannot be used: " + e.what();
                break;
            }
        }
        inputs[name] = given.string();
    }
    return inputs;
}

std::optional<LabGrading::Inputs> LabGrading::compare_with_references(const RubricTest& t, const Inputs& inputs) {
    const json wanted_inputs = t.spec.at("case").value("inputs", json::object());
    Inputs theirs;
    {
        std::lock_guard<std::mutex> lock(mutex);
        for (const auto& [name, from] : wanted_inputs.items()) {
            const auto it = reference_runs.find(from.at("test"));
            const std::string output = from.at("output");
            if (from.at("from") != "submission" || it == reference_runs.end() || !it->second.ok ||
                !it->second.outputs->items.count(output) || it->second.renamed.count(output))
                return std::nullopt;
            theirs[name] = (it->second.dir / "out" / (output + "." + it->second.outputs->items.at(output).type)).string();
        }
    }
    // The values, not the files' bytes: the submission's are re-encoded (gather).
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [name, from] : wanted_inputs.items()) {
        const std::string output = from.at("output");
        const auto mine = student_runs.find(from.at("test"));
        const auto ref_run = reference_runs.find(from.at("test"));
        if (!inputs.count(name) || mine == student_runs.end() || !mine->second.outputs->items.count(output) ||
            mine->second.renamed.count(output) ||
            !grader::same_values(mine->second.outputs->items.at(output), ref_run->second.outputs->items.at(output)))
            return std::nullopt;
    }
    return theirs;
}

// A test run "with the reference" (the reference's code on the submission's data) whose data
// is the reference's own, byte for byte (a correct cube map, normal map or mesh, often): that
// run is the reference's code on the reference's data, kept in the reference cache (its key
// holds the inputs' bytes), so it is not made again for each submission. Returns the
// reference's inputs then, else nothing. Asked when the wave's batches are made and again when
// the test is graded: the files are compared once (by test, under `mutex`).
std::optional<LabGrading::Inputs> LabGrading::data_is_the_references(const RubricTest& t, const Inputs& inputs) {
    // Not for the shipped data: it holds each test's run on the reference's own data only.
    // Nor for a case that runs some of the submission's files (student_files): not the
    // reference's run, whatever its data.
    if (t.run_with != "reference" || inputs.empty() || !ref.shipped.empty() ||
        t.spec.at("case").contains("student_files"))
        return std::nullopt;
    {
        std::lock_guard<std::mutex> lock(mutex);
        if (const auto it = compared.find(t.name); it != compared.end()) return it->second;
    }
    const auto theirs = compare_with_references(t, inputs);
    std::lock_guard<std::mutex> lock(mutex);
    return compared.emplace(t.name, theirs).first->second;
}

// The run that is judged: the submission's code, or for a test run "with the reference", the
// reference's code on the submission's data.
ProbeJob LabGrading::job_in(const RubricTest& t, const json& case_spec, const std::string& folder,
                            const Inputs& inputs) const {
    const fs::path dir = work / "runs" / lab.folder / folder;
    // The reference's code on the submission's data runs with the submission's
    // protections (a uid of its own, the untrusted view): that data is the student's.
    if (t.run_with == "reference") {
        ProbeJob job{&lab, case_spec, cfg.source_dir + "/solutions/" + lab.folder, {cfg.solution_lib_dir}, inputs, dir, {}, true, {}};
        for (const auto& f : case_spec.value("student_files", json::array()))  // the submission's shaders
            job.lab_files[f.get<std::string>()] = (work / "labs" / lab.folder / f.get<std::string>()).string();
        return job;
    }
    return ProbeJob{&lab, case_spec, (work / "labs" / lab.folder).string(), student_libs, inputs, dir, {}, true, {}};
}

// The run a test's case is made in first: its group's, or its own.
ProbeJob LabGrading::first_job(const RubricTest& t, const Inputs& inputs) const {
    const auto member = views.of.find(run_folder.at(t.name));
    if (member == views.of.end()) return student_job(t, inputs);
    return job_in(t, views.cases.at(member->second.group), member->second.group, inputs);
}

ProbeRun LabGrading::run_once(const ProbeJob& job) {
    std::promise<ProbeRun> promise;
    std::shared_future<ProbeRun> result;
    bool mine = false;
    {
        std::lock_guard<std::mutex> lock(mutex);
        auto [it, added] = shared_runs.emplace(job.dir.string(), std::shared_future<ProbeRun>{});
        if (added) it->second = promise.get_future().share();
        result = it->second, mine = added;
    }
    if (mine) {
        try {
            if (job.untrusted && !done.count(job.dir.string())) ++unkept;  // run alone: never stored
            promise.set_value(run_probe(w, job, &done));
        } catch (...) {
            promise.set_exception(std::current_exception());
        }
    }
    return result.get();
}

// The reference's outputs that other tests take as inputs, read now where they are at hand
// (the shipped data, or the cache) and their test takes no inputs itself: a test whose inputs
// are all such waits for no wave.
void LabGrading::read_references_at_hand() {
    for (const RubricTest& t : tests) {
        const json inputs = t.spec.at("case").value("inputs", json::object());  // kept alive
        for (const auto& [name, from] : inputs.items()) {
            const std::string source = from.value("test", "");
            if (from.value("from", "") != "reference" || at_hand.count(source)) continue;
            for (const RubricTest& s : tests)
                if (s.name == source && s.spec.at("case").value("inputs", json::object()).empty() &&
                    !ref.needs_run(lab, s, {})) {
                    const ProbeRun run = ref.get(lab, s, {});
                    if (!run.ok) continue;  // its own test says so, in its wave
                    reference_runs[source] = run;
                    at_hand.insert(source);
                }
        }
    }
}

// The submission's run of test `t` (or the reference's code on its data): the reference's own
// from the cache where the data is the reference's, one view of a shared run, or its own.
ProbeRun LabGrading::judged_run(const RubricTest& t, const Inputs& inputs) {
    if (const auto theirs = data_is_the_references(t, inputs)) return ref.get(lab, t, *theirs, &done);
    const auto member = views.of.find(run_folder.at(t.name));
    if (member == views.of.end()) return run_once(student_job(t, inputs));
    // One view of a shared run: its "render-K" is this test's "render". A run that failed (a
    // crash, a limit, an error) is made again for this view alone, so that each test gets its
    // own verdict and log, as if there were no groups.
    const ProbeRun shared = run_once(first_job(t, inputs));
    const std::string name = "render-" + std::to_string(member->second.view);
    if (!shared.ok || !shared.outputs->items.count(name)) return run_once(student_job(t, inputs));
    ProbeRun student;
    student.ok = true, student.dir = shared.dir, student.log = shared.log;
    grader::ProbeOutputs view;  // this view's picture only
    view.renderer = shared.outputs->renderer;
    view.items = {{"render", shared.outputs->items.at(name)}};
    student.outputs = std::make_shared<const grader::ProbeOutputs>(std::move(view));
    student.renamed = {{"render", name}};
    return student;
}

TestResult LabGrading::grade_test(const RubricTest& t) {
    grader::TestResult r;
    r.name = t.name, r.lab = lab.folder, r.max_score = t.points, r.visibility = t.visibility;
    r.quantity = t.quantity;
    const bool by_reference = t.run_with == "reference";
    // A lab that does not compile is not graded, the reference's runs of its shaders included
    // (student_files): one verdict for the whole lab's code.
    const bool runs_theirs = !by_reference || t.spec.at("case").contains("student_files");
    if (!compile_error.empty() && runs_theirs) {
        r.verdict = "compile error";
        r.log = grader::head_tail(compile_error, 6000);
        r.diagnostics.push_back("your code for this lab does not compile; fix the first error shown");
        return r;
    }
    std::string missing;
    const Inputs inputs = gather(t, missing);
    if (!missing.empty() && !by_reference) {
        r.verdict = "not run";
        r.diagnostics.push_back(missing);
        return r;
    }
    ProbeRun reference;
    if (at_hand.count(t.name)) {
        std::lock_guard<std::mutex> lock(mutex);
        reference = reference_runs.at(t.name);  // read before the first wave
    } else {
        reference = ref.get(lab, t, by_reference ? Inputs{} : inputs, &done);
    }
    publish(reference_runs, t.name, reference);
    if (!reference.ok) {
        r.verdict = "grader error";
        r.log = reference.verdict;
        return r;
    }
    // The reference's code on the submission's data: that data alone is judged.
    if (by_reference && !missing.empty()) {
        r.verdict = "not run";
        r.diagnostics.push_back(missing);
        return r;
    }
    const ProbeRun student = judged_run(t, inputs);
    publish(student_runs, t.name, student);
    if (!student.ok) {
        r.verdict = student.verdict;
        r.log = grader::head_tail(student.log, 4000);
        return r;
    }
    Judged j = score_test(t, lab.folder, *student.outputs, *reference.outputs);
    j.result.quantity = r.quantity;
    if (j.student && j.student->type == "png") write_pictures(t, j, j.result);
    return j.result;
}

// Report: a render test's pictures. The reference's picture is the reference's PNG as its
// probe wrote it (the reference's code, or the shipped data), and so is the submission's when
// it is the same picture; a submission's own file is never copied (its probe ran its code,
// which may have written anything there): it is encoded here anew.
void LabGrading::write_pictures(const RubricTest& t, const Judged& j, TestResult& r) const {
    const Comparison& c = j.comparison;
    const std::string base = "images/" + slug(lab.folder) + "--" + slug(t.name);
    report_picture(out / (base + "-reference.png"), j.reference->path, j.reference->image);
    report_picture(out / (base + "-yours.png"), c.identical ? j.reference->path : "", j.student->image);
    r.image_student = base + "-yours.png";
    r.image_reference = base + "-reference.png";
    if (!c.diff.empty()) {
        if (c.identical) write_black_png(out / (base + "-diff.png"), c.diff.width, c.diff.height);
        else bumplab::write_png((out / (base + "-diff.png")).string(), c.diff, bumplab::PngSpeed::fast);
        r.image_diff = base + "-diff.png";
    }
}

// The wave's probe runs, made ahead: the references the cache lacks, then the submission's
// runs, each tree's cases in `jobs` batches side by side (deal). The submission's cases given
// the reference's data (its cube map, normal map, mesh or rotations, "from": "reference") come
// last in their batch, behind its gate (run_batch): a batch's cases share one jail, and the
// lab's code is loaded in the batch's process before any case, so every case of a batch can
// read every other's inputs and write every other's run folder. Ungated, a submission could
// return the reference's cube map as its own, or copy it over its own test's output once that
// test has run (h-copy-given-input). Among the cases given the reference's data nothing is to
// be gained: each is judged on what its shaders draw with that data. Returns the reference
// runs this grading makes for the cache (claimed).
std::vector<ProbeJob> LabGrading::make_batches(const std::vector<std::size_t>& todo,
                                               std::vector<std::vector<ProbeJob>>& batches, std::vector<std::size_t>& gates) {
    std::vector<ProbeJob> reference_jobs, student_jobs, by_reference_jobs, given_reference_jobs;
    for (std::size_t i : todo) {
        const RubricTest& t = tests[i];
        const bool by_reference = t.run_with == "reference";
        std::string missing;
        const auto inputs = gather(t, missing);
        if (!missing.empty()) continue;
        // A test of a lab that did not compile gets no reference run either (grade_test
        // never asks for it: made here, it would be left in the cache as a .tmp folder).
        if (!compile_error.empty() && !by_reference) continue;
        const auto ref_inputs = by_reference ? Inputs{} : inputs;
        // A reference run the cache lacks: made here unless another grading is making it
        // (claim), whose entry grade_test then waits for.
        if (auto run = ref.claim(lab, t, ref_inputs)) reference_jobs.push_back(std::move(*run));
        if (const auto theirs = data_is_the_references(t, inputs)) {
            if (auto run = ref.claim(lab, t, *theirs)) reference_jobs.push_back(std::move(*run));
            continue;
        }
        auto& group = by_reference ? by_reference_jobs : given_reference_data(t) ? given_reference_jobs : student_jobs;
        ProbeJob job = first_job(t, inputs);
        if (std::none_of(group.begin(), group.end(), [&](const ProbeJob& j) { return j.dir == job.dir; }))
            group.push_back(std::move(job));
    }
    for (auto* group : {&reference_jobs, &by_reference_jobs, &student_jobs}) {
        const std::vector<ProbeJob>* gated = group == &student_jobs ? &given_reference_jobs : nullptr;
        for (const DealtBatch& b : deal(group->size(), gated ? gated->size() : 0, jobs)) {
            batches.emplace_back();
            for (std::size_t k : b.cases) batches.back().push_back((*group)[k]);
            gates.push_back(batches.back().size());
            for (std::size_t k : b.gated) batches.back().push_back((*gated)[k]);
        }
    }
    return reference_jobs;
}

void LabGrading::run_wave(const std::vector<std::size_t>& todo, std::vector<TestResult>& results) {
    std::vector<std::vector<ProbeJob>> batches;
    std::vector<std::size_t> gates;  // each batch's first case given the reference's data
    const std::vector<ProbeJob> claimed = make_batches(todo, batches, gates);
    // A batch that fails as a whole (whatever its cases left) costs nothing but time: its
    // cases are not in `done`, and each runs again on its own.
    parallel_for(batches.size(), jobs, [&](std::size_t k) {
        try {
            take_stored(w, batches[k], gates[k], done, mutex);  // the cases whose run is stored (grading_stored.cpp)
            run_batch(w, batches[k], done, mutex, gates[k]);
            unkept += store_runs(w, batches[k], done, mutex);
        } catch (const std::exception& e) {
            std::cerr << "bumplab_grader: a batch of " << lab.folder << " failed (" << untrusted::line(e.what())
                      << "); its cases run alone\n";
        }
    });
    // The reference's new entries in place, and their locks released, before any test of the
    // wave waits for another grading's.
    for (const ProbeJob& job : claimed) ref.settle(job, done);
    parallel_for(todo.size(), jobs, [&](std::size_t k) {
        const RubricTest& t = tests[todo[k]];
        try {
            results[todo[k]] = grade_test(t);
        } catch (const std::exception& e) {
            // A grader or rubric problem costs this test only, and says so.
            grader::TestResult r;
            r.name = t.name, r.lab = lab.folder, r.max_score = t.points, r.visibility = t.visibility;
            r.quantity = t.quantity;
            r.verdict = "grader error";
            r.log = e.what();
            results[todo[k]] = r;
        }
    });
}

std::vector<TestResult> LabGrading::grade() {
    student_libs = {(work / "lib").string(), cfg.student_lib_dir};
    // Judged before, on the same code, files, rubric and grader: those results (grading_judged.cpp).
    const std::string key = lab_key(w, lab, tests, compile_error);
    if (auto judged = stored_results(w, key, out)) return *judged;
    run_folder = run_folders(tests);
    views = group_views(tests, run_folder, w.settings.views);
    read_references_at_hand();
    // Tests run in waves: a test that takes another test's outputs runs in a later wave than
    // that test (but for the reference's outputs at hand); within a wave, `jobs` probes run
    // side by side.
    const std::vector<int> wave = waves(tests, at_hand);
    std::vector<grader::TestResult> results(tests.size());
    const int last_wave = tests.empty() ? -1 : *std::max_element(wave.begin(), wave.end());
    for (int wave_no = 0; wave_no <= last_wave; ++wave_no) {
        std::vector<std::size_t> todo;
        for (std::size_t i = 0; i < tests.size(); ++i)
            if (wave[i] == wave_no) todo.push_back(i);
        run_wave(todo, results);
    }
    // This lab's runs and results change no more: the diagnostics against a baseline.
    auto output_of = [](const std::map<std::string, ProbeRun>& runs) {
        return [&runs](const std::string& test, const std::string& output) -> const grader::Output* {
            const auto run = runs.find(test);
            if (run == runs.end() || !run->second.ok) return nullptr;
            const auto o = run->second.outputs->items.find(output);
            return o == run->second.outputs->items.end() ? nullptr : &o->second;
        };
    };
    add_baseline_diagnostics(tests, results, output_of(student_runs), output_of(reference_runs));
    // A test that runs an earlier task's failing code says so (grader/attribution.hpp).
    grader::attribute_upstream(results);
    // Given code changed comes before any task's mistake (grader/given_code.hpp).
    if (const auto it = st.given_changed.find(lab.folder); it != st.given_changed.end())
        grader::attribute_given_code(results, it->second, lab.folder);
    if (unkept == 0) store_results(w, key, results, out);
    return results;
}

}  // namespace

// A grading's compiles and its labs' gradings, on `threads` threads (run_when_ready): the
// renderer's identity first (a process of its own, asked once a grading) when `want_identity`,
// then the compiles (the largest sources first: compile_order), then the labs' gradings, the
// labs with most tests first (their gradings are the longest, so the last to end is a short
// one). A lab is graded as soon as its own compile and those of the labs it uses have ended
// (the probe loads their libraries), while the other labs still compile.
void run_labs(Work& w, const std::vector<LabInfo>& labs, const std::vector<std::vector<RubricTest>>& rubrics, int threads,
              bool want_identity, std::chrono::steady_clock::time_point start, const std::function<void(std::size_t)>& compile,
              const std::function<void(std::size_t)>& grade_lab) {
    const std::vector<std::size_t> compiles = compile_order(labs, w.root);
    std::vector<std::size_t> gradings(labs.size());
    std::iota(gradings.begin(), gradings.end(), 0);
    std::stable_sort(gradings.begin(), gradings.end(),
                     [&](std::size_t a, std::size_t b) { return rubrics[a].size() > rubrics[b].size(); });
    const std::size_t first_compile = want_identity ? 1 : 0, first_grading = first_compile + labs.size();
    std::vector<std::size_t> compile_task(labs.size());  // lab -> its compile's task
    for (std::size_t k = 0; k < compiles.size(); ++k) compile_task[compiles[k]] = first_compile + k;
    std::vector<std::vector<std::size_t>> after(first_grading + labs.size());
    for (std::size_t k = 0; k < gradings.size(); ++k) {
        const LabInfo& lab = labs[gradings[k]];
        after[first_grading + k].push_back(compile_task[gradings[k]]);
        for (const auto& u : lab.uses)
            for (std::size_t j = 0; j < labs.size(); ++j)
                if (labs[j].id == u) after[first_grading + k].push_back(compile_task[j]);
    }
    std::atomic<std::size_t> compiles_left{labs.size()};
    if (labs.empty()) w.timings.add("compile", since(start));
    run_when_ready(after.size(), after, threads, [&](std::size_t task) {
        if (task < first_compile) {
            renderer_identity(w);
        } else if (task < first_grading) {
            compile(compiles[task - first_compile]);
            if (--compiles_left == 0) w.timings.add("compile", since(start));  // staging and every compile
        } else {
            grade_lab(gradings[task - first_grading]);
        }
    });
}

grader::Report grade(Work& w, const Options& opt) {
    const Config& cfg = w.cfg;
    const auto start = std::chrono::steady_clock::now();
    grader::Report report;
    report.title = opt.public_only ? std::string("bumplab self-check (public tests)")
                                   : "bumplab: " + fs::path(opt.submission).filename().string();
    const fs::path out = fs::absolute(opt.out);
    fs::create_directories(out / "images");
    std::vector<LabInfo> labs;
    for (const auto& lab : cfg.labs)
        if (selected(opt, lab)) labs.push_back(lab);
    w.store = open_store(w, opt);  // the stored runs: compiles and probe runs (grading_stored.cpp)
    const Stage st = stage_submission(w, labs, fs::absolute(opt.submission), w.root);
    report.ignored_files = st.ignored;
    if (st.taken == 0 && !opt.public_only) {
        const std::string note = "The submission holds none of the files the labs ask for (labs/NN-topic/..., "
                                 "see the handouts): every lab was graded as the shipped stubs.";
        report.notes.push_back(note);
        std::cerr << "bumplab_grader: " << fs::path(opt.submission).string() << ": " << note << "\n";
    }
    // BUMPLAB_REFERENCE_CACHE: another cache folder (./bumplab bench times a cold one).
    ReferenceRuns ref{w, opt.shipped_reference,
                  !w.settings.reference_cache.empty() ? fs::path(w.settings.reference_cache)
                                                      : fs::path(cfg.build_dir) / "grader" / "reference-cache"};
    report.notes.push_back(w.sandbox.note());  // which sandbox: bubblewrap, limits only, or none
    // An instructor grading others' code is told on the terminal, not only in the report (a
    // student's self-check runs the student's own code).
    if (!opt.public_only && w.sandbox.kind() != "bubblewrap")
        std::cerr << "bumplab_grader: warning: " << w.sandbox.note()
                  << " Grade untrusted submissions where bubblewrap works (docs/grader.md, \"The sandbox\").\n";
    std::mutex mutex;  // guards the maps of finished runs of every lab
    // Labs are graded side by side (up to `jobs` at once, each with its share of the jobs):
    // a lab's later waves often hold a case or two, and another lab's cases fill the gap.
    const int lab_threads = std::max(1, std::min<int>(std::max(1, opt.jobs), int(labs.size())));
    const int jobs = std::max(1, std::max(1, opt.jobs) / lab_threads);
    std::vector<std::vector<RubricTest>> rubrics;
    for (const LabInfo& lab : labs) {
        rubrics.emplace_back();
        for (const RubricTest& t : load_rubric(lab))
            if (!opt.public_only || self_checkable(t)) rubrics.back().push_back(t);
    }
    std::vector<std::string> compile_errors(labs.size());
    std::vector<std::vector<grader::TestResult>> lab_results(labs.size());
    run_labs(w, labs, rubrics, std::max(1, opt.jobs), opt.shipped_reference.empty(), start,
             [&](std::size_t k) { compile_errors[k] = compile_staged_lab(w, labs[k], w.root); },
             [&](std::size_t k) {
                 const auto lab_start = std::chrono::steady_clock::now();
                 lab_results[k] = LabGrading(w, opt, st, ref, mutex, labs[k], rubrics[k], compile_errors[k], jobs, out).grade();
                 w.timings.add("lab " + labs[k].id, since(lab_start));
             });
    for (auto& results : lab_results)
        for (auto& r : results) report.tests.push_back(std::move(r));
    report.renderers = grader::renderer_lines(report.tests);
    report.execution_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string full = disk_full(w.root);  // measured before main() removes the scratch folder
    if (!full.empty())
        throw bumplab::Error(full + " after grading: compiles and probes may have failed for want of space, so no verdict is given",
                             "free space there, or grade into a folder on another disk (--out), and grade again");
    return report;
}

}  // namespace grader
