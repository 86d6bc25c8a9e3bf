// The echo sounder's bottom detector on synthetic beams whose answers are
// worked by hand from the rule in sonar/bottom_detector.hpp: leading edge at
// half the peak, linear between bin centres; confidence from the peak's
// height over the median and over any later echo.
#include "sonar/bottom_detector.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

using sonarsim::sonar::BottomEcho;
using sonarsim::sonar::detectBottom;

namespace {

// `n` 1 m bins from 0 m: centres 0.5, 1.5, ...; bin i spans [i, i + 1).
std::vector<float> metres(int n) {
    std::vector<float> r;
    for (int i = 0; i < n; ++i) r.push_back(i + 0.5f);
    return r;
}

std::vector<float> tenMetres() { return metres(10); }

BottomEcho found(const std::vector<float>& energy, const std::vector<float>& ranges = tenMetres()) {
    const auto echo = detectBottom(energy, ranges);
    EXPECT_TRUE(echo.has_value());
    return echo.value_or(BottomEcho{-1.0, -1.0, 99});
}

}  // namespace

TEST(BottomDetector, AStepOnABinEdgeIsThatEdge) {
    // Bins 4-6 full: the bottom starts at 4 m, the lower edge of bin 4.
    const auto echo = found({0, 0, 0, 0, 1, 1, 1, 0, 0, 0});
    EXPECT_NEAR(echo.range, 4.0, 1e-9);
    EXPECT_EQ(echo.bin, 4u);
    EXPECT_DOUBLE_EQ(echo.confidence, 1.0);  // median 0, no other echo
}

TEST(BottomDetector, AStepHalfwayIntoABinIsItsCentre) {
    // Bin 4 half full: the bottom starts at 4.5 m; the crossing of 0.5 is at bin 4's centre.
    EXPECT_NEAR(found({0, 0, 0, 0, 0.5f, 1, 1, 0, 0, 0}).range, 4.5, 1e-9);
}

TEST(BottomDetector, TheCrossingIsInterpolatedBetweenBinCentres) {
    // Bin 4 three-quarters full (bottom at 4.25 m): 3.5 + (0.5 − 0) / (0.75 − 0) = 3.5 + 2/3.
    const auto threeQuarters = found({0, 0, 0, 0, 0.75f, 1, 1, 0, 0, 0});
    EXPECT_NEAR(threeQuarters.range, 3.5 + 2.0 / 3.0, 1e-6);
    EXPECT_EQ(threeQuarters.bin, 4u);
    // A quarter full (bottom at 4.75 m): bin 5 is the first at 0.5; 4.5 + (0.5 − 0.25) / (1 − 0.25).
    const auto quarter = found({0, 0, 0, 0, 0.25f, 1, 1, 0, 0, 0});
    EXPECT_NEAR(quarter.range, 4.5 + 1.0 / 3.0, 1e-6);
    EXPECT_EQ(quarter.bin, 5u);
}

TEST(BottomDetector, RangesNeedNotStartAtZero) {
    // 0.1 m bins from 10 m: bin 3 is [10.3, 10.4); full, the bottom is at 10.3 m.
    std::vector<float> ranges;
    for (int i = 0; i < 8; ++i) ranges.push_back(10.05f + 0.1f * i);
    EXPECT_NEAR(found({0, 0, 0, 2, 2, 0, 0, 0}, ranges).range, 10.3, 1e-5);
}

TEST(BottomDetector, AnEchoInTheFirstBinStaysInIt) {
    // Bin 0 full: from 0 at −0.5 m to 1 at 0.5 m, 0.5 is crossed at 0 m, its lower edge.
    EXPECT_NEAR(found({1, 0, 0, 0, 0, 0, 0, 0, 0, 0}).range, 0.0, 1e-9);
    // Bin 0 at 0.6 of the peak: 0.5 is crossed at −0.5 + 0.5 / 0.6 m.
    EXPECT_NEAR(found({0.6f, 0.6f, 1, 0, 0, 0, 0, 0, 0, 0}).range, -0.5 + 0.5 / 0.6, 1e-6);
}

TEST(BottomDetector, NoEchoIsNoBottom) {
    EXPECT_FALSE(detectBottom(std::vector<float>(10, 0.0f), tenMetres()));
    EXPECT_FALSE(detectBottom({}, {}));
    // Energy everywhere alike stands 0 dB above the median: no bottom.
    EXPECT_FALSE(detectBottom(std::vector<float>(10, 0.3f), tenMetres()));
}

TEST(BottomDetector, TheNoiseFloorIsTheMedian) {
    // An echo over more than half the beam raises its own floor: here the median is
    // (0.2 + 0.6) / 2 = 0.4, 4 dB under the peak, and there is no bottom to be sure of.
    EXPECT_FALSE(detectBottom({0, 0, 0.2f, 0.6f, 1, 1, 1, 1, 0.1f, 0}, tenMetres()));
}

TEST(BottomDetector, ThePeakMustStandTenDecibelsAboveTheMedian) {
    // Background 0.2, echo 1: 10 log10(5) = 7.0 dB.
    EXPECT_FALSE(detectBottom({0.2f, 0.2f, 0.2f, 0.2f, 1, 1, 1, 0.2f, 0.2f, 0.2f}, tenMetres()));
    // Background 0.01: 20 dB, halfway from 10 to 30 dB, so confidence 0.5. The crossing
    // from 0.01 at 3.5 m to 1 at 4.5 m: 3.5 + 0.49 / 0.99.
    const auto echo = found({0.01f, 0.01f, 0.01f, 0.01f, 1, 1, 1, 0.01f, 0.01f, 0.01f});
    EXPECT_NEAR(echo.confidence, 0.5, 1e-6);
    EXPECT_NEAR(echo.range, 3.5 + 0.49 / 0.99, 1e-6);
}

TEST(BottomDetector, TheFirstOfTwoEchoesIsTheBottom) {
    // The bottom at bin 2 and its multiple, half as strong, at bin 6: confidence 1 − 0.5 / 1.
    const auto multiple = found({0, 0, 1, 0, 0, 0, 0.5f, 0, 0, 0});
    EXPECT_NEAR(multiple.range, 2.0, 1e-9);
    EXPECT_NEAR(multiple.confidence, 0.5, 1e-9);
    // Two echoes alike: which is the bottom is anyone's guess.
    const auto twins = found({0, 0, 1, 0, 0, 0, 1, 0, 0, 0});
    EXPECT_NEAR(twins.range, 2.0, 1e-9);
    EXPECT_DOUBLE_EQ(twins.confidence, 0.0);
    // A fish under half the bottom's echo does not hide the bottom behind it.
    const auto fish = found({0, 0, 0.3f, 0, 0, 0, 1, 1, 0, 0});
    EXPECT_NEAR(fish.range, 6.0, 1e-9);
    EXPECT_EQ(fish.bin, 6u);
    EXPECT_DOUBLE_EQ(fish.confidence, 1.0);
}

TEST(BottomDetector, ASaturatedEchoIsFoundByItsLeadingEdge) {
    // Clipped at 1 over bins 4-7, rising through 0.2 and 0.6: 2.5 + (0.5 − 0.2) / (0.6 − 0.2) = 3.25.
    // Twenty bins, so that the echo's seven are under half of them and the median is 0.
    std::vector<float> beam(20, 0.0f);
    const float echoBins[] = {0.2f, 0.6f, 1, 1, 1, 1, 0.1f};
    std::copy(std::begin(echoBins), std::end(echoBins), beam.begin() + 2);
    const auto echo = found(beam, metres(20));
    EXPECT_NEAR(echo.range, 3.25, 1e-6);
    EXPECT_EQ(echo.bin, 3u);
    EXPECT_DOUBLE_EQ(echo.confidence, 1.0);
    // A beam clipped everywhere holds no echo to find.
    EXPECT_FALSE(detectBottom(std::vector<float>(10, 1.0f), tenMetres()));
}

TEST(BottomDetector, NaNInfinityAndNegativeSamplesCarryNoEcho) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const auto echo = found({nan, -5, 0, 0, 1, 1, inf, 0, -inf, 0});
    EXPECT_NEAR(echo.range, 4.0, 1e-9);
    EXPECT_DOUBLE_EQ(echo.confidence, 1.0);
    EXPECT_FALSE(detectBottom({nan, nan, -1}, {0.5f, 1.5f, 2.5f}));
}

TEST(BottomDetector, EnergiesAndRangesMustPair) { EXPECT_THROW(detectBottom({1, 0}, {0.5f}), std::invalid_argument); }
