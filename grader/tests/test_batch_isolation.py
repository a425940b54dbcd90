#!/usr/bin/env python3
"""A submission's cases given the reference's data wait behind their batch's gate.

A batch's cases share one jail and one process that has loaded the lab's code before any case
runs, so each of them can read every other's inputs and write every other's run folder. A case
given the reference's output (a render "with the reference cube map", "on the reference mesh",
"with the reference rotations") batched freely with the submission's own cube map, mesh or
rotations would let the submission hand in the reference's data as its own (the corpus entry
h-copy-given-input does exactly that). So such cases come last in a batch, behind its gate:
their inputs are put in place only once the cases before it have ended and their results have
been copied out of reach (grader/grading_probes.cpp, run_batch).

This test grades solutions/ (every lab) with --jobs 2 (into the build's reference cache, which
this warms where it is cold), then with --jobs 1 (a class's grading: the reference's outputs at
hand, each tree's cases in one batch), keeps the work folder (BUMPLAB_KEEP_WORK=1), and reads every batch the grading ran: its cases
and its gate (batch.json), whose code it loaded (lib/liblabNN_code.so: a hard link to the
reference's library or to the submission's) and which of its cases were given a file of the
reference cache (in/K/*: hard links, so the inode tells a reference output from the
submission's identical one). In each batch of the submission's code the cases given the
reference's data must be exactly those from the gate on; every lab whose rubric gives the
reference's data to the submission's code must have had such cases, and some batch must have
had cases on both sides of its gate (so the check is not vacuous). As root, it then grades the
corpus's h-copy-given-input without the jail (BUMPLAB_SANDBOX=rlimits), where a probe's view is
the folder itself: the views are removed after each run, so a later batch cannot read an
earlier one's inputs there either.

usage: test_batch_isolation.py --build BUILD_DIR
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def inodes(folder):
    found = set()
    for top, _, files in os.walk(folder):
        for f in files:
            st = os.lstat(os.path.join(top, f))
            found.add((st.st_dev, st.st_ino))
    return found


def labs_giving_reference_data():
    """Labs with a test whose case (the submission's code) is given a reference output."""
    labs = set()
    for name in sorted(n for n in os.listdir(os.path.join(ROOT, "scenes")) if n[:2].isdigit()):
        with open(os.path.join(ROOT, "scenes", name, "rubric.json")) as f:
            rubric = json.load(f)
        for t in rubric["tests"]:
            inputs = t["case"].get("inputs", {})
            if t.get("run_with") != "reference" and any(i.get("from") == "reference" for i in inputs.values()):
                labs.add(name[:2])
    return labs


def check_grading(build, tmp, jobs, cache, solution_libs):
    out = os.path.join(tmp, f"out-{jobs}")
    env = dict(os.environ, BUMPLAB_KEEP_WORK="1")
    cmd = [os.path.join(build, "bin", "bumplab_grader"), "--config", os.path.join(build, "grader", "config.json"),
           "grade", os.path.join(ROOT, "solutions"), "--out", out, "--jobs", str(jobs)]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    kept = re.search(r"kept the work folder (\S+)", r.stdout)
    if r.returncode != 0 or not kept:
        print(r.stdout[-3000:])
        raise SystemExit(f"test_batch_isolation.py: grading with --jobs {jobs} failed (exit {r.returncode})")
    work = kept.group(1)
    try:
        reference = inodes(cache)
        problems, given_labs, gated_labs, batches = [], set(), set(), 0
        views = os.path.join(work, "views")
        for view in sorted(os.listdir(views)):
            folder = os.path.join(views, view)
            if not view.startswith("probe-") or not os.path.isfile(os.path.join(folder, "batch.json")):
                continue
            lab = view.split("-")[1]
            code = os.lstat(os.path.join(folder, "lib", f"liblab{lab}_code.so"))
            if (code.st_dev, code.st_ino) in solution_libs:
                continue  # the reference's code: nothing of the submission runs in it
            batches += 1
            with open(os.path.join(folder, "batch.json")) as f:
                spec = json.load(f)
            cases, gate = spec["cases"], spec.get("gate", {}).get("case")
            # Case K's inputs are in/K (grader::stage_probe); its "dir" is /bumplab/run/K in the
            # jail and the run folder itself without it.
            given = [bool(inodes(os.path.join(folder, "in", str(k))) & reference) for k in range(len(cases))]
            if any(given):
                given_labs.add(lab)
            if any(given) and not all(given):
                first = given.index(True)
                if gate != first or not all(given[first:]):
                    problems.append(f"{view}: cases {[k for k, g in enumerate(given) if g]} of its {len(given)} were "
                                    f"given the reference's data, the others not; its gate: case {gate}")
                else:
                    gated_labs.add(lab)
        if problems:
            raise SystemExit(f"test_batch_isolation.py: --jobs {jobs}: batches mix the submission's cases:\n  " +
                             "\n  ".join(problems))
        want = labs_giving_reference_data()
        if given_labs != want:
            raise SystemExit(f"test_batch_isolation.py: --jobs {jobs}: batches given the reference's data for labs "
                             f"{sorted(given_labs)}, the rubrics give it in labs {sorted(want)}")
        print(f"--jobs {jobs}: {batches} batches of the submission's code; labs {', '.join(sorted(given_labs))} gave "
              f"the reference's data to cases behind a batch's gate only (a gate with cases before it: labs "
              f"{', '.join(sorted(gated_labs)) or 'none'})")
        return gated_labs
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    args = ap.parse_args()
    with open(os.path.join(args.build, "grader", "config.json")) as f:
        config = json.load(f)
    if not os.path.isdir(os.path.join(ROOT, "solutions")):
        print("bumplab-skip: no solutions/ here (a student's copy)")
        return 77
    tmp = tempfile.mkdtemp(prefix="bumplab-batch-isolation-")
    try:
        # The build's own reference cache (the grader's default): the inputs' hard links point
        # into it. The first grading warms it where it is cold (the cases given the reference's
        # data then wait for its runs, in a later wave: checked too); the second, with --jobs 1,
        # is a class's grading, the reference's outputs at hand and every case of a lab in the
        # first wave, behind or before its batch's gate.
        cache = os.path.join(args.build, "grader", "reference-cache")
        solution_libs = inodes(config["solution_lib_dir"])
        gated = set()
        for jobs in (2, 1):
            gated |= check_grading(args.build, tmp, jobs, cache, solution_libs)
        if not gated:
            raise SystemExit("test_batch_isolation.py: no batch had cases on both sides of its gate: the gate is untested")
        # Without the jail a probe's view is the folder itself, and as root one thread's runs
        # share a uid: the corpus's h-copy-given-input graded so (it also reads the views beside
        # its own) must still fail every cube map test, as the views are removed after each run.
        if os.geteuid() == 0:
            r = subprocess.run([sys.executable, os.path.join(ROOT, "grader", "tests", "run_corpus.py"), "--build",
                                args.build, "h-copy-given-input"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               text=True, env=dict(os.environ, BUMPLAB_SANDBOX="rlimits"))
            print(r.stdout.strip().splitlines()[-1] if r.stdout.strip() else "")
            if r.returncode != 0:
                print(r.stdout[-3000:])
                raise SystemExit("test_batch_isolation.py: h-copy-given-input without the jail: verdicts not as expected")
        else:
            print("not root: the fallback's check (a uid per run, as root) is left out")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
