#!/usr/bin/env python3
"""./bumplab student-kit --out DIR [--force]: the copy of bumplab that students get.

What a student needs to build, run the demos on their own code, run their tests and the
self-check (./bumplab check), and nothing of what grades them:

  in:  bumplab, CMakeLists.txt, CMakePresets.json and vcpkg.json (Windows and macOS: KIT.md),
       README.md (without its instructors' section), the dot files,
       cmake/ (but the instructors' test hooks), framework/, scenes/ (each lab's folder but
       its instructor-only/ and with its rubric.json cut to the visible tests), labs/ (the stubs),
       from docs/ only the handouts (docs/labs/), their images, architecture.md,
       conventions.md, reading-the-report.md and platforms.md, grader/ (the grader's sources, to build ./bumplab check) with
       the reference data of the visible tests only, KIT.md;
  out: solutions/, every lab's scenes/NN-topic/instructor-only/ (its corpus entries: solution
       code with one change each; its handout images' list; the lists the instructors' checks
       read), grader/tests/ (the corpus's attacks, the test drivers), the rubrics' hidden and
       after_due_date tests and their reference data,
       docs/instructor.md, docs/grader.md (the corpus, the calibration tables, the names of
       the after-due-date tests), every
       other page of docs/ (docs/performance.md: bench/ is not in the kit), .ci/,
       tools/, bench/, fuzz/ and every other top-level entry not named above, and build
       outputs (build/, build-*/, out/, node_modules/, .git/).

What stays out is named folders and two rules, never a list of files: a folder named
instructor-only/ anywhere (each lab's scenes/NN-topic/instructor-only/), and a file whose first
line is a comment starting "instructor-only:" (the cmake test hooks, the MikkTSpace generator),
whose reason the kit's report prints.

The kit is written into DIR.tmp-XXXX and renamed to DIR when complete; an existing non-empty
DIR is refused unless --force (then it is replaced). Before the rename the kit is scanned for
solution code (leaks.py): a kit holding a solution line that known-overlaps.json does not
accept is not written. docs/instructor.md#the-student-kit has the rest.
"""
import argparse
import json
import os
import re
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import leaks  # noqa: E402
sys.path.insert(0, os.path.dirname(HERE))
from lab_folders import labs as lab_folders  # noqa: E402  (tools/lab_folders.py)

# Top-level entries of the kit; everything else of the tree stays out (and is listed): solutions/,
# tangents/ (the fast Lengyel generator: lab 05's answer on threads), tools/, bench/, fuzz/.
TOP_FILES = [".clang-format", ".editorconfig", ".gitignore", "CMakeLists.txt", "CMakePresets.json", "README.md",
             "vcpkg.json", "bumplab"]  # bumplab last: build_kit copies it first, the others after
TOP_DIRS = ["cmake", "docs", "framework", "grader", "labs", "scenes"]
# Inside those, the folders that stay out (a folder excludes all below it). Single files stay
# out by the rule below (MARKED), never by a list here.
EXCLUDED = {
    "grader/tests": "the corpus's attacks and the grader's test drivers",
}
# A file whose first line is a comment that starts "instructor-only:" (after // or #) is the
# instructors' alone, wherever it is; the rest of that line says why (the cmake test hooks, the
# MikkTSpace generator).
MARKED = re.compile(r"^\s*(?://|#)\s*instructor-only:\s*(.*?)\s*$")


def marked(root, path):
    """The reason a file is marked instructor-only, or None."""
    try:
        with open(os.path.join(root, path), "rb") as f:
            first = f.readline(400).decode("utf-8", "replace")
    except OSError:
        return None
    m = MARKED.match(first)
    return m.group(1) if m else None
# docs/ holds the instructors' and developers' pages too: the kit takes only these.
DOCS_INCLUDED = ["docs/labs", "docs/images", "docs/architecture.md", "docs/conventions.md",
                 "docs/reading-the-report.md", "docs/platforms.md"]
DOCS_WHY = {
    "docs/instructor.md": "the instructors' workflow",
    "docs/grader.md": "the grader's internals: the corpus, calibration, the after-due-date tests",
}
# Never copied wherever they are: build outputs and caches.
SKIP_NAMES = {".git", "node_modules", "__pycache__", ".pytest_cache"}
SKIP_TOP = re.compile(r"^(build|build-.*|out)$")
# The rubric tests a kit keeps: those a student may see before the due date. hidden and
# after_due_date (and after_published) results are shown only later, or never, so neither
# their cases nor their reference outputs are given away.
KEPT_VISIBILITY = "visible"


class KitError(Exception):
    pass


def reference_index(root):
    """{lab: {test: folder}} from each grader/reference/NN-topic/index.json: the lab's
    self-checked tests and their folders, as bumplab_grader reference wrote them (which tests
    the self-check runs, and the folders' names, are the grader's to decide:
    grader/grading_config.cpp, self_checkable and slug)."""
    out = {}
    for lab in lab_folders(root):
        path = os.path.join(root, "grader", "reference", lab, "index.json")
        try:
            with open(path, encoding="utf-8") as f:
                index = json.load(f)
            if index["lab"] != lab:
                raise ValueError("it names the lab %r" % index["lab"])
            out[lab] = index["tests"]
        except (OSError, ValueError, KeyError) as e:
            raise KitError("grader/reference/%s/index.json cannot be read (%s)" % (lab, e),
                           "regenerate the reference data with ./bumplab reference, then make the kit again")
    return out


def walk_files(root, rel_dir):
    """Repo paths of the files under rel_dir, sorted, without build outputs and caches."""
    out = []
    for dirpath, dirnames, filenames in os.walk(os.path.join(root, rel_dir)):
        dirnames[:] = sorted(d for d in dirnames if d not in SKIP_NAMES)
        for name in sorted(filenames):
            if name.endswith((".pyc", "~")) or name.startswith(".#"):
                continue
            out.append(os.path.relpath(os.path.join(dirpath, name), root).replace(os.sep, "/"))
    return out


def under(path, folders):
    return any(path == f or path.startswith(f + "/") for f in folders)


# Inside each lab's own folder (scenes/NN-topic/), what is the instructors' alone: the rule, not
# a list, so a new lab's folder needs no entry here.
INSTRUCTOR_ONLY = re.compile(r"^(.*/)?instructor-only(/|$)")
INSTRUCTOR_ONLY_WHY = ("each lab's corpus entries (solution code with one change each), its handout images' "
                       "list (rendered from solutions/) and the lists the instructors' checks read")


def excluded(path):
    """(the excluded path, why), or None for a path of the kit."""
    m = INSTRUCTOR_ONLY.match(path)
    if m:
        return m.group(0).rstrip("/") + "/", INSTRUCTOR_ONLY_WHY
    for e in EXCLUDED:
        if under(path, [e]):
            return e, EXCLUDED[e]
    if path.startswith("docs/") and not under(path, DOCS_INCLUDED):
        top = "/".join(path.split("/")[:2]) + ("/" if path.count("/") > 1 else "")
        return top, DOCS_WHY.get(top, "not a page for students (the kit takes %s)" % ", ".join(DOCS_INCLUDED))
    return None


def copy_file(root, kit, path):
    src, dst = os.path.join(root, path), os.path.join(kit, path)
    if os.path.islink(src):
        raise KitError("%s is a symbolic link: the kit takes plain files only" % path,
                       "replace the link by the file it points to")
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    shutil.copy2(src, dst)


def write_text(kit, path, text):
    dst = os.path.join(kit, path)
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    with open(dst, "w", encoding="utf-8") as f:
        f.write(text)


def kit_readme(text):
    """README.md without its "## For instructors" section (whose pages the kit lacks)."""
    return re.sub(r"^## For instructors\n.*?(?=^## )", "", text, flags=re.S | re.M)


def kit_rubrics_and_reference(root, kit, report):
    """Each lab's scenes/NN-topic/rubric.json with the visible tests only; grader/reference/
    with the data of the self-checkable ones only."""
    index = reference_index(root)
    kept_reference = set()
    for lab in lab_folders(root):
        path = "scenes/%s/rubric.json" % lab
        if not os.path.isfile(os.path.join(root, path)):
            continue
        try:
            with open(os.path.join(root, path), encoding="utf-8") as f:
                rubric = json.load(f)
            tests = rubric["tests"]
        except (ValueError, KeyError) as e:
            raise KitError("%s: not a rubric (%s)" % (path, e), "fix the rubric file")
        kept = [t for t in tests if t.get("visibility", "visible") == KEPT_VISIBILITY]
        for t in tests:
            if t not in kept:
                report["dropped tests"].append("%s: %s (%s)" % (lab, t["name"], t.get("visibility")))
        rubric["tests"] = kept
        write_text(kit, path, json.dumps(rubric, indent=2, ensure_ascii=False) + "\n")
        report["rubrics"].append("%s: %d of %d tests" % (path, len(kept), len(tests)))
        checked = index.get(lab, {})
        for t in kept:
            if t["name"] not in checked:
                continue
            rel = "grader/reference/%s/%s" % (lab, checked[t["name"]])
            if rel in kept_reference:
                continue  # tests of one probe case share its folder
            if not os.path.isdir(os.path.join(root, rel)):
                raise KitError("%s is missing: the self-check's reference data of '%s'" % (rel, t["name"]),
                               "regenerate it with ./bumplab reference, then make the kit again")
            for f in walk_files(root, rel):
                copy_file(root, kit, f)
                report["reference files"] += 1
            kept_reference.add(rel)
    # What grader/reference holds besides: stale data, or that of tests no longer public.
    ref_root = os.path.join(root, "grader", "reference")
    for lab in sorted(os.listdir(ref_root)):
        if lab in index:
            copy_file(root, kit, "grader/reference/%s/index.json" % lab)
        if not os.path.isdir(os.path.join(ref_root, lab)) or lab not in index:
            report["left out"].append(("grader/reference/" + lab, "not a lab's folder"))
            continue
        for test in sorted(os.listdir(os.path.join(ref_root, lab))):
            if test == "index.json":
                continue
            rel = "grader/reference/%s/%s" % (lab, test)
            if rel not in kept_reference:
                report["left out"].append((rel, "the data of no visible self-checked test"))


RUBRIC = re.compile(r"^scenes/[0-9][0-9]-[^/]+/rubric\.json$")  # written cut, by kit_rubrics_and_reference


def check_stubs(root):
    """labs/ must hold the stubs: no file the same as its solution, a TODO marker in each lab."""
    for lab in sorted(os.listdir(os.path.join(root, "solutions"))):
        sol_dir = os.path.join(root, "solutions", lab)
        if not os.path.isdir(sol_dir):
            continue
        todo = False
        for path in walk_files(root, "labs/" + lab):
            text = leaks.read_text(os.path.join(root, path)) or ""
            todo = todo or "TODO(L" in text
            sol = os.path.join(root, "solutions", path[len("labs/"):])
            if os.path.isfile(sol):
                with open(sol, "rb") as a, open(os.path.join(root, path), "rb") as b:
                    if a.read() == b.read():
                        raise KitError("%s is the same as solutions/%s" % (path, path[len("labs/"):]),
                                       "put the shipped stub back (git checkout -- %s)" % path)
        if not todo:
            raise KitError("labs/%s has no TODO(LNN.Tk) marker: it does not look like the shipped stubs" % lab,
                           "put the shipped stubs back in labs/ (git status labs/)")


def build_kit(root, kit):
    report = {"files": {}, "left out": [], "dropped tests": [], "rubrics": [], "reference files": 0}
    check_stubs(root)
    for name in sorted(os.listdir(root)):
        if name in TOP_FILES or name in TOP_DIRS:
            continue
        if name in SKIP_NAMES or SKIP_TOP.match(name):
            continue
        report["left out"].append((name + ("/" if os.path.isdir(os.path.join(root, name)) else ""),
                                   "not a part of the kit"))
    for name in TOP_FILES:
        if not os.path.isfile(os.path.join(root, name)):
            raise KitError("%s is missing from the tree" % name, "run from a complete bumplab checkout")
    copy_file(root, kit, "bumplab")
    for name in TOP_FILES[:-1]:
        if name == "README.md":
            with open(os.path.join(root, name), encoding="utf-8") as f:
                write_text(kit, name, kit_readme(f.read()))
        else:
            copy_file(root, kit, name)
    report["files"]["(top level)"] = len(TOP_FILES)
    reasons_used = set()
    for top in TOP_DIRS:
        count = 0
        for path in walk_files(root, top):
            if path.startswith("grader/reference/") or RUBRIC.match(path):
                continue
            e = excluded(path)
            why = None if e else marked(root, path)
            if why:
                e = (path, why)
            if e:
                if e[0] not in reasons_used:
                    reasons_used.add(e[0])
                    report["left out"].append(e)
                continue
            copy_file(root, kit, path)
            count += 1
        report["files"][top + "/"] = count
    kit_rubrics_and_reference(root, kit, report)
    shutil.copy2(os.path.join(HERE, "KIT.md"), os.path.join(kit, "KIT.md"))
    # Last: no solution code anywhere in what was written.
    lines = leaks.solution_lines(os.path.join(root, "solutions"), os.path.join(root, "labs"))
    found, known = leaks.scan(kit, lines, leaks.load_known_overlaps(root=root))
    if found:
        raise KitError("the kit would hold solution code (%d lines):\n%s" % (len(found), leaks.describe(found)),
                       "remove those lines from the files named (or, if a line gives nothing away, list it with "
                       "the reason in tools/student-kit/known-overlaps.json or, for a lab's file, its "
                       "scenes/NN-topic/instructor-only/known-overlaps.json), then make the kit again")
    report["known overlaps"] = len(known)
    return report


def main():
    ap = argparse.ArgumentParser(prog="./bumplab student-kit", description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="the kit's folder (new, or empty; --force replaces it)")
    ap.add_argument("--force", action="store_true", help="replace DIR if it exists and is not empty")
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(HERE)), help=argparse.SUPPRESS)
    args = ap.parse_args()
    root = os.path.realpath(args.root)
    out = os.path.realpath(args.out)
    try:
        if not os.path.isdir(os.path.join(root, "solutions")):
            raise KitError("%s has no solutions/: a kit is made from the instructors' tree" % root,
                           "run ./bumplab student-kit in the checkout that has solutions/")
        inside = os.path.relpath(out, root)
        if out == root or not inside.startswith(".."):
            first = inside.split(os.sep)[0]
            if out == root or not (first == "out" or SKIP_TOP.match(first)):
                raise KitError("--out %s is inside the repository" % args.out,
                               "write the kit outside it (e.g. --out ../bumplab-student) or under out/")
        if not os.path.relpath(root, out).startswith(".."):
            raise KitError("--out %s holds the repository" % args.out, "write the kit into a folder of its own")
        if os.path.lexists(out) and not os.path.isdir(out):
            raise KitError("--out %s exists and is not a folder" % args.out, "choose another name")
        if os.path.isdir(out) and os.listdir(out) and not args.force:
            raise KitError("--out %s exists and is not empty" % args.out,
                           "choose a new folder, or add --force to replace it")
        parent = os.path.dirname(out)
        os.makedirs(parent, exist_ok=True)
        tmp = tempfile.mkdtemp(prefix=os.path.basename(out) + ".tmp-", dir=parent)
        try:
            report = build_kit(root, tmp)
            os.chmod(tmp, 0o755)
            if os.path.isdir(out):
                old = tempfile.mkdtemp(prefix=os.path.basename(out) + ".old-", dir=parent)
                os.rename(out, os.path.join(old, "kit"))
                os.rename(tmp, out)
                shutil.rmtree(old)
            else:
                os.rename(tmp, out)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
    except KitError as e:
        what, hint = e.args if len(e.args) == 2 else (e.args[0], "")
        print("student-kit: %s" % what, file=sys.stderr)
        if hint:
            print("  what to do: %s" % hint, file=sys.stderr)
        return 1
    except OSError as e:
        print("student-kit: %s: %s" % (getattr(e, "filename", "") or args.out, e.strerror or e), file=sys.stderr)
        return 1
    print("student kit written to %s" % out)
    for top, n in report["files"].items():
        print("  %-14s %4d files" % (top, n))
    for r in report["rubrics"]:
        print("  %s" % r)
    print("  grader/reference/: %d files (the self-check's data of the visible tests)" % report["reference files"])
    print("  KIT.md         a note for students")
    print("dropped from the rubrics (hidden or shown after the due date): %d tests" % len(report["dropped tests"]))
    for d in report["dropped tests"]:
        print("  %s" % d)
    print("left out:")
    for path, why in report["left out"]:
        print("  %s: %s" % (path, why))
    print("no solution code found (%d known, accepted overlaps: tools/student-kit/known-overlaps.json and "
          "the labs' instructor-only/known-overlaps.json)"
          % report["known overlaps"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
