"""Finds solution code in a tree: the distinctive lines of every file in solutions/.

Used by make_kit.py (a kit that holds a solution line is not written) and by test_kit.py.

A solution line is distinctive when, with its whitespace collapsed, it is at least
MIN_LENGTH characters long, is not also a line of the shipped stub of the same file
(labs/NN-topic/FILE: signatures, includes, the comments both share), and is not boilerplate
(#include, #version, namespace lines, a plain counting loop's header). Comments stay in: a
solution's comment can say the answer as plainly as its code.

known-overlaps.json (beside this file: the framework's files) and each lab's
scenes/NN-topic/instructor-only/known-overlaps.json (that lab's files) list the lines that are
knowingly shared with a file a student gets, each with the reason; a hit listed there is
reported apart, not as a leak.
"""
import glob
import json
import os
import re

MIN_LENGTH = 20
HERE = os.path.dirname(os.path.abspath(__file__))
KNOWN_OVERLAPS = os.path.join(HERE, "known-overlaps.json")

_BOILERPLATE = [
    re.compile(r"^#\s*(include|version|pragma)\b"),
    re.compile(r"^(namespace \w+ \{|\}\s*// namespace.*)$"),
    # for (int i = 0; i < n; ++i) {   for (int j = 0; j <= p.sides; ++j)
    re.compile(r"^for \((int|std::size_t|size_t|unsigned) (\w+) = 0; \2 <=? [\w.()]+; \+\+\2\) ?\{?$"),
]


def normalize(line):
    return " ".join(line.split())


def _is_boilerplate(line):
    return any(p.match(line) for p in _BOILERPLATE)


def read_text(path):
    """The file's text, or None for a binary file (a NUL byte, or not UTF-8)."""
    with open(path, "rb") as f:
        data = f.read()
    if b"\0" in data:
        return None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def solution_lines(solutions_dir, stubs_dir):
    """{normalized line: first 'solutions/NN/FILE:LINE' holding it}."""
    found = {}
    for dirpath, dirnames, filenames in os.walk(solutions_dir):
        dirnames.sort()
        for name in sorted(filenames):
            path = os.path.join(dirpath, name)
            rel = os.path.relpath(path, solutions_dir)
            text = read_text(path)
            if text is None:
                continue
            stub_path = os.path.join(stubs_dir, rel)
            stub = set()
            if os.path.isfile(stub_path):
                stub = {normalize(l) for l in (read_text(stub_path) or "").splitlines()}
            for number, raw in enumerate(text.splitlines(), 1):
                line = normalize(raw)
                if len(line) < MIN_LENGTH or line in stub or _is_boilerplate(line):
                    continue
                found.setdefault(line, "solutions/%s:%d" % (rel.replace(os.sep, "/"), number))
    return found


def load_known_overlaps(path=KNOWN_OVERLAPS, root=None):
    """{(repo path, normalized line)} from known-overlaps.json and, with root, from every lab's
    scenes/NN-topic/instructor-only/known-overlaps.json."""
    paths = [path]
    if root:
        paths += sorted(glob.glob(os.path.join(root, "scenes", "[0-9][0-9]-*", "instructor-only", "known-overlaps.json")))
    entries = []
    for p in paths:
        with open(p, encoding="utf-8") as f:
            entries += json.load(f)["overlaps"]
    known = set()
    for e in entries:
        for line in e["lines"]:
            known.add((e["file"], normalize(line)))
    return known


def scan(tree, lines, known=frozenset()):
    """Every (path in tree, line number, solution line, where in solutions/) where a text file
    of tree holds a solution line (within a longer line too: a handout's inline code), split
    into (leaks, known overlaps)."""
    leaks, overlaps = [], []
    for dirpath, dirnames, filenames in os.walk(tree):
        dirnames.sort()
        for name in sorted(filenames):
            path = os.path.join(dirpath, name)
            if os.path.islink(path):
                continue
            text = read_text(path)
            if text is None:
                continue
            rel = os.path.relpath(path, tree).replace(os.sep, "/")
            flat = [normalize(l) for l in text.splitlines()]
            joined = "\n".join(flat)
            for line, where in lines.items():
                if line not in joined:
                    continue
                for number, have in enumerate(flat, 1):
                    if line in have:
                        hit = (rel, number, line, where)
                        (overlaps if (rel, line) in known else leaks).append(hit)
    leaks.sort()
    overlaps.sort()
    return leaks, overlaps


def describe(hits, limit=20):
    out = ["  %s:%d: %s   (%s)" % h for h in hits[:limit]]
    if len(hits) > limit:
        out.append("  ... and %d more" % (len(hits) - limit))
    return "\n".join(out)
