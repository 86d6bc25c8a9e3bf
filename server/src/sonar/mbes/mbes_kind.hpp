// The multibeam echo sounder kind: a fan across-track, pointing down, for bathymetry (mbes_config.hpp).
#pragma once

#include "sonar/sonar_kind.hpp"

namespace sonarsim::sonar {

const SonarKind& mbesKind();

}  // namespace sonarsim::sonar
