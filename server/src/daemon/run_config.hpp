// What one run of the daemon does: the config file (YAML) merged with the
// command line, validated. Field names match between the two.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "gl/headless_context.hpp"
#include "sonar/fls_config.hpp"

namespace sonarsim::daemon {

struct RunConfig {
    std::filesystem::path scene;
    std::vector<std::filesystem::path> resourcePaths;
    std::filesystem::path shaderDir;
    gl::Backend backend = gl::Backend::Auto;
    Pose vehiclePose;  // vehicle body (FLU) in the world (ENU)
    Pose mountPose;    // sonar in the vehicle body frame
    sonar::FlsConfig sonar;
    std::vector<std::filesystem::path> outputs;  // .npy and/or .png
    bool once = false;

    Pose sonarPose() const { return vehiclePose * mountPose; }
};

// Reads a YAML config into `config`; relative paths in it are relative to
// the file. Throws sonar::ConfigError naming the file and the key. Values
// are range-checked by validate(), after the command line has had its say.
void loadConfigFile(const std::filesystem::path& file, RunConfig& config);

// "X,Y,Z,ROLL,PITCH,YAW" in metres and degrees (roll, pitch, yaw about the
// body's x, y, z; positive pitch in FLU points the nose down).
Pose parsePose(const std::string& text, const std::string& field);

// Throws sonar::ConfigError naming the field at fault.
void validate(const RunConfig& config);

}  // namespace sonarsim::daemon
