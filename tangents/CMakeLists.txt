# tangents/: the instructors' code beyond solutions/, kept out of framework/ and out of the
# student kit (tools/student-kit/make_kit.py leaves the folder out): lab 05's Lengyel method on
# threads, for meshes of millions of triangles (tangents.hpp). It is lab 05's answer, so it
# depends on the framework and, in its test, on the labs; nothing in framework/ depends on it.
add_library(bumplab_tangents STATIC tangents.cpp)
target_link_libraries(bumplab_tangents PUBLIC bumplab_core)  # threads: bumplab::parallel_for
target_compile_options(bumplab_tangents PRIVATE -Wall -Wextra)

# generate_tangents against lab 05's reference (solutions/05-lengyel) on the labs' meshes: the
# lab libraries are defined later (scenes/), which CMake resolves when it generates. Without
# the solutions only the thread-count and determinism tests are compiled.
add_executable(tangents_test tangents_test.cpp)
target_link_libraries(tangents_test PRIVATE bumplab_tangents bumplab_meshio bumplab_test_main)
set(paths SOURCE_DIR "${CMAKE_SOURCE_DIR}" GLTF_ASSETS "${CMAKE_SOURCE_DIR}/../shared/assets/gltf")
if(EXISTS ${BUMPLAB_SOLUTIONS_DIR}/04-torus AND EXISTS ${BUMPLAB_SOLUTIONS_DIR}/05-lengyel
   AND EXISTS ${BUMPLAB_SOLUTIONS_DIR}/06-glusphere)
  target_link_libraries(tangents_test PRIVATE lab04_solution_code lab06_solution_code)
  target_compile_definitions(tangents_test PRIVATE BUMPLAB_LAB_REFERENCE=1)
  list(APPEND paths LAB_MESHES "${CMAKE_BINARY_DIR}/lab_meshes")
  set(mesh_fixture FIXTURES_REQUIRED lab_meshes)  # the labs' meshes, scenes/CMakeLists.txt
endif()
bumplab_build_paths(tangents_test ${paths})
# Named for the fast generator: "reference" is the solutions' side (docs/conventions.md).
doctest_discover_tests(tangents_test TEST_PREFIX "fast generator: " PROPERTIES ${mesh_fixture})
