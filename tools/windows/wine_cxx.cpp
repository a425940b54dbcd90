// wine_cxx.exe: the grader's compiler under Wine (tools/windows-check only), a Windows program
// that runs Debian's MinGW-w64 g++, a Linux program, and waits for it.
//
//   x86_64-w64-mingw32-g++-posix -municode -static -O1 -DBUMPLAB_UNIX_CXX='"/usr/bin/..."'
//       wine_cxx.cpp -o wine_cxx.exe        (then configure the kit with -DBUMPLAB_GRADER_CXX=...)
//
// Why: on Windows the grader compiles a lab's code with MinGW's g++ (MSYS2's g++.exe on a
// student's machine), started with CreateProcessW in a Job Object. Under Wine 8.0 a Windows
// program may start a Linux program with CreateProcessW, but gets no process handle for it
// (NULL, measured here): nothing to wait for, no exit status, no job. So this program, which the
// grader starts and waits for like any compiler, hands the compile to /bin/sh and waits for it
// through files: the arguments go into a response file (UTF-8, which g++ reads with @FILE, so a
// path with a space or a non-ASCII letter reaches it as it is), g++'s messages into a file that
// is copied to this program's output, and its exit status into a file this program waits for;
// then it exits with that status. The grader gives the compile relative paths on Windows
// (grading_stage.cpp, compile_arg), which the Linux g++ reads in the same folder: Wine starts a
// Linux program in the Unix folder of the Windows one's current folder.
//
// What it cannot do: the Linux compiler runs outside the grader's Job Object, so a compile that
// the grader stops at its time limit leaves its g++ running to the end (the self-check of the
// stubs and the solutions never meets the limit). None of this is needed on Windows itself.
#include <windows.h>

#include <cstdio>
#include <string>

#ifndef BUMPLAB_UNIX_CXX
#error "BUMPLAB_UNIX_CXX: the Linux path of the MinGW-w64 g++ to run"
#endif

namespace {

std::string utf8(const wchar_t* w) {
    const int n = WideCharToMultiByte(CP_UTF8, 0, w, -1, nullptr, 0, nullptr, nullptr);
    std::string s(n > 0 ? n - 1 : 0, '\0');
    if (n > 1) WideCharToMultiByte(CP_UTF8, 0, w, -1, s.data(), n, nullptr, nullptr);
    return s;
}

// One argument of a g++ response file: every blank, quote and backslash escaped (libiberty's
// buildargv).
std::string response_word(const std::string& arg) {
    std::string out;
    for (char c : arg) {
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\\' || c == '"' || c == '\'') out += '\\';
        out += c;
    }
    return out;
}

bool write_file(const std::wstring& name, const std::string& bytes) {
    FILE* f = _wfopen(name.c_str(), L"wb");
    if (!f) return false;
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    return std::fclose(f) == 0 && ok;
}

std::string read_file(const std::wstring& name) {
    std::string bytes;
    if (FILE* f = _wfopen(name.c_str(), L"rb")) {
        char buf[65536];
        for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) bytes.append(buf, n);
        std::fclose(f);
    }
    return bytes;
}

void say(const std::string& text) {
    DWORD written = 0;
    WriteFile(GetStdHandle(STD_ERROR_HANDLE), text.data(), DWORD(text.size()), &written, nullptr);
}

}  // namespace

int wmain(int argc, wchar_t** argv) {
    // Names of this run's own, in the current folder (the compile's view): ASCII, so that the
    // shell's command line needs no conversion.
    const std::string tag = ".wine-cxx-" + std::to_string(GetCurrentProcessId());
    const std::wstring rsp(tag.begin(), tag.end()), out = rsp + L".out", status = rsp + L".status";
    std::string words;
    for (int i = 1; i < argc; ++i) words += response_word(utf8(argv[i])) + "\n";
    if (!write_file(rsp + L".rsp", words)) {
        say("wine_cxx: cannot write " + tag + ".rsp in the current folder\n");
        return 127;
    }
    const std::string script = std::string("'") + BUMPLAB_UNIX_CXX + "' @" + tag + ".rsp >" + tag + ".out 2>&1; echo $? >" +
                               tag + ".tmp && mv " + tag + ".tmp " + tag + ".status";
    const std::string cmdline = "/bin/sh -c \"" + script + "\"";
    std::wstring wcmd(cmdline.begin(), cmdline.end());
    STARTUPINFOW si{};
    si.cb = sizeof si;
    PROCESS_INFORMATION pi{};
    if (!CreateProcessW(L"Z:\\bin\\sh", wcmd.data(), nullptr, nullptr, FALSE, 0, nullptr, nullptr, &si, &pi)) {
        say("wine_cxx: /bin/sh could not be started (error " + std::to_string(GetLastError()) + ")\n");
        return 127;
    }
    if (pi.hProcess) CloseHandle(pi.hProcess);  // (Wine gives none for a Linux program)
    if (pi.hThread) CloseHandle(pi.hThread);
    while (GetFileAttributesW(status.c_str()) == INVALID_FILE_ATTRIBUTES) Sleep(10);
    const std::string messages = read_file(out);
    DWORD written = 0;
    WriteFile(GetStdHandle(STD_OUTPUT_HANDLE), messages.data(), DWORD(messages.size()), &written, nullptr);
    const int code = std::atoi(read_file(status).c_str());
    DeleteFileW((rsp + L".rsp").c_str());
    DeleteFileW(out.c_str());
    DeleteFileW(status.c_str());
    return code;
}
