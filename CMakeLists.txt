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

# ccache, where it is installed (./bumplab test installs it): the student kit's test and the
# Gradescope test build copies of this tree, which compile the same sources again and hit the
# cache the main build filled (they set BUMPLAB_CCACHE_DIR to it; by default the cache is
# build/ccache). Paths under the tree are made relative (CCACHE_BASEDIR), so a copy of the tree
# elsewhere, built in its own build/, gets the same compiler commands. -DBUMPLAB_CCACHE=OFF
# compiles without it.
option(BUMPLAB_CCACHE "compile through ccache where it is installed" ON)
find_program(BUMPLAB_CCACHE_PROGRAM ccache)
if(BUMPLAB_CCACHE AND BUMPLAB_CCACHE_PROGRAM)
  if(DEFINED ENV{BUMPLAB_CCACHE_DIR} AND NOT "$ENV{BUMPLAB_CCACHE_DIR}" STREQUAL "")
    set(BUMPLAB_CCACHE_DIR "$ENV{BUMPLAB_CCACHE_DIR}" CACHE PATH "ccache's folder" FORCE)
  elseif(NOT BUMPLAB_CCACHE_DIR)
    set(BUMPLAB_CCACHE_DIR "${CMAKE_BINARY_DIR}/ccache" CACHE PATH "ccache's folder")
  endif()
  foreach(lang C CXX)
    set(CMAKE_${lang}_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_DIR=${BUMPLAB_CCACHE_DIR}
        CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE=2G ${BUMPLAB_CCACHE_PROGRAM})
  endforeach()
endif()

find_package(PkgConfig REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(glm REQUIRED)
find_package(doctest REQUIRED)
find_package(ZLIB REQUIRED)  # the framework's fast PNG writer; the grader links it into lab code
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# The probes' system call filter (grader/probe_launcher.cpp).
pkg_check_modules(SECCOMP REQUIRED IMPORTED_TARGET libseccomp)
# Dear ImGui (libimgui-dev): the window's panel (framework/panel.hpp). Debian's static library
# holds the GLFW and OpenGL 3 backends compiled; only their headers are shipped.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
# OSMesa where Mesa still has it (Debian 12 and 13; Mesa 25.1 removed it): then it is the
# offscreen default, else EGL (framework/context.hpp). -DBUMPLAB_WITH_OSMESA=OFF builds without
# it where it is installed, as on a newer release.
option(BUMPLAB_WITH_OSMESA "use OSMesa where pkg-config finds it" ON)
if(BUMPLAB_WITH_OSMESA)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()
if(NOT OSMESA_FOUND)
  message(STATUS "No OSMesa: offscreen rendering uses EGL")
endif()
pkg_check_modules(EGL IMPORTED_TARGET egl)
find_program(GLAD_EXECUTABLE glad REQUIRED)
find_program(XVFB_RUN xvfb-run)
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

add_subdirectory(framework)
include(cmake/AddLab.cmake)
# The instructors' code beyond solutions/ (lab 05's method on threads), where the tree has it:
# a student kit does not.
if(EXISTS ${CMAKE_SOURCE_DIR}/reference/CMakeLists.txt)
  add_subdirectory(reference)
endif()
add_subdirectory(scenes)
add_subdirectory(grader)
include(cmake/SystemTests.cmake)
# Tests of the whole tree's packaging and hardening, each in its own file.
include(cmake/StudentKitTest.cmake OPTIONAL)   # ./bumplab student-kit, built and tested
include(cmake/GradescopeTest.cmake OPTIONAL)   # ./bumplab gradescope, in a fake /autograder
include(cmake/Sanitizers.cmake OPTIONAL)       # fuzzers and unit tests under ASan + UBSan
if(EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)  # ./bumplab bench (not tests)
endif()
