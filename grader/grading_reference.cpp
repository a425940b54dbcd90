// The reference's outputs (grader/grading_reference.hpp): the cache's unfinished entries swept,
// the shipped data's index, and the shipped data written (make_reference).
#include "grader/grading_reference.hpp"

namespace grader {

namespace {

// Whether the process `pid` still runs (or may: one that cannot be asked counts as running).
bool process_runs(long pid) {
#ifdef _WIN32
    const HANDLE h = OpenProcess(SYNCHRONIZE, FALSE, DWORD(pid));
    if (!h) return GetLastError() != ERROR_INVALID_PARAMETER;  // no such process: ended
    const bool runs = WaitForSingleObject(h, 0) == WAIT_TIMEOUT;
    CloseHandle(h);
    return runs;
#else
    return ::kill(pid_t(pid), 0) == 0 || errno != ESRCH;
#endif
}

}  // namespace

void sweep_unfinished(const fs::path& cache) {
    std::error_code ec;
    for (auto lab = fs::directory_iterator(cache, ec); !ec && lab != fs::directory_iterator(); lab.increment(ec)) {
        std::error_code ec2;
        for (auto e = fs::directory_iterator(lab->path(), ec2); !ec2 && e != fs::directory_iterator(); e.increment(ec2)) {
            const std::string name = e->path().filename().string();
            const auto at = name.rfind(".tmp.");
            if (at == std::string::npos) continue;
            const std::string pid = name.substr(at + 5);
            if (pid.empty() || pid.size() > 9 || !std::all_of(pid.begin(), pid.end(), ::isdigit)) continue;
            if (process_runs(std::stol(pid))) continue;  // its grader still runs
            std::error_code ec3;
            fs::remove_all(e->path(), ec3);
        }
    }
}

std::string shipped_key(const RubricTest& t) {
    return "case-" + hex(fnv(t.spec.at("case").dump()));
}

json shipped_index(const fs::path& dir) {
    // Each lab's own index (DIR/NN-topic/index.json), gathered as {"labs": {folder: tests}}; a
    // lab whose index is missing or not JSON has no entry (its tests then have no data).
    json index = {{"labs", json::object()}};
    std::error_code ec;
    for (auto lab = fs::directory_iterator(dir, ec); !ec && lab != fs::directory_iterator(); lab.increment(ec)) {
        try {
            const json one = json::parse(read_file(lab->path() / "index.json"));
            if (one.value("lab", "") == lab->path().filename().string() && one.at("tests").is_object())
                index["labs"][lab->path().filename().string()] = one.at("tests");
        } catch (const std::exception&) {
        }
    }
    return index;
}

std::string shipped_folder(const json& index, const LabInfo& lab, const RubricTest& t) {
    // A folder name that is not one make_reference writes (a path, a dot), or not this case's,
    // counts as no entry.
    try {
        const json& labs = index.at("labs");
        if (!labs.contains(lab.folder) || !labs.at(lab.folder).contains(t.name)) return "";
        const std::string folder = labs.at(lab.folder).at(t.name).get<std::string>();
        if (folder.rfind("case-", 0) != 0 || folder.find_first_not_of("case-0123456789abcdef") != std::string::npos) return "";
        // Data made for another version of the test's case is stale: none.
        return folder == shipped_key(t) ? folder : "";
    } catch (const std::exception&) {
        return "";
    }
}

int make_reference(Work& w, const fs::path& out_dir) {
    const Config& cfg = w.cfg;
    ReferenceRuns ref{w, {}, fs::path(cfg.build_dir) / "grader" / "reference-cache"};
    // The folder is replaced whole: only one that holds reference data (or nothing) is.
    // (An index.json at the top is the layout before each lab had its own.)
    if (fs::exists(out_dir) && !fs::is_empty(out_dir) && shipped_index(out_dir).at("labs").empty() &&
        !fs::exists(out_dir / "index.json"))
        throw bumplab::Error(out_dir.string() + " is not reference data (it has files but no lab's index.json), so it is not replaced",
                             "give ./bumplab reference a new or empty folder, or grader/reference");
    // Written beside the target and renamed over it, so a failed run leaves the old data whole.
    const fs::path tmp = out_dir.string() + ".tmp." + std::to_string(bumplab::process_id());
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    int tests = 0, folders = 0;
    // NN-topic/index.json: the lab's self-checked tests and their folders, for the self-check
    // and the tools that pick the data (tools/student-kit/make_kit.py), so that which tests the
    // self-check runs and where their data is are decided here only (self_checkable,
    // shipped_key). One per lab: a new lab's data is a folder of its own.
    for (const auto& lab : cfg.labs) {
        json index = {{"about", "the self-check's tests of this lab and their folders (one per distinct probe case), "
                                "written by bumplab_grader reference"},
                      {"lab", lab.folder},
                      {"tests", json::object()}};
        struct Shipped {
            ProbeRun run;                 // the case's reference run, made for its first test
            json case_spec;               // the case it answers
            std::set<std::string> reads;  // the outputs its tests' comparisons read
        };
        std::map<std::string, Shipped> folders_of_lab;  // by shipped_key
        for (const auto& t : load_rubric(lab)) {
            if (!self_checkable(t)) continue;
            const std::string key = shipped_key(t);
            index["tests"][t.name] = key;
            auto [it, first] = folders_of_lab.try_emplace(key);
            if (first) {
                it->second.run = ref.get(lab, t, {});
                if (!it->second.run.ok) throw bumplab::Error(lab.folder + ": " + t.name + ": " + it->second.run.verdict);
                it->second.case_spec = t.spec.at("case");
            }
            const auto wanted = grader::reference_outputs_read(t.spec.at("compare"));
            it->second.reads.insert(wanted.begin(), wanted.end());
            ++tests;
        }
        for (const auto& [key, shipped] : folders_of_lab) {
            const std::set<std::string>& names = shipped.reads;
            const fs::path src = shipped.run.dir / "out", dst = tmp / lab.folder / key / "out";
            fs::create_directories(dst);
            json manifest = json::parse(read_file(src / "manifest.json"));
            json kept = json::object();
            for (const auto& name : names) {
                if (!manifest.at("outputs").contains(name))
                    throw bumplab::Error(lab.folder + ": the reference's run of " + key + " wrote no output '" + name + "'",
                                         "check the rubric's compare spec against the probe's outputs");
                const json& o = manifest.at("outputs").at(name);
                kept[name] = o;
                const std::string file = o.at("file").get<std::string>();
                if (o.value("type", "") == "png")  // the probe wrote it fast: small, for git
                    bumplab::write_png((dst / file).string(), bumplab::read_png((src / file).string()));
                else
                    fs::copy_file(src / file, dst / file);
            }
            manifest["outputs"] = kept;
            // The case it answers, so that the folder says what made it (and no two are alike).
            manifest["case"] = shipped.case_spec;
            manifest["lab"] = lab.folder;
            write_text(dst / "manifest.json", manifest.dump(1) + "\n");
            ++folders;
        }
        fs::create_directories(tmp / lab.folder);
        write_text(tmp / lab.folder / "index.json", index.dump(2) + "\n");
    }
    fs::remove_all(out_dir);
    fs::rename(tmp, out_dir);
    std::cout << tests << " self-checked tests, " << folders << " distinct cases: reference data written to "
              << out_dir.string() << "\n";
    return 0;
}

}  // namespace grader
