#!/usr/bin/env python3
"""The reference cache is keyed by what makes the reference outputs (grader/CMakeLists.txt).

Lab 01's solutions/ graded three times into a fresh cache (BUMPLAB_REFERENCE_CACHE), with a
configuration whose lab 01 probe is a copy of the build's:
  1. a cold cache: one entry per test is made, and one more for each test run with the
     reference's code on the submission's data (the solutions' data is the reference's own,
     byte for byte, so that run is the reference's code on the reference's data: cached too);
  2. the same again: no new entry (the cache is used);
  3. the probe copy changed (a byte appended: an ELF file runs the same with trailing bytes, as
     a probe rebuilt from an edited scene or framework would not): every test gets a new entry,
     made by the changed probe, rather than the entry that the old probe made.
  4. the probe changed again, and two graders started at once: each entry is made by one of
     them (the other waits for it), so together they make the probe runs of one cold grading
     and one warm one, not of two cold ones.
Each run must give full marks. Before the second run, the cache gets two unfinished entries
(NAME.tmp.PID, what a grader killed mid-run leaves): one of a process that is gone, which the
grading must remove, and one of this test's own process, still running, which it must keep.

usage: test_reference_cache.py --build BUILD_DIR
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LAB = "01"


def entries(cache):
    """The cache's finished entries (a folder per test with out/manifest.json)."""
    found = set()
    for lab in os.listdir(cache) if os.path.isdir(cache) else []:
        for e in os.listdir(os.path.join(cache, lab)):
            if os.path.isfile(os.path.join(cache, lab, e, "out", "manifest.json")):
                found.add(os.path.join(lab, e))
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    args = ap.parse_args()
    with open(os.path.join(args.build, "grader", "config.json")) as f:
        config = json.load(f)
    with tempfile.TemporaryDirectory(prefix="bumplab-cache-test-") as tmp:
        lab = next(l for l in config["labs"] if l["id"] == LAB)
        probe = os.path.join(tmp, "bin", os.path.basename(lab["probe"]))
        os.makedirs(os.path.dirname(probe))
        shutil.copy2(lab["probe"], probe)
        lab["probe"] = probe
        config_path = os.path.join(tmp, "config.json")
        with open(config_path, "w") as f:
            json.dump(config, f)
        env = dict(os.environ, BUMPLAB_REFERENCE_CACHE=os.path.join(tmp, "cache"))

        runs = {}  # what -> the probe runs that grading made (timings.json)

        def start(what):
            out = os.path.join(tmp, "out-" + what.replace(" ", "-"))
            return what, out, subprocess.Popen(
                [os.path.join(args.build, "bin", "bumplab_grader"), "--config", config_path, "grade",
                 os.path.join(ROOT, "solutions"), "--out", out, "--labs", LAB],
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)

        def finish(started):
            what, out, p = started
            stdout, stderr = p.communicate(timeout=600)
            if p.returncode != 0:
                sys.exit(f"{what}: the grader exited with {p.returncode}:\n{stdout}\n{stderr}")
            with open(os.path.join(out, "results.json")) as f:
                res = json.load(f)
            if res["score"] != sum(t["max_score"] for t in res["tests"]):
                sys.exit(f"{what}: {res['score']} points, not full marks:\n{res['output']}")
            with open(os.path.join(out, "timings.json")) as f:
                timings = json.load(f)
            runs[what] = timings["cases_in_batches"] + timings.get("cases_alone", 0)
            return len(res["tests"]), entries(env["BUMPLAB_REFERENCE_CACHE"])

        def grade(what):
            return finish(start(what))

        with open(lab["rubric"]) as f:
            by_reference = sum(1 for t in json.load(f)["tests"] if t.get("run_with") == "reference")
        tests, cold = grade("cold cache")
        if len(cold) != tests + by_reference:
            sys.exit(f"cold cache: {len(cold)} entries for {tests} tests, {by_reference} of them run with the reference")
        lab_cache = os.path.join(env["BUMPLAB_REFERENCE_CACHE"], lab["folder"])
        gone = next(p for p in range(4000000, 4100000) if not os.path.exists(f"/proc/{p}"))
        dead = os.path.join(lab_cache, f"L01.T9-left-by-a-killed-grader-0.tmp.{gone}")
        alive = os.path.join(lab_cache, f"L01.T9-being-made-0.tmp.{os.getpid()}")
        for d in (dead, alive):
            os.makedirs(os.path.join(d, "out"))
        _, warm = grade("warm cache")
        if os.path.exists(dead):
            sys.exit(f"warm cache: the unfinished entry of a process that is gone was left: {dead}")
        if not os.path.exists(alive):
            sys.exit(f"warm cache: the unfinished entry of a running process was removed: {alive}")
        shutil.rmtree(alive)
        if warm != cold:
            sys.exit(f"warm cache: the entries changed ({len(warm - cold)} new): the cache was not used")
        with open(probe, "ab") as f:
            f.write(b"\0")
        _, changed = grade("changed probe")
        new = changed - cold
        if len(new) != tests + by_reference:
            sys.exit(f"changed probe: {len(new)} new entries for {tests} tests: references made by the old probe were used")
        # 4. Two graders at once, the probe changed again (every entry missing for both): each
        # entry is made by one of them while the other waits for it (grader/grading.hpp,
        # ReferenceRuns::claim), so the two make as many probe runs as one cold grading and one
        # warm one, not as two cold ones.
        with open(probe, "ab") as f:
            f.write(b"\0")
        pair = [start("side by side 1"), start("side by side 2")]
        for started in pair:
            finish(started)
        made, once = runs["side by side 1"] + runs["side by side 2"], runs["changed probe"] + runs["warm cache"]
        if made != once:
            sys.exit(f"two graders side by side on a cold cache made {made} probe runs "
                     f"({runs['side by side 1']} + {runs['side by side 2']}), not {once} (one cold grading "
                     f"{runs['changed probe']}, one warm {runs['warm cache']}): the same reference entry made twice")
    print(f"reference cache: {tests + by_reference} entries made cold, reused warm, made anew for a changed probe; "
          f"two graders side by side made {made} probe runs, as one cold grading and one warm ({once})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
