// Chapman–Harris against the formula worked by hand.
#include "acoustics/surface_backscatter.hpp"

#include <cmath>

#include <gtest/gtest.h>

using namespace sonarsim::acoustics;

TEST(ChapmanHarris, TenKnotsAtOneKilohertz) {
    // β = 158 (10 · 1000^(1/3))^(−0.58) = 158 · 10^(−1.16) = 10.93093.
    // At 30°: −42.4 log10 β + 2.6 = −41.439 dB; at 10°, 3.3 β log10(1/3) = −17.211 dB more.
    const double tenKnots = 10 * kMetresPerSecondPerKnot;
    EXPECT_NEAR(chapmanHarrisDb(30 * M_PI / 180, tenKnots, 1000), -41.439, 1e-3);
    EXPECT_NEAR(chapmanHarrisDb(10 * M_PI / 180, tenKnots, 1000), -58.650, 1e-3);
    // More wind, a rougher surface: a stronger echo at low grazing.
    EXPECT_GT(chapmanHarrisDb(10 * M_PI / 180, 2 * tenKnots, 1000), -58.650);
    EXPECT_EQ(chapmanHarrisDb(0.0, tenKnots, 1000), -INFINITY);
    EXPECT_NEAR(kMetresPerSecondPerKnot, 0.514444, 1e-6);
}
