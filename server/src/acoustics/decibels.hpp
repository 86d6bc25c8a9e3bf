// Decibels of energy (power) quantities: 10 log10.
#pragma once

#include <cmath>

namespace sonarsim::acoustics {

inline double dbToPowerRatio(double db) { return std::pow(10.0, db / 10.0); }
inline double powerRatioToDb(double ratio) { return 10.0 * std::log10(ratio); }

}  // namespace sonarsim::acoustics
