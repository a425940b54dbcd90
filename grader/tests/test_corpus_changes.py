#!/usr/bin/env python3
"""The grader's corpus stores its changes to solutions/, not copies of it (docs/grader.md, "The
test corpus"). A copy drifts: the solution is fixed or reworded and the entry keeps testing the
old one. A change.patch instead goes stale, loudly, when the lines it changes move.

  (a) every entry stages: its change.patch applies to solutions/ as they are now and changes
      something, and every file it names is in a lab its expect.json grades;
  (b) no file stored whole in an entry's labs/ shares most of its lines with its solution (more
      than half of the solution's non-blank lines equal, by difflib): the tests and benchmarks
      that use an entry read it through run_corpus.entry_files or stage, patches applied;
  (c) the applier (run_corpus.apply_patch, the one run_corpus.py grades with) refuses, naming
      the file, the line and "stale", each entry's patch once the first line it changes is
      edited in a copy of the solution; it applies a patch to a solution moved down by a line;
      and it refuses a path that leaves labs/, a file no solution has and a hunk whose counts
      are wrong.

usage: test_corpus_changes.py
"""
import difflib
import json
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corpus  # noqa: E402  (grader/tests/corpus.py: the entries, by name)

sys.dont_write_bytecode = True  # nothing is written into the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_corpus  # noqa: E402
from run_corpus import PATCH, CorpusError, apply_patch, parse_patch  # noqa: E402

ROOT = run_corpus.ROOT
SHARED = 0.5  # a whole file with more than this share of its solution's non-blank lines is a copy

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
    return ok


def entries():
    return list(corpus.entries())


def read(path):
    with open(path, "rb") as f:
        return f.read()


def shared(solution, copy):
    """The share of the solution's non-blank lines that the copy keeps (difflib's matching blocks)."""
    a, b = solution.decode("utf-8", "replace").splitlines(), copy.decode("utf-8", "replace").splitlines()
    blocks = difflib.SequenceMatcher(None, a, b, autojunk=False).get_matching_blocks()
    equal = sum(1 for m in blocks for line in a[m.a:m.a + m.size] if line.strip())
    return equal / max(1, sum(1 for line in a if line.strip()))


def staging():
    """(a): every entry stages; every patched file differs from its solution."""
    patches = 0
    for name in entries():
        with open(os.path.join(corpus.entry_dir(name), "expect.json")) as f:
            expect = json.load(f)
        with tempfile.TemporaryDirectory(prefix="bumplab-corpus-changes-") as tmp:
            try:
                run_corpus.stage(name, expect, tmp)
            except CorpusError as e:
                check(False, f"{name}: {e}")
        if os.path.isfile(os.path.join(corpus.entry_dir(name), PATCH)):
            patches += 1
    print(f"{len(entries())} entries staged, {patches} with a {PATCH}")
    check(patches > 0, f"no entry has a {PATCH}")


def copies():
    """(b): whole files are written anew, not copied from solutions/."""
    for name in entries():
        given = os.path.join(corpus.entry_dir(name), "labs")
        for folder, _, files in os.walk(given):
            for f in sorted(files):
                rel = os.path.relpath(os.path.join(folder, f), given)
                solution = os.path.join(ROOT, "solutions", rel)
                if not os.path.isfile(solution):
                    continue  # no counterpart: it can only be stored whole
                ratio = shared(read(solution), read(os.path.join(folder, f)))
                stored = os.path.relpath(os.path.join(corpus.entry_dir(name), "labs", rel), ROOT).replace(os.sep, "/")
                check(ratio <= SHARED, f"{stored} has {ratio:.0%} of the non-blank lines of solutions/{rel}: "
                                       f"store it as {name}/{PATCH} (docs/grader.md, \"The test corpus\")")


def first_changed_line(hunk):
    """Index in the hunk's old lines, and whether it is removed, of the line to edit away."""
    tags = [tag for tag, _ in hunk.lines if tag != "+"]
    return (tags.index("-"), True) if "-" in tags else (0, False)


def stale_patches():
    """(c): each entry's patch against a solution whose first changed line was edited."""
    tried = 0
    for name in entries():
        path = os.path.join(corpus.entry_dir(name), PATCH)
        if not os.path.isfile(path):
            continue
        data = read(path)
        target, hunks = parse_patch(data)[0]
        hunk = hunks[0]
        j, removed = first_changed_line(hunk)
        line = hunk.old()[j]
        rel = target[len("labs/"):]
        with tempfile.TemporaryDirectory(prefix="bumplab-corpus-stale-") as tmp:
            solutions = os.path.join(tmp, "solutions")
            shutil.copytree(os.path.join(ROOT, "solutions"), solutions)
            full = os.path.join(solutions, rel)
            lines = run_corpus.split_lines(read(full))
            at = hunk.old_start - 1 + j
            lines[at] = b"// the solution moved on: " + lines[at]
            with open(full, "wb") as f:
                f.write(b"".join(lines))
            try:
                apply_patch(data, solutions)
                check(False, f"{name}: {PATCH} applied to solutions/{rel} with line {at + 1} edited")
                continue
            except CorpusError as e:
                message = str(e)
            tried += 1
            quoted = line.rstrip(b"\n").decode("utf-8", "replace")
            for part in ("stale", f"solutions/{rel}", f"line {at + 1}", f'"{quoted}"',
                         "changes" if removed else "expects"):
                check(part in message, f"{name}: the stale message lacks {part!r}: {message}")
            # The same solution moved down a line (a comment added above): the patch still applies.
            shutil.copy2(os.path.join(ROOT, "solutions", rel), full)
            with open(full, "rb+") as f:
                text = f.read()
                f.seek(0)
                f.write(b"// a line added at the top\n" + text)
            notes = []
            try:
                changed = apply_patch(data, solutions, notes)
                expected = apply_patch(data, os.path.join(ROOT, "solutions"))[target]
                check(changed[target] == b"// a line added at the top\n" + expected,
                      f"{name}: moved down a line, the patched file is not the patched solution moved down")
                check(any("line %d, not line %d" % (hunk.old_start + 1, hunk.old_start) in n for n in notes),
                      f"{name}: moved down a line, no note says so: {notes}")
            except CorpusError as e:
                check(False, f"{name}: {PATCH} does not apply to solutions/{rel} moved down a line: {e}")
    print(f"{tried} patches refused as stale")
    check(tried > 0, "no patch was tried against a moved solution")


def refusals():
    """(c): paths that leave labs/, files no solution has, malformed hunks, ambiguous places."""
    with tempfile.TemporaryDirectory(prefix="bumplab-corpus-refuse-") as tmp:
        solutions = os.path.join(tmp, "solutions")
        os.makedirs(os.path.join(solutions, "01-x"))
        with open(os.path.join(solutions, "01-x", "f.cpp"), "wb") as f:
            f.write(b"a\nb\nc\nx\na\nb\nc\n")
        secret = os.path.join(tmp, "secret.cpp")
        with open(secret, "wb") as f:
            f.write(b"a\n")
        hunk = b"@@ -1 +1 @@\n-a\n+A\n"
        cases = [
            ("a path with ..", b"--- solutions/../secret.cpp\n+++ labs/../secret.cpp\n" + hunk, "outside labs/"),
            ("an absolute path", b"--- " + secret.encode() + b"\n+++ " + secret.encode() + b"\n" + hunk,
             "outside labs/"),
            ("a file no solution has", b"--- solutions/01-x/g.cpp\n+++ labs/01-x/g.cpp\n" + hunk,
             "no counterpart solutions/01-x/g.cpp"),
            ("a base that is not the solution", b"--- old/01-x/f.cpp\n+++ labs/01-x/f.cpp\n" + hunk,
             "solutions/01-x/f.cpp"),
            ("wrong counts", b"--- solutions/01-x/f.cpp\n+++ labs/01-x/f.cpp\n@@ -1,2 +1,2 @@\n-a\n+A\n",
             "ends early"),
            ("nothing", b"", "empty"),
            ("lines found twice", b"--- solutions/01-x/f.cpp\n+++ labs/01-x/f.cpp\n@@ -2,3 +2,3 @@\n a\n-b\n+B\n c\n",
             "stale"),
        ]
        for what, data, expected in cases:
            try:
                apply_patch(data, solutions)
                check(False, f"a patch with {what} applied")
            except CorpusError as e:
                check(expected in str(e), f"a patch with {what}: the error lacks {expected!r}: {e}")
        # Where the lines stand at the line the patch names, they are used even if repeated below.
        got = apply_patch(b"--- solutions/01-x/f.cpp\n+++ labs/01-x/f.cpp\n@@ -5,3 +5,3 @@\n a\n-b\n+B\n c\n",
                          solutions)
        check(got == {"labs/01-x/f.cpp": b"a\nb\nc\nx\na\nB\nc\n"}, f"a hunk at its own line: {got}")


def main():
    staging()
    copies()
    stale_patches()
    refusals()
    if failures:
        print("\n".join(failures))
        sys.exit(1)
    print("the corpus stores changes: every patch applies, none is a copy, stale ones are refused")


if __name__ == "__main__":
    main()
