#include "acoustics/speckle.hpp"

#include <cmath>

namespace sonarsim::acoustics {

namespace {
constexpr double kTwoPi = 6.283185307179586;
}  // namespace

double normalOf(std::uint64_t key) {
    const double u1 = uniformOf(key), u2 = uniformOf(key ^ 0xD1B54A32D192ED03ull);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

Scatterer scatterer(std::uint64_t seed, std::int64_t ix, std::int64_t iy, std::int64_t iz) {
    const ScattererDraw s = drawScatterer(seed, ix, iy, iz);
    return {std::sqrt(s.power), kTwoPi * s.turns};
}

}  // namespace sonarsim::acoustics
