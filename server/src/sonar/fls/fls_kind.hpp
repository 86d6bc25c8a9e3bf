// The forward-looking sonar kind: a fan of beams, rendered at the sonar pose (fls_model.hpp).
#pragma once

#include "sonar/sonar_kind.hpp"

namespace sonarsim::sonar {

const SonarKind& flsKind();

}  // namespace sonarsim::sonar
