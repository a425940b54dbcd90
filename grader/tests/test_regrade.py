#!/usr/bin/env python3
"""A regrade from stored runs says what a full grading says, byte for byte (docs/grader.md,
"Stored runs"), and byte-identical submissions are run once.

  test_regrade.py --build BUILD corpus [--jobs 2] [--only h-|NN-] [NAME...]
  test_regrade.py --build BUILD class

corpus: every entry (grader/tests/corpus.py; those marked "both_sandboxes" a second time
without bubblewrap, as ctest grades them) is graded through run_corpus.py three times: with an
empty store of its own and the rubrics as they are (which fills the store), then with the
rubrics changed (grader/tests/rubric_change.py: a tolerance, points, a hint, a visibility, a new
test) from that store, and with the same changed rubrics and no store at all. The last two
must agree: run_corpus.py's and the grader's exit statuses, results.json byte for byte (but for
its "execution_time", and run_corpus.py's temporary folder's name) and the self-check's
results; and the regrade must have run no case the first grading stored (the new test's case
and the cases that were not stored, a limit's or a run made alone, run again).

class: a class of eight (the solutions twice, the untouched stubs twice, four corpus entries, one
of them a lab 02 shader that a case of the reference's code runs: case.student_files)
is graded by grade-batch with an empty store; the second of each identical pair must have run
no probe and no compile (timings.json). Then the rubrics change, and the class graded again
from the store (--regrade) and graded afresh without a store must give the same results.json
for every student, byte for byte (but for "execution_time").
"""
import argparse
import concurrent.futures
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corpus as corpus_entries  # noqa: E402  (grader/tests/corpus.py: the entries, by name)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, HERE)
from compare_corpus import TEMPORARY, differences, grade, variants  # noqa: E402
from rubric_change import changed_config  # noqa: E402
from run_corpus import entry_files  # noqa: E402

TIME = re.compile(rb'"execution_time": [0-9.e+-]+')


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def comparable(raw):
    """results.json's bytes without what belongs to the run, not to the grading."""
    raw = raw if isinstance(raw, bytes) else (raw or "").encode()
    return TEMPORARY.sub("bumplab-corpus-{tmp}", TIME.sub(b'"execution_time": 0', raw).decode("utf-8", "replace"))


def ran(timings):
    return (timings or {}).get("cases_in_batches", 0) + (timings or {}).get("cases_alone", 0)


def one_entry(build, key, name, env, changed):
    """The entry graded three ways (the module's notes): the lines that say what differs."""
    with tempfile.TemporaryDirectory(prefix="bumplab-regrade-store-") as store:
        first, again, full = {}, {}, {}
        grade(build, key, name, dict(env, BUMPLAB_RUN_STORE=store), kept_out=first)
        _, from_store = grade(build, key, name, dict(env, BUMPLAB_RUN_STORE=store), changed, again)
        _, afresh = grade(build, key, name, dict(env, BUMPLAB_RUN_STORE="off"), changed, full)
    lines = differences({key: afresh}, {key: from_store})
    if afresh.get("corpus_exit") != from_store.get("corpus_exit"):  # what run_corpus.py said, each time
        lines += [f"{key}: afresh run_corpus.py said: {afresh.get('corpus_says', '')[-600:]}",
                  f"{key}: from the store run_corpus.py said: {from_store.get('corpus_says', '')[-600:]}"]
    if comparable(again.get("results_bytes")) != comparable(full.get("results_bytes")):
        lines.append(f"{key}: results.json is not the same bytes from the store as afresh")
    t1, t2 = first.get("timings") or {}, again.get("timings") or {}
    with open(os.path.join(corpus_entries.entry_dir(name), "expect.json")) as f:
        new = 2 if "01" in json.load(f)["labs"] else 0  # its run, and its reference run where not cached yet
    if ran(t2) > ran(t1) - t1.get("cases_stored", 0) + new:
        lines.append(f"{key}: the regrade ran {ran(t2)} cases; the first grading ran {ran(t1)} and stored "
                     f"{t1.get('cases_stored', 0)}, and {new} is new")
    return key, lines, (t1.get("cases_stored", 0), t2.get("cases_reused", 0), ran(t2))


def corpus(build, jobs, names, only):
    names = names or list(corpus_entries.entries())
    if only:
        names = [n for n in names if (n.startswith("h-") if only == "h-" else not n.startswith("h-"))]
    if not names:
        print("bumplab-skip: no corpus entries (grader/tests/corpus.py)")
        return 77
    tmp = tempfile.mkdtemp(prefix="bumplab-regrade-")
    try:
        changed = changed_config(build, tmp)
        todo = variants(names)
        problems, stored, reused = [], 0, 0
        with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
            futures = [pool.submit(one_entry, build, key, name, env, changed) for key, name, env in todo]
            for done, fut in enumerate(concurrent.futures.as_completed(futures), 1):
                key, lines, (s, r, n) = fut.result()
                stored, reused = stored + s, reused + r
                print(f"[{done}/{len(todo)}] {key}: {'the same' if not lines else 'DIFFERS'} "
                      f"({s} runs stored, {r} reused, {n} run in the regrade)", flush=True)
                problems += lines
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if problems:
        fail("a regrade from stored runs differs from a full grading:\n  " + "\n  ".join(problems[:60]))
    if reused == 0:
        fail("no run was taken from the store: the regrade tested nothing")
    print(f"ok: {len(todo)} gradings, the same from the store as afresh; {stored} runs stored, {reused} reused")
    return 0


def batch(build, config, klass, out, store, *extra):
    r = subprocess.run([sys.executable, os.path.join(ROOT, "grader", "batch.py"), "--build", build, "--config", config,
                        "grade", klass, "--out", out, "--jobs", "2", *extra],
                       capture_output=True, text=True, env=dict(os.environ, BUMPLAB_RUN_STORE=store))
    if r.returncode != 0:
        fail(f"grade-batch exited with {r.returncode}:\n{r.stdout[-2000:]}{r.stderr[-2000:]}")


def student_file(out, sid, name, binary=False):
    with open(os.path.join(out, "students", sid, name), "rb" if binary else "r") as f:
        return f.read() if binary else json.load(f)


def make_class(klass):
    """The solutions twice, the stubs twice, and four corpus entries over the solutions (02-eye-fixed
    changes wall.vert alone, which a case with student_files runs with the reference's code: its
    stored run must not be the solutions')."""
    def from_tree(sid, tree, entry=None):
        shutil.copytree(os.path.join(ROOT, tree), os.path.join(klass, sid, "labs"))
        for rel, data in (entry_files(entry) if entry else {}).items():
            with open(os.path.join(klass, sid, rel), "wb") as f:
                f.write(data)
    from_tree("s1-solutions", "solutions")
    from_tree("s2-solutions-again", "solutions")
    from_tree("s3-stubs", "labs")
    from_tree("s4-stubs-again", "labs")
    for k, entry in enumerate(["02-compile-error", "01-loop-one-long", "04-winding-reversed", "02-eye-fixed"]):
        from_tree(f"s{5 + k}-{entry}", "solutions", entry)
    return {"s2-solutions-again": "s1-solutions", "s4-stubs-again": "s3-stubs"}


def small_class(build):
    if not os.path.isdir(os.path.join(ROOT, "solutions")) or not corpus_entries.entries():
        print("bumplab-skip: no solutions/ or corpus here (a student's copy)")
        return 77
    tmp = tempfile.mkdtemp(prefix="bumplab-regrade-class-")
    try:
        klass, store = os.path.join(tmp, "class"), os.path.join(tmp, "store")
        twins = make_class(klass)
        config = os.path.join(build, "grader", "config.json")
        with open(config) as f:
            labs = len(json.load(f)["labs"])  # a whole tree's submission: one compile per lab
        batch(build, config, klass, os.path.join(tmp, "first"), store)
        for twin, first in twins.items():
            t = student_file(os.path.join(tmp, "first"), twin, "timings.json")
            if ran(t) or t.get("compiles_reused") != labs:
                fail(f"{twin}, the same bytes as {first}, was run again: {ran(t)} probe cases, "
                     f"{t.get('compiles_reused')} of {labs} compiles from the store")
            print(f"{twin}: run once (its {labs} compiles, {t.get('labs_reused')} labs judged and {t.get('cases_reused')} "
                  f"more cases from {first}'s)")
        changed = changed_config(build, tmp)
        batch(build, changed, klass, os.path.join(tmp, "first"), store, "--regrade")
        batch(build, changed, klass, os.path.join(tmp, "afresh"), "off")
        problems, reran = [], 0
        for sid in sorted(os.listdir(klass)):
            a = student_file(os.path.join(tmp, "first"), sid, "results.json", True)
            b = student_file(os.path.join(tmp, "afresh"), sid, "results.json", True)
            if comparable(a) != comparable(b):
                problems.append(sid)
            reran += ran(student_file(os.path.join(tmp, "first"), sid, "timings.json"))
        if problems:
            fail("regraded from the store, results.json differs from a full grading for: " + ", ".join(problems))
        print(f"ok: {len(os.listdir(klass))} students, results.json the same bytes from the store as afresh; "
              f"the regrade ran {reran} probe cases")
        return 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", choices=["h-", "NN-"])
    ap.add_argument("what", choices=["corpus", "class"])
    ap.add_argument("names", nargs="*")
    a = ap.parse_args()
    build = os.path.abspath(a.build)
    return corpus(build, a.jobs, a.names, a.only) if a.what == "corpus" else small_class(build)


if __name__ == "__main__":
    sys.exit(main())
