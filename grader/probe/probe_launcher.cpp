// main() of every lab's probe (labNN_probe): closes the system calls that student code must
// not make, then loads the probe itself (liblabNN_probe.so, and with it the lab's code) and
// runs it.
//
//   labNN_probe --case case.json --out DIR      (grader/probe/probe_main.cpp says what it does)
//
// The order is the point. The lab's library is loaded only after the filter is in place, by
// dlopen(): its constructors, its IFUNC resolvers and any libc function it overrides run
// under the filter, like the rest of its code. (Linked to the executable, the library would
// run all of those before main().) The filter is the Linux sandbox's
// (grader/isolation/syscall_filter.hpp says what it blocks); a grader built without the Linux
// sandbox (BUMPLAB_SYSCALL_FILTER undefined: the direct sandbox of a student's own machine)
// has probes without it.
//
// On Windows (the direct sandbox only) the library is liblabNN_probe.dll in the folder that
// BUMPLAB_PROBE_LIBRARIES names (the grader's view's lib/), loaded with LoadLibraryExW; the
// lab's liblabNN_code.dll, which it imports, is looked for in that same folder first
// (LOAD_WITH_ALTERED_SEARCH_PATH), as LD_LIBRARY_PATH points the loader on Linux.
#include <cerrno>
#include <cstdio>
#include <cstring>
#ifdef _WIN32
#include <string>
#include <windows.h>
#else
#include <dlfcn.h>
#endif

#ifdef BUMPLAB_SYSCALL_FILTER
#include "grader/isolation/syscall_filter.hpp"
#endif

#ifndef BUMPLAB_PROBE_LIBRARY
#error "BUMPLAB_PROBE_LIBRARY: the probe library's file name (cmake/AddLab.cmake)"
#endif

using Main = int (*)(int, char**);

#ifdef _WIN32
// The probe library's bumplab_probe_main, or nullptr with the loader's words on stderr.
Main load_probe() {
    const wchar_t* dir = _wgetenv(L"BUMPLAB_PROBE_LIBRARIES");
    if (!dir || !*dir) {
        std::fprintf(stderr, "probe: BUMPLAB_PROBE_LIBRARIES is not set (the folder of %s: the grader sets it)\n",
                     BUMPLAB_PROBE_LIBRARY);
        return nullptr;
    }
    const std::string name = BUMPLAB_PROBE_LIBRARY;
    const std::wstring path = std::wstring(dir) + L"\\" + std::wstring(name.begin(), name.end());
    HMODULE probe = LoadLibraryExW(path.c_str(), nullptr, LOAD_WITH_ALTERED_SEARCH_PATH);
    if (!probe) {
        // The loader's own words: 126, a DLL not found; 127, a function the lab's DLL lacks.
        const DWORD code = GetLastError();
        char words[512] = "";
        FormatMessageA(FORMAT_MESSAGE_FROM_SYSTEM | FORMAT_MESSAGE_IGNORE_INSERTS, nullptr, code, 0, words, sizeof words, nullptr);
        for (char* c = words; *c; ++c)
            if (*c == '\r' || *c == '\n') *c = ' ';
        std::fprintf(stderr, "probe: error while loading shared libraries: %s: %s(error %lu)%s\n", BUMPLAB_PROBE_LIBRARY, words,
                     (unsigned long)code, code == ERROR_PROC_NOT_FOUND ? ": undefined symbol in the lab's code" : "");
        return nullptr;
    }
    const Main entry = reinterpret_cast<Main>(reinterpret_cast<void*>(GetProcAddress(probe, "bumplab_probe_main")));
    if (!entry) std::fprintf(stderr, "probe: %s has no bumplab_probe_main\n", BUMPLAB_PROBE_LIBRARY);
    return entry;
}
#else
Main load_probe() {
    // RTLD_NOW: a function the lab's code lacks is a link error now, not a crash later.
    void* probe = dlopen(BUMPLAB_PROBE_LIBRARY, RTLD_NOW | RTLD_LOCAL);
    if (!probe) {
        // The loader's own words ("... undefined symbol: ..."), and its exit status.
        std::fprintf(stderr, "probe: error while loading shared libraries: %s\n", dlerror());
        return nullptr;
    }
    const Main entry = reinterpret_cast<Main>(dlsym(probe, "bumplab_probe_main"));
    if (!entry) std::fprintf(stderr, "probe: %s has no bumplab_probe_main\n", BUMPLAB_PROBE_LIBRARY);
    return entry;
}
#endif

int main(int argc, char** argv) {
#ifdef BUMPLAB_SYSCALL_FILTER
    if (!grader::isolation::install_probe_filter()) {
        std::fprintf(stderr, "probe: the system call filter could not be installed (%s)\n", std::strerror(errno));
        return 126;
    }
#endif
    const Main probe_main = load_probe();  // (it said why not, on stderr)
    if (!probe_main) return 127;
    return probe_main(argc, argv);
}
