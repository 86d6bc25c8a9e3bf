// One sonar of the vehicle: its name, where it is mounted, its parameters.
#pragma once

#include <string>

#include "geometry/pose.hpp"
#include "sonar/fls_config.hpp"

namespace sonarsim::sonar {

struct SonarSpec {
    std::string name = "fls";
    Pose mount;  // sonar (FLU) in the vehicle body (FLU)
    FlsConfig fls;
};

}  // namespace sonarsim::sonar
