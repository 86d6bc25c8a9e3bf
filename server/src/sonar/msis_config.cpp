#include "sonar/msis_config.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace sonarsim::sonar {

namespace {
[[noreturn]] void fail(const std::string& field, const std::string& what, double got) {
    std::ostringstream os;
    os << std::setprecision(10) << field << ": " << what << ", got " << got;
    throw ConfigError(os.str());
}
}  // namespace

MsisConfig ping360Config() {
    MsisConfig c;
    c.beamWidth = deg2rad(2.0);
    c.apertureVertical = deg2rad(25.0);
    c.bins = 1200;
    c.minRange = 0.0;
    c.maxRange = 50.0;
    c.frequency = 750e3;
    c.step = deg2rad(0.9);  // 1 gradian
    c.sectorStart = deg2rad(-180.0);
    c.sectorStop = deg2rad(180.0);
    c.mode = ScanMode::Continuous;
    c.motorStepTime = 2.4 / 400.0;  // 6 ms per gradian
    return c;
}

void validate(const MsisConfig& c) {
    if (!(c.beamWidth >= MsisLimits::kMinBeamWidth && c.beamWidth <= MsisLimits::kMaxBeamWidth))
        fail("beam_width_deg", "must be within [0.1, 90] degrees", rad2deg(c.beamWidth));
    if (!(c.apertureVertical > 0.0 && c.apertureVertical <= MsisLimits::kMaxAperture))
        fail("aperture_deg", "must be within (0, 120] degrees", rad2deg(c.apertureVertical));
    if (c.bins < 1 || c.bins > MsisLimits::kMaxBins)
        fail("bins", "must be within [1, " + std::to_string(MsisLimits::kMaxBins) + "]", c.bins);
    if (!(c.minRange >= 0.0 && std::isfinite(c.minRange)))
        fail("min_range", "must be a finite range >= 0 m", c.minRange);
    if (!(c.maxRange > c.minRange && c.maxRange <= FlsLimits::kMaxRange))
        fail("max_range", "must be greater than min_range and at most 1000 m", c.maxRange);
    if (!(c.soundSpeed >= acoustics::kMinSoundSpeed && c.soundSpeed <= acoustics::kMaxSoundSpeed))
        fail("sound_speed", "must be within [1300, 1800] m/s", c.soundSpeed);
    if (!(c.frequency >= FlsLimits::kMinFrequency && c.frequency <= FlsLimits::kMaxFrequency))
        fail("frequency", "must be within [1e3, 1e7] Hz", c.frequency);
    if (!(c.step > 0.0 && c.step <= MsisLimits::kMaxStep))
        fail("step_deg", "must be within (0, 90] degrees", rad2deg(c.step));
    if (!(c.sectorStart >= -kPi && c.sectorStart <= kPi))
        fail("sector_start_deg", "must be within [-180, 180] degrees", rad2deg(c.sectorStart));
    if (!(c.sectorStop > c.sectorStart && c.sectorStop <= c.sectorStart + 2.0 * kPi))
        fail("sector_stop_deg", "must be within (sector_start_deg, sector_start_deg + 360] degrees",
             rad2deg(c.sectorStop));
    if (!(c.motorStepTime >= 0.0 && c.motorStepTime <= MsisLimits::kMaxMotorStepTime))
        fail("motor_step_time", "must be within [0, 10] s", c.motorStepTime);
    if (!(c.maxPingRate >= FlsLimits::kMinPingRate && c.maxPingRate <= FlsLimits::kMaxPingRate))
        fail("max_ping_rate", "must be within [0.001, 1000] Hz", c.maxPingRate);
}

FlsConfig beamConfig(const MsisConfig& c) {
    FlsConfig f;
    f.fovHorizontal = c.beamWidth;
    f.beams = 1;
    f.apertureVertical = c.apertureVertical;
    f.bins = c.bins;
    f.minRange = c.minRange;
    f.maxRange = c.maxRange;
    f.soundSpeed = c.soundSpeed;
    f.frequency = c.frequency;
    f.maxPingRate = c.maxPingRate;
    return f;
}

ScanMode parseScanMode(const std::string& text, const std::string& field) {
    if (text == "continuous") return ScanMode::Continuous;
    if (text == "sector") return ScanMode::Sector;
    throw ConfigError(field + ": expected continuous or sector, got '" + text + "'");
}

}  // namespace sonarsim::sonar
