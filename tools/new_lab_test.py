#!/usr/bin/env python3
"""A lab added with ./bumplab new-lab, in a copy of the tree, is picked up by everything.

  new_lab_test.py --root SOURCE_DIR --work DIR [--ccache-dir DIR] [--keep]

In a copy of the tree (its git files, or the tree without build outputs) in DIR, with NN the
number after its last lab's (07 after labs 01 to 06):

 1. refusals leave the tree as it was: a name that is not NN-topic, a number a lab has, a --from
    no lab matches;
 2. ./bumplab new-lab NN-copy-of-bricks --from 02 adds files under labs/NN-*, solutions/NN-*,
    scenes/NN-* and docs/labs/NN-*.md and changes no other file (every file's bytes compared);
 3. ./bumplab build builds it (the main build's ccache and flags where given: only the new lab
    compiles anew); ctest's labNN tests are lab02's under the new names, all passing (the stubs
    fail their own task tests only: "labNN stubs fail cleanly");
 4. demo and render: lab NN's pictures, stubs and solution, are lab 02's byte for byte;
 5. ./bumplab reference writes grader/reference/NN-*/; every other lab keeps its files and its
    index (their pictures' bytes are this machine's Mesa's, which may not be the shipped data's);
 6. ./bumplab check NN gives the stubs lab 02's verdicts, test for test (L02 -> LNN);
 7. ./bumplab grade of solutions/ gives lab NN full marks, with as many tests as lab 02's rubric;
 8. ./bumplab docs renders lab NN's handout images (lab 02's, byte for byte); the window
    screenshots tool lists the lab;
 9. ./bumplab student-kit: the kit has the lab's stubs, its folder without instructor-only/, its
    rubric cut to lab 02's visible tests, its handout and its self-check data.

Without solutions/ (a student's kit) it prints "bumplab-skip:" and passes as skipped.
"""
import argparse
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

FROM = "02"
NN = NEW = None  # the number after the tree's last lab (07 for labs 01 to 06), and its folder
SKIP = re.compile(r"^(build|build-.*|out|node_modules|\.git|__pycache__)$")


class Failed(Exception):
    pass


def run(cmd, cwd, env, log, check=True):
    with open(log, "w") as f:
        r = subprocess.run(cmd, cwd=cwd, env=env, stdout=f, stderr=subprocess.STDOUT, timeout=1200)
    with open(log, errors="replace") as f:
        out = f.read()
    if check and r.returncode != 0:
        raise Failed("%s exited with %d:\n%s" % (" ".join(cmd), r.returncode, out[-3000:]))
    return r.returncode, out


def copy_tree(root, dst):
    """The tree's files as git has them (tracked and new, not ignored), else every file but
    build outputs."""
    try:
        names = subprocess.run(["git", "-C", root, "ls-files", "-z", "-co", "--exclude-standard"], check=True,
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL).stdout.decode().split("\0")
        names = [n for n in names if n and os.path.isfile(os.path.join(root, n))]
    except (OSError, subprocess.CalledProcessError):
        names = []
        for folder, dirs, files in os.walk(root):  # build outputs at the top; caches anywhere
            dirs[:] = [d for d in dirs if not (SKIP.match(d) and (folder == root or d in ("__pycache__", "node_modules")))]
            names += [os.path.relpath(os.path.join(folder, n), root) for n in files]
    for n in names:
        os.makedirs(os.path.dirname(os.path.join(dst, n)), exist_ok=True)
        shutil.copy2(os.path.join(root, n), os.path.join(dst, n))
    return len(names)


def snapshot(tree):
    """{path: sha256} of every file but build outputs."""
    out = {}
    for folder, dirs, files in os.walk(tree):
        dirs[:] = [d for d in dirs if not (SKIP.match(d) and folder == tree) and d != "__pycache__"]
        for n in files:
            p = os.path.join(folder, n)
            with open(p, "rb") as f:
                out[os.path.relpath(p, tree).replace(os.sep, "/")] = hashlib.sha256(f.read()).hexdigest()
    return out


def changes(before, after):
    added = sorted(set(after) - set(before))
    changed = sorted(p for p in set(before) & set(after) if before[p] != after[p])
    removed = sorted(set(before) - set(after))
    return added, changed, removed


def same_bytes(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def renamed(name):
    return re.sub(r"^L%s\." % FROM, "L%s." % NN, name)


def step(text):
    print("new lab: " + text, flush=True)


def test(root, work, env):
    tree = os.path.join(work, "tree")
    step("copying the tree (%d files)" % copy_tree(root, tree))
    global NN, NEW
    existing = sorted(d for d in os.listdir(os.path.join(tree, "labs")) if re.match(r"^\d\d-", d))
    old = next(d for d in existing if d.startswith(FROM + "-"))
    NN = "%02d" % (int(existing[-1][:2]) + 1)
    NEW = NN + "-copy-of-bricks"
    before = snapshot(tree)

    # 1. Refusals change nothing.
    for args, words in ((["7-x", "--from", FROM], "not a lab's name"), (["02-again", "--from", "01"], "exists already"),
                        (["08-x", "--from", "nosuchlab"], "no lab nosuchlab")):
        rc, out = run(["./bumplab", "new-lab"] + args, tree, env, os.path.join(work, "refused.log"), check=False)
        if rc != 1 or words not in out or "what to do:" not in out:
            raise Failed("new-lab %s: wanted exit 1 saying '%s' and what to do, got %d:\n%s" % (" ".join(args), words, rc, out))
        if snapshot(tree) != before:
            raise Failed("new-lab %s was refused but changed the tree: %s" % (" ".join(args), changes(before, snapshot(tree))))
    step("refusals: a bad name, a number in use, an unknown --from (exit 1, nothing written)")

    # 2. Only the lab's own folders and its handout.
    run(["./bumplab", "new-lab", NEW, "--from", FROM], tree, env, os.path.join(work, "new-lab.log"))
    after = snapshot(tree)
    added, changed, removed = changes(before, after)
    own = re.compile(r"^(labs/%s/|solutions/%s/|scenes/%s/|docs/labs/%s\.md$)" % ((re.escape(NEW),) * 4))
    if changed or removed or not added or any(not own.match(p) for p in added):
        raise Failed("new-lab touched more than the lab's own folders:\n  changed %s\n  removed %s\n  added outside %s"
                     % (changed, removed, [p for p in added if not own.match(p)]))
    step("new-lab added %d files, all in the lab's own folders and its handout; no other file changed" % len(added))

    # 3. Built and tested.
    run(["./bumplab", "build"], tree, env, os.path.join(work, "build.log"))
    build = env["BUMPLAB_BUILD_DIR"]
    listed = {}
    for nn in (FROM, NN):
        _, out = run(["ctest", "--test-dir", build, "-N", "-R", "^lab%s[ _:]" % nn], tree, env, os.path.join(work, "list.log"))
        listed[nn] = sorted(re.sub(r"lab%s" % nn, "labNN", re.sub(r"L%s\." % nn, "LNN.", l.split(": ", 1)[1]))
                            for l in out.splitlines() if re.match(r"\s*Test\s+#", l))
    if not listed[NN] or listed[NN] != listed[FROM]:
        raise Failed("lab%s's tests are not lab%s's under new names:\n  %s\n  %s" % (NN, FROM, listed[NN], listed[FROM]))
    run(["ctest", "--test-dir", build, "-R", "^lab%s[ _:]" % NN, "-j2", "--output-on-failure"], tree, env, os.path.join(work, "ctest.log"))
    step("built; its %d tests are lab %s's and pass (the stubs failing their own task tests only)" % (len(listed[NN]), FROM))

    # 4. Demo and render.
    pics = os.path.join(work, "pictures")
    for nn in (FROM, NN):
        for tree_kind in ("", "--solution"):
            out = os.path.join(pics, "%s%s.png" % (nn, tree_kind))
            run(["./bumplab", "render", nn, "--out", out] + ([tree_kind] if tree_kind else []), tree, env, os.path.join(work, "render.log"))
    run(["./bumplab", "demo", NN, "--offscreen", "--out", os.path.join(pics, "demo")], tree, env, os.path.join(work, "demo.log"))
    demo = [f for f in os.listdir(os.path.join(pics, "demo")) if f.endswith(".png")]
    if not (same_bytes(os.path.join(pics, FROM + ".png"), os.path.join(pics, NN + ".png"))
            and same_bytes(os.path.join(pics, FROM + "--solution.png"), os.path.join(pics, NN + "--solution.png")) and demo):
        raise Failed("lab %s's renders are not lab %s's, or the demo wrote none (%s)" % (NN, FROM, demo))
    step("render and demo: lab %s's pictures are lab %s's, byte for byte" % (NN, FROM))

    # 5. The self-check's data.
    ref_before = {p: h for p, h in snapshot(tree).items() if p.startswith("grader/reference/")}
    run(["./bumplab", "reference"], tree, env, os.path.join(work, "reference.log"))
    ref_after = {p: h for p, h in snapshot(tree).items() if p.startswith("grader/reference/")}
    added, changed, removed = changes(ref_before, ref_after)
    indexes = [p for p in changed if p.endswith("/index.json")]
    if indexes or removed or not added or any(not p.startswith("grader/reference/%s/" % NEW) for p in added):
        raise Failed("./bumplab reference changed more than grader/reference/%s/: indexes changed %s, removed %s, added %s"
                     % (NEW, indexes, removed, added))
    step("reference: %d files in grader/reference/%s/; the other labs' files and indexes as they were" % (len(added), NEW))

    # 6. The self-check: the stubs get lab 02's verdicts.
    verdicts = {}
    for nn in (FROM, NN):
        out = os.path.join(work, "check-" + nn)
        run(["./bumplab", "check", nn, "--out", out], tree, env, os.path.join(work, "check.log"))
        with open(os.path.join(out, "results.json")) as f:
            verdicts[nn] = {renamed(t["name"]): (t["score"], t["max_score"], t.get("status")) for t in json.load(f)["tests"]}
    if not verdicts[NN] or verdicts[NN] != verdicts[FROM] or all(s == m for s, m, _ in verdicts[NN].values()):
        raise Failed("./bumplab check %s on the stubs is not lab %s's:\n  %s\n  %s" % (NN, FROM, verdicts[NN], verdicts[FROM]))
    step("check %s: %d public tests, the stubs' verdicts lab %s's" % (NN, len(verdicts[NN]), FROM))

    # 7. Grading the solutions.
    out = os.path.join(work, "grade")
    run(["./bumplab", "grade", "solutions", "--out", out, "--labs", NN], tree, env, os.path.join(work, "grade.log"))
    with open(os.path.join(out, "results.json")) as f:
        tests = [t for t in json.load(f)["tests"] if t.get("tags") == [NEW]]
    with open(os.path.join(tree, "scenes", old, "rubric.json")) as f:
        rubric = json.load(f)["tests"]
    if len(tests) != len(rubric) or any(t["score"] != t["max_score"] for t in tests):
        raise Failed("grading solutions/: lab %s got %s, wanted full marks on %d tests"
                     % (NN, [(t["name"], t["score"], t["max_score"]) for t in tests], len(rubric)))
    step("grade: the solution gets full marks on all %d tests (%g points)" % (len(tests), sum(t["max_score"] for t in tests)))

    # 8. The handout's images and the screenshots tool.
    run(["./bumplab", "docs"], tree, env, os.path.join(work, "docs.log"))
    images = os.path.join(tree, "docs", "images")
    with open(os.path.join(tree, "scenes", NEW, "instructor-only", "images.txt")) as f:
        listed_images = [l.split()[0] for l in f if l.strip() and not l.startswith("#")]
    bad = [i for i in listed_images if not os.path.isfile(os.path.join(images, i))
           or not same_bytes(os.path.join(images, i), os.path.join(images, i.replace(NEW, old)))]
    if not listed_images or bad:
        raise Failed("./bumplab docs: lab %s's images missing or not lab %s's: %s" % (NN, FROM, bad))
    sys.path.insert(0, os.path.join(tree, "tools"))
    import window_screenshots  # noqa: E402
    if NEW not in window_screenshots.labs():
        raise Failed("tools/window_screenshots.py does not list %s: %s" % (NEW, window_screenshots.labs()))
    step("docs: its %d handout images rendered; the screenshots tool lists it" % len(listed_images))

    # 9. The student kit.
    kit = os.path.join(work, "kit")
    run(["./bumplab", "student-kit", "--out", kit], tree, env, os.path.join(work, "kit.log"))
    with open(os.path.join(kit, "scenes", NEW, "rubric.json")) as f:
        kit_rubric = [t["name"] for t in json.load(f)["tests"]]
    with open(os.path.join(kit, "scenes", old, "rubric.json")) as f:
        old_kit_rubric = [renamed(t["name"]) for t in json.load(f)["tests"]]
    problems = [p for p in ("labs/%s" % NEW, "scenes/%s/probe.cpp" % NEW, "docs/labs/%s.md" % NEW,
                            "grader/reference/%s/index.json" % NEW) if not os.path.exists(os.path.join(kit, p))]
    if os.path.exists(os.path.join(kit, "scenes", NEW, "instructor-only")) or os.path.exists(os.path.join(kit, "solutions")):
        problems.append("the kit has scenes/%s/instructor-only/ or solutions/" % NEW)
    if kit_rubric != old_kit_rubric:
        problems.append("the kit's rubric of lab %s is not lab %s's: %s / %s" % (NN, FROM, kit_rubric, old_kit_rubric))
    if problems:
        raise Failed("the student kit: " + "; ".join(problems))
    step("student-kit: the lab's stubs, folder (no instructor-only/), %d visible tests, handout and data" % len(kit_rubric))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--ccache-dir", default="")
    ap.add_argument("--keep", action="store_true")
    args = ap.parse_args()
    if not os.path.isdir(os.path.join(args.root, "solutions")):
        print("bumplab-skip: no solutions/ here (a student's kit): a lab is made in the instructors' tree")
        return 0
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    work = tempfile.mkdtemp(prefix="new-lab-", dir=args.work)
    env = dict(os.environ, BUMPLAB_BUILD_DIR=os.path.join(work, "tree", "build"), BUMPLAB_BENCH="0")
    env.pop("DISPLAY", None)  # demo --offscreen; nothing opens a window
    if args.ccache_dir and shutil.which("ccache"):
        env["BUMPLAB_CCACHE_DIR"] = args.ccache_dir
    try:
        test(os.path.realpath(args.root), work, env)
    except Failed as e:
        print("FAIL: %s\n(the copy and its logs: %s)" % (e, work))
        return 1
    if not args.keep:
        shutil.rmtree(args.work, ignore_errors=True)
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
