#!/usr/bin/env python3
"""The student kit's test (cmake/StudentKitTest.cmake): make a kit as ./bumplab student-kit
does, then use it as a student would.

1. ./bumplab student-kit --out WORK/kit
2. grep it: no solutions/ or grader/tests/; no file the same as one of those; no distinctive
   solution line but the accepted ones (leaks.py, known-overlaps.json); rubrics with visible
   tests only; no hidden or after-due-date test's name anywhere, nor its reference data; the
   reference data of exactly the self-checked tests;
3. in the kit, ./bumplab test with the stubs: must fail, every failed test a task test of its
   lab ("labNN:LNN.Tk ...") and each lab's among them, and nothing else failing;
4. the solutions copied into the kit's labs/ (a student who is done): ./bumplab test passes
   and ./bumplab check gives full marks on every public self-checked test;
5. the corpus's wrong lab 05 (scenes/05-lengyel/instructor-only/corpus/05-no-gram-schmidt, its change.patch
   applied to solutions/) copied in:
   ./bumplab check 05 in the kit must give every public test the status and score that the
   instructors' grader (BUILD_DIR's, with solutions/ and the hidden tests) gives it.

Usage: test_kit.py --root SOURCE_DIR --build BUILD_DIR --work DIR [--ccache-dir DIR --build-type T]
[--quick-build] [--keep]. --ccache-dir: the main build's ccache folder (CMakeLists.txt); the kit is
configured with the main build's type and compiles through that cache, so that only what differs
from the main tree is compiled (the counts are printed). Without it (no ccache), --quick-build
configures the kit's build folder before ./bumplab does, without optimisation
(CMAKE_BUILD_TYPE=None, -DNDEBUG as in Release): about a third less compile time than the
Release build a student's ./bumplab makes, with the same sources, targets and tests (the
grader compiles the lab code with its own -O1 either way). WORK/kit and its build are removed
at the end unless the test failed or --keep is given. Prints "bumplab-kit-step: ..." with the
time of each step.
"""
import argparse
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, HERE)
import leaks  # noqa: E402
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "grader", "tests"))
import run_corpus  # noqa: E402  the corpus's entries, patches applied
import corpus  # noqa: E402
from make_kit import EXCLUDED, marked, reference_index  # noqa: E402

START = time.monotonic()


class Failed(Exception):
    pass


# The wrong submission of the corpus graded both ways at the end (one mistake, in lab 05).
WRONG_SUBMISSION = "05-no-gram-schmidt"


def step(what):
    print("bumplab-kit-step: %6.1f s  %s" % (time.monotonic() - START, what), flush=True)


def run(cmd, cwd, env, log):
    """Runs cmd with its output into the file log; returns (exit status, output)."""
    with open(log, "w") as f:
        rc = subprocess.call(cmd, cwd=cwd, env=env, stdout=f, stderr=subprocess.STDOUT)
    with open(log, errors="replace") as f:
        return rc, f.read()


def tail(text, n=60):
    return "\n".join(text.splitlines()[-n:])


def files_of(tree):
    for dirpath, dirnames, filenames in os.walk(tree):
        dirnames.sort()
        for name in sorted(filenames):
            yield os.path.join(dirpath, name)


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def rubric_tests(tree):
    """{lab folder: its rubric's tests} of every scenes/NN-topic/rubric.json in tree."""
    out = {}
    scenes = os.path.join(tree, "scenes")
    for name in sorted(os.listdir(scenes)):
        path = os.path.join(scenes, name, "rubric.json")
        if name[:2].isdigit() and os.path.isfile(path):
            with open(path, encoding="utf-8") as f:
                out[name] = json.load(f)["tests"]
    return out


def check_contents(root, kit):
    problems = []
    for d in ("solutions", "tangents", "grader/tests", ".ci", "tools", ".git"):
        if os.path.exists(os.path.join(kit, d)):
            problems.append("the kit has %s/" % d)
    for lab in os.listdir(os.path.join(kit, "scenes")):
        if os.path.exists(os.path.join(kit, "scenes", lab, "instructor-only")):
            problems.append("the kit has scenes/%s/instructor-only/" % lab)
    # Every path make_kit leaves out (the fast Lengyel and the MikkTSpace generators among them:
    # instructors' code that leaks.py's scan of solutions/ would not see).
    for rel in EXCLUDED:
        if os.path.exists(os.path.join(kit, rel)):
            problems.append("the kit has %s, which make_kit.py leaves out (%s)" % (rel, EXCLUDED[rel]))
    # Every file the tree marks instructor-only (its first line), wherever it is.
    marked_files = 0
    for top in sorted(os.listdir(root)):
        if top in ("build", "out", ".git", "node_modules") or top.startswith("build-"):
            continue
        for p in files_of(os.path.join(root, top)) if os.path.isdir(os.path.join(root, top)) else [os.path.join(root, top)]:
            rel = os.path.relpath(p, root)
            if "node_modules" in rel.split(os.sep) or not marked(root, rel):
                continue
            marked_files += 1
            if os.path.exists(os.path.join(kit, rel)):
                problems.append("the kit has %s, marked instructor-only (%s)" % (rel, marked(root, rel)))
    if marked_files < 7:
        problems.append("only %d files of the tree are marked instructor-only: is the marker gone?" % marked_files)
    for rel in ("framework/mikktspace.cpp", "framework/tangents.cpp", "tangents/tangents.cpp"):
        if os.path.exists(os.path.join(kit, rel)):
            problems.append("the kit has %s" % rel)
    # No file of solutions/ or of the corpus, whole (short shaders included).
    secret = {}
    trees = ["solutions", "grader/tests"] + ["scenes/%s/instructor-only" % lab for lab in os.listdir(os.path.join(root, "scenes"))
                                             if os.path.isdir(os.path.join(root, "scenes", lab, "instructor-only"))]
    for tree in trees:
        for p in files_of(os.path.join(root, tree)):
            if os.path.getsize(p) > 0:
                secret.setdefault(sha(p), os.path.relpath(p, root))
    texts = {}
    for p in files_of(kit):
        rel = os.path.relpath(p, kit)
        if sha(p) in secret:
            problems.append("%s is the same file as %s" % (rel, secret[sha(p)]))
        t = leaks.read_text(p)
        if t is not None:
            texts[rel] = t
    # Solution lines.
    lines = leaks.solution_lines(os.path.join(root, "solutions"), os.path.join(root, "labs"))
    if len(lines) < 50:
        problems.append("only %d distinctive solution lines found: is solutions/ complete?" % len(lines))
    known = leaks.load_known_overlaps(root=root)
    found, accepted = leaks.scan(kit, lines, known)
    if found:
        problems.append("solution code in the kit:\n" + leaks.describe(found, 50))
    stale = known - {(h[0], h[2]) for h in accepted}
    for f, l in sorted(stale):
        print("note: known-overlaps.json lists a line no longer in the kit: %s: %s" % (f, l))
    # Hidden and after-due-date tests: not in the rubrics, not named anywhere, no reference data.
    full = rubric_tests(root)
    kit_rubrics = rubric_tests(kit)
    if sorted(kit_rubrics) != sorted(full):
        problems.append("the kit's rubrics %s are not the tree's %s" % (sorted(kit_rubrics), sorted(full)))
    index = reference_index(root)  # what bumplab_grader reference wrote: the self-checked tests
    expected_reference = set()
    self_checked = 0
    for lab, tests in full.items():
        kit_names = [t["name"] for t in kit_rubrics.get(lab, [])]
        for t in kit_rubrics.get(lab, []):
            if t.get("visibility", "visible") != "visible":
                problems.append("%s: the kit's rubric has '%s' (%s)" % (lab, t["name"], t["visibility"]))
        for t in tests:
            visible = t.get("visibility", "visible") == "visible"
            if visible and t["name"] not in kit_names:
                problems.append("%s: the visible test '%s' is missing from the kit's rubric" % (lab, t["name"]))
            if not visible:
                for rel, text in texts.items():
                    if t["name"] in text:
                        problems.append("%s names the %s test '%s'" % (rel, t["visibility"], t["name"]))
            if t["name"] in index.get(lab, {}):
                if not visible:
                    problems.append("grader/reference/%s/index.json lists the %s test '%s'" % (lab, t["visibility"], t["name"]))
                expected_reference.add((lab, index[lab][t["name"]]))
                self_checked += 1
    ref = os.path.join(kit, "grader", "reference")
    have = {(lab, d) for lab in os.listdir(ref) if os.path.isdir(os.path.join(ref, lab))
            for d in os.listdir(os.path.join(ref, lab)) if d != "index.json"}
    for lab, d in sorted(have - expected_reference):
        problems.append("grader/reference/%s/%s: not the data of a self-checked test" % (lab, d))
    for lab, d in sorted(expected_reference - have):
        problems.append("grader/reference/%s/%s is missing" % (lab, d))
    if problems:
        raise Failed("the kit's contents:\n  " + "\n  ".join(problems))
    print("contents: %d files, %d distinctive solution lines absent (%d accepted overlaps), "
          "%d self-checked tests' reference data, no hidden test" % (len(list(files_of(kit))), len(lines),
                                                                      len(accepted), self_checked))
    return self_checked


def ccache_counts(ccache, cache_dir):
    """ccache's counters for the folder (--print-stats: name and count, a tab between)."""
    r = subprocess.run([ccache, "--print-stats"], env=dict(os.environ, CCACHE_DIR=cache_dir),
                       stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    counts = {}
    for line in r.stdout.splitlines():
        name, _, value = line.partition("\t")
        if value.strip().isdigit():
            counts[name] = int(value)
    return counts


def failed_tests(ctest_output):
    part = ctest_output.split("The following tests FAILED:", 1)
    if len(part) < 2:
        return []
    return [m.group(1) for m in re.finditer(r"^\s*\d+ - (.*?) \([^()]*\)\s*$", part[1], re.M)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--build", required=True, help="the instructors' build folder (its grader)")
    ap.add_argument("--work", required=True)
    ap.add_argument("--quick-build", action="store_true")
    ap.add_argument("--ccache-dir", default="", help="the main build's ccache folder: the kit's build uses it")
    ap.add_argument("--build-type", default="Release", help="with --ccache-dir: the main build's CMAKE_BUILD_TYPE")
    ap.add_argument("--keep", action="store_true")
    args = ap.parse_args()
    root = os.path.realpath(args.root)
    work = os.path.realpath(args.work)
    kit = os.path.join(work, "kit")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    env = dict(os.environ)
    env["BUMPLAB_BUILD_DIR"] = os.path.join(kit, "build")  # never the instructors' build
    env.pop("DISPLAY", None)
    ok = False
    try:
        step("making the kit")
        rc, out = run([os.path.join(root, "bumplab"), "student-kit", "--out", kit], root, env,
                      os.path.join(work, "student-kit.log"))
        if rc != 0:
            raise Failed("./bumplab student-kit failed (%d):\n%s" % (rc, tail(out)))
        step("checking what it holds")
        self_checked = check_contents(root, kit)

        ccache = shutil.which("ccache") if args.ccache_dir else None
        if ccache:
            # The main build's cache and flags: the kit's sources that are the tree's compile
            # to what the main build made, and only what differs is compiled.
            env["BUMPLAB_CCACHE_DIR"] = args.ccache_dir
            step("configuring the kit's build like the main build's, with its ccache (%s)" % args.build_type)
            rc, out = run(["cmake", "-S", kit, "-B", env["BUMPLAB_BUILD_DIR"], "-G", "Ninja",
                           "-DCMAKE_BUILD_TYPE=" + args.build_type], kit, env, os.path.join(work, "configure.log"))
            if rc != 0:
                raise Failed("configuring the kit failed (%d):\n%s" % (rc, tail(out)))
            before = ccache_counts(ccache, args.ccache_dir)
        elif args.quick_build:
            step("configuring the kit's build without optimisation (--quick-build)")
            rc, out = run(["cmake", "-S", kit, "-B", env["BUMPLAB_BUILD_DIR"], "-G", "Ninja",
                           "-DCMAKE_BUILD_TYPE=None", "-DCMAKE_C_FLAGS=-DNDEBUG", "-DCMAKE_CXX_FLAGS=-DNDEBUG"],
                          kit, env, os.path.join(work, "configure.log"))
            if rc != 0:
                raise Failed("configuring the kit failed (%d):\n%s" % (rc, tail(out)))
        step("./bumplab test with the stubs (builds the kit)")
        rc, out = run(["./bumplab", "test"], kit, env, os.path.join(work, "test-stubs.log"))
        failed = failed_tests(out)
        if rc == 0 or not failed:
            raise Failed("with the stubs ./bumplab test should fail, naming the tasks' tests; it gave %d:\n%s"
                         % (rc, tail(out)))
        labs = sorted(d for d in os.listdir(os.path.join(kit, "labs")) if re.match(r"\d\d-", d))
        other = [n for n in failed if not re.match(r"^lab(\d\d)( gl)?: ?L\1\.T\d+ ", n)]
        if other:
            raise Failed("with the stubs, tests that are not a lab's task tests fail:\n  %s\n%s"
                         % ("\n  ".join(other), tail(out)))
        missing = [l for l in labs if not any(n.startswith("lab%s" % l[:2]) for n in failed)]
        if missing:
            raise Failed("with the stubs no test of %s fails" % ", ".join(missing))
        print("stubs: %d task tests fail, of labs %s" % (len(failed), " ".join(l[:2] for l in labs)))
        if ccache:
            after = ccache_counts(ccache, args.ccache_dir)
            hits = sum(after.get(k, 0) - before.get(k, 0) for k in ("direct_cache_hit", "preprocessed_cache_hit"))
            misses = after.get("cache_miss", 0) - before.get("cache_miss", 0)
            print("the kit's build: %d compiles from the main build's cache, %d compiled" % (hits, misses))

        step("the solutions copied into labs/; ./bumplab test")
        sol = os.path.join(root, "solutions")
        for p in files_of(sol):
            dst = os.path.join(kit, "labs", os.path.relpath(p, sol))
            if not os.path.isdir(os.path.dirname(dst)):
                raise Failed("solutions/%s has no lab folder in the kit" % os.path.relpath(p, sol))
            shutil.copy(p, dst)  # a new mtime, so that the build sees the change
        rc, out = run(["./bumplab", "test"], kit, env, os.path.join(work, "test-solutions.log"))
        if rc != 0:
            raise Failed("with the solutions in labs/, ./bumplab test failed (%d):\n%s" % (rc, tail(out)))
        m = re.search(r"(\d+)% tests passed, 0 tests failed out of (\d+)", out)
        print("solutions: %s" % (m.group(0) if m else "passed"))

        step("./bumplab check")
        rc, out = run(["./bumplab", "check"], kit, env, os.path.join(work, "check.log"))
        results = os.path.join(kit, "out", "check", "results.json")
        if rc != 0 or not os.path.isfile(results):
            raise Failed("./bumplab check failed (%d):\n%s" % (rc, tail(out)))
        with open(results) as f:
            r = json.load(f)
        tests = r["tests"]
        bad = ["%s: %s of %s" % (t["name"], t["score"], t["max_score"]) for t in tests
               if t["score"] != t["max_score"] or t.get("status") != "passed"]
        if bad or len(tests) != self_checked or r["score"] != sum(t["max_score"] for t in tests):
            raise Failed("./bumplab check with the solutions: %s of %s, %d tests (expected %d)\n  %s\n%s"
                         % (r["score"], sum(t["max_score"] for t in tests), len(tests), self_checked,
                            "\n  ".join(bad), tail(out, 30)))
        print("check: %s of %s, all %d public self-checked tests passed" % (r["score"], r["score"], len(tests)))

        # A student's mistake: the self-check in the kit (shipped data, no solutions/) must
        # give every public test the verdict and score the instructors' grading gives it.
        # The entry as a submission (solutions/ with its change.patch applied, run_corpus.py).
        step("%s in the kit's labs/: ./bumplab check %s, then the instructors' grade"
             % (WRONG_SUBMISSION, WRONG_SUBMISSION[:2]))
        staged = os.path.join(work, "wrong")
        with open(os.path.join(corpus.entry_dir(WRONG_SUBMISSION, root), "expect.json")) as f:
            run_corpus.stage(WRONG_SUBMISSION, json.load(f), staged)
        wrong = os.path.join(staged, "labs")
        for p in files_of(wrong):
            shutil.copy(p, os.path.join(kit, "labs", os.path.relpath(p, wrong)))
        rc, out = run(["./bumplab", "check", WRONG_SUBMISSION[:2]], kit, env, os.path.join(work, "check-wrong.log"))
        if not os.path.isfile(results):
            raise Failed("./bumplab check %s wrote no results (%d):\n%s" % (WRONG_SUBMISSION[:2], rc, tail(out)))
        with open(results) as f:
            checked = json.load(f)["tests"]
        graded_dir = os.path.join(work, "graded")
        rc, out = run([os.path.join(args.build, "bin", "bumplab_grader"), "--config",
                       os.path.join(args.build, "grader", "config.json"), "grade", wrong, "--out", graded_dir,
                       "--labs", WRONG_SUBMISSION[:2]], root, env, os.path.join(work, "grade-wrong.log"))
        if rc != 0:
            raise Failed("the instructors' grader failed on %s (%d):\n%s" % (WRONG_SUBMISSION, rc, tail(out)))
        with open(os.path.join(graded_dir, "results.json")) as f:
            graded = {t["name"]: t for t in json.load(f)["tests"]}
        differ = ["%s: %s %s/%s in the self-check, %s when graded" % (
                      t["name"], t["status"], t["score"], t["max_score"],
                      ("%s %s/%s" % (graded[t["name"]]["status"], graded[t["name"]]["score"],
                                     graded[t["name"]]["max_score"])) if t["name"] in graded else "absent")
                  for t in checked
                  if t["name"] not in graded or (t["status"], t["score"]) != (graded[t["name"]]["status"],
                                                                              graded[t["name"]]["score"])]
        n_failed = sum(t["status"] == "failed" for t in checked)
        if differ or not checked or n_failed == 0:
            raise Failed("./bumplab check %s and grading disagree (%d tests, %d failed):\n  %s"
                         % (WRONG_SUBMISSION[:2], len(checked), n_failed, "\n  ".join(differ)))
        print("check %s with %s: the same %d verdicts as grading (%d failed)"
              % (WRONG_SUBMISSION[:2], WRONG_SUBMISSION, len(checked), n_failed))
        ok = True
        step("done")
    except Failed as e:
        print("FAILED: %s" % e)
        print("(the kit and the logs are kept in %s)" % work)
        return 1
    finally:
        if ok and not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
