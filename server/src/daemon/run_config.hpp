// What one run of the daemon does: the config file (YAML) merged with the
// command line, validated. Field names match between the two.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "acoustics/material.hpp"
#include "daemon/head_kind.hpp"
#include "gl/headless_context.hpp"
#include "sonar/sonar_spec.hpp"

namespace sonarsim::daemon {

// The port the daemon listens on when nothing says otherwise.
inline constexpr const char* kDefaultListen = "tcp://127.0.0.1:4750";

using sonar::SonarSpec;

struct RunConfig {
    std::filesystem::path scene;
    std::vector<std::filesystem::path> resourcePaths;
    std::filesystem::path shaderDir;
    gl::Backend backend = gl::Backend::Auto;
    Pose vehiclePose;  // vehicle body (FLU) in the world (ENU)
    std::vector<SonarSpec> sonars{SonarSpec{}};
    std::vector<HeadSpec> heads;
    // The materials visuals may name: the built-ins, as the config's `materials:` changes or adds them.
    std::vector<acoustics::Material> materials = acoustics::builtinMaterials();
    // tcp://HOST:PORT, serial:///dev/ttyX?baud=N, pty:///path/to/link
    std::vector<std::string> listen{kDefaultListen};
    bool allowRemote = false;  // listening beyond the loopback must be asked for
    int clientQueue = 4;       // stream frames queued per client before the oldest is dropped
    // A shared secret a client must send in Hello before control messages
    // (protocol/README.md, Access); read from token_file so it is not on a
    // command line. Empty: no token, every client may control.
    std::filesystem::path tokenFile;
    std::string token;
    std::vector<std::filesystem::path> outputs;  // .npy and/or .png
    bool once = false;
    // --export-scene: write the scene's triangles there (output/scene_export.hpp) and exit.
    std::optional<std::filesystem::path> exportScene;

    Pose sonarPose(std::size_t i = 0) const { return vehiclePose * sonars.at(i).mount; }
};

// Reads a YAML config into `config`; relative paths in it are relative to
// the file. Throws sonar::ConfigError naming the file and the key. Values
// are range-checked by validate(), after the command line has had its say.
void loadConfigFile(const std::filesystem::path& file, RunConfig& config);

// "X,Y,Z,ROLL,PITCH,YAW" in metres and degrees (roll, pitch, yaw about the
// body's x, y, z; positive pitch in FLU points the nose down).
Pose parsePose(const std::string& text, const std::string& field);

// The token in `file`, less a trailing newline; throws sonar::ConfigError,
// prefixed with `field`, if it cannot be read, is empty or over 4096 bytes.
std::string readTokenFile(const std::filesystem::path& file, const std::string& field);

// Throws sonar::ConfigError naming the field at fault, as the YAML key
// path: "sonars[0].bins: ...".
void validate(const RunConfig& config);

}  // namespace sonarsim::daemon
