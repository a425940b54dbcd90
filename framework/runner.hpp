// The scene runner: the main() of every lab executable, and offscreen rendering for tests.
//
//   int main(int argc, char** argv) {
//       return bumplab::run_lab(argc, argv, {"lab02", LAB_DIR, SCENE_DIR, make_scene});
//   }
//   // in a test, with no window:
//   bumplab::Image img = bumplab::render_offscreen(scene, ctx, 256, 256, 0.0);
//
// Both modes call draw_frame() with the scene's defaults and the same camera, settings and
// time, so `--out a.png` writes exactly the window's first frame. Errors print to stderr
// and give exit status 2 (bad input) or 1 (failure while rendering).
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "framework/context.hpp"
#include "framework/image.hpp"
#include "framework/scene.hpp"

namespace bumplab {

struct LabProgram {
    std::string name;       // "lab02" or "lab02_solution"
    std::string lab_dir;    // default folder of the student's (or solution's) files
    std::string scene_dir;  // the scene's own files
    std::function<std::unique_ptr<Scene>()> make_scene;
};

int run_lab(int argc, char** argv, const LabProgram& program);

// Clears with the scene's colour, enables depth testing and draws one frame into the bound
// framebuffer. The single drawing path of both modes.
void draw_frame(Scene& scene, const SceneDefaults& defaults, const Frame& frame);

// Creates an offscreen context (backend "osmesa", "egl" or "" for the default, context.hpp),
// inits the scene and renders one frame at `time` with the scene's default camera, or `camera`
// (--camera). `made_by`, when given, receives what rendered it. Throws Error.
Image render_offscreen(Scene& scene, const SceneContext& ctx, int width, int height, double time,
                       const std::string& backend = "",
                       const std::optional<OrbitCamera>& camera = std::nullopt,
                       RendererInfo* made_by = nullptr);

// One picture of a scene already initialised: its size, time, camera and toggles (the
// parameters are read by init, so they are the same for every view of one init).
struct View {
    int width = 0, height = 0;
    double time = 0.0;
    OrbitCamera camera;
    Settings settings;
};

// Creates an offscreen context, inits the scene once (with ctx.settings) and renders each view
// into a fresh framebuffer, in order: the grader's render cases that differ only in what
// draw() reads (grader/probe/probe_render.cpp). Each view is drawn as render_offscreen() draws its
// one frame, through draw_frame(), which resets the state a frame depends on; scenes keep
// what init() made and read the rest from the Frame. Throws Error.
std::vector<Image> render_offscreen_views(Scene& scene, const SceneContext& ctx, const std::vector<View>& views, const std::string& backend = "",
                                          RendererInfo* made_by = nullptr);

}  // namespace bumplab
