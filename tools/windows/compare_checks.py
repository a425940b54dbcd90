#!/usr/bin/env python3
"""The judge of the self-check on another platform (tools/windows-check's under Wine,
tools/macos-profile-check's with clang and libc++): a results.json of that platform's grader
against the Linux grader's on the same tree.

  compare_checks.py LINUX_RESULTS OTHER_RESULTS stubs|solutions [--as NAME] [-v]

  --as NAME  what the other platform is called in the messages (default: Wine)
  -v         the tests' texts that differ

Holds when both ran the same tests, each with the same status, score and maximum, the totals
are the same, and, for `stubs`, nothing scored (the shipped stubs' failures: the tests of the
given code alone, worth no points, pass), for `solutions`, every test passed with full marks. The tests' texts may differ (a
render test names its renderer and its figures, which the hidden window's llvmpipe under Wine
gives otherwise than Linux's OSMesa, and the macOS profile's EGL at 4.1 names its GL version): a
differing text is listed, never a failure.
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


def options(argv):
    """(linux, other, want, name, verbose) from the command line, or None when it is not one."""
    args, name, verbose = [], "Wine", False
    rest = iter(argv)
    for a in rest:
        if a == "-v":
            verbose = True
        elif a == "--as":
            name = next(rest, None)
            if not name:
                return None
        else:
            args.append(a)
    if len(args) != 3 or args[2] not in ("stubs", "solutions"):
        return None
    return args[0], args[1], args[2], name, verbose


def main():
    opts = options(sys.argv[1:])
    if opts is None:
        print(__doc__)
        return 2
    linux_path, other_path, want, name, verbose = opts
    (lres, linux), (ores, other) = load(linux_path), load(other_path)
    problems, texts = [], 0
    if list(linux) != list(other):
        problems.append(f"the tests differ: only on Linux {sorted(set(linux) - set(other))}, "
                        f"only under {name} {sorted(set(other) - set(linux))}")
    if not linux:
        problems.append("no test was run")
    for test, lt in linux.items():
        ot = other.get(test)
        if ot is None:
            continue
        got = (lt["status"], lt["score"], lt["max_score"]), (ot["status"], ot["score"], ot["max_score"])
        if got[0] != got[1]:
            problems.append(f"'{test}': Linux {got[0]}, {name} {got[1]}\n    {name}'s words: {ot.get('output', '')[:300]!r}")
        if lt.get("output", "") != ot.get("output", ""):
            texts += 1
            if verbose:
                print(f"  text of '{test}':\n    Linux: {lt.get('output', '')[:400]!r}\n    {(name + ':').ljust(6)} {ot.get('output', '')[:400]!r}")
        if want == "stubs" and ot["score"] != 0:
            problems.append(f"'{test}': a stub's test {ot['status']} with {ot['score']} points")
        if want == "solutions" and (ot["status"] != "passed" or ot["score"] != ot["max_score"]):
            problems.append(f"'{test}': a solution's test {ot['status']} with {ot['score']} of {ot['max_score']}:"
                            f" {ot.get('output', '')[:300]!r}")
    if lres.get("score") != ores.get("score"):
        problems.append(f"total: Linux {lres.get('score')}, {name} {ores.get('score')}")
    for p in problems:
        print("  " + p)
    total = sum(t["max_score"] for t in other.values())
    print(f"{len(other)} tests, {ores.get('score')} / {total} points under {name}, {lres.get('score')} on Linux; "
          f"{len(problems)} difference(s); {texts} test text(s) worded otherwise")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
