// The closed form of a linear sound-speed gradient c(z) = c_top + g·z (z
// the depth), whose rays are arcs of circles centred where c would be 0
// (server/src/acoustics/MODEL.md, "Refraction"). Circle geometry and the
// angle form of the travel time, t = (atanh sin β_S − atanh sin β_P) / g
// (β the grazing angle, positive down), independent of the layer formulas
// the tracer steps with. For the refraction tests and the benchmark.
#pragma once

#include <cmath>
#include <optional>

#include "acoustics/sound_speed_profile.hpp"

namespace sonarsim::test {

struct LinearGradient {
    double top;  // m/s at the surface
    double g;    // s⁻¹, positive: speed rising with depth

    double speed(double depth) const { return top + g * depth; }
    // Linear to `bottom` metres deep, constant below.
    acoustics::SoundSpeedProfile profile(double bottom) const {
        return acoustics::SoundSpeedProfile::fromPoints({{0.0, top}, {bottom, speed(bottom)}});
    }

    // One-way time from depth zs, launched at grazing angle beta (down), to
    // depth zb below; nothing if the ray turns before it.
    std::optional<double> timeToDepth(double zs, double beta, double zb) const {
        const double cosB = std::cos(beta) * speed(zb) / speed(zs);  // Snell: cos β / c is kept
        if (cosB >= 1.0) return std::nullopt;
        return (std::atanh(std::sin(beta)) - std::atanh(std::sin(std::acos(cosB)))) / g;
    }

    // The circle through the sonar S = (0, zs) and a point P = (x, z):
    // launch grazing angle (down) and one-way time.
    struct Arc {
        double launch, time;
    };
    Arc through(double zs, double x, double z) const {
        const double z0 = -top / g;  // where c would be 0
        const double xc = (x * x + (z - z0) * (z - z0) - (zs - z0) * (zs - z0)) / (2 * x);
        const double sg = g > 0 ? 1.0 : -1.0;
        const double betaS = std::atan2(sg * xc, std::abs(zs - z0));
        const double betaP = std::atan2(sg * (xc - x), std::abs(z - z0));
        return {betaS, (std::atanh(std::sin(betaS)) - std::atanh(std::sin(betaP))) / g};
    }
};

// Grazing angle (down) in the world of the sonar-frame direction (azimuth,
// elevation) of a sonar pitched down by `pitch`, level in roll.
inline double worldGrazing(double pitch, double azimuth, double elevation) {
    return std::asin(std::sin(pitch) * std::cos(elevation) * std::cos(azimuth) - std::cos(pitch) * std::sin(elevation));
}

}  // namespace sonarsim::test
