// Helpers shared by the C++ tests: temporary files, the errors a config or
// a scene gives, and SDF text. Nothing here renders: unit tests include only
// this; tests/integration/cpp/render_support.hpp adds the renderer.
#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "daemon/install_paths.hpp"
#include "daemon/run_config.hpp"
#include "scene/scene_error.hpp"
#include "scene/sdf_world.hpp"
#include "sonar/fls_config.hpp"
#include "sonar/sonar_frame.hpp"

namespace sonarsim::test {

class TempDir {
public:
    TempDir() {
        std::random_device rd;
        path_ = std::filesystem::temp_directory_path() / ("sonarsim-test-" + std::to_string(rd()));
        std::filesystem::create_directories(path_);
    }
    ~TempDir() { std::filesystem::remove_all(path_); }
    const std::filesystem::path& path() const { return path_; }

    std::filesystem::path write(const std::string& name, const std::string& text) const {
        const auto p = path_ / name;
        std::filesystem::create_directories(p.parent_path());
        std::ofstream(p) << text;
        return p;
    }

private:
    std::filesystem::path path_;
};

// What validate(config) throws for a FlsConfig, MsisConfig or SssConfig
// (found by argument lookup in sonar::), or "" if it is valid.
template <typename Config>
std::string validationError(const Config& c) {
    try {
        validate(c);
    } catch (const sonar::ConfigError& e) {
        return e.what();
    }
    return "";
}

// The Config of a lambda whose call operator is `void (Config&) const`.
template <typename Member>
struct ParameterOf;
template <typename Lambda, typename Config>
struct ParameterOf<void (Lambda::*)(Config&) const> {
    using type = Config;
};

// The validation error of a default config that `change`, a lambda
// [](SomeConfig& c) { ... }, changes; the config's type is the lambda's parameter's.
template <typename Change>
std::string errorWith(Change change) {
    typename ParameterOf<decltype(&Change::operator())>::type c;
    change(c);
    return validationError(c);
}

// The config a YAML file holding `text` gives (not validated).
inline daemon::RunConfig loadYaml(const std::string& text) {
    TempDir dir;
    daemon::RunConfig c;
    daemon::loadConfigFile(dir.write("c.yaml", text), c);
    return c;
}

// The error for a config file holding `text`, with the file's path replaced by FILE.
inline std::string yamlError(const std::string& text) {
    TempDir dir;
    const auto file = dir.write("c.yaml", text);
    daemon::RunConfig c;
    try {
        daemon::loadConfigFile(file, c);
        daemon::validate(c);
    } catch (const sonar::ConfigError& e) {
        std::string msg = e.what();
        if (msg.rfind(file.string(), 0) == 0) msg = "FILE" + msg.substr(file.string().size());
        return msg;
    }
    return "";
}

// What loadSdfWorld throws for `file`, or "" if it loads.
inline std::string sceneError(const std::filesystem::path& file,
                              const scene::ResourceResolver& resolver = scene::ResourceResolver()) {
    try {
        scene::loadSdfWorld(file, resolver);
    } catch (const scene::SceneError& e) {
        return e.what();
    }
    return "";
}

inline std::filesystem::path dataDir() {
    const char* env = std::getenv("SONARSIM_TEST_DATA");
    return env ? env : SONARSIM_SOURCE_DIR "/tests/data";
}

// An SDF 1.9 world with the sonarsim namespace declared, around `models`.
inline std::string world(const std::string& models) {
    return "<?xml version=\"1.0\"?>\n<sdf version=\"1.9\" xmlns:sonarsim=\"urn:sonarsim:sdf\">"
           "<world name=\"w\">" +
           models + "</world></sdf>\n";
}

// A static model with one visual.
inline std::string model(const std::string& name, const std::string& pose, const std::string& geometry,
                         double reflectivity = 1.0) {
    return "<model name=\"" + name + "\"><static>true</static><pose>" + pose +
           "</pose><link name=\"link\"><visual name=\"visual\"><geometry>" + geometry +
           "</geometry><sonarsim:reflectivity>" + std::to_string(reflectivity) +
           "</sonarsim:reflectivity></visual></link></model>";
}

// An FLS whose field is `fieldDeg` square, with `beams` beams and `bins`
// bins over [minRange, maxRange]; the rest as FlsConfig's defaults.
inline sonar::FlsConfig squareFls(double fieldDeg, int beams, int bins, double minRange, double maxRange) {
    sonar::FlsConfig c;
    c.fovHorizontal = c.apertureVertical = deg2rad(fieldDeg);
    c.beams = beams;
    c.bins = bins;
    c.minRange = minRange;
    c.maxRange = maxRange;
    return c;
}

// The first bin of `beam` whose value exceeds `floor`, or -1.
inline int firstBinAbove(const sonar::SonarFrame& f, std::size_t beam, float floor) {
    for (std::size_t k = 0; k < f.bins(); ++k)
        if (f.data[beam * f.bins() + k] > floor) return static_cast<int>(k);
    return -1;
}

}  // namespace sonarsim::test
