# instructor-only: the instructors' test of the student kit
# The student kit (./bumplab student-kit, tools/student-kit/): made into the build folder,
# grepped for solution code and hidden tests, then built and used as a student would (its
# ./bumplab test with the stubs must fail on the tasks' tests; with the solutions copied into
# its labs/, ./bumplab test must pass and ./bumplab check give full marks; with a wrong lab 05
# from the grader's corpus, ./bumplab check 05 must give grading's verdicts). Only in the
# instructors' tree: a kit is made from solutions/.
# It builds a whole second tree. Where the main build compiles through ccache (CMakeLists.txt),
# the kit's build uses the same cache and flags (--ccache-dir, --build-type), so it compiles
# little but the kit's own differences; without ccache it builds unoptimised (--quick-build,
# see test_kit.py), which takes both of CI's cores for minutes (about 420 CPU-seconds). It
# starts first (the lowest test numbers do) and the short tests fill the gaps of its build.
if(BUMPLAB_HAVE_SOLUTIONS AND EXISTS ${CMAKE_SOURCE_DIR}/tools/student-kit/test_kit.py)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME "student kit: built, tested and checked like a student's copy"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/student-kit/test_kit.py
            --root ${CMAKE_SOURCE_DIR} --build ${CMAKE_BINARY_DIR} --work ${CMAKE_BINARY_DIR}/student-kit-test --quick-build
            --ccache-dir "${BUMPLAB_CCACHE_DIR}" --build-type ${CMAKE_BUILD_TYPE})
  set_tests_properties("student kit: built, tested and checked like a student's copy"
    PROPERTIES TIMEOUT 1500 LABELS kit COST 400)  # COST: started first (docs/performance.md)
endif()
