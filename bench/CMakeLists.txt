# The benchmarks (./bumplab bench; bench/README.md). Not tests: nothing here is added to ctest.
# Google Benchmark is Debian's libbenchmark-dev; where it is missing (a build folder configured
# before ./bumplab installed it) the benchmarks are left out and ./bumplab bench says so.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "bench: Google Benchmark (libbenchmark-dev) not found: no benchmarks")
  return()
endif()

# bumplab_bench: every benchmark executable, what bench/run.py builds.
add_custom_target(bumplab_bench)

if(TARGET bumplab_tangents)
  add_executable(tangents_bench tangents_bench.cpp)
  target_include_directories(tangents_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(tangents_bench PRIVATE bumplab_tangents bumplab_meshio benchmark::benchmark)
  target_compile_options(tangents_bench PRIVATE -Wall -Wextra)
  # Google Benchmark 1.8 (Debian 13: 1.9.1) wants --benchmark_min_time with a unit ("0.2s") and
  # warns at every benchmark without one; 1.7 (Debian 12: 1.7.1) takes a plain number only.
  if(benchmark_VERSION VERSION_GREATER_EQUAL 1.8)
    target_compile_definitions(tangents_bench PRIVATE BUMPLAB_BENCHMARK_MIN_TIME_UNIT=1)
  endif()
  # The straightforward baseline is lab 05's reference, where the solutions are.
  if(TARGET lab05_solution_code)
    target_link_libraries(tangents_bench PRIVATE lab05_solution_code)
    target_compile_definitions(tangents_bench PRIVATE BUMPLAB_BENCH_STRAIGHTFORWARD=1)
  endif()
  add_dependencies(bumplab_bench tangents_bench)
endif()

# MikkTSpace against our Lengyel generator and the WebAssembly peer (bench/mikktspace.py).
if(TARGET bumplab_mikktspace AND TARGET bumplab_tangents)
  add_executable(mikktspace_bench mikktspace_bench.cpp)
  target_include_directories(mikktspace_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(mikktspace_bench PRIVATE bumplab_mikktspace bumplab_tangents)
  target_compile_options(mikktspace_bench PRIVATE -Wall -Wextra)
  add_dependencies(bumplab_bench mikktspace_bench)
endif()
