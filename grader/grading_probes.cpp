#include "grader/grading.hpp"

namespace grader {

double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

grader::Limits probe_limits(const Work& w, const ProbeJob& job) {
    grader::Limits lim;
    lim.cpu_seconds = job.case_spec.value("cpu_seconds", 10.0);
    lim.wall_seconds = job.case_spec.value("wall_seconds", 20.0);
    // BUMPLAB_PROBE_LIMITS, for the hostile corpus only
    if (w.settings.probe_cpu > 0) lim.cpu_seconds = w.settings.probe_cpu;
    if (w.settings.probe_wall > 0) lim.wall_seconds = w.settings.probe_wall;
    if (w.settings.probe_memory_mib > 0) lim.address_space_bytes = (long long)(w.settings.probe_memory_mib * (1 << 20));
    return lim;
}

// The files of a lab's folder (scenes/NN-topic/) that its probe reads at run time: shaders,
// pictures and meshes, by an allowlist of their kinds. Everything else there stays out of the
// view: the sources, the rubric (its hidden tests), and the whole instructor-only/ folder (the
// corpus: solution code with one change per entry).
std::vector<std::string> scene_files(const fs::path& dir) {
    static const std::set<std::string> runtime = {".vert", ".frag", ".geom", ".glsl", ".png",
                                                  ".obj", ".gltf", ".glb", ".bin"};
    std::vector<std::string> out;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (it->is_directory(ec) && it->path().filename() == "instructor-only") {
            it.disable_recursion_pending();
            continue;
        }
        if (it->is_regular_file(ec) && runtime.count(it->path().extension().string()))
            out.push_back(fs::relative(it->path(), dir).generic_string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

const std::vector<const char*>& probe_settings() {
    static const std::vector<const char*> settings = {
        "LD_BIND_NOW=1",
        // One rasterizer thread: the pictures are the same with more (calibrate), and the
        // grading's own jobs keep the cores busy.
        "LP_NUM_THREADS=1",
        // No shader cache: Mesa would keep one in $HOME/.cache, and a cache that one run
        // writes and another reads is a way for student code to change the reference's
        // pictures (a batch's cases share one of the batch's own: probe_main.cpp).
        "MESA_SHADER_CACHE_DISABLE=true",
        // llvmpipe without LLVM's optimization passes (Mesa's GALLIVM_PERF=nopt, "to speed up
        // shader compilation"): a probe's shaders are small and its pictures at most 512 x
        // 512, so compiling them was most of a render's CPU (LLVM: 1.0 s of a full grading's
        // 4.3 s). The passes keep IEEE arithmetic (no fast-math), so the pictures are the same
        // bytes: measured on every render of the corpus and the solutions (docs/performance.md).
        // Other drivers ignore it.
        "GALLIVM_PERF=nopt",
    };
    return settings;
}

ProbeStage stage_probe(Work& w, const std::vector<ProbeJob>& jobs, std::size_t gate) {
    const Config& cfg = w.cfg;
    const ProbeJob& first = jobs.front();
    const LabInfo& lab = *first.lab;
    ProbeStage st;
    st.view = w.view("probe-" + lab.id);
    grader::View& v = *st.view;
    st.probe = v.file("probe", lab.probe);
    v.file("lib/" + fs::path(lab.probe_lib).filename().string(), lab.probe_lib);
    std::vector<const LabInfo*> loaded = {&lab};
    for (const auto& u : lab.uses)
        for (const auto& other : cfg.labs)
            if (other.id == u) loaded.push_back(&other);
    for (const LabInfo* l : loaded) {
        const std::string name = code_library(l->id);
        for (const auto& d : first.lib_dirs)
            if (fs::is_regular_file(fs::path(d) / name)) {
                v.file("lib/" + name, fs::path(d) / name);
                break;
            }
        for (const auto& f : scene_files(l->scene_dir)) v.file("scenes/" + l->folder + "/" + f, fs::path(l->scene_dir) / f);
    }
    const fs::path common = fs::path(lab.scene_dir).parent_path() / "common";
    for (const auto& f : scene_files(common)) v.file("scenes/common/" + f, common / f);
    for (const auto& f : lab.files)
        // The files a probe reads at run time (shaders), never the lab's sources: in the
        // reference's runs on a submission's data those are the solution's.
        if (fs::path(f).extension() != ".cpp" && fs::is_regular_file(fs::path(first.lab_dir) / f))
            v.file("lab/" + f, fs::path(first.lab_dir) / f);
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        const ProbeJob& job = jobs[k];
        fs::remove_all(job.dir);
        const std::string run = v.writable("run/" + std::to_string(k), job.dir);
        // The folders above a run folder: passable, not listable, by a fallback student uid.
        // Only the grading's own (SCRATCH/runs/LAB and SCRATCH/runs): a run folder elsewhere
        // (calibrate's, in TMPDIR) would have had /tmp itself made 0711, its sticky bit gone.
        for (fs::path up = job.dir.parent_path(); !w.root.empty() && up != w.root &&
                                                  up.string().rfind(w.root.string() + "/", 0) == 0;
             up = up.parent_path())
            private_folder(up, 0711);
        fs::create_directories(job.dir / "out");
        json inputs = json::object();
        for (const auto& [name, file] : job.inputs) {
            const std::string place = "in/" + std::to_string(k) + "/" + name + fs::path(file).extension().string();
            if (k < gate) {
                inputs[name] = v.file(place, file);
            } else {  // its folder now, so that the jail's permissions cover it; the file later
                fs::create_directories(v.folder() / fs::path(place).parent_path());
                inputs[name] = v.at(place);
                st.gated_inputs.emplace_back(place, file);
            }
        }
        // A case with files of its own (student_files) gets a lab folder of its own: the
        // batch's other cases keep theirs.
        std::string lab_dir = v.at("lab");
        if (!job.lab_files.empty()) {
            const std::string own = "lab-" + std::to_string(k);
            for (const auto& f : lab.files) {
                const auto given = job.lab_files.find(f);
                const fs::path from = given != job.lab_files.end() ? fs::path(given->second) : fs::path(job.lab_dir) / f;
                if (fs::path(f).extension() != ".cpp" && fs::is_regular_file(from)) v.file(own + "/" + f, from);
            }
            lab_dir = v.at(own);
        }
        const json c = {{"kind", job.case_spec.at("kind")}, {"params", job.case_spec.value("params", json::object())},
                        {"lab_dir", lab_dir}, {"inputs", inputs}};
        write_text(job.dir / "case.json", c.dump());
        st.dirs.push_back(run);
        st.untrusted = st.untrusted || job.untrusted;
    }
    // Where the probe's loader finds the libraries (probe_launcher.cpp): LD_LIBRARY_PATH on
    // Linux, BUMPLAB_PROBE_LIBRARIES on Windows.
#ifdef _WIN32
    st.env = windows_path(cfg);
    st.env.insert(st.env.end(), {"BUMPLAB_PROBE_LIBRARIES=" + v.at("lib"), "BUMPLAB_SCENES=" + v.at("scenes")});
#else
    st.env = {"LD_LIBRARY_PATH=" + v.at("lib"), "BUMPLAB_SCENES=" + v.at("scenes")};
#endif
    for (const char* e : probe_settings()) st.env.push_back(e);
    st.env.insert(st.env.end(), first.extra_env.begin(), first.extra_env.end());  // later entries win
    return st;
}

// A probe's view is removed as soon as its run has ended (BUMPLAB_KEEP_WORK=1 keeps it with the
// work folder). Without the jail a view is the folder itself, readable by its child's uid, and
// as root one thread's runs share a uid: a view left in place would let a later run of that
// thread read what an earlier one was given (a batch given the reference's cube map, read by
// the submission's next batch: h-copy-given-input, graded with BUMPLAB_SANDBOX=rlimits).
static void remove_view(const Work& w, const ProbeStage& st) {
    if (w.settings.keep_work) return;
    std::error_code ec;
    fs::remove_all(st.view->folder(), ec);  // the run folders are the host's, not in it
}

std::string blocked_call_verdict(const std::string& log) {
    const std::string marker = "bumplab-blocked: ";
    const auto at = log.find(marker);
    if (at == std::string::npos) return "";
    std::string call = log.substr(at + marker.size(), log.find('\n', at) - at - marker.size());
    call.erase(std::remove_if(call.begin(), call.end(), [](char c) { return !std::isalnum((unsigned char)c) && c != '_' && c != ' ' && c != '(' && c != ')'; }),
               call.end());
    call = call.substr(0, 40);
    std::string what = "made a system call";
    if (call == "execve" || call == "execveat") what = "tried to run a program";
    else if (call == "fork" || call == "vfork") what = "tried to start a process";
    else if (call == "ptrace" || call.rfind("process_vm", 0) == 0) what = "tried to look into another process";
    else if (call == "socket") what = "tried to open a network connection";
    else if (call.rfind("ioctl", 0) == 0) what = "tried to type into a terminal";
    else if (call == "mount" || call == "umount2" || call == "unshare" || call == "setns" || call == "pivot_root" ||
             call == "chroot" || call.rfind("clone", 0) == 0)
        what = "tried to change what it can see (namespaces, mounts)";
    return "your code " + what + " (" + call + "): not allowed while grading";
}

ProbeRun finish_probe(Work& w, const ProbeJob& job, const grader::RunResult& r, const grader::Limits& lim) {
    ProbeRun pr;
    pr.dir = job.dir;
    pr.log = r.output;
    // A call the filter blocked is named as such, whatever the process did next.
    if (const std::string blocked = blocked_call_verdict(r.output); !blocked.empty()) {
        pr.verdict = blocked;
        return pr;
    }
    // Killed by SIGSYS without the line: the filter's signal arrived while signals were
    // blocked (posix_spawn, behind system() and popen(), blocks them all), so the kernel
    // ended the process. Nothing else sends SIGSYS.
#ifdef SIGSYS  // (Linux's filter; Windows has no such signal)
    if (r.verdict == grader::Verdict::crashed && r.signal == SIGSYS) {
        pr.verdict = "your code made a system call that is not allowed while grading (SIGSYS): starting a process "
                     "or a program (system(), popen(), fork()), a network socket, ptrace, namespaces";
        return pr;
    }
#endif
    if (r.verdict != grader::Verdict::ok) {
        pr.verdict = grader::describe(r, lim);
        // libstdc++'s checks (the students' code is compiled with _GLIBCXX_ASSERTIONS): an
        // index past the end of a vector, an image's pixels among them.
        if (r.verdict == grader::Verdict::crashed && r.signal == SIGABRT &&
            r.output.find("__n < this->size()") != std::string::npos)
            pr.verdict = "your code read or wrote past the end of an array (an index out of range: a loop one too long?)";
        if (r.verdict == grader::Verdict::failed_exit && r.exit_code == 3)
            pr.verdict = r.output.find("shader compile error") != std::string::npos
                             ? "compile error: a shader does not compile"
                             : "your code threw an error";
        // Not the student's doing: the probe itself could not be started (a broken build, a
        // sandbox that failed). Named so, and counted, so that a batch grades this one again.
        if (r.verdict == grader::Verdict::could_not_start) pr.verdict = "grader error: the probe " + pr.verdict;
        // The student's doing: the lab's library needs a symbol nothing defines (the loader
        // then exits as a program that could not start would).
        if (r.output.find("symbol lookup error") != std::string::npos ||
            r.output.find("undefined symbol") != std::string::npos)
            pr.verdict = "link error: a function the lab needs is missing (" +
                         untrusted::line(r.output.substr(r.output.find("symbol")).substr(0, 160)) + ")";
        return pr;
    }
    // The submission's outputs count against the grading's cap (untrusted::Caps).
    untrusted::Caps caps;
    if (job.untrusted) caps.spent = &w.outputs_spent;
    pr.outputs = std::make_shared<const grader::ProbeOutputs>(grader::read_outputs((job.dir / "out").string(), caps));
    if (!pr.outputs->error.empty()) {
        pr.verdict = "bad output: " + pr.outputs->error;
        return pr;
    }
    pr.ok = true;
    return pr;
}

// One case in a probe of its own, in a view of its own (removed after).
static grader::RunResult run_alone(Work& w, const ProbeJob& job) {
    const ProbeStage st = stage_probe(w, {job});
    isolation::Child child{{st.probe, "--case", "case.json", "--out", "out"}, st.view.get(), st.dirs[0], st.env,
                           probe_limits(w, job), st.untrusted};
    const grader::RunResult r = w.sandbox.run(child);
    remove_view(w, st);
    std::lock_guard<std::mutex> lock(w.timings.mutex);
    w.timings.cases_alone += 1;
    return r;
}

ProbeRun run_probe(Work& w, const ProbeJob& job, const Prefetched* done) {
    const grader::Limits lim = probe_limits(w, job);
    if (done) {
        const auto it = done->find(job.dir.string());
        if (it != done->end()) return finish_probe(w, job, it->second, lim);
    }
    if (w.stored_only) {  // no child runs in grade-stored: the submission is graded again on its own
        w.needs_run = true;
        ProbeRun pr;
        pr.verdict = "not stored";
        return pr;
    }
    return finish_probe(w, job, run_alone(w, job), lim);
}

ProbeRun run_probe(Work& w, const LabInfo& lab, const json& case_spec, const std::string& lab_dir,
                   const std::vector<std::string>& lib_dirs, const std::map<std::string, std::string>& inputs,
                   const fs::path& dir, const std::vector<std::string>& extra_env) {
    return run_probe(w, ProbeJob{&lab, case_spec, lab_dir, lib_dirs, inputs, dir, extra_env, false, {}});
}

namespace {

// Where a run folder's copy waits while the cases after the gate run: beside it, outside
// everything the jail binds (a view, the run folders).
fs::path gate_copy(const ProbeJob& job) { return job.dir.string() + ".gate"; }

// A batch's gate (run_batch). It opens once every case before it has its status: their run
// folders are copied out of the jail's reach (regular files only: a link is not followed),
// then the later cases' inputs are put in the view, then /bumplab/gate tells the batch to go
// on. A copy or an input that cannot be made (a full disk) keeps the gate shut: no input is
// given, the earlier cases are judged as in any batch, the batch stops for want of progress,
// and the later cases run alone.
class Gate {
public:
    Gate(const std::vector<ProbeJob>& jobs, std::size_t gate, ProbeStage& st)
        : jobs_(jobs), gate_(gate), st_(st), open_(gate == SIZE_MAX) {}

    // The batch's progress (its cases with a status), polled every 10 ms while it runs.
    long progress() {
        long n = 0;
        std::error_code ec;
        std::size_t before = 0;  // of the cases before the gate
        for (std::size_t k = 0; k < jobs_.size(); ++k) {
            const bool ended = fs::exists(jobs_[k].dir / "status.json", ec);
            n += ended;
            before += ended && k < gate_;
        }
        if (!open_ && !failed_ && before == gate_) open();
        return n;
    }

    // After the batch: what the cases before the gate left when it opened is judged, not what
    // their folders hold now. (A gate that never opened: the batch ended before the later
    // cases, which run again alone; the earlier ones are judged as in any batch.)
    void restore() const {
        if (gate_ == SIZE_MAX) return;
        for (std::size_t k = 0; k < gate_; ++k) {
            std::error_code ec;
            if (!open_) {
                fs::remove_all(gate_copy(jobs_[k]), ec);  // a gate that failed: its copies, if any
                continue;
            }
            fs::remove_all(jobs_[k].dir, ec);
            fs::rename(gate_copy(jobs_[k]) / "copy", jobs_[k].dir, ec);
            fs::remove_all(gate_copy(jobs_[k]), ec);
        }
    }

private:
    void open() {
        for (std::size_t k = 0; k < gate_; ++k) {
            std::error_code ec;
            fs::remove_all(gate_copy(jobs_[k]), ec);
            if (!fs::create_directory(gate_copy(jobs_[k]), ec) || !private_folder(gate_copy(jobs_[k]), 0700)) {
                failed_ = true;
                return;
            }
            // Through the untrusted reader: links and special files are left out (never
            // followed, never opened), and a folder past the run's quota is not copied at all.
            if (!untrusted::copy_tree(jobs_[k].dir, "", gate_copy(jobs_[k]) / "copy", 4096, 256ull << 20)) {
                failed_ = true;
                return;
            }
        }
        try {
            for (const auto& [place, file] : st_.gated_inputs) st_.view->file(place, file);
            st_.view->text("gate", "");
            open_ = true;
        } catch (const std::exception&) {
            std::error_code ec;
            for (const auto& [place, file] : st_.gated_inputs) fs::remove(st_.view->folder() / place, ec);
            failed_ = true;
        }
    }

    const std::vector<ProbeJob>& jobs_;
    const std::size_t gate_;
    ProbeStage& st_;
    bool open_, failed_ = false;
};

}  // namespace

// status.json and log.txt come from the batch's process, which ran the lab's code: untrusted,
// and read as such (untrusted::read: no link followed, no FIFO opened, sizes capped).
std::optional<grader::RunResult> batch_result(const Work& w, const ProbeJob& job) {
    const std::optional<BatchStatus> status = read_batch_status(job.dir);
    if (!status) return std::nullopt;
    const grader::Limits lim = probe_limits(w, job);
    // A case that filled its folder past its quota between two looks at the batch's
    // folders, and ended, runs again alone, where the quota stops it whatever the load.
    if (isolation::folder_bytes(job.dir.string()) > lim.disk_bytes) return std::nullopt;
    grader::RunResult r;
    r.wall_seconds = status->wall_seconds;
    r.output = read_log(job.dir, lim.output_keep_bytes);
    grader::classify(r, status->exit_code, status->signal, status->wall_timeout, lim);
    return r;
}

void run_batch(Work& w, const std::vector<ProbeJob>& jobs, Prefetched& done,
               std::mutex& mutex, std::size_t gate) {
    if (jobs.empty()) return;
    if (w.stored_only) {  // no child runs in grade-stored: the submission is graded again on its own
        w.needs_run = true;
        return;
    }
#ifdef _WIN32
    // No fork() on Windows: each case of the batch is a probe of its own, one after another, each
    // with a view of its own (run_alone), judged as a batch's case is. The cases given the
    // reference's data come last, as behind a batch's gate, and share nothing with the others.
    for (const ProbeJob& job : jobs) {
        const grader::RunResult r = run_alone(w, job);
        std::lock_guard<std::mutex> lock(mutex);
        done[job.dir.string()] = r;
    }
    (void)gate;
    return;
#endif
    if (gate == 0 || gate >= jobs.size()) gate = SIZE_MAX;  // all on one side: nothing to wait for
    grader::Limits batch_lim;
    batch_lim.wall_seconds = 5, batch_lim.cpu_seconds = 1, batch_lim.idle_seconds = 0;
    json cases = json::array();
    ProbeStage st = stage_probe(w, jobs, gate);
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        const grader::Limits lim = probe_limits(w, jobs[k]);
        cases.push_back({{"dir", st.dirs[k]}, {"cpu_seconds", lim.cpu_seconds},
                         {"wall_seconds", lim.wall_seconds}, {"memory_bytes", double(lim.address_space_bytes)}});
        batch_lim.wall_seconds += lim.wall_seconds;
        batch_lim.cpu_seconds = std::max(batch_lim.cpu_seconds, lim.cpu_seconds);
        batch_lim.address_space_bytes = std::max(batch_lim.address_space_bytes, lim.address_space_bytes);
        batch_lim.idle_seconds = std::max(batch_lim.idle_seconds, lim.wall_seconds + 5);
    }
    json spec{{"cases", cases}};
    if (gate != SIZE_MAX) spec["gate"] = {{"case", gate}, {"file", st.view->at("gate")}};
    const std::string batch = st.view->text("batch.json", spec.dump());
    Gate g(jobs, gate, st);
    isolation::Child child{{st.probe, "--batch", batch}, st.view.get(), st.dirs[0], st.env, batch_lim, st.untrusted,
                           [&g] { return g.progress(); }};
    w.sandbox.run(child);
    remove_view(w, st);
    g.restore();
    // The cases' shader caches (grader/probe/probe_main.cpp) are gone too when the batch died before
    // removing them: a run folder kept (the reference cache) keeps its outputs only.
    for (const ProbeJob& job : jobs) {
        std::error_code ec;
        fs::remove_all(job.dir / "shader-cache", ec);  // a link is removed, not followed
    }
    {
        std::lock_guard<std::mutex> lock(w.timings.mutex);
        w.timings.batches += 1;
        w.timings.cases_in_batches += int(jobs.size());
    }
    for (const ProbeJob& job : jobs) {
        const std::optional<grader::RunResult> r = batch_result(w, job);
        if (!r) continue;
        std::lock_guard<std::mutex> lock(mutex);
        done[job.dir.string()] = *r;
    }
}

std::string renderer_identity(Work& w) {
    // Asked beside the compiles; the labs' threads read it later.
    std::lock_guard<std::mutex> lock(w.identity_mutex);
    if (!w.renderer.empty()) return w.renderer;
    const fs::path tmp = fs::temp_directory_path() / ("bumplab-grader-info-" + std::to_string(bumplab::process_id()));
    fs::create_directories(tmp);
    // The reference's own executable, no student code: no view, the grader's own uid.
    isolation::Child child{{w.cfg.build_dir + "/bin/lab01" + kProgramSuffix, "--info"}, nullptr, bumplab::utf8_from_path(tmp)};
    child.untrusted = false;
    const grader::RunResult r = w.sandbox.run(child);
    fs::remove_all(tmp);
    // The reference cache's key holds it: the probes' settings too, which a picture may depend on.
    w.renderer = r.output;
    for (const char* e : probe_settings()) w.renderer += std::string("\n") + e;
    return w.renderer;
}

std::string build_identity(Work& w, const LabInfo& lab) {
    const Config& cfg = w.cfg;
    std::lock_guard<std::mutex> lock(w.identity_mutex);
    auto& known = w.builds;
    if (const auto it = known.find(lab.folder); it != known.end()) return it->second;
    std::uint64_t h = fnv(read_file(lab.probe_lib), fnv(read_file(lab.probe)));
    std::set<fs::path> scene_dirs{fs::path(lab.scene_dir), fs::path(lab.scene_dir).parent_path() / "common"};
    std::vector<std::string> ids{lab.id};
    for (const auto& used : lab.uses)
        for (const auto& other : cfg.labs)
            if (other.id == used) ids.push_back(other.id), scene_dirs.insert(other.scene_dir);
    for (const auto& id : ids) h = fnv(read_file(fs::path(cfg.solution_lib_dir) / code_library(id)), h);
    for (const auto& dir : scene_dirs) {
        std::error_code ec;
        std::vector<fs::path> files;
        for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
             it.increment(ec))
            if (it->is_regular_file(ec)) files.push_back(it->path());
        std::sort(files.begin(), files.end());
        for (const auto& f : files) h = fnv(f.filename().string() + read_file(f), h);
    }
    return known[lab.folder] = hex(h);
}

}  // namespace grader
