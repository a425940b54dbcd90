"""grade-batch --regrade's first pass: the students whose gradings the stored runs hold whole,
graded in one grader process (bumplab_grader grade-stored, docs/grader.md "Stored runs").

A regrade after a rubric change (a tolerance, points, a hint, a visibility) runs nothing of any
student's: every compile and probe case is in the store, and what is left is judging and the
report. A grader process per student costs more than that (its start, the identities of the
grader, the renderer and the probes, asked again each time); one process for the class asks
them once and grades the students side by side on threads. A student whose grading needs a
compile or a probe run (a new test, a case a limit ended, a submission not seen before) is
left out by that process and graded afterwards by a grader of its own, as without --regrade.
The results are the same as a grader of its own would write, byte for byte in results.json.

Python 3 standard library only.
"""
import json
import os
import subprocess

from batch_files import remove_tree, write_atomic

NOT_STORED = 4  # grade-stored's word for a student it left to a grader of its own


def grade_stored(ctx, todo, jobs, finish, graded, left_out):
    """Grades the students of `todo` ((submission, digest) pairs) that the store holds whole:
    finish(ctx, sub, digest, tmp, rc, why) makes each one's folder complete, and graded(sub,
    make) takes it (make() returns finish's (ready folder, done)); left_out(sub, digest) takes
    each student it leaves to a grader of its own, as soon as it knows. Returns the students it
    did not get to (it died)."""
    work = os.path.join(ctx.out, ".work")
    students, folders = [], []
    for sub, _ in todo:
        tmp = os.path.join(work, sub.id)
        remove_tree(tmp)
        os.makedirs(tmp)
        folders.append(tmp)
        students.append({"submission": os.path.abspath(sub.path), "out": tmp})
    # The list in a file of the batch's, named in the grader's environment: no command line
    # names a student (batch.py's notes).
    listing = os.path.join(work, "stored-list.json")
    write_atomic(listing, json.dumps({"students": students}) + "\n", work)
    os.chmod(listing, 0o600)
    scratch = os.path.join(ctx.tmp_root, "stored")
    os.makedirs(scratch)
    os.chmod(scratch, 0o711)
    cmd = [ctx.grader, "--config", ctx.config, "grade-stored", "--jobs", str(jobs)]
    if ctx.labs:
        cmd += ["--labs", ",".join(ctx.labs)]
    env = dict(os.environ, TMPDIR=scratch, BUMPLAB_GRADE_LIST=listing)
    taken = set()
    with open(os.path.join(work, "stored.log"), "wb") as log:
        p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=log, env=env, text=True)
        for line in p.stdout:
            try:
                k, rc = (int(w) for w in line.split())
                sub, digest = todo[k]
            except (ValueError, IndexError):
                continue
            if k in taken:
                continue
            taken.add(k)
            if rc == NOT_STORED:
                left_out(sub, digest)
            else:
                graded(sub, lambda sub=sub, digest=digest, k=k, rc=rc: finish(ctx, sub, digest, folders[k], rc, None))
        p.wait()
    if not os.environ.get("BUMPLAB_KEEP_WORK"):
        remove_tree(scratch)
    os.remove(listing)
    return [todo[k] for k in range(len(todo)) if k not in taken]
