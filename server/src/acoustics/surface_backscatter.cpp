#include "acoustics/surface_backscatter.hpp"

#include <cmath>
#include <limits>

namespace sonarsim::acoustics {

ChapmanHarris::ChapmanHarris(double windSpeed, double frequency)
    : beta_(158.0 * std::pow(windSpeed / kMetresPerSecondPerKnot * std::cbrt(frequency), -0.58)),
      constant_(-42.4 * std::log10(beta_) + 2.6) {}

double ChapmanHarris::db(double grazing) const {
    const double degrees = grazing * 180.0 / 3.14159265358979323846;
    if (!(degrees > 0.0)) return -std::numeric_limits<double>::infinity();
    return 3.3 * beta_ * std::log10(degrees / 30.0) + constant_;
}

}  // namespace sonarsim::acoustics
