// Helpers for the lab tests: where the tree under test keeps its files, and offscreen renders
// of the lab's scene with chosen settings.
//
//   bumplab::Image img = labtest::render(make_lab_scene(), 128, 128, 0.0, {{"bump", false}});
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "framework/build_paths.hpp"
#include "framework/runner.hpp"

std::unique_ptr<bumplab::Scene> make_lab_scene();

namespace labtest {

// The folder of the tree under test (labs/NN-topic or solutions/NN-topic).
inline std::string lab_dir() { return BUMPLAB_LAB_DIR; }
inline std::string scene_dir() { return BUMPLAB_SCENE_DIR; }

// Renders the lab's scene offscreen on OSMesa with its defaults and these toggle values (and
// numeric and text parameters).
inline bumplab::Image render(int width, int height, double time,
                             const std::vector<std::pair<std::string, bool>>& toggles = {},
                             const std::vector<std::pair<std::string, double>>& params = {},
                             const std::vector<std::pair<std::string, std::string>>& texts = {}) {
    auto scene = make_lab_scene();
    bumplab::SceneContext ctx{lab_dir(), scene_dir(), scene->defaults().settings};
    for (const auto& [name, on] : toggles) ctx.settings.find_toggle(name)->on = on;
    for (const auto& [name, v] : params) ctx.settings.find_param(name)->value = v;
    for (const auto& [name, v] : texts) ctx.settings.find_text(name)->value = v;
    return bumplab::render_offscreen(*scene, ctx, width, height, time);
}

// A Khronos glTF test model (NormalTangentTest, NormalTangentMirrorTest) in ../shared/assets/gltf
// beside the project: scenes/NN-topic -> the project root -> ../shared. The assets live outside
// the repository; tests that use them skip when the file is absent.
inline std::string khronos_model(const std::string& model) {
    return scene_dir() + "/../../../shared/assets/gltf/" + model + "/" + model + ".gltf";
}

// Mean of one channel over an image.
inline double mean_channel(const bumplab::Image& img, int c) {
    double sum = 0;
    for (std::size_t i = c; i < img.pixels.size(); i += img.channels) sum += img.pixels[i];
    return sum / (double(img.pixels.size()) / img.channels);
}

}  // namespace labtest
