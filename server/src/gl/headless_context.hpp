// The headless GL context: the only room that knows EGL and OSMesa.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace sonarsim::gl {

// Which native context to create. EGL and OSMesa cannot share one process
// (OSMesa must win global symbol resolution over libGL), so the OSMesa
// backend lives in its own executable, `sonarsimd-osmesa`.
enum class Backend { Auto, EglDevice, EglSurfaceless, OSMesa };

Backend parseBackend(const std::string& name);  // throws std::invalid_argument
std::string backendName(Backend backend);

// What the context reports about itself; logged at start.
struct ContextInfo {
    std::string backend;  // the platform actually used, e.g. "egl-surfaceless"
    std::string vendor;
    std::string renderer;
    std::string version;
};

class ContextError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A current-able compatibility-profile desktop GL context with no window.
// It renders only into FBOs, so it has no (or a dummy) default framebuffer.
class HeadlessContext {
public:
    virtual ~HeadlessContext() = default;
    virtual bool makeCurrent() = 0;
    const ContextInfo& info() const { return info_; }

protected:
    // Reads GL_VENDOR/RENDERER/VERSION of the current context and refuses the
    // two silent failures: unresolved GL entry points (GL_VERSION null) and a
    // core profile, on which Debian's GL2 build of OSG draws nothing.
    void queryInfo(const std::string& backend);
    ContextInfo info_;
};

// Creates and makes current a context on `backend`. This build supports only
// its own family (EGL or OSMesa); asking for the other throws ContextError
// whose text says which executable to use.
std::unique_ptr<HeadlessContext> createContext(Backend backend);

// True when this executable was built for OSMesa.
bool isOSMesaBuild();

}  // namespace sonarsim::gl
