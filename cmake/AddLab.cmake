# add_lab(NN-topic STUDENT files... SCENE files... [TESTS files...] [GL_TESTS files...]
#         [USES MM...] [TEST_LINK libraries...] [PROBE probe.cpp])
#
# Called once per lab, by the lab's own scenes/NN-topic/lab.cmake (scenes/CMakeLists.txt
# includes every one it finds). STUDENT names the files a student edits, found in
# labs/NN-topic/ and, with the same names, in solutions/NN-topic/; their .cpp files form the
# lab library, the others (shaders) are read at run time from the same folder. SCENE, the
# tests and the probe's cases live in scenes/NN-topic/ with the lab's header (labNN.hpp), which
# students do not edit, and its rubric (rubric.json).
#
# Targets, for lab 02: lab02 (student's code) and lab02_solution (the reference; only when
# solutions/ exists), the test executables lab02_test / lab02_gl_test against the solution, and
# lab02_student_test / lab02_student_gl_test against the student's code. USES 05 links lab 05's
# code of the same tree (lab 06 calls lab 05's Lengyel tangents); a lab's number is above those
# it uses, so it is included after them.
# PROBE adds the grader's probe host labNN_probe (grader/probe/probe_launcher.cpp, then
# liblabNN_probe.so: the probe runtime grader/probe/, the scene and the lab's cases,
# scenes/NN-topic/probe.cpp), which loads the lab's code from liblabNN_code.so at run time: the
# stubs' build lies in build/grader/lib/student, the reference's in build/grader/lib/solution,
# a submission's wherever the grader compiles it.
# TEST_LINK links more libraries into the TESTS executable and exports its symbols
# (ENABLE_EXPORTS, -rdynamic), so that a shared library calls back into functions the tests
# define: lab 06 links libGLU and records gluSphere's glVertex3f calls.
set(BUMPLAB_SCENES_DIR ${CMAKE_SOURCE_DIR}/scenes)

function(add_lab folder)
  cmake_parse_arguments(LAB "" "" "STUDENT;SCENE;TESTS;GL_TESTS;USES;TEST_LINK;PROBE" ${ARGN})
  string(SUBSTRING ${folder} 0 2 nn)
  set(id lab${nn})
  set(scene_dir ${BUMPLAB_SCENES_DIR}/${folder})
  set(student_cpp ${LAB_STUDENT})
  list(FILTER student_cpp INCLUDE REGEX "\\.cpp$")
  set_property(GLOBAL APPEND PROPERTY BUMPLAB_LABS ${folder})
  set_property(GLOBAL PROPERTY BUMPLAB_LAB_${nn}_FILES ${LAB_STUDENT})
  set_property(GLOBAL PROPERTY BUMPLAB_LAB_${nn}_DIR ${scene_dir})
  set_property(GLOBAL PROPERTY BUMPLAB_LAB_${nn}_USES ${LAB_USES})

  # The scene and the tests, compiled once and linked with either tree's lab library.
  list(TRANSFORM LAB_SCENE PREPEND ${scene_dir}/ OUTPUT_VARIABLE scene_sources)
  add_library(${id}_scene OBJECT ${scene_sources})
  set_target_properties(${id}_scene PROPERTIES POSITION_INDEPENDENT_CODE ON)  # also in liblabNN_probe.so
  target_include_directories(${id}_scene PUBLIC ${scene_dir} ${BUMPLAB_SCENES_DIR})
  target_link_libraries(${id}_scene PUBLIC bumplab_gl)
  # scenes/common for the scene's code, in every program that links the scene's objects.
  bumplab_build_paths(${id}_scene COMMON_DIR "${BUMPLAB_SCENES_DIR}/common")
  foreach(used ${LAB_USES})
    get_property(used_dir GLOBAL PROPERTY BUMPLAB_LAB_${used}_DIR)
    target_include_directories(${id}_scene PUBLIC ${used_dir})
  endforeach()
  target_compile_options(${id}_scene PRIVATE -Wall -Wextra)

  set(trees student)
  if(BUMPLAB_HAVE_SOLUTIONS AND EXISTS ${BUMPLAB_SOLUTIONS_DIR}/${folder})
    list(APPEND trees solution)
  endif()
  foreach(tree ${trees})
    if(tree STREQUAL "student")
      set(tree_dir ${CMAKE_SOURCE_DIR}/labs/${folder})
      set(suffix "")
      set(test_suffix _student)
    else()
      set(tree_dir ${BUMPLAB_SOLUTIONS_DIR}/${folder})
      set(suffix _solution)
      set(test_suffix "")
    endif()
    list(TRANSFORM student_cpp PREPEND ${tree_dir}/ OUTPUT_VARIABLE lib_sources)
    add_library(${id}${suffix}_code STATIC ${lib_sources})
    target_include_directories(${id}${suffix}_code PUBLIC ${scene_dir} ${BUMPLAB_SCENES_DIR})
    target_link_libraries(${id}${suffix}_code PUBLIC bumplab_core)
    foreach(used ${LAB_USES})
      target_link_libraries(${id}${suffix}_code PUBLIC lab${used}${suffix}_code)
    endforeach()

    add_executable(${id}${suffix} ${BUMPLAB_SCENES_DIR}/lab_main.cpp)
    target_link_libraries(${id}${suffix} PRIVATE ${id}_scene ${id}${suffix}_code)
    target_compile_definitions(${id}${suffix} PRIVATE BUMPLAB_PROGRAM="${id}${suffix}")
    bumplab_build_paths(${id}${suffix} LAB_DIR "${tree_dir}" SCENE_DIR "${scene_dir}")

    foreach(kind TESTS GL_TESTS)
      if(NOT LAB_${kind})
        continue()
      endif()
      if(kind STREQUAL "TESTS")
        set(exe ${id}${test_suffix}_test)
        set(label "")
      else()
        set(exe ${id}${test_suffix}_gl_test)
        set(label " gl")
      endif()
      list(TRANSFORM LAB_${kind} PREPEND ${scene_dir}/ OUTPUT_VARIABLE test_sources)
      add_executable(${exe} ${test_sources})
      target_link_libraries(${exe} PRIVATE ${id}_scene ${id}${suffix}_code bumplab_test_main)
      bumplab_build_paths(${exe} LAB_DIR "${tree_dir}" SCENE_DIR "${scene_dir}")
      if(kind STREQUAL "TESTS" AND LAB_TEST_LINK)
        target_link_libraries(${exe} PRIVATE ${LAB_TEST_LINK})
        set_target_properties(${exe} PROPERTIES ENABLE_EXPORTS ON)
      endif()
      if(tree STREQUAL "student" AND BUMPLAB_EXPECT_STUBS)
        # The shipped stubs: every task test must fail, by assertion, not by a crash.
        add_test(NAME "${id}${label} stubs fail cleanly"
          COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${exe}> -DPREFIX=L${nn}.
                  -P ${CMAKE_SOURCE_DIR}/cmake/CheckStubs.cmake)
        if(kind STREQUAL "GL_TESTS")
          set_tests_properties("${id}${label} stubs fail cleanly" PROPERTIES LABELS gl)
        endif()
      else()
        if(tree STREQUAL "student")
          set(prefix "${id}${label}: ")
        else()
          set(prefix "${id}${label} solution: ")
        endif()
        if(kind STREQUAL "GL_TESTS")
          bumplab_discover_gl_tests(${exe} "${prefix}")  # label gl, bumplab-skip (framework/)
        else()
          # A test whose input is missing (a Khronos model) prints "bumplab-skip: ...".
          doctest_discover_tests(${exe} TEST_PREFIX "${prefix}" PROPERTIES SKIP_REGULAR_EXPRESSION "bumplab-skip:")
        endif()
      endif()
    endforeach()
  endforeach()

  if(LAB_PROBE AND BUMPLAB_WITH_GRADER)
    bumplab_add_probe(${folder} ${nn} "${student_cpp}" "${LAB_PROBE}" "${LAB_USES}" "${trees}")
  endif()
endfunction()

# MinGW-w64: a DLL with its C++ runtime (libstdc++, libgcc, winpthread) linked in, as the
# programs are (tools/windows/mingw-w64-x86_64.cmake), so that it loads from any folder without
# MinGW's DLLs on PATH; the grader's compiles of the lab's code do the same (grader/CMakeLists.txt).
# --exclude-libs: a DLL exports its own functions only, not those of the static libraries in it
# (the framework's core, which the probe's DLL has a copy of too).
function(bumplab_static_runtime target)
  if(MINGW)
    target_link_options(${target} PRIVATE -static -Wl,--exclude-libs,ALL)
  endif()
endfunction()

# The probe host of one lab and the lab's code as shared libraries, one per tree.
function(bumplab_add_probe folder nn student_cpp probe_sources uses trees)
  set(id lab${nn})
  set(scene_dir ${BUMPLAB_SCENES_DIR}/${folder})
  foreach(tree ${trees})
    if(tree STREQUAL "student")
      set(tree_dir ${CMAKE_SOURCE_DIR}/labs/${folder})
    else()
      set(tree_dir ${BUMPLAB_SOLUTIONS_DIR}/${folder})
    endif()
    list(TRANSFORM student_cpp PREPEND ${tree_dir}/ OUTPUT_VARIABLE lib_sources)
    add_library(${id}_${tree}_shared SHARED ${lib_sources})
    target_include_directories(${id}_${tree}_shared PRIVATE ${scene_dir} ${BUMPLAB_SCENES_DIR})
    foreach(used ${uses})
      get_property(used_dir GLOBAL PROPERTY BUMPLAB_LAB_${used}_DIR)
      target_include_directories(${id}_${tree}_shared PRIVATE ${used_dir})
      target_link_libraries(${id}_${tree}_shared PRIVATE lab${used}_${tree}_shared)
    endforeach()
    target_link_libraries(${id}_${tree}_shared PRIVATE bumplab_core)
    # On Windows a DLL is a "runtime" file (its import library, liblabNN_code.dll.a, an
    # "archive" one): both in the same folder.
    set_target_properties(${id}_${tree}_shared PROPERTIES
      OUTPUT_NAME ${id}_code
      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/grader/lib/${tree}
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/grader/lib/${tree}
      ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/grader/lib/${tree})
    bumplab_static_runtime(${id}_${tree}_shared)
  endforeach()
  # The probe in two parts (grader/probe/probe_launcher.cpp says why): the library that holds the
  # probe's cases, the scene and the framework, and needs the lab's code (liblabNN_probe.so),
  # and the executable that installs the system call filter and then loads it.
  # The probe's cases are the lab's: scenes/NN-topic/probe.cpp, which includes the lab's
  # header and the probe runtime (grader/probe/, below the labs: it includes only the framework
  # and the system call filter).
  list(TRANSFORM probe_sources PREPEND ${scene_dir}/ OUTPUT_VARIABLE probe_files)
  add_library(${id}_probe_lib SHARED ${probe_files} $<TARGET_OBJECTS:${id}_scene>
    ${CMAKE_SOURCE_DIR}/grader/probe/probe_render.cpp ${CMAKE_SOURCE_DIR}/grader/probe/probe_main.cpp)
  target_include_directories(${id}_probe_lib PRIVATE ${scene_dir} ${BUMPLAB_SCENES_DIR})
  target_link_libraries(${id}_probe_lib PRIVATE bumplab_probe ${id}_student_shared)
  foreach(used ${uses})
    get_property(used_dir GLOBAL PROPERTY BUMPLAB_LAB_${used}_DIR)
    target_include_directories(${id}_probe_lib PRIVATE ${used_dir})
    target_link_libraries(${id}_probe_lib PRIVATE lab${used}_student_shared)
  endforeach()
  bumplab_build_paths(${id}_probe_lib SCENE_DIR "${scene_dir}")  # COMMON_DIR: the scene's objects
  # No run path: the grader says where the lab's library is (LD_LIBRARY_PATH), and a probe
  # started without it fails at once instead of quietly loading the stubs.
  # (On Windows the grader names the folder in BUMPLAB_PROBE_LIBRARIES, and the lab's DLL is
  # looked for beside the probe's: grader/probe/probe_launcher.cpp.)
  set_target_properties(${id}_probe_lib PROPERTIES SKIP_BUILD_RPATH ON OUTPUT_NAME ${id}_probe
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/grader/lib/probe
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/grader/lib/probe
    ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/grader/lib/probe)
  bumplab_static_runtime(${id}_probe_lib)
  add_executable(${id}_probe ${CMAKE_SOURCE_DIR}/grader/probe/probe_launcher.cpp)
  target_compile_definitions(${id}_probe PRIVATE BUMPLAB_PROBE_LIBRARY="$<TARGET_FILE_NAME:${id}_probe_lib>")
  target_link_libraries(${id}_probe PRIVATE bumplab_probe_filter ${CMAKE_DL_LIBS})  # grader/CMakeLists.txt
  target_compile_options(${id}_probe PRIVATE -Wall -Wextra)
  add_dependencies(${id}_probe ${id}_probe_lib)
  set_property(GLOBAL APPEND PROPERTY BUMPLAB_PROBE_LABS ${folder})
endfunction()
