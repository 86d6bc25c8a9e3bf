#include "sonar/msis/msis_config.hpp"

#include <cmath>

#include "sonar/one_beam_fls.hpp"

namespace sonarsim::sonar {

void validate(const MsisConfig& c) {
    if (!(c.beamWidth >= MsisLimits::kMinBeamWidth && c.beamWidth <= MsisLimits::kMaxBeamWidth))
        failField("beam_width_deg", "must be within [0.1, 90] degrees", rad2deg(c.beamWidth));
    // Aperture, bins, ranges, sound speed, frequency and ping rate: as an FLS's.
    validate(beamConfig(c));
    if (!(c.step > 0.0 && c.step <= MsisLimits::kMaxStep))
        failField("step_deg", "must be within (0, 90] degrees", rad2deg(c.step));
    if (!(c.sectorStart >= -kPi && c.sectorStart <= kPi))
        failField("sector_start_deg", "must be within [-180, 180] degrees", rad2deg(c.sectorStart));
    if (!(c.sectorStop > c.sectorStart && c.sectorStop <= c.sectorStart + 2.0 * kPi))
        failField("sector_stop_deg", "must be within (sector_start_deg, sector_start_deg + 360] degrees",
                  rad2deg(c.sectorStop));
    if (!(c.motorStepTime >= 0.0 && c.motorStepTime <= MsisLimits::kMaxMotorStepTime))
        failField("motor_step_time", "must be within [0, 10] s", c.motorStepTime);
}

FlsConfig beamConfig(const MsisConfig& c, FlsConfig f) {
    return oneBeamFls(c, &MsisConfig::beamWidth, &MsisConfig::apertureVertical, f);
}

MsisConfig withBeam(MsisConfig c, const FlsConfig& f) {
    return withOneBeamFls(c, &MsisConfig::beamWidth, &MsisConfig::apertureVertical, f);
}

ScanMode parseScanMode(const std::string& text, const std::string& field) {
    if (text == "continuous") return ScanMode::Continuous;
    if (text == "sector") return ScanMode::Sector;
    throw ConfigError(field + ": expected continuous or sector, got '" + text + "'");
}

}  // namespace sonarsim::sonar
