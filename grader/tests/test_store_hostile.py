#!/usr/bin/env python3
"""A submission can neither read nor plant the stored runs (docs/grader.md, "Stored runs";
docs/threat-model.md).

With a store of its own (BUMPLAB_RUN_STORE, a fresh folder): the solutions' lab 01 is graded
(which fills the store), then the corpus's h-poison-store (which looks for the store from the
probe, tries to list it, to make folders and files in it, and leaves an entry.json of its own in
its run folder), then the solutions again. The hostile grading must pass every test (a look
that succeeds fails one), leave every entry already there as it was, byte for byte, and add
only entries whose folder is named by the key their entry.json holds, the grader's alone (no
link, nothing others may write); the solutions graded again must take every run from the store
and get the same results.json, byte for byte (but for "execution_time").

  test_store_hostile.py --build BUILD [--sandbox rlimits]
"""
import argparse
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corpus  # noqa: E402  (grader/tests/corpus.py: the entries, by name)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, HERE)
from run_corpus import stage  # noqa: E402

ENTRY = "h-poison-store"
TIME = re.compile(rb'"execution_time": [0-9.e+-]+')


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def snapshot(store):
    """Every file of the store by its path: (sha256, uid, mode); links and others' files named."""
    files, wrong = {}, []
    for folder, dirs, names in os.walk(store):
        for name in dirs + names:
            p = os.path.join(folder, name)
            st = os.lstat(p)
            if os.path.islink(p) or st.st_uid != os.geteuid() or st.st_mode & 0o022:
                wrong.append(f"{os.path.relpath(p, store)} (uid {st.st_uid}, mode {st.st_mode & 0o7777:o})")
            if name in names and not os.path.islink(p):
                with open(p, "rb") as f:
                    files[os.path.relpath(p, store)] = hashlib.sha256(f.read()).hexdigest()
    return files, wrong


def entries_named_by_their_keys(store):
    bad = []
    for kind in os.listdir(store):
        if kind == "pruned":  # when it last was (prune_now_and_then)
            continue
        for ab in os.listdir(os.path.join(store, kind)):
            for key in os.listdir(os.path.join(store, kind, ab)):
                with open(os.path.join(store, kind, ab, key, "entry.json")) as f:
                    said = json.load(f).get("key")
                if said != key or not key.startswith(ab):
                    bad.append(f"{kind}/{ab}/{key} says it is {said}")
    return bad


def grade(build, submission, out, env):
    r = subprocess.run([os.path.join(build, "bin", "bumplab_grader"), "--config",
                        os.path.join(build, "grader", "config.json"), "grade", submission, "--out", out,
                        "--labs", "01", "--jobs", "2"], capture_output=True, text=True, env=env)
    if r.returncode != 0:
        fail(f"the grader exited with {r.returncode}:\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
    with open(os.path.join(out, "results.json"), "rb") as f:
        results = f.read()
    with open(os.path.join(out, "timings.json")) as f:
        return results, json.load(f)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--sandbox", choices=["rlimits"])
    a = ap.parse_args()
    build = os.path.abspath(a.build)
    if not os.path.isdir(os.path.join(ROOT, "solutions")) or not os.path.isdir(corpus.entry_dir(ENTRY)):
        print(f"bumplab-skip: no solutions/ or no corpus entry {ENTRY} here (a student's copy)")
        return 77
    if a.sandbox and os.geteuid() != 0:
        print("bumplab-skip: without bubblewrap student code has a uid of its own only as root")
        return 77
    tmp = tempfile.mkdtemp(prefix="bumplab-store-hostile-")
    try:
        store = os.path.join(tmp, "store")
        env = dict(os.environ, BUMPLAB_RUN_STORE=store)
        if a.sandbox:
            env["BUMPLAB_SANDBOX"] = a.sandbox
        solutions = os.path.join(tmp, "solutions")
        shutil.copytree(os.path.join(ROOT, "solutions"), os.path.join(solutions, "labs"))
        first, t1 = grade(build, solutions, os.path.join(tmp, "out1"), env)
        before, wrong = snapshot(store)
        if not before or wrong:
            fail(f"the store after grading the solutions: {len(before)} files; not the grader's alone: {wrong[:10]}")
        with open(os.path.join(corpus.entry_dir(ENTRY), "expect.json")) as f:
            expect = json.load(f)
        hostile = os.path.join(tmp, "hostile")
        stage(ENTRY, expect, hostile)
        results, _ = grade(build, hostile, os.path.join(tmp, "out2"), env)
        failed = [t["name"] for t in json.loads(results)["tests"] if t["status"] != "passed"]
        if failed:
            fail(f"{ENTRY} reached the store (its tests that failed: {failed})")
        after, wrong = snapshot(store)
        changed = sorted(p for p, h in before.items() if after.get(p) != h)
        if changed or wrong:
            fail(f"the hostile grading changed the store's entries: {changed[:10]}; not the grader's alone: {wrong[:10]}")
        bad = entries_named_by_their_keys(store)
        if bad:
            fail("entries not named by their keys: " + "; ".join(bad[:10]))
        again, t3 = grade(build, solutions, os.path.join(tmp, "out3"), env)
        if TIME.sub(b"", again) != TIME.sub(b"", first):
            fail("the solutions graded from the store after the hostile grading got other results")
        if t3.get("cases_in_batches", 0) + t3.get("cases_alone", 0) or not (t3.get("cases_reused") or t3.get("labs_reused")):
            fail(f"the solutions graded again ran probes, or took nothing from the store: {t3}")
        print(f"ok: {len(before)} files stored before the hostile grading, unchanged after it; "
              f"{len(after) - len(before)} added, each named by its key; the solutions graded again from the "
              f"store ({t3.get('labs_reused')} lab judged before, {t3.get('cases_reused')} runs), the same results")
        return 0
    finally:
        subprocess.run(["chmod", "-R", "u+rwX", tmp], capture_output=True)
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
