#include "sonar/msis/msis_config.hpp"

#include <cmath>

#include "sonar/msis/msis_kind.hpp"
#include "sonar/one_beam_fls.hpp"

namespace sonarsim::sonar {

void validate(const MsisConfig& c) { validate(msisSpec(c)); }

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
