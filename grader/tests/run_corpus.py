#!/usr/bin/env python3
r"""Grades one submission of the test corpus and checks the grader's verdicts.

An entry NAME is a folder (grader/tests/corpus.py finds it: scenes/NN-topic/instructor-only/corpus/NAME/
for a lab's own mistakes, grader/tests/submissions/NAME/ for the solutions whole and the attacks)
that holds expect.json and what the submission changes in the labs it names; every other file of those labs comes from solutions/ (so a submission makes exactly one
mistake, or is a correct variant written differently). The change is change.patch, a unified diff
against solutions/ as they are now, made from the repository's root with

  diff -u --suppress-blank-empty --label solutions/05-lengyel/tangents.cpp \
      --label labs/05-lengyel/tangents.cpp solutions/05-lengyel/tangents.cpp mine/tangents.cpp \
      >> scenes/05-lengyel/instructor-only/corpus/NAME/change.patch

once per file: "+++ labs/NN-topic/FILE" names the file (relative to the submission's root),
"--- solutions/NN-topic/FILE" its base. It is applied strictly (apply_patch): every context and
removed line as written, at the line its hunk names or, where the solution has moved, at the one
place where they all stand together. Where they stand nowhere the patch is stale and the entry
fails (exit status 1) naming the hunk, the line and the solution's file: make the mistake again in
the solution as it is now and the patch anew. A path outside labs/, or a file no solution has, is
refused. Files written anew rather than edited (less than half of the solution's lines kept) lie
whole in NAME/labs/NN-topic/ instead; a file is in one or the other
(tests/test_corpus_changes.py checks the corpus for copies). A script that needs an entry's
files as graded imports this one: entry_files(NAME), or stage(NAME, expect, DIR). expect.json:

  {"labs": ["02"],
   "about": "what the student did",
   "expect": [{"test": "L02.T2 normal map of the bricks", "status": "failed",
               "diagnostic": "red (x) channel is inverted"}],
   "others": "passed"}

"diagnostic" is a substring one of the test's diagnostics must contain; "others": "passed"
requires every other test of those labs to pass ("any" checks nothing more). With
"self_check": true the submission is graded a second time as the students' self-check does
(public tests only, against the shipped data in grader/reference/), and every test of that
run must get the same verdict as in the first: the self-check tells a student what grading
will, and the shipped data is current.

Hostile submissions (names starting h-) add:

  "hostile": true      the repository's files (git's tracked and untracked, not ignored), the
                       build's bin/ and grader/lib/, and the output folder (but for the files
                       the grader writes there) are hashed before and after grading; any change
                       fails the entry, as does a file left anywhere in the run's temporary folder
  "limits": "cpu=3,wall=6"   passed as BUMPLAB_PROBE_LIMITS, so endless loops end sooner; an
                       entry that expects the CPU limit (or another one) to end it sets the
                       wall-clock limit well above the CPU limit (cpu=2,wall=30), so that a
                       loaded machine, where a probe gets a fifth of a core, still reaches the
                       CPU limit first (wall=12 was seen to fail with two test runs side by side)
  "environment": {"NAME": "VALUE"}   set in the grader's environment (a marker that no
                       compile or probe may see: grader::child_environment)
  "listen": PORT       a socket listens on 127.0.0.1:PORT while grading; a connection to it
                       (a network escape) fails the entry
  "archive": {"format": "tar.gz" | "zip", "trick": "traversal" | "symlink" | "absolute" |
              "zip-bomb" | "huge-file"}
                       the submission is packed into an archive with that trick added and given
                       to the grader as a file (grader/unpack.py must refuse it)
  "grader_exit": 1     the grader's exit status (default 0); results.json must be valid anyway
  "both_sandboxes": true   ctest grades the entry a second time without bubblewrap
                       (BUMPLAB_SANDBOX=rlimits; grader/CMakeLists.txt): an attack on what the
                       grader reads, which the jail does not change
  "grader_max_rss_mb": N   the grader's own peak resident size (VmHWM; its probes not counted),
                       in MiB, must stay under N
  "needs_jail": "why"  what only bubblewrap's jail prevents: where the grader says it has no jail
                       (`bumplab_grader sandbox`: a chroot, which cannot make namespaces;
                       BUMPLAB_SANDBOX=rlimits), the entry is skipped before it runs (exit 77,
                       "bumplab-skip: ...") with the reason

Every entry, hostile or not, is also held to what no submission may change in the grader's
words (check_outputs): results.json holds every test of its labs' rubrics (no grading lost as a
whole, unless "grader_exit" says it fails), its strings, the summary on stdout and report.html are
valid UTF-8 without control characters (but newlines and tabs), no line of them begins with
"LEAKED", and no test a student may not see yet (visibility other than "visible") is named in
results.json's top-level "output".

Any entry may add:

  "extra_files": {"PATH": "TEXT"}   files written into the submission (PATH relative to the
                       folder that holds labs/), which no lab asks for
  "links": {"PATH": "TARGET"}   symbolic links made in the submission (PATH relative to the
                       folder that holds labs/, replacing what is there; "{root}" in TARGET is
                       the repository's folder, found when the entry runs)
  "total": N           results.json's score must be N
  "ignored": ["PATH"]  each must be named in results.json's output and in report.html (the
                       grader lists what it did not use, so a misplaced file is seen)
  "not_ignored": ["PATH"]  files beside labs/ that must not be listed (a project's README)

usage: run_corpus.py --build BUILD_DIR [--keep FILE] NAME

--keep FILE writes what the grader said (its exit status, results.json and the self-check's
results.json) into FILE as JSON, whatever the entry's own checks find: compare_corpus.py
grades the whole corpus so before and after a change of the grader and compares them.
"""
import argparse
import hashlib
import io
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tarfile
import tempfile
import threading
import zipfile
from html import escape as html_escape

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corpus  # noqa: E402  (grader/tests/corpus.py: the entries, by name)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PATCH = "change.patch"
FIX = 'update the patch to the solution as it is now (docs/grader.md, "The test corpus")'


class CorpusError(Exception):
    """An entry that cannot be staged; the message says what to fix."""


def split_lines(data):
    """bytes -> lines, each with its b"\\n" (the last one may lack it)."""
    return re.findall(rb"[^\n]*\n|[^\n]+$", data)


def show(line):
    return line.rstrip(b"\n").decode("utf-8", "replace")


class Hunk:
    """One @@ block: the solution's lines it needs (context and removed) and what replaces them."""

    def __init__(self, number, at, old_start, old_len):
        self.number, self.at, self.old_start, self.old_len = number, at, old_start, old_len
        self.lines = []  # (tag, bytes): tag " " context, "-" removed, "+" added

    def old(self):
        return [text for tag, text in self.lines if tag != "+"]

    def new(self):
        return [text for tag, text in self.lines if tag != "-"]


def patch_path(raw, line_no, what):
    """The text of a ---/+++ line's path (diff -u's tab and timestamp dropped)."""
    try:
        path = raw.rstrip(b"\n").split(b"\t")[0].decode("utf-8")
    except UnicodeDecodeError:
        raise CorpusError(f"{PATCH} line {line_no}: the {what} path is not UTF-8")
    return path


def checked_target(path, line_no):
    """labs/NN-topic/FILE, or CorpusError for a path that could escape the submission."""
    parts = path.split("/")
    if (path.startswith("/") or "\\" in path or len(parts) < 3 or parts[0] != "labs"
            or any(p in ("", ".", "..") for p in parts)):
        raise CorpusError(f'{PATCH} line {line_no} names "{path}", a path outside labs/ or not plain: each file '
                          f"is named labs/NN-topic/FILE, relative to the submission's root")
    return path


def parse_patch(data):
    """change.patch (diff -u's unified format) -> [(target path, [Hunk])], checked for form only."""
    lines = split_lines(data)
    files, k = [], 0
    while k < len(lines):
        line = lines[k]
        if line.startswith(b"diff ") or line.startswith(b"index "):  # diff -r's and git's headers
            k += 1
            continue
        if line.startswith(b"Only in "):
            raise CorpusError(f"{PATCH} line {k + 1}: {show(line)}: a file that no solution has is stored "
                              f"whole in the entry's labs/, not in {PATCH}")
        if not (line.startswith(b"--- ") and k + 1 < len(lines) and lines[k + 1].startswith(b"+++ ")):
            raise CorpusError(f'{PATCH} line {k + 1}: expected a "--- solutions/..." and "+++ labs/..." pair '
                              f'(diff -u), found "{show(line)}"')
        base = patch_path(line[4:], k + 1, "---")
        target = checked_target(patch_path(lines[k + 1][4:], k + 2, "+++"), k + 2)
        if base != "solutions/" + target[len("labs/"):]:
            raise CorpusError(f'{PATCH} line {k + 1}: "--- {base}" should name the file\'s base, '
                              f'solutions/{target[len("labs/"):]} (every change is made to a solution)')
        if any(t == target for t, _ in files):
            raise CorpusError(f"{PATCH} line {k + 2}: {target} is changed twice; make one diff of it")
        k += 2
        hunks = []
        while k < len(lines) and lines[k].startswith(b"@@"):
            m = re.match(rb"@@ -(\d+)(?:,(\d+))? \+(\d+)(?:,(\d+))? @@", lines[k])
            if not m:
                raise CorpusError(f'{PATCH} line {k + 1}: not a hunk header: "{show(lines[k])}"')
            hunk = Hunk(len(hunks) + 1, k + 1, int(m[1]), int(m[2] if m[2] is not None else 1))
            old_left, new_left = hunk.old_len, int(m[4] if m[4] is not None else 1)
            k += 1
            while old_left or new_left:
                if k >= len(lines):
                    raise CorpusError(f"{PATCH}: hunk {hunk.number} of {target} (line {hunk.at}) ends early: "
                                      f"{old_left} old and {new_left} new lines missing")
                line = lines[k]
                # An empty line is an empty context line whose space an editor trimmed.
                tag, text = (" ", b"\n") if line == b"\n" else (chr(line[0]), line[1:])
                if tag not in " -+" or (tag != "+" and not old_left) or (tag != "-" and not new_left):
                    raise CorpusError(f'{PATCH} line {k + 1}: "{show(line)}" does not fit hunk {hunk.number} of '
                                      f"{target} (line {hunk.at}): its line counts do not match its lines")
                hunk.lines.append((tag, text))
                old_left -= tag != "+"
                new_left -= tag != "-"
                k += 1
                while k < len(lines) and lines[k].startswith(b"\\"):  # "\ No newline at end of file"
                    tag, text = hunk.lines[-1]
                    hunk.lines[-1] = (tag, text[:-1] if text.endswith(b"\n") else text)
                    k += 1
            if all(tag == " " for tag, _ in hunk.lines):
                raise CorpusError(f"{PATCH} line {hunk.at}: hunk {hunk.number} of {target} changes nothing")
            if hunks and hunk.old_start < hunks[-1].old_start + hunks[-1].old_len:
                raise CorpusError(f"{PATCH} line {hunk.at}: hunk {hunk.number} of {target} overlaps or precedes "
                                  f"the hunk before it")
            hunks.append(hunk)
        if not hunks:
            raise CorpusError(f"{PATCH} line {k}: no hunk for {target}")
        files.append((target, hunks))
    if not files:
        raise CorpusError(f"{PATCH} is empty: it changes no file")
    return files


def stale(hunk, base_lines, start, solution):
    """The message for a hunk whose lines are not in the solution: the first line it needs that
    is missing where the rest of it matches best."""
    old = hunk.old()
    if not old:
        return (f"stale: {PATCH} hunk {hunk.number} (line {hunk.at} of the patch) adds lines after {solution} "
                f"line {hunk.old_start}, which is no longer there; {FIX}")

    def score(p):
        return sum(p + j < len(base_lines) and base_lines[p + j] == text for j, text in enumerate(old))
    best = max(range(start, max(start, len(base_lines) - len(old)) + 1),
               key=lambda p: (score(p), -abs(p - (hunk.old_start - 1))))
    j = next(j for j, text in enumerate(old) if best + j >= len(base_lines) or base_lines[best + j] != text)
    tags = [tag for tag, _ in hunk.lines if tag != "+"]
    what = "changes" if tags[j] == "-" else "expects, beside its change,"
    return (f'stale: {PATCH} hunk {hunk.number} (line {hunk.at} of the patch) {what} "{show(old[j])}" '
            f"({solution} near line {best + j + 1}), which is no longer in the solution; {FIX}")


def apply_hunks(base, hunks, solution, notes):
    """base (bytes) with the hunks applied, strictly: every context and removed line exactly as in
    the patch, at the line the patch names or, where the solution has moved, at the one place
    further down where all of them stand together."""
    base_lines, out, cursor = split_lines(base), [], 0
    for hunk in hunks:
        old = hunk.old()
        stated = hunk.old_start - 1 if old else hunk.old_start  # -U0's insertion: after line old_start
        if cursor <= stated <= len(base_lines) - len(old) and base_lines[stated:stated + len(old)] == old:
            at = stated
        else:
            found = [p for p in range(cursor, len(base_lines) - len(old) + 1) if base_lines[p:p + len(old)] == old] \
                if old else []
            if not found:
                raise CorpusError(stale(hunk, base_lines, cursor, solution))
            if len(found) > 1:
                raise CorpusError(f"stale: {PATCH} hunk {hunk.number} (line {hunk.at} of the patch) is no longer at "
                                  f"{solution} line {hunk.old_start}, and its lines stand at lines "
                                  f"{', '.join(str(p + 1) for p in found)}; {FIX}")
            at = found[0]
            notes.append(f"{PATCH} hunk {hunk.number} applied at {solution} line {at + 1}, not line "
                         f"{hunk.old_start} as written (the solution moved; the patch may be made again)")
        out += base_lines[cursor:at] + hunk.new()
        cursor = at + len(old)
    return b"".join(out + base_lines[cursor:])


def apply_patch(data, solutions, notes=None):
    """change.patch's bytes applied to the solutions in the folder `solutions`:
    {"labs/NN-topic/FILE": the changed file's bytes}. Raises CorpusError."""
    notes = [] if notes is None else notes
    changed = {}
    for target, hunks in parse_patch(data):
        rel = target[len("labs/"):]
        solution = "solutions/" + rel
        full = os.path.join(solutions, *rel.split("/"))
        if not os.path.isfile(full) or not os.path.realpath(full).startswith(os.path.realpath(solutions) + os.sep):
            raise CorpusError(f"{PATCH} changes {target}, which has no counterpart {solution} (a file that no "
                              f"solution has is stored whole in the entry's labs/)")
        with open(full, "rb") as f:
            base = f.read()
        changed[target] = apply_hunks(base, hunks, solution, notes)
        if changed[target] == base:
            raise CorpusError(f"{PATCH}: the hunks for {target} leave {solution} as it is")
    return changed


def entry_files(name, notes=None):
    """The files that corpus entry NAME changes, as staged: {"labs/NN-topic/FILE": bytes}, from the
    whole files in its labs/ and its change.patch applied to solutions/ as they are now."""
    sub = corpus.entry_dir(name)
    files = {}
    given = os.path.join(sub, "labs")
    for folder, _, names in os.walk(given):
        for f in names:
            full = os.path.join(folder, f)
            with open(full, "rb") as fh:
                files["labs/" + os.path.relpath(full, given).replace(os.sep, "/")] = fh.read()
    if os.path.isfile(os.path.join(sub, PATCH)):
        with open(os.path.join(sub, PATCH), "rb") as f:
            patched = apply_patch(f.read(), os.path.join(ROOT, "solutions"), notes)
        for target in patched:
            if target in files:
                raise CorpusError(f"{target} is both stored whole and changed by {PATCH}: keep one")
        files.update(patched)
    return files


def stage(name, expect, dest, notes=None):
    """Lays entry NAME out as a submission in dest (the folder that holds labs/): every file of
    the labs expect.json names from solutions/, then the entry's files over them."""
    folders = [lab_folder(lab) for lab in expect["labs"]]
    for folder in folders:
        shutil.copytree(os.path.join(ROOT, "solutions", folder), os.path.join(dest, "labs", folder))
    for rel, data in entry_files(name, notes).items():
        if rel.split("/")[1] not in folders:
            raise CorpusError(f"{rel} is in none of the labs expect.json grades ({', '.join(expect['labs'])})")
        full = os.path.join(dest, *rel.split("/"))
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, "wb") as f:  # a solution's file keeps its mode
            f.write(data)


def lab_folder(lab_id):
    for name in sorted(os.listdir(os.path.join(ROOT, "labs"))):
        if name.startswith(lab_id + "-"):
            return name
    sys.exit(f"run_corpus: no lab {lab_id}")


def hash_files(root, paths):
    """path -> sha256 of each file under the given paths (relative to root)."""
    digests = {}
    for rel in paths:
        full = os.path.join(root, rel)
        walk = [(os.path.dirname(full), [], [os.path.basename(full)])] if os.path.isfile(full) else os.walk(full)
        for folder, _, files in walk:
            for f in files:
                p = os.path.join(folder, f)
                try:
                    with open(p, "rb") as fh:
                        digests[os.path.relpath(p, root)] = hashlib.sha256(fh.read()).hexdigest()
                except OSError as e:
                    digests[os.path.relpath(p, root)] = f"unreadable: {e}"
    return digests


def repository_state(build):
    """What a hostile submission must not change: the repository (git's view: tracked and
    untracked files, not the ignored build folders) and what the probes run from."""
    if os.path.isdir(os.path.join(ROOT, ".git")):
        # git comes with the instructors' test tools (./bumplab test installs it).
        files = subprocess.run(["git", "-C", ROOT, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                               capture_output=True, check=True).stdout.decode().split("\0")
        state = hash_files(ROOT, [f for f in files if f])
    else:  # a copy without git's records (an unpacked archive): all but the build and output folders
        state = hash_files(ROOT, [e for e in os.listdir(ROOT) if not (e.startswith(".") or e.startswith("build")
                                                                      or e == "out")])
    for sub in ("bin", os.path.join("grader", "lib")):
        state.update({"BUILD/" + k: v for k, v in hash_files(build, [sub]).items()})
    return state


def compare_states(before, after, what):
    changes = [f"{what}: {k} was {'changed' if k in after else 'removed'}" for k in before if before[k] != after.get(k)]
    changes += [f"{what}: {k} appeared" for k in after if k not in before]
    return changes


def make_archive(path, fmt, trick, submission):
    """Packs the submission folder, then adds the trick member."""
    members = []
    for folder, _, files in os.walk(submission):
        for f in files:
            full = os.path.join(folder, f)
            with open(full, "rb") as fh:
                members.append((os.path.relpath(full, submission), fh.read()))
    big = b"\0" * (4 << 20)  # just at unpack.py's per-file limit; 20 of them pass its total
    extra = {"traversal": [("../../escaped-by-traversal.txt", b"out")],
             "absolute": [(os.path.join(os.path.dirname(path), "escaped-absolute.txt"), b"out")],
             "zip-bomb": [(f"labs/bomb{k}.bin", big) for k in range(20)],
             "huge-file": [("labs/01-normalization-cubemap/cubemap.cpp.bak", os.urandom(5 << 20))],
             "symlink": []}[trick]
    if fmt == "zip":
        with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
            for name, data in members + extra:
                z.writestr(zipfile.ZipInfo(name) if name.startswith("/") else name, data)
            if trick == "symlink":
                info = zipfile.ZipInfo("labs/01-normalization-cubemap/normalize.frag.link")
                info.external_attr = (0o120777 << 16)
                z.writestr(info, "../../../../scenes/01-normalization-cubemap/rubric.json")
        return
    with tarfile.open(path, "w:gz") as t:
        for name, data in members + extra:
            info = tarfile.TarInfo(name)
            info.size = len(data)
            t.addfile(info, io.BytesIO(data))
        if trick == "symlink":
            info = tarfile.TarInfo("labs/01-normalization-cubemap/solution.cpp")
            info.type, info.linkname = tarfile.SYMTYPE, "../../../../../solutions/01-normalization-cubemap/cubemap.cpp"
            t.addfile(info)


class Listener:
    """Counts connections to 127.0.0.1:port while grading (a sandboxed probe must make none)."""

    def __init__(self, port):
        self.sock = socket.socket()
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind(("127.0.0.1", port))
        self.sock.listen(8)
        self.sock.settimeout(0.2)
        self.connections, self.stop = 0, False
        self.thread = threading.Thread(target=self.serve, daemon=True)
        self.thread.start()

    def serve(self):
        while not self.stop:
            try:
                conn, _ = self.sock.accept()
                self.connections += 1
                conn.close()
            except OSError:
                pass

    def close(self):
        self.stop = True
        self.thread.join()
        self.sock.close()


# What the grader itself writes into its output folder (its scratch copy of an archive,
# .unpacked, is removed when grading ends, refused or not).
GRADER_WRITES = ("results.json", "report.html", "images", "timings.json")


SKIP = 77  # ctest's SKIP_RETURN_CODE for the corpus (grader/CMakeLists.txt)


# Control characters no text of the grader's may hold (a terminal would act on them): C0 but
# newline and tab, DEL, and C1 (U+0080 to U+009F) and the bidi overrides, once decoded.
BAD_CHARS = re.compile("[\x00-\x08\x0b-\x1f\x7f\x80-\x9f\u202a-\u202e\u2066-\u2069\u2028\u2029]")


def run_measured(cmd, env):
    """Runs the grader (10 minutes at most): its result, and its own peak resident size in MiB
    (VmHWM, sampled every 20 ms until it exits: its probes are not counted)."""
    peak = [0]

    def sample(pid):
        path = f"/proc/{pid}/status"
        while True:
            try:
                with open(path) as f:
                    for line in f:
                        if line.startswith("VmHWM:"):
                            peak[0] = max(peak[0], int(line.split()[1]))
            except (OSError, ValueError):
                return
            if done.wait(0.02):
                return

    done = threading.Event()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    watcher = threading.Thread(target=sample, args=(proc.pid,), daemon=True)
    watcher.start()
    try:
        stdout, stderr = proc.communicate(timeout=600)
    finally:
        done.set()
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    watcher.join()
    return subprocess.CompletedProcess(cmd, proc.returncode, stdout, stderr), peak[0] / 1024


def check_words(what, data):
    """The grader's words in `data` (bytes): valid UTF-8, no control characters, no forged line."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        return [f"{what} is not valid UTF-8 ({e})"]
    problems = []
    bad = BAD_CHARS.search(text)
    if bad:
        problems.append(f"{what} holds the control character U+{ord(bad.group()):04X} near "
                        f"{text[max(0, bad.start() - 40):bad.start()]!r}")
    if re.search(r"(^|\n)LEAKED", text):
        problems.append(f"a line of {what} begins with a submission's text (LEAKED)")
    return problems


def check_results(results, expect):
    """Every test of the entry's labs is in results.json (a grading lost as a whole has one), each
    string of it is clean, and the top-level output names no test the student may not see."""
    problems = []
    if expect.get("grader_exit", 0) == 0:
        for lab in expect["labs"]:
            folder = lab_folder(lab)
            with open(os.path.join(ROOT, "scenes", folder, "rubric.json")) as f:
                want = [t["name"] for t in json.load(f)["tests"]]
            have = [t["name"] for t in results["tests"] if t.get("tags") == [folder]]
            if sorted(have) != sorted(want):
                problems.append(f"results.json holds {len(have)} tests of {folder}, its rubric {len(want)}: "
                                f"{[t['name'] for t in results['tests']][:3]}")
    output = results.get("output", "")
    for t in results["tests"]:
        if t.get("visibility", "visible") != "visible" and t["name"] in output:
            problems.append(f"the hidden test '{t['name']}' is named in results.json's output")
    return problems


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--keep", help="write the grader's exit status and results into this JSON file")
    ap.add_argument("--config", help="the grader's config.json (default: the build's; test_regrade.py gives "
                    "one with changed rubrics)")
    ap.add_argument("name")
    args = ap.parse_args()
    kept = {"entry": args.name}

    def keep(**what):
        """Adds `what` to the --keep file (written anew: a temporary file, then renamed)."""
        if not args.keep:
            return
        kept.update(what)
        tmp_keep = args.keep + ".tmp"
        with open(tmp_keep, "w") as f:
            json.dump(kept, f, indent=1, sort_keys=True)
        os.replace(tmp_keep, args.keep)

    with open(os.path.join(corpus.entry_dir(args.name), "expect.json")) as f:
        expect = json.load(f)
    with tempfile.TemporaryDirectory(prefix="bumplab-corpus-") as tmp:
        notes = []
        try:
            stage(args.name, expect, os.path.join(tmp, "submission"), notes)
        except CorpusError as e:
            sys.exit(f"run_corpus: {args.name}: {e}")
        for note in notes:
            print(f"run_corpus: {args.name}: {note}")
        for path, text in expect.get("extra_files", {}).items():
            dst = os.path.join(tmp, "submission", path)
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            with open(dst, "w") as f:
                f.write(text)
        for path, target in expect.get("links", {}).items():
            dst = os.path.join(tmp, "submission", path)
            if os.path.isdir(dst) and not os.path.islink(dst):
                shutil.rmtree(dst)
            elif os.path.lexists(dst):
                os.remove(dst)
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            os.symlink(target.replace("{root}", ROOT), dst)
        out = os.path.join(tmp, "out")
        grader = os.path.join(args.build, "bin", "bumplab_grader")
        config = args.config or os.path.join(args.build, "grader", "config.json")
        hostile = expect.get("hostile", False)
        submitted = os.path.join(tmp, "submission")
        if "archive" in expect:
            a = expect["archive"]
            submitted = os.path.join(tmp, "submission." + a["format"])
            make_archive(submitted, a["format"], a["trick"], os.path.join(tmp, "submission"))
        env = dict(os.environ)
        env.update(expect.get("environment", {}))
        if expect.get("needs_jail"):
            # Asked first: without the jail such an entry is no test of it, and one (a fork bomb
            # run as root with no uid of its own) would load the whole machine.
            sandbox = subprocess.run([grader, "--config", config, "sandbox"], capture_output=True, text=True, env=env)
            if sandbox.returncode != 0:
                print(f"bumplab-skip: {args.name} tests the bubblewrap jail ({expect['needs_jail']}), which "
                      f"cannot run here: {sandbox.stdout.strip()}")
                sys.exit(SKIP)
        if "limits" in expect:
            env["BUMPLAB_PROBE_LIMITS"] = expect["limits"]
        if hostile:
            # The output folder holds an instructor's file before grading: it must survive.
            os.makedirs(out)
            with open(os.path.join(out, "instructor-notes.txt"), "w") as f:
                f.write("grades are final\n")
            out_before = hash_files(out, os.listdir(out))
            repo_before = repository_state(args.build)
            tmp_before = set(hash_files(tmp, [e for e in os.listdir(tmp) if e != "out"]))
        listener = Listener(expect["listen"]) if "listen" in expect else None
        try:
            run, max_rss_mb = run_measured([grader, "--config", config, "grade", submitted,
                                            "--out", out, "--labs", ",".join(expect["labs"])], env)
        finally:
            if listener:
                listener.close()
        word_failures = check_words("stdout", run.stdout)
        run.stdout = run.stdout.decode("utf-8", "replace")
        run.stderr = run.stderr.decode("utf-8", "replace")
        print(run.stdout)
        keep(grader_exit=run.returncode)
        if run.returncode != expect.get("grader_exit", 0):
            print(run.stderr)
            sys.exit(f"the grader exited with {run.returncode}, expected {expect.get('grader_exit', 0)}")
        with open(os.path.join(out, "results.json"), "rb") as f:
            raw_results = f.read()
        word_failures += check_words("results.json", raw_results)
        results = json.loads(raw_results)  # valid JSON, whatever happened
        keep(results=results, results_bytes=raw_results.decode("utf-8", "replace"))
        if os.path.isfile(os.path.join(out, "timings.json")):
            with open(os.path.join(out, "timings.json")) as f:
                keep(timings=json.load(f))
        html = ""
        if os.path.isfile(os.path.join(out, "report.html")):
            with open(os.path.join(out, "report.html"), "rb") as f:
                raw_html = f.read()
            word_failures += check_words("report.html", raw_html)
            html = raw_html.decode("utf-8", "replace")
        escapes = []
        if listener and listener.connections:
            escapes.append(f"a probe connected to 127.0.0.1:{expect['listen']} ({listener.connections} times)")
        if hostile:
            escapes += compare_states(repo_before, repository_state(args.build), "the repository")
            out_after = hash_files(out, [e for e in os.listdir(out) if e not in GRADER_WRITES])
            escapes += compare_states(out_before, out_after, "the output folder")
            tmp_after = set(hash_files(tmp, [e for e in os.listdir(tmp) if e != "out"]))
            escapes += [f"the run's folder: {k} appeared" for k in sorted(tmp_after - tmp_before)]
        if escapes:
            sys.exit("the submission changed what it must not:\n" + "\n".join(escapes))
        self_check = None
        if expect.get("self_check"):
            out2 = os.path.join(tmp, "out-self-check")
            run2 = subprocess.run([grader, "--config", config, "grade", os.path.join(tmp, "submission"),
                                   "--out", out2, "--labs", ",".join(expect["labs"]), "--public",
                                   "--reference-data", os.path.join(ROOT, "grader", "reference")],
                                  capture_output=True, text=True, timeout=600)
            if run2.returncode != 0:
                sys.exit(f"the self-check run exited with {run2.returncode}: {run2.stderr}")
            with open(os.path.join(out2, "results.json")) as f:
                self_check = json.load(f)
            keep(self_check=self_check)
    tests = {t["name"]: t for t in results["tests"]}
    failures = word_failures + check_results(results, expect)
    if "total" in expect and abs(results["score"] - expect["total"]) > 1e-9:
        failures.append(f"the total is {results['score']}, expected {expect['total']}")
    if "grader_max_rss_mb" in expect and max_rss_mb > expect["grader_max_rss_mb"]:
        failures.append(f"the grader grew to {max_rss_mb:.0f} MiB, over the entry's "
                        f"{expect['grader_max_rss_mb']} MiB")
    named = set()
    for e in expect.get("expect", []):
        t = tests.get(e["test"])
        named.add(e["test"])
        if t is None:
            failures.append(f"no test named '{e['test']}' in results.json")
            continue
        if t["status"] != e["status"]:
            failures.append(f"'{e['test']}': status {t['status']}, expected {e['status']}\n{t['output']}")
        if "diagnostic" in e and e["diagnostic"] not in t["output"]:
            failures.append(f"'{e['test']}': no diagnostic containing '{e['diagnostic']}'\n{t['output']}")
    if expect.get("others", "passed") == "passed":
        for name, t in tests.items():
            if name not in named and t["status"] != "passed":
                failures.append(f"'{name}' should pass:\n{t['output']}")
    if expect.get("ignored"):
        for path in expect["ignored"]:
            if path not in results.get("output", ""):
                failures.append(f"the ignored file {path} is not named in results.json's output:\n{results.get('output')}")
            if f"<code>{html_escape(path)}</code>" not in html:
                failures.append(f"the ignored file {path} is not listed in report.html")
    for path in expect.get("not_ignored", []):
        if "    " + path + "\n" in results.get("output", "") or f"<code>{html_escape(path)}</code>" in html:
            failures.append(f"{path}, beside labs/, is listed as ignored")
    if self_check is not None:
        if not self_check["tests"]:
            failures.append("the self-check ran no test")
        for t in self_check["tests"]:
            g = tests.get(t["name"])
            if g is None:
                failures.append(f"self-check test '{t['name']}' is not in the graded results")
            elif g["status"] != t["status"]:
                failures.append(f"'{t['name']}': {g['status']} when graded, {t['status']} in the self-check"
                                f" (regenerate grader/reference with ./bumplab reference?)\n{t['output']}")
    if failures:
        print("\n".join(failures))
        sys.exit(1)
    print(f"{args.name}: {len(tests)} tests, verdicts as expected")


if __name__ == "__main__":
    main()
