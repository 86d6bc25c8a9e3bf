#include "sonar/msis/scan_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace sonarsim::sonar {

namespace {
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kEps = 1e-9;  // relative slack for "a whole number of steps"
}  // namespace

double wrapAzimuth(double azimuth) {
    double a = std::fmod(azimuth + kPi, kTwoPi);
    if (a < 0) a += kTwoPi;
    a -= kPi;
    return a >= kPi ? -kPi : a;
}

Pose headPose(const Pose& sonarPose, double azimuth) { return sonarPose * Pose(0, 0, 0, 0, 0, -azimuth); }

ScanSchedule::ScanSchedule(const MsisConfig& config, double startTime) : config_(config), startTime_(startTime) {
    validate(config_);
    const double perTurn = kTwoPi / config_.step;
    const double whole = std::round(perTurn);
    if (std::abs(perTurn - whole) <= kEps * perTurn) stepsPerTurn_ = static_cast<std::uint64_t>(whole);
    sectorSteps_ =
        static_cast<std::uint64_t>(std::floor((config_.sectorStop - config_.sectorStart) / config_.step + kEps));
}

std::uint64_t ScanSchedule::pingsPerScan() const {
    if (config_.mode == ScanMode::Sector) return sectorSteps_ + 1;
    return stepsPerTurn_ ? stepsPerTurn_ : static_cast<std::uint64_t>(std::ceil(kTwoPi / config_.step));
}

double pingInterval(const MsisConfig& c, int stepsMoved) {
    return std::max(c.echoTime() + c.motorStepTime * stepsMoved, 1.0 / c.maxPingRate);
}

double ScanSchedule::interval(int stepsMoved) const { return pingInterval(config_, stepsMoved); }

ScanPing ScanSchedule::at(std::uint64_t index) const {
    ScanPing p;
    p.index = index;
    double offset = 0.0;  // rad from sectorStart
    int steps = 1;
    if (config_.mode == ScanMode::Continuous) {
        if (stepsPerTurn_)
            offset = static_cast<double>(index % stepsPerTurn_) * config_.step;
        else
            offset = std::fmod(static_cast<double>(index) * config_.step, kTwoPi);
    } else if (sectorSteps_ == 0) {
        steps = 0;
    } else {
        const std::uint64_t q = index % (2 * sectorSteps_);
        const std::uint64_t position = q <= sectorSteps_ ? q : 2 * sectorSteps_ - q;
        offset = static_cast<double>(position) * config_.step;
    }
    p.azimuth = wrapAzimuth(config_.sectorStart + offset);
    p.stepsMoved = index == 0 ? 0 : steps;
    p.time = startTime_ + static_cast<double>(index) * interval(steps);
    return p;
}

}  // namespace sonarsim::sonar
