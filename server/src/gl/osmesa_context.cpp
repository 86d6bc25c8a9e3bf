// OSMesa backend, built only into `sonarsimd-osmesa` (see headless_context.hpp).
#include <vector>

#include <GL/osmesa.h>

#include "gl/headless_context.hpp"

namespace sonarsim::gl {

namespace {

class OSMesaHeadlessContext final : public HeadlessContext {
public:
    OSMesaHeadlessContext() {
        const int attribs[] = {
            OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
        context_ = OSMesaCreateContextAttribs(attribs, nullptr);
        if (!context_) throw ContextError("osmesa: OSMesaCreateContextAttribs failed");
        try {
            if (!makeCurrent()) throw ContextError("osmesa: OSMesaMakeCurrent failed");
            queryInfo("osmesa");
        } catch (...) {
            OSMesaDestroyContext(context_);
            throw;
        }
    }
    ~OSMesaHeadlessContext() override { OSMesaDestroyContext(context_); }

    // Rendering goes to FBOs; the 1×1 default framebuffer only satisfies
    // OSMesaMakeCurrent, which requires a buffer.
    bool makeCurrent() override {
        return OSMesaMakeCurrent(context_, dummy_.data(), GL_UNSIGNED_BYTE, 1, 1) == GL_TRUE;
    }

private:
    OSMesaContext context_ = nullptr;
    std::vector<unsigned char> dummy_ = std::vector<unsigned char>(4);
};

}  // namespace

bool isOSMesaBuild() { return true; }

std::unique_ptr<HeadlessContext> createContext(Backend backend) {
    if (backend == Backend::EglDevice || backend == Backend::EglSurfaceless)
        throw ContextError("--gl " + backendName(backend) +
                           ": this executable is built for OSMesa; run sonarsimd instead");
    return std::make_unique<OSMesaHeadlessContext>();
}

}  // namespace sonarsim::gl
