// One sonar of the vehicle: its name, where it is mounted, its parameters.
#pragma once

#include <optional>
#include <string>

#include "geometry/pose.hpp"
#include "sonar/fls_config.hpp"
#include "sonar/msis/msis_config.hpp"
#include "sonar/sss/sss_config.hpp"

namespace sonarsim::sonar {

struct SonarSpec {
    std::string name = "fls";
    Pose mount;  // sonar (FLU) in the vehicle body (FLU); an MSIS: its head at angle 0; an SSS: x forward
    // A forward-looking sonar's parameters. For an MSIS: its one beam,
    // beamConfig(*msis, fls), which carries the output fields (gain, seed,
    // dtype, dB window) that MsisConfig does not have. For an SSS: the beam
    // of each of its two channels, channelConfig(*sss, fls), likewise.
    FlsConfig fls;
    std::optional<MsisConfig> msis;  // set for a mechanical scanning sonar
    std::optional<SssConfig> sss;    // set for a side-scan sonar

    bool isMsis() const { return msis.has_value(); }
    // The fastest it pings: an FLS (and an SSS, both channels at once) once
    // per round trip (capped); an MSIS once per round trip plus one motor
    // step (capped), as ScanSchedule times it.
    double pingRate() const;
};

}  // namespace sonarsim::sonar
