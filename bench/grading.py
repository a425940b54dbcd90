"""Grading speed (bench/README.md): one full submission warm and cold, its stages, a class,
and a student's self-check after an edit.

Figures (docs/performance.md):
  grading 1 full submission, warm, --jobs 2      target <= 5 s; baseline, interleaved: every render
                                                 case a run of its own (BUMPLAB_VIEWS=0). The
                                                 schemes before it (each render case compiling its
                                                 shaders, every case a probe process of its own)
                                                 are gone from the grader, and so are their
                                                 baselines (docs/performance.md keeps their figures)
  grading ... stage NAME                          where the time went (OUT/timings.json)
  grading 1 correct submission written differently
                                                 every lab a corpus variant (double precision ...):
                                                 its data is not the reference's byte for byte, so
                                                 no run is taken from the reference cache
  grading 1 full submission, cold reference cache the reference's probes run too
  grading 1 full submission, ... an empty store filled
                                                 a first grading that stores its runs, beside one
                                                 without stored runs (full run only)
  grading a class of 100, --jobs 2                target <= 360 s (full run only, like the cold
                                                 cache and the baseline); an empty store at first
  regrading the class of 100 after a tolerance change
                                                 target <= 10 s: grade-batch --regrade from the
                                                 runs the full grading stored; results.json checked
                                                 byte-identical to a full grading of 20 of them
  check LAB after editing one file               target <= 3 s (touches the file, then
                                                 ./bumplab check LAB: rebuild + self-check)

The submissions are the reference solutions and the corpus' wrong submissions
(scenes/NN-topic/instructor-only/corpus/) laid over them, in a temporary folder.
"""
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import ROOT, fmt, log, parse_args, row  # noqa: E402
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(ROOT, "grader", "tests"))
from run_corpus import entry_files  # noqa: E402  a corpus entry's files, its patch applied
import corpus  # noqa: E402  the corpus's entries, by name


# The figures of a grading that makes its probe runs: without stored runs (docs/grader.md,
# "Stored runs"), which would otherwise make every grading after the first a regrade. The rows
# of the stored runs say which store they use.
NO_STORE = dict(os.environ, BUMPLAB_RUN_STORE="off")


def grader(build, *args, env=None):
    cmd = [os.path.join(build, "bin", "bumplab_grader"), "--config", os.path.join(build, "grader", "config.json"), *args]
    start = time.monotonic()
    env = dict(NO_STORE, **(env or {}))
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    seconds = time.monotonic() - start
    if r.returncode not in (0, 1):
        log(r.stdout[-3000:])
        raise SystemExit(f"grading.py: the grader exited with {r.returncode}")
    return seconds


def submission_from(tmp, name, overlay=None):
    """The reference solutions as a submission, with a corpus entry's files laid over them
    (its change.patch applied, grader/tests/run_corpus.py)."""
    dst = os.path.join(tmp, name)
    shutil.copytree(os.path.join(ROOT, "solutions"), os.path.join(dst, "labs"))
    if overlay:
        for rel, data in entry_files(os.path.basename(overlay)).items():
            os.makedirs(os.path.dirname(os.path.join(dst, rel)), exist_ok=True)
            with open(os.path.join(dst, rel), "wb") as f:
                f.write(data)
    return dst


def wrong_submissions():
    """The lab's own corpus entries (scenes/NN-topic/instructor-only/corpus/), in name order."""
    return [folder for name, folder in corpus.entries().items()
            if name[:2].isdigit() and name[2] == "-" and not name.startswith("00")]


def main():
    args = parse_args(__doc__)
    build = args.build
    if not os.path.isdir(os.path.join(ROOT, "solutions")):
        log("grading.py: no solutions/ here (a student's copy): grading is not measured")
        return 0
    subprocess.run(["cmake", "--build", build, "--target", "bumplab_grader", "lab01"] +
                   [f"lab{n:02d}_probe" for n in range(1, 7)] + [f"lab{n:02d}_solution_shared" for n in range(1, 7)],
                   check=True, stdout=subprocess.DEVNULL)
    tmp = tempfile.mkdtemp(prefix="bumplab-bench-grading-")
    try:
        sub = submission_from(tmp, "solutions")
        out = os.path.join(tmp, "out")
        grader(build, "grade", sub, "--out", out, "--jobs", "2")  # warms the reference cache
        runs = 1 if args.quick else 3
        load_before = os.getloadavg()[0]
        # Interleaved, so that the machine's drift falls on both: this scheme, and every render
        # case a run of its own (BUMPLAB_VIEWS=0, the scheme before, which test_views.py still
        # grades against). The schemes before that (BUMPLAB_SHADER_CACHE=0, BUMPLAB_PROBE_BATCH=0)
        # were kept only for this benchmark and are gone: their last figures are in
        # docs/performance.md.
        warm, no_views = [], []
        views_env = dict(os.environ, BUMPLAB_VIEWS="0")
        for _ in range(runs):
            warm.append(grader(build, "grade", sub, "--out", out, "--jobs", "2"))
            no_views.append(grader(build, "grade", sub, "--out", out + "-noviews", "--jobs", "2", env=views_env))
        stages = json.load(open(os.path.join(out, "timings.json")))
        baseline = f"every render case a run of its own {fmt(statistics.median(no_views))} s"
        load = f"load {load_before:.1f} -> {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs"
        row("grading 1 full submission, warm, --jobs 2", statistics.median(warm), "s", "<= 5", baseline,
            f"6 labs, {stages['cases_in_batches'] + stages.get('cases_alone', 0)} probe cases; median of {runs}; "
            f"{stages['cases_in_batches']} cases in {stages['probe_batches']} probe processes; {load}")
        for stage, seconds in sorted(stages["seconds"].items()):
            row(f"grading 1 full submission, stage {stage}", seconds, "s",
                note="labs are graded two at a time, so the lab stages overlap")
        variant = variant_submission(tmp)
        if variant:
            grader(build, "grade", variant, "--out", out + "-variant", "--jobs", "2")  # its reference runs cached
            load_before = os.getloadavg()[0]
            seconds = [grader(build, "grade", variant, "--out", out + "-variant", "--jobs", "2") for _ in range(runs)]
            vstages = json.load(open(os.path.join(out + "-variant", "timings.json")))
            row("grading 1 correct submission written differently, warm, --jobs 2", statistics.median(seconds), "s",
                "<= 5", note=f"every lab a corpus variant ({', '.join(os.path.basename(v) for v in VARIANTS)}): no "
                f"run taken from the reference cache for its data; {vstages['cases_in_batches']} cases in "
                f"{vstages['probe_batches']} probe processes; median of {runs}; "
                f"load {load_before:.1f} -> {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
        if not args.quick:
            slow_parts(build, tmp, sub, out)
        check_after_edit(build, runs)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


# A correct submission written differently in every lab: one correct variant of each (the
# corpus's "variant" entries, each checked to get full marks by its own test).
VARIANTS = ["01-variant-double", "02-variant-double", "03-variant-double", "04-variant-double",
            "05-variant-double", "06-variant-double-acos"]


def variant_submission(tmp):
    if not all(v in corpus.entries() for v in VARIANTS):
        return None
    dst = submission_from(tmp, "variants")
    for v in VARIANTS:
        for rel, data in entry_files(v).items():
            with open(os.path.join(dst, rel), "wb") as f:
                f.write(data)
    return dst


def slow_parts(build, tmp, sub, out):
    """The full run only: a cold reference cache and a class of 100."""
    # Cold: an empty reference cache, so the reference's probes run as well.
    cache = tempfile.mkdtemp(prefix="cache-", dir=tmp)
    cold_env = dict(os.environ, BUMPLAB_REFERENCE_CACHE=cache)
    cold = grader(build, "grade", sub, "--out", out + "-cold", "--jobs", "2", env=cold_env)
    row("grading 1 full submission, cold reference cache, --jobs 2", cold, "s",
        note="the build is done; none of the reference's probe runs is cached yet")

    # A first grading that fills an empty store, against one without stored runs, interleaved.
    filling, without = [], []
    for k in range(3):
        fresh = tempfile.mkdtemp(prefix="store-", dir=tmp)
        filling.append(grader(build, "grade", sub, "--out", out + "-store", "--jobs", "2",
                              env={"BUMPLAB_RUN_STORE": fresh}))
        without.append(grader(build, "grade", sub, "--out", out + "-nostore", "--jobs", "2"))
        shutil.rmtree(fresh, ignore_errors=True)
    row("grading 1 full submission, warm reference cache, an empty store filled, --jobs 2", statistics.median(filling),
        "s", "<= 5", f"without stored runs {fmt(statistics.median(without))} s",
        f"median of 3 each, interleaved; the store's cost on a first grading: "
        f"{100 * (statistics.median(filling) / statistics.median(without) - 1):+.0f}%")

    # A class: the corpus' wrong submissions and correct ones, round robin.
    wrong = wrong_submissions()
    n = 100
    klass = os.path.join(tmp, "class")
    os.makedirs(klass)
    for i in range(n):
        overlay = wrong[i % len(wrong)] if wrong and i % 4 else None
        src = submission_from(tmp, f"src-{i:03d}", overlay)
        os.rename(src, os.path.join(klass, f"student-{i:03d}"))
    store = os.path.join(tmp, "class-store")  # the class's stored runs, empty at first

    def batch(folder, out_name, env=None, config=None, *extra):
        start = time.monotonic()
        r = subprocess.run([sys.executable, os.path.join(ROOT, "grader", "batch.py"), "--build", build,
                            "--config", config or os.path.join(build, "grader", "config.json"), "grade", folder,
                            "--out", os.path.join(tmp, out_name), "--jobs", "2", *extra],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env={**os.environ,
                           "BUMPLAB_RUN_STORE": store, **(env or {})})
        if r.returncode not in (0, 1):
            log(r.stderr[-3000:])
            raise SystemExit(f"grading.py: grade-batch exited with {r.returncode}")
        return time.monotonic() - start

    load_before = os.getloadavg()[0]
    seconds = batch(klass, "class-out")
    # The baseline in the same run, on a fifth of the class (a whole second class would take
    # a quarter of an hour): the first 20 submissions with every render case a run of its own.
    fifth = os.path.join(tmp, "class-fifth")
    os.makedirs(fifth)
    for name in sorted(os.listdir(klass))[:20]:
        shutil.copytree(os.path.join(klass, name), os.path.join(fifth, name))
    base = batch(fifth, "class-fifth-out", {"BUMPLAB_VIEWS": "0", "BUMPLAB_RUN_STORE": "off"})
    load = f"load {load_before:.1f} -> {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs"
    row("grading a class of 100 full submissions, --jobs 2", seconds, "s", "<= 360",
        f"every render case a run of its own: {fmt(base / 20)} s a submission on 20 of them, "
        f"against {fmt(seconds / n)} s here",
        f"{n} submissions; 3 of 4 have one corpus mistake (the labs' corpus entries), so most of "
        f"their labs are the solutions; an empty store of stored runs at first (filled here); {load}")
    regrade_class(build, tmp, klass, fifth, seconds, batch)


def regrade_class(build, tmp, klass, fifth, full_seconds, batch):
    """The class regraded after a tolerance change, from the runs its full grading stored, and
    the first 20 graded afresh with the same change (no store): the same results.json."""
    sys.path.insert(0, os.path.join(ROOT, "grader", "tests"))
    from rubric_change import changed_config  # noqa: E402
    changed = changed_config(build, tmp, ["tolerance"])
    load_before = os.getloadavg()[0]
    seconds = batch(klass, "class-out", None, changed, "--regrade")
    load = f"load {load_before:.1f} -> {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs"
    batch(fifth, "class-fifth-afresh", {"BUMPLAB_RUN_STORE": "off"}, changed)
    time_field = re.compile(rb'"execution_time": [0-9.e+-]+')
    differ = []
    for sid in sorted(os.listdir(fifth)):
        got = [open(os.path.join(tmp, o, "students", sid, "results.json"), "rb").read()
               for o in ("class-out", "class-fifth-afresh")]
        if time_field.sub(b"", got[0]) != time_field.sub(b"", got[1]):
            differ.append(sid)
    if differ:
        raise SystemExit(f"grading.py: the regrade from stored runs differs from a full grading for {differ}")
    row("regrading the class of 100 after a tolerance change, from stored runs, --jobs 2", seconds, "s", "<= 10",
        f"the full grading of the class above: {fmt(full_seconds)} s",
        f"lab 01's and lab 05's first thresholds loosened (grader/tests/rubric_change.py), grade-batch --regrade "
        f"with the store its full grading filled; results.json byte-identical (but for execution_time) to a "
        f"full grading of the first {len(os.listdir(fifth))} with the change and no store; {load}")


def check_after_edit(build, runs):
    """The self-check after an edit: the student's lab is rebuilt and checked."""
    lab = "01-normalization-cubemap"
    path = os.path.join(ROOT, "labs", lab, "cubemap.cpp")
    subprocess.run([os.path.join(ROOT, "bumplab"), "check", "01"], stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL, env=dict(os.environ, BUMPLAB_BUILD_DIR=build))
    checks = []
    for _ in range(runs):
        os.utime(path)  # an edit, as make and ninja see it
        start = time.monotonic()
        subprocess.run([os.path.join(ROOT, "bumplab"), "check", "01"], stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL, env=dict(os.environ, BUMPLAB_BUILD_DIR=build))
        checks.append(time.monotonic() - start)
    row("./bumplab check 01 after editing labs/01-normalization-cubemap/cubemap.cpp", statistics.median(checks),
        "s", "<= 3", note="rebuild of the lab's targets, then the public tests against the shipped reference")


if __name__ == "__main__":
    sys.exit(main())
