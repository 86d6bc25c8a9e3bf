// The mechanical scanning sonar kind: one beam on a turning head (msis_config.hpp).
#pragma once

#include "sonar/msis/msis_config.hpp"
#include "sonar/sonar_kind.hpp"

namespace sonarsim::sonar {

const SonarKind& msisKind();

// An MSIS spec keeps its beam in spec.fls and its scan in spec.options.
// `config`'s beam (beamConfig) into spec.fls, the rest into its options;
// spec becomes an MSIS.
void setMsis(SonarSpec& spec, const MsisConfig& config);
// An MSIS spec named "msis" for `config`, its output fields `base`'s.
SonarSpec msisSpec(const MsisConfig& config, const FlsConfig& base = {});
// The MsisConfig of an MSIS spec: its scan with its beam's fields (withBeam).
MsisConfig msisConfig(const SonarSpec& spec);

}  // namespace sonarsim::sonar
