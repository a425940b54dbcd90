// The probes' system call filters (grader/isolation/syscall_filter.hpp says what they block).
#include "grader/isolation/syscall_filter.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <iostream>
#include <sched.h>
#include <seccomp.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <ucontext.h>
#include <unistd.h>

namespace grader::isolation {

namespace {

struct Blocked {
    const char* name;
    int nr;
};

// Filled before the filter is loaded: the handler must not call libseccomp (it allocates).
Blocked blocked[32];
int blocked_count = 0;

void on_sigsys(int, siginfo_t* info, void* context) {
    const char* name = "a system call";
    for (int i = 0; i < blocked_count; ++i)
        if (blocked[i].nr == info->si_syscall) name = blocked[i].name;
#if defined(__x86_64__)
    // clone is blocked for two reasons: a new namespace (here), or, in a case's process, a
    // new process (grader/probe/probe_main.cpp, forbid_new_processes). Its flags tell which.
    if (info->si_syscall == SCMP_SYS(clone) && context) {
        const unsigned long flags = (unsigned long)static_cast<ucontext_t*>(context)->uc_mcontext.gregs[REG_RDI];
        if (!(flags & CLONE_THREAD) && !(flags & (CLONE_NEWNS | CLONE_NEWUSER | CLONE_NEWPID | CLONE_NEWNET |
                                                  CLONE_NEWIPC | CLONE_NEWUTS | CLONE_NEWCGROUP)))
            name = "fork";
    }
    // ioctl: which of the two requests (the kernel reads the request as 32 bits, so does this).
    if (info->si_syscall == SCMP_SYS(ioctl) && context)
        name = (unsigned)static_cast<ucontext_t*>(context)->uc_mcontext.gregs[REG_RSI] == TIOCLINUX ? "ioctl TIOCLINUX"
                                                                                                 : "ioctl TIOCSTI";
#else
    (void)context;
#endif
    char line[128] = "bumplab-blocked: ";
    std::size_t n = std::strlen(line);
    for (const char* p = name; *p && n + 2 < sizeof line; ++p) line[n++] = *p;
    line[n++] = '\n';
    (void)!write(2, line, n);
    _exit(5);
}

}  // namespace

bool install_probe_filter() {
    scmp_filter_ctx ctx = seccomp_init(SCMP_ACT_ALLOW);
    if (!ctx) return false;
    bool ok = true;
    auto block = [&](const char* name) {
        const int nr = seccomp_syscall_resolve_name(name);
        if (nr == __NR_SCMP_ERROR) return;  // not a call of this architecture
        if (blocked_count < int(sizeof blocked / sizeof blocked[0])) blocked[blocked_count++] = {name, nr};
        ok = ok && seccomp_rule_add(ctx, SCMP_ACT_TRAP, nr, 0) == 0;
    };
    for (const char* name : {"fork", "vfork"})  // named here; blocked in a case's process only
        if (const int nr = seccomp_syscall_resolve_name(name); nr != __NR_SCMP_ERROR && blocked_count < 32)
            blocked[blocked_count++] = {name, nr};
    for (const char* name : {"execve", "execveat", "ptrace", "process_vm_readv", "process_vm_writev", "mount",
                             "umount2", "pivot_root", "chroot", "unshare", "setns", "bpf", "perf_event_open",
                             "keyctl", "add_key", "request_key", "io_uring_setup", "io_uring_enter",
                             "io_uring_register", "userfaultfd", "open_by_handle_at"})
        block(name);
    // socket: AF_UNIX refused quietly, every other family blocked.
    const int socket_nr = SCMP_SYS(socket);
    if (blocked_count < int(sizeof blocked / sizeof blocked[0])) blocked[blocked_count++] = {"socket", socket_nr};
    ok = ok && seccomp_rule_add(ctx, SCMP_ACT_ERRNO(EACCES), socket_nr, 1, SCMP_A0(SCMP_CMP_EQ, AF_UNIX)) == 0;
    ok = ok && seccomp_rule_add(ctx, SCMP_ACT_TRAP, socket_nr, 1, SCMP_A0(SCMP_CMP_NE, AF_UNIX)) == 0;
    // clone with a new namespace: one rule per flag (a rule compares under one mask).
    const int clone_nr = SCMP_SYS(clone);
    if (blocked_count < int(sizeof blocked / sizeof blocked[0])) blocked[blocked_count++] = {"clone (a new namespace)", clone_nr};
    for (const unsigned long flag : {CLONE_NEWNS, CLONE_NEWUSER, CLONE_NEWPID, CLONE_NEWNET, CLONE_NEWIPC,
                                     CLONE_NEWUTS, CLONE_NEWCGROUP})
        ok = ok && seccomp_rule_add(ctx, SCMP_ACT_TRAP, clone_nr, 1, SCMP_A0(SCMP_CMP_MASKED_EQ, flag, flag)) == 0;
    // ioctl: TIOCSTI and TIOCLINUX, compared as the kernel reads them (the low 32 bits).
    const int ioctl_nr = SCMP_SYS(ioctl);
    if (blocked_count < int(sizeof blocked / sizeof blocked[0])) blocked[blocked_count++] = {"ioctl TIOCSTI", ioctl_nr};
    for (const unsigned long request : {(unsigned long)TIOCSTI, (unsigned long)TIOCLINUX})
        ok = ok && seccomp_rule_add(ctx, SCMP_ACT_TRAP, ioctl_nr, 1, SCMP_A1(SCMP_CMP_MASKED_EQ, 0xFFFFFFFFul, request)) == 0;
    const int clone3_nr = seccomp_syscall_resolve_name("clone3");
    if (clone3_nr != __NR_SCMP_ERROR) ok = ok && seccomp_rule_add(ctx, SCMP_ACT_ERRNO(ENOSYS), clone3_nr, 0) == 0;
    if (ok) {
        struct sigaction sa {};
        sa.sa_sigaction = on_sigsys;
        sa.sa_flags = SA_SIGINFO;
        sigaction(SIGSYS, &sa, nullptr);
        ok = seccomp_load(ctx) == 0;  // sets no_new_privs first
    }
    seccomp_release(ctx);
    return ok;
}

// No new process (fork, vfork, clone without CLONE_THREAD; threads stay allowed, llvmpipe
// needs them). A blocked call reaches the first filter's SIGSYS handler, which names it.
bool forbid_new_processes() {
    scmp_filter_ctx ctx = seccomp_init(SCMP_ACT_ALLOW);
    if (!ctx) return false;
    bool ok = seccomp_rule_add(ctx, SCMP_ACT_TRAP, SCMP_SYS(clone), 1, SCMP_A0(SCMP_CMP_MASKED_EQ, CLONE_THREAD, 0)) == 0;
    for (const char* name : {"fork", "vfork"})
        if (const int nr = seccomp_syscall_resolve_name(name); nr != __NR_SCMP_ERROR)
            ok = ok && seccomp_rule_add(ctx, SCMP_ACT_TRAP, nr, 0) == 0;
    ok = ok && seccomp_load(ctx) == 0;
    seccomp_release(ctx);
    return ok;
}

}  // namespace grader::isolation
