// Where a mechanical scanning sonar's head points at each ping, and when
// it pings. Pure and deterministic: no clocks, no state but the ping count.
//
// Angles: azimuth positive to starboard (clockwise seen from above), as
// headings are reported, wrapped into [-π, π).
//
// Motion:
// - Continuous: azimuth_k = sectorStart + k · step, wrapped; one step per
//   ping. When 2π / step is a whole number N (1.8° → 200, 0.9° → 400) the
//   head position is counted modulo N, so ping N is exactly sectorStart again.
// - Sector: the head sweeps sectorStart → sectorStop and back. Its
//   positions are p = 0, 1, …, n, n−1, …, 1, 0, 1, … with n =
//   floor((sectorStop − sectorStart) / step): each limit is pinged once per
//   turn-around, never twice in a row. When stop − start is not a whole
//   number of steps the last angle is the last whole step before stop.
//   A sector narrower than one step (n = 0) keeps the head still.
//
// Timing: the head is at sectorStart at startTime and pings at once
// (ping 0). After each ping it listens for the echo from max_range
// (2 · max_range / c), then the motor moves (motorStepTime per step), then
// it pings again; and pings are never closer than 1 / maxPingRate:
//   interval = max(2 R / c + motorStepTime · stepsMoved, 1 / maxPingRate).
// Every interval after ping 0 moves the same number of steps (1, or 0
// when n = 0), so time_k = startTime + k · interval, computed in closed form.
#pragma once

#include <cstdint>

#include "geometry/pose.hpp"
#include "sonar/msis/msis_config.hpp"

namespace sonarsim::sonar {

struct ScanPing {
    double azimuth = 0.0;     // rad, head angle in [-π, π), positive to starboard
    double time = 0.0;        // s, when the ping is sent
    std::uint64_t index = 0;  // 0, 1, 2, …
    int stepsMoved = 0;       // motor steps since the previous ping (0 for ping 0)
};

class ScanSchedule {
public:
    // Throws ConfigError (see validate(MsisConfig)) for an invalid config.
    explicit ScanSchedule(const MsisConfig& config, double startTime = 0.0);

    // The next ping: at(0), at(1), …
    ScanPing next() { return at(next_++); }
    // Ping `index` of the schedule, without moving it on.
    ScanPing at(std::uint64_t index) const;

    // Pings in one full scan: a full circle (continuous; ceil(2π / step)),
    // or one sweep from start to stop, both limits included (sector; n + 1).
    std::uint64_t pingsPerScan() const;
    // The time between two pings that are `stepsMoved` steps apart.
    double interval(int stepsMoved) const;

    const MsisConfig& config() const { return config_; }

private:
    MsisConfig config_;
    double startTime_;
    std::uint64_t next_ = 0;
    std::uint64_t stepsPerTurn_ = 0;  // continuous: N when 2π / step is whole, else 0
    std::uint64_t sectorSteps_ = 0;   // sector: n
};

// The time between two pings `stepsMoved` motor steps apart:
// max(2 R / c + motorStepTime · stepsMoved, 1 / maxPingRate).
double pingInterval(const MsisConfig& config, int stepsMoved);

// `azimuth` wrapped into [-π, π).
double wrapAzimuth(double azimuth);

// The sonar frame turned to head angle `azimuth` (positive to starboard)
// about its own z axis: sonarPose * Pose(0, 0, 0, 0, 0, −azimuth), with
// sonarPose = vehicle * mount (FLU, in the world).
Pose headPose(const Pose& sonarPose, double azimuth);

}  // namespace sonarsim::sonar
