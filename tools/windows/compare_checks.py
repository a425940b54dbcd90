#!/usr/bin/env python3
"""tools/windows-check's judge of the self-check under Wine: a results.json of the Windows
grader against the Linux grader's on the same tree.

  compare_checks.py LINUX_RESULTS WINDOWS_RESULTS stubs|solutions [-v]   (-v: the texts that differ)

Holds when both ran the same tests, each with the same status, score and maximum, the totals
are the same, and, for `stubs`, nothing scored (the shipped stubs' failures: the tests of the
given code alone, worth no points, pass), for `solutions`, every test passed with full marks. The tests' texts may differ (a
render test names its renderer and its figures, which the hidden window's llvmpipe under Wine
gives otherwise than Linux's OSMesa): a differing text is listed, never a failure.
Exit 0 when it holds, 1 when not (the differences listed), 2 when a file cannot be read.
"""
import json
import sys


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            res = json.load(f)
        return res, {t["name"]: t for t in res["tests"]}
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"compare_checks: {path}: not a grader's results.json ({e})")
        sys.exit(2)


def main():
    if len(sys.argv) < 4 or sys.argv[3] not in ("stubs", "solutions"):
        print(__doc__)
        return 2
    (lres, linux), (wres, windows) = load(sys.argv[1]), load(sys.argv[2])
    want = sys.argv[3]
    problems, texts = [], 0
    if list(linux) != list(windows):
        problems.append(f"the tests differ: only on Linux {sorted(set(linux) - set(windows))}, "
                        f"only under Wine {sorted(set(windows) - set(linux))}")
    if not linux:
        problems.append("no test was run")
    for name, lt in linux.items():
        wt = windows.get(name)
        if wt is None:
            continue
        got = (lt["status"], lt["score"], lt["max_score"]), (wt["status"], wt["score"], wt["max_score"])
        if got[0] != got[1]:
            problems.append(f"'{name}': Linux {got[0]}, Wine {got[1]}\n    Wine's words: {wt.get('output', '')[:300]!r}")
        if lt.get("output", "") != wt.get("output", ""):
            texts += 1
            if "-v" in sys.argv[4:]:
                print(f"  text of '{name}':\n    Linux: {lt.get('output', '')[:400]!r}\n    Wine:  {wt.get('output', '')[:400]!r}")
        if want == "stubs" and wt["score"] != 0:
            problems.append(f"'{name}': a stub's test {wt['status']} with {wt['score']} points")
        if want == "solutions" and (wt["status"] != "passed" or wt["score"] != wt["max_score"]):
            problems.append(f"'{name}': a solution's test {wt['status']} with {wt['score']} of {wt['max_score']}:"
                            f" {wt.get('output', '')[:300]!r}")
    if lres.get("score") != wres.get("score"):
        problems.append(f"total: Linux {lres.get('score')}, Wine {wres.get('score')}")
    for p in problems:
        print("  " + p)
    total = sum(t["max_score"] for t in windows.values())
    print(f"{len(windows)} tests, {wres.get('score')} / {total} points under Wine, {lres.get('score')} on Linux; "
          f"{len(problems)} difference(s); {texts} test text(s) worded otherwise")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
