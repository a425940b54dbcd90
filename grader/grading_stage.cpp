#include "grader/grading.hpp"
#include "grader/given_code.hpp"

namespace grader {

[[noreturn]] void unreadable(const fs::path& p, const std::string& why) {
    throw bumplab::Error(p.string() + ": cannot be read (" + why + ")",
                         "make the submission readable by the grader (chmod -R a+rX) and grade again");
}

fs::path find_labs_root(const fs::path& submission) {
    std::error_code ec;  // a labs/ that is a link is not followed (it could point anywhere)
    if (fs::is_directory(fs::symlink_status(submission / "labs", ec))) return submission / "labs";
    return submission;
}

std::vector<std::string> compile_headers(const Config& cfg, const LabInfo& lab) {
    const fs::path src = fs::path(cfg.source_dir);
    std::vector<fs::path> search = {src, src / "scenes", fs::path(lab.scene_dir)};
    std::vector<fs::path> todo = {fs::path(lab.scene_dir) / ("lab" + lab.id + ".hpp"), src / "grader" / "student_pch.hpp"};
    for (const auto& u : lab.uses)
        for (const auto& other : cfg.labs)
            if (other.id == u) {
                search.push_back(other.scene_dir);
                todo.push_back(fs::path(other.scene_dir) / ("lab" + other.id + ".hpp"));
            }
    std::set<std::string> seen;
    while (!todo.empty()) {
        const fs::path f = todo.back();
        todo.pop_back();
        std::error_code ec;
        const std::string rel = fs::relative(f, src, ec).generic_string();
        if (ec || rel.rfind("..", 0) == 0 || !fs::is_regular_file(f, ec) || !seen.insert(rel).second) continue;
        std::ifstream in(f);
        for (std::string line; std::getline(in, line);) {
            const auto hash = line.find_first_not_of(" \t");
            if (hash == std::string::npos || line.compare(hash, 1, "#") != 0) continue;
            const auto inc = line.find("include", hash), q1 = line.find('"', hash), q2 = line.rfind('"');
            if (inc == std::string::npos || q1 == std::string::npos || q2 <= q1) continue;
            const std::string name = line.substr(q1 + 1, q2 - q1 - 1);
            std::vector<fs::path> where = {f.parent_path()};
            where.insert(where.end(), search.begin(), search.end());
            for (const auto& d : where)
                if (fs::is_regular_file(d / name, ec)) {
                    todo.push_back(fs::weakly_canonical(d / name));
                    break;
                }
        }
    }
    std::vector<std::string> out;
    for (const auto& rel : seen)
        if (rel.rfind("framework/", 0) == 0 || rel.rfind("scenes/", 0) == 0) out.push_back(rel);
    return out;
}

namespace {

// Whether the grader may read `p` (a folder: and list it): access() on POSIX. On Windows an
// unreadable file or folder shows when it is read, and the readers' errors name it.
bool readable(const fs::path& p, bool folder) {
#ifdef _WIN32
    (void)p, (void)folder;
    return true;
#else
    return ::access(p.c_str(), folder ? R_OK | X_OK : R_OK) == 0;
#endif
}

// What the submission holds that no lab's manifest names (not merely outside the labs graded
// now), by its path in the submission: everything else under labs/. Beside a labs/ folder (a
// student's whole copy of the project, often) only what looks misplaced is listed: a file at
// the top with the name of a lab's file.
std::vector<std::string> ignored_files(const Config& cfg, const fs::path& root, const fs::path& submission) {
    std::vector<std::string> ignored;
    std::set<std::string> wanted;
    for (const auto& lab : cfg.labs)
        for (const auto& f : lab.files) wanted.insert(lab.folder + "/" + f);
    std::error_code ec;
    if (!readable(root, true)) unreadable(root, std::strerror(errno));
    const bool nested = root != submission;
    const std::string prefix = nested ? "labs/" : "";
    try {
        for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
            if (!it->is_regular_file(ec) && !it->is_symlink(ec)) continue;
            const std::string rel = fs::relative(it->path(), root, ec).generic_string();
            if (!wanted.count(rel)) ignored.push_back(prefix + rel);
        }
        if (nested) {
            std::map<std::string, std::string> lab_file;  // file name -> its place in labs/
            for (const auto& lab : cfg.labs)
                for (const auto& f : lab.files) lab_file.emplace(fs::path(f).filename().string(), lab.folder + "/" + f);
            for (const auto& e : fs::directory_iterator(submission)) {
                const auto found = lab_file.find(e.path().filename().string());
                if (found != lab_file.end() && (e.is_regular_file(ec) || e.is_symlink(ec)))
                    ignored.push_back(found->first + " (beside labs/: only labs/" + found->second + " is graded)");
            }
        }
    } catch (const fs::filesystem_error& e) {
        unreadable(e.path1().empty() ? root : e.path1(), e.code().message());
    }
    std::sort(ignored.begin(), ignored.end());
    return ignored;
}

// The files each lab's manifest names, copied into WORK/labs/NN-topic (a missing or unusable
// one as the shipped stub), counted in st.taken; what was not taken, and why, in st.ignored.
void stage_files(const Config& cfg, const std::vector<LabInfo>& labs, const fs::path& root, const fs::path& work,
                 const std::string& prefix, Stage& st) {
    // The staged files and the compiled libraries are the grader's: the probes get theirs in
    // their views (hard links), and no student uid of the fallback reads these folders.
    for (const char* d : {"lib", "labs"}) {
        fs::create_directories(work / d);
        private_folder(work / d, 0700);
    }
    for (const auto& lab : labs) {
        const fs::path dst = work / "labs" / lab.folder;
        fs::create_directories(dst);
        for (const auto& f : lab.files) {
            const fs::path src = root / lab.folder / f;
            const std::string rel = lab.folder + "/" + f;
            // Read as the submission's other bytes are (grader/untrusted.hpp): a link in any
            // component (the lab's folder linked to solutions/, say) or a file that is not a
            // regular one is not taken, and named; neither is a file over 1 MiB.
            std::optional<std::string> bytes;
            const untrusted::Kind kind = untrusted::kind_of(root, rel);
            if (kind == untrusted::Kind::regular) {
                if (!readable(src, false)) unreadable(src, std::strerror(errno));
                try {
                    bytes = untrusted::read(root, rel, 1u << 20);
                } catch (const untrusted::Refused& e) {
                    st.ignored.push_back(prefix + rel + " (not taken: " + e.what() + ")");
                }
            } else if (kind != untrusted::Kind::missing) {
                st.ignored.push_back(prefix + rel + " (not taken: " + untrusted::kind_name(kind) + ")");
            }
            st.taken += bool(bytes);
            // A missing (or unusable) file counts as the shipped stub.
            const fs::path stub = fs::path(cfg.source_dir) / "labs" / lab.folder / f;
            if (bytes) write_text(dst / f, *bytes);
            else fs::copy_file(stub, dst / f, fs::copy_options::overwrite_existing);
            // Given code changed (grader/given_code.hpp): said by the lab's failing tests.
            if (bytes)
                for (const std::string& fn : changed_given_functions(read_file(stub), *bytes))
                    st.given_changed[lab.folder].push_back(fn + " in " + f);
        }
    }
}

// The compile's flags before the files (part of its key in the stored runs). A Windows DLL is
// not position-independent code (the precompiled header is built with the same flags:
// grader/CMakeLists.txt). On a Mac (untested: none here; tools/macos-profile-check builds with
// libc++ on Linux, and takes Linux's flags) Apple's ld refuses a dylib that calls functions it
// does not define unless told to leave them to the loader: the framework's and the C++
// library's are bound when the probe, which has them loaded, loads the library, as on Linux.
// (_GLIBCXX_ASSERTIONS is libstdc++'s and does nothing with libc++; it stays for the same key
// and the precompiled header's flags.)
const std::vector<std::string> kCompileFlags = {"-std=c++17", "-O1", "-D_GLIBCXX_ASSERTIONS",
#ifndef _WIN32
                                                "-fPIC",
#endif
                                                "-shared",
#ifdef __APPLE__
                                                "-undefined", "dynamic_lookup",
#endif
                                                "-fdiagnostics-color=never"};

// A path of the compile's view as its command line gives it: on Windows relative to the view's
// root (where the compile starts) with forward slashes, which any MinGW g++ reads, MSYS2's and
// a Linux one that Wine starts (tools/windows-check) alike; elsewhere as it is.
std::string compile_arg(const View& view, const std::string& path) {
#ifdef _WIN32
    std::error_code ec;
    const fs::path rel = fs::relative(bumplab::path_from_utf8(path), view.folder(), ec);
    if (ec || rel.empty()) return path;
    std::string out = bumplab::utf8_from_path(rel);
    std::replace(out.begin(), out.end(), '\\', '/');
    return out;
#else
    (void)view;
    return path;
#endif
}

// What a lab's library is linked with after its own code: on Linux nothing of the default
// libraries (below); on Windows, where a DLL names every function it calls, the import
// libraries of the labs it uses (the stubs': the probe then loads the submission's DLL of
// that name beside it), and the default libraries with the C++ runtime linked in (-static,
// in link_flags).
void link_libraries(View& view, const Config& cfg, const LabInfo& lab, std::vector<std::string>& cmd) {
#ifdef _WIN32
    for (const auto& u : lab.uses)
        for (const auto& other : cfg.labs)
            if (other.id == u && !other.code_import.empty())
                cmd.push_back(compile_arg(view, view.file("lib/" + fs::path(other.code_import).filename().string(), other.code_import)));
    cmd.push_back(compile_arg(view, view.file("lib/libbumplab_core.a", cfg.core_lib)));
    for (const auto& l : cfg.core_link) cmd.push_back(l.rfind("-", 0) == 0 ? l : compile_arg(view, view.file("lib/" + fs::path(l).filename().string(), l)));
#else
    (void)lab;
    cmd.push_back(view.file("lib/libbumplab_core.a", cfg.core_lib));
    for (const auto& l : cfg.core_link) cmd.push_back(l);
#ifdef __APPLE__
    // A real Mac (untested here): the default libraries as the driver puts them (libc++ and
    // libSystem: Apple's toolchain has no libgcc nor libc_nonshared.a, and -nodefaultlibs would
    // leave out libSystem's loader glue). What stays undefined is left to the loader by
    // -undefined dynamic_lookup (kCompileFlags).
#else
    // Not the default libraries (-lstdc++ -lm -lc -lgcc_s): the library is only ever loaded
    // by its lab's probe, which has them loaded, and its calls into them are bound there, as
    // a call into the framework's core would be; reading their symbol tables was most of the
    // link (80 ms a lab against 30). libgcc's static helpers (128-bit division, popcount)
    // stay linked in, as the driver would have put them, and so does the part of glibc
    // that every program links statically (libc_nonshared.a: atexit, at_quick_exit), or
    // a library calling std::atexit would not load.
    cmd.insert(cmd.end(), {"-nodefaultlibs", "-lgcc", "-lc_nonshared"});
#endif
#endif
}

// Compiles lab `lab`'s staged files into WORK/lib/liblabNN_code.so (.dll) in a sandbox of its own:
// "" when it compiled, else the compiler's words (or how it ended); `verdict` says how.
std::string compile_lab(Work& w, const LabInfo& lab, const fs::path& work, const grader::Limits& compile_limits,
                        grader::Verdict& verdict) {
    const Config& cfg = w.cfg;
    // The compile's view (grader/isolation/isolation.hpp): a view holding the lab's staged .cpp files,
    // the headers a lab may include (compile_headers), the precompiled header and the
    // core library, each under /bumplab; it writes only its build folder. Not solutions/,
    // the rubrics, the output, the build, nor any source file of the framework or the
    // scenes (the framework's tangents.cpp would be lab 05's answer).
    const std::unique_ptr<View> owned = w.view("compile-" + lab.id);
    View& view = *owned;
    const fs::path src(cfg.source_dir);
    auto in_src = [&](const fs::path& p) {
        return compile_arg(view, view.at("src/" + fs::relative(p, src).generic_string()));
    };
    for (const auto& h : compile_headers(cfg, lab)) view.file("src/" + h, src / h);
    // A compiler outside /usr (a course's wrapper) is given to the compile as one file. (On
    // Windows the compiler where it is installed: a view holds no MinGW.)
#ifdef _WIN32
    const std::string cxx = cfg.cxx;
#else
    const std::string cxx = cfg.cxx.rfind("/usr/", 0) == 0
                                ? cfg.cxx
                                : view.file("bin/" + fs::path(cfg.cxx).filename().string(), cfg.cxx);
#endif
    // _GLIBCXX_ASSERTIONS: an index past a vector's end (a loop one too long writing past
    // an image's pixels) stops the code, named, instead of writing over something no test
    // reads. The precompiled header is built with it too (grader/CMakeLists.txt).
    std::vector<std::string> cmd = {cxx};
    cmd.insert(cmd.end(), kCompileFlags.begin(), kCompileFlags.end());
    cmd.insert(cmd.end(), cfg.link_flags.begin(), cfg.link_flags.end());
    // The precompiled common headers (grader/student_pch.hpp); -Winvalid-pch says so if
    // GCC cannot use them, and the compile goes on without.
    if (!cfg.pch.empty()) {
        view.file("pch/student_pch.hpp.gch", cfg.pch + ".gch");
        cmd.insert(cmd.end(), {"-Winvalid-pch", "-include", compile_arg(view, view.file("pch/student_pch.hpp", cfg.pch))});
    }
    cmd.push_back("-I" + in_src(lab.scene_dir));
    for (const auto& inc : cfg.include_dirs) cmd.push_back("-I" + in_src(inc));
    cmd.insert(cmd.end(), cfg.system_include_flags.begin(), cfg.system_include_flags.end());
    cmd.insert(cmd.end(), cfg.cxx_flags.begin(), cfg.cxx_flags.end());
    for (const auto& u : lab.uses)
        for (const auto& other : cfg.labs)
            if (other.id == u) cmd.push_back("-I" + in_src(other.scene_dir));
    for (const auto& f : lab.files)
        if (f.size() > 4 && f.substr(f.size() - 4) == ".cpp") {
            // Compiled from the view's root, so messages name labs/NN-topic/file.cpp:LINE:COL
            // as the student knows it.
            const std::string place = "labs/" + lab.folder + "/" + f;
            view.file(place, work / place);
            cmd.push_back(place);
        }
    link_libraries(view, cfg, lab, cmd);
    // The library is built in a folder of this lab's own (the only one the compile may
    // write) and moved into lib/ afterwards.
    const fs::path build_dir = work / ("build-" + lab.id), library = code_library(lab.id);
    cmd.push_back("-o");
    cmd.push_back(compile_arg(view, view.writable("build", build_dir) + "/" + library.string()));
    const grader::RunResult r = w.sandbox.run({cmd, &view, view.at(""), windows_path(cfg), compile_limits});
    verdict = r.verdict;
    std::error_code ec;
    if (r.verdict == grader::Verdict::ok) {
        fs::rename(build_dir / library, work / "lib" / library, ec);
        return "";
    }
    // Never "": that is a lab that compiled.
    if (r.verdict == grader::Verdict::failed_exit)
        return !r.output.empty() ? r.output : "the compiler failed (exit " + std::to_string(r.exit_code) + ") and said nothing";
    return "the compiler " + grader::describe(r, compile_limits) + "\n" + r.output;
}

}  // namespace

// What makes a lab's compile but its sources: the grader, the compiler, the flags, the
// precompiled header, the core library and every header the compile may include (by their
// bytes; the build's files by size and time: the instructor's, and large). The same for every
// submission: asked once a process (grade-stored grades a class in one).
std::string compile_identity(Work& w, const LabInfo& lab) {
    const std::string name = "compile:" + lab.folder;
    {
        std::lock_guard<std::mutex> lock(w.identity_mutex);
        if (const auto it = w.digests.find(name); it != w.digests.end()) return it->second;
    }
    const Config& cfg = w.cfg;
    auto made = [](const fs::path& p) {
        std::error_code ec;
        const fs::path real = fs::canonical(p, ec);
#ifdef _WIN32  // (no st_mtim: the file's size and time as std::filesystem gives them)
        const auto size = fs::file_size(real, ec);
        if (ec) return std::string("none");
        return bumplab::utf8_from_path(real) + " " + std::to_string(size) + " " +
               std::to_string(fs::last_write_time(real, ec).time_since_epoch().count());
#else
        struct stat st {};
        if (ec || ::stat(real.c_str(), &st) != 0) return std::string("none");
        return real.string() + " " + std::to_string(st.st_size) + " " + std::to_string(st.st_mtim.tv_sec) + "." +
               std::to_string(st.st_mtim.tv_nsec);
#endif
    };
    KeyBuilder k("bumplab-compile-build-1");
    k.add("grader", grader_identity(w)).add("sandbox", w.sandbox.kind()).add("compiler", cfg.cxx + " " + made(cfg.cxx));
    for (const auto& f : kCompileFlags) k.add("flag", f);
    for (const auto& f : cfg.link_flags) k.add("link flag", f);
    for (const auto& f : cfg.system_include_flags) k.add("system include", f);
    for (const auto& f : cfg.cxx_flags) k.add("cxx flag", f);
    for (const auto& f : cfg.core_link) k.add("core link", f);
    k.add("core", made(cfg.core_lib));
    if (!cfg.pch.empty()) k.add("pch", read_file(cfg.pch)).add("pch built", made(cfg.pch + ".gch"));
    for (const auto& h : compile_headers(cfg, lab)) k.add("header " + h, read_file(fs::path(cfg.source_dir) / h));
    const std::string id = k.hex();
    std::lock_guard<std::mutex> lock(w.identity_mutex);
    return w.digests[name] = id;
}

namespace {

// What makes a lab's compile: compile_identity and the staged sources, by their bytes.
std::string compile_key(Work& w, const LabInfo& lab, const fs::path& work) {
    if (!w.store->enabled()) return "";
    KeyBuilder k("bumplab-compile-2");
    k.add("build", compile_identity(w, lab));
    for (const auto& f : lab.files)
        if (f.size() > 4 && f.substr(f.size() - 4) == ".cpp")
            k.add("source " + f, read_file(work / "labs" / lab.folder / f));
    return k.hex();
}

// compile_lab, or its stored result: the library, or the compiler's words. A compile error is
// stored (the same sources give the same words: they name labs/NN-topic/file.cpp and the
// jail's /bumplab paths), unless they name this grading's scratch folder; a compile that ran
// past a limit is not (the machine's load), nor one that could not start.
std::string compile_or_reuse(Work& w, const LabInfo& lab, const fs::path& work, const grader::Limits& limits) {
    const std::string key = compile_key(w, lab, work);
    const std::string library = code_library(lab.id);
    const fs::path got = work / ("stored-compile-" + lab.id);
    std::error_code ec;
    if (!key.empty() && w.store->fetch("compiles", key, got)) {
        std::optional<std::string> error;
        if (fs::is_regular_file(got / "error.txt")) error = read_file(got / "error.txt");
        else if (fs::is_regular_file(got / library)) fs::rename(got / library, work / "lib" / library, ec), error = "";
        fs::remove_all(got, ec);
        if (error && !ec) {
            std::lock_guard<std::mutex> lock(w.timings.mutex);
            w.timings.compiles_reused += 1;
            return *error;
        }
    }
    if (w.stored_only) {  // not compiled here: the submission is graded again on its own
        w.needs_run = true;
        return "not stored";
    }
    grader::Verdict verdict = grader::Verdict::could_not_start;
    const std::string error = compile_lab(w, lab, work, limits, verdict);
    // Words that name this grading's scratch folder (without the jail the compile sees its view
    // there) would name another's when read back: not stored.
    if (key.empty() || !w.may_store() || (verdict != grader::Verdict::ok && verdict != grader::Verdict::failed_exit) ||
        error.find(w.root.string()) != std::string::npos)
        return error;
    fs::remove_all(got, ec);
    fs::create_directories(got, ec);
    if (error.empty()) fs::copy_file(work / "lib" / library, got / library, ec);
    else write_text(got / "error.txt", error);
    if (!ec) w.store->put("compiles", key, got);
    fs::remove_all(got, ec);
    return error;
}

}  // namespace

Stage stage_submission(Work& w, const std::vector<LabInfo>& labs, const fs::path& submission, const fs::path& work) {
    const Config& cfg = w.cfg;
    Stage st;
    const fs::path root = find_labs_root(submission);
    const std::string prefix = root != submission ? "labs/" : "";
    st.ignored = ignored_files(cfg, root, submission);
    stage_files(cfg, labs, root, work, prefix, st);
    return st;
}

std::vector<std::size_t> compile_order(const std::vector<LabInfo>& labs, const fs::path& work) {
    std::error_code ec;
    std::vector<std::pair<std::uintmax_t, std::size_t>> order;  // (bytes of .cpp, lab)
    for (std::size_t k = 0; k < labs.size(); ++k) {
        std::uintmax_t bytes = 0;
        for (const auto& f : labs[k].files)
            if (f.size() > 4 && f.substr(f.size() - 4) == ".cpp") bytes += fs::file_size(work / "labs" / labs[k].folder / f, ec);
        order.push_back({bytes, k});
    }
    std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<std::size_t> out;
    for (const auto& o : order) out.push_back(o.second);
    return out;
}

std::string compile_staged_lab(Work& w, const LabInfo& lab, const fs::path& work) {
    grader::Limits limits;
    limits.cpu_seconds = 60;
    limits.wall_seconds = 120;
    limits.address_space_bytes = 4LL << 30;
    return compile_or_reuse(w, lab, work, limits);  // or its stored result
}

// --- running probes --------------------------------------------------------------------------

}  // namespace grader
