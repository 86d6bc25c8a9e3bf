// Parameters of a forward-looking (multibeam imaging) sonar.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "acoustics/constants.hpp"
#include "geometry/pose.hpp"

namespace sonarsim::sonar {

class ConfigError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// Valid ranges of each field; validate() names the field that is out of them.
struct FlsLimits {
    static constexpr int kMaxBeams = 2048;
    static constexpr int kMaxBins = 16384;
    static constexpr double kMinFov = deg2rad(0.1);
    static constexpr double kMaxFov = deg2rad(360.0);
    static constexpr double kMaxAperture = deg2rad(120.0);
    static constexpr double kMaxRange = 1000.0;  // m; beyond any imaging sonar
    static constexpr int kMaxRenderSize = 8192;
};

struct RenderSize {
    int width = 0;
    int height = 0;
};

struct FlsConfig {
    double fovHorizontal = deg2rad(120.0);  // rad, total horizontal field
    double apertureVertical = deg2rad(20.0);  // rad, total true-elevation aperture
    int beams = 256;
    int bins = 500;
    double minRange = 0.5;   // m
    double maxRange = 50.0;  // m
    double soundSpeed = acoustics::kSoundSpeedSeawater;  // m/s
    std::optional<RenderSize> renderSize;  // per view; automatic when empty

    double beamWidth() const { return fovHorizontal / beams; }
    double binLength() const { return (maxRange - minRange) / bins; }
};

// Throws ConfigError("<field>: ...") for the first invalid field.
void validate(const FlsConfig& config);

}  // namespace sonarsim::sonar
