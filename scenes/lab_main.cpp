// main() of every lab executable: the scene of one lab, linked with the student's or the
// reference code; the folders come from add_lab() in cmake/AddLab.cmake.
#include "framework/build_paths.hpp"
#include "framework/runner.hpp"

std::unique_ptr<bumplab::Scene> make_lab_scene();  // defined by each lab's scene.cpp

int main(int argc, char** argv) {
    return bumplab::run_lab(argc, argv,
                            {BUMPLAB_PROGRAM, BUMPLAB_LAB_DIR, BUMPLAB_SCENE_DIR, make_lab_scene});
}
