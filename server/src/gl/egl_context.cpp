// EGL backends: the device platform (a GPU when one exists) and Mesa's
// surfaceless platform (llvmpipe on CPU). Neither needs X or DISPLAY.
#include <cstring>
#include <iostream>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "gl/headless_context.hpp"

namespace sonarsim::gl {

namespace {

std::string eglErrorText(const char* what) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s failed (EGL error 0x%04x)", what, eglGetError());
    return buf;
}

template <typename Fn>
Fn eglProc(const char* name) {
    return reinterpret_cast<Fn>(eglGetProcAddress(name));
}

class EglContext final : public HeadlessContext {
public:
    EglContext(EGLDisplay display, const std::string& backend) : display_(display) {
        try {
            init(backend);
        } catch (...) {
            destroy();
            throw;
        }
    }

    ~EglContext() override { destroy(); }

    bool makeCurrent() override {
        return eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) == EGL_TRUE;
    }

private:
    void init(const std::string& backend) {
        EGLint major = 0, minor = 0;
        if (!eglInitialize(display_, &major, &minor))
            throw ContextError(backend + ": " + eglErrorText("eglInitialize"));
        if (!eglBindAPI(EGL_OPENGL_API))
            throw ContextError(backend + ": " + eglErrorText("eglBindAPI(EGL_OPENGL_API)"));
        // EGL_SURFACE_TYPE defaults to windows, which headless displays lack.
        // Rendering goes to FBOs, so the config's own buffers do not matter.
        const EGLint configAttribs[] = {EGL_SURFACE_TYPE,
                                        EGL_PBUFFER_BIT,
                                        EGL_RENDERABLE_TYPE,
                                        EGL_OPENGL_BIT,
                                        EGL_RED_SIZE,
                                        8,
                                        EGL_GREEN_SIZE,
                                        8,
                                        EGL_BLUE_SIZE,
                                        8,
                                        EGL_NONE};
        EGLConfig config = nullptr;
        EGLint count = 0;
        if (!eglChooseConfig(display_, configAttribs, &config, 1, &count) || count == 0)
            throw ContextError(backend + ": no EGL config for desktop GL pbuffers");
        // No version attributes: Mesa and NVIDIA then give the newest
        // compatibility profile, which Debian's GL2 build of OSG needs.
        context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, nullptr);
        if (context_ == EGL_NO_CONTEXT) throw ContextError(backend + ": " + eglErrorText("eglCreateContext"));
        if (!makeCurrent()) throw ContextError(backend + ": " + eglErrorText("eglMakeCurrent(EGL_NO_SURFACE)"));
        queryInfo(backend);
    }

    void destroy() {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
        eglTerminate(display_);
    }

    EGLDisplay display_;
    EGLContext context_ = EGL_NO_CONTEXT;
};

bool hasExtension(const char* list, const char* name) {
    if (!list) return false;
    const size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

// Returns a device display: the first hardware device, or Mesa's software
// device when `allowSoftware` and nothing else exists. EGL_NO_DISPLAY if none.
EGLDisplay deviceDisplay(bool allowSoftware) {
    auto queryDevices = eglProc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
    auto queryString = eglProc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
    auto platformDisplay = eglProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    if (!queryDevices || !queryString || !platformDisplay) return EGL_NO_DISPLAY;
    EGLint count = 0;
    if (!queryDevices(0, nullptr, &count) || count == 0) return EGL_NO_DISPLAY;
    std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
    queryDevices(count, devices.data(), &count);
    EGLDeviceEXT software = nullptr;
    for (EGLDeviceEXT device : devices) {
        if (hasExtension(queryString(device, EGL_EXTENSIONS), "EGL_MESA_device_software")) {
            if (!software) software = device;
            continue;
        }
        EGLDisplay d = platformDisplay(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
        EGLint major, minor;
        if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return d;
    }
    if (allowSoftware && software) return platformDisplay(EGL_PLATFORM_DEVICE_EXT, software, nullptr);
    return EGL_NO_DISPLAY;
}

EGLDisplay surfacelessDisplay() {
    auto platformDisplay = eglProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    if (!platformDisplay) return EGL_NO_DISPLAY;
    return platformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
}

}  // namespace

bool isOSMesaBuild() { return false; }

std::unique_ptr<HeadlessContext> createContext(Backend backend) {
    switch (backend) {
        case Backend::EglDevice: {
            EGLDisplay d = deviceDisplay(/*allowSoftware=*/true);
            if (d == EGL_NO_DISPLAY) throw ContextError("egl-device: no EGL device found");
            return std::make_unique<EglContext>(d, "egl-device");
        }
        case Backend::EglSurfaceless: {
            EGLDisplay d = surfacelessDisplay();
            if (d == EGL_NO_DISPLAY)
                throw ContextError("egl-surfaceless: EGL_MESA_platform_surfaceless is not available");
            return std::make_unique<EglContext>(d, "egl-surfaceless");
        }
        case Backend::Auto: {
            if (EGLDisplay d = deviceDisplay(/*allowSoftware=*/false); d != EGL_NO_DISPLAY) {
                try {
                    return std::make_unique<EglContext>(d, "egl-device");
                } catch (const ContextError& e) {
                    std::cerr << "sonarsimd: " << e.what() << "; trying egl-surfaceless\n";
                }
            }
            return createContext(Backend::EglSurfaceless);
        }
        case Backend::OSMesa:
            throw ContextError("--gl osmesa: this executable is built for EGL; run sonarsimd-osmesa instead");
    }
    throw ContextError("unknown GL backend");
}

}  // namespace sonarsim::gl
