# The sanitized tree: a separate, small CMake project that fuzz/sanitize.sh configures into
# build/sanitize/ (the main build's ctest runs it; see cmake/Sanitizers.cmake). It compiles
# only what the non-GL tests need (the framework's core and mesh I/O, the header-only
# libraries' implementations, the labs' solution code) with AddressSanitizer and
# UndefinedBehaviorSanitizer, every error fatal, then:
#   - the framework's pure unit tests (framework_test, meshio_test) and the labs' solution
#     tests that need no GL context (lab01_test ... lab06_test; not lab04's, which builds the
#     scene, nor lab06's GLU test), as ctest tests of this tree;
#   - with clang and its libFuzzer runtime, the fuzzers fuzz_obj, fuzz_gltf, fuzz_png
#     (fuzz_reader.cpp) and fuzz_run_folder (fuzz_run_folder.cpp: the grader's readers of what
#     a child leaves, grader/untrusted.hpp); with another compiler they are left out and
#     BUILD/fuzzers-off.txt says why.
cmake_minimum_required(VERSION 3.22)
project(bumplab_sanitize LANGUAGES CXX)

get_filename_component(SRC ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(${SRC}/cmake/BuildPaths.cmake)  # bumplab_build_paths: the tests' folders
include(${SRC}/cmake/Gold.cmake)  # as in the main build

find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(doctest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
pkg_check_modules(STB REQUIRED stb)  # its include folder only: stb is compiled here
find_path(TINYOBJ_INCLUDE tiny_obj_loader.h REQUIRED)
find_path(TINYGLTF_INCLUDE tiny_gltf.h REQUIRED)

# -O1 keeps the sanitizers' reports exact and the build quick; line tables name file:line in
# a report at little cost.
set(san -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_compile_options(-O1 ${san})
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-gline-tables-only)
else()
  add_compile_options(-g1)
endif()
add_link_options(${san})

# libFuzzer: clang's -fsanitize=fuzzer, whose runtime (libclang_rt.fuzzer) Debian ships in
# libclang-rt-14-dev. The code under test carries the fuzzer's coverage instrumentation
# (fuzzer-no-link); the unit tests link it too (the sanitizer runtime provides the hooks).
set(fuzzers_off "")
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(fuzzers_off "the compiler is ${CMAKE_CXX_COMPILER_ID}, libFuzzer needs clang (Debian: clang, libclang-rt-14-dev)")
else()
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,address")
  set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer,address")
  check_cxx_source_compiles(
    "#include <cstdint>\n#include <cstddef>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
    BUMPLAB_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(NOT BUMPLAB_HAVE_LIBFUZZER)
    set(fuzzers_off "clang cannot link -fsanitize=fuzzer: the libFuzzer runtime is missing (Debian: libclang-rt-14-dev)")
  endif()
endif()
if(fuzzers_off STREQUAL "")
  set(instrument -fsanitize=fuzzer-no-link)
  file(REMOVE ${CMAKE_BINARY_DIR}/fuzzers-off.txt)
else()
  set(instrument "")
  file(WRITE ${CMAKE_BINARY_DIR}/fuzzers-off.txt "${fuzzers_off}\n")
endif()

# --- The code under test: the framework's core and mesh I/O with stb, tinyobjloader and
# tinygltf compiled from their Debian headers (third_party_*.cpp).
add_library(san_core STATIC
  ${SRC}/framework/error.cpp ${SRC}/framework/image.cpp ${SRC}/framework/mesh.cpp
  ${SRC}/framework/camera.cpp ${SRC}/framework/options.cpp ${SRC}/framework/parallel.cpp
  ${SRC}/framework/platform.cpp
  ${SRC}/framework/meshio.cpp ${SRC}/framework/meshio_obj.cpp ${SRC}/framework/meshio_gltf_read.cpp
  ${SRC}/framework/meshio_gltf_write.cpp third_party_stb.cpp third_party_tinyobj.cpp third_party_tinygltf.cpp)
target_include_directories(san_core PUBLIC ${SRC} ${STB_INCLUDE_DIRS} ${TINYOBJ_INCLUDE} ${TINYGLTF_INCLUDE})
find_package(ZLIB REQUIRED)  # image.cpp's fast PNG writer
find_package(Threads REQUIRED)  # parallel.cpp
target_link_libraries(san_core PUBLIC glm::glm nlohmann_json::nlohmann_json ZLIB::ZLIB Threads::Threads)
target_compile_options(san_core PRIVATE ${instrument})

enable_testing()
set(test_env "ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
             "UBSAN_OPTIONS=print_stacktrace=1")

# doctest's runner, compiled once for every test executable.
add_library(san_test_main OBJECT ${SRC}/framework/test_main.cpp)
target_link_libraries(san_test_main PRIVATE doctest::doctest)
target_include_directories(san_test_main PRIVATE ${SRC})  # framework/platform.hpp (its code: san_core)
add_executable(framework_test ${SRC}/framework/image_test.cpp ${SRC}/framework/mesh_test.cpp
  ${SRC}/framework/camera_test.cpp ${SRC}/framework/options_test.cpp ${SRC}/framework/parallel_test.cpp)
add_executable(meshio_test ${SRC}/framework/meshio_test.cpp)
bumplab_build_paths(meshio_test GLTF_ASSETS "${SRC}/../shared/assets/gltf")
set(tests framework_test meshio_test)

# The labs' solution code and their pure tests (solutions/ is absent in a student's copy).
set(scenes ${SRC}/scenes)
file(GLOB lab_dirs LIST_DIRECTORIES true RELATIVE ${SRC}/solutions ${SRC}/solutions/[0-9][0-9]-*)
# Every lab's scene folder is on the include path: a lab's header may include another's
# (lab06.hpp includes lab05.hpp).
list(TRANSFORM lab_dirs PREPEND ${scenes}/ OUTPUT_VARIABLE scene_dirs)
set(lab_libs "")
foreach(folder ${lab_dirs})
  string(SUBSTRING ${folder} 0 2 nn)
  file(GLOB code ${SRC}/solutions/${folder}/*.cpp)
  add_library(lab${nn}_code STATIC ${code})
  target_include_directories(lab${nn}_code PUBLIC ${scene_dirs} ${scenes})
  target_link_libraries(lab${nn}_code PUBLIC san_core)
  list(APPEND lab_libs lab${nn}_code)
endforeach()
foreach(folder ${lab_dirs})
  string(SUBSTRING ${folder} 0 2 nn)
  set(test_cpp ${scenes}/${folder}/lab${nn}_test.cpp)
  # lab04_test draws on the scene (GL); the GLU test of lab 06 is a separate file, left out.
  if(NOT EXISTS ${test_cpp} OR nn STREQUAL "04")
    continue()
  endif()
  add_executable(lab${nn}_test ${test_cpp})
  # Later labs call earlier ones (lab 06 uses lab 05): link every lab's code, in order.
  target_link_libraries(lab${nn}_test PRIVATE ${lab_libs} ${lab_libs})
  bumplab_build_paths(lab${nn}_test LAB_DIR "${SRC}/solutions/${folder}"
    SCENE_DIR "${scenes}/${folder}" COMMON_DIR "${scenes}/common")
  list(APPEND tests lab${nn}_test)
endforeach()

foreach(t ${tests})
  target_link_libraries(${t} PRIVATE san_core san_test_main doctest::doctest)
  add_test(NAME ${t} COMMAND ${t})
  set_tests_properties(${t} PROPERTIES ENVIRONMENT "${test_env}")
endforeach()

# --- The fuzzers.
if(fuzzers_off STREQUAL "")
  set(number 0)
  foreach(format obj gltf png)  # BUMPLAB_FUZZ_FORMAT 1, 2, 3
    math(EXPR number "${number} + 1")
    add_executable(fuzz_${format} fuzz_reader.cpp)
    target_compile_definitions(fuzz_${format} PRIVATE BUMPLAB_FUZZ_FORMAT=${number})
    target_compile_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${format} PRIVATE san_core)
    target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  endforeach()

  # The grader's trust boundary: untrusted.cpp (every reader of what a child leaves, the
  # batch statuses and logs among them) and outputs.cpp.
  find_package(ZLIB REQUIRED)
  add_library(san_grader_read STATIC ${SRC}/grader/untrusted.cpp ${SRC}/grader/untrusted_posix.cpp ${SRC}/grader/outputs.cpp)
  target_link_libraries(san_grader_read PUBLIC san_core)
  target_compile_options(san_grader_read PRIVATE ${instrument})
  add_executable(fuzz_run_folder fuzz_run_folder.cpp)
  target_compile_options(fuzz_run_folder PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_run_folder PRIVATE san_grader_read ZLIB::ZLIB)
  target_link_options(fuzz_run_folder PRIVATE -fsanitize=fuzzer)
endif()
