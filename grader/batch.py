#!/usr/bin/env python3
"""Grades a whole class with the grader, resumably, and merges the outputs of shards.

  batch.py [--build BUILD] [--config FILE] grade CLASS_DIR --out DIR [--jobs N] [--shard I/N] [--labs 01,02]
                                 [--regrade] [--timeout SECONDS]
  batch.py merge OUT SHARD_DIR... [--partial]

(./bumplab grade-batch and ./bumplab merge-shards call these; docs/instructor.md is the
manual.) Every folder or archive (.zip, .tar.gz, .tgz, .tar) in CLASS_DIR is one student's
submission; the student's id is its name without the extension. Each is graded by its own
`bin/bumplab_grader ... grade` process, N at a time, into

  DIR/students/ID/   results.json, report.html, images/, timings.json (the grader's), grader.log (its
                     output) and done.json (the completion marker, written last)
  DIR/summary.csv    one row per student and test, and one total row per student
  DIR/index.html     the class overview (per lab the scores' histogram, per test the share who
                     failed it, the most frequent diagnoses: grader/overview.py), then every
                     student's total, linking their report
  DIR/overview.csv   the overview's figures
  DIR/batch.json     what this run covers (the shard, the labs, the students), for merge

Nothing is lost when the run dies at any moment (kill -9 included):

- a student is graded into DIR/.work/ID and renamed to DIR/students/ID only when complete,
  with done.json holding the score and a SHA-256 of the submission's content; a folder in
  students/ without a valid done.json does not count;
- summary.csv and index.html are written to DIR/.work and renamed into place, and are always
  rebuilt from the finished student folders, never updated incrementally;
- the next run of the same command takes DIR's lock, removes DIR/.work (the half-graded
  students of the dead run) and the dead run's temporary folder (the graders' TMPDIR, in the
  system's temporary folder: DIR/.work/tmp-root names it), keeps each finished student whose
  submission's hash and labs are unchanged, and grades the rest. A student whose grader crashed (no valid results.json) is retried; one whose grading
  failed cleanly (the grader's exit status 1, e.g. a refused archive) is kept, as the same
  input fails the same way.

Student code graded beside a classmate's must not reach it. So no grader's command line, which
every process of the machine may read in /proc, names a submission or an output folder: each
grader is given them in its environment (BUMPLAB_GRADE_SUBMISSION, BUMPLAB_GRADE_OUT), which
only its own uid may read. Its TMPDIR is a folder named by a number in a temporary folder of the
batch's own, outside the class and the output folders. And where the graders run without
bubblewrap as root (the fallback: docs/grader.md, "Without bubblewrap"), the whole class folder
and the output folder are closed to student code before the first grading starts, as the grader
closes its own trees (an ACL entry for the student group on each top folder).

--shard I/N (0-based: 0 <= I < N, as Slurm's SLURM_ARRAY_TASK_ID with --array=0-(N-1)) keeps
the students whose id hashes to I: int(sha256(id)[:16 hex digits]) % N, independent of the
listing's order and of the other students. merge copies the shards' finished students into
OUT and rebuilds the summary there; it refuses a student graded differently in two shards,
and (unless --partial) a missing or unfinished shard.

Exit status: 0 when every student of the selection has a finished folder (a failed grading is
a result, shown in the summary), 1 when the batch could not finish, 2 for a usage error.
Python 3 standard library only.
"""
import argparse
import concurrent.futures
import fcntl
import hashlib
import html
import json
import os
import shutil
import signal
import subprocess
import sys
import threading

sys.dont_write_bytecode = True  # no __pycache__ beside the sources
from batch_files import (batch_tmp_root, close_to_students, read_json,  # noqa: E402
                         remove_dead_tmp_root, remove_tree, write_atomic)
from batch_summary import Progress, collect, finished, fmt_score, write_summary  # noqa: E402
from batch_stored import grade_stored  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ARCHIVES = (".tar.gz", ".tgz", ".zip", ".tar")


class UsageError(Exception):
    pass


PROG = ["grade-batch"]  # the command's name in messages: grade-batch or merge-shards


def say(msg):
    print(f"{PROG[0]}: {msg}", file=sys.stderr, flush=True)


# --- the class -------------------------------------------------------------------------------

class Submission:
    def __init__(self, sid, path):
        self.id, self.path = sid, path


def list_class(class_dir):
    """The submissions of CLASS_DIR, sorted by id, and what was skipped (name, why)."""
    if not os.path.isdir(class_dir):
        raise UsageError(f"{class_dir}: not a folder (give the folder holding one folder or archive per student)")
    subs, skipped, by_id = [], [], {}
    for name in sorted(os.listdir(class_dir)):
        path = os.path.join(class_dir, name)
        if name.startswith("."):
            skipped.append((name, "hidden"))
            continue
        if os.path.isdir(path):
            sid = name
        elif os.path.isfile(path) and name.lower().endswith(ARCHIVES):
            sid = name[:-len(next(e for e in ARCHIVES if name.lower().endswith(e)))]
        else:
            skipped.append((name, "not a folder nor a .zip, .tar.gz, .tgz or .tar archive"))
            continue
        if not sid:
            skipped.append((name, "no student id before the extension"))
            continue
        by_id.setdefault(sid, []).append(name)
        subs.append(Submission(sid, path))
    twice = {sid: names for sid, names in by_id.items() if len(names) > 1}
    if twice:
        raise UsageError("two submissions for one student: " +
                         "; ".join(f"{sid}: {', '.join(n)}" for sid, n in sorted(twice.items())) +
                         " (keep one per student in the class folder)")
    return sorted(subs, key=lambda s: s.id), skipped


def parse_shard(spec):
    try:
        i, n = (int(x) for x in spec.split("/"))
    except ValueError:
        raise UsageError(f"--shard {spec}: expected I/N, e.g. 0/4 (0-based)")
    if n < 1 or not 0 <= i < n:
        raise UsageError(f"--shard {spec}: I must be 0 to N-1 (0-based: --shard 0/{max(n, 1)} is the first shard)")
    return i, n


def shard_of(sid, n):
    """A stable shard for a student: a hash of the id only, so shards never depend on the
    listing's order or on who else is in the class."""
    return int(hashlib.sha256(sid.encode("utf-8")).hexdigest()[:16], 16) % n


def submission_hash(path):
    """SHA-256 of the submission's content: an archive's bytes, or a folder's sorted paths,
    link targets and file contents."""
    h = hashlib.sha256()

    def feed_file(p):
        with open(p, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)

    if os.path.isfile(path):
        h.update(b"archive\0")
        feed_file(path)
        return h.hexdigest()
    for folder, dirs, files in os.walk(path):
        dirs.sort()
        for name in sorted(files + [d for d in dirs if os.path.islink(os.path.join(folder, d))]):
            full = os.path.join(folder, name)
            rel = os.path.relpath(full, path).encode("utf-8", "surrogateescape")
            if os.path.islink(full):
                h.update(b"L" + rel + b"\0" + os.readlink(full).encode("utf-8", "surrogateescape") + b"\0")
            elif os.path.isfile(full):
                h.update(b"F" + rel + b"\0" + str(os.path.getsize(full)).encode() + b"\0")
                feed_file(full)
    return h.hexdigest()


# --- files -----------------------------------------------------------------------------------

class Lock:
    """DIR/.batch.lock, held with flock for the run: the kernel drops it when the process
    dies, however it dies, so a killed run never blocks the next one."""

    def __init__(self, out):
        os.makedirs(out, exist_ok=True)
        self.fd = os.open(os.path.join(out, ".batch.lock"), os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise UsageError(f"{out}: another grade-batch or merge-shards is writing this folder now; "
                             "wait for it to end, or give another --out")


def install(out, sid, ready):
    """Renames the complete folder `ready` to DIR/students/ID, replacing an older one."""
    final = os.path.join(out, "students", sid)
    if os.path.lexists(final):
        old = os.path.join(out, ".work", f"{sid}.old-{os.getpid()}")
        os.rename(final, old)
        os.rename(ready, final)
        remove_tree(old)
    else:
        os.rename(ready, final)


# --- grading ---------------------------------------------------------------------------------

FAILED_REPORT = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title></head><body>
<h1>{title}</h1><p>{why}</p><pre>{log}</pre></body></html>
"""


def grade_one(ctx, sub, digest):
    """Grades one submission into DIR/.work/ID; returns (ready folder, done)."""
    tmp = os.path.join(ctx.out, ".work", sub.id)
    remove_tree(tmp)
    os.makedirs(tmp)
    with ctx.lock:
        scratch = os.path.join(ctx.tmp_root, str(ctx.graders))
        ctx.graders += 1
    os.makedirs(scratch)
    os.chmod(scratch, 0o711)
    # The submission and the output folder in the grader's environment, not on its command
    # line: that is readable by every process, a classmate's graded beside it included.
    cmd = [ctx.grader, "--config", ctx.config, "grade", "--jobs", str(ctx.grader_jobs)]
    if ctx.labs:
        cmd += ["--labs", ",".join(ctx.labs)]
    # The grader's temporary files go into the batch's temporary folder (outside the class
    # and the output folders, which are closed to student code), under a number, not the id.
    env = dict(os.environ, TMPDIR=scratch, BUMPLAB_GRADE_SUBMISSION=os.path.abspath(sub.path),
               BUMPLAB_GRADE_OUT=tmp)
    log_path = os.path.join(tmp, "grader.log")
    why = None
    with open(log_path, "wb") as log:
        p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT, env=env)
        try:
            rc = p.wait(timeout=ctx.timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            rc = p.wait()
            why = f"the grader took longer than {ctx.timeout:g} s (--timeout) and was stopped"
    if not os.environ.get("BUMPLAB_KEEP_WORK"):  # kept for debugging, the grader's log says where
        remove_tree(scratch)
    return finish_one(ctx, sub, digest, tmp, rc, why)


def finish_one(ctx, sub, digest, tmp, rc, why):
    """A student's grading in DIR/.work/ID made complete (its grader's log, a results.json and a
    report.html whatever happened, done.json last); returns (ready folder, done)."""
    log_path = os.path.join(tmp, "grader.log")
    with open(log_path, "rb") as f:
        text = f.read().decode("utf-8", "replace")
    final = os.path.join(ctx.out, "students", sub.id)
    text = text.replace(tmp, final)  # the paths the grader printed, as they will be
    with open(log_path, "w", encoding="utf-8") as f:
        f.write(text)

    results = read_json(os.path.join(tmp, "results.json"))
    valid = isinstance(results, dict) and isinstance(results.get("tests"), list)
    if why is None and rc < 0:
        why = f"the grader was killed by {signal.Signals(-rc).name}"
    if why is None and not valid:
        why = f"the grader exited with status {rc} without a valid results.json"
    if why is not None or not valid:
        status, retry = "grader crashed", True
        tail = "\n".join(text.splitlines()[-20:])
        results = {"score": 0, "output": f"Grading failed: {why}.", "visibility": "visible",
                   "stdout_visibility": "hidden",
                   "tests": [{"name": "grader", "number": "1", "score": 0, "max_score": 0, "status": "failed",
                              "output": f"{why}.\n{tail}", "output_format": "text", "visibility": "visible",
                              "tags": ["grader"]}]}
        write_atomic(os.path.join(tmp, "results.json"), json.dumps(results, indent=2) + "\n", tmp)
    elif rc == 3:
        # Graded, but the grader could not judge some tests for reasons of its own: kept for
        # the record, and graded again by the next run.
        status, retry = "grader error", True
        why = "; ".join(t["name"] for t in results["tests"] if str(t.get("output", "")).startswith("grader error"))
    elif rc != 0:
        status, retry = "grading failed", False
        why = "; ".join(t.get("output", "").splitlines()[0] for t in results["tests"] if t.get("output")) or \
            f"the grader exited with status {rc}"
    else:
        status, retry = "graded", False
    if not os.path.exists(os.path.join(tmp, "report.html")):
        e = html.escape
        write_atomic(os.path.join(tmp, "report.html"),
                     FAILED_REPORT.format(title=e(f"bumplab: {sub.id}: grading failed"), why=e(why or ""),
                                          log=e("\n".join(text.splitlines()[-40:]))), tmp)
    os.makedirs(os.path.join(tmp, "images"), exist_ok=True)
    score = sum(float(t.get("score", 0) or 0) for t in results["tests"])
    max_score = sum(float(t.get("max_score", 0) or 0) for t in results["tests"])
    done = {"student": sub.id, "submission": os.path.basename(sub.path), "sha256": digest,
            "labs": ctx.labs, "score": round(score, 4), "max_score": round(max_score, 4),
            "status": status, "grader_exit": rc, "retry": retry}
    if why:
        done["why"] = why
    # The completion marker, last: a folder without it is not finished.
    write_atomic(os.path.join(tmp, "done.json"), json.dumps(done, indent=2) + "\n", tmp)
    return tmp, done


class Context:
    pass


def write_batch_json(ctx, selection, complete):
    meta = {"shard": f"{ctx.shard[0]}/{ctx.shard[1]}" if ctx.shard else None, "labs": ctx.labs,
            "students": [s.id for s in selection], "complete": complete}
    write_atomic(os.path.join(ctx.out, "batch.json"), json.dumps(meta, indent=2) + "\n",
                 os.path.join(ctx.out, ".work"))


def submit_in_order(pool, ctx, todo):
    """Each student's grading, the first of each group of byte-identical submissions before
    the others, which wait for it: they then take every compile and probe run from the stored
    runs (docs/grader.md, "Stored runs") instead of making them a second time side by side."""
    leaders, futures = {}, {}
    for s, d in todo:
        if d not in leaders:
            leaders[d] = pool.submit(grade_one, ctx, s, d)
            futures[leaders[d]] = s
    for s, d in todo:
        if futures.get(leaders[d]) is not s:
            def follow(s=s, d=d):
                concurrent.futures.wait([leaders[d]])
                return grade_one(ctx, s, d)
            futures[pool.submit(follow)] = s
    return futures


def cmd_grade(args):
    build = os.path.abspath(args.build)
    ctx = Context()
    ctx.grader = os.path.join(build, "bin", "bumplab_grader")
    ctx.config = os.path.abspath(args.config) if args.config else os.path.join(build, "grader", "config.json")
    for f in (ctx.grader, ctx.config):
        if not os.path.exists(f):
            raise UsageError(f"{f} is missing: build the grader first (./bumplab grade-batch does)")
    ctx.out = os.path.abspath(args.out)
    ctx.labs = sorted(set(l for l in (args.labs or "").split(",") if l))
    ctx.shard = parse_shard(args.shard) if args.shard else None
    ctx.timeout = args.timeout
    jobs = args.jobs or len(os.sched_getaffinity(0))
    if jobs < 1:
        raise UsageError("--jobs must be at least 1")
    ctx.grader_jobs = max(1, len(os.sched_getaffinity(0)) // jobs)  # the grader's own probes side by side

    subs, skipped = list_class(args.class_dir)
    for name, why in skipped:
        say(f"skipped {name}: {why}")
    if ctx.shard:
        selection = [s for s in subs if shard_of(s.id, ctx.shard[1]) == ctx.shard[0]]
        say(f"shard {ctx.shard[0]}/{ctx.shard[1]}: {len(selection)} of the class's {len(subs)} students")
    else:
        selection = subs
    if not selection:
        say("no submission to grade" + (" in this shard" if ctx.shard else f" in {args.class_dir}"))

    _lock = Lock(ctx.out)
    work = os.path.join(ctx.out, ".work")
    if os.path.exists(work):
        remove_dead_tmp_root(ctx.out)
        left = sorted(set(os.listdir(work)) - {"tmp-root"})
        remove_tree(work)
        if left:
            say(f"removed the leftovers of an interrupted run: {', '.join(left)}")
    os.makedirs(os.path.join(ctx.out, "students"), exist_ok=True)
    # Without bubblewrap, as root, every student's code runs as a uid of its own: the whole
    # class and every student's results are closed to it before the first grading.
    if os.geteuid() == 0 and subprocess.run([ctx.grader, "--config", ctx.config, "sandbox"],
                                            capture_output=True).returncode != 0:
        for folder in (os.path.abspath(args.class_dir), ctx.out):
            say(f"without bubblewrap, {folder} is {close_to_students(folder)} (student code runs as a uid of its own)")
    ctx.tmp_root = batch_tmp_root(ctx.out, [args.class_dir, ctx.out, ROOT, build])
    ctx.graders, ctx.lock = 0, threading.Lock()
    write_batch_json(ctx, selection, False)

    # Which finished students stay: same submission content, same labs, not a crash.
    todo, kept = [], 0
    for s in selection:
        digest = submission_hash(s.path)
        done = finished(os.path.join(ctx.out, "students", s.id))
        if done and not args.regrade and done.get("sha256") == digest and done.get("labs") == ctx.labs \
                and not done.get("retry"):
            kept += 1
            continue
        if done and done.get("sha256") != digest:
            say(f"{s.id}: the submission changed since it was graded; grading it again")
        todo.append((s, digest))
    selected_ids = {s.id for s in selection}
    others = sorted(set(os.listdir(os.path.join(ctx.out, "students"))) - selected_ids)
    if others:
        say(f"{len(others)} student folder(s) in {ctx.out}/students are not in this selection and are left "
            f"out of the summary: {', '.join(others[:10])}{' ...' if len(others) > 10 else ''}")
    if kept:
        say(f"kept {kept} student(s) graded by an earlier run")

    title = "bumplab: class results" + (f" (shard {ctx.shard[0]}/{ctx.shard[1]})" if ctx.shard else "")
    students = collect(ctx.out, [s.id for s in selection])
    write_summary(ctx.out, students, title)
    progress = Progress(len(selection), kept)
    progress.draw()
    failures = []

    def take(s, make, summary=True):
        try:
            ready, done = make()
            install(ctx.out, s.id, ready)
        except OSError as e:  # ours, not the grader's (a full disk): that student stays to do
            say(f"{s.id}: could not be graded: {e}")
            return
        students.update(collect(ctx.out, [s.id]))
        if summary:
            write_summary(ctx.out, students, title)
        ok = done["status"] == "graded"
        if not ok:
            failures.append(s.id)
        progress.student(s.id, ok, f"{fmt_score(done['score'])} / {fmt_score(done['max_score'])}"
                         + ("" if ok else f", {done['status']}: {done.get('why', '')}"))
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
            futures, from_store = {}, set()
            # A regrade: first every student the stored runs hold whole, in one grader process
            # (batch_stored.py), each finished here on the pool; the others graded by a grader
            # of their own beside it as soon as it leaves them; the summary once all are in.
            if args.regrade and todo and os.environ.get("BUMPLAB_RUN_STORE") != "off":
                def graded(s, make):
                    from_store.add(s.id)
                    futures[pool.submit(make)] = s
                todo = grade_stored(ctx, todo, jobs, finish_one, graded,
                                    lambda s, d: futures.update({pool.submit(grade_one, ctx, s, d): s}))
            futures.update(submit_in_order(pool, ctx, todo))
            for fut in concurrent.futures.as_completed(futures):
                take(futures[fut], fut.result, futures[fut].id not in from_store)
        if from_store:
            write_summary(ctx.out, students, title)
    except KeyboardInterrupt:
        progress.end()
        say("interrupted: the finished students are kept; run the same command again to go on")
        return 130
    progress.end()
    students = collect(ctx.out, [s.id for s in selection])
    missing = sorted(selected_ids - set(students))
    write_summary(ctx.out, students, title)
    write_batch_json(ctx, selection, not missing)
    if not os.environ.get("BUMPLAB_KEEP_WORK"):
        remove_tree(ctx.tmp_root)
    remove_tree(work)
    # The stored runs kept within their size (docs/grader.md, "Stored runs").
    subprocess.run([ctx.grader, "--config", ctx.config, "store", "prune"], stdout=subprocess.DEVNULL)
    total = sum(float(d["score"]) for d, _, _ in students.values())
    say(f"{len(students)} students in {os.path.join(ctx.out, 'summary.csv')} and index.html"
        f" (mean score {fmt_score(total / len(students)) if students else 0})")
    if failures:
        say(f"grading failed for {len(failures)}: {', '.join(sorted(failures))} (see their report.html)")
    if missing:
        say(f"not finished: {', '.join(missing)}")
        return 1
    return 0


# --- merging shards --------------------------------------------------------------------------

def cmd_merge(args):
    out = os.path.abspath(args.out)
    metas = []
    for d in args.shards:
        meta = read_json(os.path.join(d, "batch.json"))
        if not isinstance(meta, dict) or "students" not in meta:
            raise UsageError(f"{d}: no batch.json; is it the --out folder of a grade-batch run?")
        if os.path.abspath(d) == out:
            raise UsageError(f"{d}: OUT must be a folder other than the shards")
        metas.append((d, meta))
    problems = []
    labs = {json.dumps(m.get("labs")) for _, m in metas}
    if len(labs) > 1:
        problems.append("the shards graded different labs: " + ", ".join(sorted(labs)))
    specs = [m.get("shard") for _, m in metas]
    ns = {s.split("/")[1] for s in specs if s}
    if None in specs or len(ns) != 1:
        problems.append("the folders are not shards of one split (their --shard values: "
                        + ", ".join(str(s) for s in specs) + ")")
    else:
        n = int(ns.pop())
        have = sorted(int(s.split("/")[0]) for s in specs)
        if have != list(range(n)):
            problems.append(f"the shards given are {', '.join(map(str, have))} of 0 to {n - 1}")
    for d, m in metas:
        if not m.get("complete"):
            problems.append(f"{d}: its run did not finish (run its grade-batch command again)")
    if problems and not args.partial:
        raise UsageError("; ".join(problems) + " (--partial merges what there is)")
    for p in problems:
        say(f"--partial: {p}")

    _lock = Lock(out)
    work = os.path.join(out, ".work")
    remove_tree(work)
    os.makedirs(os.path.join(out, "students"), exist_ok=True)
    # Every student of every shard: refuse before copying anything if two copies differ.
    chosen, conflicts, unfinished = {}, [], []
    existing = {sid: v for sid, v in collect(out, os.listdir(os.path.join(out, "students"))).items()}
    for d, m in metas:
        got = collect(d, m["students"])
        unfinished += [f"{d}: {sid}" for sid in m["students"] if sid not in got]
        for sid, (done, rows, _) in got.items():
            key = (done.get("sha256"), json.dumps(done.get("labs")), rows)
            for other in ([chosen[sid][0]] if sid in chosen else []) + (["OUT"] if sid in existing else []):
                okey = chosen[sid][1] if other != "OUT" else \
                    (existing[sid][0].get("sha256"), json.dumps(existing[sid][0].get("labs")), existing[sid][1])
                if okey != key:
                    conflicts.append(f"{sid} ({other if other != 'OUT' else out} and {d})")
            if sid not in chosen:
                chosen[sid] = (d, key)
    if unfinished and not args.partial:
        raise UsageError("students not finished in their shard: " + ", ".join(unfinished[:10]) +
                         " (run that shard again, or --partial)")
    if conflicts:
        raise UsageError("students graded differently in two places, nothing merged: " + ", ".join(conflicts))
    copied = 0
    for sid in sorted(chosen):
        if sid in existing:
            continue
        ready = os.path.join(work, sid)
        shutil.copytree(os.path.join(chosen[sid][0], "students", sid), ready, symlinks=True)
        install(out, sid, ready)
        copied += 1
    students = collect(out, os.listdir(os.path.join(out, "students")))
    write_summary(out, students, "bumplab: class results")
    meta = {"shard": None, "labs": metas[0][1].get("labs"), "students": sorted(students),
            "complete": not problems and not unfinished, "merged_from": [m.get("shard") for _, m in metas]}
    write_atomic(os.path.join(out, "batch.json"), json.dumps(meta, indent=2) + "\n", work)
    remove_tree(work)
    say(f"{len(students)} students in {os.path.join(out, 'summary.csv')} ({copied} copied now)")
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(prog="batch.py", description="Grades a class; merges shards (docs/instructor.md).")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="the build folder (default: build/)")
    ap.add_argument("--config", metavar="FILE", help="the grader's configuration (default: BUILD/grader/config.json)")
    sub = ap.add_subparsers(dest="command", required=True)
    g = sub.add_parser("grade", help="grade every submission of CLASS_DIR into DIR")
    g.add_argument("class_dir", metavar="CLASS_DIR")
    g.add_argument("--out", required=True, metavar="DIR")
    g.add_argument("--jobs", type=int, default=0, metavar="N", help="students graded side by side (default: the CPUs)")
    g.add_argument("--shard", metavar="I/N", help="grade only shard I of N (0-based)")
    g.add_argument("--labs", metavar="01,02", help="grade only these labs")
    g.add_argument("--regrade", action="store_true", help="grade every student again, finished or not")
    g.add_argument("--timeout", type=float, default=3600, metavar="SECONDS",
                   help="stop one student's grader after this long (default 3600)")
    m = sub.add_parser("merge", help="merge the --out folders of shards into OUT")
    m.add_argument("out", metavar="OUT")
    m.add_argument("shards", nargs="+", metavar="SHARD_DIR")
    m.add_argument("--partial", action="store_true", help="merge even when shards are missing or unfinished")
    args = ap.parse_args(argv)
    PROG[0] = "grade-batch" if args.command == "grade" else "merge-shards"
    try:
        return cmd_grade(args) if args.command == "grade" else cmd_merge(args)
    except UsageError as e:
        say(str(e))
        return 2


if __name__ == "__main__":
    sys.exit(main())
