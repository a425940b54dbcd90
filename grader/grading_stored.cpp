// The run step's use of the stored runs (grader/grading.hpp, "the stored runs"; the store is
// grading_store.hpp): which store a grading uses, the key of a submission's probe run, and the
// batch's cases taken from the store before it runs and stored after it.
#include "grader/grading.hpp"

namespace grader {

std::shared_ptr<const RunStore> open_store(const Work& w, const Options& opt) {
    const Settings& s = w.settings;
    auto off = [](const std::string& why) { return std::make_shared<const RunStore>(RunStore::off(why)); };
    if (opt.public_only || !opt.shipped_reference.empty()) return off("the self-check keeps no runs");
    if (s.run_store == "off") return off("BUMPLAB_RUN_STORE=off");
    // Without isolation student code runs with the grader's reach, and could plant entries
    // that later gradings (a classmate's, the same stub) would believe.
    if (!w.sandbox.isolates()) return off("the sandbox (" + w.sandbox.kind() + ") leaves student code the grader's reach");
    auto store = std::make_shared<const RunStore>(s.run_store.empty() ? fs::path(w.cfg.build_dir) / "grader" / "run-store"
                                                                     : fs::path(s.run_store));
    if (!store->enabled()) std::cerr << "bumplab_grader: warning: " << store->why_off() << "\n";
    else prune_now_and_then(store->dir(), kStoreBytes, std::chrono::hours(1));  // grade-batch prunes at its end too
    return store;
}

std::string file_digest(Work& w, const fs::path& file) {
    {
        std::lock_guard<std::mutex> lock(w.identity_mutex);
        if (const auto it = w.digests.find(file.string()); it != w.digests.end()) return it->second;
    }
    const std::string d = sha256_hex(read_file(file));
    std::lock_guard<std::mutex> lock(w.identity_mutex);
    return w.digests[file.string()] = d;
}

std::string grader_identity(Work& w) {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    const std::string name = "grader:" + self.string();
    {
        std::lock_guard<std::mutex> lock(w.identity_mutex);
        if (const auto it = w.digests.find(name); it != w.digests.end()) return it->second;
    }
    // Not a submission's bytes: FNV will do, and it is fast.
    const std::string id = ec ? std::string("unknown") : hex(fnv(read_file(self)));
    std::lock_guard<std::mutex> lock(w.identity_mutex);
    return w.digests[name] = id;
}

std::string run_key(Work& w, const ProbeJob& job) {
    if (!w.store->enabled() || !job.untrusted) return "";
    const LabInfo& lab = *job.lab;
    const Limits lim = probe_limits(w, job);
    KeyBuilder k("bumplab-run-2");
    k.add("grader", grader_identity(w)).add("renderer", renderer_identity(w)).add("build", build_identity(w, lab));
    k.add("sandbox", w.sandbox.kind());
    k.add("limits", std::to_string(lim.cpu_seconds) + " " + std::to_string(lim.wall_seconds) + " " +
                        std::to_string(lim.address_space_bytes) + " " + std::to_string(lim.disk_bytes) + " " +
                        std::to_string(lim.output_keep_bytes));
    k.add("case", job.case_spec.dump());
    for (const auto& e : job.extra_env) k.add("environment", e);
    // The inputs by their bytes: another case's outputs (written anew by the grader) or the
    // reference's, so a case of a later wave is rerun whenever what it was given changed.
    for (const auto& [name, file] : job.inputs) k.add("input " + name, file_digest(w, file));
    // The lab folder's files the probe reads at run time (shaders), and the sources; a case's
    // student_files (the submission's shaders in a run of the reference's code, ProbeJob.lab_files)
    // by the submission's bytes, which that run reads instead of the reference's. Such a run is
    // never the reference cache's (it holds the reference's runs alone), but it is as stored as
    // any run of a submission's code: its key names which file came from where.
    for (const auto& f : lab.files) {
        const auto own = job.lab_files.find(f);
        const fs::path p = own != job.lab_files.end() ? fs::path(own->second) : fs::path(job.lab_dir) / f;
        const std::string digest = fs::is_regular_file(p) ? sha256_hex(read_file(p)) : std::string("none");
        k.add(own != job.lab_files.end() ? "student file " + f : "lab file " + f, digest);
    }
    // Every lab library it loads, as stage_probe picks them: the submission's, else the stub's.
    std::vector<const LabInfo*> loaded = {&lab};
    for (const auto& u : lab.uses)
        for (const auto& other : w.cfg.labs)
            if (other.id == u) loaded.push_back(&other);
    for (const LabInfo* l : loaded) {
        const std::string name = code_library(l->id);
        std::string digest = "none";
        for (const auto& d : job.lib_dirs)
            if (fs::is_regular_file(fs::path(d) / name)) {
                digest = file_digest(w, fs::path(d) / name);
                break;
            }
        k.add("library " + name, digest);
    }
    return k.hex();
}

void take_stored(Work& w, std::vector<ProbeJob>& jobs, std::size_t& gate, Prefetched& done, std::mutex& mutex) {
    if (!w.store->enabled()) return;
    std::vector<ProbeJob> left;
    std::size_t left_gate = SIZE_MAX;
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        const ProbeJob& job = jobs[k];
        const std::string key = run_key(w, job);
        std::optional<RunResult> r;
        if (!key.empty()) {
            std::error_code ec;
            fs::remove_all(job.dir, ec);
            fs::create_directories(job.dir.parent_path(), ec);
            if (w.store->fetch("runs", key, job.dir)) r = batch_result(w, job);
        }
        if (r) {
            std::lock_guard<std::mutex> lock(mutex);
            done[job.dir.string()] = *r;
            std::lock_guard<std::mutex> t(w.timings.mutex);
            w.timings.cases_reused += 1;
            continue;
        }
        if (k >= gate && left_gate == SIZE_MAX) left_gate = left.size();
        left.push_back(job);
    }
    jobs = std::move(left);
    gate = left_gate;
}

int store_runs(Work& w, const std::vector<ProbeJob>& jobs, const Prefetched& done, std::mutex& mutex) {
    if (!w.store->enabled()) return 0;
    if (!w.may_store()) return int(jobs.size());
    int unkept = 0;
    for (const ProbeJob& job : jobs) {
        std::optional<RunResult> r;
        {
            std::lock_guard<std::mutex> lock(mutex);
            if (const auto it = done.find(job.dir.string()); it != done.end()) r = it->second;
        }
        // A limit is the machine's load as much as the code (a case that took 9 s of a 10 s
        // limit here may take 11 s there): such a case, and one that could not start, runs again.
        if (!job.untrusted) continue;
        // A log that names this grading's scratch folder (a child without the jail sees its
        // view there) would name another's when read back: not stored.
        if (!r || (r->verdict != Verdict::ok && r->verdict != Verdict::failed_exit && r->verdict != Verdict::crashed) ||
            r->output.find(w.root.string()) != std::string::npos) {
            ++unkept;
            continue;
        }
        const std::string key = run_key(w, job);
        if (key.empty() || !w.store->put("runs", key, job.dir)) {
            ++unkept;
            continue;
        }
        std::lock_guard<std::mutex> t(w.timings.mutex);
        w.timings.cases_stored += 1;
    }
    return unkept;
}

}  // namespace grader
