#!/usr/bin/env python3
"""Packs the Gradescope autograder zip (./bumplab gradescope, docs/instructor.md#gradescope).

    pack.py --root REPO --out autograder.zip --labs 01-normalization-cubemap[,...] --packages "cmake g++ ..."

The zip holds, at its root (Gradescope unpacks it into /autograder/source):

  setup.sh, run_autograder   Gradescope's two entry points (copied from tools/gradescope/)
  gradescope/config.json     the labs this assignment grades, the packages setup.sh installs
  gradescope/labs.txt, gradescope/packages.txt   the same, one a line, for setup.sh (bash)
  gradescope/glad/           the GL loader, generated here by Debian's glad 2: Ubuntu 22.04,
                             Gradescope's newest base image, has only glad 0.1 (python3-glad
                             0.1.30), whose command line and output differ
  the source the grader needs: CMakeLists.txt, bumplab, cmake/, framework/, labs/, solutions/,
  scenes/, grader/ (without its test corpus and reference data), tools/gradescope/ and
  tools/prairielearn/ (PrairieLearn's image is built from this same tree: tree() below)

and no build output. The same tree gives the same bytes (sorted entries, fixed times). The zip is
written beside OUT and renamed over it, so an interrupted run never leaves half a zip.
"""
import argparse
import json
import os
import re
import shutil
import stat
import subprocess
import sys
import tempfile
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))

# What the build of the grader needs; everything else of the repository stays out.
INCLUDE = ["CMakeLists.txt", "bumplab", "cmake", "framework", "labs", "solutions", "scenes", "grader",
           "tools/gradescope", "tools/prairielearn"]
# Test-only parts: the corpus (wrong and hostile submissions), the self-check's shipped data,
# the test drivers, each lab's instructor-only folder (its corpus entries, handout images and
# the lists the instructors' checks read), and the CMake files CMakeLists.txt includes OPTIONAL
# for the test suite.
EXCLUDE_DIRS = ["grader/tests", "grader/reference"]
EXCLUDE_PATTERN = re.compile(r"scenes/[^/]+/instructor-only/.*")
# grader/CMakeLists.txt builds the grader's unit tests (grader/tests/*_test.cpp) wherever
# grader/tests is: they are kept, the corpus and the other test scripts are not.
KEEP_PATTERN = re.compile(r"grader/tests/[a-z_]+_test\.cpp")
EXCLUDE_FILES = {"cmake/StudentKitTest.cmake", "cmake/GradescopeTest.cmake", "cmake/Sanitizers.cmake",
                 "tools/gradescope/test_gradescope.py", "tools/prairielearn/test_prairielearn.py",
                 "cmake/PrairieLearnTest.cmake"}
# Packages of ./bumplab's list that grading on Gradescope does not install, and why.
NOT_INSTALLED = {
    "python3-glad": "the GL loader is generated here and shipped in gradescope/glad/ (Ubuntu 22.04 has only glad 0.1)",
    "xvfb": "windows only; the grader renders offscreen (OSMesa or EGL)",
    "xauth": "windows only; the grader renders offscreen (OSMesa or EGL)",
    "libbenchmark-dev": "the benchmarks (bench/) are not in the zip",
}
# The glad call of framework/CMakeLists.txt; tools/gradescope/glad_bundled.sh checks that the
# build asks for exactly this.
GLAD_API = "gl:core=4.5"
FIXED_TIME = (2000, 1, 1, 0, 0, 0)


PROG = ["bumplab gradescope"]  # the command in messages (tools/prairielearn/make_course.py sets its own)


def fail(msg, hint):
    print(f"{PROG[0]}: {msg}\n  {hint}", file=sys.stderr)
    sys.exit(2)


def source_files(root):
    """The repository's files (git's tracked and untracked, not ignored), or a walk without git."""
    files = None
    if os.path.isdir(os.path.join(root, ".git")) and shutil.which("git"):
        r = subprocess.run(["git", "-C", root, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                           capture_output=True)
        if r.returncode == 0:
            files = [f for f in r.stdout.decode().split("\0") if f]
    if files is None:
        files = []
        for folder, dirs, names in os.walk(root):
            rel = os.path.relpath(folder, root)
            dirs[:] = [d for d in dirs if not (d.startswith(".") or (rel == "." and (d.startswith("build") or d == "out"))
                                               or d == "node_modules")]
            files += [os.path.normpath(os.path.join(rel, n)) for n in names]
    chosen = []
    for f in sorted(set(files)):
        if not any(f == i or f.startswith(i + "/") for i in INCLUDE):
            continue
        if f in EXCLUDE_FILES or EXCLUDE_PATTERN.fullmatch(f) or (
                any(f.startswith(d + "/") for d in EXCLUDE_DIRS) and not KEEP_PATTERN.fullmatch(f)):
            continue
        if "__pycache__" in f.split("/") or f.endswith(".pyc"):
            continue
        full = os.path.join(root, f)
        if os.path.islink(full) or not os.path.isfile(full):
            continue  # deleted but still tracked, or a link: not packed
        chosen.append(f)
    return chosen


def add(z, name, data, executable=False):
    info = zipfile.ZipInfo(name, FIXED_TIME)
    info.external_attr = ((0o100755 if executable else 0o100644) & 0xFFFF) << 16
    info.compress_type = zipfile.ZIP_DEFLATED
    z.writestr(info, data)


def check_labs(root, labs):
    for lab in labs:
        if not os.path.isfile(os.path.join(root, "scenes", lab, "probe.cpp")):
            fail(f"lab {lab} has no grader probe (scenes/{lab}/probe.cpp)", "choose labs the grader can grade")
        if not os.path.isdir(os.path.join(root, "solutions", lab)):
            fail(f"solutions/{lab} is missing", "the autograder grades against the reference solutions: pack from the instructors' tree")


def tree(root, labs, packages):
    """The autograder's files as (name, bytes, executable), sorted as they are packed: what
    Gradescope's zip holds and what ./bumplab prairielearn's image is built from (one tree, two
    platforms: tools/prairielearn/make_course.py). packages: ./bumplab's list (NAME, NAME?,
    NAME?FILE); those of NOT_INSTALLED are dropped."""
    check_labs(root, labs)
    packages = [p for p in packages if p.split("?")[0] not in NOT_INSTALLED]
    glad = shutil.which("glad")
    if not glad:
        fail("the glad command is missing (Debian's python3-glad)", "install it: apt-get install python3-glad")
    entries = []
    with tempfile.TemporaryDirectory(prefix="bumplab-gs-pack-") as tmp:
        gen = os.path.join(tmp, "glad")
        r = subprocess.run([glad, "--quiet", "--api", GLAD_API, "--out-path", gen, "--reproducible", "c"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"glad could not generate the GL loader:\n{r.stderr}", "check that python3-glad is Debian's glad 2")
        glad_files = []
        for folder, _, names in os.walk(gen):
            glad_files += [os.path.relpath(os.path.join(folder, n), gen) for n in names]
        glad_files.sort()
        config = {"labs": labs, "lab_ids": [l[:2] for l in labs], "packages": packages,
                  "not_installed": NOT_INSTALLED, "glad_api": GLAD_API, "glad_files": glad_files, "jobs": 1}
        for name in ("setup.sh", "run_autograder"):
            with open(os.path.join(HERE, name), "rb") as f:
                entries.append((name, f.read(), True))
        entries.append(("gradescope/config.json", (json.dumps(config, indent=2) + "\n").encode(), False))
        entries.append(("gradescope/labs.txt", "".join(l + "\n" for l in labs).encode(), False))
        entries.append(("gradescope/packages.txt", "".join(p + "\n" for p in packages).encode(), False))
        entries.append(("gradescope/glad-api.txt", (GLAD_API + "\n").encode(), False))
        for f in glad_files:
            with open(os.path.join(gen, f), "rb") as fh:
                entries.append(("gradescope/glad/" + f, fh.read(), False))
    for f in source_files(root):
        full = os.path.join(root, f)
        with open(full, "rb") as fh:
            entries.append((f, fh.read(), bool(os.stat(full).st_mode & stat.S_IXUSR)))
    return entries


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--labs", required=True, help="lab folders, comma-separated")
    ap.add_argument("--packages", required=True,
                    help="./bumplab's Debian packages, space-separated; NAME? where the image's release may lack it, "
                         "NAME?FILE also where FILE (from another package) stands for it")
    a = ap.parse_args()
    root = os.path.abspath(a.root)
    labs = [l for l in a.labs.split(",") if l]
    check_labs(root, labs)
    packages = a.packages.split()
    out = os.path.abspath(a.out)
    if os.path.isdir(out):
        fail(f"{out} is a folder", "give --out a file name such as autograder.zip")
    os.makedirs(os.path.dirname(out), exist_ok=True)

    tmp_zip = os.path.join(os.path.dirname(out), f".{os.path.basename(out)}.tmp.{os.getpid()}")
    try:
        with zipfile.ZipFile(tmp_zip, "w") as z:
            for name, data, executable in tree(root, labs, packages):
                add(z, name, data, executable)
        os.replace(tmp_zip, out)
    finally:
        if os.path.exists(tmp_zip):
            os.remove(tmp_zip)
    with zipfile.ZipFile(out) as z:
        count, size = len(z.infolist()), os.path.getsize(out)
    print(f"{out}: {count} files, {size / 1e6:.1f} MB; labs {', '.join(labs)}")
    print("upload it on the assignment's Configure Autograder page (docs/instructor.md#gradescope)")


if __name__ == "__main__":
    main()
