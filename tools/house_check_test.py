#!/usr/bin/env python3
"""tools/house_check.py's own test, on a small tree made here: a function of 101 lines and a
file of 601 are caught, a function of exactly 100 lines and a file of 600 are not, an include
that runs up the parts is caught and one that runs down is not, a test file is left out, and
a missing compile_commands.json fails rather than passes; docs/architecture.md's arrows must be
the checker's.

  python3 tools/house_check_test.py
"""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.dont_write_bytecode = True
sys.path.insert(0, HERE)
import house_check  # noqa: E402


def function(name, lines):
    """A C++ function of exactly `lines` lines, from its signature to its closing brace."""
    body = "".join(f"    x += {i};\n" for i in range(lines - 4))
    return f"int {name}(int x)\n{{\n{body}    return x;\n}}\n"


def run(root, build, *args):
    p = subprocess.run([sys.executable, os.path.join(HERE, "house_check.py"), "--build", build,
                        "--source", root, *args], capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def main():
    failures = []

    def check(ok, what, output=""):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)
            print("     " + output.replace("\n", "\n     "))

    with tempfile.TemporaryDirectory(prefix="house-check-") as root:
        for part in house_check.PARTS:
            os.makedirs(os.path.join(root, part), exist_ok=True)
        files = {
            "framework/long.cpp": function("too_long", 101),
            "framework/fits.cpp": "#include \"framework/fits.hpp\"\n" + function("just_fits", 100),
            "framework/fits.hpp": "#pragma once\nint just_fits(int x);\n",
            "framework/fits_test.cpp": function("a_long_test", 150),
            "framework/up.hpp": "#pragma once\n#include \"scenes/lab.hpp\"\n",
            "scenes/lab.hpp": "#pragma once\n#include \"framework/fits.hpp\"\n",
            "grader/big.py": "x = 1\n" * 601,
            "grader/fits.py": "x = 1\n" * 600,
        }
        for rel, text in files.items():
            with open(os.path.join(root, rel), "w") as f:
                f.write(text)
        os.makedirs(os.path.join(root, "docs"))
        table = "".join(f"{part} -> {', '.join(sorted(below)) or '(nothing of the project)'}\n"
                        for part, below in house_check.PARTS.items())
        with open(os.path.join(root, house_check.ARROWS_DOC), "w") as f:
            f.write(f"# the house\n\n{house_check.ARROWS_MARK} -->\n```\n{table}```\n")
        build = os.path.join(root, "build")
        os.makedirs(build)

        rc, out = run(root, build, "--only", "sizes")
        check(rc != 0 and "compile_commands.json" in out,
              "no compile_commands.json: the check fails, saying so", out)

        db = [{"directory": build, "file": os.path.join(root, rel),
               "command": f"c++ -I{root} -std=c++17 -o x.o -c {os.path.join(root, rel)}"}
              for rel in ("framework/long.cpp", "framework/fits.cpp", "framework/fits_test.cpp")]
        with open(os.path.join(build, "compile_commands.json"), "w") as f:
            json.dump(db, f)

        rc, out = run(root, build, "--only", "sizes")
        if "bumplab-skip:" in out:
            print(out)
            print("bumplab-skip: libclang is not installed: the sizes half of this test did not run")
        else:
            check(rc == 1, "a function over 100 lines fails the check", out)
            check("101 lines  framework/long.cpp:1 too_long  OVER" in out, "... and is named with its size", out)
            check("just_fits" not in out, "a function of exactly 100 lines passes", out)
            check("a_long_test" not in out, "a test's function is left out", out)
            check("601 lines  grader/big.py  FILE OVER" in out, "a file over 600 lines is named", out)
            check("grader/fits.py" not in out, "a file of 600 lines passes", out)
            rc2, out2 = run(root, build, "--only", "sizes")
            check(rc2 == rc and out2 == out, "a second run, from the kept parses, says the same", out2)
            os.remove(os.path.join(root, "framework/fits.cpp"))
            rc3, out3 = run(root, build, "--only", "sizes")
            check(rc3 != 0 and "which is not there" in out3,
                  "a source compile_commands.json names that is gone fails the check", out3)

        rc, out = run(root, build, "--only", "arrows")
        check(rc == 1 and "UP framework/up.hpp includes scenes/lab.hpp (framework -> scenes)" in out,
              "an include that runs up the parts fails the check, named", out)
        check("UP scenes/lab.hpp" not in out, "an include that runs down passes", out)
        check("docs/architecture.md says" not in out, "the documented arrows that match PARTS pass", out)
        os.remove(os.path.join(root, "framework/up.hpp"))
        rc, out = run(root, build, "--only", "arrows")
        check(rc == 0, "with the upward include gone, the arrows pass", out)
        with open(os.path.join(root, house_check.ARROWS_DOC), "a") as f:
            f.write("\nlater text\n")
        doc = open(os.path.join(root, house_check.ARROWS_DOC)).read()
        with open(os.path.join(root, house_check.ARROWS_DOC), "w") as f:
            f.write(doc.replace("scenes -> framework, grader/probe, tangents", "scenes -> framework"))
        rc, out = run(root, build, "--only", "arrows")
        check(rc == 1 and "docs/architecture.md says scenes -> ['framework']" in out,
              "documented arrows that differ from PARTS fail the check", out)

    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("house_check.py: every check passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
