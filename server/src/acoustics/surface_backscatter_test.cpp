// Chapman–Harris against the formula worked by hand.
#include "acoustics/surface_backscatter.hpp"

#include <cmath>

#include <gtest/gtest.h>

using namespace sonarsim::acoustics;

TEST(ChapmanHarris, TenKnotsAtOneKilohertz) {
    // β = 158 (10 · 1000^(1/3))^(−0.58) = 158 · 10^(−1.16) = 10.93093.
    // At 30°: −42.4 log10 β + 2.6 = −41.439 dB; at 10°, 3.3 β log10(1/3) = −17.211 dB more.
    const double tenKnots = 10 * kMetresPerSecondPerKnot;
    const ChapmanHarris law(tenKnots, 1000);
    EXPECT_NEAR(law.db(30 * M_PI / 180), -41.439, 1e-3);
    EXPECT_NEAR(law.db(10 * M_PI / 180), -58.650, 1e-3);
    // More wind, a rougher surface: a stronger echo at low grazing.
    EXPECT_GT(ChapmanHarris(2 * tenKnots, 1000).db(10 * M_PI / 180), -58.650);
    EXPECT_EQ(law.db(0.0), -INFINITY);
    EXPECT_NEAR(kMetresPerSecondPerKnot, 0.514444, 1e-6);
}
