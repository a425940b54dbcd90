#!/usr/bin/env python3
"""./bumplab new-lab NN-topic --from LAB: a new lab, made from an existing one, in its own folders.

A lab is four folders and a page (docs/architecture.md, "Where each change goes"):

  labs/NN-topic/         the student's files (the stubs)
  solutions/NN-topic/    the same names, solved
  scenes/NN-topic/       everything else of the lab: its header (labNN.hpp), scene, tests,
                         lab.cmake (its add_lab call), the probe's cases (probe.cpp), the rubric
                         (rubric.json) and instructor-only/ (its corpus entries, the handout's
                         image list, the lists the instructors' checks read)
  docs/labs/NN-topic.md  its handout

This copies the four from LAB and renames them: the folder's name, the lab's number where it is
the lab's (lab02, LAB02, L02.T1, "Lab 02", "lab 02"), in file names and in every text file. The
new lab builds, its stubs fail their own tests only and its solution gets full marks, as LAB's do:
it is LAB under another name, for its author to change. Nothing outside the four is written:
CMake, the grader, the kit, ./bumplab docs and the screenshots find labs from their folders.
LAB's corpus entries are not copied (each is a mistake in LAB's solution, named for LAB); the
new lab's go in its instructor-only/corpus/.

The folders are written beside their places under temporary names and renamed into place; a
failure removes what was written. Exit status: 0 done, 1 refused (the reason and what to do on
stderr).
"""
import argparse
import os
import re
import shutil
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lab_folders import NAME, labs  # noqa: E402
NOT_COPIED = {os.path.join("instructor-only", "corpus")}  # under scenes/LAB/


class Refused(Exception):
    pass


def resolve(root, want):
    """LAB as ./bumplab takes it: a number (02, 2), a folder name, or a unique part of a topic."""
    all_labs = labs(root)
    for lab in all_labs:
        if want in (lab, lab[:2]) or (want.isdigit() and want.zfill(2) == lab[:2]):
            return lab
    found = [lab for lab in all_labs if want in lab[3:]]
    if len(found) == 1:
        return found[0]
    if found:
        raise Refused("--from %s is ambiguous: %s" % (want, " ".join(found)), "give the lab's number")
    raise Refused("no lab %s to copy; the labs are: %s" % (want, " ".join(all_labs)), "give one of them to --from")


def renamer(src, dst):
    """The function that renames LAB's words to the new lab's in a text or a file name."""
    s, d = src[:2], dst[:2]
    rules = [
        (re.compile(re.escape(src)), dst),
        (re.compile(r"(?<![A-Za-z0-9])((?:lib)?(?:lab|LAB|Lab))%s(?![0-9])" % s), r"\g<1>%s" % d),
        (re.compile(r"(?<![A-Za-z0-9_])L%s\.T(?=[0-9])" % s), "L%s.T" % d),
        (re.compile(r"(?<![A-Za-z0-9_])([Ll]ab) %s(?![0-9])" % s), r"\g<1> %s" % d),
        # ./bumplab demo 02, check 02, render 02 ...: the lab's number as a command's argument
        (re.compile(r"(\./bumplab [a-z-]+ )%s(?![0-9])" % s), r"\g<1>%s" % d),
        # a reviewed equivalent mutant's id (instructor-only/mutants.json): "02/bricks.cpp:15:AOR:1"
        (re.compile(r'("id": ")%s/' % s), r"\g<1>%s/" % d),
    ]

    def rename(text):
        for pattern, repl in rules:
            text = pattern.sub(repl, text)
        return text
    return rename


def copy_renamed(src_dir, dst_dir, rename, skip=()):
    """src_dir's files into dst_dir, every name and every text renamed; binary files as they are."""
    count = 0
    for folder, dirs, names in os.walk(src_dir):
        rel = os.path.relpath(folder, src_dir)
        dirs[:] = sorted(d for d in dirs if os.path.normpath(os.path.join(rel, d)) not in skip
                         and d not in ("__pycache__",))
        for name in sorted(names):
            src = os.path.join(folder, name)
            if os.path.islink(src):
                raise Refused("%s is a symbolic link" % os.path.relpath(src, ROOT), "replace it by a file")
            dst = os.path.join(dst_dir, rename(os.path.normpath(os.path.join(rel, name))))
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            with open(src, "rb") as f:
                data = f.read()
            try:
                text = data.decode("utf-8")
            except UnicodeDecodeError:
                text = None
            if text is not None and "\0" not in text:
                data = rename(text).encode("utf-8")
            with open(dst, "wb") as f:
                f.write(data)
            shutil.copymode(src, dst)
            count += 1
    return count


def systems_section(root, page, nn):
    """The handout with its "On your system" section as docs/systems.md gives it for lab nn
    (tools/handout_systems.py, which ctest's "handouts" check holds every handout to)."""
    sys.path.insert(0, os.path.join(root, "tools"))
    import handout_systems
    return handout_systems.updated(page, handout_systems.expected(handout_systems.source_block(root), nn)) or page


def check_new(root, name):
    m = NAME.match(name)
    if not m:
        raise Refused("'%s' is not a lab's name: two digits, a dash and a topic in lower case (07-parallax)" % name,
                      "name it NN-topic, such as 07-parallax-mapping")
    if m.group(1) == "00":
        raise Refused("00 is not a lab's number (the corpus's 00-solutions is the whole tree)", "start at 01")
    for lab in labs(root):
        if lab[:2] == m.group(1):
            raise Refused("lab %s exists already (%s)" % (m.group(1), lab), "choose a number no lab has")
    for where in ("labs", "solutions", "scenes", os.path.join("docs", "labs")):
        for entry in os.listdir(os.path.join(root, where)):
            if entry.startswith(m.group(1) + "-"):
                raise Refused("%s/%s exists already" % (where, entry), "remove it, or choose another number")


def make_lab(root, new, src):
    rename = renamer(src, new)
    parts = [(os.path.join("labs", src), os.path.join("labs", new), ()),
             (os.path.join("solutions", src), os.path.join("solutions", new), ()),
             (os.path.join("scenes", src), os.path.join("scenes", new), NOT_COPIED)]
    for s, _, _ in parts:
        if not os.path.isdir(os.path.join(root, s)):
            raise Refused("%s is missing: a lab is made in the instructors' tree" % s,
                          "run ./bumplab new-lab in the checkout that has solutions/")
    handout = os.path.join("docs", "labs", src + ".md")
    if not os.path.isfile(os.path.join(root, handout)):
        raise Refused("%s is missing" % handout, "copy from a lab that has its handout")
    staged, placed = [], []
    try:
        counts = {}
        for s, d, skip in parts:
            tmp = tempfile.mkdtemp(prefix=".new-lab-", dir=os.path.dirname(os.path.join(root, d)))
            staged.append(tmp)
            counts[d] = copy_renamed(os.path.join(root, s), tmp, rename, skip)
        with open(os.path.join(root, handout), encoding="utf-8") as f:
            page = rename(f.read())
        page = systems_section(root, page, new[:2])
        page_dst = os.path.join(root, "docs", "labs", new + ".md")
        tmp_page = page_dst + ".tmp"
        with open(tmp_page, "w", encoding="utf-8") as f:
            f.write(page)
        staged.append(tmp_page)
        for tmp, (_, d, _) in zip(staged, parts):
            os.chmod(tmp, 0o755)
            os.rename(tmp, os.path.join(root, d))
            placed.append(os.path.join(root, d))
        os.replace(tmp_page, page_dst)
        placed.append(page_dst)
        counts[os.path.join("docs", "labs", new + ".md")] = 1
        return counts
    except BaseException:
        for p in placed:
            if os.path.isdir(p):
                shutil.rmtree(p, ignore_errors=True)
            else:
                os.remove(p)
        for p in staged:
            if os.path.isdir(p):
                shutil.rmtree(p, ignore_errors=True)
            elif os.path.exists(p):
                os.remove(p)
        raise


def main():
    ap = argparse.ArgumentParser(prog="./bumplab new-lab", description=__doc__.split("\n")[0])
    ap.add_argument("name", help="the new lab's folder name, NN-topic (07-parallax-mapping)")
    ap.add_argument("--from", dest="src", required=True, metavar="LAB", help="the lab to copy (02, 02-brick-wall, brick)")
    ap.add_argument("--root", default=ROOT, help=argparse.SUPPRESS)
    args = ap.parse_args()
    try:
        if not os.path.isdir(os.path.join(args.root, "solutions")):
            raise Refused("this copy has no solutions/: a lab is made in the instructors' tree",
                          "run ./bumplab new-lab in the checkout that has solutions/")
        check_new(args.root, args.name)
        src = resolve(args.root, args.src)
        counts = make_lab(args.root, args.name, src)
    except Refused as e:
        what, hint = e.args
        print("new-lab: %s\n  what to do: %s" % (what, hint), file=sys.stderr)
        return 1
    except OSError as e:
        print("new-lab: %s: %s\n  what to do: nothing was left behind; fix that and run it again"
              % (e.filename or "", e.strerror or e), file=sys.stderr)
        return 1
    nn = args.name[:2]
    print("lab %s made from %s:" % (args.name, src))
    for d, n in counts.items():
        print("  %-40s %3d file%s" % (d.replace(os.sep, "/") + ("" if d.endswith(".md") else "/"), n, "" if n == 1 else "s"))
    print("""next:
  ./bumplab build && ./bumplab test -R lab%(nn)s   builds it; its stubs fail their own tests only
  ./bumplab reference                            the self-check's data (grader/reference/%(new)s/)
  ./bumplab docs                                 the handout's images (scenes/%(new)s/instructor-only/images.txt)
  ./bumplab check %(nn)s, ./bumplab grade solutions --out DIR --labs %(nn)s
then change it: the stubs and solutions, scenes/%(new)s/ (header, scene, tests, probe.cpp,
rubric.json) and docs/labs/%(new)s.md; the lab's mistakes go in
scenes/%(new)s/instructor-only/corpus/ (grader/tests/run_corpus.py says how).""" % {"nn": nn, "new": args.name})
    return 0


if __name__ == "__main__":
    sys.exit(main())
