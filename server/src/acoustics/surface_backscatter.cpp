#include "acoustics/surface_backscatter.hpp"

#include <cmath>
#include <limits>

namespace sonarsim::acoustics {

double chapmanHarrisDb(double grazing, double windSpeed, double frequency) {
    const double degrees = grazing * 180.0 / 3.14159265358979323846;
    if (!(degrees > 0.0)) return -std::numeric_limits<double>::infinity();
    const double knots = windSpeed / kMetresPerSecondPerKnot;
    const double beta = 158.0 * std::pow(knots * std::cbrt(frequency), -0.58);
    return 3.3 * beta * std::log10(degrees / 30.0) - 42.4 * std::log10(beta) + 2.6;
}

}  // namespace sonarsim::acoustics
