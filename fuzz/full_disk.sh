#!/usr/bin/env bash
# A full disk, a file size limit, malformed rubrics and bad submissions, for real, against
# the main build's executables (ctest: "full disk and bad rubrics: ...", cmake/Sanitizers.cmake):
#
#   fuzz/full_disk.sh BUILD
#
# - the framework's writers (write_gltf through `tangents`, write_png through a lab's offscreen
#   render) and the grader, with their output folder on a 64 KiB tmpfs (bubblewrap's --size):
#   ENOSPC; and under `ulimit -f` with SIGXFSZ ignored: EFBIG. Each must exit non-zero, name
#   the file and the cause, and leave no file behind (no temporary, no partial, no stale
#   results.json);
# - rubrics with a syntax error, a missing key, a wrong type, an unknown metric, a misspelt or
#   unknown key (of the rubric, a test, its case, an input, its compare object), a threshold
#   without its tolerance_note: exit 2, the file, the test and what is wrong (the key) named,
#   before anything is compiled; the rubric schema against the code's keys and docs/grader.md;
# - an empty submission (graded as the stubs, with a note saying so) and an unreadable one
#   (refused, exit 1, the file named).
# Exit 0 passed, 1 failed, 77 skipped (no bubblewrap that can mount a tmpfs here).
set -uo pipefail
[ $# -eq 1 ] || { echo "usage: fuzz/full_disk.sh BUILD" >&2; exit 2; }
BUILD="$(cd "$1" && pwd)"
SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="$BUILD/bin"
pick() { for e in "$@"; do [ -x "$BIN/$e" ] && { echo "$BIN/$e"; return; }; done; echo ""; }
TANGENTS="$(pick tangents_solution tangents)"
LAB01="$(pick lab01_solution lab01)"
GRADER="$BIN/bumplab_grader"
for exe in "$TANGENTS" "$LAB01" "$GRADER"; do
  [ -n "$exe" ] && [ -x "$exe" ] || { echo "fuzz/full_disk.sh: the main build in $BUILD lacks tangents, lab01 or bumplab_grader: build it first" >&2; exit 1; }
done
WORK="$(mktemp -d "${TMPDIR:-/tmp}/bumplab-full-disk-XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
failures=0 checks=0
fail() { echo "FAILED: $*" >&2; failures=$((failures + 1)); }
pass() { echo "ok: $*"; }

# expect NAME STATUS PATTERN LOG: the exit status and a message matching PATTERN.
expect() {
  local name="$1" want="$2" pattern="$3" got="$4" log="$5"
  checks=$((checks + 1))
  if [ "$got" != "$want" ]; then fail "$name: exit $got, expected $want; output:"; sed 's/^/    /' "$log" >&2; return 1; fi
  if ! grep -Eq -- "$pattern" "$log"; then fail "$name: the message does not match /$pattern/:"; sed 's/^/    /' "$log" >&2; return 1; fi
  pass "$name (exit $got: $(grep -Em1 -- "$pattern" "$log" | cut -c1-160))"
}
# no_files NAME DIR [ALLOWED...]: nothing in DIR but the ALLOWED names.
no_files() {
  local name="$1" dir="$2"; shift 2
  checks=$((checks + 1))
  local left
  left="$(cd "$dir" && find . -mindepth 1 -maxdepth 1 | sed 's|^\./||' | sort)"
  for ok in "$@"; do left="$(echo "$left" | grep -vx -- "$ok")"; done
  if [ -n "$left" ]; then fail "$name: left behind in the output folder: $(echo $left)"; else pass "$name: no partial or temporary file left"; fi
}

if ! bwrap --dev-bind / / --size 65536 --tmpfs "$WORK" true 2>/dev/null; then
  echo "bumplab-skip: bubblewrap cannot mount a sized tmpfs here (bwrap --size needs bubblewrap 0.5 and mount rights)" >&2
  exit 77
fi
# in_tiny_disk DIR CMD...: runs CMD with DIR a fresh tmpfs of $TINY bytes (64 KiB unless
# set; its contents are lost afterwards: what it left is listed into DIR.ls first).
in_tiny_disk() {
  local dir="$1"; shift
  mkdir -p "$dir"
  bwrap --dev-bind / / --size "${TINY:-65536}" --tmpfs "$dir" bash -c '"$@"; rc=$?; (cd "$0" && find . -mindepth 1 | sed "s|^\./||" | sort) > "$0.ls"; exit $rc' "$dir" "$@"
}

# --- A mesh whose glTF (about 250 KiB) does not fit in 64 KiB.
python3 - "$WORK/grid.obj" <<'PY'
import sys
n = 60
with open(sys.argv[1], "w") as f:
    for j in range(n + 1):
        for i in range(n + 1):
            f.write(f"v {i / n} {j / n} 0\nvt {i / n} {j / n}\n")
    f.write("vn 0 0 1\n")
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i + 1
            b, c, d = a + 1, a + n + 2, a + n + 1
            f.write(f"f {a}/{a}/1 {b}/{b}/1 {c}/{c}/1\nf {a}/{a}/1 {c}/{c}/1 {d}/{d}/1\n")
PY

# 1. write_gltf on a full disk, into an existing folder and into one it must create.
for target in out.gltf new/folder/out.gltf; do
  in_tiny_disk "$WORK/t" "$TANGENTS" "$WORK/grid.obj" --out "$WORK/t/$target" >"$WORK/log" 2>&1; rc=$?
  expect "write_gltf, full disk ($target)" 1 "$WORK/t/$target: (write failed|cannot create).*No space left on device" $rc "$WORK/log"
  checks=$((checks + 1))
  if grep -qv '^new' "$WORK/t.ls" 2>/dev/null || grep -q 'out.gltf' "$WORK/t.ls"; then fail "write_gltf, full disk ($target): left $(cat "$WORK/t.ls" | tr '\n' ' ')"; else pass "write_gltf, full disk ($target): no partial or temporary file left"; fi
done

# 2. write_gltf past a file size limit (EFBIG: SIGXFSZ ignored, as a shell's trap '' passes on).
mkdir -p "$WORK/f"
( trap '' XFSZ; ulimit -f 32; exec "$TANGENTS" "$WORK/grid.obj" --out "$WORK/f/out.gltf" ) >"$WORK/log" 2>&1; rc=$?
expect "write_gltf, file size limit" 1 "$WORK/f/out.gltf: write failed \(File too large\)" $rc "$WORK/log"
no_files "write_gltf, file size limit" "$WORK/f"

# 3. write_png (an offscreen render) on a full disk.
TINY=8192 in_tiny_disk "$WORK/p" "$LAB01" --out "$WORK/p/render.png" --size 256x256 >"$WORK/log" 2>&1; rc=$?
expect "write_png, full disk" 1 "$WORK/p/render.png: write failed \(No space left on device\)" $rc "$WORK/log"
checks=$((checks + 1)); [ -s "$WORK/p.ls" ] && fail "write_png, full disk: left $(cat "$WORK/p.ls")" || pass "write_png, full disk: no partial or temporary file left"

# --- The grader: a configuration of its own whose rubrics lie in WORK/rubrics.
mkdir -p "$WORK/rubrics" "$WORK/empty"
python3 - "$BUILD/grader/config.json" "$WORK/config.json" "$WORK/rubrics" <<'PY'
import json, os, shutil, sys
c = json.load(open(sys.argv[1]))
for lab in c["labs"]:  # each lab's rubric, copied: WORK/rubrics/NN-topic.json
    copy = os.path.join(sys.argv[3], lab["folder"] + ".json")
    shutil.copy(lab["rubric"], copy)
    lab["rubric"] = copy
json.dump(c, open(sys.argv[2], "w"), indent=1)
PY
RUBRIC="$WORK/rubrics/01-normalization-cubemap.json"
grade() { "$GRADER" --config "$WORK/config.json" grade "$@" --labs 01 --jobs 2; }

# 4. Malformed rubrics: exit 2, the file and the fault named, a results.json that says so.
bad_rubric() {  # bad_rubric NAME PATTERN PYTHON-EDIT (of `r`, the parsed rubric) | --text TEXT
  local name="$1" pattern="$2"; shift 2
  cp "$SRC/scenes/01-normalization-cubemap/rubric.json" "$RUBRIC"
  if [ "$1" = --text ]; then printf '%s' "$2" > "$RUBRIC"; else
    python3 -c "import json,sys; r=json.load(open(sys.argv[1])); $1; json.dump(r, open(sys.argv[1],'w'))" "$RUBRIC"; fi
  rm -rf "$WORK/out"
  grade "$WORK/empty" --out "$WORK/out" >"$WORK/log" 2>&1; local rc=$?
  expect "rubric: $name" 2 "$RUBRIC: $pattern" $rc "$WORK/log"
  checks=$((checks + 1))
  grep -q 'the grader could not run' "$WORK/out/results.json" 2>/dev/null && pass "rubric: $name: results.json says grading failed" \
    || fail "rubric: $name: no results.json saying grading failed"
}
bad_rubric "syntax error" "not valid JSON: .*parse error" --text '{"tests": [ {"name": "L01.T1 x",, } ]}'
bad_rubric "no tests array" 'the rubric must be an object with a "tests" array' 'r.pop("tests")'
bad_rubric "missing points" "test 1 \('L01[^']*'\): \"points\" is missing" 'r["tests"][0].pop("points")'
bad_rubric "points of the wrong type" "test 2 \('L01[^']*'\): \"points\" must be a number, not string" 'r["tests"][1]["points"]="ten"'
bad_rubric "case.kind missing" "test 1 \('L01[^']*'\): case\.\"kind\" is missing" 'r["tests"][0]["case"].pop("kind")'
bad_rubric "unknown metric" "test 1 \('L01[^']*'\): compare\.metric 'vector' is not one of" 'r["tests"][0]["compare"]["metric"]="vector"'
bad_rubric "an input from no test" "test 'L01[^']*': case\.inputs\.x\.test names no test of this rubric \('L01\.T9 nothing'\)" 'r["tests"][0]["case"]["inputs"]={"x": {"from": "reference", "test": "L01.T9 nothing", "output": "o"}}'
bad_rubric "a test that is not an object" "test 1: must be an object, not array" 'r["tests"][0]=[1]'
# Keys the grader does not read are refused by name (a misspelt tolerance would otherwise grade
# with the default), with the keys that part knows; a threshold needs its tolerance_note.
bad_rubric "a misspelt compare key" "test 1 \('L01[^']*'\): compare has an unknown key 'angel_deg' \(the metric 'vectors' knows: output, metric, tolerance_note, .*angle_deg.*\); fix the spelling or remove it" 'c=r["tests"][0]["compare"]; c["angel_deg"]=c.pop("angle_deg")'
bad_rubric "a misspelt case key" "test 9 \('L01[^']*'\): case has an unknown key 'param' \(a case knows: kind, params, inputs, student_files, cpu_seconds, wall_seconds\)" 'c=r["tests"][8]["case"]; c["param"]=c.pop("params")'
bad_rubric "a misspelt input key" "test 10 \('L01[^']*'\): case\.inputs\.cube_map has an unknown key 'outputs' \(an input knows: from, test, output\)" 'i=r["tests"][9]["case"]["inputs"]["cube_map"]; i["outputs"]=i.pop("output")'
bad_rubric "an unknown key of a test" "test 3 \('L01[^']*'\): the test has an unknown key 'visiblity' \(a test knows: name, points, quantity, visibility, run_with, about, case, compare\)" 'r["tests"][2]["visiblity"]=r["tests"][2].pop("visibility")'
bad_rubric "an unknown top-level key" "the rubric has an unknown key 'test_count' \(a rubric knows: lab, about, tests\)" 'r["test_count"]=12'
bad_rubric "a key of another metric" "test 9 \('L01[^']*'\): compare has an unknown key 'tolerance' \(the metric 'image' knows: .*pixel_tolerance" 'r["tests"][8]["compare"]["tolerance"]=0.1'
bad_rubric "a fraction for a whole number" "test 9 \('L01[^']*'\): compare\.\"pixel_tolerance\" must be a whole number, not a fraction" 'r["tests"][8]["compare"]["pixel_tolerance"]=8.5'
bad_rubric "a threshold without its tolerance_note" "test 1 \('L01[^']*'\): compare gives the thresholds angle_deg, unit_tolerance but no tolerance_note" 'r["tests"][0]["compare"].pop("tolerance_note")'
bad_rubric "an empty tolerance_note" "test 3 \('L01[^']*'\): compare gives the threshold tolerance but no tolerance_note" 'r["tests"][2]["compare"]["tolerance_note"]=" "'
bad_rubric "a submission's shader beside the submission's code" "test 9 \('L01[^']*'\): case.student_files needs \"run_with\": \"reference\"" 'r["tests"][8]["case"]["student_files"]=["normalize.frag"]'
bad_rubric "a source among the submission's files" "test 9 \('L01[^']*'\): case.student_files: \"cubemap.cpp\" is a source file" 'r["tests"][8]["run_with"]="reference"; r["tests"][8]["case"]["student_files"]=["cubemap.cpp"]'
bad_rubric "a misspelt cause" "test 9 \('L01[^']*'\): compare.causes has an unknown key 'unlt'" 'r["tests"][8]["compare"]["causes"]={"unlt": "x"}'
bad_rubric "partial credit without groups" "test 3 \('L01[^']*'\): compare.partial_credit is true without groups and a partial_credit_note" 'r["tests"][2]["compare"]["partial_credit"]=True'
cp "$SRC/scenes/01-normalization-cubemap/rubric.json" "$RUBRIC"

# The schema (grader/rubric_schema.cpp) against the code and the doc: its compare keys are the
# ones the metrics, grading_score.cpp and grading_grade.cpp name (tolerance_note and partial_credit_note are read by
# people only, and load_rubric requires them), and
# docs/grader.md holds its table as `bumplab_grader rubric-keys` prints it.
checks=$((checks + 1))
# The case's keys are read beside them (grading_grade.cpp's case_spec): not compare keys.
case_keys="$("$GRADER" rubric-keys | awk -F' [|] ' '$1 ~ /^[|] `case`$/ {print $2}' | tr -d '`')"
code_keys="$( { grep -ohE '(spec|cmp)\.(value|contains|at)\("[a-z_]+"' "$SRC"/grader/metrics.cpp "$SRC"/grader/metrics_geometry.cpp "$SRC"/grader/metrics_tangents.cpp "$SRC"/grader/metrics_util.hpp "$SRC"/grader/grading_score.cpp "$SRC"/grader/grading_grade.cpp
                grep -ohE 'named_output\(spec, "[a-z_]+"' "$SRC"/grader/metrics_geometry.cpp "$SRC"/grader/metrics_tangents.cpp; } | grep -oE '"[a-z_]+"' | tr -d '"' | grep -vx 'case\|compare' | grep -vxF "$case_keys" | sort -u)"
schema_keys="$("$GRADER" rubric-keys | awk -F' [|] ' '$1 ~ /^[|] `compare`/ {print $2}' | tr -d '`' | grep -vx 'tolerance_note\|partial_credit_note' | sort -u)"
if [ "$code_keys" = "$schema_keys" ]; then pass "rubric schema: its compare keys are those the code reads ($(echo $schema_keys | wc -w))"
else fail "rubric schema: compare keys read by the code but not in grader/rubric_schema.cpp: $(comm -23 <(echo "$code_keys") <(echo "$schema_keys") | tr '\n' ' ')/ listed there but read by no code: $(comm -13 <(echo "$code_keys") <(echo "$schema_keys") | tr '\n' ' ')"; fi
checks=$((checks + 1))
sed -n '/^<!-- rubric-keys: begin/,/^<!-- rubric-keys: end/p' "$SRC/docs/grader.md" | sed '1d;$d' > "$WORK/doc-keys"
if "$GRADER" rubric-keys | diff -u "$WORK/doc-keys" - > "$WORK/log"; then pass "rubric schema: docs/grader.md's table of keys is the schema's"
else fail "rubric schema: docs/grader.md's table of keys differs from \`bumplab_grader rubric-keys\` (paste its output between the rubric-keys lines):"; sed 's/^/    /' "$WORK/log" >&2; fi

# 5. An empty submission: graded as the stubs, and said so (exit 0: every test was judged).
rm -rf "$WORK/out"
grade "$WORK/empty" --out "$WORK/out" >"$WORK/log" 2>&1; rc=$?
expect "empty submission" 0 "holds none of the files the labs ask for" $rc "$WORK/log"

# 6. An unreadable submission (a file of mode 000, graded by another user): refused, named.
if command -v setpriv >/dev/null && [ "$(id -u)" -eq 0 ]; then
  mkdir -p "$WORK/unreadable/01-normalization-cubemap" "$WORK/out-u"
  cp "$SRC/labs/01-normalization-cubemap/cubemap.cpp" "$WORK/unreadable/01-normalization-cubemap/"
  chmod 000 "$WORK/unreadable/01-normalization-cubemap/cubemap.cpp"
  chmod -R a+rX "$WORK/config.json" "$WORK/rubrics"; chmod a+x "$WORK"; chmod a+rx "$WORK/unreadable" "$WORK/unreadable/01-normalization-cubemap"
  chown 65534 "$WORK/out-u"
  setpriv --reuid=65534 --regid=65534 --clear-groups --inh-caps=-all \
    "$GRADER" --config "$WORK/config.json" grade "$WORK/unreadable" --out "$WORK/out-u" --labs 01 >"$WORK/log" 2>&1; rc=$?
  expect "unreadable submission" 1 "cubemap.cpp: cannot be read \(Permission denied\)" $rc "$WORK/log"
else
  echo "(not root: the unreadable-submission check needs setpriv as root; skipped)"
fi

# 7. The grader on a full disk: its scratch folder (in TMPDIR) and reports on a 64 KiB tmpfs.
# The compile cannot write its library; that must not be graded as the student's compile error.
in_tiny_disk "$WORK/g" env TMPDIR="$WORK/g" "$GRADER" --config "$WORK/config.json" grade "$SRC/solutions" --out "$WORK/g" --labs 01 --jobs 2 >"$WORK/log" 2>&1; rc=$?
expect "grader, full disk" 1 "the disk holding $WORK/g/bumplab-grade-[A-Za-z0-9]+ is full" $rc "$WORK/log"
# The same with the build on the same disk as the scratch folder would only fill up later;
# across disks the views' first copy (the 40 MB precompiled header) meets the full disk.
checks=$((checks + 1))
if grep -vx 'results.json\|images' "$WORK/g.ls" | grep -q .; then fail "grader, full disk: left $(tr '\n' ' ' < "$WORK/g.ls")"; else pass "grader, full disk: only results.json (grading failed) left"; fi

echo "$((checks - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
