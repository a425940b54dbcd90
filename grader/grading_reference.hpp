// The reference runs of a lab's tests (grader/grading_reference.cpp): the shipped data of
// the self-check (grader/reference/, written by make_reference), or the reference cache
// (computed from solutions/, by a hash of what makes them), shared by graders side by side.
//
//   grader::ReferenceRuns ref{work, "", build / "grader" / "reference-cache"};
//   const grader::ProbeRun r = ref.get(lab, test, {});   // cached, or run now and cached
#pragma once
#include "grader/grading.hpp"

namespace grader {

// The shipped reference data (grader/reference/, written by make_reference): a folder per lab,
// and in it one folder per distinct probe case of the self-checked tests, named by the case's
// hash (shipped_key), with only the outputs their comparisons read; the lab's index.json maps
// each test to its folder.
std::string shipped_key(const RubricTest& t);
// Every DIR/NN-topic/index.json, gathered as {"labs": {folder: {test: case folder}}}; a lab
// whose index is missing or not JSON has none (its tests then have no data).
json shipped_index(const fs::path& dir);
// The folder of a test's data under DIR/LAB, from the index; "" when it has none.
std::string shipped_folder(const json& index, const LabInfo& lab, const RubricTest& t);

// The reference outputs of one test: from the shipped data (check), or computed from
// solutions/ and cached by a hash of the solution files, the probe and its scenes' files, the
// case and the renderer.
// Removes the cache's unfinished entries (DIR.tmp.PID, grader/grading.hpp's ReferenceRuns::job)
// left by a grader that was killed: those whose process is gone.
void sweep_unfinished(const fs::path& cache);

struct ReferenceRuns {
    Work& w;
    fs::path shipped;  // non-empty: use grader/reference data only
    fs::path cache;
    const Config& cfg = w.cfg;
    json index = shipped.empty() ? json() : shipped_index(shipped);  // read once, before the threads
    bool swept = (sweep_unfinished(cache), true);

    // The cache entry of a test's reference run (its key: the renderer, the probe and what it
    // loads and reads (build_identity), the case, the solution's files and the inputs' bytes).
    fs::path dir_for(const LabInfo& lab, const RubricTest& t, const std::map<std::string, std::string>& inputs) const {
        std::string key = renderer_identity(w) + build_identity(w, lab) + t.spec.at("case").dump();
        for (const auto& f : lab.files) key += read_file(fs::path(cfg.source_dir) / "solutions" / lab.folder / f);
        for (const auto& [k, v] : inputs) key += k + read_file(v);
        return cache / lab.folder / (slug(t.name) + "-" + hex(fnv(key)));
    }

    // Whether get() would run the reference's probe (no usable cache entry).
    bool needs_run(const LabInfo& lab, const RubricTest& t, const std::map<std::string, std::string>& inputs) const {
        return shipped.empty() && !fs::exists(dir_for(lab, t, inputs) / "out" / "manifest.json");
    }

    // The run that makes the entry DIR: in a private folder, renamed into place.
    ProbeJob job_in(const LabInfo& lab, const RubricTest& t, const std::map<std::string, std::string>& inputs,
                    const fs::path& dir) const {
        const fs::path tmp = dir.string() + ".tmp." + std::to_string(bumplab::process_id());
        return ProbeJob{&lab, t.spec.at("case"), cfg.source_dir + "/solutions/" + lab.folder, {cfg.solution_lib_dir}, inputs, tmp, {}, false, {}};
    }

    // Graders side by side (a class graded two at a time, ctest -j) often lack the same entry
    // at once (a cold cache: the first submissions, a fresh build's tests). Each entry has a
    // lock file beside it (DIR.lock, flock): the grading that makes an entry holds its lock
    // from the moment it puts the run into a batch (claim) until the entry is in place
    // (settle), and one that wants an entry another holds waits for it in get() and then reads
    // it, instead of making it a second time. A claim is held only while this grading's own
    // batches run, which wait for nothing, so no two gradings wait for each other. The kernel
    // drops the locks of a grader that dies.
    std::mutex claims_mutex{};
    struct Claim {
        fs::path entry;
        int fd;  // its lock's descriptor (-1: none could be made)
    };
    std::map<std::string, Claim> claims{};  // by the claimed run's folder (job().dir), this grading's

    // On Windows the lock is LockFileEx's on the file's first byte (also dropped by the system
    // with the handle, when the file is closed or the grader dies).
    static int lock_entry(const fs::path& dir, bool wait) {
#ifdef _WIN32
        const int fd = ::_wopen(bumplab::path_from_utf8(dir.string() + ".lock").c_str(), _O_RDWR | _O_CREAT | _O_NOINHERIT | _O_BINARY,
                                _S_IREAD | _S_IWRITE);
        if (fd < 0) return -1;
        OVERLAPPED first{};
        if (!LockFileEx(reinterpret_cast<HANDLE>(_get_osfhandle(fd)), LOCKFILE_EXCLUSIVE_LOCK | (wait ? 0 : LOCKFILE_FAIL_IMMEDIATELY),
                        0, 1, 0, &first)) {
            ::close(fd);
            return -2;
        }
#else
        const int fd = ::open((dir.string() + ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0) return -1;  // no lock (a read-only cache folder): the entry is made anyway
        while (::flock(fd, wait ? LOCK_EX : LOCK_EX | LOCK_NB) != 0) {
            if (errno == EINTR) continue;
            ::close(fd);
            return -2;  // held by another grading
        }
#endif
        return fd;
    }

    // Called when a wave's batches are made: the run to put in them when the cache lacks the
    // entry and no grading makes it yet (none: it is cached, another grading is making it, or
    // this one already is). The entry is this grading's to make until settle().
    std::optional<ProbeJob> claim(const LabInfo& lab, const RubricTest& t, const std::map<std::string, std::string>& inputs) {
        if (!shipped.empty()) return std::nullopt;
        const fs::path dir = dir_for(lab, t, inputs);
        if (fs::exists(dir / "out" / "manifest.json")) return std::nullopt;
        ProbeJob run = job_in(lab, t, inputs, dir);
        std::lock_guard<std::mutex> lock(claims_mutex);
        if (claims.count(run.dir.string())) return std::nullopt;
        std::error_code ec;
        fs::create_directories(dir.parent_path(), ec);  // where it cannot, no lock (lock_entry)
        const int fd = lock_entry(dir, false);
        if (fd == -2) return std::nullopt;
        if (fs::exists(dir / "out" / "manifest.json")) {  // made meanwhile
            if (fd >= 0) ::close(fd);
            return std::nullopt;
        }
        claims[run.dir.string()] = {dir, fd};
        return run;
    }

    // After the batches: each claimed entry whose run ended well is put in place, and its
    // lock released (a failed run is left to get(), which reports it).
    void settle(const ProbeJob& job, const Prefetched& done) {
        Claim c;
        {
            std::lock_guard<std::mutex> lock(claims_mutex);
            const auto it = claims.find(job.dir.string());
            if (it == claims.end()) return;
            c = it->second;
            claims.erase(it);
        }
        if (done.count(job.dir.string())) {
            const ProbeRun pr = run_probe(w, job, &done);
            if (pr.ok) put_in_place(pr.dir, c.entry);
        }
        if (c.fd >= 0) ::close(c.fd);
    }

    static void put_in_place(const fs::path& tmp, const fs::path& dir) {
        std::error_code ec;
        fs::rename(tmp, dir, ec);
        if (ec) fs::remove_all(tmp, ec);  // another grader was first: its entry is the same
    }

    ProbeRun get(const LabInfo& lab, const RubricTest& t, const std::map<std::string, std::string>& inputs,
                 const Prefetched* done = nullptr) {
        if (!shipped.empty()) {
            ProbeRun pr;
            const std::string folder = shipped_folder(index, lab, t);
            pr.dir = shipped / lab.folder / folder;
            pr.outputs = std::make_shared<const grader::ProbeOutputs>(
                folder.empty() ? grader::ProbeOutputs{{}, "grader/reference/" + lab.folder + "/index.json has no entry for this test's case", ""}
                               : grader::read_outputs((pr.dir / "out").string()));
            pr.ok = pr.outputs->error.empty();
            pr.verdict = pr.ok ? "" : "the shipped reference data is missing or broken: " + pr.outputs->error +
                                           " (regenerate it with ./bumplab reference)";
            return pr;
        }
        const fs::path dir = dir_for(lab, t, inputs);
        auto cached = [&](ProbeRun& pr) {
            if (!fs::exists(dir / "out" / "manifest.json")) return false;
            pr.dir = dir;
            pr.outputs = std::make_shared<const grader::ProbeOutputs>(grader::read_outputs((dir / "out").string()));
            pr.ok = pr.outputs->error.empty();
            return pr.ok;
        };
        ProbeRun pr;
        if (cached(pr)) return pr;
        // Not there: wait for the grading that makes it, if one does, and look again.
        std::error_code ec;
        fs::create_directories(dir.parent_path(), ec);
        const int fd = lock_entry(dir, true);
        if (cached(pr)) {
            if (fd >= 0) ::close(fd);
            return pr;
        }
        // Computed in a private folder and renamed into place, so graders running side by side
        // (a batch, ctest -j) never see half an entry.
        pr = run_probe(w, job_in(lab, t, inputs, dir), done);
        const fs::path tmp = pr.dir;
        if (!pr.ok) {
            if (fd >= 0) ::close(fd);
            pr.verdict = "the reference itself failed (" + pr.verdict + "): " + pr.log;
            fs::remove_all(tmp);
            return pr;
        }
        put_in_place(tmp, dir);
        if (fd >= 0) ::close(fd);
        pr.dir = dir;
        pr.outputs = std::make_shared<const grader::ProbeOutputs>(grader::read_outputs((dir / "out").string()));
        pr.ok = pr.outputs->error.empty();
        return pr;
    }
};


// Runs every self-checked test's reference case from solutions/ and writes the shipped
// reference data for the students' self-check into DIR: one folder per distinct case, with
// the outputs the comparisons read (reference_outputs_read) and a manifest of those only.
int make_reference(Work& w, const fs::path& out_dir);

}  // namespace grader
