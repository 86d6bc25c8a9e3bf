#include "sonar/sonar_spec.hpp"

#include "sonar/sonar_kind.hpp"

namespace sonarsim::sonar {

double SonarSpec::pingRate() const { return kind->pingRate(*this); }

}  // namespace sonarsim::sonar
