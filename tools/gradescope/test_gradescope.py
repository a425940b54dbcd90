#!/usr/bin/env python3
"""Tests ./bumplab gradescope end to end in a fake /autograder (cmake/GradescopeTest.cmake).

    test_gradescope.py --work DIR

1. ./bumplab gradescope --labs 01 makes the zip; its layout is checked (setup.sh and
   run_autograder at the root, no build output, no test corpus).
2. The zip is unpacked into DIR/autograder/source, as Gradescope does, and setup.sh runs there:
   the packages are installed here, so it only checks them; it builds its own build/ and grades
   the reference once (which fills the reference cache and must give full marks).
3. run_autograder, copied to DIR/autograder/run_autograder as Gradescope copies it, grades with
   AUTOGRADER_ROOT=DIR/autograder and BUMPLAB_SANDBOX=rlimits (the fallback, as Gradescope's
   container cannot run bubblewrap): (a) the reference's files uploaded flat: full marks;
   (b) a wrong submission of the corpus (01-negative-y-face-flipped) as a zip's folders, with a
   stray README.md: a lower score, its failing tests and diagnostics, README.md named as not used;
   (c) an empty submission, a garbage file, and a broken archive: a valid results.json with a
   clear message and score 0; (d) the grader out of time (BUMPLAB_GS_TIMEOUT): a valid
   results.json that says so. Every results.json is checked against Gradescope's schema.
4. Memory: each run_autograder runs in its own memory cgroup (v2, or v1 here) limited to
   768 MiB like Gradescope's default container, where this machine allows it; the peak is
   measured three ways and printed: the cgroup's maximum usage (RSS and page cache, what a
   container's limit counts), the summed RSS of all its processes sampled every 20 ms, and
   the largest single process's maximum RSS (getrusage of the children). The last two must be
   under 768 MB, and no run may be killed.

DIR is emptied first and removed at the end (BUMPLAB_KEEP_WORK keeps it).
"""
import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import threading
import time
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "grader", "tests"))
sys.dont_write_bytecode = True
from run_corpus import entry_files  # noqa: E402  a corpus entry's files, its patch applied
import corpus  # noqa: E402  the corpus's entries, by name
LAB = "01-normalization-cubemap"
LIMIT = 768 * 1024 * 1024  # Gradescope's default: a container of 768 MB (Docker's 768m)
BUDGET = 768 * 1000 * 1000  # what the measured RSS must stay under

TOP_KEYS = {"score", "execution_time", "output", "output_format", "visibility", "stdout_visibility",
            "extra_data", "tests", "leaderboard"}
TEST_KEYS = {"score", "max_score", "status", "name", "name_format", "number", "output", "output_format",
             "tags", "visibility", "extra_data"}
VISIBILITIES = {"visible", "hidden", "after_due_date", "after_published"}
FORMATS = {"text", "html", "simple_format", "md", "ansi"}

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print(f"FAIL: {what}")
    return cond


def check_schema(r, case):
    """Gradescope's results.json (gradescope-autograders.readthedocs.io/en/latest/specs/)."""
    check(isinstance(r, dict), f"{case}: results.json is an object")
    check(set(r) <= TOP_KEYS, f"{case}: unknown top-level keys {set(r) - TOP_KEYS}")
    check(isinstance(r.get("score"), (int, float)), f"{case}: a numeric score")
    check(isinstance(r.get("output", ""), str) and r.get("output"), f"{case}: a top-level output for the student")
    check(r.get("visibility", "visible") in VISIBILITIES, f"{case}: visibility")
    check(r.get("stdout_visibility", "hidden") in VISIBILITIES, f"{case}: stdout_visibility")
    check(isinstance(r.get("execution_time", 0), (int, float)), f"{case}: execution_time in seconds")
    tests = r.get("tests")
    if not check(isinstance(tests, list) and tests, f"{case}: a non-empty tests list"):
        return
    for t in tests:
        name = t.get("name", "?")
        check(set(t) <= TEST_KEYS, f"{case}: {name}: unknown keys {set(t) - TEST_KEYS}")
        check(isinstance(t.get("name"), str) and t["name"], f"{case}: every test has a name")
        check(isinstance(t.get("score"), (int, float)) and isinstance(t.get("max_score"), (int, float)),
              f"{case}: {name}: numeric score and max_score")
        check(0 <= t.get("score", 0) <= max(t.get("max_score", 0), 0) or t.get("max_score") == 0,
              f"{case}: {name}: 0 <= score <= max_score")
        check(t.get("status") in ("passed", "failed"), f"{case}: {name}: status passed or failed")
        check(t.get("visibility", "visible") in VISIBILITIES, f"{case}: {name}: visibility")
        check(t.get("output_format", "text") in FORMATS, f"{case}: {name}: output_format")
        check(isinstance(t.get("number", ""), str), f"{case}: {name}: number is a string")
        check(isinstance(t.get("tags", []), list), f"{case}: {name}: tags is a list")


# --- memory ------------------------------------------------------------------------------------

class MemoryCgroup:
    """A memory cgroup of its own for one run, limited like Gradescope's container; None-ish
    (path None) where this machine has none we may create."""

    def __init__(self, name):
        self.path, self.version = None, None
        try:
            with open("/proc/self/cgroup") as f:
                lines = f.read().splitlines()
        except OSError:
            return
        for line in lines:
            _, controllers, path = line.split(":", 2)
            if controllers == "memory" and os.path.isdir("/sys/fs/cgroup/memory"):
                base, self.version = "/sys/fs/cgroup/memory" + path, 1
            elif controllers == "" and os.path.exists("/sys/fs/cgroup/cgroup.controllers"):
                base, self.version = "/sys/fs/cgroup" + path, 2
            else:
                continue
            try:
                p = os.path.join(base, name)
                os.makedirs(p, exist_ok=True)
                limit = "memory.limit_in_bytes" if self.version == 1 else "memory.max"
                with open(os.path.join(p, limit), "w") as f:
                    f.write(str(LIMIT))
                self.path = p
                return
            except OSError:
                self.path, self.version = None, None

    def enter(self):  # in the child, before exec
        if self.path:
            with open(os.path.join(self.path, "cgroup.procs"), "w") as f:
                f.write(str(os.getpid()))

    def pids(self):
        try:
            with open(os.path.join(self.path, "cgroup.procs")) as f:
                return [int(p) for p in f.read().split()]
        except (OSError, TypeError):
            return []

    def read(self, name):
        try:
            with open(os.path.join(self.path, name)) as f:
                return f.read()
        except (OSError, TypeError):
            return ""

    def peak(self):
        v = self.read("memory.max_usage_in_bytes" if self.version == 1 else "memory.peak").strip()
        return int(v) if v.isdigit() else None

    def oom_kills(self):
        text = self.read("memory.oom_control" if self.version == 1 else "memory.events")
        for line in text.splitlines():
            if line.startswith("oom_kill "):
                return int(line.split()[1])
        return 0

    def remove(self):
        if self.path:
            for _ in range(50):
                try:
                    os.rmdir(self.path)
                    return
                except OSError:
                    time.sleep(0.1)


def descendants(pid):
    """pid and all its descendants, from /proc (when there is no cgroup to list them)."""
    children = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
                children.setdefault(ppid, []).append(int(entry))
            except (OSError, IndexError, ValueError):
                pass
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        todo += children.get(p, [])
    return out


def rss(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def run_measured(cmd, cwd, env, name):
    """Runs cmd in a cgroup of its own; returns (exit status, printed output, memory figures)."""
    cg = MemoryCgroup(name)
    log_path = os.path.join(cwd, f".{name}.log")
    with open(log_path, "wb") as log:
        p = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=log, stderr=subprocess.STDOUT, preexec_fn=cg.enter)
        tree_peak = [0]
        done = threading.Event()

        def sample():
            while not done.is_set():
                pids = cg.pids() if cg.path else descendants(p.pid)
                tree_peak[0] = max(tree_peak[0], sum(rss(q) for q in pids))
                done.wait(0.02)

        sampler = threading.Thread(target=sample)
        sampler.start()
        _, status, usage = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        done.set()
        sampler.join()
    # ru_maxrss of wait4: the largest maximum RSS among the run and the descendants it waited for.
    largest = usage.ru_maxrss * 1024
    mem = {"cgroup": cg.version, "cgroup_peak": cg.peak(), "tree_rss_peak": tree_peak[0],
           "largest_process": largest, "oom_kills": cg.oom_kills()}
    cg.remove()
    with open(log_path, errors="replace") as f:
        out = f.read()
    os.remove(log_path)
    return p.returncode, out, mem


def mib(v):
    return "n/a" if v is None else f"{v / (1 << 20):.0f} MiB"


# --- the cases ---------------------------------------------------------------------------------

def lay_out(submission, files):
    shutil.rmtree(submission, ignore_errors=True)
    os.makedirs(submission)
    for rel, data in files.items():
        path = os.path.join(submission, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as f:
            f.write(data)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", required=True)
    work = os.path.abspath(ap.parse_args().work)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    t0 = time.monotonic()
    times = {}

    # 1. the zip
    zip_path = os.path.join(work, "autograder.zip")
    r = subprocess.run([os.path.join(ROOT, "bumplab"), "gradescope", "--out", zip_path, "--labs", "01"],
                       capture_output=True, text=True)
    print(r.stdout + r.stderr)
    if not check(r.returncode == 0 and os.path.isfile(zip_path), "./bumplab gradescope makes the zip"):
        return
    with zipfile.ZipFile(zip_path) as z:
        names = z.namelist()
        check("setup.sh" in names and "run_autograder" in names, "setup.sh and run_autograder at the zip's root")
        check(not any(n.startswith(("build", "out/")) for n in names), "no build output in the zip")
        check(not any(n.startswith(("grader/tests/submissions", "grader/reference/")) or "/instructor-only/" in n
                      for n in names),
              "no test corpus or self-check data in the zip")
        check(f"solutions/{LAB}/cubemap.cpp" in names, "the reference solutions are in the zip")
        check(z.read("gradescope/labs.txt").decode().split() == [LAB], "the zip grades lab 01 only")
        source = os.path.join(work, "autograder", "source")
        for info in z.infolist():  # as unzip does: the files with their modes
            z.extract(info, source)
            mode = (info.external_attr >> 16) & 0o777
            if mode:
                os.chmod(os.path.join(source, info.filename), mode)
    times["zip"] = time.monotonic() - t0

    # 2. setup.sh, in the unpacked zip
    t = time.monotonic()
    r = subprocess.run(["bash", os.path.join(source, "setup.sh")], cwd=source, capture_output=True, text=True)
    times["setup.sh"] = time.monotonic() - t
    print("--- setup.sh\n" + r.stdout[-4000:] + r.stderr[-4000:])
    if not check(r.returncode == 0, "setup.sh succeeds"):
        return
    check("the reference scores" in r.stdout and "all " in r.stdout, "setup.sh checked the packages and the reference")
    cache = os.path.join(source, "build", "grader", "reference-cache", LAB)
    check(os.path.isdir(cache) and os.listdir(cache), "setup.sh filled the reference cache")

    agroot = os.path.join(work, "autograder")
    shutil.copy2(os.path.join(source, "run_autograder"), os.path.join(agroot, "run_autograder"))
    submission, results = os.path.join(agroot, "submission"), os.path.join(agroot, "results")
    sol = os.path.join(ROOT, "solutions", LAB)
    wrong = corpus.entry_dir("01-negative-y-face-flipped")
    expect = json.loads(read(os.path.join(wrong, "expect.json")))
    cases = [
        ("reference-flat", {f: read(os.path.join(sol, f)) for f in sorted(os.listdir(sol))}, {}),
        ("wrong-folders", {f"labs/{LAB}/cubemap.cpp": entry_files("01-negative-y-face-flipped")[f"labs/{LAB}/cubemap.cpp"],
                           f"labs/{LAB}/normalize.frag": read(os.path.join(sol, "normalize.frag")),
                           "README.md": b"my notes\n"}, {}),
        ("empty", {}, {}),
        ("garbage-file", {"essay.docx": os.urandom(3000)}, {}),
        ("garbage-archive", {"labs.zip": b"PK\x03\x04" + os.urandom(2000)}, {}),
        ("grader-out-of-time", {f: read(os.path.join(sol, f)) for f in sorted(os.listdir(sol))},
         {"BUMPLAB_GS_TIMEOUT": "0.05"}),
    ]
    mems = {}
    got = {}
    for name, files, extra_env in cases:
        lay_out(submission, files)
        shutil.rmtree(results, ignore_errors=True)
        # Gradescope's container (Docker's default profile) cannot make bubblewrap's
        # namespaces: grade as there, in the fallback (as root here: a uid of its own per
        # child, the trees closed to it; docs/grader.md, "Without bubblewrap").
        env = dict(os.environ, AUTOGRADER_ROOT=agroot, BUMPLAB_SANDBOX="rlimits", **extra_env)
        env.pop("BUMPLAB_KEEP_WORK", None)
        t = time.monotonic()
        status, out, mem = run_measured([os.path.join(agroot, "run_autograder")], agroot, env, f"bumplab-gs-{os.getpid()}-{name}")
        times[name] = time.monotonic() - t
        mems[name] = mem
        print(f"--- {name}: exit {status}, {times[name]:.1f} s\n{out[-3000:]}")
        try:
            r = json.loads(read(os.path.join(results, "results.json")))
        except (OSError, ValueError) as e:
            check(False, f"{name}: results.json is valid JSON ({e})")
            continue
        check(status == 0, f"{name}: run_autograder exits 0")
        check_schema(r, name)
        got[name] = r
        check(mem["oom_kills"] == 0, f"{name}: not killed for memory")

    def total(r):
        return sum(t["max_score"] for t in r["tests"])

    if "reference-flat" in got:
        r = got["reference-flat"]
        check(r["score"] == total(r) and total(r) > 0, f"reference: full marks ({r['score']} / {total(r)})")
        check(all(t["status"] == "passed" for t in r["tests"]), "reference: every test passed")
        check("graded: cubemap.cpp as labs/01-normalization-cubemap/cubemap.cpp" in r["output"],
              "reference: the flat upload is mapped into its lab folder")
        check(all(t.get("tags") == [LAB] for t in r["tests"]), "reference: only lab 01 is graded")
    if "wrong-folders" in got:
        r = got["wrong-folders"]
        full = total(got.get("reference-flat", r))
        check(0 < r["score"] < full, f"wrong submission: a lower score ({r['score']} / {full})")
        by_name = {t["name"]: t for t in r["tests"]}
        for e in expect["expect"]:
            t = by_name.get(e["test"])
            check(t is not None and t["status"] == "failed" and e["diagnostic"] in t["output"],
                  f"wrong submission: {e['test']} failed with '{e['diagnostic']}'")
        check("not used: README.md" in r["output"], "wrong submission: README.md named as not used")
    for name, needle in [("empty", "The submission is empty"),
                         ("garbage-file", "No file of this submission belongs"),
                         ("garbage-archive", "The archive labs.zip cannot be used"),
                         ("grader-out-of-time", "ran out of time")]:
        if name in got:
            r = got[name]
            check(r["score"] == 0 and needle in r["output"], f"{name}: score 0 and the message '{needle}'")

    print("\nmemory of each run_autograder (limit of its cgroup: 768 MiB where one could be made):")
    for name, m in mems.items():
        print(f"  {name}: cgroup v{m['cgroup']} max usage {mib(m['cgroup_peak'])} (RSS and page cache); "
              f"summed RSS of its processes {mib(m['tree_rss_peak'])} (sampled every 20 ms); "
              f"largest process {mib(m['largest_process'])} (getrusage)")
        check(m["tree_rss_peak"] < BUDGET and m["largest_process"] < BUDGET, f"{name}: memory under 768 MB")
    times["total"] = time.monotonic() - t0
    print("wall time: " + ", ".join(f"{k} {v:.1f} s" for k, v in times.items()))


if __name__ == "__main__":
    try:
        main()
    finally:
        if not os.environ.get("BUMPLAB_KEEP_WORK"):
            for i, a in enumerate(sys.argv):
                if a == "--work" and i + 1 < len(sys.argv):
                    shutil.rmtree(os.path.abspath(sys.argv[i + 1]), ignore_errors=True)
    if failures:
        print(f"\n{len(failures)} check(s) failed")
        sys.exit(1)
    print("\nall checks passed")
