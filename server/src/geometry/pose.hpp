// Poses and the frame conventions shared by every room.
//
// World: ENU (x east, y north, z up), as in SDF. Bodies and the sonar: FLU
// (x forward, y left, z up). Azimuth is the sonar's bearing, positive to
// starboard (clockwise seen from above), as sonar heads report it:
// azimuth = atan2(-y, x) in the sonar frame. Elevation is the true angle
// above the sonar's horizontal plane: atan2(z, hypot(x, y)).
#pragma once

#include <cmath>

#include <ignition/math/Pose3.hh>

namespace sonarsim {

using Pose = ignition::math::Pose3d;
using Vec3 = ignition::math::Vector3d;
using Quat = ignition::math::Quaterniond;

constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad2deg(double rad) { return rad * 180.0 / kPi; }

inline bool isFinite(const Pose& p) {
    return std::isfinite(p.Pos().X()) && std::isfinite(p.Pos().Y()) && std::isfinite(p.Pos().Z()) &&
           std::isfinite(p.Rot().W()) && std::isfinite(p.Rot().X()) && std::isfinite(p.Rot().Y()) &&
           std::isfinite(p.Rot().Z());
}

}  // namespace sonarsim
