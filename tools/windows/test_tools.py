#!/usr/bin/env python3
"""The quick part of the Windows and macOS checks, for ./bumplab test (the checks themselves,
tools/windows-check and tools/macos-profile-check, take 5 to 15 minutes and run by hand):
the judges they rely on (doctest_results.py, compare_pngs.py --max-fraction, compare_checks.py) on made-up
inputs, the scripts' syntax, and the presets and the vcpkg manifest as files CMake and vcpkg
read. Usage: test_tools.py ROOT. Exits 1 with the failures listed."""
import json
import os
import struct
import subprocess
import sys
import tempfile
import zlib

ROOT = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
failures = []


def expect(what, ok):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(args):
    return subprocess.run(args, capture_output=True, text=True).returncode


def doctest_xml(cases, complete=True):
    body = "".join(
        f'<TestCase name="{n}"><Message type="WARNING"><Text>{msg}</Text></Message>'
        f'<OverallResultsAsserts successes="1" failures="{int(f)}" test_case_success="{str(not f).lower()}"/></TestCase>'
        for n, f, msg in cases)
    text = f'<?xml version="1.0"?><doctest><TestSuite>{body}</TestSuite></doctest>'
    return text if complete else text[: len(text) // 2]


def judge(xml, expect_):
    with tempfile.NamedTemporaryFile("w", suffix=".xml", delete=False) as f:
        f.write(xml)
    try:
        return run([sys.executable, os.path.join(ROOT, "tools/windows/doctest_results.py"), f.name, expect_])
    finally:
        os.remove(f.name)


expect("doctest_results: all passing is a pass", judge(doctest_xml([("a", False, ""), ("b", False, "bumplab-skip: x")]), "pass") == 0)
expect("doctest_results: one failure fails 'pass'", judge(doctest_xml([("a", False, ""), ("b", True, "")]), "pass") == 1)
expect("doctest_results: task tests failing is the stubs' expected run",
       judge(doctest_xml([("L02.T1 x", True, ""), ("L02.T3 y", True, "")]), "stubs") == 0)
expect("doctest_results: a failing test that is not a task's fails 'stubs'",
       judge(doctest_xml([("L02.T1 x", True, ""), ("renders twice the same", True, "")]), "stubs") == 1)
expect("doctest_results: stubs that pass everything fail 'stubs'", judge(doctest_xml([("L02.T1 x", False, "")]), "stubs") == 1)
expect("doctest_results: a report cut short (a crash) is 2", judge(doctest_xml([("a", False, "")], complete=False), "pass") == 2)
expect("doctest_results: no test case is a failure", judge(doctest_xml([]), "pass") == 1)


def png(path, w, h, pixel):
    rows = b"".join(b"\0" + b"".join(bytes(pixel(x, y)) for x in range(w)) for y in range(h))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


with tempfile.TemporaryDirectory() as d:
    a, b, c = (os.path.join(d, n) for n in "abc")
    for x in (a, b, c):
        os.mkdir(x)
    png(os.path.join(a, "i.png"), 20, 20, lambda x, y: (100, 100, 100))
    png(os.path.join(b, "i.png"), 20, 20, lambda x, y: (104, 100, 100) if x else (200, 100, 100))  # 1 column of 20: 5%
    png(os.path.join(c, "i.png"), 20, 20, lambda x, y: (200, 100, 100) if (x, y) == (0, 0) else (100, 100, 100))  # 0.25%
    compare = [sys.executable, os.path.join(ROOT, "tools/compare_pngs.py")]
    expect("compare_pngs: 5% of pixels over 8/255 fails --max-fraction 0.005", run(compare + [a, b, "--max-fraction", "0.005"]) == 1)
    expect("compare_pngs: 0.25% over passes --max-fraction 0.005", run(compare + [a, c, "--max-fraction", "0.005"]) == 0)
    expect("compare_pngs: without --max-fraction it reports only", run(compare + [a, b]) == 0)
    os.remove(os.path.join(c, "i.png"))
    expect("compare_pngs: a missing image fails", run(compare + [a, c]) == 1)
    expect("compare_pngs: an empty expected folder fails", run(compare + [c, a]) == 1)

def results(tests):
    return {"score": sum(t[2] for t in tests), "tests": [
        {"name": n, "status": st, "score": sc, "max_score": mx, "output": st} for n, st, sc, mx in tests]}


def compare_checks(linux, windows, what, *options, words=False):
    """compare_checks.py's exit status on the two results (and its words, with words=True)."""
    with tempfile.TemporaryDirectory() as d:
        paths = [os.path.join(d, n) for n in ("linux.json", "windows.json")]
        for path, res in zip(paths, (linux, windows)):
            with open(path, "w") as f:
                json.dump(res, f)
        r = subprocess.run([sys.executable, os.path.join(ROOT, "tools/windows/compare_checks.py"), *paths, what, *options],
                           capture_output=True, text=True)
        return (r.returncode, r.stdout) if words else r.returncode


solved = results([("L01.T1 a", "passed", 3, 3), ("L01.T4 render", "passed", 2, 2)])
stubbed = results([("L01.T1 a", "failed", 0, 3), ("L01.T4 given", "passed", 0, 0)])
expect("compare_checks: the same full marks hold for 'solutions'", compare_checks(solved, solved, "solutions") == 0)
expect("compare_checks: the stubs' same failures hold for 'stubs'", compare_checks(stubbed, stubbed, "stubs") == 0)
expect("compare_checks: full marks are not the stubs'", compare_checks(solved, solved, "stubs") == 1)
expect("compare_checks: a test failed under Wine only fails",
       compare_checks(solved, results([("L01.T1 a", "passed", 3, 3), ("L01.T4 render", "failed", 0, 2)]), "solutions") == 1)
expect("compare_checks: a test missing under Wine fails",
       compare_checks(solved, results([("L01.T1 a", "passed", 3, 3)]), "solutions") == 1)
expect("compare_checks: a file that is not results.json is 2", compare_checks({"x": 1}, solved, "solutions") == 2)
one_failed = results([("L01.T1 a", "passed", 3, 3), ("L01.T4 render", "failed", 0, 2)])
rc, words = compare_checks(solved, one_failed, "solutions", words=True)
expect("compare_checks: the other platform is Wine unless named", rc == 1 and "Wine ('failed', 0, 2)" in words)
rc, words = compare_checks(solved, one_failed, "solutions", "--as", "the macOS profile", words=True)
expect("compare_checks: --as names the other platform (macos-profile-check's)",
       rc == 1 and "the macOS profile ('failed', 0, 2)" in words and "Wine" not in words)
expect("compare_checks: --as without a name is 2", compare_checks(solved, solved, "solutions", "--as") == 2)

for script in ("tools/windows-check", "tools/macos-profile-check"):
    expect(f"{script}: bash accepts it", run(["bash", "-n", os.path.join(ROOT, script)]) == 0)

presets = json.load(open(os.path.join(ROOT, "CMakePresets.json"), encoding="utf-8"))
names = [p["name"] for p in presets["configurePresets"]]
expect("CMakePresets.json: Linux, MSYS2, Visual Studio + vcpkg, macOS",
       names == ["linux", "msys2-ucrt64", "vs2022-vcpkg", "macos-homebrew"])
expect("CMakePresets.json: a build folder each", len({p["binaryDir"] for p in presets["configurePresets"]}) == 4)
expect("CMakePresets.json: a workflow (configure, build, test) each",
       sorted(w["name"] for w in presets["workflowPresets"]) == sorted(names)
       and all([s["type"] for s in w["steps"]] == ["configure", "build", "test"] for w in presets["workflowPresets"]))
manifest = json.load(open(os.path.join(ROOT, "vcpkg.json"), encoding="utf-8"))
deps = {d if isinstance(d, str) else d["name"] for d in manifest["dependencies"]}
expect("vcpkg.json: every library cmake/Dependencies.cmake finds",
       deps == {"doctest", "glfw3", "glm", "imgui", "nlohmann-json", "stb", "tinygltf", "tinyobjloader", "zlib"})

# The hosted runners' workflow (.github/workflows/portable.yml, not run here): YAML that
# GitHub can read (a plain "key: value" inside a step's name once made it unreadable), a
# runner and steps for each job, and every preset its commands name one of CMakePresets.json,
# every build folder they name a preset's. (python3-yaml: ./bumplab installs it.)
import re  # noqa: E402
import yaml  # noqa: E402

workflow_path = os.path.join(ROOT, ".github", "workflows", "portable.yml")
try:
    workflow = yaml.safe_load(open(workflow_path, encoding="utf-8"))
except yaml.YAMLError as e:
    workflow = None
    expect(f"portable.yml: YAML that GitHub can read ({e})".replace("\n", " "), False)
if workflow is not None:
    jobs = workflow.get("jobs", {})
    expect("portable.yml: a job for Ubuntu, MSYS2, Visual Studio + vcpkg and macOS",
           sorted(jobs) == ["macos-homebrew", "ubuntu", "windows-msys2", "windows-vcpkg"])
    expect("portable.yml: each job has a runner and steps",
           all(j.get("runs-on") and j.get("steps") for j in jobs.values()))
    commands = "\n".join(str(step.get("run", "")) for j in jobs.values() for step in j.get("steps", []))
    folders = {p["binaryDir"].replace("${sourceDir}/", "") for p in presets["configurePresets"]}
    named = set(re.findall(r"--preset ([\w-]+)", commands))
    expect(f"portable.yml: every preset it names is in CMakePresets.json ({sorted(named - set(names))} not)",
           named and named <= set(names))
    used = set(re.findall(r"\b(build-[\w-]+)/", commands))
    expect(f"portable.yml: every build folder it names is a preset's ({sorted(used - folders)} not)", used <= folders)

print(f"{len(failures)} failed" if failures else "all passed")
sys.exit(1 if failures else 0)
