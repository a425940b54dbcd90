// bumplab_grader: grades a submission against the reference solutions (see docs/grader.md).
//
//   bumplab_grader --config build/grader/config.json grade SUBMISSION --out DIR [--labs 01,02]
//   BUMPLAB_GRADE_SUBMISSION=... BUMPLAB_GRADE_OUT=... bumplab_grader --config ... grade
//                                                      the same, the paths in no command line
//   bumplab_grader --config ... check [LAB] [--reference-data DIR]   the public tests, shipped
//                                                      reference data (grader/reference)
//   bumplab_grader --config ... reference --out DIR    reference data from solutions/
//   bumplab_grader --config ... store clear|prune [MIB]  the stored runs removed (all, or the
//                                                      least used beyond MIB; docs/grader.md)
//   BUMPLAB_GRADE_LIST=FILE bumplab_grader --config ... grade-stored [--jobs N]
//                                                      a class's submissions from their stored
//                                                      runs alone, in one process (grade-batch)
//   bumplab_grader rubric-keys                         the keys a rubric may have (docs/grader.md)
//
// One tangent's trip: the submission's manifest files are staged, each lab is compiled into
// its own shared library (a compile error ends that lab only), the lab's probe runs each test
// case in its own limited process, and the outputs are read back as untrusted data and
// compared with the reference's. Nothing of the student's runs in this process.
#include "grader/grading_reference.hpp"
#include "grader/rubric_schema.hpp"

using namespace grader;

namespace {

// The archive's name in the unpacking's view: a neutral one with the archive's extension, so
// that the child's command line, which every process may read, names no student.
std::string archive_name(const std::string& path) {
    std::string name = fs::path(path).filename().string();
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    for (const char* ext : {".tar.gz", ".tgz", ".zip", ".tar"})
        if (name.size() > std::strlen(ext) && name.compare(name.size() - std::strlen(ext), std::string::npos, ext) == 0)
            return std::string("submission") + ext;
    return "submission";
}

// Refusing to run as asked (a sandbox that keeps no student from another's files, for
// others' code): the instructor's to decide, so exit 2 as for a usage error.
struct UsageError : bumplab::InputError {
    using bumplab::InputError::InputError;
};

int usage() {
    std::cerr << "usage: bumplab_grader --config FILE grade SUBMISSION --out DIR [--labs 01,02] [--no-sandbox]\n"
                 "       bumplab_grader --config FILE grade [--labs 01,02]   (BUMPLAB_GRADE_SUBMISSION, BUMPLAB_GRADE_OUT)\n"
                 "       bumplab_grader --config FILE check [LAB] [--out DIR]\n"
                 "       bumplab_grader --config FILE reference --out DIR\n"
                 "       bumplab_grader --config FILE sandbox      (which sandbox; exit 0 with the jail, 1 without)\n"
                 "       bumplab_grader --config FILE store clear|prune [MIB]   (the stored runs: docs/grader.md)\n"
                 "       bumplab_grader --config FILE grade-stored [--jobs N]   (BUMPLAB_GRADE_LIST: grade-batch's regrade)\n"
                 "       bumplab_grader rubric-keys                (the keys a rubric may have, as docs/grader.md's table)\n";
    return 2;
}

// The command line: the options, the command and its arguments. Throws for a bad option.
struct CommandLine {
    Options opt;
    std::string command;
    std::vector<std::string> positional;
};

CommandLine parse(const std::vector<std::string>& args) {
    CommandLine c;
    Options& opt = c.opt;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= args.size()) throw bumplab::Error(a + " needs a value");
            return args[++i];
        };
        if (a == "--config") opt.config = value();
        else if (a == "--out") opt.out = value();
        else if (a == "--public") opt.public_only = true;
        else if (a == "--no-sandbox") opt.no_sandbox = true;
        else if (a == "--jobs") opt.jobs = std::stoi(value());
        else if (a == "--reference-data") opt.shipped_reference = value();
        else if (a == "--labs") {
            std::stringstream s(value());
            for (std::string l; std::getline(s, l, ',');) opt.labs.insert(l);
        } else if (c.command.empty()) c.command = a;
        else c.positional.push_back(a);
    }
    return c;
}

void say(const std::vector<std::string>& lines) {
    for (const auto& line : lines) std::cerr << "bumplab_grader: " << line << "\n";
}

// The grading's scratch folder, where the sandbox says it may go (struct Work).
fs::path make_scratch(isolation::Sandbox& sandbox, const Config& cfg, const CommandLine& c) {
    std::vector<std::string> trees = {cfg.source_dir, cfg.build_dir};
    if (!c.opt.out.empty()) trees.push_back(fs::absolute(c.opt.out).string());
    if (c.command == "grade" && c.positional.size() == 1) trees.push_back(fs::absolute(c.positional[0]).string());
    std::vector<std::string> said;
    const fs::path temp = sandbox.scratch_place(fs::temp_directory_path(), trees, said);
    say(said);
#ifdef _WIN32
    // (no mkdtemp: a name of the process's id and a count, made if it was not there)
    fs::path made;
    std::error_code ec;
    for (int k = 0; k < 1000 && made.empty(); ++k) {
        const fs::path p = temp / ("bumplab-grade-" + std::to_string(bumplab::process_id()) + "-" + std::to_string(k));
        if (fs::create_directory(p, ec)) made = p;
    }
    if (made.empty())
        throw bumplab::Error("no scratch folder in the temporary folder: " + ec.message(),
                             "make room in " + bumplab::utf8_from_path(fs::temp_directory_path()) + " (or set TEMP)");
    sandbox.scratch_made(made);
    return made;
#else
    std::string tmpl = (temp / "bumplab-grade-XXXXXX").string();
    if (!mkdtemp(tmpl.data()))
        throw bumplab::Error(std::string("no scratch folder in the temporary folder: ") + std::strerror(errno),
                             "make room in " + fs::temp_directory_path().string() + " (or set TMPDIR)");
    sandbox.scratch_made(tmpl);
    return tmpl;
#endif
}

// An archive, unpacked safely (grader/unpack.py) in a sandbox of its own, which sees the
// archive and unpack.py and writes only the unpacked folder: the submission's folder.
std::string unpack(Work& w, const std::string& archive) {
    const auto unpack_start = std::chrono::steady_clock::now();
    const fs::path unpacked = w.root / "unpacked";
    grader::Limits lim;
    lim.cpu_seconds = 60, lim.wall_seconds = 120;
    const std::unique_ptr<View> view = w.view("unpack");
    const std::vector<std::string> cmd = {
        "/usr/bin/python3", view->file("unpack.py", fs::path(w.cfg.source_dir) / "grader" / "unpack.py"),
        view->file("in/" + archive_name(archive), fs::absolute(archive)), view->writable("out", unpacked) + "/submission"};
    const grader::RunResult r = w.sandbox.run({cmd, view.get(), view->at("out"), {}, lim});
    if (r.verdict != grader::Verdict::ok) {
        fs::remove_all(unpacked);  // whatever it unpacked before it was refused
        throw bumplab::Error(archive + ": the archive cannot be used: " + r.output, "submit a .zip or .tar.gz of your labs/ folder");
    }
    std::string submission = (unpacked / "submission").string();
    w.timings.add("unpack", since(unpack_start));
    // A single top-level folder (labs-main/...) is looked into.
    std::vector<fs::path> top;
    for (const auto& e : fs::directory_iterator(submission)) top.push_back(e.path());
    const std::string name = top.size() == 1 ? top[0].filename().string() : "";
    const bool lab_folder = name.size() > 3 && std::isdigit((unsigned char)name[0]) && std::isdigit((unsigned char)name[1]) &&
                            name[2] == '-';
    if (top.size() == 1 && fs::is_directory(top[0]) && !lab_folder) submission = top[0].string();
    return submission;
}

// `grade SUBMISSION`: others' code, graded in a sandbox that keeps it from the instructor's
// files and from the other students' (without one, only when told: docs/grader.md); the
// instructor's trees and the machine's shared folders closed to student code where the sandbox
// does so, before any of it runs, the unpacking of an archive included.
void prepare_grade(Work& w, Options& opt, const std::string& given) {
    opt.submission = given;
    if (!w.sandbox.isolates() && !opt.no_sandbox)
        throw UsageError("grading others' code needs a sandbox that keeps it from your files and from other "
                         "students', and this grader's does not (" + w.sandbox.kind() + ": " + w.sandbox.note() + ")",
                         "grade others' code where the Linux sandbox works (bubblewrap, or as root); to grade "
                         "code you trust anyway, add --no-sandbox");
    fs::create_directories(opt.out);
    std::vector<std::string> said;
    w.sandbox.protect({w.cfg.source_dir, w.cfg.build_dir, fs::absolute(opt.out).string(), fs::absolute(given).string()}, said);
    say(said);
    if (fs::is_regular_file(opt.submission)) opt.submission = unpack(w, opt.submission);
    if (!fs::is_directory(opt.submission))
        throw bumplab::Error(opt.submission + ": not a folder or an archive",
                             "give the submission's folder (holding labs/ or the lab folders), or a .zip / .tar.gz of it");
}

// A path as the student knows it: on Windows its long name (the grader's paths may be short
// names: native_path), with the system's separators; elsewhere as it is.
std::string long_path(const fs::path& p) {
#ifdef _WIN32
    std::wstring full(32768, L'\0');
    const DWORD n = GetLongPathNameW(p.c_str(), full.data(), DWORD(full.size()));
    if (n > 0 && n < full.size()) return bumplab::utf8_from_path(fs::path(full.substr(0, n)).make_preferred());
    return bumplab::utf8_from_path(fs::path(p).make_preferred());
#else
    return p.string();
#endif
}

// The reports of a grading in `out`, and its summary said on `say`. results.json last: it is
// what Gradescope and grade-batch read, so it exists only when the report beside it was
// written in full.
void write_reports(const grader::Report& report, const fs::path& out, std::ostream& say) {
    write_text(out / "report.html", grader::report_html(report, out.string()));
    write_text(out / "results.json", grader::results_json(report));
    say << grader::summary_text(report);
    say << "report: " << long_path(out / "report.html") << "\n";
}

// grade-stored's word for a submission that needs a compile or a probe run (struct Work), or
// an archive's unpacking.
constexpr int kNotStored = 4;
struct NotStored {};

// Grades what `opt` names and writes the reports: exit 0, or 3 where some tests could not be
// judged for reasons of the grader's own (their verdict starts "grader error"; results.json is
// complete and says which).
int grade_and_report(Work& w, Options& opt, bool check, std::ostream& log = std::cout) {
    for (const auto& l : opt.labs) {
        bool known = false;
        for (const auto& lab : w.cfg.labs) known = known || l == lab.id || l == lab.folder;
        if (!known) throw bumplab::Error("no lab '" + l + "' with a grader probe");
    }
    // Every rubric first: a broken one stops grading before anything is compiled.
    for (const auto& lab : w.cfg.labs)
        if (selected(opt, lab)) load_rubric(lab);
    fs::create_directories(opt.out);
    // An earlier run's reports must not outlive a run that fails (a full disk).
    for (const char* stale : {"results.json", "report.html"}) fs::remove(fs::path(opt.out) / stale);
    if (check) {  // (a grading closed them before its unpacking: prepare_grade)
        std::vector<std::string> said;
        w.sandbox.protect({w.cfg.source_dir, w.cfg.build_dir, fs::absolute(opt.out).string()}, said);
        say(said);
    }
    grader::Report report = grade(w, opt);
    if (w.needs_run) return kNotStored;  // (grade-stored) nothing written: graded again on its own
    const auto report_start = std::chrono::steady_clock::now();
    write_reports(report, fs::absolute(opt.out), log);
    w.timings.add("report", since(report_start));
    const Timings& timings = w.timings;
    const json t = {{"seconds", timings.seconds}, {"total", report.execution_time + since(report_start)},
                    {"probe_batches", timings.batches}, {"cases_in_batches", timings.cases_in_batches},
                    {"cases_alone", timings.cases_alone}, {"cases_reused", timings.cases_reused},
                    {"cases_stored", timings.cases_stored}, {"compiles_reused", timings.compiles_reused},
                    {"labs_reused", timings.labs_reused},
                    {"jobs", opt.jobs}};
    write_text(fs::path(opt.out) / "timings.json", t.dump(2) + "\n");
    for (const auto& r : report.tests)
        if (r.verdict.rfind("grader error", 0) == 0) return 3;
    return 0;
}

// Grading failed as a whole: said on stderr, and (Gradescope needs a valid results.json
// whatever happened) in a results.json of one failed test. Exit 2 for the instructor's usage
// errors (a broken rubric, a refused sandbox), else 1.
int failed(const std::exception& e, const Options& opt, std::ostream& log = std::cerr) {
    // The message may name a file of the submission's: shown as text that cannot lie.
    log << "bumplab_grader: " << grader::untrusted::text(e.what()) << "\n";
    const int status = dynamic_cast<const RubricError*>(&e) || dynamic_cast<const UsageError*>(&e) ? 2 : 1;
    if (opt.out.empty()) return status;
    grader::Report r;
    r.title = "bumplab: grading failed";
    grader::TestResult t;
    t.name = "grader", t.lab = "grader", t.verdict = std::string("the grader could not run: ") + e.what();
    t.visibility = "visible";  // the student must see why there is no score
    r.tests.push_back(t);
    const fs::path results = fs::path(opt.out) / "results.json";
    try {
        fs::create_directories(opt.out);
        write_text(results, grader::results_json(r));
    } catch (const std::exception& again) {
        // Not even that fits: then no results.json at all, rather than an old one.
        std::error_code ec;
        fs::remove(results, ec);
        std::cerr << "bumplab_grader: could not write " << results.string() << " either: " << again.what() << "\n";
    }
    return status;
}

// `grade-stored` (grade-batch --regrade, docs/grader.md "Stored runs"): the submissions of the
// list that BUMPLAB_GRADE_LIST names ({"students": [{"submission": PATH, "out": DIR}, ...]},
// the batch's own file, so that no command line names a student), graded in this one process,
// `--jobs` at a time, each as `grade` would (its own scratch folder; OUT/grader.log holds what
// that grader would have printed), but from the stored runs alone: nothing of a submission's is
// compiled or run here. For each, in the order they end, a line "K STATUS" on stdout: K its
// place in the list, STATUS grade's exit status, or 4 where it needs a compile or a probe run
// (its folder then holds nothing of use: the batch grades it with a grader of its own).
int grade_stored(const Config& cfg, const Settings& settings, isolation::Sandbox& sandbox, Work& primer,
                 const CommandLine& c) {
    if (settings.grade_list.empty() || !c.positional.empty() || !c.opt.out.empty()) return usage();
    const json list = json::parse(read_file(settings.grade_list));
    const json& students = list.at("students");
    // What every grading asks and no submission changes, asked once for all.
    grader_identity(primer);
    renderer_identity(primer);
    for (const auto& lab : cfg.labs) build_identity(primer, lab), compile_identity(primer, lab);
    std::mutex out_mutex, prepare_mutex;
    parallel_for(students.size(), std::max(1, c.opt.jobs), [&](std::size_t k) {
        Options opt = c.opt;
        opt.jobs = 1;
        opt.out = students[k].at("out").get<std::string>();
        Work w{cfg, settings, sandbox};
        w.stored_only = true;
        w.renderer = primer.renderer, w.builds = primer.builds, w.digests = primer.digests;
        std::ostringstream said;
        int status = 1;
        CommandLine one = c;  // as grade's: the scratch folder outside this submission and its output
        one.command = "grade", one.opt.out = opt.out, one.positional = {students[k].at("submission").get<std::string>()};
        try {
            // No child runs here (Work::stored_only), the unpacking of an archive neither: the
            // sandbox's scratch folder (the last one made) then serves none.
            if (!fs::is_directory(one.positional[0])) throw NotStored();
            w.root = make_scratch(sandbox, cfg, one);
            {
                std::lock_guard<std::mutex> lock(prepare_mutex);  // the trees closed one grading at a time
                prepare_grade(w, opt, one.positional[0]);
            }
            status = grade_and_report(w, opt, false, said);
        } catch (const NotStored&) {
            status = kNotStored;
        } catch (const std::exception& e) {
            status = w.needs_run ? kNotStored : failed(e, opt, said);
        }
        std::error_code ec;
        if (!w.root.empty() && !settings.keep_work) fs::remove_all(w.root, ec);
        if (status != kNotStored) write_text(fs::path(opt.out) / "grader.log", said.str());
        std::lock_guard<std::mutex> lock(out_mutex);
        std::cout << k << " " << status << std::endl;
    });
    return 0;
}

// `store clear` and `store prune [MIB]` (docs/grader.md, "Stored runs"): the stored runs
// removed, or those used least removed until the store holds at most MIB (default 2048).
int store_command(const Config& cfg, const Settings& settings, const std::vector<std::string>& args) {
    const fs::path dir = settings.run_store.empty() || settings.run_store == "off"
                             ? fs::path(cfg.build_dir) / "grader" / "run-store"
                             : fs::path(settings.run_store);
    if (args.empty() || (args[0] != "clear" && args[0] != "prune") || args.size() > 2 || (args[0] == "clear" && args.size() > 1))
        return usage();
    if (!fs::is_directory(dir)) {
        std::cout << dir.string() << ": no stored runs\n";
        return 0;
    }
    if (args[0] == "clear") {
        std::cout << dir.string() << ": " << clear_store(dir) << " stored runs and compiles removed\n";
        return 0;
    }
    double mib = double(kStoreBytes >> 20);
    if (args.size() == 2) {
        char* end = nullptr;
        mib = std::strtod(args[1].c_str(), &end);
        if (end == args[1].c_str() || *end != '\0' || !(mib >= 0))
            throw UsageError("store prune " + args[1] + ": not a size in MiB", "give a number of MiB, e.g. store prune 2048");
    }
    std::cout << dir.string() << ": " << prune_store(dir, std::uint64_t(mib * (1 << 20)))
              << " stored entries removed (the store holds at most " << mib << " MiB)\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    bumplab::init_console();  // Windows: the messages' UTF-8 (file names) shown as such
    CommandLine c;
    Settings settings;
    try {
        c = parse(std::vector<std::string>(argv + 1, argv + argc));
        // The environment, read once. A class's grader (grader/batch.py) is given the
        // submission and the output folder there, which only its own uid (and root) may read in
        // /proc, instead of on its command line, which every process of the machine may read:
        // student code graded beside it would find its classmates' submissions there.
        settings = read_settings([](const char* name) { return std::getenv(name); });
    } catch (const std::exception& e) {
        std::cerr << "bumplab_grader: " << e.what() << "\n";
        return 2;
    }
    Options& opt = c.opt;
    if (c.command == "grade") {
        if (c.positional.empty() && !settings.grade_submission.empty()) c.positional.push_back(settings.grade_submission);
        if (opt.out.empty() && !settings.grade_out.empty()) opt.out = settings.grade_out;
        if (!c.positional.empty()) c.positional[0] = native_path(c.positional[0]);
    }
    // (On Windows a path with a non-ASCII letter by its short name: grading_config.cpp.)
    for (std::string* p : {&opt.config, &opt.out, &opt.shipped_reference})
        if (!p->empty()) *p = native_path(*p);
    if (c.command == "rubric-keys") {
        std::cout << grader::rubric_schema::markdown();
        return 0;
    }
    try {
        if (opt.config.empty() || c.command.empty()) return usage();
        const Config cfg = load_config(opt.config);
        // How children are run (grader/isolation/isolation.hpp): the Linux sandbox where it is
        // built (bubblewrap, else limits and uids of their own), else direct.
        const std::unique_ptr<isolation::Sandbox> sandbox = isolation::make_sandbox({settings.sandbox});
        Work w{cfg, settings, *sandbox};
        w.root = make_scratch(*sandbox, cfg, c);
        struct RemoveScratch {  // however main() ends
            const Work& w;
            ~RemoveScratch() {
                std::error_code ec;
                if (w.settings.keep_work) std::cerr << "bumplab_grader: kept the work folder " << w.root.string() << "\n";
                else fs::remove_all(w.root, ec);
            }
        } remove_scratch{w};
        if (c.command == "calibrate") return calibrate(w);
        if (c.command == "sandbox") {  // the test corpus asks before it runs what only the jail stops
            std::cout << sandbox->note() << "\n";
            return sandbox->kind() == "bubblewrap" ? 0 : 1;
        }
        if (c.command == "reference") {
            if (opt.out.empty()) return usage();
            try {
                return make_reference(w, opt.out);
            } catch (const std::exception& e) {
                Options no_results = opt;  // --out is the data's folder: no results.json goes there
                no_results.out.clear();
                return failed(e, no_results);
            }
        }
        if (c.command == "store") return store_command(cfg, settings, c.positional);
        if (c.command == "grade-stored") return grade_stored(cfg, settings, *sandbox, w, c);
        if (c.command == "grade") {
            if (c.positional.size() != 1 || opt.out.empty()) return usage();
            prepare_grade(w, opt, c.positional[0]);
        } else if (c.command == "check") {
            opt.submission = cfg.source_dir;
            opt.public_only = true;
            if (opt.shipped_reference.empty()) opt.shipped_reference = cfg.source_dir + "/grader/reference";
            if (!c.positional.empty()) opt.labs.insert(c.positional[0]);
            if (opt.out.empty()) opt.out = cfg.source_dir + "/out/check";
        } else {
            return usage();
        }
        return grade_and_report(w, opt, c.command == "check");
    } catch (const std::exception& e) {
        return failed(e, opt);
    }
}
