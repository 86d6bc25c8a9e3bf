#include "sonar/sonar_spec.hpp"

#include "sonar/msis/scan_schedule.hpp"

namespace sonarsim::sonar {

double SonarSpec::pingRate() const { return msis ? 1.0 / pingInterval(*msis, 1) : fls.pingRate(); }

}  // namespace sonarsim::sonar
