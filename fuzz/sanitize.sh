#!/usr/bin/env bash
# The sanitizer and fuzzing tests' driver, run by ctest (cmake/Sanitizers.cmake):
#
#   fuzz/sanitize.sh build BUILD        configure (once) and build fuzz/CMakeLists.txt into BUILD
#                                       with clang++ (else g++, without the fuzzers)
#   fuzz/sanitize.sh unit BUILD         run that tree's unit tests (ASan + UBSan)
#   fuzz/sanitize.sh fuzz BUILD FORMAT RUNS
#                                       run fuzz_FORMAT (obj, gltf, png, run_folder) from
#                                       fuzz/corpus/FORMAT for RUNS inputs
#                                       (a fixed -seed, so a run is the same on every machine),
#                                       and print how many it executed
#
# Exit 0 passed, 1 failed, 77 skipped (the reason on stderr: no compiler with the sanitizers,
# no libFuzzer runtime), 2 a usage error.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
JOBS="$(nproc 2>/dev/null || echo 2)"
skip() { echo "bumplab-skip: $*" >&2; exit 77; }
die() { echo "fuzz/sanitize.sh: $*" >&2; exit "${2:-1}"; }

[ $# -ge 2 ] || die "usage: fuzz/sanitize.sh build|unit|fuzz BUILD [FORMAT RUNS]" 2
cmd="$1" build="$2"
case "$cmd" in
  build)
    if [ ! -f "$build/build.ninja" ]; then
      cxx=""
      for c in clang++ g++; do command -v "$c" >/dev/null 2>&1 && { cxx="$(command -v "$c")"; break; }; done
      [ -n "$cxx" ] || skip "no C++ compiler with AddressSanitizer found (install clang or g++)"
      # A configuration that failed half-way is started again from nothing.
      rm -rf "$build"
      # Through ccache where the main build uses it (BUMPLAB_CCACHE_DIR, CMakeLists.txt), with
      # paths relative to the repository, so that a rebuild (or a fresh clone's) compiles only
      # what changed.
      launcher=()
      if [ -n "${BUMPLAB_CCACHE_DIR:-}" ] && command -v ccache >/dev/null 2>&1; then
        launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER="$(command -v env);CCACHE_DIR=$BUMPLAB_CCACHE_DIR;CCACHE_BASEDIR=$(cd "$HERE/.." && pwd);CCACHE_NOHASHDIR=1;$(command -v ccache)")
      fi
      cmake -S "$HERE" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=None "${launcher[@]}" \
        || die "configuring the sanitized tree into $build failed (see above)"
    fi
    start=$SECONDS
    cmake --build "$build" -j "$JOBS" || die "building the sanitized tree in $build failed (see the compiler's messages above)"
    echo "sanitized tree built in $((SECONDS - start)) s: $build"
    [ -f "$build/fuzzers-off.txt" ] && echo "fuzzers not built: $(cat "$build/fuzzers-off.txt")"
    exit 0 ;;
  unit)
    [ -f "$build/CTestTestfile.cmake" ] || die "no sanitized tree in $build: run fuzz/sanitize.sh build $build first"
    exec ctest --test-dir "$build" --output-on-failure -j "$JOBS" ;;
  fuzz)
    [ $# -eq 4 ] || die "usage: fuzz/sanitize.sh fuzz BUILD FORMAT RUNS" 2
    format="$3" runs="$4"
    exe="$build/bin/fuzz_$format"
    if [ ! -x "$exe" ]; then
      [ -f "$build/fuzzers-off.txt" ] && skip "fuzz_$format not built: $(cat "$build/fuzzers-off.txt")"
      die "$exe is missing: did fuzz/sanitize.sh build $build fail?"
    fi
    # A fresh working corpus each time, grown from the committed seeds only: the same run
    # everywhere. New inputs go to work/, crashes to artifacts/ (kept for a look).
    work="$build/fuzz-work/$format" artifacts="$build/fuzz-artifacts/$format"
    rm -rf "$work"; mkdir -p "$work" "$artifacts"
    log="$build/fuzz-work/$format.log"
    # -timeout: one input taking 10 s is a hang; -malloc_limit_mb: a small input that makes a
    # reader allocate 512 MiB is a missing size check; -max_total_time only caps a slow machine.
    # Each input is written to a file (the readers take paths): in memory where there is a
    # tmpfs, in a folder removed afterwards even when the fuzzer aborted on a bug.
    # fuzz_run_folder's inputs build whole run folders (up to 32 KiB of records), and its
    # memory bound is the grader's (512 MiB: what a child's files can make a reader hold,
    # ASan's quarantine kept small so that the figure is the readers').
    max_len=8192 rss=2048 asan_extra=""
    if [ "$format" = run_folder ]; then max_len=32768 rss=512 asan_extra=":quarantine_size_mb=64"; fi
    shm=/tmp; [ -d /dev/shm ] && [ -w /dev/shm ] && shm=/dev/shm
    TMPDIR="$(mktemp -d "$shm/bumplab-fuzz-XXXXXX")"; export TMPDIR
    trap 'rm -rf "$TMPDIR"' EXIT
    set +e
    ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0$asan_extra" UBSAN_OPTIONS="print_stacktrace=1" \
      "$exe" -seed=1 -runs="$runs" -max_total_time=120 -timeout=10 -rss_limit_mb="$rss" \
        -malloc_limit_mb=512 -max_len="$max_len" -print_final_stats=1 \
        -artifact_prefix="$artifacts/" "$work" "$HERE/corpus/$format" >"$log" 2>&1
    rc=$?
    set -e
    executed="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
    seconds="$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)"
    if [ "$rc" -ne 0 ]; then
      tail -n 60 "$log" >&2
      die "fuzz_$format found a bug (exit $rc): the input is in $artifacts/; reproduce with $exe $artifacts/FILE (log: $log)"
    fi
    echo "fuzz_$format: ${executed:-?} inputs executed in ${seconds:-?} s from the seeds in fuzz/corpus/$format, no bug found"
    exit 0 ;;
  *) die "unknown command '$cmd' (build, unit, fuzz)" 2 ;;
esac
