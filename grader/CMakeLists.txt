# The grader: the probe library every lab's probe links, and the grader executable.
find_package(nlohmann_json 3 REQUIRED)
if(WIN32)
  add_compile_definitions(_USE_MATH_DEFINES)  # M_PI, which glibc's <cmath> has without it
endif()

# Isolation (isolation/isolation.hpp): how the grader runs a child it does not trust, in one
# library; the rest of the grader knows only its API. The direct sandbox everywhere, the Linux
# sandbox where BUMPLAB_LINUX_SANDBOX is on.
# run_process() is posix_process.cpp's, or windows_process.cpp's (a Job Object) on Windows.
set(isolation_sources isolation/common.cpp isolation/direct.cpp)
if(WIN32)
  list(APPEND isolation_sources isolation/windows_process.cpp)
else()
  list(APPEND isolation_sources isolation/posix_process.cpp)
endif()
if(BUMPLAB_LINUX_SANDBOX)
  list(APPEND isolation_sources isolation/linux_sandbox.cpp isolation/linux_process.cpp isolation/linux_view.cpp)
endif()
add_library(bumplab_isolation STATIC ${isolation_sources})
target_link_libraries(bumplab_isolation PUBLIC bumplab_core)
target_include_directories(bumplab_isolation PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(bumplab_isolation PRIVATE -Wall -Wextra)
if(BUMPLAB_LINUX_SANDBOX)
  target_compile_definitions(bumplab_isolation PRIVATE BUMPLAB_LINUX_SANDBOX)
endif()

# The readers of what children leave (untrusted.hpp): the rules in untrusted.cpp, the system's
# calls in untrusted_posix.cpp or untrusted_windows.cpp (untrusted_os.hpp).
if(WIN32)
  set(untrusted_sources untrusted.cpp untrusted_windows.cpp)
else()
  set(untrusted_sources untrusted.cpp untrusted_posix.cpp)
endif()
# The parts above on every system, with their tests beside them (run under Wine by
# tools/windows-check): the runner of children and the readers of what they leave.
find_package(doctest REQUIRED)
add_executable(grader_isolation_test isolation/isolation_test.cpp)
target_link_libraries(grader_isolation_test PRIVATE doctest::doctest bumplab_isolation)
add_test(NAME "grader isolation: every sandbox gives the same verdicts" COMMAND grader_isolation_test)
add_executable(grader_untrusted_os_test untrusted_os_test.cpp ${untrusted_sources})
target_link_libraries(grader_untrusted_os_test PRIVATE doctest::doctest bumplab_core nlohmann_json::nlohmann_json)
target_include_directories(grader_untrusted_os_test PRIVATE ${CMAKE_SOURCE_DIR})
add_test(NAME "grader reads what children leave, on every system" COMMAND grader_untrusted_os_test)
# Windows and macOS: so far only these (docs/platforms.md: what the self-check still needs there).
if(NOT BUMPLAB_WITH_GRADER)
  return()
endif()


# probe_main.cpp (compiled into each liblabNN_probe.so, cmake/AddLab.cmake) holds
# bumplab_probe_main(), which every liblabNN_probe.so exports and the
# probe's main() (probe_launcher.cpp, in cmake/AddLab.cmake) calls once its system call filter
# is in place. Position-independent: it goes into those shared libraries.
# The probes' system call filters (isolation/syscall_filter.hpp), the Linux sandbox's part in
# each probe: the launcher's and, in bumplab_probe, each case's. Without the Linux sandbox
# nothing (BUMPLAB_SYSCALL_FILTER undefined: the probe installs no filter).
if(BUMPLAB_LINUX_SANDBOX)
  add_library(bumplab_probe_filter STATIC isolation/syscall_filter.cpp)
  target_link_libraries(bumplab_probe_filter PUBLIC PkgConfig::SECCOMP)
  target_compile_definitions(bumplab_probe_filter PUBLIC BUMPLAB_SYSCALL_FILTER)
  target_include_directories(bumplab_probe_filter PUBLIC ${CMAKE_SOURCE_DIR})
  target_compile_options(bumplab_probe_filter PRIVATE -Wall -Wextra)
  set_target_properties(bumplab_probe_filter PROPERTIES POSITION_INDEPENDENT_CODE ON)
else()
  add_library(bumplab_probe_filter INTERFACE)
endif()
add_library(bumplab_probe STATIC probe/probe.cpp)
target_link_libraries(bumplab_probe PUBLIC bumplab_gl nlohmann_json::nlohmann_json bumplab_probe_filter)
target_include_directories(bumplab_probe PUBLIC ${CMAKE_SOURCE_DIR})
set_target_properties(bumplab_probe PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(bumplab_grader grader_main.cpp grading_config.cpp grading_settings.cpp rubric_schema.cpp grading_stage.cpp grading_plan.cpp grading_probes.cpp grading_score.cpp grading_reference.cpp grading_store.cpp grading_stored.cpp grading_judged.cpp grading_grade.cpp grading_calibrate.cpp outputs.cpp ${untrusted_sources} metrics.cpp metrics_geometry.cpp metrics_tangents.cpp report.cpp attribution.cpp given_code.cpp)
target_link_libraries(bumplab_grader PRIVATE bumplab_isolation bumplab_core bumplab_meshio nlohmann_json::nlohmann_json PkgConfig::STB)
target_compile_options(bumplab_grader PRIVATE -Wall -Wextra)

# The grader's own tests live in tests/, which a student's copy (./bumplab student-kit) lacks.
set(have_grader_tests OFF)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set(have_grader_tests ON)
endif()
if(have_grader_tests)
  # The grader's steps, each with its unit tests beside it: plan, score (grading_*_test.cpp).
  add_executable(grader_plan_test grading_plan_test.cpp grading_plan.cpp grading_config.cpp rubric_schema.cpp)
  target_link_libraries(grader_plan_test PRIVATE doctest::doctest bumplab_core nlohmann_json::nlohmann_json)
  target_include_directories(grader_plan_test PRIVATE ${CMAKE_SOURCE_DIR})
  add_test(NAME "grader plan: run folders, views, waves, batches" COMMAND grader_plan_test)
  add_executable(grader_score_test grading_score_test.cpp grading_score.cpp metrics.cpp metrics_geometry.cpp metrics_tangents.cpp rubric_schema.cpp)
  target_link_libraries(grader_score_test PRIVATE doctest::doctest bumplab_core nlohmann_json::nlohmann_json)
  target_include_directories(grader_score_test PRIVATE ${CMAKE_SOURCE_DIR})
  add_test(NAME "grader score: verdicts, points, partial credit, baseline diagnostics" COMMAND grader_score_test)
  add_executable(grader_given_code_test given_code_test.cpp given_code.cpp report.cpp ${untrusted_sources})
  target_link_libraries(grader_given_code_test PRIVATE doctest::doctest bumplab_core nlohmann_json::nlohmann_json)
  target_include_directories(grader_given_code_test PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(grader_given_code_test PRIVATE BUMPLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME "grader given code: the stub's functions a submission changed" COMMAND grader_given_code_test)
  add_executable(grader_settings_test grading_settings_test.cpp grading_settings.cpp)
  target_link_libraries(grader_settings_test PRIVATE doctest::doctest bumplab_core nlohmann_json::nlohmann_json)
  target_include_directories(grader_settings_test PRIVATE ${CMAKE_SOURCE_DIR})
  add_test(NAME "grader settings: the environment read once" COMMAND grader_settings_test)
  add_executable(grader_store_test grading_store_test.cpp grading_store.cpp ${untrusted_sources})
  target_link_libraries(grader_store_test PRIVATE doctest::doctest bumplab_core)
  target_include_directories(grader_store_test PRIVATE ${CMAKE_SOURCE_DIR})
  add_test(NAME "grader store: keys, entries kept and refused, cleared and pruned" COMMAND grader_store_test)
  if(BUMPLAB_LINUX_SANDBOX)  # the Linux sandbox's own test
    add_executable(grader_process_test tests/process_test.cpp)
    target_link_libraries(grader_process_test PRIVATE doctest::doctest bumplab_isolation)
    add_test(NAME "grader runs children with limits" COMMAND grader_process_test)
  endif()
  add_executable(grader_metrics_test tests/metrics_test.cpp metrics.cpp metrics_geometry.cpp metrics_tangents.cpp rubric_schema.cpp)
  target_link_libraries(grader_metrics_test PRIVATE doctest::doctest bumplab_core nlohmann_json::nlohmann_json)
  target_include_directories(grader_metrics_test PRIVATE ${CMAKE_SOURCE_DIR})
  add_test(NAME "grader image metric: the same picture's shortcut" COMMAND grader_metrics_test)
  add_executable(grader_untrusted_test tests/untrusted_test.cpp ${untrusted_sources} outputs.cpp)
  target_link_libraries(grader_untrusted_test PRIVATE doctest::doctest bumplab_core bumplab_meshio
                        nlohmann_json::nlohmann_json PkgConfig::STB)
  target_include_directories(grader_untrusted_test PRIVATE ${CMAKE_SOURCE_DIR})
  add_test(NAME "grader reads what children leave as hostile data" COMMAND grader_untrusted_test)
  add_executable(grader_attribution_test tests/attribution_test.cpp attribution.cpp report.cpp ${untrusted_sources})
  target_link_libraries(grader_attribution_test PRIVATE doctest::doctest bumplab_core nlohmann_json::nlohmann_json)
  target_include_directories(grader_attribution_test PRIVATE ${CMAKE_SOURCE_DIR})
  add_test(NAME "grader attribution: a later task's failure names the earlier task that fails" COMMAND grader_attribution_test)
endif()

# The precompiled header for the compiles of a submission (grader/student_pch.hpp): built
# with the same compiler and the flags grading_stage.cpp's compile uses, or GCC ignores it.
# (-fPIC: on Linux; a Windows DLL needs none, grading_stage.cpp's kCompileFlags.)
set(pch_dir ${CMAKE_BINARY_DIR}/grader/pch)
set(student_pic -fPIC)
if(WIN32)
  set(student_pic "")
endif()
# GLM where the compiler does not look by itself (a prefix of cross-built libraries: not
# /usr/include, nor MSYS2's own include folder): given to the precompiled header and to every
# compile of a submission (system_include_dirs).
set(student_system_includes "")
get_target_property(glm_includes glm::glm INTERFACE_INCLUDE_DIRECTORIES)
foreach(dir ${glm_includes})
  if(NOT dir STREQUAL "/usr/include" AND NOT dir IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)
    list(APPEND student_system_includes ${dir})
  endif()
endforeach()
list(TRANSFORM student_system_includes PREPEND "-isystem" OUTPUT_VARIABLE student_isystem)
# json_strings(OUT items...): the items as the inside of a JSON array of strings ("a", "b").
function(json_strings out)
  list(TRANSFORM ARGN PREPEND "\"")
  list(TRANSFORM ARGN APPEND "\"")
  list(JOIN ARGN ", " joined)
  set(${out} "${joined}" PARENT_SCOPE)
endfunction()
json_strings(student_isystem_json ${student_isystem})
# The C++ standard library the build chose (-stdlib=libc++ with clang: macOS's, and
# tools/macos-profile-check's): a lab's code must be compiled against the probe's library, so
# the precompiled header and every compile of a submission get the flag too (cxx_flags).
separate_arguments(student_stdlib UNIX_COMMAND "${CMAKE_CXX_FLAGS}")
list(FILTER student_stdlib INCLUDE REGEX "^-stdlib=")
json_strings(student_stdlib_json ${student_stdlib})
add_custom_command(OUTPUT ${pch_dir}/student_pch.hpp.gch
  COMMAND ${CMAKE_COMMAND} -E make_directory ${pch_dir}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/student_pch.hpp ${pch_dir}/student_pch.hpp
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -O1 -D_GLIBCXX_ASSERTIONS ${student_pic} ${student_stdlib} ${student_isystem} -I${CMAKE_SOURCE_DIR} -I${CMAKE_SOURCE_DIR}/scenes
          -x c++-header ${pch_dir}/student_pch.hpp -o ${pch_dir}/student_pch.hpp.gch
  DEPENDS student_pch.hpp ${CMAKE_SOURCE_DIR}/framework/error.hpp ${CMAKE_SOURCE_DIR}/framework/image.hpp
          ${CMAKE_SOURCE_DIR}/framework/mesh.hpp
  COMMENT "Precompiling grader/student_pch.hpp for the compiles of submissions")
add_custom_target(grader_pch ALL DEPENDS ${pch_dir}/student_pch.hpp.gch)
add_dependencies(bumplab_grader grader_pch)

# What the grader needs to know of this build: the compiler, the core library each lab's code
# links, and per lab its student files, scene folder and probe.
get_property(labs GLOBAL PROPERTY BUMPLAB_PROBE_LABS)
set(lab_entries "")
foreach(folder ${labs})
  string(SUBSTRING ${folder} 0 2 nn)
  get_property(files GLOBAL PROPERTY BUMPLAB_LAB_${nn}_FILES)
  get_property(uses GLOBAL PROPERTY BUMPLAB_LAB_${nn}_USES)
  get_property(dir GLOBAL PROPERTY BUMPLAB_LAB_${nn}_DIR)
  json_strings(files_json ${files})
  json_strings(uses_json ${uses})
  # On Windows the import library of the lab's DLL (the stubs'): a lab that uses this one links
  # it, and so loads whichever liblabNN_code.dll lies beside it (the submission's).
  set(import "")
  if(WIN32)
    set(import ", \"code_import\": \"$<TARGET_LINKER_FILE:lab${nn}_student_shared>\"")
  endif()
  list(APPEND lab_entries "    {\"folder\": \"${folder}\", \"id\": \"${nn}\", \"files\": [${files_json}], \"uses\": [${uses_json}], \"scene_dir\": \"${dir}\", \"probe\": \"$<TARGET_FILE:lab${nn}_probe>\", \"probe_lib\": \"$<TARGET_FILE:lab${nn}_probe_lib>\", \"rubric\": \"${dir}/rubric.json\"${import}}")
endforeach()
list(JOIN lab_entries ",\n" labs_json)
# What libbumplab_core.a needs, linked into every student library the grader compiles (so the
# library names its own dependencies, not relying on the probe to have loaded them): stb, zlib.
set(core_link "")
foreach(lib ${STB_LIBRARIES})
  list(APPEND core_link "\"-l${lib}\"")
endforeach()
if(TARGET bumplab_stb)  # stb compiled from its headers (BUMPLAB_HEADER_LIBRARIES)
  list(APPEND core_link "\"$<TARGET_LINKER_FILE:bumplab_stb>\"")
endif()
list(APPEND core_link "\"$<TARGET_LINKER_FILE:ZLIB::ZLIB>\"")
list(JOIN core_link ", " core_link_json)
# The linker of those libraries: gold where it links (cmake/Gold.cmake), three times faster
# than ld.bfd for a lab's library (0.05 against 0.16 s, docs/performance.md); else the
# compiler's default.
set(student_link_flags "")
if(BUMPLAB_GOLD_LINKS)
  set(student_link_flags "\"-fuse-ld=gold\"")
endif()
# MinGW-w64: the C++ runtime linked into the DLL (cmake/AddLab.cmake, bumplab_static_runtime).
if(MINGW)
  set(student_link_flags "\"-static\", \"-Wl,--exclude-libs,ALL\"")
endif()
# The compiler of those libraries: the build's own, unless BUMPLAB_GRADER_CXX names another
# (tools/windows-check: the program that runs Debian's MinGW g++ from under Wine).
set(BUMPLAB_GRADER_CXX "${CMAKE_CXX_COMPILER}" CACHE FILEPATH "the compiler of the grader's compiles of a lab's code")
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/grader/config.json CONTENT "{
  \"source_dir\": \"${CMAKE_SOURCE_DIR}\",
  \"build_dir\": \"${CMAKE_BINARY_DIR}\",
  \"cxx\": \"${BUMPLAB_GRADER_CXX}\",
  \"core_lib\": \"$<TARGET_FILE:bumplab_core>\",
  \"core_link\": [${core_link_json}],
  \"link_flags\": [${student_link_flags}],
  \"pch\": \"${pch_dir}/student_pch.hpp\",
  \"include_dirs\": [\"${CMAKE_SOURCE_DIR}\", \"${CMAKE_SOURCE_DIR}/scenes\"],
  \"system_include_flags\": [${student_isystem_json}],
  \"cxx_flags\": [${student_stdlib_json}],
  \"solution_lib_dir\": \"${CMAKE_BINARY_DIR}/grader/lib/solution\",
  \"student_lib_dir\": \"${CMAKE_BINARY_DIR}/grader/lib/student\",
  \"labs\": [
${labs_json}
  ]
}
")

# The self-check as a build target, for a system without ./bumplab (Windows: KIT.md, the
# handouts' "On your system"): `cmake --build BUILD --target self-check` builds what it needs,
# then runs `bumplab_grader --config BUILD/grader/config.json check` (its report in
# out/check/report.html); the grader's own command line takes a lab (`... check 02`).
set(self_check_targets bumplab_grader grader_pch)
foreach(folder ${labs})
  string(SUBSTRING ${folder} 0 2 nn)
  list(APPEND self_check_targets lab${nn}_probe)
endforeach()
add_custom_target(self-check
  COMMAND bumplab_grader --config ${CMAKE_BINARY_DIR}/grader/config.json check
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} USES_TERMINAL
  COMMENT "The self-check: the grader's public tests on labs/ (report: out/check/report.html)")
add_dependencies(self-check ${self_check_targets})

if(NOT have_grader_tests)
  return()
endif()

# The corpus of submissions: wrong ones, each with one mistake and the diagnostic it must get,
# and correct variants that must get full marks. A lab's entries live in its own folder
# (scenes/NN-topic/instructor-only/corpus/NAME), those of no one lab (the solutions whole, the
# attacks) in grader/tests/submissions/NAME; grader/tests/corpus.py finds an entry by its NAME.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
file(GLOB corpus CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/submissions/*/expect.json
     ${CMAKE_SOURCE_DIR}/scenes/*/instructor-only/corpus/*/expect.json)
foreach(entry ${corpus})
  get_filename_component(entry_dir ${entry} DIRECTORY)
  get_filename_component(name ${entry_dir} NAME)
  add_test(NAME "grader corpus: ${name}"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_corpus.py --build ${CMAKE_BINARY_DIR} ${name})
  # 77: an entry that tests the jail where the jail cannot run (run_corpus.py, "needs_jail").
  set_tests_properties("grader corpus: ${name}" PROPERTIES SKIP_RETURN_CODE 77)
  # "both_sandboxes": true: graded a second time without bubblewrap (BUMPLAB_SANDBOX=rlimits),
  # where the attack is one on what the grader reads, which no jail changes.
  file(READ ${entry} entry_json)
  string(JSON both ERROR_VARIABLE not_both GET "${entry_json}" both_sandboxes)
  if(both)
    add_test(NAME "grader corpus (fallback): ${name}"
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_corpus.py --build ${CMAKE_BINARY_DIR} ${name})
    set_tests_properties("grader corpus (fallback): ${name}" PROPERTIES SKIP_RETURN_CODE 77
      ENVIRONMENT "BUMPLAB_SANDBOX=rlimits")
  endif()
endforeach()
# Entries store their change to solutions/ as change.patch, not copies (tests/test_corpus_changes.py).
add_test(NAME "grader corpus: changes apply and no entry copies a solution"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_corpus_changes.py)
# Mutation testing (tools/mutants/README.md): the fixed sample of mutants of solutions/, each
# graded as a submission; a sampled mutant that survives (full marks), unless it is a reviewed
# equivalent one or a reported known survivor, fails it. About 40 s on 2 cores, cache warm.
add_test(NAME "grader mutants: the fixed sample is killed"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/mutants/mutants.py --build ${CMAKE_BINARY_DIR}
          --sample --jobs 2 --out ${CMAKE_BINARY_DIR}/mutants/sample.md
          --records ${CMAKE_BINARY_DIR}/mutants/sample-results.json)
set_tests_properties("grader mutants: the fixed sample is killed" PROPERTIES TIMEOUT 300 COST 40)

# Branch coverage (tools/coverage/branches.py, docs/coverage.md): every case of every rubric on
# the solutions built with --coverage; a branch of solutions/ no case takes fails it unless
# tools/coverage/exceptions.json says why no input may. About 25 s on 2 cores.
add_test(NAME "grader coverage: the rubrics' inputs reach every branch of solutions/"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/coverage/branches.py --build ${CMAKE_BINARY_DIR})
set_tests_properties("grader coverage: the rubrics' inputs reach every branch of solutions/" PROPERTIES
  TIMEOUT 300 COST 20 SKIP_REGULAR_EXPRESSION "bumplab-skip:")

add_test(NAME "grader report.html loads in headless chromium"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_report.py --build ${CMAKE_BINARY_DIR})
set_tests_properties("grader report.html loads in headless chromium" PROPERTIES SKIP_RETURN_CODE 77)

# Render cases made as views of one init against each made alone (tests/test_views.py): every
# lab's solutions, and a shader that loops in one view only (its group is made again view by view).
add_test(NAME "grader views: the same verdicts and pictures as cases made alone"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_views.py --build ${CMAKE_BINARY_DIR}
          solutions h-view-infinite-loop)
set_tests_properties("grader views: the same verdicts and pictures as cases made alone" PROPERTIES COST 50)

# In every batch of probe cases, the submission's cases given the reference's data wait behind
# its gate (tests/test_batch_isolation.py; the corpus's h-copy-given-input is the attack).
add_test(NAME "grader batches: cases given the reference's data wait behind a gate"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_batch_isolation.py --build ${CMAKE_BINARY_DIR})
set_tests_properties("grader batches: cases given the reference's data wait behind a gate" PROPERTIES SKIP_RETURN_CODE 77 COST 45)

# The self-check through the direct sandbox (no Linux sandbox: a student's own machine) gives
# the sandboxed self-check's verdicts, for the stubs and the solutions; grade refuses it for
# others' code without --no-sandbox (tests/test_direct_sandbox.py).
add_test(NAME "grader direct sandbox: the self-check's verdicts without the Linux sandbox"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_direct_sandbox.py --build ${CMAKE_BINARY_DIR})
set_tests_properties("grader direct sandbox: the self-check's verdicts without the Linux sandbox" PROPERTIES
  SKIP_RETURN_CODE 77 COST 30)

add_test(NAME "grader reference cache: reused, and remade for a changed probe"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_reference_cache.py --build ${CMAKE_BINARY_DIR})

# Tests that count or watch the probes a grading runs grade without stored runs (docs/grader.md,
# "Stored runs"): with a store warm from an earlier run they would see none.
set_tests_properties("grader views: the same verdicts and pictures as cases made alone"
  "grader batches: cases given the reference's data wait behind a gate"
  "grader reference cache: reused, and remade for a changed probe"
  PROPERTIES ENVIRONMENT "BUMPLAB_RUN_STORE=off")

# A regrade from stored runs after a rubric change (a tolerance, points, a hint, a visibility,
# a new test: tests/rubric_change.py) against a full grading, results.json byte for byte: over
# the corpus (its wrong and correct entries, then its hostile ones), and a class of eight by
# grade-batch, whose byte-identical submissions must be run once (tests/test_regrade.py).
add_test(NAME "grader regrade: from stored runs as afresh, the corpus's NN- entries"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_regrade.py --build ${CMAKE_BINARY_DIR}
          --only NN- corpus)
add_test(NAME "grader regrade: from stored runs as afresh, the corpus's hostile entries"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_regrade.py --build ${CMAKE_BINARY_DIR}
          --only h- corpus)
add_test(NAME "grader regrade: a class from stored runs as afresh, identical submissions run once"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_regrade.py --build ${CMAKE_BINARY_DIR} class)
set_tests_properties("grader regrade: from stored runs as afresh, the corpus's NN- entries"
  "grader regrade: from stored runs as afresh, the corpus's hostile entries"
  "grader regrade: a class from stored runs as afresh, identical submissions run once"
  PROPERTIES TIMEOUT 1800 COST 200 SKIP_RETURN_CODE 77)
# The two over the corpus grade every entry three times (5 to 15 minutes each on 2 cores): label
# "long", which `./bumplab test` (and so CI) leaves out; `./bumplab test -L long` (or
# `ctest -L long` in the build) runs them (docs/grader.md, "Stored runs").
set_tests_properties("grader regrade: from stored runs as afresh, the corpus's NN- entries"
  "grader regrade: from stored runs as afresh, the corpus's hostile entries"
  PROPERTIES LABELS long)

# A submission that looks for the stored runs and tries to plant an entry (the corpus's
# h-poison-store) against a store of its own: every entry already there unchanged, every new one
# named by its key, the solutions graded again from it as before (tests/test_store_hostile.py);
# with bubblewrap, and without it as root.
add_test(NAME "grader store: a hostile submission neither reads nor plants stored runs, jail"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_store_hostile.py --build ${CMAKE_BINARY_DIR})
add_test(NAME "grader store: a hostile submission neither reads nor plants stored runs, fallback"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_store_hostile.py --build ${CMAKE_BINARY_DIR}
          --sandbox rlimits)
set_tests_properties("grader store: a hostile submission neither reads nor plants stored runs, jail"
  "grader store: a hostile submission neither reads nor plants stored runs, fallback"
  PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The census of the sandbox (tests/test_census.py): what a probe's and a compile's code can
# reach, with bubblewrap (against an exact allow-list) and without (BUMPLAB_SANDBOX=rlimits,
# as root: nothing of the repository, the build, the output or the submission).
foreach(what probe compile)
  foreach(mode jail fallback)
    add_test(NAME "grader sandbox census: ${what}, ${mode}"
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_census.py --build ${CMAKE_BINARY_DIR} ${what} ${mode})
    set_tests_properties("grader sandbox census: ${what}, ${mode}" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endforeach()

add_test(NAME "grader unpacks archives safely"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_unpack.py)

# Batch grading of a class (grader/batch.py): a class of 18 lab-01 submissions graded once
# (the fixture), then killed twice and resumed, and in three shards merged; both must equal
# the uninterrupted run byte for byte.
add_test(NAME "grader batch: grade a class"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_batch.py --build ${CMAKE_BINARY_DIR} class)
add_test(NAME "grader batch: kill -9 twice and resume"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_batch.py --build ${CMAKE_BINARY_DIR} resume)
add_test(NAME "grader batch: shards merged"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_batch.py --build ${CMAKE_BINARY_DIR} shards)
# The class overview of that class (index.html, overview.csv) against counts made from the
# students' results.json, hostile ids escaped, the page loaded in headless Chromium.
add_test(NAME "grader batch: the class overview"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_batch.py --build ${CMAKE_BINARY_DIR} overview)
# The same class of three corpus entries graded with bubblewrap and without it
# (BUMPLAB_SANDBOX=rlimits, as root): the same summary.csv (tests/test_batch.py fallback).
add_test(NAME "grader batch: a class graded without bubblewrap as with it"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_batch.py --build ${CMAKE_BINARY_DIR} fallback)
set_tests_properties("grader batch: a class graded without bubblewrap as with it" PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 300 COST 60)
# COST: ctest -j starts the costliest tests first (a fresh clone has no timings of its own
# yet), so that these and the kit's, the sanitized tree's and Gradescope's tests run beside
# the many short ones instead of after them.
set_tests_properties("grader batch: grade a class" PROPERTIES FIXTURES_SETUP bumplab_batch_class TIMEOUT 300 COST 150)
set_tests_properties("grader batch: kill -9 twice and resume" "grader batch: shards merged"
  PROPERTIES FIXTURES_REQUIRED bumplab_batch_class TIMEOUT 300 COST 100)
set_tests_properties("grader batch: the class overview" PROPERTIES FIXTURES_REQUIRED bumplab_batch_class
  TIMEOUT 300 COST 30 SKIP_RETURN_CODE 77 SKIP_REGULAR_EXPRESSION "bumplab-skip:")

# The shipped reference data (grader/reference/, the self-check's): small, no copies, one
# folder per probe case with the outputs read, current, and a stale index refused.
add_test(NAME "grader reference data: shipped once per case, current, stale refused"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_reference_data.py --build ${CMAKE_BINARY_DIR})
