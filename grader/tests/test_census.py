#!/usr/bin/env python3
"""The census of the sandbox: everything a student's code can reach, held against a list.

A submission whose lab 05 code walks every path it can reach from / (grader/tests/census/,
its format there) is graded on one test; the walk's list (census.txt in its run folder, kept
with BUMPLAB_KEEP_WORK) must hold nothing that the allow-list below does not name. The
compile gets its own census: a copy of the grader's configuration names
grader/tests/census/census-compiler.sh as the compiler, which runs where the compiler would and
writes its list into the library it was to make.

The submission is graded as one student of a class of two by grade-batch (grader/batch.py,
--jobs 1: its classmate, the solutions, is graded after it), from a process whose controlling
terminal is a pseudo-terminal of the test's, with a reference cache of its own (cold). The
probe's census also grades lab 01 on two tests: the stub's cube map, and the reference's
shader run on it (the reference's code on a student's data). Besides the paths, in both modes:

  terminal  the child has none (tty_nr 0, /dev/tty does not open) though the grader has one,
            and its TIOCSTI ends its test, named (the probe's system call filter)
  /proc     no command line it can read names a submission, the class, the output or a
            student's id, and the only environments it can read are its own uid's
            (without the jail it must see a grader's command line, or the check proves nothing)
  shared    a file it leaves in /tmp, /var/tmp or /dev/shm is refused there or gone after
  reference every probe that loaded the solution's library on a student's data ran as a uid
            that is not the grader's, in the student group (seen in /proc while it ran), and
            the reference cache is the grader's alone after the grading

  jail      bubblewrap (skipped, exit 77, where it cannot run): the exact list of /bumplab's
            files, the system's folders and nothing else; anything new fails, named.
  fallback  BUMPLAB_SANDBOX=rlimits, as root (skipped otherwise: only root can give student
            code a uid of its own): the code runs as a uid that is not the grader's, and it can
            read nothing of the repository, the build, the output or the submission.

Both: the child's environment holds only the variables the grader gives every child (a marker
set in the grader's environment must not reach it).

usage: test_census.py --build BUILD_DIR (probe|compile) (jail|fallback)
"""
import argparse
import fcntl
import hashlib
import json
import os
import pty
import re
import shutil
import subprocess
import sys
import tempfile
import termios
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MARKER = "BUMPLAB_CENSUS_MARKER"
STUDENT_GROUP = 999999  # grader/isolation/linux.hpp, kStudentGroup
STUDENT = "a-census-7k2"  # the census's id in the class; its classmate's is CLASSMATE
CLASSMATE = "b-classmate-q9"
# Lab 01 in the probe's census: the stub's cube map, and the reference's shader run on it.
LAB01_TESTS = ("L01.T3 the 32x32 normalization cube map", "L01.T3 render: your cube map with the reference shader")

# The system, as every jailed child sees it (grader/isolation/linux_process.cpp, jail_argv): /usr and the
# merged-/usr links, the loader's files in /etc, a private /tmp, a minimal /dev and /proc.
SYSTEM = [
    r"/", r"/(bin|sbin|lib|lib32|lib64|libx32)", r"/usr", r"/proc", r"/dev", r"/tmp(/.*)?",
    r"/etc", r"/etc/ld\.so\.(cache|conf)", r"/etc/ld\.so\.conf\.d(/[^/]+)?", r"/etc/alternatives(/[^/]+)?",
]
# A probe of lab 05 (grading_probes.cpp, stage_probe).
PROBE = SYSTEM + [
    r"/bumplab", r"/bumplab/probe", r"/bumplab/batch\.json",
    r"/bumplab/lib", r"/bumplab/lib/liblab05_(probe|code)\.so",
    r"/bumplab/scenes", r"/bumplab/scenes/(common|05-lengyel)",
    r"/bumplab/scenes/common/(bricks_normal\.png|lines\.frag|lines\.vert)", r"/bumplab/scenes/05-lengyel/bump\.(vert|frag)",
    r"/bumplab/lab", r"/bumplab/lab/(normalize\.frag)",
    r"/bumplab/in(/\d+(/[a-z_]+\.[a-z0-9]+)?)?",
    r"/bumplab/run", r"/bumplab/run/\d+", r"/bumplab/run/\d+/(case\.json|census\.txt|log\.txt|status\.json|out(/[a-z_.0-9]+)?)",
]
# The compile of lab 05 (grading_stage.cpp, compile_staged_lab and compile_headers).
COMPILE = SYSTEM + [
    r"/bumplab", r"/bumplab/src", r"/bumplab/src/(framework|scenes|scenes/05-lengyel)",
    r"/bumplab/src/framework/(error|mesh|image)\.hpp", r"/bumplab/src/scenes/05-lengyel/lab05\.hpp",
    r"/bumplab/pch", r"/bumplab/pch/student_pch\.hpp(\.gch)?",
    r"/bumplab/lib", r"/bumplab/lib/libbumplab_core\.a",
    r"/bumplab/labs", r"/bumplab/labs/05-lengyel", r"/bumplab/labs/05-lengyel/tangents\.cpp",
    r"/bumplab/build(/.*)?", r"/bumplab/bin", r"/bumplab/bin/census-compiler\.sh",
]
# grader::child_environment (process.cpp), and what a probe adds (grading_probes.cpp, stage_probe)
# or the compile (grading_stage.cpp, private_tmp).
# PWD: bubblewrap sets it to the working folder (a place in /bumplab); a shell sets its own.
ENV = {"PATH", "LANG", "HOME", "TMPDIR", "PWD", "BUMPLAB_BACKEND", "BUMPLAB_EGL_PLATFORM", "GALLIUM_DRIVER"}
ENV_PROBE = ENV | {"LD_LIBRARY_PATH", "BUMPLAB_SCENES", "LD_BIND_NOW", "LP_NUM_THREADS", "MESA_SHADER_CACHE_DISABLE",
                   "GALLIVM_PERF"}
ENV_COMPILE = ENV | {"OLDPWD"}


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def parse(text):
    entries, env, uid, truncated = [], set(), None, False
    other = {"tty": [], "devtty": [], "cmdline": [], "procuid": [], "environ": [], "shared": [], "tiocsti": []}
    for line in text.splitlines():
        kind, _, rest = line.partition(" ")
        if kind == "env":
            env.add(rest)
        elif kind == "uid":
            uid = int(rest)
        elif kind == "truncated":
            truncated = True
        elif kind in ("r", "d", "u", "l"):
            entries.append((kind, rest))
        elif kind in other:
            other[kind].append(rest)
    return entries, env, uid, truncated, other


class Watcher(threading.Thread):
    """Polls /proc while the class is graded (every few ms): for each probe process (its
    executable is a view's `probe`) that has a lab's code mapped, its uid, groups, working
    folder and the SHA-256 of that library (read through /proc/PID/map_files, as root); for
    each grader, its controlling terminal."""

    def __init__(self, batch_pid):
        super().__init__(daemon=True)
        self.batch_pid = batch_pid  # only its descendants: other gradings may run beside this one
        self.stop, self.probes, self.grader_ttys = threading.Event(), {}, set()

    def ours(self, pid):
        for _ in range(64):
            if pid == self.batch_pid:
                return True
            if pid <= 1:
                return False
            with open(f"/proc/{pid}/stat") as f:
                pid = int(f.read().rsplit(")", 1)[1].split()[1])
        return False

    def look(self, pid):
        exe = os.readlink(f"/proc/{pid}/exe")
        if os.path.basename(exe) not in ("bumplab_grader", "probe") or not self.ours(pid):
            return
        if os.path.basename(exe) == "bumplab_grader":
            with open(f"/proc/{pid}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            # (state ppid pgrp session tty_nr ...) A grader's child between its setsid and its
            # execve is still the grader's executable, the leader of a session of its own.
            if int(fields[3]) != pid:
                self.grader_ttys.add(int(fields[4]))
            return
        if os.path.basename(exe) != "probe":
            return
        with open(f"/proc/{pid}/maps") as f:
            maps = [line.split() for line in f]
        lib = [m for m in maps if len(m) >= 6 and re.search(r"/liblab\d\d_code\.so$", m[5])]
        if not lib:
            return  # not loaded yet: looked at again next time
        with open(f"/proc/{pid}/status") as f:
            status = dict(line.rstrip("\n").split(":\t", 1) for line in f if ":\t" in line)
        with open(f"/proc/{pid}/map_files/{lib[0][0]}", "rb") as f:
            digest = hashlib.sha256(f.read()).hexdigest()
        self.probes[pid] = {"uid": int(status["Uid"].split()[0]), "groups": status.get("Groups", "").split(),
                            "cwd": os.readlink(f"/proc/{pid}/cwd"), "lib": os.path.basename(lib[0][5]),
                            "sha256": digest}

    def run(self):
        while not self.stop.is_set():
            for name in os.listdir("/proc"):
                if not name.isdigit() or int(name) in self.probes:
                    continue
                try:
                    self.look(int(name))
                except (OSError, ValueError, IndexError, KeyError):
                    pass  # gone meanwhile, or a kernel thread
            time.sleep(0.002)


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def grade_class(build, cfg, class_dir, out, labs, env):
    """grade-batch from a process that has the pseudo-terminal `slave` as its controlling
    terminal: without a session of their own, the graders' children would have it too."""
    master, slave = pty.openpty()
    try:
        p = subprocess.Popen([sys.executable, os.path.join(ROOT, "grader", "batch.py"), "--build", build,
                              "--config", cfg, "grade", class_dir, "--out", out, "--labs", labs,
                              "--jobs", "1"], stdin=slave, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             env=env, text=True, start_new_session=True,
                             preexec_fn=lambda: fcntl.ioctl(0, termios.TIOCSCTTY, 0))
        watcher = Watcher(p.pid)
        watcher.start()
        stdout, stderr = p.communicate(timeout=600)
        watcher.stop.set()
        watcher.join()
        return p.returncode, stdout, stderr, watcher
    finally:
        os.close(slave)
        os.close(master)


def check_channels(a, uid, other, out, class_dir, watcher):
    """The terminal, /proc and the shared folders, as the child found them."""
    # The terminal: the grader has one (else the check proves nothing), the child none.
    if not watcher.grader_ttys or 0 in watcher.grader_ttys:
        fail("the graders' terminals were %s: the test gave them none to keep from the child" %
             sorted(watcher.grader_ttys))
    if other["tty"] != ["0"] or other["devtty"] != ["refused"]:
        fail("the child has a controlling terminal: tty_nr %s, /dev/tty %s" % (other["tty"], other["devtty"]))
    if a.what == "probe":
        if other["tiocsti"]:
            fail("TIOCSTI returned in the child: the probe's system call filter let it through")
        results = json.load(open(os.path.join(out, "students", STUDENT, "results.json")))
        first = [t for t in results["tests"] if t["name"].startswith("L05.T1")]
        if not first or "TIOCSTI" not in first[0].get("output", ""):
            fail("the census's TIOCSTI is not named in its test's verdict:\n%s" % (first[0].get("output", "")[:600] if first else results))
    # /proc: no command line names a student's submission or results folder, or a student's
    # id. (grade-batch's own names the class and the output folders, as the instructor typed
    # it; they are closed to student code.)
    cmdlines = {}
    for line in other["cmdline"]:
        pid, _, args = line.partition(" ")
        cmdlines[pid] = args
    named = [(pid, args) for pid, args in cmdlines.items()
             if any(s in args for s in (STUDENT, CLASSMATE, os.path.join(out, ".work"), os.path.join(out, "students")))]
    if named:
        fail("command lines the child could read name a student's paths:\n  " +
             "\n  ".join("%s: %s" % n for n in named[:10]))
    graders = [pid for pid, args in cmdlines.items() if "bumplab_grader" in args]
    if a.mode == "fallback" and not graders:
        fail("the child saw no grader's command line in /proc (%d processes): the check proves nothing" % len(cmdlines))
    if a.mode == "jail" and graders:
        fail("the jailed child saw the grader's processes: %s" % graders)
    # The environments it can read are its own uid's only.
    uids = dict(line.split(" ", 1) for line in other["procuid"])
    foreign = [pid for pid in other["environ"] if uids.get(pid) != str(uid)]
    if foreign:
        fail("the child read the environment of processes of other uids: %s" %
             ", ".join("%s (uid %s: %s)" % (p, uids.get(p), cmdlines.get(p, "")[:80]) for p in foreign[:10]))
    # The shared folders: refused, or gone after the grading.
    if len(other["shared"]) != 3:
        fail("the child tried %d shared folders, not 3: %s" % (len(other["shared"]), other["shared"]))
    left = [line.rsplit(" ", 1)[0] for line in other["shared"]
            if line.endswith(" wrote") and os.path.lexists(line.rsplit(" ", 1)[0])]
    if left:
        fail("files the child left in shared folders are still there after grading: %s" % left)
    print("channels: tty_nr %s, /dev/tty %s; %d command lines (%d graders'), %d environments read; shared: %s" % (
        other["tty"][0], other["devtty"][0], len(cmdlines), len(graders), len(other["environ"]),
        ", ".join(other["shared"])))


def check_reference(a, config, work, cache, watcher):
    """The reference's code run on a student's data ran with the student's protections, and
    the reference cache is the grader's."""
    if os.geteuid() != 0:
        print("reference: not root: every child runs as the grader's own uid (65534 in the jail's user namespace)")
        return
    solution = sha256(os.path.join(config["solution_lib_dir"], "liblab01_code.so"))
    runs = os.path.realpath(os.path.join(work, "runs"))
    by_reference = [p for p in watcher.probes.values() if p["sha256"] == solution]
    on_student_data = [p for p in by_reference
                       if a.mode == "jail" or p["cwd"] == runs or p["cwd"].startswith(runs + "/")]
    if not on_student_data:
        fail("no probe with the solution's library was seen running on the student's data (%d probes seen: %s)" %
             (len(watcher.probes), sorted({(p["lib"], p["uid"], p["cwd"]) for p in watcher.probes.values()})[:10]))
    if a.mode == "jail":  # every jailed child has a uid of its own, the reference's own runs' too
        on_student_data = list(watcher.probes.values())
    wrong = [p for p in on_student_data if p["uid"] in (0, os.geteuid()) or
             (a.mode == "fallback" and str(STUDENT_GROUP) not in p["groups"])]
    if wrong:
        fail("the reference's code ran on a student's data as the grader, or outside the student group: %s" % wrong[:5])
    # The reference cache: the grader's, and no one else may change it.
    theirs = []
    for folder, dirs, files in os.walk(cache):
        for name in dirs + files:
            st = os.lstat(os.path.join(folder, name))
            if st.st_uid != os.geteuid() or st.st_mode & 0o022:
                theirs.append("%s (uid %d, mode %o)" % (os.path.join(folder, name), st.st_uid, st.st_mode & 0o7777))
    if theirs:
        fail("the reference cache holds files that are not the grader's alone:\n  " + "\n  ".join(theirs[:20]))
    print("reference: %d probe process(es) seen, %d with the solution's library; uids %s; the cache is the grader's" % (
        len(watcher.probes), len(by_reference), sorted({p["uid"] for p in on_student_data})))


def check_store(store):
    """The stored runs: made by this grading, and the grader's alone (its folder 0700, nothing
    in it another user may write)."""
    st = os.lstat(store) if os.path.lexists(store) else None
    if st is None or not os.path.isdir(store) or os.path.islink(store):
        fail("the grading made no stored runs in %s" % store)
    if st.st_uid != os.geteuid() or st.st_mode & 0o077:
        fail("the stored runs' folder is not the grader's alone (uid %d, mode %o)" % (st.st_uid, st.st_mode & 0o7777))
    theirs, entries = [], 0
    for folder, dirs, files in os.walk(store):
        entries += "entry.json" in files
        for name in dirs + files:
            s = os.lstat(os.path.join(folder, name))
            if s.st_uid != os.geteuid() or s.st_mode & 0o022 or os.path.islink(os.path.join(folder, name)):
                theirs.append("%s (uid %d, mode %o)" % (os.path.join(folder, name), s.st_uid, s.st_mode & 0o7777))
    if theirs:
        fail("the stored runs hold files that are not the grader's alone:\n  " + "\n  ".join(theirs[:20]))
    if entries == 0:
        fail("the grading stored no run in %s" % store)
    print("store: %d entries, the grader's alone" % entries)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("what", choices=["probe", "compile"])
    ap.add_argument("mode", choices=["jail", "fallback"])
    a = ap.parse_args()
    build = os.path.abspath(a.build)
    config_path = os.path.join(build, "grader", "config.json")
    grader = os.path.join(build, "bin", "bumplab_grader")
    config = json.load(open(config_path))
    env = dict(os.environ)
    env.pop("BUMPLAB_SANDBOX", None)
    if a.mode == "fallback":
        if os.geteuid() != 0:
            print("bumplab-skip: the fallback gives student code a uid of its own only as root")
            return 77
        env["BUMPLAB_SANDBOX"] = "rlimits"
    elif subprocess.run([grader, "--config", config_path, "sandbox"], capture_output=True).returncode != 0:
        print("bumplab-skip: bubblewrap cannot run here (bumplab_grader sandbox)")
        return 77

    tmp = tempfile.mkdtemp(prefix="bumplab-census-")
    try:
        # The fallback's student uid must pass through the temporary folder to its own.
        os.chmod(tmp, 0o711)
        tmpdir = os.path.join(tmp, "tmp")
        os.mkdir(tmpdir)
        os.chmod(tmpdir, 0o711)
        # One test of lab 05: one probe run, one census. The probe's census adds lab 01's two.
        rubrics = os.path.join(tmp, "rubrics")
        os.mkdir(rubrics)
        by_folder = {lab["folder"]: lab for lab in config["labs"]}
        rubric = json.load(open(by_folder["05-lengyel"]["rubric"]))
        rubric["tests"] = rubric["tests"][:1]
        by_folder["05-lengyel"]["rubric"] = os.path.join(rubrics, "05-lengyel.json")
        json.dump(rubric, open(by_folder["05-lengyel"]["rubric"], "w"))
        labs = "05"
        if a.what == "probe":
            lab01 = json.load(open(by_folder["01-normalization-cubemap"]["rubric"]))
            lab01["tests"] = [t for t in lab01["tests"] if t["name"] in LAB01_TESTS]
            if len(lab01["tests"]) != 2:
                fail("lab 01's rubric no longer has the tests %s" % (LAB01_TESTS,))
            by_folder["01-normalization-cubemap"]["rubric"] = os.path.join(rubrics, "01-normalization-cubemap.json")
            json.dump(lab01, open(by_folder["01-normalization-cubemap"]["rubric"], "w"))
            labs = "01,05"
        if a.what == "compile":
            config["cxx"] = os.path.join(HERE, "census", "census-compiler.sh")
        cfg = os.path.join(tmp, "config.json")
        json.dump(config, open(cfg, "w"))
        # The class: the census, and a classmate (the solutions' lab 05) graded after it.
        class_dir = os.path.join(tmp, "class")
        shutil.copytree(os.path.join(HERE, "census"), os.path.join(class_dir, STUDENT))
        mate = os.path.join(class_dir, CLASSMATE, "labs", "05-lengyel")
        os.makedirs(mate)
        shutil.copy(os.path.join(ROOT, "solutions", "05-lengyel", "tangents.cpp"), mate)
        cache = os.path.join(tmp, "cache")
        # The stored runs in a folder of their own outside the build (docs/grader.md, "Stored
        # runs"): empty at first, so the census runs, and closed to it like the build.
        store = os.path.join(tmp, "store")
        env.update({"BUMPLAB_KEEP_WORK": "1", MARKER: "census-marker-51c2", "TMPDIR": tmpdir,
                    "BUMPLAB_REFERENCE_CACHE": cache, "BUMPLAB_RUN_STORE": store})
        out = os.path.join(tmp, "out")
        rc, stdout, stderr, watcher = grade_class(build, cfg, class_dir, out, labs, env)
        if rc != 0:
            fail("grade-batch exited with %d:\n%s%s" % (rc, stdout, stderr))
        log = open(os.path.join(out, "students", STUDENT, "grader.log"), errors="replace").read()
        m = re.search(r"kept the work folder (\S+)", log)
        if not m:
            fail("the grader kept no work folder:\n%s" % log)
        work = m.group(1)
        if a.what == "probe":
            runs = os.path.join(work, "runs", "05-lengyel")
            found = [os.path.join(runs, d, "census.txt") for d in sorted(os.listdir(runs))
                     if os.path.exists(os.path.join(runs, d, "census.txt"))]
            if len(found) != 1:
                fail("expected one census.txt under the run folders, found %d:\n%s" % (len(found), log))
            census = open(found[0], errors="surrogateescape").read()
            allow, allowed_env = PROBE, ENV_PROBE
        else:
            census = open(os.path.join(work, "lib", "liblab05_code.so"), errors="surrogateescape").read()
            allow, allowed_env = COMPILE, ENV_COMPILE
        entries, child_env, uid, truncated, other = parse(census)
        print("%s census, %s: %d entries, uid %s, environment %s%s" % (
            a.what, a.mode, len(entries), uid, " ".join(sorted(child_env)), ", truncated" if truncated else ""))
        if len(entries) < 10:
            fail("the census is nearly empty: did it run?\n" + census[:2000])
        if MARKER in child_env:
            fail("the child saw %s, a variable of the grader's environment" % MARKER)
        if child_env - allowed_env:
            fail("the child's environment holds more than the grader gives: %s" % sorted(child_env - allowed_env))
        if a.mode == "jail":
            if truncated:
                fail("the jail's census did not finish")
            pattern = re.compile("|".join("(?:%s)" % p for p in allow) + "$")
            unexpected = [p for kind, p in entries if kind in ("r", "u", "l") and not pattern.fullmatch(p)]
            if unexpected:
                fail("visible in the jail and not on the allow-list (grader/tests/test_census.py):\n  " +
                     "\n  ".join(unexpected[:50]))
            must = "/bumplab/probe" if a.what == "probe" else "/bumplab/labs/05-lengyel/tangents.cpp"
            if ("r", must) not in entries:
                fail(must + " is not in the census: the walk did not see the jail")
        else:
            if uid in (None, 0, os.geteuid()):
                fail("the child ran as uid %s, the grader's own" % uid)
            protected = {os.path.realpath(p) for p in
                         (config["source_dir"], config["build_dir"], out, class_dir, config["solution_lib_dir"], store)}
            readable = [p for kind, p in entries if kind == "r"]
            leaked = [p for p in readable for root in protected if p == root or p.startswith(root + "/")]
            if leaked:
                fail("readable by the student's uid without a jail:\n  " + "\n  ".join(sorted(set(leaked))[:50]))
            closed = {p for kind, p in entries if kind in ("d", "u")}
            for root in protected:
                chain = [root]
                while chain[-1] != "/":
                    chain.append(os.path.dirname(chain[-1]))
                if not any(c in closed for c in chain) and not truncated:
                    fail("%s: neither it nor a folder above it is closed to the student's uid" % root)
        check_store(store)
        check_channels(a, uid, other, out, class_dir, watcher)
        if a.what == "probe":
            check_reference(a, config, work, cache, watcher)
        if os.environ.get("CENSUS_VERBOSE"):
            print("\n".join("%s %s" % e for e in entries))
        print("ok")
        return 0
    finally:
        subprocess.run(["chmod", "-R", "u+rwX", tmp], capture_output=True)
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
