#include <GL/gl.h>

#include "gl/headless_context.hpp"

namespace sonarsim::gl {

namespace {
constexpr GLenum kContextProfileMask = 0x9126;  // GL_CONTEXT_PROFILE_MASK
constexpr GLint kCoreProfileBit = 0x00000001;   // GL_CONTEXT_CORE_PROFILE_BIT

std::string glString(GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return s ? std::string(s) : std::string();
}
}  // namespace

Backend parseBackend(const std::string& name) {
    if (name == "auto") return Backend::Auto;
    if (name == "egl-device") return Backend::EglDevice;
    if (name == "egl-surfaceless") return Backend::EglSurfaceless;
    if (name == "osmesa") return Backend::OSMesa;
    throw std::invalid_argument("unknown backend '" + name +
                                "' (expected auto, egl-device, egl-surfaceless or osmesa)");
}

std::string backendName(Backend backend) {
    switch (backend) {
        case Backend::Auto:
            return "auto";
        case Backend::EglDevice:
            return "egl-device";
        case Backend::EglSurfaceless:
            return "egl-surfaceless";
        case Backend::OSMesa:
            return "osmesa";
    }
    return "?";
}

void HeadlessContext::queryInfo(const std::string& backend) {
    info_.backend = backend;
    info_.vendor = glString(GL_VENDOR);
    info_.renderer = glString(GL_RENDERER);
    info_.version = glString(GL_VERSION);
    if (info_.version.empty())
        throw ContextError(backend + ": GL_VERSION is null; GL entry points do not reach this context");
    GLint profile = 0;
    glGetIntegerv(kContextProfileMask, &profile);
    if (profile & kCoreProfileBit)
        throw ContextError(backend + ": got a core-profile context (" + info_.version +
                           "); Debian's OSG needs a compatibility profile");
}

}  // namespace sonarsim::gl
