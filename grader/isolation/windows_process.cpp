// run_process() on Windows (grader/isolation/process.hpp), the direct sandbox's there: the
// child is started with CreateProcessW (no shell: argv quoted as the C runtime splits it),
// suspended, put into a Job Object, then resumed. The job holds every process it starts and
// ends them all when the grader closes it (JOB_OBJECT_LIMIT_KILL_ON_JOB_CLOSE, also when the
// grader dies). What POSIX's rlimits do is done so:
//   CPU time     the job's per-job user time limit (JOB_OBJECT_LIMIT_JOB_TIME), and this
//                function's own look every 5 ms at the largest of the job's user + kernel
//                time, the first process's (GetProcessTimes) and its main thread's
//                (GetThreadTimes), which ends the job at the limit. Measured under Wine 8.0
//                (tools/windows-check): the job's time limit is accepted and not enforced, its
//                accounting stays 0 and GetProcessTimes of another process stays still, but
//                GetThreadTimes counts (Wine reads the thread's /proc entry), so there the
//                limit holds for the main thread's time alone;
//   memory       JOB_OBJECT_LIMIT_PROCESS_MEMORY (committed memory per process), and the
//                same look at the job's peak and the first process's commit charge
//                (K32GetProcessMemoryInfo): under Wine only the last counts (a child reached
//                2 GiB through a 256 MiB limit) and the look is what ends it;
//   processes    JOB_OBJECT_LIMIT_ACTIVE_PROCESS (not enforced under Wine: its processes are
//                all in the job all the same, and TerminateJobObject ends them);
//   file size    no limit Windows has: every file of the child's writable folders, and its
//                output, is looked at with the disk quota (every 100 ms and at the end);
//   open files   none (Windows has no such limit).
// stdout and stderr go to one temporary file that is deleted when closed, inherited by the
// child alone (PROC_THREAD_ATTRIBUTE_HANDLE_LIST); stdin is NUL. No error dialog: the job's
// JOB_OBJECT_LIMIT_DIE_ON_UNHANDLED_EXCEPTION ends a crashing child at once.
#include <windows.h>

#include "grader/isolation/process.hpp"
// after windows.h, which it needs
#include <psapi.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

#include "framework/platform.hpp"

namespace fs = std::filesystem;

namespace grader::isolation {

namespace {

std::wstring wide(const std::string& utf8) { return bumplab::path_from_utf8(utf8).wstring(); }

// One argument as the C runtime's command-line parser reads it back (CommandLineToArgvW's
// rules): quoted when it holds a space, a tab or a quote or is empty; a backslash doubled only
// where quotes follow it.
std::wstring quoted(const std::wstring& arg) {
    if (!arg.empty() && arg.find_first_of(L" \t\n\v\"") == std::wstring::npos) return arg;
    std::wstring out = L"\"";
    std::size_t backslashes = 0;
    for (wchar_t c : arg) {
        if (c == L'\\') {
            ++backslashes;
            continue;
        }
        if (c == L'"')
            out.append(backslashes * 2 + 1, L'\\');
        else
            out.append(backslashes, L'\\');
        backslashes = 0;
        out += c;
    }
    out.append(backslashes * 2, L'\\');
    return out + L"\"";
}

// The environment block: "NAME=value\0" each, sorted by name without case (as Windows wants
// it), one more \0 at the end.
std::wstring environment_block(const std::vector<std::string>& env) {
    std::vector<std::wstring> vars;
    for (const auto& e : env) vars.push_back(wide(e));
    std::sort(vars.begin(), vars.end(), [](const std::wstring& a, const std::wstring& b) {
        return _wcsicmp(a.substr(0, a.find(L'=')).c_str(), b.substr(0, b.find(L'=')).c_str()) < 0;
    });
    std::wstring block;
    for (const auto& v : vars) block += v + L'\0';
    return block + L'\0';
}

std::string last_error(const char* what) {
    const DWORD code = GetLastError();
    wchar_t* text = nullptr;
    FormatMessageW(
        FORMAT_MESSAGE_ALLOCATE_BUFFER | FORMAT_MESSAGE_FROM_SYSTEM | FORMAT_MESSAGE_IGNORE_INSERTS,
        nullptr, code, 0, reinterpret_cast<wchar_t*>(&text), 0, nullptr);
    std::string message = text ? bumplab::utf8_from_path(fs::path(std::wstring(text))) : "";
    if (text) LocalFree(text);
    while (!message.empty() && (message.back() == '\n' || message.back() == '\r'))
        message.pop_back();
    return std::string(what) + " failed: " + message + " (Windows error " + std::to_string(code) +
           ")";
}

struct Handle {
    HANDLE h = nullptr;
    explicit Handle(HANDLE x = nullptr) : h(x == INVALID_HANDLE_VALUE ? nullptr : x) {}
    Handle(const Handle&) = delete;
    ~Handle() {
        if (h) CloseHandle(h);
    }
};

// The job with the limits that Windows enforces itself.
HANDLE make_job(const Limits& lim) {
    HANDLE job = CreateJobObjectW(nullptr, nullptr);
    if (!job) return nullptr;
    JOBOBJECT_EXTENDED_LIMIT_INFORMATION info{};
    auto& basic = info.BasicLimitInformation;
    basic.LimitFlags = JOB_OBJECT_LIMIT_KILL_ON_JOB_CLOSE |
                       JOB_OBJECT_LIMIT_DIE_ON_UNHANDLED_EXCEPTION | JOB_OBJECT_LIMIT_JOB_TIME |
                       JOB_OBJECT_LIMIT_PROCESS_MEMORY | JOB_OBJECT_LIMIT_ACTIVE_PROCESS;
    basic.PerJobUserTimeLimit.QuadPart = LONGLONG(lim.cpu_seconds * 1e7);  // 100 ns units
    basic.ActiveProcessLimit = DWORD(std::max(1LL, lim.processes));
    info.ProcessMemoryLimit = SIZE_T(lim.address_space_bytes);
    SetInformationJobObject(job, JobObjectExtendedLimitInformation, &info,
                            sizeof info);  // best effort: see above
    return job;
}

double seconds(const FILETIME& t) {
    return double((ULONGLONG(t.dwHighDateTime) << 32) | t.dwLowDateTime) / 1e7;
}

// The job's CPU time in seconds, or the first process's, or its main thread's, whichever is
// largest (under Wine only the thread's counts: see above).
double cpu_used(HANDLE job, HANDLE process, HANDLE thread) {
    JOBOBJECT_BASIC_ACCOUNTING_INFORMATION acc{};
    double job_time = 0;
    if (QueryInformationJobObject(job, JobObjectBasicAccountingInformation, &acc, sizeof acc,
                                  nullptr))
        job_time = double(acc.TotalUserTime.QuadPart + acc.TotalKernelTime.QuadPart) / 1e7;
    FILETIME created, exited, kernel, user;
    double own = 0, main_thread = 0;
    if (GetProcessTimes(process, &created, &exited, &kernel, &user))
        own = seconds(kernel) + seconds(user);
    if (GetThreadTimes(thread, &created, &exited, &kernel, &user))
        main_thread = seconds(kernel) + seconds(user);
    return std::max({job_time, own, main_thread});
}

// The largest committed memory of one of the job's processes, or the first process's own.
long long memory_used(HANDLE job, HANDLE process) {
    JOBOBJECT_EXTENDED_LIMIT_INFORMATION info{};
    long long peak = 0;
    if (QueryInformationJobObject(job, JobObjectExtendedLimitInformation, &info, sizeof info,
                                  nullptr))
        peak = (long long)info.PeakProcessMemoryUsed;
    PROCESS_MEMORY_COUNTERS counters{};
    if (K32GetProcessMemoryInfo(process, &counters, sizeof counters))
        peak =
            std::max(peak, (long long)std::max(counters.PagefileUsage, counters.PeakPagefileUsage));
    return peak;
}

// The largest regular file under `dirs` (links not followed), for the file size limit.
long long largest_file(const std::vector<std::string>& dirs) {
    long long largest = 0;
    std::error_code ec;
    for (const auto& d : dirs)
        for (auto it = fs::recursive_directory_iterator(
                 bumplab::path_from_utf8(d), fs::directory_options::skip_permission_denied, ec);
             !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
            std::error_code e2;
            if (fs::is_regular_file(it->symlink_status(e2)))
                largest = std::max(largest, (long long)it->file_size(e2));
        }
    return largest;
}

// The output file: temporary, deleted on close, inheritable (the child's stdout and stderr).
HANDLE output_file() {
    wchar_t dir[MAX_PATH + 1], name[MAX_PATH + 1];
    if (!GetTempPathW(MAX_PATH + 1, dir) || !GetTempFileNameW(dir, L"bpl", 0, name)) return nullptr;
    SECURITY_ATTRIBUTES sa{sizeof sa, nullptr, TRUE};
    HANDLE f = CreateFileW(
        name, GENERIC_READ | GENERIC_WRITE, FILE_SHARE_READ | FILE_SHARE_WRITE | FILE_SHARE_DELETE,
        &sa, CREATE_ALWAYS, FILE_ATTRIBUTE_TEMPORARY | FILE_FLAG_DELETE_ON_CLOSE, nullptr);
    return f == INVALID_HANDLE_VALUE ? nullptr : f;
}

std::string read_head_tail_handle(HANDLE f, std::size_t keep) {
    LARGE_INTEGER size{};
    if (!GetFileSizeEx(f, &size)) return "";
    auto read_at = [&](std::uint64_t offset, std::size_t n) {
        std::string s(n, '\0');
        OVERLAPPED at{};
        at.Offset = DWORD(offset), at.OffsetHigh = DWORD(offset >> 32);
        DWORD got = 0;
        if (!ReadFile(f, s.data(), DWORD(n), &got, &at)) got = 0;
        s.resize(got);
        return s;
    };
    const std::uint64_t total = std::uint64_t(size.QuadPart), half = keep / 2;
    if (total <= keep) return read_at(0, std::size_t(total));
    return read_at(0, half) + "\n[... " + std::to_string(total - 2 * half) +
           " bytes elided ...]\n" + read_at(total - half, half);
}

struct Started {
    PROCESS_INFORMATION pi{};
    std::string why_not;
};

// CreateProcessW, suspended, inheriting `out` (stdout, stderr) and `in` (stdin) alone.
Started start(const Process& p, HANDLE in, HANDLE out) {
    Started s;
    std::wstring command;
    for (const auto& a : p.argv) command += (command.empty() ? L"" : L" ") + quoted(wide(a));
    std::wstring env = environment_block(p.env);
    SIZE_T size = 0;
    InitializeProcThreadAttributeList(nullptr, 1, 0, &size);
    std::vector<char> storage(size);
    auto* attrs = reinterpret_cast<LPPROC_THREAD_ATTRIBUTE_LIST>(storage.data());
    HANDLE inherit[2] = {in, out};
    if (!InitializeProcThreadAttributeList(attrs, 1, 0, &size) ||
        !UpdateProcThreadAttribute(attrs, 0, PROC_THREAD_ATTRIBUTE_HANDLE_LIST, inherit,
                                   sizeof inherit, nullptr, nullptr)) {
        s.why_not = last_error("InitializeProcThreadAttributeList");
        return s;
    }
    STARTUPINFOEXW si{};
    si.StartupInfo.cb = sizeof si;
    si.StartupInfo.dwFlags = STARTF_USESTDHANDLES;
    si.StartupInfo.hStdInput = in;
    si.StartupInfo.hStdOutput = si.StartupInfo.hStdError = out;
    si.lpAttributeList = attrs;
    const std::wstring exe = wide(p.argv.at(0)), dir = wide(p.dir);
    const DWORD flags = CREATE_SUSPENDED | CREATE_UNICODE_ENVIRONMENT | CREATE_NEW_PROCESS_GROUP |
                        CREATE_NO_WINDOW | EXTENDED_STARTUPINFO_PRESENT | CREATE_BREAKAWAY_FROM_JOB;
    // The program is named outright (lpApplicationName): no search of PATH, no shell, no
    // ".exe" guessed onto a name the child chose.
    if (!CreateProcessW(exe.c_str(), command.data(), nullptr, nullptr, TRUE, flags, env.data(),
                        dir.empty() ? nullptr : dir.c_str(), &si.StartupInfo, &s.pi) &&
        // A grader that runs in a job of its own which forbids breaking away (some consoles'):
        // the child's job is then nested in it, which Windows 8 and later allow.
        !CreateProcessW(exe.c_str(), command.data(), nullptr, nullptr, TRUE,
                        flags & ~CREATE_BREAKAWAY_FROM_JOB, env.data(),
                        dir.empty() ? nullptr : dir.c_str(), &si.StartupInfo, &s.pi))
        s.why_not = last_error(("CreateProcessW of " + p.argv.at(0)).c_str());
    DeleteProcThreadAttributeList(attrs);
    return s;
}

}  // namespace

std::string read_head_tail(int, std::size_t) { return ""; }  // POSIX descriptors: none on Windows

Ended run_process(const Process& p) {
    Ended end;
    const Limits& lim = *p.limits;
    Handle log(output_file());
    SECURITY_ATTRIBUTES sa{sizeof sa, nullptr, TRUE};
    Handle in(CreateFileW(L"NUL", GENERIC_READ, FILE_SHARE_READ | FILE_SHARE_WRITE, &sa,
                          OPEN_EXISTING, 0, nullptr));
    Handle job(make_job(lim));
    if (!log.h || !in.h || !job.h) {
        end.why_not = last_error(!log.h  ? "a temporary file for the output"
                                 : !in.h ? "opening NUL"
                                         : "CreateJobObjectW");
        return end;
    }
    const auto begin = std::chrono::steady_clock::now();
    Started s = start(p, in.h, log.h);
    if (!s.pi.hProcess) {
        end.why_not = s.why_not;
        return end;
    }
    Handle process(s.pi.hProcess), thread(s.pi.hThread);
    if (!AssignProcessToJobObject(job.h, process.h)) {
        end.why_not = last_error("AssignProcessToJobObject");
        TerminateProcess(process.h, 126);
        return end;
    }
    ResumeThread(thread.h);
    end.started = true;
    std::vector<std::string> watched = p.writable;
    long last_progress = p.progress ? p.progress() : 0;
    double last_progress_at = 0;
    for (int tick = 1;; ++tick) {
        if (WaitForSingleObject(process.h, 5) == WAIT_OBJECT_0) break;
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
        if (p.progress && tick % 2 == 0) {
            const long now = p.progress();
            if (now != last_progress)
                last_progress = now, last_progress_at = elapsed;
            else if (elapsed - last_progress_at > lim.idle_seconds)
                end.idle_timeout = true;
        }
        if (elapsed > lim.wall_seconds)
            end.wall_timeout = true;
        else if (cpu_used(job.h, process.h, thread.h) > lim.cpu_seconds)
            end.cpu_timeout = true;
        else if (memory_used(job.h, process.h) > lim.address_space_bytes)
            end.out_of_memory = true;
        else if (tick % 20 == 0) {
            LARGE_INTEGER out_size{};
            GetFileSizeEx(log.h, &out_size);
            if (largest_file(watched) > lim.file_size_bytes ||
                out_size.QuadPart > lim.file_size_bytes)
                end.file_too_large = true;
            else if (tree_bytes(watched) + (p.bytes_elsewhere ? p.bytes_elsewhere() : 0) >
                     lim.disk_bytes)
                end.over_disk_quota = true;
        }
        if (end.wall_timeout || end.idle_timeout || end.cpu_timeout || end.out_of_memory ||
            end.file_too_large || end.over_disk_quota) {
            TerminateJobObject(job.h, 137);
            WaitForSingleObject(process.h, INFINITE);
            break;
        }
    }
    TerminateJobObject(job.h, 137);  // whatever the child left running in its job
    const bool limited = end.wall_timeout || end.idle_timeout || end.cpu_timeout ||
                         end.out_of_memory || end.file_too_large || end.over_disk_quota;
    if (!limited) {  // once more now that it has ended, as on POSIX
        LARGE_INTEGER out_size{};
        GetFileSizeEx(log.h, &out_size);
        if (largest_file(watched) > lim.file_size_bytes || out_size.QuadPart > lim.file_size_bytes)
            end.file_too_large = true;
        else if (tree_bytes(watched) + (p.bytes_elsewhere ? p.bytes_elsewhere() : 0) >
                 lim.disk_bytes)
            end.over_disk_quota = true;
    }
    DWORD code = 0;
    GetExitCodeProcess(process.h, &code);
    // Ended by Windows' own CPU limit (the job's time limit), before the look above saw it.
    if (!limited && code != 0 && cpu_used(job.h, process.h, thread.h) >= lim.cpu_seconds)
        end.cpu_timeout = true;
    end.exit_code_windows = code;
    end.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    if (p.after) p.after();
    end.output = read_head_tail_handle(log.h, lim.output_keep_bytes);
    return end;
}

}  // namespace grader::isolation
