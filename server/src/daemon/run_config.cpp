#include "daemon/run_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

namespace sonarsim::daemon {

namespace fs = std::filesystem;
using sonar::ConfigError;

namespace {

Pose poseFromRpyDeg(double x, double y, double z, double r, double p, double yaw) {
    return Pose(x, y, z, deg2rad(r), deg2rad(p), deg2rad(yaw));
}

template <typename T>
T scalar(const YAML::Node& node, const std::string& key) {
    try {
        return node.as<T>();
    } catch (const YAML::Exception&) {
        throw ConfigError(key + ": expected a " + (std::is_integral_v<T> ? "whole number" : "number") +
                          ", got '" + YAML::Dump(node) + "'");
    }
}

std::string text(const YAML::Node& node, const std::string& key) {
    if (!node.IsScalar()) throw ConfigError(key + ": expected a string, got '" + YAML::Dump(node) + "'");
    return node.as<std::string>();
}

Pose yamlPose(const YAML::Node& node, const std::string& key) {
    if (!node.IsMap()) throw ConfigError(key + ": expected {xyz: [x, y, z], rpy_deg: [roll, pitch, yaw]}");
    double v[6] = {0, 0, 0, 0, 0, 0};
    for (const auto& [name, offset] : {std::pair<const char*, int>{"xyz", 0}, {"rpy_deg", 3}}) {
        const YAML::Node seq = node[name];
        if (!seq) continue;
        if (!seq.IsSequence() || seq.size() != 3)
            throw ConfigError(key + "." + name + ": expected a list of 3 numbers");
        for (int i = 0; i < 3; ++i) v[offset + i] = scalar<double>(seq[i], key + "." + name);
    }
    for (const auto& kv : node) {
        const auto k = kv.first.as<std::string>();
        if (k != "xyz" && k != "rpy_deg") throw ConfigError(key + "." + k + ": unknown key (expected xyz, rpy_deg)");
    }
    for (double x : v)
        if (!std::isfinite(x)) throw ConfigError(key + ": must be finite (got NaN or infinity)");
    return poseFromRpyDeg(v[0], v[1], v[2], v[3], v[4], v[5]);
}

void readSonar(const YAML::Node& node, RunConfig& c) {
    if (!node.IsMap()) throw ConfigError("sonar: expected a map");
    for (const auto& kv : node) {
        const auto key = kv.first.as<std::string>();
        const YAML::Node& v = kv.second;
        auto& s = c.sonar;
        if (key == "type") {
            if (text(v, "sonar.type") != "fls") throw ConfigError("sonar.type: only 'fls' is supported, got '" + text(v, "sonar.type") + "'");
        } else if (key == "mount") c.mountPose = yamlPose(v, "sonar.mount");
        else if (key == "fov_deg") s.fovHorizontal = deg2rad(scalar<double>(v, "sonar.fov_deg"));
        else if (key == "aperture_deg") s.apertureVertical = deg2rad(scalar<double>(v, "sonar.aperture_deg"));
        else if (key == "beams") s.beams = scalar<int>(v, "sonar.beams");
        else if (key == "bins") s.bins = scalar<int>(v, "sonar.bins");
        else if (key == "min_range") s.minRange = scalar<double>(v, "sonar.min_range");
        else if (key == "max_range") s.maxRange = scalar<double>(v, "sonar.max_range");
        else if (key == "sound_speed") s.soundSpeed = scalar<double>(v, "sonar.sound_speed");
        else if (key == "render_size") {
            if (!v.IsSequence() || v.size() != 2) throw ConfigError("sonar.render_size: expected [width, height]");
            s.renderSize = sonar::RenderSize{scalar<int>(v[0], "sonar.render_size"), scalar<int>(v[1], "sonar.render_size")};
        } else
            throw ConfigError("sonar." + key + ": unknown key");
    }
}

}  // namespace

void loadConfigFile(const fs::path& file, RunConfig& c) {
    YAML::Node root;
    try {
        root = YAML::LoadFile(file.string());
    } catch (const YAML::BadFile&) {
        throw ConfigError("config file not found: " + file.string());
    } catch (const YAML::Exception& e) {
        throw ConfigError(file.string() + ": invalid YAML: " + e.what());
    }
    if (!root.IsMap()) throw ConfigError(file.string() + ": expected a map at the top level");
    const fs::path base = fs::absolute(file).parent_path();
    try {
        for (const auto& kv : root) {
            const auto key = kv.first.as<std::string>();
            const YAML::Node& v = kv.second;
            if (key == "scene") c.scene = base / text(v, "scene");
            else if (key == "resource_path") {
                // One folder or a list of them.
                if (v.IsSequence())
                    for (const auto& p : v) c.resourcePaths.push_back(base / text(p, "resource_path"));
                else
                    c.resourcePaths.push_back(base / text(v, "resource_path"));
            } else if (key == "gl") {
                try {
                    c.backend = gl::parseBackend(text(v, "gl"));
                } catch (const std::invalid_argument& e) {
                    throw ConfigError(std::string("gl: ") + e.what());
                }
            } else if (key == "vehicle_pose") c.vehiclePose = yamlPose(v, "vehicle_pose");
            else if (key == "sonar") readSonar(v, c);
            else throw ConfigError(key + ": unknown key (expected scene, resource_path, gl, vehicle_pose, sonar)");
        }
    } catch (const ConfigError& e) {
        throw ConfigError(file.string() + ": " + e.what());
    } catch (const YAML::Exception& e) {
        throw ConfigError(file.string() + ": " + e.what());
    }
}

Pose parsePose(const std::string& text, const std::string& field) {
    std::stringstream ss(text);
    std::string item;
    std::vector<double> v;
    while (std::getline(ss, item, ',')) {
        try {
            size_t used = 0;
            v.push_back(std::stod(item, &used));
            if (used != item.size()) throw std::invalid_argument(item);
        } catch (const std::exception&) {
            throw ConfigError(field + ": '" + item + "' is not a number");
        }
    }
    if (v.size() != 6) throw ConfigError(field + ": expected X,Y,Z,ROLL,PITCH,YAW (6 numbers), got '" + text + "'");
    return poseFromRpyDeg(v[0], v[1], v[2], v[3], v[4], v[5]);
}

void validate(const RunConfig& c) {
    sonar::validate(c.sonar);
    if (!isFinite(c.vehiclePose)) throw ConfigError("vehicle_pose: must be finite (got NaN or infinity)");
    if (!isFinite(c.mountPose)) throw ConfigError("sonar.mount: must be finite (got NaN or infinity)");
    if (c.scene.empty()) throw ConfigError("scene: no scene file given");
    for (const auto& out : c.outputs) {
        const auto ext = out.extension();
        if (ext != ".npy" && ext != ".png")
            throw ConfigError("--out " + out.string() + ": the extension must be .npy or .png");
    }
}

}  // namespace sonarsim::daemon
