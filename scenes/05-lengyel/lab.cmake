# Lab 05, Lengyel's method for arbitrary triangle meshes (cmake/AddLab.cmake).
add_lab(05-lengyel
  STUDENT tangents.cpp
  SCENE scene.cpp
  TESTS lab05_test.cpp
  GL_TESTS lab05_gl_test.cpp
  PROBE probe.cpp)
# `bumplab tangents`: lab 05's tangents on any mesh file, one executable per tree (tangents,
# tangents_solution); and the Khronos glTF validator on what the reference exports. The
# reference's runs tangents/tangents.hpp (lab 05's method on threads) where the framework has it;
# both run framework/mikktspace.hpp with --method mikktspace where it is.
foreach(tree "" _solution)
  if(TARGET lab05${tree}_code)
    add_executable(tangents${tree} ${CMAKE_CURRENT_LIST_DIR}/tangents_main.cpp)
    target_link_libraries(tangents${tree} PRIVATE lab05${tree}_code bumplab_meshio)
    if(tree STREQUAL "_solution" AND TARGET bumplab_tangents)
      target_link_libraries(tangents${tree} PRIVATE bumplab_tangents)
      target_compile_definitions(tangents${tree} PRIVATE BUMPLAB_FAST_TANGENTS=1)
    endif()
    # --method mikktspace, in both trees, where the framework has the generator.
    if(TARGET bumplab_mikktspace)
      target_link_libraries(tangents${tree} PRIVATE bumplab_mikktspace)
      target_compile_definitions(tangents${tree} PRIVATE BUMPLAB_MIKKTSPACE=1)
    endif()
    target_compile_definitions(tangents${tree} PRIVATE BUMPLAB_PROGRAM="tangents${tree}")
  endif()
endforeach()
if(TARGET tangents_solution)
  add_test(NAME "solutions: exported torus, vase, sphere and Khronos models pass the Khronos glTF validator"
    COMMAND ${CMAKE_COMMAND} -DLAB=$<TARGET_FILE:lab05_solution> -DTANGENTS=$<TARGET_FILE:tangents_solution>
            -DTORUS=$<TARGET_FILE:lab04_solution> -DSPHERE=$<TARGET_FILE:lab06_solution>
            -DVALIDATOR=${CMAKE_SOURCE_DIR}/tools/gltf-validator -DASSETS=${CMAKE_SOURCE_DIR}/../shared/assets/gltf
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/validate_exports -DMIKKTSPACE=$<TARGET_EXISTS:bumplab_mikktspace>
            -P ${CMAKE_SOURCE_DIR}/cmake/ValidateExports.cmake)
  set_tests_properties("solutions: exported torus, vase, sphere and Khronos models pass the Khronos glTF validator"
    PROPERTIES SKIP_REGULAR_EXPRESSION "bumplab-skip:")
endif()
# Lab 05's solution against lab 04's analytic torus tangents (figures in the lab 05 handout).
if(TARGET lab04_solution_code AND TARGET lab05_solution_code)
  add_executable(torus_compare_test ${CMAKE_CURRENT_LIST_DIR}/torus_compare_test.cpp)
  target_link_libraries(torus_compare_test PRIVATE lab04_solution_code lab05_solution_code bumplab_test_main)
  doctest_discover_tests(torus_compare_test TEST_PREFIX "solution: ")
endif()
