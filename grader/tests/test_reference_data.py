#!/usr/bin/env python3
"""The shipped reference data (grader/reference/, the students' self-check) is what the grader
would write now, stored once (grader/CMakeLists.txt).

  1. Small and without copies: at most 1.5 MB, no two files with the same bytes, one folder per
     distinct probe case (named by the case's hash, bumplab_grader's shipped_key), holding only
     the outputs its tests' comparisons read (reference_outputs_read) and a manifest of those.
  2. Current: bumplab_grader reference, run into a temporary folder, writes the same index (the
     same tests, the same folders), the same files and the same manifests but for "renderer"
     (which Mesa drew the images: another release's renders differ in a few pixels, which the
     self-check's corpus entries measure against the rubric's thresholds instead).
  3. Refused when stale: a copy of the data whose index points a test at another case's folder
     makes the self-check say the data is missing, not compare against the wrong outputs.

usage: test_reference_data.py --build BUILD_DIR
"""
import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SHIPPED = os.path.join(ROOT, "grader", "reference")
# The bound (grader/reference/ in git): the data of 48 self-checked tests, 32 cases,
# measured 1.13 MB when the layout was made; the full outputs of every test were 6.4 MB.
MAX_BYTES = 1_500_000


def files(root):
    out = {}
    for dirpath, _, names in os.walk(root):
        for n in names:
            p = os.path.join(dirpath, n)
            out[os.path.relpath(p, root)] = p
    return out


def without_renderer(path):
    with open(path) as f:
        m = json.load(f)
    m.pop("renderer", None)
    return m


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    args = ap.parse_args()
    problems = []

    shipped = files(SHIPPED)
    total = sum(os.path.getsize(p) for p in shipped.values())
    if total > MAX_BYTES:
        problems.append("grader/reference/ holds %d bytes, more than %d" % (total, MAX_BYTES))
    by_hash = {}  # within a lab: two labs may ask the same (a lab made by new-lab, before it changes)
    for rel, p in sorted(shipped.items()):
        with open(p, "rb") as f:
            by_hash.setdefault((rel.split(os.sep)[0], hashlib.sha256(f.read()).hexdigest()), []).append(rel)
    for same in by_hash.values():
        if len(same) > 1:
            problems.append("files with the same bytes: " + ", ".join(same))
    index = {}  # each lab's own index: grader/reference/NN-topic/index.json
    for lab in sorted(os.listdir(SHIPPED)):
        with open(os.path.join(SHIPPED, lab, "index.json")) as f:
            doc = json.load(f)
        if doc.get("lab") != lab:
            problems.append("grader/reference/%s/index.json names the lab %r" % (lab, doc.get("lab")))
        index[lab] = doc["tests"]
    folders = {(lab, d) for lab, tests in index.items() for d in tests.values()}
    on_disk = {(lab, d) for lab in os.listdir(SHIPPED) if os.path.isdir(os.path.join(SHIPPED, lab))
               for d in os.listdir(os.path.join(SHIPPED, lab)) if d != "index.json"}
    for lab, d in sorted(on_disk - folders):
        problems.append("grader/reference/%s/%s: no test's data (index.json does not name it)" % (lab, d))
    for lab, d in sorted(folders - on_disk):
        problems.append("grader/reference/%s/%s: named by index.json, missing" % (lab, d))
    print("grader/reference: %d files, %d bytes, %d tests in %d folders" %
          (len(shipped), total, sum(len(t) for t in index.values()), len(folders)))

    grader = os.path.join(args.build, "bin", "bumplab_grader")
    config = os.path.join(args.build, "grader", "config.json")
    with tempfile.TemporaryDirectory(prefix="bumplab-reference-data-") as tmp:
        fresh_dir = os.path.join(tmp, "reference")
        r = subprocess.run([grader, "--config", config, "reference", "--out", fresh_dir],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if r.returncode != 0:
            print(r.stdout)
            sys.exit("bumplab_grader reference failed (exit %d)" % r.returncode)
        fresh = files(fresh_dir)
        for rel in sorted(set(shipped) - set(fresh)):
            problems.append("grader/reference/%s is no longer written: run ./bumplab reference" % rel)
        for rel in sorted(set(fresh) - set(shipped)):
            problems.append("grader/reference/%s is missing: run ./bumplab reference" % rel)
        for rel in sorted(set(fresh) & set(shipped)):
            if rel.endswith("manifest.json"):
                if without_renderer(fresh[rel]) != without_renderer(shipped[rel]):
                    problems.append("grader/reference/%s differs from what the grader writes now: run ./bumplab reference" % rel)
            elif rel.endswith("index.json"):
                with open(fresh[rel]) as a, open(shipped[rel]) as b:
                    if json.load(a) != json.load(b):
                        problems.append("grader/reference/%s differs from what the grader writes now: run ./bumplab reference" % rel)

        # 3. A stale index: lab 01's first test pointed at another of lab 01's folders.
        stale = os.path.join(tmp, "stale")
        shutil.copytree(SHIPPED, stale)
        lab = "01-normalization-cubemap"
        names = sorted(index[lab])
        victim = names[0]
        other = next(index[lab][n] for n in names if index[lab][n] != index[lab][victim])
        with open(os.path.join(stale, lab, "index.json")) as f:
            doc = json.load(f)
        doc["tests"][victim] = other
        with open(os.path.join(stale, lab, "index.json"), "w") as f:
            json.dump(doc, f)
        out = os.path.join(tmp, "check")
        r = subprocess.run([grader, "--config", config, "check", lab, "--reference-data", stale, "--out", out],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            with open(os.path.join(out, "results.json")) as f:
                results = json.load(f)
        except (OSError, ValueError) as e:
            print(r.stdout)
            sys.exit("the self-check with a stale index wrote no results.json (%s)" % e)
        got = [t for t in results["tests"] if t["name"] == victim]
        if not got or "missing or broken" not in got[0].get("output", ""):
            problems.append("with index.json pointing '%s' at another case's folder, the self-check said %s, not that "
                            "the shipped data is missing" % (victim, json.dumps(got[0] if got else None)[:400]))

    if problems:
        print("\n".join(problems))
        sys.exit("FAIL: %d problems with grader/reference" % len(problems))
    print("PASS")


if __name__ == "__main__":
    main()
