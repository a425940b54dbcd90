// The OSMesa backend: a core-profile context on Mesa's llvmpipe, with no display at all.
// Where Mesa has no OSMesa (25.1 and later) the build has no BUMPLAB_HAVE_OSMESA and the
// offscreen default is EGL (context.hpp).
//
// This file alone sees <GL/osmesa.h>, and it does not include glad's header (framework/gl.hpp):
// osmesa.h includes the system's <GL/gl.h>, which glad refuses to sit beside, and from Mesa 25
// on it declares its functions with GLAPI and APIENTRY, which only <GL/gl.h> defines. The
// context is made here; every GL entry point is loaded through glad by load_gl (context.cpp).
#include "framework/context.hpp"
#include "framework/error.hpp"

#ifdef BUMPLAB_HAVE_OSMESA
#include <GL/osmesa.h>

#include <vector>

namespace bumplab {
namespace {

class OsmesaContext final : public GlContext {
public:
    OsmesaContext() {
        const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA,
                               OSMESA_DEPTH_BITS, 24,
                               OSMESA_STENCIL_BITS, 8,
                               OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION, 3,
                               OSMESA_CONTEXT_MINOR_VERSION, 3,
                               0};
        ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
        if (!ctx_)
            throw Error("osmesa: OSMesaCreateContextAttribs failed for a 3.3 core profile",
                        "Mesa's OSMesa (libosmesa6) is needed, or try --backend egl");
        // The default framebuffer is never drawn to (scenes render into a Framebuffer object),
        // but OSMesa needs one to make the context current.
        buffer_.resize(4);
        if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
            OSMesaDestroyContext(ctx_);
            throw Error("osmesa: OSMesaMakeCurrent failed");
        }
        try {
            load_gl(reinterpret_cast<GlProc (*)(const char*)>(&OSMesaGetProcAddress), "osmesa");
        } catch (...) {
            OSMesaDestroyContext(ctx_);
            throw;
        }
    }
    ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }
    std::string backend() const override { return "osmesa"; }

private:
    OSMesaContext ctx_ = nullptr;
    std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context() { return std::make_unique<OsmesaContext>(); }

}  // namespace bumplab

#else

namespace bumplab {
std::unique_ptr<GlContext> create_osmesa_context() {
    throw Error("osmesa: this build has no OSMesa backend (pkg-config found no osmesa when it was "
                "configured; Mesa 25.1 and later have none)",
                "use --backend egl (this build's default), or install libosmesa6-dev where the "
                "release has it and configure again");
}
}  // namespace bumplab

#endif
