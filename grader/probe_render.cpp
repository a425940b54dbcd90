#include <cstdlib>
#include <optional>
#include <string>

#include "framework/error.hpp"
#include "framework/runner.hpp"
#include "grader/probe.hpp"

std::unique_ptr<bumplab::Scene> make_lab_scene();

namespace probe {

namespace {

// The scene's folder: in the grader's sandbox, $BUMPLAB_SCENES/NN-topic (grader/view.hpp);
// else where the build found it.
std::string scene_dir() {
    const char* scenes = std::getenv("BUMPLAB_SCENES");
    if (!scenes || !*scenes) return BUMPLAB_SCENE_DIR;
    const std::string built = BUMPLAB_SCENE_DIR;
    return std::string(scenes) + "/" + built.substr(built.find_last_of('/') + 1);
}

}  // namespace

void render_case(const Case& c, Writer& out) {
    auto scene = make_lab_scene();
    const bumplab::SceneDefaults d = scene->defaults();
    bumplab::SceneContext ctx{c.lab_dir, scene_dir(), d.settings, c.inputs};
    // value() returns a copy: keep it alive while iterating.
    const nlohmann::json toggles = c.params.value("toggles", nlohmann::json::object());
    const nlohmann::json params = c.params.value("params", nlohmann::json::object());
    for (const auto& [name, on] : toggles.items()) {
        bumplab::Toggle* t = ctx.settings.find_toggle(name);
        if (!t) throw bumplab::Error("render case: the scene has no toggle '" + name + "'");
        t->on = on.get<bool>();
    }
    for (const auto& [name, v] : params.items()) {
        bumplab::Param* p = ctx.settings.find_param(name);
        if (!p) throw bumplab::Error("render case: the scene has no parameter '" + name + "'");
        p->value = v.get<double>();
    }
    const auto size = c.params.value("size", std::vector<int>{d.width, d.height});
    const double time = c.params.value("time", d.start_time);
    // "camera": {"yaw_deg", "pitch_deg", "distance"}: the scene's camera, moved (a render from
    // another eye, so that a shader must use the eye position it is given).
    std::optional<bumplab::OrbitCamera> camera;
    if (c.params.contains("camera")) {
        const nlohmann::json& cam = c.params.at("camera");
        camera = d.camera;
        camera->yaw = glm::radians(float(cam.value("yaw_deg", double(glm::degrees(d.camera.yaw)))));
        camera->pitch = glm::radians(float(cam.value("pitch_deg", double(glm::degrees(d.camera.pitch)))));
        camera->distance = float(cam.value("distance", double(d.camera.distance)));
    }
    bumplab::RendererInfo made_by;
    out.image("render", bumplab::render_offscreen(*scene, ctx, size.at(0), size.at(1), time, "", camera, &made_by));
    out.renderer(made_by);
}

}  // namespace probe
