#include "framework/window.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "framework/context.hpp"
#include "framework/error.hpp"

namespace bumplab {

struct Window::State {
    WindowInput input;
    bool dragging = false;
    double last_x = 0, last_y = 0;
};

static std::string glfw_error() {
    const char* description = nullptr;
    glfwGetError(&description);
    return description ? description : "unknown GLFW error";
}

bool display_available() {
    if (!glfwInit()) return false;
    glfwTerminate();
    return true;
}

Window::Window(const std::string& title, int width, int height) {
    if (!glfwInit())
        throw Error("window: GLFW cannot start (" + glfw_error() + ")",
                    "a window needs an X display; without one, render offscreen with --out FILE.png");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_FALSE);
    glfwWindowHint(GLFW_SAMPLES, 0);  // no multisampling: the same pixels as offscreen
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) {
        const std::string e = glfw_error();
        glfwTerminate();
        throw Error("window: cannot create a 3.3 core window (" + e + ")");
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(1);
    try {
        load_gl(reinterpret_cast<GlProc (*)(const char*)>(&glfwGetProcAddress), "glfw");
    } catch (...) {
        glfwDestroyWindow(window_);
        glfwTerminate();
        throw;
    }
    state_ = new State;
    glfwGetCursorPos(window_, &state_->last_x, &state_->last_y);
    glfwSetWindowUserPointer(window_, state_);
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int) {
        if (action != GLFW_PRESS) return;
        static_cast<State*>(glfwGetWindowUserPointer(w))->input.keys_pressed.push_back(key);
    });
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int) {
        auto* s = static_cast<State*>(glfwGetWindowUserPointer(w));
        if (button != GLFW_MOUSE_BUTTON_LEFT) return;
        s->dragging = action == GLFW_PRESS;
    });
    // Every motion updates the last position (not only while dragging): a drag is measured
    // between the events themselves, in their order, however many arrive in one poll. (Asking
    // glfwGetCursorPos at the press would give where the pointer is by the time the press is
    // handled, and lose the start of a quick drag.)
    glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) {
        auto* s = static_cast<State*>(glfwGetWindowUserPointer(w));
        if (s->dragging) {
            s->input.drag_dx += float(x - s->last_x);
            s->input.drag_dy += float(y - s->last_y);
        }
        s->last_x = x;
        s->last_y = y;
    });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) {
        static_cast<State*>(glfwGetWindowUserPointer(w))->input.scroll += float(dy);
    });
}

Window::~Window() {
    glfwDestroyWindow(window_);
    delete state_;
    glfwTerminate();
}

bool Window::should_close() const { return glfwWindowShouldClose(window_); }
void Window::close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }

WindowInput Window::poll() {
    glfwPollEvents();
    WindowInput in = std::move(state_->input);
    state_->input = WindowInput{};
    return in;
}

void Window::swap() { glfwSwapBuffers(window_); }

void Window::framebuffer_size(int& width, int& height) const {
    glfwGetFramebufferSize(window_, &width, &height);
}

}  // namespace bumplab
