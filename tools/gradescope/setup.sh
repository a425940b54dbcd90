#!/usr/bin/env bash
# Gradescope runs this once, as root, while it builds the autograder's image, in the folder the
# zip was unpacked into (/autograder/source). It
#   1. installs the Ubuntu/Debian packages of gradescope/packages.txt that are missing (apt-get),
#   2. builds only what grading needs into build/: the grader, lab 01's executable (the renderer's
#      identity) and, for each lab of gradescope/labs.txt, its probe and the reference's library,
#      with the GL loader of gradescope/glad/ (tools/gradescope/glad_bundled.sh),
#   3. grades solutions/ once: that fills build/grader/reference-cache/, so that a student's run
#      does not compute the reference again, and checks the whole chain (a GL context, the
#      compiler, the sandbox) on this image: the reference must get full marks.
# Any failure stops the build of the image with a message saying what to do.
# Made by ./bumplab gradescope (tools/gradescope/pack.py); docs/instructor.md#gradescope.
set -euo pipefail

SOURCE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
BUILD="$SOURCE/build"
JOBS="$(nproc 2>/dev/null || echo 2)"
say() { echo "bumplab setup: $*"; }
die() { echo "bumplab setup: $*" >&2; exit 1; }

for f in gradescope/packages.txt gradescope/labs.txt gradescope/glad-api.txt CMakeLists.txt; do
  [ -f "$SOURCE/$f" ] || die "$SOURCE/$f is missing: this is not a zip made by ./bumplab gradescope; make it again"
done
chmod +x "$SOURCE/run_autograder" "$SOURCE/tools/gradescope/glad_bundled.sh"
if [ -r /etc/os-release ]; then
  # shellcheck disable=SC1091
  . /etc/os-release
  say "base image: ${PRETTY_NAME:-unknown}"
fi

# --- 1. packages ---------------------------------------------------------------------------
# NAME? is installed only where the image's release has it: libosmesa6-dev (Mesa 25.1 removed
# OSMesa; without it the grader renders with EGL, framework/context.hpp). NAME?FILE is that, and
# FILE present counts as NAME: binutils-gold?/usr/bin/ld.gold (gold comes with binutils on
# Debian 12 and Ubuntu 22.04; without it students' libraries are linked with ld.bfd).
mapfile -t packages < <(grep -v '^\s*\(#\|$\)' "$SOURCE/gradescope/packages.txt")
missing=()
optional=()
for p in "${packages[@]}"; do
  name="${p%%\?*}" stands_for=""
  case "$p" in *\??*) stands_for="${p#*\?}" ;; esac
  [ -n "$stands_for" ] && [ -e "$stands_for" ] && continue
  status="$(dpkg-query -W -f='${Status}' "$name" 2>/dev/null || true)"
  [ "$status" = "install ok installed" ] && continue
  case "$p" in *\?*) optional+=("$name") ;; *) missing+=("$p") ;; esac
done
if [ ${#missing[@]} -gt 0 ] || [ ${#optional[@]} -gt 0 ]; then
  [ "$(id -u)" -eq 0 ] || die "missing packages ${missing[*]} ${optional[*]}, and not root: run as root, or apt-get install -y ${missing[*]} ${optional[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq || die "apt-get update failed (no network while the image is built?)"
  for p in "${optional[@]}"; do
    if [ -n "$(apt-cache policy "$p" 2>/dev/null | sed -n 's/^ *Candidate: *//p' | grep -v '(none)')" ]; then
      missing+=("$p")
    else
      case "$p" in
        libosmesa6-dev) why="the grader renders with EGL" ;;
        binutils-gold) why="students' libraries are linked with ld.bfd" ;;
        *) why="the grader does without it" ;;
      esac
      say "$p is not in this release (${PRETTY_NAME:-unknown}): skipped, $why"
    fi
  done
fi
if [ ${#missing[@]} -gt 0 ]; then
  say "installing ${missing[*]}"
  # One at a time after a failed batch, so that the message names the package that does not exist.
  if ! apt-get install -y -qq --no-install-recommends "${missing[@]}"; then
    for p in "${missing[@]}"; do
      apt-get install -y -qq --no-install-recommends "$p" \
        || die "package '$p' cannot be installed on this image (${PRETTY_NAME:-unknown}); docs/instructor.md#gradescope lists what each base image has"
    done
  fi
else
  say "all ${#packages[@]} packages are installed"
fi

# --- 2. build --------------------------------------------------------------------------------
mapfile -t labs < <(grep -v '^\s*\(#\|$\)' "$SOURCE/gradescope/labs.txt")
targets=(bumplab_grader lab01)
ids=()
for lab in "${labs[@]}"; do
  nn="${lab%%-*}"
  targets+=("lab${nn}_probe" "lab${nn}_solution_shared")
  ids+=("$nn")
done
if [ ! -f "$BUILD/build.ninja" ]; then
  cmake -S "$SOURCE" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DGLAD_EXECUTABLE="$SOURCE/tools/gradescope/glad_bundled.sh" \
    || die "CMake could not configure the build (see above): a package of an older version than Debian 12's?"
fi
say "building ${targets[*]} with $JOBS jobs"
# shellcheck disable=SC2046  # one --target per word
cmake --build "$BUILD" -j "$JOBS" $(printf -- '--target %s ' "${targets[@]}") \
  || die "the build failed (see the compiler's messages above)"

# --- 3. the reference, once --------------------------------------------------------------------
check="$(mktemp -d "${TMPDIR:-/tmp}/bumplab-setup-XXXXXX")"
trap 'rm -rf "$check"' EXIT
say "grading solutions/ once (labs ${ids[*]}): fills the reference cache"
status=0
"$BUILD/bin/bumplab_grader" --config "$BUILD/grader/config.json" grade "$SOURCE/solutions" \
  --out "$check" --labs "$(IFS=,; echo "${ids[*]}")" --jobs "$JOBS" >"$check/grader.log" 2>&1 || status=$?
python3 - "$check" "$status" <<'PY' || { cat "$check/grader.log"; die "the reference does not grade itself with full marks on this image: see above"; }
import html, json, os, re, sys
r = json.load(open(sys.argv[1] + "/results.json"))
if os.path.exists(sys.argv[1] + "/report.html"):
    for note in re.findall(r'<p class="note">(.*?)</p>', open(sys.argv[1] + "/report.html").read()):
        print("bumplab setup: " + html.unescape(note))
got, most = r["score"], sum(t["max_score"] for t in r["tests"])
failed = [t["name"] for t in r["tests"] if t["status"] != "passed"]
print(f"bumplab setup: the reference scores {got:g} / {most:g}")
sys.exit(0 if sys.argv[2] == "0" and got == most and most > 0 and not failed else 1)
PY
say "ready: $(find "$BUILD/grader/reference-cache" -name manifest.json | wc -l) reference outputs cached"
