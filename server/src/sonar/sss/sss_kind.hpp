// The side-scan sonar kind: a port and a starboard fan beam (sss_config.hpp).
#pragma once

#include "sonar/sonar_kind.hpp"
#include "sonar/sss/sss_config.hpp"

namespace sonarsim::sonar {

const SonarKind& sssKind();

// An SSS spec keeps its channel's beam in spec.fls and its tilt in
// spec.options: as setMsis, msisSpec and msisConfig (msis/msis_kind.hpp).
void setSss(SonarSpec& spec, const SssConfig& config);
SonarSpec sssSpec(const SssConfig& config, const FlsConfig& base = {});
SssConfig sssConfig(const SonarSpec& spec);

}  // namespace sonarsim::sonar
