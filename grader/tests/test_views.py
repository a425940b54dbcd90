#!/usr/bin/env python3
"""Render cases made as views of one init give what each case gives alone (grader/grading.hpp,
group_views; framework/runner.hpp, render_offscreen_views).

Each submission below is graded twice: with the views (the default) and with every render case
a run of its own (BUMPLAB_VIEWS=0, the scheme before). Both gradings must give every test the
same status, score and feedback, and every render test the same picture, pixel for pixel (the
report's images are written from the pixels by one deterministic encoder, so equal pixels are
equal files). Where every test passes, the views must also have cut the probe runs
(timings.json), or the test would pass with the feature gone.

  solutions    every lab's reference solutions as the submission
  NAME         a corpus entry (grader/tests/corpus.py finds it by NAME), graded on its labs

usage: test_views.py --build BUILD_DIR solutions|NAME ...
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.dont_write_bytecode = True
from run_corpus import stage  # noqa: E402  a corpus entry's files, its patch applied
import corpus  # noqa: E402


def grade(build, submission, out, labs, views, limits):
    env = dict(os.environ, BUMPLAB_VIEWS="1" if views else "0")
    if limits:
        env["BUMPLAB_PROBE_LIMITS"] = limits
    cmd = [os.path.join(build, "bin", "bumplab_grader"), "--config", os.path.join(build, "grader", "config.json"),
           "grade", submission, "--out", out, "--jobs", "2"]
    if labs:
        cmd += ["--labs", ",".join(labs)]
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=900)
    if r.returncode not in (0, 1):
        sys.exit(f"the grader exited with {r.returncode}:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    with open(os.path.join(out, "results.json")) as f:
        results = json.load(f)
    with open(os.path.join(out, "timings.json")) as f:
        timings = json.load(f)
    return results, timings


def images(out):
    folder = os.path.join(out, "images")
    found = {}
    for name in sorted(os.listdir(folder)):
        if name.endswith("-yours.png"):
            with open(os.path.join(folder, name), "rb") as f:
                found[name] = f.read()
    return found


def check(build, tmp, what):
    if what == "solutions":
        submission, labs, limits = os.path.join(ROOT, "solutions"), [], ""
    else:
        with open(os.path.join(corpus.entry_dir(what), "expect.json")) as f:
            expect = json.load(f)
        submission = os.path.join(tmp, what)
        stage(what, expect, submission)
        labs, limits = expect["labs"], expect.get("limits", "")
    problems = []
    runs = {}
    for views in (False, True):
        out = os.path.join(tmp, f"{what}-{'views' if views else 'alone'}")
        runs[views] = (*grade(build, submission, out, labs, views, limits), images(out))
    (alone, t_alone, img_alone), (shared, t_shared, img_shared) = runs[False], runs[True]
    by_name = {t["name"]: t for t in alone["tests"]}
    for t in shared["tests"]:
        a = by_name.get(t["name"])
        if a is None:
            problems.append(f"{t['name']}: only in the grading with views")
            continue
        for key in ("status", "score", "output"):
            if t.get(key) != a.get(key):
                problems.append(f"{t['name']}: {key} differs: alone {str(a.get(key))[:300]!r}, "
                                f"in views {str(t.get(key))[:300]!r}")
    if len(shared["tests"]) != len(alone["tests"]):
        problems.append(f"{len(alone['tests'])} tests alone, {len(shared['tests'])} with views")
    if sorted(img_alone) != sorted(img_shared):
        problems.append(f"different render images: {sorted(set(img_alone) ^ set(img_shared))}")
    renders = 0
    for name, data in img_shared.items():
        if name in img_alone:
            renders += 1
            if img_alone[name] != data:
                problems.append(f"images/{name}: the view's picture is not the picture made alone")
    def probe_runs(t):
        return t["cases_in_batches"] + t.get("cases_alone", 0)
    all_passed = all(t["status"] == "passed" for t in alone["tests"])  # no group made again view by view
    if all_passed and probe_runs(t_shared) >= probe_runs(t_alone) and renders > 1:
        problems.append(f"the views made no fewer probe runs: {probe_runs(t_shared)} against {probe_runs(t_alone)}")
    print(f"{what}: {len(shared['tests'])} tests, {renders} render pictures identical; probe runs "
          f"{probe_runs(t_alone)} alone, {probe_runs(t_shared)} with views; grading "
          f"{t_alone['total']:.1f} s alone, {t_shared['total']:.1f} s with views")
    return [f"{what}: {p}" for p in problems]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("what", nargs="+")
    args = ap.parse_args()
    problems = []
    with tempfile.TemporaryDirectory(prefix="bumplab-views-test-") as tmp:
        for what in args.what:
            problems += check(args.build, tmp, what)
    for p in problems:
        print("FAIL", p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
