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
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <dlfcn.h>

#ifdef BUMPLAB_SYSCALL_FILTER
#include "grader/isolation/syscall_filter.hpp"
#endif

#ifndef BUMPLAB_PROBE_LIBRARY
#error "BUMPLAB_PROBE_LIBRARY: the probe library's file name (cmake/AddLab.cmake)"
#endif

int main(int argc, char** argv) {
#ifdef BUMPLAB_SYSCALL_FILTER
    if (!grader::isolation::install_probe_filter()) {
        std::fprintf(stderr, "probe: the system call filter could not be installed (%s)\n", std::strerror(errno));
        return 126;
    }
#endif
    // RTLD_NOW: a function the lab's code lacks is a link error now, not a crash later.
    void* probe = dlopen(BUMPLAB_PROBE_LIBRARY, RTLD_NOW | RTLD_LOCAL);
    if (!probe) {
        // The loader's own words ("... undefined symbol: ..."), and its exit status.
        std::fprintf(stderr, "probe: error while loading shared libraries: %s\n", dlerror());
        return 127;
    }
    using Main = int (*)(int, char**);
    const Main probe_main = reinterpret_cast<Main>(dlsym(probe, "bumplab_probe_main"));
    if (!probe_main) {
        std::fprintf(stderr, "probe: %s has no bumplab_probe_main\n", BUMPLAB_PROBE_LIBRARY);
        return 127;
    }
    return probe_main(argc, argv);
}
