// Window: a GLFW window with a GL 3.3 core context, and the input the runner needs.
//
//   bumplab::Window win("Lab 02", 800, 600);   // current on return, GL loaded through GLFW
//   while (!win.should_close()) {
//       bumplab::WindowInput in = win.poll();  // key presses, drag, scroll, clicks since last poll
//       ... draw ...
//       win.swap();
//   }
//
// GLFW needs a display (X11): windows are for people; tests run them under xvfb-run.
// Wraps glfwInit, glfwCreateWindow, glfwGetProcAddress, glfwPollEvents, glfwSwapBuffers.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

struct GLFWwindow;

namespace bumplab {

struct WindowInput {
    std::vector<int> keys_pressed;   // GLFW key codes, in order
    float drag_dx = 0, drag_dy = 0;  // pixels moved with the left button held
    float scroll = 0;                // wheel steps
    // Left-button clicks (press and release less than 3 pixels apart), where released, in
    // framebuffer pixels from the top-left corner.
    std::vector<glm::vec2> clicks;
};

class Window {
public:
    Window(const std::string& title, int width, int height);  // throws Error without a display
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;
    ~Window();

    bool should_close() const;
    void close();
    WindowInput poll();
    void swap();
    void framebuffer_size(int& width, int& height) const;
    // Presses and scrolls where `on_panel(x, y)` (window coordinates) is true belong to an
    // on-screen panel (panel.hpp): they start no drag and no click and zoom nothing.
    void set_panel_area(std::function<bool(double x, double y)> on_panel);
    GLFWwindow* handle() const { return window_; }  // for the panel's GLFW backend

    struct State;  // callback state, kept behind the GLFW user pointer

private:
    GLFWwindow* window_ = nullptr;
    State* state_ = nullptr;
};

// Whether a window can open here (GLFW initialises: an X display is reachable).
bool display_available();

}  // namespace bumplab
