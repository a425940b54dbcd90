# The framework: a pure core (no GL) and the GL layer on top of it.

# --- GL loader, generated at build time by glad 2 (Debian's python3-glad) into the build tree.
# --reproducible makes glad use the specifications it ships, so nothing is downloaded.
# The student's part calls nothing beyond OpenGL 4.1 core (macOS's ceiling): framework/gl.hpp
# says how that is held (tools/gl41_check.py); the Gradescope zip bundles this very call.
set(GLAD_DIR ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${GLAD_DIR}/src/gl.c ${GLAD_DIR}/include/glad/gl.h
  COMMAND ${GLAD_EXECUTABLE} --quiet --api gl:core=4.5 --out-path ${GLAD_DIR} --reproducible c
  COMMENT "Generating the GL 4.5 core loader with glad"
  VERBATIM)
add_library(bumplab_glad STATIC ${GLAD_DIR}/src/gl.c)
target_include_directories(bumplab_glad PUBLIC ${GLAD_DIR}/include)
set_target_properties(bumplab_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- Pure core: images, meshes, cameras. Tests need no GL context.
add_library(bumplab_core STATIC
  base64.cpp
  error.cpp
  image.cpp
  mesh.cpp
  camera.cpp
  options.cpp
  parallel.cpp
  pick.cpp
  platform.cpp)
target_include_directories(bumplab_core PUBLIC ${CMAKE_SOURCE_DIR})
# ZLIB (CMakeLists.txt): the fast PNG writer (image.hpp, PngSpeed::fast); Threads: parallel_for.
find_package(Threads REQUIRED)
target_link_libraries(bumplab_core PUBLIC glm::glm PRIVATE PkgConfig::STB ZLIB::ZLIB Threads::Threads)
target_compile_options(bumplab_core PRIVATE -Wall -Wextra)
# The grader links it into each lab's shared library (see cmake/AddLab.cmake).
set_target_properties(bumplab_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- Mesh files (meshio.hpp): OBJ and glTF in, glTF out. Pure, but apart from the core because
# of its Debian libraries: libtinyobjloader-dev, libtinygltf-dev (with nlohmann-json3-dev),
# found by cmake/Dependencies.cmake.
add_library(bumplab_meshio STATIC meshio.cpp meshio_obj.cpp meshio_gltf_read.cpp meshio_gltf_write.cpp)
target_link_libraries(bumplab_meshio PUBLIC bumplab_core
  PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
target_compile_options(bumplab_meshio PRIVATE -Wall -Wextra)
set_target_properties(bumplab_meshio PROPERTIES POSITION_INDEPENDENT_CODE ON)  # in liblabNN_probe.so

# --- MikkTSpace tangents (mikktspace.hpp): glTF's default method, beside Lengyel's for lab 05's
# comparison. Instructors' copy only, like tangents/tangents.cpp: a student kit has no target.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mikktspace.cpp)
  add_library(bumplab_mikktspace STATIC mikktspace.cpp)
  target_link_libraries(bumplab_mikktspace PUBLIC bumplab_core)  # threads: parallel_for
  target_compile_options(bumplab_mikktspace PRIVATE -Wall -Wextra)
  set_target_properties(bumplab_mikktspace PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# --- GL layer: contexts, shaders, textures, GPU meshes, the scene runner.
# The window's panel where Dear ImGui was found (cmake/Dependencies.cmake), else none.
if(BUMPLAB_HAVE_PANEL)
  set(panel_source panel.cpp)
else()
  set(panel_source panel_none.cpp)
endif()
add_library(bumplab_gl STATIC
  context.cpp
  context_osmesa.cpp
  context_egl.cpp
  context_glfw.cpp
  window.cpp
  ${panel_source}
  shader.cpp
  texture.cpp
  gpu_mesh.cpp
  framebuffer.cpp
  runner.cpp)
target_link_libraries(bumplab_gl PUBLIC bumplab_core bumplab_glad PRIVATE glfw ${CMAKE_DL_LIBS})
if(BUMPLAB_HAVE_PANEL)
  target_link_libraries(bumplab_gl PRIVATE PkgConfig::IMGUI)  # Dear ImGui: the window's panel
endif()
target_compile_options(bumplab_gl PRIVATE -Wall -Wextra)
set_target_properties(bumplab_gl PROPERTIES POSITION_INDEPENDENT_CODE ON)  # in liblabNN_probe.so
# The runner's --export writes glTF; scenes may read mesh files.
target_link_libraries(bumplab_gl PUBLIC bumplab_meshio)
if(OSMESA_FOUND)
  target_link_libraries(bumplab_gl PRIVATE PkgConfig::OSMESA)
  target_compile_definitions(bumplab_gl PRIVATE BUMPLAB_HAVE_OSMESA=1)
endif()
# --export --method mikktspace, where the framework has the generator.
if(TARGET bumplab_mikktspace)
  target_link_libraries(bumplab_gl PUBLIC bumplab_mikktspace)
  target_compile_definitions(bumplab_gl PUBLIC BUMPLAB_HAVE_MIKKTSPACE=1)  # lab 05's view too
endif()
if(EGL_FOUND)
  target_link_libraries(bumplab_gl PRIVATE PkgConfig::EGL)
  target_compile_definitions(bumplab_gl PRIVATE BUMPLAB_HAVE_EGL=1)
endif()

# --- Tests beside the code: pure ones, then the ones that need a GL context.
# doctest's main(), compiled once for every test executable of the project.
add_library(bumplab_test_main STATIC test_main.cpp)
target_link_libraries(bumplab_test_main PUBLIC doctest::doctest PRIVATE bumplab_core)
add_executable(framework_test
  base64_test.cpp image_test.cpp mesh_test.cpp camera_test.cpp options_test.cpp parallel_test.cpp
  pick_test.cpp)
target_link_libraries(framework_test PRIVATE bumplab_core bumplab_test_main)
doctest_discover_tests(framework_test TEST_PREFIX "framework: ")

# Mesh I/O's tests; the Khronos assets are looked for in ../shared/assets/gltf beside the
# project: a test whose model is absent prints "bumplab-skip: ..." and ctest reports it skipped.
add_executable(meshio_test meshio_test.cpp)
target_link_libraries(meshio_test PRIVATE bumplab_meshio bumplab_test_main TinyGLTF::TinyGLTF
  nlohmann_json::nlohmann_json)
bumplab_build_paths(meshio_test GLTF_ASSETS "${CMAKE_SOURCE_DIR}/../shared/assets/gltf")
# A reader that blocks (a FIFO opened by a library's own file callbacks) fails in two minutes,
# not at ctest's default of 25 (each case takes well under a second).
doctest_discover_tests(meshio_test TEST_PREFIX "meshio: "
  PROPERTIES TIMEOUT 120 SKIP_REGULAR_EXPRESSION "bumplab-skip:")

# Tests that need a GL context carry the label "gl" (ctest -L gl: what tools/distro-check runs
# on each release); one that needs a backend this machine lacks prints "bumplab-skip: REASON"
# and ctest reports it as skipped, with the reason in its output.
function(bumplab_discover_gl_tests target prefix)
  doctest_discover_tests(${target} TEST_PREFIX "${prefix}"
    PROPERTIES LABELS gl SKIP_REGULAR_EXPRESSION "bumplab-skip:")
endfunction()

add_executable(framework_gl_test
  context_test.cpp shader_test.cpp texture_test.cpp render_test.cpp)
target_link_libraries(framework_gl_test PRIVATE bumplab_gl bumplab_test_main)
bumplab_discover_gl_tests(framework_gl_test "framework-gl: ")

# generate_mikktspace against MikkTSpace itself: the npm package mikktspace (WebAssembly) run by
# tools/mikktspace-peer/peer.js under node, installed by ./bumplab; without node or the package
# the comparisons print "bumplab-skip: ..." and ctest reports them skipped.
if(TARGET bumplab_mikktspace)
  find_program(BUMPLAB_NODE_EXECUTABLE node)
  if(NOT BUMPLAB_NODE_EXECUTABLE)
    set(BUMPLAB_NODE_EXECUTABLE "")
  endif()
  add_executable(mikktspace_test mikktspace_test.cpp)
  target_link_libraries(mikktspace_test PRIVATE bumplab_mikktspace bumplab_meshio bumplab_test_main)
  target_compile_definitions(mikktspace_test PRIVATE BUMPLAB_NODE="${BUMPLAB_NODE_EXECUTABLE}")
  bumplab_build_paths(mikktspace_test SOURCE_DIR "${CMAKE_SOURCE_DIR}"
    GLTF_ASSETS "${CMAKE_SOURCE_DIR}/../shared/assets/gltf" TEST_TMP "${CMAKE_CURRENT_BINARY_DIR}"
    LAB_MESHES "${CMAKE_BINARY_DIR}/lab_meshes")
  # The labs' meshes it compares on, exported by the solutions (run, not linked: the framework
  # links no lab library; the fixture is scenes/CMakeLists.txt's). Without the solutions the
  # comparison has the Khronos models and the generated meshes only.
  set(mikk_fixture "")
  if(BUMPLAB_HAVE_SOLUTIONS)
    set(mikk_fixture FIXTURES_REQUIRED lab_meshes)
  endif()
  doctest_discover_tests(mikktspace_test TEST_PREFIX "framework: "
    PROPERTIES SKIP_REGULAR_EXPRESSION "bumplab-skip:" ${mikk_fixture})
endif()
