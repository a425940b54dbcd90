// The EGL backend: an offscreen OpenGL core context with no window system, on Mesa's
// surfaceless platform (EGL_MESA_platform_surfaceless: llvmpipe with no device at all, the
// renderer OSMesa had) or, failing that, on the device platform (EGL_EXT_platform_device: a
// GPU's driver, or Mesa's software device). This is OSMesa's successor: Mesa 25.1 removed
// OSMesa, and GPU machines offer EGL. BUMPLAB_EGL_PLATFORM=device|surfaceless picks one only.
#include "framework/context.hpp"
#include "framework/error.hpp"
#include "framework/gl.hpp"

#ifdef BUMPLAB_HAVE_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>
#include <vector>

namespace bumplab {
namespace {

std::string egl_error() {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%04x", unsigned(eglGetError()));
    return buf;
}

class EglContext final : public GlContext {
public:
    EglContext(EGLDisplay dpy, std::string platform) : dpy_(dpy), platform_(std::move(platform)) {
        if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI(EGL_OPENGL_API)");
        const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_RED_SIZE, 8,
                                         EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
        EGLConfig config = nullptr;
        EGLint count = 0;
        // A config is optional for surfaceless contexts (EGL_KHR_no_config_context), but
        // asking for one keeps older drivers happy.
        if (!eglChooseConfig(dpy_, config_attribs, &config, 1, &count) || count < 1)
            config = EGL_NO_CONFIG_KHR;
        const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
        ctx_ = eglCreateContext(dpy_, config, EGL_NO_CONTEXT, ctx_attribs);
        if (ctx_ == EGL_NO_CONTEXT) fail("eglCreateContext(3.3 core)");
        if (!eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_))
            fail("eglMakeCurrent without a surface (EGL_KHR_surfaceless_context)");
        try {
            load_gl(reinterpret_cast<GlProc (*)(const char*)>(&eglGetProcAddress), "egl");
        } catch (...) {
            release();
            throw;
        }
    }
    ~EglContext() override { release(); }
    std::string backend() const override { return "egl (" + platform_ + ")"; }

private:
    [[noreturn]] void fail(const std::string& call) {
        const std::string e = egl_error();
        release();
        throw Error("egl (" + platform_ + "): " + call + " failed, EGL error " + e);
    }
    void release() {
        if (dpy_ == EGL_NO_DISPLAY) return;
        eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (ctx_ != EGL_NO_CONTEXT) eglDestroyContext(dpy_, ctx_);
        eglTerminate(dpy_);
        dpy_ = EGL_NO_DISPLAY;
    }
    EGLDisplay dpy_;
    EGLContext ctx_ = EGL_NO_CONTEXT;
    std::string platform_;
};

bool has_extension(const char* list, const char* name) {
    if (!list) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = std::strstr(list, name); p; p = std::strstr(p + 1, name))
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

// Tries each EGL device in turn; returns a context on the first that starts.
std::unique_ptr<GlContext> try_device_platform(std::string& why) {
    auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    if (!query_devices) {
        why += "\n  device: eglQueryDevicesEXT is not available";
        return nullptr;
    }
    EGLDeviceEXT devices[16];
    EGLint n = 0;
    if (!query_devices(16, devices, &n) || n == 0) {
        why += "\n  device: no EGL devices";
        return nullptr;
    }
    for (EGLint i = 0; i < n; ++i) {
        EGLDisplay dpy = eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        EGLint major = 0, minor = 0;
        if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor)) {
            why += "\n  device " + std::to_string(i) + ": eglInitialize failed, " + egl_error();
            continue;
        }
        try {
            return std::make_unique<EglContext>(dpy, "device " + std::to_string(i));
        } catch (const Error& e) {
            why += std::string("\n  ") + e.what();
        }
    }
    return nullptr;
}

std::unique_ptr<GlContext> try_surfaceless_platform(std::string& why) {
    EGLDisplay dpy = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor)) {
        why += "\n  surfaceless: eglInitialize failed, " + egl_error();
        return nullptr;
    }
    try {
        return std::make_unique<EglContext>(dpy, "surfaceless");
    } catch (const Error& e) {
        why += std::string("\n  ") + e.what();
        return nullptr;
    }
}

}  // namespace

std::unique_ptr<GlContext> create_egl_context() {
    const char* clients = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    const char* only = std::getenv("BUMPLAB_EGL_PLATFORM");
    const std::string want = only ? only : "";
    std::string why;
    if (!want.empty() && want != "device" && want != "surfaceless")
        throw Error("BUMPLAB_EGL_PLATFORM='" + want + "': expected device or surfaceless",
                    "unset it to try surfaceless, then device");
    if (want.empty() || want == "surfaceless") {
        if (has_extension(clients, "EGL_MESA_platform_surfaceless")) {
            if (auto ctx = try_surfaceless_platform(why)) return ctx;
        } else {
            why += "\n  surfaceless: EGL_MESA_platform_surfaceless is not offered";
        }
    }
    if (want.empty() || want == "device") {
        if (has_extension(clients, "EGL_EXT_platform_device")) {
            if (auto ctx = try_device_platform(why)) return ctx;
        } else {
            why += "\n  device: EGL_EXT_platform_device is not offered";
        }
    }
    throw Error("egl: no offscreen OpenGL 3.3 core context could be created:" + why,
                std::string("install Mesa's EGL (libegl-mesa0) or a GPU driver with EGL") +
                    (osmesa_built_in() ? ", or use --backend osmesa" : ""));
}

}  // namespace bumplab

#else

namespace bumplab {
std::unique_ptr<GlContext> create_egl_context() {
    throw Error("egl: this build has no EGL backend (pkg-config found no egl)",
                std::string("install libegl-dev and rebuild") +
                    (osmesa_built_in() ? ", or use --backend osmesa" : ""));
}
}  // namespace bumplab

#endif
