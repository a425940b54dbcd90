#!/usr/bin/env python3
r"""Mutation testing of the grader: ./bumplab mutants [LAB] [--jobs N] [--sample] [--out FILE]

Makes mutants of solutions/NN-topic/ (tools/mutants/operators.py, documented in README.md),
grades each as a submission of its lab alone (the lab's solution files with the one change,
build/bin/bumplab_grader grade ... --labs NN --jobs 1, N gradings side by side) and classifies
it: killed (points lost), survived (full marks), equivalent (its lab's scenes/NN-topic/instructor-only/mutants.json, a
reviewed list), not compiling (a compile error verdict), other (crashed, timed out, grader error).
The report (docs/mutation.md for the whole campaign) is written atomically.

--sample grades the fixed sample (mutants whose stable hash is 0 mod SAMPLE_EVERY) and exits 1
when one that is not listed as equivalent survives: the ctest "grader mutants: the fixed sample
is killed" (grader/CMakeLists.txt).

--list prints the mutants (id, task, operator, mutated line) without grading.
"""
import argparse
import concurrent.futures
import datetime
import difflib
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import operators  # noqa: E402

SAMPLE_EVERY = 32      # about 30 of the campaign's mutants (README.md, "The sample")
BIG_KILL = 0.05        # a kill "weighs the mistake" when it loses at least 5% of its lab
# A mutant is graded once: nothing of it is stored for a regrade (docs/grader.md, "Stored
# runs"), which would fill the build's store with a thousand gradings that no one regrades.
NO_STORE = dict(os.environ, BUMPLAB_RUN_STORE="off")
GRADE_TIMEOUT = 600    # seconds for one grading (the probes have their own limits inside)
SOURCES = (".cpp", ".frag", ".vert")
TASK_ID = re.compile(r"L(\d\d)\.T(\d+)")


def rel(path):
    return os.path.relpath(path, ROOT).replace(os.sep, "/")


def lab_folders():
    labs = sorted(d for d in os.listdir(os.path.join(ROOT, "solutions")) if re.match(r"\d\d-", d))
    return [d for d in labs if os.path.isdir(os.path.join(ROOT, "labs", d))]


def resolve_lab(want):
    folders = lab_folders()
    for d in folders:
        if want in (d, d[:2]) or (want.isdigit() and int(want) == int(d[:2])):
            return d
    found = [d for d in folders if want in d[3:]]
    if len(found) == 1:
        return found[0]
    sys.exit(f"mutants: no single lab '{want}'; the labs are {' '.join(folders)}")


# ------------------------------------------------------------------ tasks and quantities

def function_at(funcs, line):
    """The innermost named function whose body holds the line, or None."""
    best = None
    for name, first, last in funcs:
        if first <= line <= last and (best is None or first >= best[1]):
            best = (name, first, last)
    return best[0] if best else None


def marker_tasks(folder):
    """{(file, function): {task IDs}} from the TODO(LNN.Tk) markers of labs/FOLDER: a marker
    inside a function is that function's; one above a function (a comment at the top level) is
    the next function's."""
    out = {}
    for f in sorted(os.listdir(os.path.join(ROOT, "labs", folder))):
        if not f.endswith(SOURCES):
            continue
        with open(os.path.join(ROOT, "labs", folder, f)) as fh:
            text = fh.read()
        funcs = operators.functions_of(text)
        for n, line in enumerate(text.split("\n"), 1):
            for m in re.finditer(r"TODO\((L\d\d\.T\d+)\)", line):
                name = function_at(funcs, n)
                if name is None:
                    after = [fn for fn in funcs if fn[1] > n]
                    name = min(after, key=lambda fn: fn[1])[0] if after else None
                if name:
                    out.setdefault((f, name), set()).add(m.group(1))
    return out


def handout_tasks(folder):
    """{(file or None, function or None): {task IDs}} from the handout's task table
    (docs/labs/NN-topic.md: | L05.T5 | `triangle_tangents`, `vertex_tangent` | ...)."""
    out = {}
    path = os.path.join(ROOT, "docs", "labs", folder + ".md")
    if not os.path.isfile(path):
        return out
    with open(path) as fh:
        for line in fh:
            m = re.match(r"\|\s*(L\d\d\.T\d+)\s*\|([^|]*)\|", line)
            if not m:
                continue
            names = re.findall(r"`([^`]+)`", m.group(2))
            files = [n for n in names if n.endswith(SOURCES)]
            funcs = [n for n in names if not n.endswith(SOURCES)]
            for fn in funcs or [None]:
                for f in files or [None]:
                    out.setdefault((f, fn), set()).add(m.group(1))
    return out


class TaskMap:
    """Which task a line of a solution belongs to, and what quantity it computes."""

    def __init__(self, folder, quantities):
        self.folder = folder
        self.markers = marker_tasks(folder)
        self.handout = handout_tasks(folder)
        self.rules = quantities.get(folder[:2], [])
        self.files = {}

    def function_tasks(self, f, name):
        tasks = set(self.markers.get((f, name), set()))
        for (hf, hfn), ids in self.handout.items():
            if hfn == name and hf in (None, f):
                tasks |= ids
            if hfn is None and hf == f and name == "main":
                tasks |= ids
        return tasks

    def source(self, f):
        if f not in self.files:
            with open(os.path.join(ROOT, "solutions", self.folder, f)) as fh:
                text = fh.read()
            self.files[f] = (text, operators.functions_of(text))
        return self.files[f]

    def callers_tasks(self, f, name):
        """A helper or constant no task names (lab 05's finite, lab 06's kPi): the tasks of the
        functions of its file that use it."""
        text, funcs = self.source(f)
        lines = text.split("\n")
        tasks = set()
        for fn, first, last in funcs:
            if fn == name:
                continue
            if any(re.search(r"\b%s\b" % re.escape(name), lines[k - 1]) for k in range(first, last + 1)):
                tasks |= self.function_tasks(f, fn)
        return tasks

    def locate(self, f, line, original):
        """(function, [tasks of the function], task of the line, quantity, words)."""
        text, funcs = self.source(f)
        name = function_at(funcs, line)
        glob = False
        if name is None:
            glob = True
            m = re.search(r"\b(?:constexpr|const)\b[^=]*\b(\w+)\s*=", original)
            name = m.group(1) if m else None
        tasks = self.function_tasks(f, name) if not glob else set()
        if not tasks and name:
            tasks = self.callers_tasks(f, name)
        for r in self.rules:
            if r.get("global") and not glob:
                continue
            if "function" in r and r["function"] != name:
                continue
            if "file" in r and r["file"] != f:
                continue
            if "line" in r and not re.search(r["line"], original):
                continue
            task = r["task"]
            if task == "unknown" and tasks:
                task = "/".join(sorted(tasks))
            return name or "(file scope)", sorted(tasks), task, r["quantity"], r["words"]
        task = "/".join(sorted(tasks)) if tasks else "unknown"
        return name or "(file scope)", sorted(tasks), task, name or "unknown", [name] if name else []


def words_found(words, text):
    """The words (README.md, "Naming") that the text holds, case-insensitively, each where it
    starts a word of the text (a word given as a regex, \\b..., is used as it is)."""
    hits = []
    for w in words:
        pattern = w if w.startswith("\\b") else r"(?<![A-Za-z0-9])" + re.escape(w)
        if re.search(pattern, text, re.IGNORECASE):
            hits.append(w)
    return hits


# ------------------------------------------------------------------ the mutants

def stable_hash(key):
    return int(hashlib.sha256(key.encode("utf-8")).hexdigest()[:12], 16)


def all_mutants(folders, quantities):
    out = []
    for folder in folders:
        tasks = TaskMap(folder, quantities)
        for f in sorted(os.listdir(os.path.join(ROOT, "solutions", folder))):
            if not f.endswith(SOURCES):
                continue
            with open(os.path.join(ROOT, "solutions", folder, f)) as fh:
                text = fh.read()
            for m in operators.mutants_of_file(text):
                fn, ftasks, task, quantity, words = tasks.locate(f, m.line, m.original)
                ident = f"{folder[:2]}/{f}:{m.line}:{m.operator}:{m.index}"
                key = f"{folder[:2]}/{f}|{m.operator}|{m.original.strip()}|{m.mutated.strip()}"
                out.append({
                    "id": ident, "key": key, "hash": stable_hash(key), "lab": folder[:2], "folder": folder,
                    "file": f, "line": m.line, "operator": m.operator, "index": m.index, "function": fn,
                    "function_tasks": ftasks, "task": task, "quantity": quantity, "words": words,
                    "original": m.original, "mutated": m.mutated, "_mutant": m, "_text": text})
    return out


LAB_DATA = os.path.join("instructor-only", "mutants.json")  # in each lab's scenes/NN-topic/


def load_lab_data(folders):
    """({lab number: quantity rules}, [reviewed equivalent mutants]) from each lab's own
    scenes/NN-topic/instructor-only/mutants.json; a lab without one has neither. An equivalent
    mutant's id names its lab by the folder the file is in (a lab made by ./bumplab new-lab
    keeps its model's ids)."""
    quantities, equivalent = {}, []
    for folder in folders:
        path = os.path.join(ROOT, "scenes", folder, LAB_DATA)
        if not os.path.isfile(path):
            continue
        with open(path) as f:
            data = json.load(f)
        quantities[folder[:2]] = data.get("quantities", [])
        for e in data.get("equivalent", []):
            equivalent.append(dict(e, id=folder[:2] + e["id"][2:], source=os.path.join("scenes", folder, LAB_DATA)))
    return quantities, equivalent


def match_equivalent(mutants, entries):
    """Marks each mutant an entry names (by lab/file, operator, original and mutated line; the
    line number and index of its id are only a hint) and returns the stale entries."""
    by_key = {}
    for m in mutants:
        by_key.setdefault((m["lab"] + "/" + m["file"], m["operator"], m["original"].strip(), m["mutated"].strip()),
                          []).append(m)
    stale = []
    for e in entries:
        lab_file, line, op, _ = e["id"].rsplit(":", 3)
        hits = by_key.get((lab_file, op, e["original"].strip(), e["mutated"].strip()), [])
        if not hits:
            stale.append(e)
            continue
        best = min(hits, key=lambda m: abs(m["line"] - int(line)))
        best["equivalent"] = e["reason"]
    return stale


# ------------------------------------------------------------------ grading

def grade(m, build, tmp_root):
    """Stages the mutant's lab and grades it: the mutant's record with its verdict added."""
    work = tempfile.mkdtemp(prefix="mutant-", dir=tmp_root)
    try:
        lab_dir = os.path.join(work, "submission", "labs", m["folder"])
        shutil.copytree(os.path.join(ROOT, "solutions", m["folder"]), lab_dir)
        with open(os.path.join(lab_dir, m["file"]), "w") as f:
            f.write(operators.apply(m["_text"], m["_mutant"]))
        out = os.path.join(work, "out")
        cmd = [os.path.join(build, "bin", "bumplab_grader"), "--config", os.path.join(build, "grader", "config.json"),
               "grade", os.path.join(work, "submission"), "--out", out, "--labs", m["lab"], "--jobs", "1"]
        start = time.monotonic()
        for attempt in range(3):
            shutil.rmtree(out, ignore_errors=True)
            try:
                run = subprocess.run(cmd, capture_output=True, timeout=GRADE_TIMEOUT, env=NO_STORE)
                code = run.returncode
            except subprocess.TimeoutExpired:
                code = None
            except OSError as e:  # the grader's binary relinked by another build just now
                run, code = subprocess.CompletedProcess(cmd, 126, b"", str(e).encode()), 126
            # 2: a usage or rubric error, 126/127: no binary: the grader itself, not the mutant.
            # Another build may be replacing it: wait and try again, then give up on the campaign.
            if code not in (2, 126, 127) and (code is None or os.path.isfile(os.path.join(out, "results.json"))):
                break
            time.sleep(10)
        else:
            raise GraderBroken(f"the grader exited {code} three times: "
                               f"{run.stderr.decode('utf-8', 'replace').strip()[-600:]}")
        seconds = time.monotonic() - start
        verdict = {"seconds": round(seconds, 2)}
        results_path = os.path.join(out, "results.json")
        if code is None:
            verdict.update(status="other", detail=f"the grading ran past {GRADE_TIMEOUT} s")
            return verdict
        if not os.path.isfile(results_path):
            verdict.update(status="other", detail=f"the grader exited {code} without results.json: "
                                                  f"{run.stderr.decode('utf-8', 'replace')[-300:]}")
            return verdict
        with open(results_path) as f:
            results = json.load(f)
        verdict.update(classify(m, results, code))
        return verdict
    finally:
        shutil.rmtree(work, ignore_errors=True)


class GraderBroken(Exception):
    """The grader cannot grade at all (a usage or rubric error, no binary): no mutant's fault."""


OTHER_STATUSES = ("crashed", "timed out", "out of memory", "output too large", "grader error")


def classify(m, results, code):
    tests = [t for t in results["tests"] if t.get("tags") == [m["folder"]]]
    total = sum(t["max_score"] for t in tests)
    score = sum(t["score"] for t in tests)
    failing = [t for t in tests if t["score"] < t["max_score"] or t["status"] != "passed"]
    out = {"score": score, "total": total, "lost": round(total - score, 4),
           "failing": [{"name": t["name"], "status": t["status"], "score": t["score"], "max_score": t["max_score"],
                        "output": t.get("output", "")} for t in failing]}
    out.update(verdict_class(out["failing"], code))
    return out


def verdict_of(test):
    """The grader's verdict of a test (Gradescope's status is only passed or failed): the first
    line of its output, "compile error", "crashed (SIGSEGV)", "timed out (CPU)", "failed"..."""
    return test.get("output", "").split("\n", 1)[0].strip() or test["status"]


def verdict_class(failing, code=0):
    statuses = sorted({verdict_of(t) for t in failing})
    out = {}
    if any(s.startswith(("compile error", "link error")) for s in statuses):
        out["status"] = "not compiling"
    elif any(s.startswith(OTHER_STATUSES) for s in statuses) or (code != 0 and not failing):
        out["status"] = "other"
        out["detail"] = ", ".join(statuses) + (f" (grader exit {code})" if code else "")
    elif failing:
        out["status"] = "killed"  # points lost, or a failed test worth 0 points
    else:
        out["status"] = "survived"
    return out


MEASUREMENT = re.compile(r"^\s*(passed|failed|[\d.]+% of |rendered by:)")


WRONG = re.compile(r"^\s*wrong: ")


def diagnostic_text(output):
    """A test's output without what every verdict of its metric says: the status word, the
    measurement ("72.9% of 9216 values within 1e-4 ...") and the renderers' line."""
    return "\n".join(line for line in output.split("\n") if not MEASUREMENT.match(line))


LIKELY = re.compile(r"^\s*likely mistake: ")


QUOTED_TEST = re.compile(r'"L\d\d\.T\d+ [^"]*"')


def cause_text(output):
    """The lines of a test's output that claim a cause: its likely mistakes. Not the "wrong:"
    line (the rubric's quantity, the same whatever the mistake) nor "where they differ:" (a
    place in the reference's picture, not a cause). A test's name quoted in a line ('it needs
    the output 'mesh' of "L04.T4 the mesh's positions ..."') points at that test; its words
    are no cause, so they are left out."""
    return "\n".join(QUOTED_TEST.sub('"a test"', line) for line in output.split("\n") if LIKELY.match(line))


def naming(m, verdict, other_words):
    """Whether the failing texts name the mutant's quantity, and its cause (README.md, "Naming")."""
    texts = [diagnostic_text(t["output"]) for t in verdict["failing"]]
    causes = [cause_text(t["output"]) for t in verdict["failing"]]
    own = sorted({w for t in texts for w in words_found(m["words"], t)})
    own_cause = sorted({w for t in causes for w in words_found(m["words"], t)})
    others = {}
    for task, words in other_words.items():
        if task in m["task"].split("/"):
            continue
        hit = sorted({w for t in causes for w in words_found(words, t)})
        if hit:
            others[task] = hit
    ids = [x for x in m["task"].split("/") if TASK_ID.fullmatch(x)]
    located = any(t["name"].startswith(tuple(ids)) for t in verdict["failing"]) if ids else False
    return {"named": bool(own), "named_words": own, "cause_named": bool(own_cause), "cause_words": own_cause,
            "other_task_words": others, "task_located": located}


def distinctive_words(quantities, lab):
    """{task: [words]} of each task of the lab, without the words that two tasks share (those name
    no one task). Shared also means found in another task's word: lab 03's L03.T4 has "eye" and
    its L03.T3 "eye vector", so a text saying "eye vector" holds both, and "eye" names neither."""
    per_task = {}
    for r in quantities.get(lab, []):
        for task in r["task"].split("/"):  # a line of two tasks' (lab 05's return vec4(T, w)): words of each
            if task != "unknown":
                per_task.setdefault(task, set()).update(w.lower() for w in r["words"])
    out = {}
    for task, words in per_task.items():
        others = set().union(*(v for t, v in per_task.items() if t != task)) if len(per_task) > 1 else set()
        out[task] = sorted(w for w in words if w not in others and not any(words_found([w], o) for o in others))
    return out


# ------------------------------------------------------------------ the report

CLASSES = ["killed", "survived", "equivalent", "not compiling", "other"]


def pct(a, b):
    return "n/a" if b == 0 else f"{100.0 * a / b:.0f}% ({a} of {b})"


def unified(m):
    with open(os.path.join(ROOT, "solutions", m["folder"], m["file"])) as f:
        before = f.read()
    after = operators.apply(before, m["_mutant"])
    path = f"solutions/{m['folder']}/{m['file']}"
    return "".join(difflib.unified_diff(before.splitlines(True), after.splitlines(True), path, path + " (mutant)", n=3))


def mutant_title(m):
    return (f"`{m['id']}` {m['operator']} in `{m['function']}` ({m['task']}, {m['quantity']})")


def report(mutants, args, seconds, stale, command):
    lines = []
    add = lines.append
    today = datetime.date.today().isoformat()
    add("# Mutation testing of the grader")
    add("")
    add(f"Generated by `{command}` on {today}; do not edit by hand, run it again (tools/mutants/README.md "
        "describes the operators, the classes and what \"names\" means). The campaign took "
        f"{seconds / 60:.1f} minutes of wall-clock time ({len(mutants)} mutants, {args.jobs} gradings side by side).")
    add("")
    add("Each mutant is one change to one line of `solutions/` (C++ or GLSL), graded as a submission of its lab "
        "alone. **killed**: it lost points (or failed a 0-point test); **survived**: full marks; **equivalent**: "
        "listed in its lab's `scenes/NN-topic/instructor-only/mutants.json` with the reason no input can tell it from the solution (not "
        "counted as a survivor); **not compiling**: a compile error verdict (C++ or GLSL); **other**: crashed, "
        "timed out or a grader error. \"Named\": a failing test's output holds a word of the mutated quantity "
        "(`quantities` in the lab's `scenes/NN-topic/instructor-only/mutants.json`), its \"wrong:\" line (the rubric's quantity) and \"where they differ\" "
        "included; \"the cause named\": a \"likely mistake\" line of it does (the lines that claim a cause, and "
        "vary with the mistake); \"located\": a failing test's name starts with the mutated function's task ID; "
        "\"other task's words\": a \"likely mistake\" line holds a word that only another task's quantity has.")
    add("")
    folders = sorted({m["folder"] for m in mutants})
    add("## Summary per lab")
    add("")
    add("| lab | mutants | killed | survived | equivalent | not compiling | other | killed of non-equivalent | point-losing kills losing >= 5% (0-point kills) | kills named | kills with the cause named | kills located | kills with another task's words |")
    add("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for folder in folders + ["all"]:
        ms = [m for m in mutants if folder in ("all", m["folder"])]
        c = {k: sum(1 for m in ms if m["class"] == k) for k in CLASSES}
        kills = [m for m in ms if m["class"] == "killed"]
        # Of the kills that lose points (a kill by 0-point tests only, which check given code or
        # what the stubs already pass, loses none: counted apart).
        losing = [m for m in kills if m["lost"] > 0]
        big = sum(1 for m in losing if m["lost"] >= BIG_KILL * m["total"] - 1e-9)
        named = sum(1 for m in kills if m["naming"]["named"])
        caused = sum(1 for m in kills if m["naming"].get("cause_named"))
        located = sum(1 for m in kills if m["naming"]["task_located"])
        wrong = sum(1 for m in kills if m["naming"]["other_task_words"])
        add(f"| {folder} | {len(ms)} | {c['killed']} | {c['survived']} | {c['equivalent']} | {c['not compiling']} | "
            f"{c['other']} | {pct(c['killed'] + c['other'], c['killed'] + c['other'] + c['survived'])} | "
            f"{pct(big, len(losing))} ({len(kills) - len(losing)}) | {pct(named, len(kills))} | {pct(caused, len(kills))} | {pct(located, len(kills))} | "
            f"{pct(wrong, len(kills))} |")
    add("")
    add("\"Killed of non-equivalent\" counts the crashed and timed-out mutants (other) as killed: the grader failed "
        "them too; the mutants that do not compile are left out of it (the compiler caught them).")
    add("")
    add("## Per lab and operator")
    for folder in folders:
        ms = [m for m in mutants if m["folder"] == folder]
        add("")
        add(f"### {folder}")
        add("")
        add("| operator | killed | survived | equivalent | not compiling | other |")
        add("|---|---|---|---|---|---|")
        for op in operators.OPERATORS:
            mo = [m for m in ms if m["operator"] == op]
            if not mo:
                continue
            add(f"| {op} | " + " | ".join(str(sum(1 for m in mo if m["class"] == k)) for k in CLASSES) + " |")
    survivors = [m for m in mutants if m["class"] == "survived"]
    add("")
    add(f"## Survivors ({len(survivors)})")
    add("")
    add("Each needs a test input that kills it, or an entry in its lab's `scenes/NN-topic/instructor-only/mutants.json` with the reason "
        "no input can.")
    for m in survivors:
        add("")
        add(f"### {mutant_title(m)}")
        add("")
        add("```diff")
        add(unified(m).rstrip("\n"))
        add("```")
    small = [m for m in mutants if m["class"] == "killed" and m["lost"] < BIG_KILL * m["total"] - 1e-9]
    # (those losing 0 points are killed by 0-point tests only: listed too, marked by "lost 0")
    add("")
    add(f"## Kills losing under 5% of their lab ({len(small)})")
    add("")
    add("| mutant | task | lost | of | failing tests | mutated line |")
    add("|---|---|---|---|---|---|")
    for m in small:
        tests = "; ".join(f"{t['name']} ({t['score']:g}/{t['max_score']:g})" for t in m["failing"])
        add(f"| `{m['id']}` | {m['task']} | {m['lost']:g} | {m['total']:g} | {md_cell(tests)} | "
            f"`{md_cell(m['mutated'].strip() or '(line deleted)')}` |")
    wrong = [m for m in mutants if m["class"] == "killed" and m["naming"]["other_task_words"]]
    add("")
    add(f"## Kills whose text has another task's words ({len(wrong)})")
    add("")
    add("A word here is one that only the other task's quantity has (the lab's mutants.json); the text may still name "
        "the right quantity too (\"named\").")
    add("")
    add("| mutant | task | named | other task: words | mutated line |")
    add("|---|---|---|---|---|")
    for m in wrong:
        o = "; ".join(f"{t}: {', '.join(w)}" for t, w in sorted(m["naming"]["other_task_words"].items()))
        add(f"| `{m['id']}` | {m['task']} | {'yes' if m['naming']['named'] else 'no'} | {md_cell(o)} | "
            f"`{md_cell(m['mutated'].strip() or '(line deleted)')}` |")
    others = [m for m in mutants if m["class"] == "other"]
    add("")
    add(f"## Other verdicts ({len(others)})")
    add("")
    for m in others:
        add(f"- `{m['id']}` ({m['task']}): {md_cell(m.get('detail', ''))}")
    eq = [m for m in mutants if m["class"] == "equivalent"]
    add("")
    add(f"## Equivalent mutants ({len(eq)}, reviewed: each lab's instructor-only/mutants.json)")
    add("")
    for m in eq:
        add(f"- `{m['id']}` `{md_cell(m['mutated'].strip() or '(line deleted)')}`: {m['equivalent']}")
    if stale:
        add("")
        add(f"## Stale entries of the labs' equivalent mutants ({len(stale)})")
        add("")
        add("These name no mutant of the solutions as they are now: review them and update or remove them.")
        add("")
        for e in stale:
            add(f"- `{e['id']}` `{md_cell(e['mutated'])}`")
    return "\n".join(lines) + "\n"


def md_cell(s):
    return s.replace("|", "\\|").replace("\n", " ")


def write_atomic(path, text):
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".mutation-", dir=folder)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


# ------------------------------------------------------------------ main

def main():
    ap = argparse.ArgumentParser(prog="./bumplab mutants", description=__doc__.split("\n\n")[0])
    ap.add_argument("lab", nargs="?", help="one lab (01, a folder name or part of its topic); default: all")
    ap.add_argument("--jobs", type=int, default=2, help="gradings side by side (each --jobs 1)")
    ap.add_argument("--sample", action="store_true", help="only the fixed sample; exit 1 if one survives")
    ap.add_argument("--out", help="the report (default docs/mutation.md for the whole campaign, else "
                                  "out/mutants/mutation.md)")
    ap.add_argument("--build", default=os.environ.get("BUMPLAB_BUILD_DIR", os.path.join(ROOT, "build")))
    ap.add_argument("--records", help="one record per mutant, JSON (default out/mutants/results.json)")
    ap.add_argument("--list", action="store_true", help="print the mutants and exit")
    ap.add_argument("--report-only", metavar="RECORDS", help="write the report again from a run's records "
                    "(after editing a lab's instructor-only/mutants.json), grading nothing")
    args = ap.parse_args()
    args.build = os.path.abspath(args.build)

    folders = [resolve_lab(args.lab)] if args.lab else lab_folders()
    quantities, equivalent = load_lab_data(folders)
    mutants = all_mutants(folders, quantities)
    stale = match_equivalent(mutants, equivalent)
    if args.sample:
        mutants = [m for m in mutants if m["hash"] % SAMPLE_EVERY == 0]
    if args.list:
        for m in mutants:
            print(f"{m['id']}\t{m['task']}\t{m['function']}\t{m['mutated'].strip() or '(line deleted)'}"
                  + ("\t[equivalent]" if m.get("equivalent") else ""))
        return 0

    if args.report_only:
        return report_from_records(args, mutants, stale, quantities, folders)
    grader = os.path.join(args.build, "bin", "bumplab_grader")
    if not os.access(grader, os.X_OK):
        sys.exit(f"mutants: {rel(grader)} is missing: build the grader first (./bumplab build)")
    # Warm the reference cache once per lab (the solutions as a submission): every mutant then
    # finds the reference's runs there.
    tmp_root = tempfile.mkdtemp(prefix="bumplab-mutants-")
    start = time.monotonic()
    try:
        for folder in folders:
            stage = os.path.join(tmp_root, "warm", "labs", folder)
            shutil.copytree(os.path.join(ROOT, "solutions", folder), stage)
            warm = subprocess.run([grader, "--config", os.path.join(args.build, "grader", "config.json"), "grade",
                            os.path.join(tmp_root, "warm"), "--out", os.path.join(tmp_root, "warm-out-" + folder[:2]),
                            "--labs", folder[:2], "--jobs", str(max(1, args.jobs))], capture_output=True, timeout=GRADE_TIMEOUT,
                            env=NO_STORE)
            if warm.returncode not in (0, 3):
                print(f"mutants: the grader cannot grade the solutions of {folder} (exit {warm.returncode}): "
                      f"{warm.stderr.decode('utf-8', 'replace').strip()[-600:]}", file=sys.stderr)
                return 3
        todo = [m for m in mutants if not m.get("equivalent")]
        for m in mutants:
            if m.get("equivalent"):
                m["class"] = "equivalent"
        done = 0
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            futures = {pool.submit(grade, m, args.build, tmp_root): m for m in todo}
            for fut in concurrent.futures.as_completed(futures):
                m = futures[fut]
                try:
                    v = fut.result()
                except GraderBroken as e:
                    for f in futures:
                        f.cancel()
                    print(f"mutants: stopped: {e}", file=sys.stderr)
                    return 3
                m.update(v)
                m["class"] = v["status"]
                done += 1
                if m["class"] in ("survived", "other") or done % 50 == 0 or args.sample:
                    print(f"mutants: {done}/{len(todo)} {m['id']} {m['class']}"
                          + (f" (lost {m['lost']:g} of {m['total']:g})" if m["class"] == "killed" else "")
                          + f" {m['seconds']:.1f} s", flush=True)
    finally:
        shutil.rmtree(tmp_root, ignore_errors=True)
    seconds = time.monotonic() - start
    return finish(args, mutants, stale, quantities, folders, seconds)


def report_from_records(args, mutants, stale, quantities, folders):
    with open(args.report_only) as f:
        records = {r["key"]: r for r in json.load(f)}
    kept = []
    for m in mutants:
        r = records.get(m["key"])
        if m.get("equivalent"):
            m["class"] = "equivalent"
        elif r is None or r["class"] == "equivalent":
            continue  # not graded in that run (a mutant listed as equivalent then, or a new one)
        else:
            m.update({k: v for k, v in r.items() if k in ("class", "status", "score", "total", "lost", "failing",
                                                          "detail", "seconds")})
            if m["class"] != "other" or "failing" in m:
                m.update(verdict_class(m.get("failing", [])))
                m["class"] = m["status"]
        kept.append(m)
    seconds = max((r.get("campaign_seconds", 0) for r in records.values()), default=0)
    return finish(args, kept, stale, quantities, folders, seconds, keep_records=True)


def finish(args, mutants, stale, quantities, folders, seconds, keep_records=False):
    words = {f[:2]: distinctive_words(quantities, f[:2]) for f in folders}
    for m in mutants:
        if m["class"] == "killed":
            m["naming"] = naming(m, m, words[m["lab"]])
    order = {m["id"]: n for n, m in enumerate(mutants)}
    mutants.sort(key=lambda m: order[m["id"]])

    command = "./bumplab mutants" + (f" {args.lab}" if args.lab else "") + (" --sample" if args.sample else "") + \
        f" --jobs {args.jobs}"
    out = args.out or (os.path.join(ROOT, "docs", "mutation.md") if not (args.lab or args.sample)
                       else os.path.join(ROOT, "out", "mutants", "mutation.md"))
    write_atomic(out, report(mutants, args, seconds, stale, command))
    for m in mutants:
        m["campaign_seconds"] = round(seconds)
    raw = args.records or os.path.join(ROOT, "out", "mutants", "results.json")
    if not keep_records:
        write_atomic(raw, json.dumps([{k: v for k, v in m.items() if not k.startswith("_")} for m in mutants], indent=1))
    counts = {k: sum(1 for m in mutants if m["class"] == k) for k in CLASSES}
    print(f"mutants: {len(mutants)} in {seconds:.0f} s: " + ", ".join(f"{v} {k}" for k, v in counts.items())
          + f"; report {rel(out)}, records {rel(raw)}")
    for e in stale:
        print(f"mutants: stale entry in {e['source']}: {e['id']} {e['mutated']!r}")
    if args.sample:
        return check_sample(mutants)
    return 0


def check_sample(mutants):
    """The ctest's verdict: 1 when a sampled mutant survives that is neither equivalent nor a known
    survivor, or a known survivor is killed now or is no longer in the sample (its entry must go)."""
    with open(os.path.join(HERE, "sample-survivors.json")) as f:
        known = json.load(f)["mutants"]
    key = lambda m: (m["id"].rsplit(":", 3)[0], m["id"].rsplit(":", 2)[1], m["original"].strip(), m["mutated"].strip())
    known_keys = {key(e): e for e in known}
    failures = 0
    seen = set()
    for m in mutants:
        k = key(m)
        if k in known_keys:
            seen.add(k)
            if m["class"] == "survived":
                print(f"mutants: known survivor, still alive: {m['id']} ({m['task']}): "
                      f"{m['mutated'].strip() or '(line deleted)'} -- {known_keys[k]['lacks']}")
            else:
                failures += 1
                print(f"mutants: {m['id']} is {m['class']} now: remove it from tools/mutants/sample-survivors.json")
        elif m["class"] == "survived":
            failures += 1
            print(f"mutants: SURVIVED {m['id']} ({m['task']}, {m['function']}): {m['mutated'].strip() or '(line deleted)'}")
    for k, e in known_keys.items():
        if k not in seen:
            failures += 1
            print(f"mutants: tools/mutants/sample-survivors.json names {e['id']}, which is not in the sample: remove it")
    if failures:
        print(f"mutants: {failures} problem(s) with the sample: give the grader an input that kills each survivor, or "
              "list it in its lab's scenes/NN-topic/instructor-only/mutants.json with the reason no input can")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
