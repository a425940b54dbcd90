#!/usr/bin/env python3
"""The census of the sandbox: everything a student's code can reach, held against a list.

A submission whose lab 05 code walks every path it can reach from / (grader/tests/census/,
its format there) is graded on one test; the walk's list (census.txt in its run folder, kept
with BUMPLAB_KEEP_WORK) must hold nothing that the allow-list below does not name. The
compile gets its own census: a copy of the grader's configuration names
grader/tests/census/census-compiler.sh as the compiler, which runs where the compiler would and
writes its list into the library it was to make.

  jail      bubblewrap (skipped, exit 77, where it cannot run): the exact list of /bumplab's
            files, the system's folders and nothing else; anything new fails, named.
  fallback  BUMPLAB_SANDBOX=rlimits, as root (skipped otherwise: only root can give student
            code a uid of its own): the code runs as a uid that is not the grader's, and it can
            read nothing of the repository, the build, the output or the submission.

Both: the child's environment holds only the variables the grader gives every child (a marker
set in the grader's environment must not reach it).

usage: test_census.py --build BUILD_DIR (probe|compile) (jail|fallback)
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
MARKER = "BUMPLAB_CENSUS_MARKER"

# The system, as every jailed child sees it (grader/process.cpp, jail_argv): /usr and the
# merged-/usr links, the loader's files in /etc, a private /tmp, a minimal /dev and /proc.
SYSTEM = [
    r"/", r"/(bin|sbin|lib|lib32|lib64|libx32)", r"/usr", r"/proc", r"/dev", r"/tmp(/.*)?",
    r"/etc", r"/etc/ld\.so\.(cache|conf)", r"/etc/ld\.so\.conf\.d(/[^/]+)?", r"/etc/alternatives(/[^/]+)?",
]
# A probe of lab 05 (grader_main.cpp, stage_probe).
PROBE = SYSTEM + [
    r"/bumplab", r"/bumplab/probe", r"/bumplab/batch\.json",
    r"/bumplab/lib", r"/bumplab/lib/liblab05_(probe|code)\.so",
    r"/bumplab/scenes", r"/bumplab/scenes/(common|05-lengyel)",
    r"/bumplab/scenes/common/(bricks_normal\.png|lines\.frag|lines\.vert)", r"/bumplab/scenes/05-lengyel/bump\.(vert|frag)",
    r"/bumplab/lab", r"/bumplab/lab/tangents\.cpp",
    r"/bumplab/in(/\d+(/[a-z_]+\.[a-z0-9]+)?)?",
    r"/bumplab/run", r"/bumplab/run/\d+", r"/bumplab/run/\d+/(case\.json|census\.txt|log\.txt|status\.json|out(/[a-z_.0-9]+)?)",
]
# The compile of lab 05 (grader_main.cpp, stage_and_compile and compile_headers).
COMPILE = SYSTEM + [
    r"/bumplab", r"/bumplab/src", r"/bumplab/src/(framework|scenes|scenes/05-lengyel)",
    r"/bumplab/src/framework/(error|mesh|image)\.hpp", r"/bumplab/src/scenes/05-lengyel/lab05\.hpp",
    r"/bumplab/pch", r"/bumplab/pch/student_pch\.hpp(\.gch)?",
    r"/bumplab/lib", r"/bumplab/lib/libbumplab_core\.a",
    r"/bumplab/labs", r"/bumplab/labs/05-lengyel", r"/bumplab/labs/05-lengyel/tangents\.cpp",
    r"/bumplab/build(/.*)?", r"/bumplab/bin", r"/bumplab/bin/census-compiler\.sh",
]
# grader::child_environment, and what a probe or the compile adds (grader_main.cpp).
# PWD: bubblewrap sets it to the working folder (a place in /bumplab); a shell sets its own.
ENV = {"PATH", "LANG", "HOME", "TMPDIR", "PWD", "BUMPLAB_BACKEND", "BUMPLAB_EGL_PLATFORM"}
ENV_PROBE = ENV | {"LD_LIBRARY_PATH", "BUMPLAB_SCENES", "LD_BIND_NOW", "LP_NUM_THREADS", "MESA_SHADER_CACHE_DISABLE"}
ENV_COMPILE = ENV | {"OLDPWD"}


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def parse(text):
    entries, env, uid, truncated = [], set(), None, False
    for line in text.splitlines():
        kind, _, rest = line.partition(" ")
        if kind == "env":
            env.add(rest)
        elif kind == "uid":
            uid = int(rest)
        elif kind == "truncated":
            truncated = True
        elif kind in ("r", "d", "u", "l"):
            entries.append((kind, rest))
    return entries, env, uid, truncated


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("what", choices=["probe", "compile"])
    ap.add_argument("mode", choices=["jail", "fallback"])
    a = ap.parse_args()
    build = os.path.abspath(a.build)
    config_path = os.path.join(build, "grader", "config.json")
    grader = os.path.join(build, "bin", "bumplab_grader")
    config = json.load(open(config_path))
    env = dict(os.environ)
    env.pop("BUMPLAB_SANDBOX", None)
    if a.mode == "fallback":
        if os.geteuid() != 0:
            print("bumplab-skip: the fallback gives student code a uid of its own only as root")
            return 77
        env["BUMPLAB_SANDBOX"] = "rlimits"
    elif subprocess.run([grader, "--config", config_path, "sandbox"], capture_output=True).returncode != 0:
        print("bumplab-skip: bubblewrap cannot run here (bumplab_grader sandbox)")
        return 77

    tmp = tempfile.mkdtemp(prefix="bumplab-census-")
    try:
        # The fallback's student uid must pass through the temporary folder to its own.
        os.chmod(tmp, 0o711)
        tmpdir = os.path.join(tmp, "tmp")
        os.mkdir(tmpdir)
        os.chmod(tmpdir, 0o711)
        # One test of lab 05: one probe run, one census.
        rubrics = os.path.join(tmp, "rubrics")
        os.mkdir(rubrics)
        rubric = json.load(open(os.path.join(config["rubric_dir"], "05-lengyel.json")))
        rubric["tests"] = rubric["tests"][:1]
        json.dump(rubric, open(os.path.join(rubrics, "05-lengyel.json"), "w"))
        config["rubric_dir"] = rubrics
        if a.what == "compile":
            config["cxx"] = os.path.join(HERE, "census", "census-compiler.sh")
        cfg = os.path.join(tmp, "config.json")
        json.dump(config, open(cfg, "w"))
        env.update({"BUMPLAB_KEEP_WORK": "1", MARKER: "census-marker-51c2", "TMPDIR": tmpdir})
        out = os.path.join(tmp, "out")
        submission = os.path.join(HERE, "census")
        r = subprocess.run([grader, "--config", cfg, "grade", submission, "--out", out, "--labs", "05", "--jobs", "1"],
                           env=env, capture_output=True, text=True, timeout=600)
        m = re.search(r"kept the work folder (\S+)", r.stderr)
        if not m:
            fail("the grader kept no work folder (exit %d):\n%s%s" % (r.returncode, r.stdout, r.stderr))
        work = m.group(1)
        if a.what == "probe":
            runs = os.path.join(work, "runs", "05-lengyel")
            found = [os.path.join(runs, d, "census.txt") for d in sorted(os.listdir(runs))
                     if os.path.exists(os.path.join(runs, d, "census.txt"))]
            if len(found) != 1:
                fail("expected one census.txt under the run folders, found %d:\n%s" % (len(found), r.stdout))
            census = open(found[0]).read()
            allow, allowed_env = PROBE, ENV_PROBE
        else:
            census = open(os.path.join(work, "lib", "liblab05_code.so"), errors="replace").read()
            allow, allowed_env = COMPILE, ENV_COMPILE
        entries, child_env, uid, truncated = parse(census)
        print("%s census, %s: %d entries, uid %s, environment %s%s" % (
            a.what, a.mode, len(entries), uid, " ".join(sorted(child_env)), ", truncated" if truncated else ""))
        if len(entries) < 10:
            fail("the census is nearly empty: did it run?\n" + census[:2000])
        if MARKER in child_env:
            fail("the child saw %s, a variable of the grader's environment" % MARKER)
        if child_env - allowed_env:
            fail("the child's environment holds more than the grader gives: %s" % sorted(child_env - allowed_env))
        if a.mode == "jail":
            if truncated:
                fail("the jail's census did not finish")
            pattern = re.compile("|".join("(?:%s)" % p for p in allow) + "$")
            unexpected = [p for kind, p in entries if kind in ("r", "u", "l") and not pattern.fullmatch(p)]
            if unexpected:
                fail("visible in the jail and not on the allow-list (grader/tests/test_census.py):\n  " +
                     "\n  ".join(unexpected[:50]))
            must = "/bumplab/probe" if a.what == "probe" else "/bumplab/labs/05-lengyel/tangents.cpp"
            if ("r", must) not in entries:
                fail(must + " is not in the census: the walk did not see the jail")
        else:
            if uid in (None, 0, os.geteuid()):
                fail("the child ran as uid %s, the grader's own" % uid)
            protected = {os.path.realpath(p) for p in
                         (config["source_dir"], config["build_dir"], out, submission, config["solution_lib_dir"])}
            readable = [p for kind, p in entries if kind == "r"]
            leaked = [p for p in readable for root in protected if p == root or p.startswith(root + "/")]
            if leaked:
                fail("readable by the student's uid without a jail:\n  " + "\n  ".join(sorted(set(leaked))[:50]))
            closed = {p for kind, p in entries if kind in ("d", "u")}
            for root in protected:
                chain = [root]
                while chain[-1] != "/":
                    chain.append(os.path.dirname(chain[-1]))
                if not any(c in closed for c in chain) and not truncated:
                    fail("%s: neither it nor a folder above it is closed to the student's uid" % root)
        if os.environ.get("CENSUS_VERBOSE"):
            print("\n".join("%s %s" % e for e in entries))
        print("ok")
        return 0
    finally:
        subprocess.run(["chmod", "-R", "u+rwX", tmp], capture_output=True)
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
