#pragma once
// The folders that a demo or a test finds its files in (the lab's folder, the scene's, the
// source tree, the shared assets...), as the build that compiled it knows them.
//
// CMake writes them into a small file of the target's own (cmake/BuildPaths.cmake,
// bumplab_build_paths), not into compile definitions. A definition that holds a path is part of
// every compile command of the target, so two copies of the tree in two folders (the student
// kit's test, the Gradescope test, a second clone) would compile every file anew: ccache, keyed
// on the command, could share nothing between them. With the paths in that one file, only it
// differs. A target that uses a name its CMake code did not set fails to link, naming it.
//
// Hidden, so that each executable and shared library keeps its own (a probe's library loaded
// by a program of another lab does not take that program's folders).

extern "C" {
__attribute__((visibility("hidden"))) extern const char bumplab_path_lab_dir[];     // labs/NN or solutions/NN
__attribute__((visibility("hidden"))) extern const char bumplab_path_scene_dir[];   // scenes/NN-topic
__attribute__((visibility("hidden"))) extern const char bumplab_path_common_dir[];  // scenes/common
__attribute__((visibility("hidden"))) extern const char bumplab_path_source_dir[];  // the tree's root
__attribute__((visibility("hidden"))) extern const char bumplab_path_gltf_assets[];  // ../shared/assets/gltf
__attribute__((visibility("hidden"))) extern const char bumplab_path_lab_meshes[];  // BUILD/lab_meshes
__attribute__((visibility("hidden"))) extern const char bumplab_path_test_tmp[];    // a build folder for scratch files
}

#define BUMPLAB_LAB_DIR bumplab_path_lab_dir
#define BUMPLAB_SCENE_DIR bumplab_path_scene_dir
#define BUMPLAB_COMMON_DIR bumplab_path_common_dir
#define BUMPLAB_SOURCE_DIR bumplab_path_source_dir
#define BUMPLAB_GLTF_ASSETS bumplab_path_gltf_assets
#define BUMPLAB_LAB_MESHES bumplab_path_lab_meshes
#define BUMPLAB_TEST_TMP bumplab_path_test_tmp
