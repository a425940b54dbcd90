# instructor-only: the instructors' PrairieLearn packaging test
# ./bumplab prairielearn, end to end in a fake /grade tree (tools/prairielearn/test_prairielearn.py):
# the image's build context and a question per lab are made and checked against PrairieLearn's
# documented formats, then the questions' entrypoint grades each lab's solutions (full marks)
# and stubs (their failures), a wrong lab 01 (its pictures), a lab 02 that does not compile,
# an empty submission and a grader out of time, with this build as the grader's tree.
if(BUMPLAB_HAVE_SOLUTIONS)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME "prairielearn external grader in a fake /grade"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/prairielearn/test_prairielearn.py
            --build ${CMAKE_BINARY_DIR} --work ${CMAKE_BINARY_DIR}/prairielearn-test)
  set_tests_properties("prairielearn external grader in a fake /grade" PROPERTIES TIMEOUT 600 COST 40
    SKIP_RETURN_CODE 77 SKIP_REGULAR_EXPRESSION "bumplab-skip:")
endif()
