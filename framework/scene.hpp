// Scene: what a lab shows, written once and run unchanged in a window or offscreen.
//
//   class WallScene : public bumplab::Scene {
//       SceneDefaults defaults() const override;            // camera, size, start time, toggles
//       void init(const SceneContext& ctx) override;        // build meshes, textures, shaders
//       void draw(const Frame& frame) override;             // one frame at frame.time
//   };
//
// The runner (runner.hpp) makes the GL context current, calls init once, then draw per frame
// with the same camera, settings and time in both modes, so the offscreen image is the
// window's first frame. A scene keeps its state in its own members; there are no globals.
#pragma once
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "framework/camera.hpp"
#include "framework/mesh.hpp"
#include "framework/options.hpp"

namespace bumplab {

struct SceneDefaults {
    std::string title;             // first line of --help and the window title
    std::string tasks;             // the handout's task IDs, "L04.T1-T7" (the window's panel)
    OrbitCamera camera;
    int width = 512, height = 512;
    double start_time = 0.0;       // seconds; animated scenes move with time in the window
    glm::vec3 clear_color{0.1f, 0.3f, 0.6f};
    Settings settings;             // toggles and parameters with their defaults
};

// Where a scene finds its files at run time.
struct SceneContext {
    std::string lab_dir;    // the student's (or the solution's) folder: their shaders
    std::string scene_dir;  // the scene's own folder: shaders the student does not write
    Settings settings;      // after --set and --NAME VALUE
    // Files standing in for results the scene would compute with the lab's code (the grader
    // renders one tree's shaders with another tree's textures or meshes): name -> path.
    std::map<std::string, std::string> inputs;
    std::string input(const std::string& name) const {
        auto it = inputs.find(name);
        return it == inputs.end() ? std::string() : it->second;
    }
};

struct Frame {
    int width, height;
    double time;
    const OrbitCamera& camera;
    const Settings& settings;  // toggles may change between frames in the window
    glm::mat4 view() const { return camera.view(); }
    glm::mat4 projection() const { return camera.projection(float(width) / float(height)); }
};

class Scene {
public:
    virtual ~Scene() = default;
    virtual SceneDefaults defaults() const = 0;
    virtual void init(const SceneContext& ctx) = 0;
    // Draws what init() made as the frame says (its time, camera and toggles). It calls none of
    // the lab's (the student's) functions, and nothing one frame leaves changes another's
    // picture (a cache of what init made, built at the first frame that needs it, is fine), so
    // that any frame of one init is the same picture as the first frame of a fresh one: the grader renders several views after one init (framework/runner.hpp,
    // render_offscreen_views), and grader/tests/test_views.py holds every lab to it.
    virtual void draw(const Frame& frame) = 0;
    // The lab's mesh for `--export FILE.gltf`, computed with the lab's code and settings but
    // no GL context; labs without a mesh of their own return nothing.
    virtual std::optional<Mesh> export_mesh(const SceneContext& ctx) {
        (void)ctx;
        return std::nullopt;
    }
    // Where export_mesh()'s mesh is drawn in this frame (object to world): a click in the
    // window picks its vertices through this transform (panel.hpp).
    virtual glm::mat4 mesh_model(const Frame& frame) const {
        (void)frame;
        return glm::mat4(1.0f);
    }
};

}  // namespace bumplab
