#include <cstdlib>
#include <optional>
#include <string>

#include "framework/build_paths.hpp"
#include "framework/error.hpp"
#include "framework/runner.hpp"
#include "grader/probe/probe.hpp"

std::unique_ptr<bumplab::Scene> make_lab_scene();

namespace probe {

namespace {

// The scene's folder: in the grader's sandbox, $BUMPLAB_SCENES/NN-topic (a View: grader/isolation/isolation.hpp);
// else where the build found it.
std::string scene_dir() {
    const char* scenes = std::getenv("BUMPLAB_SCENES");
    if (!scenes || !*scenes) return BUMPLAB_SCENE_DIR;
    const std::string built = BUMPLAB_SCENE_DIR;
    return std::string(scenes) + "/" + built.substr(built.find_last_of('/') + 1);
}

}  // namespace

namespace {

// One view's part of a case: its toggles (onto a copy of `base`), its time and its camera
// ("camera": {"yaw_deg", "pitch_deg", "distance"}: the scene's camera, moved, so that a shader
// must use the eye position it is given).
bumplab::View view_of(const nlohmann::json& v, const bumplab::SceneDefaults& d, const bumplab::Settings& base) {
    const auto size = v.value("size", std::vector<int>{d.width, d.height});
    if (size.size() != 2 || size[0] < 1 || size[1] < 1 || size[0] > 4096 || size[1] > 4096)
        throw bumplab::Error("render case: \"size\" must be [width, height], each 1 to 4096");
    bumplab::View view{size[0], size[1], v.value("time", d.start_time), d.camera, base};
    const nlohmann::json toggles = v.value("toggles", nlohmann::json::object());  // a copy, kept alive
    for (const auto& [name, on] : toggles.items()) {
        bumplab::Toggle* t = view.settings.find_toggle(name);
        if (!t) throw bumplab::Error("render case: the scene has no toggle '" + name + "'");
        t->on = on.get<bool>();
    }
    if (v.contains("camera")) {
        const nlohmann::json& cam = v.at("camera");
        view.camera.yaw = glm::radians(float(cam.value("yaw_deg", double(glm::degrees(d.camera.yaw)))));
        view.camera.pitch = glm::radians(float(cam.value("pitch_deg", double(glm::degrees(d.camera.pitch)))));
        view.camera.distance = float(cam.value("distance", double(d.camera.distance)));
    }
    return view;
}

}  // namespace

// params: "params" (the scene's parameters, read by init) and either one view's "size",
// "toggles", "camera" and "time" (output "render") or "views": [{"size", "toggles", "camera",
// "time"}, ...] (outputs "render-0", "render-1", ...: the grader's render cases that differ in
// those only, made with one init: grader/grading_grade.cpp).
void render_case(const Case& c, Writer& out) {
    auto scene = make_lab_scene();
    const bumplab::SceneDefaults d = scene->defaults();
    bumplab::SceneContext ctx{c.lab_dir, scene_dir(), d.settings, c.inputs};
    const nlohmann::json params = c.params.value("params", nlohmann::json::object());
    for (const auto& [name, v] : params.items()) {
        bumplab::Param* p = ctx.settings.find_param(name);
        if (!p) throw bumplab::Error("render case: the scene has no parameter '" + name + "'");
        p->value = v.get<double>();
    }
    bumplab::RendererInfo made_by;
    if (!c.params.contains("views")) {
        const bumplab::View v = view_of(c.params, d, ctx.settings);
        ctx.settings = v.settings;  // init sees the toggles too, as it always has
        out.image("render", bumplab::render_offscreen(*scene, ctx, v.width, v.height, v.time, "", v.camera, &made_by));
    } else {
        std::vector<bumplab::View> views;
        for (const auto& v : c.params.at("views")) views.push_back(view_of(v, d, ctx.settings));
        const auto images = bumplab::render_offscreen_views(*scene, ctx, views, "", &made_by);
        for (std::size_t k = 0; k < images.size(); ++k) out.image("render-" + std::to_string(k), images[k]);
    }
    out.renderer(made_by);
}

}  // namespace probe
