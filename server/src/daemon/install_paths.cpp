#include "daemon/install_paths.hpp"

#include <cstdlib>
#include <system_error>

namespace sonarsim::daemon {

namespace fs = std::filesystem;

namespace {
fs::path locate(const char* envVar, const char* installed, const char* sourceTree) {
    if (const char* env = std::getenv(envVar)) return env;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const fs::path p = exe.parent_path().parent_path() / "share" / "sonarsim" / installed;
        if (fs::is_directory(p)) return p;
    }
    return sourceTree;
}
}  // namespace

fs::path defaultShaderDir() { return locate("SONARSIM_SHADER_DIR", "shaders", SONARSIM_SOURCE_DIR "/shaders"); }

fs::path defaultSceneDir() { return locate("SONARSIM_SCENE_DIR", "scenes", SONARSIM_SOURCE_DIR "/scenes"); }

}  // namespace sonarsim::daemon
