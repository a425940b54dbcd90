# instructor-only: the developers' sanitizer builds
# The sanitizer and fuzzing tests (fuzz/, docs/architecture.md). None of them is built by the
# main build: the first one configures and builds a second, small tree, build/sanitize/
# (fuzz/CMakeLists.txt: the framework's core and mesh I/O, the labs' solution code, their
# pure unit tests and the fuzzers), with AddressSanitizer + UndefinedBehaviorSanitizer, and
# the others run what it built. Without clang or its libFuzzer runtime the sanitized tree is
# built with g++ and the fuzzers skip (exit 77), saying why.
#
#   ctest -R 'sanitize|fuzz|full disk'     all of them (about 3 min on 2 cores, most of it the build)
set(BUMPLAB_SANITIZE_DIR ${CMAKE_BINARY_DIR}/sanitize)
set(sanitize_sh ${CMAKE_SOURCE_DIR}/fuzz/sanitize.sh)

add_test(NAME "sanitize: build the ASan+UBSan tree"
  COMMAND bash ${sanitize_sh} build ${BUMPLAB_SANITIZE_DIR})
set_tests_properties("sanitize: build the ASan+UBSan tree" PROPERTIES
  FIXTURES_SETUP bumplab_sanitize SKIP_RETURN_CODE 77 TIMEOUT 900 COST 200)
if(BUMPLAB_CCACHE_DIR)  # it compiles through the main build's ccache folder (CMakeLists.txt)
  set_tests_properties("sanitize: build the ASan+UBSan tree" PROPERTIES
    ENVIRONMENT "BUMPLAB_CCACHE_DIR=${BUMPLAB_CCACHE_DIR}")
endif()

add_test(NAME "sanitize: unit tests under ASan+UBSan"
  COMMAND bash ${sanitize_sh} unit ${BUMPLAB_SANITIZE_DIR})
set_tests_properties("sanitize: unit tests under ASan+UBSan" PROPERTIES
  FIXTURES_REQUIRED bumplab_sanitize TIMEOUT 300)

# Each fuzzer runs a fixed number of inputs from the seeds with a fixed seed: the same inputs
# on every machine (10 CPU seconds or less each, measured on the 2-core machine; raise RUNS to
# fuzz longer).
# A found bug fails the test and keeps its input in build/sanitize/fuzz-artifacts/.
foreach(format_runs obj:80000 gltf:30000 png:80000)
  string(REPLACE ":" ";" fr ${format_runs})
  list(GET fr 0 format)
  list(GET fr 1 runs)
  add_test(NAME "fuzz: ${format} reader"
    COMMAND bash ${sanitize_sh} fuzz ${BUMPLAB_SANITIZE_DIR} ${format} ${runs})
  set_tests_properties("fuzz: ${format} reader" PROPERTIES
    FIXTURES_REQUIRED bumplab_sanitize SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# The grader's readers of what a child leaves (fuzz/fuzz_run_folder.cpp): each input a whole
# run folder, made and removed, so far fewer inputs in the same time (500: about 8 CPU seconds
# on the 2-core machine, most of it the file system's).
add_test(NAME "fuzz: run folders (the grader's readers)"
  COMMAND bash ${sanitize_sh} fuzz ${BUMPLAB_SANITIZE_DIR} run_folder 500)
set_tests_properties("fuzz: run folders (the grader's readers)" PROPERTIES
  FIXTURES_REQUIRED bumplab_sanitize SKIP_RETURN_CODE 77 TIMEOUT 300)

# A full disk (ENOSPC), a file-size limit (EFBIG) and malformed rubrics, for real: the
# grader and the framework's writers in a tiny tmpfs (bubblewrap), fuzz/full_disk.sh.
add_test(NAME "full disk and bad rubrics: clear errors, no partial files"
  COMMAND bash ${CMAKE_SOURCE_DIR}/fuzz/full_disk.sh ${CMAKE_BINARY_DIR})
set_tests_properties("full disk and bad rubrics: clear errors, no partial files" PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 300)
