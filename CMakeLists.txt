# bumplab: a teaching lab framework for bump mapping in tangent space.
# Configure into build/ (the ./bumplab script does this); never in the source tree.
cmake_minimum_required(VERSION 3.22)
project(bumplab LANGUAGES C CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "bumplab does not build into the source tree: use ./bumplab, or cmake -B build")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# build/compile_commands.json: what tools/house_check.py parses each source with.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache, where it is installed (./bumplab test installs it). Its folder is the user's own
# (`ccache -k cache_dir`, ~/.cache/ccache), so a second clone of the project, a CI run on a
# fresh clone and the test suite's copies of the tree (the student kit's test, the Gradescope
# test, the sanitized tree: they are given this folder as BUMPLAB_CCACHE_DIR) compile from
# what an earlier build left there. Paths under the tree are made relative (CCACHE_BASEDIR),
# so a copy elsewhere, built in its own build/, gets the same compiler commands. Where ccache
# names no folder, build/ccache (2 GB at most); BUMPLAB_CCACHE_DIR picks another;
# -DBUMPLAB_CCACHE=OFF compiles without it.
option(BUMPLAB_CCACHE "compile through ccache where it is installed" ON)
find_program(BUMPLAB_CCACHE_PROGRAM ccache)
if(BUMPLAB_CCACHE AND BUMPLAB_CCACHE_PROGRAM)
  if(DEFINED ENV{BUMPLAB_CCACHE_DIR} AND NOT "$ENV{BUMPLAB_CCACHE_DIR}" STREQUAL "")
    set(BUMPLAB_CCACHE_DIR "$ENV{BUMPLAB_CCACHE_DIR}" CACHE PATH "ccache's folder" FORCE)
  elseif(NOT BUMPLAB_CCACHE_DIR)
    execute_process(COMMAND ${BUMPLAB_CCACHE_PROGRAM} -k cache_dir OUTPUT_VARIABLE users_cache
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE no_users_cache)
    if(no_users_cache OR users_cache STREQUAL "")
      set(users_cache "${CMAKE_BINARY_DIR}/ccache")
    endif()
    set(BUMPLAB_CCACHE_DIR "${users_cache}" CACHE PATH "ccache's folder")
  endif()
  # The size limit is ccache's own (its configuration) in the user's folder, 2 GB in the build's.
  set(ccache_size "")
  if(BUMPLAB_CCACHE_DIR STREQUAL "${CMAKE_BINARY_DIR}/ccache")
    set(ccache_size CCACHE_MAXSIZE=2G)
  endif()
  foreach(lang C CXX)
    set(CMAKE_${lang}_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_DIR=${BUMPLAB_CCACHE_DIR}
        CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${ccache_size} ${BUMPLAB_CCACHE_PROGRAM})
  endforeach()
endif()

# GLFW, GLM, doctest, zlib, stb, Dear ImGui, tinyobjloader, tinygltf, nlohmann-json: Debian's
# packages, or another system's (cmake/Dependencies.cmake).
find_package(PkgConfig)
include(cmake/Dependencies.cmake)
# The grader: on Linux with its jail; on Windows (MinGW-w64's g++: MSYS2's, or Debian's across)
# without it, for the self-check of the student's own code (the direct sandbox; each lab's code
# a DLL that its probe loads: docs/platforms.md). On macOS the build is the student's part: the
# framework, the labs, their demos and tests. -DBUMPLAB_WITH_GRADER=OFF leaves it out anywhere
# (tools/macos-profile-check).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" OR MINGW)
  option(BUMPLAB_WITH_GRADER "build the grader (Linux; Windows with MinGW-w64, without the jail)" ON)
else()
  set(BUMPLAB_WITH_GRADER OFF)
endif()
if(NOT BUMPLAB_WITH_GRADER)
  message(STATUS "${CMAKE_SYSTEM_NAME}: the student's part only (the grader is Linux's and MinGW-w64's)")
endif()
set(bumplab_sandbox_default OFF)
if(BUMPLAB_WITH_GRADER AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(bumplab_sandbox_default ON)
endif()
# The grader's Linux sandbox (grader/isolation/: bubblewrap, uids of children, the probes'
# system call filter with libseccomp), on by default with the grader. Off, the grader runs its
# children directly (the self-check of a student's own code; docs/grader.md, "The sandbox"),
# and the framework, the labs, the scenes and their tests need none of it.
option(BUMPLAB_LINUX_SANDBOX "the grader's Linux sandbox (bubblewrap, libseccomp)" ${bumplab_sandbox_default})
if(BUMPLAB_LINUX_SANDBOX)
  if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
    message(FATAL_ERROR "BUMPLAB_LINUX_SANDBOX=ON needs Linux; configure with -DBUMPLAB_LINUX_SANDBOX=OFF")
  endif()
  pkg_check_modules(SECCOMP REQUIRED IMPORTED_TARGET libseccomp)
endif()
# OSMesa where Mesa still has it (Debian 12 and 13; Mesa 25.1 removed it): then it is the
# offscreen default, else EGL, else a hidden GLFW window (framework/context.hpp: Windows and
# macOS have neither). -DBUMPLAB_WITH_OSMESA=OFF builds without it where it is installed, as on
# a newer release.
option(BUMPLAB_WITH_OSMESA "use OSMesa where pkg-config finds it" ON)
if(BUMPLAB_WITH_OSMESA AND PKG_CONFIG_FOUND)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()
if(PKG_CONFIG_FOUND)
  pkg_check_modules(EGL IMPORTED_TARGET egl)
endif()
if(NOT OSMESA_FOUND AND EGL_FOUND)
  message(STATUS "No OSMesa: offscreen rendering uses EGL")
elseif(NOT OSMESA_FOUND)
  message(STATUS "Neither OSMesa nor EGL: offscreen rendering uses a hidden GLFW window")
endif()
find_program(GLAD_EXECUTABLE glad REQUIRED)
find_program(XVFB_RUN xvfb-run)
# The interpreter of the tests and tools written in Python: the one `python3` runs, named by its
# own path (sys.executable). Where PATH holds a version manager's shim instead (pyenv's is a
# shell script: about 0.4 s a start on the 2-core machine against 0.1 s) the suite, which starts
# Python some two hundred times, would pay it each time. -DPython3_EXECUTABLE=... picks another.
if(NOT Python3_EXECUTABLE)
  find_program(BUMPLAB_PYTHON3_IN_PATH python3)
  if(BUMPLAB_PYTHON3_IN_PATH)
    execute_process(COMMAND "${BUMPLAB_PYTHON3_IN_PATH}" -c "import sys; print(sys.executable)"
                    OUTPUT_VARIABLE interpreter OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
    if(rc EQUAL 0 AND EXISTS "${interpreter}")
      set(Python3_EXECUTABLE "${interpreter}" CACHE FILEPATH "the Python interpreter of the tests (CMakeLists.txt)")
    endif()
  endif()
endif()
find_package(Python3 COMPONENTS Interpreter REQUIRED)
include(CTest)
include(doctest)

# The solutions tree is optional: a student's copy has none, and then no *_solution targets.
set(BUMPLAB_SOLUTIONS_DIR ${CMAKE_SOURCE_DIR}/solutions)
if(EXISTS ${BUMPLAB_SOLUTIONS_DIR})
  set(BUMPLAB_HAVE_SOLUTIONS ON)
else()
  set(BUMPLAB_HAVE_SOLUTIONS OFF)
endif()
# In the instructors' tree labs/ holds the shipped stubs, whose tests must fail cleanly.
option(BUMPLAB_EXPECT_STUBS "labs/ holds the shipped stubs (their tests must fail, cleanly)" ${BUMPLAB_HAVE_SOLUTIONS})

include(cmake/Gold.cmake)  # gold links the build where it can (-DBUMPLAB_GOLD=OFF: the default)
include(cmake/BuildPaths.cmake)  # the folders the demos and tests find their files in
add_subdirectory(framework)
include(cmake/AddLab.cmake)
# The instructors' code beyond solutions/ (lab 05's method on threads), where the tree has it:
# a student kit does not.
if(EXISTS ${CMAKE_SOURCE_DIR}/tangents/CMakeLists.txt)
  add_subdirectory(tangents)
endif()
add_subdirectory(scenes)
# The probes' random inputs (grader/probe/draw.hpp) as this compiler and standard library draw
# them: the numbers the shipped reference data was made with. On every system, in the student's
# kit too, the grader built or not (macOS's and Visual Studio's builds have no grader yet).
add_executable(probe_draw_test grader/probe/draw_test.cpp)
target_link_libraries(probe_draw_test PRIVATE doctest::doctest glm::glm)
target_include_directories(probe_draw_test PRIVATE ${CMAKE_SOURCE_DIR})
add_test(NAME "probe draws: the self-check's random inputs, the same on this compiler" COMMAND probe_draw_test)
# Elsewhere on Windows (Visual Studio's compiler) the grader's runner of children and its readers,
# with their tests (grader/CMakeLists.txt), not the grader itself.
if(BUMPLAB_WITH_GRADER OR WIN32)
  add_subdirectory(grader)
endif()
include(cmake/SystemTests.cmake)
# Tests of the whole tree's packaging and hardening, each in its own file.
include(cmake/StudentKitTest.cmake OPTIONAL)   # ./bumplab student-kit, built and tested
# ./bumplab new-lab in a copy of the tree (tools/new_lab_test.py): the new lab touches only its
# own folders, and the build, the tests, render, demo, reference, check, grade, docs and the kit
# all pick it up. It builds the copy through the main build's ccache (only the new lab compiles
# anew); started early, beside the student kit's test.
if(BUMPLAB_HAVE_SOLUTIONS AND EXISTS ${CMAKE_SOURCE_DIR}/tools/new_lab_test.py)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME "new lab: ./bumplab new-lab NN --from 02 in a copy of the tree, picked up everywhere"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/new_lab_test.py --root ${CMAKE_SOURCE_DIR}
            --work ${CMAKE_BINARY_DIR}/new-lab-test --ccache-dir "${BUMPLAB_CCACHE_DIR}")
  set_tests_properties("new lab: ./bumplab new-lab NN --from 02 in a copy of the tree, picked up everywhere"
    PROPERTIES TIMEOUT 1500 LABELS kit COST 300 SKIP_REGULAR_EXPRESSION "bumplab-skip:")
endif()
include(cmake/GradescopeTest.cmake OPTIONAL)   # ./bumplab gradescope, in a fake /autograder
include(cmake/PrairieLearnTest.cmake OPTIONAL) # ./bumplab prairielearn, in a fake /grade
include(cmake/Sanitizers.cmake OPTIONAL)       # fuzzers and unit tests under ASan + UBSan
# The quick part of tools/windows-check and tools/macos-profile-check (their judges, the presets);
# the checks themselves take minutes and run by hand (docs/platforms.md). Not in a student kit.
if(EXISTS ${CMAKE_SOURCE_DIR}/tools/windows/test_tools.py)
  add_test(NAME "portable: the Windows and macOS checks' judges, scripts and presets"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/windows/test_tools.py ${CMAKE_SOURCE_DIR})
  # Each handout's "On your system" section is docs/systems.md's, with the lab's number.
  add_test(NAME "handouts: each says per system what to install and type (docs/systems.md)"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/handout_systems.py ${CMAKE_SOURCE_DIR})
  # OpenGL 4.1 core, macOS's ceiling, in every file of the student's part (framework/gl.hpp),
  # against the OpenGL registry that python3-glad (the loader's generator) ships.
  find_file(BUMPLAB_GL_XML gl.xml PATHS /usr/lib/python3/dist-packages/glad/files NO_DEFAULT_PATH)
  if(NOT BUMPLAB_GL_XML)
    set(BUMPLAB_GL_XML "python3-glad's glad/files/gl.xml, not found")  # the test then fails, saying so
  endif()
  add_test(NAME "portable: framework, scenes, labs and solutions call nothing beyond OpenGL 4.1 core"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/gl41_check.py ${CMAKE_SOURCE_DIR} ${BUMPLAB_GL_XML})
endif()
# The house's shape (tools/house_check.py, docs/architecture.md): functions and files within
# their sizes, read by clang's parser with this build's compile_commands.json, and #include
# lines that run down the parts only. Instructors' tree only (a student kit has no tools/).
if(EXISTS ${CMAKE_SOURCE_DIR}/tools/house_check.py)
  add_test(NAME "house: no function over 100 lines, no file over 600"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/house_check.py --build ${CMAKE_BINARY_DIR}
            --source ${CMAKE_SOURCE_DIR} --only sizes)
  set_tests_properties("house: no function over 100 lines, no file over 600" PROPERTIES
    SKIP_REGULAR_EXPRESSION "bumplab-skip:")
  add_test(NAME "house: includes run down the parts only"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/house_check.py --build ${CMAKE_BINARY_DIR}
            --source ${CMAKE_SOURCE_DIR} --only arrows)
  add_test(NAME "house: the checker catches a long function, a long file and an upward include"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/house_check_test.py)
  set_tests_properties("house: the checker catches a long function, a long file and an upward include"
    PROPERTIES SKIP_REGULAR_EXPRESSION "bumplab-skip:")
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)  # ./bumplab bench (not tests)
endif()
if(WIN32)
  include(cmake/WindowsPrograms.cmake)  # the UTF-8 manifest of every program
endif()
