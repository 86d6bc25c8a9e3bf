// Cerqueira et al.'s echo formula (Cerqueira et al. 2017; docs/cerqueira.md §2.2
// and §4), kept to compare with the paper. Not physical: a bin is the mean,
// not the sum, of its pixels, so a target's size does not change its
// brightness. MODEL.md, "The Cerqueira simulator's formula".
#pragma once

#include <cmath>

namespace sonarsim::acoustics {

// The shader's intensity: |cos ψ| · reflectance · e^{−2αr}, α in Np/m.
inline double cerqueiraIntensity(double reflectance, double cosIncidence, double range, double alphaNepersPerMetre) {
    return std::abs(cosIncidence) * reflectance * std::exp(-2.0 * alphaNepersPerMetre * range);
}

// The decode's sigmoid, 1 / (1 + e^{−18 (x − 2/3)}) (β = 18, x0 = 2/3).
inline double cerqueiraSigmoid(double x) { return 1.0 / (1.0 + std::exp(-18.0 * (x - 2.0 / 3.0))); }

}  // namespace sonarsim::acoustics
