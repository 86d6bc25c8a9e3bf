// Where the daemon finds its shaders and built-in scenes.
#pragma once

#include <filesystem>

namespace sonarsim::daemon {

// $SONARSIM_SHADER_DIR, else <prefix>/share/sonarsim/shaders beside the
// executable, else the source tree's shaders/.
std::filesystem::path defaultShaderDir();

// $SONARSIM_SCENE_DIR, else <prefix>/share/sonarsim/scenes, else scenes/.
std::filesystem::path defaultSceneDir();

// The built-in demo: the paper's FLS experiment.
inline std::filesystem::path demoConfigPath() { return defaultSceneDir() / "demo_fls" / "sonar.yaml"; }

}  // namespace sonarsim::daemon
