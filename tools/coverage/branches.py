#!/usr/bin/env python3
"""Branch coverage of solutions/ by the grader's inputs (issue 25, "every branch reached").

    tools/coverage/branches.py --build build [--out docs/coverage.md] [LAB ...]

For each lab it compiles solutions/NN-topic/*.cpp as the grader compiles a submission (C++17,
the lab's scene folder and the repository on the include path, one shared library
liblabNN_code.so), with --coverage and -O0 so that every branch of the source is one of gcov's.
Then it runs every case of the lab's rubric through the lab's own probe (labNN_probe --case),
the inputs a case takes from another test given from that test's run, exactly as one grading
of the solutions would ask them, and reads the branch counts with gcov. Only the solutions'
own files are counted (not the headers they include: glm, the standard library).

A branch no case takes is listed with its line. Each lab's scenes/NN-topic/instructor-only/coverage-exceptions.json lists, with the
reason, the branches no correct input can take (a check for an argument the handout forbids,
the throw of an exception gcov counts as a branch); anything else untaken fails (exit 1).
The probes run here without the grader's jail: it is the reference's own code.
"""
import argparse
import datetime
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def die(msg):
    print(f"coverage: {msg}", file=sys.stderr)
    sys.exit(2)


def compile_lab(cfg, lab, work):
    """liblabNN_code.so of the solutions with coverage counters, in work/lib; the objects'
    .gcno beside their .o in work/obj."""
    src = os.path.join(ROOT, "solutions", lab["folder"])
    obj = os.path.join(work, "obj")
    os.makedirs(obj, exist_ok=True)
    os.makedirs(os.path.join(work, "lib"), exist_ok=True)
    includes = ["-I" + lab["scene_dir"]] + ["-I" + d for d in cfg["include_dirs"]]
    for u in lab.get("uses", []):
        includes += ["-I" + o["scene_dir"] for o in cfg["labs"] if o["id"] == u]
    objects = []
    for f in lab["files"]:
        if not f.endswith(".cpp"):
            continue
        o = os.path.join(obj, f[:-4] + ".o")
        subprocess.run([cfg["cxx"], "-std=c++17", "-O0", "--coverage", "-fPIC", "-c",
                        os.path.join(src, f), "-o", o] + includes, check=True)
        objects.append(o)
    lib = os.path.join(work, "lib", f"liblab{lab['id']}_code.so")
    subprocess.run([cfg["cxx"], "-shared", "--coverage", "-o", lib] + objects +
                   [cfg["core_lib"]] + cfg.get("core_link", []), check=True)
    return os.path.dirname(lib), obj


def run_cases(cfg, lab, libdir, work):
    """Every case of the rubric, in an order where a case's inputs were made before it."""
    rubric = json.load(open(lab["rubric"]))
    tests = {t["name"]: t for t in rubric["tests"]}
    done, failed = {}, []
    # The probe's main loads liblabNN_probe.so, which needs liblabNN_code.so: ours first, then
    # the reference's of the labs it uses (lab 06 uses lab 05's: the grader gives the same).
    env = dict(os.environ, LD_LIBRARY_PATH=os.pathsep.join([libdir, os.path.dirname(lab["probe_lib"]),
                                                             cfg["solution_lib_dir"]]))

    def run(name, stack=()):
        if name in done:
            return done[name]
        if name in stack:
            die(f"{lab['folder']}: the tests' inputs go round in a circle at {name!r}")
        t = tests[name]
        inputs = {}
        for key, src in t["case"].get("inputs", {}).items():
            out_dir = run(src["test"], stack + (name,))
            if out_dir is None:
                return None
            manifest = json.load(open(os.path.join(out_dir, "manifest.json")))
            inputs[key] = os.path.join(out_dir, manifest["outputs"][src["output"]]["file"])
        out = os.path.join(work, "runs", re.sub(r"[^A-Za-z0-9]+", "-", name))
        os.makedirs(out, exist_ok=True)
        case = {"kind": t["case"]["kind"], "params": t["case"].get("params", {}),
                "lab_dir": os.path.join(ROOT, "solutions", lab["folder"]), "inputs": inputs}
        with open(os.path.join(out, "case.json"), "w") as f:
            json.dump(case, f)
        r = subprocess.run([lab["probe"], "--case", os.path.join(out, "case.json"), "--out", out], env=env,
                           capture_output=True, text=True, timeout=120)
        # Cases whose code is meant to fail (an argument GLU refuses) still exit 0 with their
        # outputs; a non-zero exit is the solutions failing a case, which a grading would too.
        if r.returncode != 0:
            failed.append(f"{name}: exit {r.returncode}: {r.stderr.strip()[-300:]}")
            done[name] = None
            return None
        done[name] = out
        return out

    for name in tests:
        run(name)
    return failed


def gcov_branches(obj_dir, lab):
    """{(file, line): [taken, ...]} for the solutions' own files, from gcov's JSON."""
    branches = {}
    gcdas = glob.glob(os.path.join(obj_dir, "*.gcda"))
    if not gcdas:
        die(f"{lab['folder']}: no coverage data was written (did the probes run the library?)")
    r = subprocess.run(["gcov", "--json-format", "--stdout", "--branch-probabilities"] + gcdas,
                       capture_output=True, text=True, check=True, cwd=obj_dir)
    for doc in r.stdout.splitlines():
        if not doc.strip():
            continue
        data = json.loads(doc)
        for f in data["files"]:
            path = os.path.normpath(f["file"])
            if not path.startswith(os.path.join(ROOT, "solutions") + os.sep):
                continue
            rel = os.path.relpath(path, ROOT)
            for line in f["lines"]:
                bs = line.get("branches", [])
                # Branches gcov marks as an exception's path (a call that may throw): those
                # are the language's, not the code's; counted apart.
                for b in bs:
                    branches.setdefault((rel, line["line_number"]), []).append(
                        (b["count"] > 0, b.get("throw", False)))
    return branches


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", required=True, help="the build folder (its grader/config.json)")
    ap.add_argument("--out", help="write the report (Markdown) here, e.g. docs/coverage.md")
    ap.add_argument("labs", nargs="*", help="lab numbers (default: all)")
    args = ap.parse_args()
    cfg_path = os.path.join(args.build, "grader", "config.json")
    if not os.path.exists(cfg_path):
        die(f"{cfg_path} is missing: build first (./bumplab build)")
    cfg = json.load(open(cfg_path))
    if not os.path.isdir(os.path.join(ROOT, "solutions")):
        print("bumplab-skip: this copy has no solutions/ folder (a student's kit): nothing to cover")
        return
    if not shutil.which("gcov"):
        die("gcov is not installed (Debian: apt-get install gcc); it comes with GCC")
    excused = {}
    for lab in cfg["labs"]:  # each lab's own list, in its instructor-only folder
        path = os.path.join(lab["scene_dir"], "instructor-only", "coverage-exceptions.json")
        if os.path.isfile(path):
            for e in json.load(open(path))["branches"]:
                excused[(e["file"], e["line"])] = dict(e, list=os.path.relpath(path, ROOT))
    used_excuses = set()
    labs = [l for l in cfg["labs"] if not args.labs or l["id"] in args.labs]
    if not labs:
        die("no such lab: " + " ".join(args.labs))
    rows, problems = [], []
    with tempfile.TemporaryDirectory(prefix="bumplab-coverage-") as tmp:
        for lab in labs:
            work = os.path.join(tmp, lab["id"])
            libdir, obj = compile_lab(cfg, lab, work)
            failed = run_cases(cfg, lab, libdir, work)
            problems += [f"{lab['folder']}: the solutions failed a case: {f}" for f in failed]
            for f in failed:
                print(f"coverage: {lab['folder']}: the solutions failed a case: {f}", file=sys.stderr)
            br = gcov_branches(obj, lab)
            total = sum(1 for v in br.values() for taken, throw in v if not throw)
            taken = sum(1 for v in br.values() for t, throw in v if t and not throw)
            throws = sum(1 for v in br.values() for _, throw in v if throw)
            untaken = []
            for (f, line), v in sorted(br.items()):
                missed = sum(1 for t, throw in v if not t and not throw)
                if not missed:
                    continue
                src_line = open(os.path.join(ROOT, f)).read().split("\n")[line - 1].strip()
                if (f, line) in excused and excused[(f, line)].get("source") != src_line:
                    problems.append(f"{excused[(f, line)]['list']}: {f}:{line} is now `{src_line}`, "
                                    f"not `{excused[(f, line)].get('source')}`: review the entry")
                if (f, line) in excused:
                    used_excuses.add((f, line))
                    untaken.append((f, line, missed, excused[(f, line)]["reason"]))
                else:
                    untaken.append((f, line, missed, None))
                    problems.append(f"{f}:{line}: {missed} branch(es) no case of the rubric takes")
            rows.append((lab["folder"], total, taken, throws, untaken))
    for key in sorted(set(excused) - used_excuses):
        if any(key[0].startswith("solutions/" + l["folder"] + "/") for l in labs):
            problems.append(f"{excused[key]['list']}: {key[0]}:{key[1]} is taken now (or gone): remove its entry")
    lines = ["# Branch coverage of solutions/ by the grader's inputs", "",
             f"Generated by `tools/coverage/branches.py` on {datetime.date.today().isoformat()}; do not edit by "
             "hand. Every case of each lab's rubric run through the lab's probe on the solutions compiled with "
             "`--coverage -O0`, as one grading of the solutions runs them; branches of the solutions' own files "
             "(gcov), the paths of exceptions thrown by calls apart.", "",
             "| lab | branches | taken | untaken, explained | exception paths (not counted) |", "|---|---|---|---|---|"]
    for folder, total, taken, throws, untaken in rows:
        explained = sum(u[2] for u in untaken if u[3])
        lines.append(f"| {folder} | {total} | {taken} ({100.0 * taken / max(total, 1):.1f}%) | {explained} | {throws} |")
    lines += ["", "## Branches no input takes", ""]
    any_untaken = False
    for folder, _, _, _, untaken in rows:
        for f, line, missed, reason in untaken:
            any_untaken = True
            src = open(os.path.join(ROOT, f)).read().split("\n")[line - 1].strip()
            lines.append(f"- `{f}:{line}` ({missed}) `{src}`: {reason or '**not explained**'}")
    if not any_untaken:
        lines.append("None.")
    text = "\n".join(lines) + "\n"
    if args.out:
        tmp_out = args.out + ".tmp"
        with open(tmp_out, "w") as f:
            f.write(text)
        os.replace(tmp_out, args.out)
    print(text)
    for p in problems:
        print("coverage: " + p, file=sys.stderr)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
