#include "framework/error.hpp"
#include "framework/runner.hpp"
#include "grader/probe.hpp"

std::unique_ptr<bumplab::Scene> make_lab_scene();

namespace probe {

void render_case(const Case& c, Writer& out) {
    auto scene = make_lab_scene();
    const bumplab::SceneDefaults d = scene->defaults();
    bumplab::SceneContext ctx{c.lab_dir, BUMPLAB_SCENE_DIR, d.settings, c.inputs};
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
    bumplab::RendererInfo made_by;
    out.image("render", bumplab::render_offscreen(*scene, ctx, size.at(0), size.at(1), time, "", std::nullopt, &made_by));
    out.renderer(made_by);
}

}  // namespace probe
