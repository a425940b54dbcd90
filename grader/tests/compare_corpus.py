#!/usr/bin/env python3
"""Grades the whole test corpus and compares every verdict and score with an earlier grading.

A change to how the grader runs (its steps, its sandbox) must not change what it says: this
grades every entry of the corpus (grader/tests/corpus.py) through run_corpus.py (the entries marked
"both_sandboxes" a second time with BUMPLAB_SANDBOX=rlimits, as ctest does), keeps what the
grader said (run_corpus.py --keep: its exit status, results.json and the self-check's
results.json, every field but the timings) and run_corpus.py's own exit status, and compares.

  compare_corpus.py record --build BUILD --out BEFORE.json [--jobs 2] [NAME...]
  compare_corpus.py compare BEFORE.json AFTER.json
  compare_corpus.py check --build BUILD --baseline BEFORE.json [--out AFTER.json] [--jobs 2] [NAME...]
                    (record, then compare; exit 1 on any difference)

A difference is printed as the entry, the test and the field, with both values. What is left
out of the comparison: results.json's "execution_time" (seconds, the grader's timing); and in
every string the two names that belong to the run, not to the grader: the repository's folder
(an entry's link into it is named in the ignored files; two checkouts differ there) is read as
"{root}", and run_corpus.py's temporary folder (bumplab-corpus-XXXXXXXX) as "bumplab-corpus-{tmp}". An entry that run_corpus.py skips (exit 77: it needs the jail where there is none) is
recorded as skipped, and compared as such.
"""
import argparse
import concurrent.futures
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corpus  # noqa: E402  (grader/tests/corpus.py: the entries, by name)

HERE = os.path.dirname(os.path.abspath(__file__))
RUN_CORPUS = os.path.join(HERE, "run_corpus.py")
ROOT = os.path.dirname(os.path.dirname(HERE))
TEMPORARY = re.compile(r"bumplab-corpus-[A-Za-z0-9_]{8}")
TIMINGS = ("execution_time",)  # results.json's fields that are timings, not verdicts


def variants(names):
    """(key, entry, extra environment) for each grading ctest makes of the entries."""
    out = []
    for name in names:
        with open(os.path.join(corpus.entry_dir(name), "expect.json")) as f:
            expect = json.load(f)
        out.append((name, name, {}))
        if expect.get("both_sandboxes"):
            out.append((name + " (fallback)", name, {"BUMPLAB_SANDBOX": "rlimits"}))
    return out


def without_timings(results):
    if isinstance(results, dict):
        return {k: v for k, v in results.items() if k not in TIMINGS}
    return results


def normalized(value, root):
    """`value` with the run's own names in its strings replaced (see the module's notes)."""
    if isinstance(value, str):
        value = value.replace(root, "{root}").replace(root.lstrip("/"), "{root}")
        return TEMPORARY.sub("bumplab-corpus-{tmp}", value)
    if isinstance(value, list):
        return [normalized(v, root) for v in value]
    if isinstance(value, dict):
        return {k: normalized(v, root) for k, v in value.items()}
    return value


def grade(build, key, name, extra_env, config=None, kept_out=None):
    """One entry graded through run_corpus.py (with `config`, another config.json); `kept_out`, a
    dict, gets everything run_corpus.py kept (its results.json's bytes and timings too)."""
    with tempfile.TemporaryDirectory(prefix="bumplab-compare-") as tmp:
        keep = os.path.join(tmp, "kept.json")
        env = dict(os.environ)
        env.update(extra_env)
        run = subprocess.run([sys.executable, RUN_CORPUS, "--build", build, "--keep", keep, name]
                             + (["--config", config] if config else []),
                             capture_output=True, text=True, env=env)
        kept = {}
        if os.path.exists(keep):
            with open(keep) as f:
                kept = json.load(f)
    if kept_out is not None:
        kept_out.update(kept)
    last = (run.stdout.strip().splitlines() or [""])[-1]
    return key, {
        "corpus_exit": run.returncode,
        "corpus_says": last if run.returncode == 0 else (run.stdout + run.stderr)[-2000:],
        "grader_exit": kept.get("grader_exit"),
        "results": normalized(without_timings(kept.get("results")), ROOT),
        "self_check": normalized(without_timings(kept.get("self_check")), ROOT),
    }


def record(build, names, jobs, out):
    names = names or list(corpus.entries())
    todo = variants(names)
    got = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(grade, os.path.abspath(build), key, name, env) for key, name, env in todo]
        for done, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            key, value = fut.result()
            got[key] = value
            status = {0: "as expected", 77: "skipped"}.get(value["corpus_exit"], f"FAILED ({value['corpus_exit']})")
            print(f"[{done}/{len(todo)}] {key}: {status}", flush=True)
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(got, f, indent=1, sort_keys=True)
    os.replace(tmp, out)
    failed = [k for k, v in got.items() if v["corpus_exit"] not in (0, 77)]
    print(f"{len(got)} gradings recorded in {out}; {len(failed)} entries failing their own checks"
          + (": " + ", ".join(sorted(failed)) if failed else ""))
    return got


def tests_by_name(results):
    if not isinstance(results, dict):
        return {}
    return {t.get("name"): t for t in results.get("tests", [])}


def differences(before, after):
    """Every difference, one line each: entry, where, before, after."""
    lines = []
    for key in sorted(set(before) | set(after)):
        if key not in before or key not in after:
            lines.append(f"{key}: only in {'the new grading' if key in after else 'the baseline'}")
            continue
        b, a = before[key], after[key]
        for field in ("corpus_exit", "grader_exit"):
            if b.get(field) != a.get(field):
                lines.append(f"{key}: {field} {b.get(field)} -> {a.get(field)}")
        for part in ("results", "self_check"):
            rb, ra = b.get(part), a.get(part)
            if rb == ra:
                continue
            if not isinstance(rb, dict) or not isinstance(ra, dict):
                lines.append(f"{key}: {part} {'present' if rb else 'absent'} -> {'present' if ra else 'absent'}")
                continue
            for field in sorted((set(rb) | set(ra)) - {"tests"}):
                if rb.get(field) != ra.get(field):
                    lines.append(f"{key}: {part}.{field}: {json.dumps(rb.get(field))[:300]} -> {json.dumps(ra.get(field))[:300]}")
            tb, ta = tests_by_name(rb), tests_by_name(ra)
            if list(tb) != list(ta):
                lines.append(f"{key}: {part}: tests {list(tb)} -> {list(ta)}")
            for name in tb:
                if name not in ta or tb[name] == ta[name]:
                    continue
                for field in sorted(set(tb[name]) | set(ta[name])):
                    if tb[name].get(field) != ta[name].get(field):
                        lines.append(f"{key}: {part}: '{name}'.{field}: {json.dumps(tb[name].get(field))[:300]} -> "
                                     f"{json.dumps(ta[name].get(field))[:300]}")
    return lines


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"compare_corpus: {path}: cannot be read ({e}); give a file that compare_corpus.py record wrote")


def report(before, after):
    lines = differences(before, after)
    for line in lines:
        print(line)
    print(f"compare_corpus: {len(after)} gradings compared, {len(lines)} differences")
    return 1 if lines else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("record")
    r.add_argument("--build", required=True)
    r.add_argument("--out", required=True)
    r.add_argument("--jobs", type=int, default=2)
    r.add_argument("names", nargs="*")
    c = sub.add_parser("compare")
    c.add_argument("before")
    c.add_argument("after")
    k = sub.add_parser("check")
    k.add_argument("--build", required=True)
    k.add_argument("--baseline", required=True)
    k.add_argument("--out")
    k.add_argument("--jobs", type=int, default=2)
    k.add_argument("names", nargs="*")
    args = ap.parse_args()
    if args.command == "record":
        record(args.build, args.names, args.jobs, args.out)
        return 0
    if args.command == "compare":
        return report(load(args.before), load(args.after))
    before = load(args.baseline)
    out = args.out
    if not out:
        fd, out = tempfile.mkstemp(prefix="bumplab-corpus-after-", suffix=".json")
        os.close(fd)
    after = record(args.build, args.names, args.jobs, out)
    if args.names:  # a part of the corpus: compared with the same part of the baseline
        keys = {k for k, _, _ in variants(args.names)}
        before = {k: v for k, v in before.items() if k in keys}
    return report(before, after)


if __name__ == "__main__":
    sys.exit(main())
