// Panel: the window's on-screen panel, drawn from what the scene declares (Dear ImGui).
//
//   bumplab::Panel panel(window);                 // after the Window: chains its callbacks
//   window.set_panel_area([&](double x, double y) { return panel.covers(x, y); });
//   while (...) {
//       window.poll();
//       panel.begin_frame();
//       bumplab::PanelChange c = panel.draw(model, settings);  // checkboxes, sliders edit settings
//       ... draw the scene, copy it to the screen ...
//       panel.render();                           // over the default framebuffer
//   }
//
// The lab's title and tasks, one checkbox per toggle (its key beside it), one slider per
// parameter within its declared range and a field per text parameter, the frame time, the
// renderer, the `./bumplab render` line of the current view and the picked vertex's frame: no
// scene writes panel code. Only the window draws it (runner.cpp); an offscreen render never
// contains it. Wraps Dear ImGui 1.86 from Debian (libimgui-dev), whose static library holds
// the GLFW and OpenGL 3 backends compiled; their GL entry points are loaded again through
// glfwGetProcAddress, as glad's are (panel.cpp).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "framework/options.hpp"
#include "framework/pick.hpp"

namespace bumplab {

class Window;

// The picked vertex, as the panel shows it: the student's frame, the reference's beside it.
struct PanelPick {
    std::uint32_t vertex = 0;
    VertexFrame mine;
    std::optional<VertexFrame> reference;
    std::string reference_note;  // why there is no reference column, when there is none
    // The frame on screen, in window pixels: the vertex and the ends of its T, B and N.
    std::optional<glm::vec2> at, t_end, b_end, n_end;
    std::optional<glm::vec2> ref_t_end, ref_b_end, ref_n_end;  // the reference's, thinner
};

// What the runner knows and the panel shows, besides the settings it edits.
struct PanelModel {
    std::string title;
    std::string tasks;           // "L04.T1-T6"
    std::string renderer;        // GL_RENDERER, GL_VERSION
    std::string render_command;  // ./bumplab render ... reproducing the view
    std::string mesh_info;       // "1225 vertices, 2304 triangles", "" without a mesh
    std::string pick_note;       // what a click does here, or why it picks nothing
    std::string error;           // the last change the scene refused (shown in red)
    std::optional<PanelPick> pick;
};

struct PanelChange {
    std::vector<std::size_t> toggled;  // indices into settings.toggles
    bool params = false;               // a parameter or text changed: rebuild the scene
};

class Panel {
public:
    explicit Panel(Window& window);  // throws Error where the backends cannot start
    Panel(const Panel&) = delete;
    Panel& operator=(const Panel&) = delete;
    ~Panel();

    bool visible() const { return visible_; }
    void set_visible(bool v) { visible_ = v; }
    // Whether the window point (x, y) lies on the panel as last drawn (never while hidden).
    bool covers(double x, double y) const;
    bool typing() const;  // a text field has the keyboard: keys are not shortcuts

    void begin_frame();
    PanelChange draw(const PanelModel& model, Settings& settings);
    void render();
    // The last frame's panel as text: its rectangle, each widget's, then each line it showed
    // ("panel X Y W H", "checkbox NAME X Y W H", "slider NAME X Y W H", "text ..."). The
    // window writes it beside a --screenshot, for the tests (framework/panel_window_test.py).
    std::string describe() const { return description_; }

private:
    bool visible_ = true;
    bool in_frame_ = false;
    glm::vec4 rect_{0.0f};  // x, y, width, height
    std::string description_;
};

}  // namespace bumplab
