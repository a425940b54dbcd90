# One line per lab: the student's files (in labs/ and solutions/), the scene, the tests.
add_lab(01-normalization-cubemap
  STUDENT cubemap.cpp normalize.frag
  SCENE scene.cpp
  TESTS lab01_test.cpp
  GL_TESTS lab01_gl_test.cpp
  PROBE 01-normalization-cubemap.cpp)
add_lab(02-brick-wall
  STUDENT bricks.cpp wall.vert wall.frag
  SCENE scene.cpp
  TESTS lab02_test.cpp
  GL_TESTS lab02_gl_test.cpp
  PROBE 02-brick-wall.cpp)
add_lab(03-two-planes
  STUDENT rotation.cpp planes.vert planes.frag
  SCENE scene.cpp
  TESTS lab03_test.cpp
  GL_TESTS lab03_gl_test.cpp
  PROBE 03-two-planes.cpp)
add_lab(04-torus
  STUDENT torus.cpp torus.vert torus.frag
  SCENE scene.cpp
  TESTS lab04_test.cpp
  GL_TESTS lab04_gl_test.cpp
  PROBE 04-torus.cpp)
add_lab(05-lengyel
  STUDENT tangents.cpp
  SCENE scene.cpp
  TESTS lab05_test.cpp
  GL_TESTS lab05_gl_test.cpp
  PROBE 05-lengyel.cpp)
# `bumplab tangents`: lab 05's tangents on any mesh file, one executable per tree (tangents,
# tangents_solution); and the Khronos glTF validator on what the reference exports. The
# reference's runs tangents/tangents.hpp (lab 05's method on threads) where the framework has it;
# both run framework/mikktspace.hpp with --method mikktspace where it is.
foreach(tree "" _solution)
  if(TARGET lab05${tree}_code)
    add_executable(tangents${tree} 05-lengyel/tangents_main.cpp)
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
# lab06_glu_test.cpp records libGLU's gluSphere by defining glVertex3f and the like in the test
# executable (-rdynamic): symbol interposition of Linux's shared libraries. Windows' GLU32.dll and
# macOS's framework bind to their own GL, so there lab 06 has its other tests only.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(lab06_glu lab06_glu_test.cpp TEST_LINK GLU)
else()
  set(lab06_glu "")
endif()
add_lab(06-glusphere
  STUDENT sphere.cpp
  SCENE scene.cpp
  TESTS lab06_test.cpp ${lab06_glu}
  GL_TESTS lab06_gl_test.cpp
  USES 05
  PROBE 06-glusphere.cpp)

# Lab 05's solution against lab 04's analytic torus tangents (figures in the lab 05 handout).
if(TARGET lab04_solution_code AND TARGET lab05_solution_code)
  add_executable(torus_compare_test 05-lengyel/torus_compare_test.cpp)
  target_link_libraries(torus_compare_test PRIVATE lab04_solution_code lab05_solution_code bumplab_test_main)
  doctest_discover_tests(torus_compare_test TEST_PREFIX "solution: ")
endif()
# The labs' meshes as the solutions export them (cmake/ExportMeshes.cmake), for the tests that
# compare tangent generators on real meshes (framework/mikktspace_test.cpp,
# tangents/tangents_test.cpp): the fixture lab_meshes.
if(TARGET lab04_solution AND TARGET lab05_solution AND TARGET lab06_solution)
  add_test(NAME "solutions: the labs' meshes, exported for the tangent comparisons"
    COMMAND ${CMAKE_COMMAND} -DLAB04=$<TARGET_FILE:lab04_solution> -DLAB05=$<TARGET_FILE:lab05_solution>
            -DLAB06=$<TARGET_FILE:lab06_solution> -DOUT=${CMAKE_BINARY_DIR}/lab_meshes
            -P ${CMAKE_SOURCE_DIR}/cmake/ExportMeshes.cmake)
  set_tests_properties("solutions: the labs' meshes, exported for the tangent comparisons"
    PROPERTIES FIXTURES_SETUP lab_meshes)
endif()
