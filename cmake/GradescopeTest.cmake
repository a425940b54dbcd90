# instructor-only: the instructors' Gradescope packaging test
# ./bumplab gradescope, end to end in a fake /autograder (tools/gradescope/test_gradescope.py):
# the zip for lab 01 is made and unpacked into a temporary folder, its setup.sh builds its own
# copy of the grader there and primes the reference cache, and its run_autograder grades the
# reference (full marks), a wrong submission of the corpus (its failing tests), an empty one,
# garbage and a grader out of time (a valid results.json each), each run in a 768 MiB memory
# cgroup where the machine allows one, its peak memory measured and printed.
# It builds the grader once more (about 2 minutes of the 2-core machine's time without ccache).
if(BUMPLAB_HAVE_SOLUTIONS)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME "gradescope autograder in a fake /autograder"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/gradescope/test_gradescope.py
            --work ${CMAKE_BINARY_DIR}/gradescope-test)
  # Its setup.sh's build compiles through the main build's ccache where there is one
  # (CMakeLists.txt): the zip's sources are the tree's.
  set_tests_properties("gradescope autograder in a fake /autograder" PROPERTIES TIMEOUT 600 COST 60
    ENVIRONMENT "BUMPLAB_CCACHE_DIR=${BUMPLAB_CCACHE_DIR}")
endif()
