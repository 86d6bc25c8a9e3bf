// Energy-consistent range binning.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>

#include "sonar/range_binner.hpp"

using namespace sonarsim;
using sonar::RangeWindow;

namespace {
double sum(const std::vector<float>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

render::GBuffer onePixel(float range, float cosInc, float mu, float dRangeDRow) {
    render::GBuffer g;
    g.width = g.height = 1;
    g.rgba = {range, cosInc, mu, 1.0f};
    g.rangeGradient = {0.0f, dRangeDRow};
    return g;
}

// The whole pixel, in one beam.
sonar::PixelTap wholePixel(uint32_t beam, float solidAngle) { return {0, beam, solidAngle, 0, 1, 0, 1}; }
}  // namespace

TEST(RangeBinner, APointReturnLandsInTheBinContainingItsRange) {
    const RangeWindow w{0.0, 50.0, 500};
    std::vector<float> bins(500, 0.0f);
    sonar::spreadOverBins(20.05, 20.05, 1.0, w, bins.data());
    EXPECT_FLOAT_EQ(bins[200], 1.0f);
    EXPECT_DOUBLE_EQ(sum(bins), 1.0);
}

TEST(RangeBinner, SpreadEnergyIsSplitByOverlapAndConserved) {
    const RangeWindow w{1.0, 11.0, 10};  // 1 m bins
    std::vector<float> bins(10, 0.0f);
    sonar::spreadOverBins(2.5, 5.0, 1.0, w, bins.data());  // 0.5 m in bin 1, 1 m in 2 and 3
    EXPECT_FLOAT_EQ(bins[1], 0.2f);
    EXPECT_FLOAT_EQ(bins[2], 0.4f);
    EXPECT_FLOAT_EQ(bins[3], 0.4f);
    EXPECT_NEAR(sum(bins), 1.0, 1e-6);
}

TEST(RangeBinner, EnergyOutsideTheWindowIsDropped) {
    const RangeWindow w{10.0, 20.0, 10};
    std::vector<float> bins(10, 0.0f);
    sonar::spreadOverBins(9.0, 11.0, 1.0, w, bins.data());   // half below min_range
    sonar::spreadOverBins(19.5, 20.5, 1.0, w, bins.data());  // half above max_range
    sonar::spreadOverBins(25.0, 26.0, 1.0, w, bins.data());
    EXPECT_FLOAT_EQ(bins[0], 0.5f);
    EXPECT_FLOAT_EQ(bins[9], 0.5f);
    EXPECT_NEAR(sum(bins), 1.0, 1e-6);
}

TEST(RangeBinner, OneBinAndManyBinsHaveNoHoles) {
    for (int n : {1, 8192, 16384}) {
        const RangeWindow w{0.5, 50.0, n};
        std::vector<float> bins(static_cast<size_t>(n), 0.0f);
        sonar::spreadOverBins(0.5, 50.0, 1.0, w, bins.data());
        for (int k = 0; k < n; ++k) ASSERT_NEAR(bins[static_cast<size_t>(k)], 1.0 / n, 1e-6 / n) << n << " " << k;
    }
}

TEST(RangeBinner, PixelEnergyIsReflectivityTimesCosineTimesSolidAngle) {
    const auto g = onePixel(20.05f, 0.5f, 0.8f, 0.0f);
    const std::vector<sonar::PixelTap> taps{wholePixel(1, 0.01f)};
    std::vector<float> data(2 * 500, 0.0f);
    const auto stats = sonar::accumulate(g, taps, {0.0, 50.0, 500}, data);
    EXPECT_EQ(stats.hits, 1u);
    EXPECT_NEAR(data[500 + 200], 0.8 * 0.5 * 0.01, 1e-9);
    EXPECT_NEAR(sum(data), 0.8 * 0.5 * 0.01, 1e-9);
}

TEST(RangeBinner, NonFiniteGBufferValuesAreRejectedNotBinned) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<float> data(500, 0.0f);
    for (const auto& g : {onePixel(nan, 1, 1, 0), onePixel(10, nan, 1, 0), onePixel(10, 1, nan, 0),
                          onePixel(10, 1, 1, nan), onePixel(10, 1, 1, inf)}) {
        const auto stats = sonar::accumulate(g, {wholePixel(0, 0.01f)}, {0.0, 50.0, 500}, data);
        EXPECT_EQ(stats.rejected, 1u);
    }
    EXPECT_EQ(sum(data), 0.0);
}

TEST(RangeBinner, AHugeRangeGradientAtGrazingIncidenceIsBounded) {
    std::vector<float> data(500, 0.0f);
    const auto stats = sonar::accumulate(onePixel(10, 1, 1, 1e30f), {wholePixel(0, 0.01f)}, {0.0, 50.0, 500}, data);
    EXPECT_EQ(stats.rejected, 0u);
    EXPECT_NEAR(sum(data), 0.01, 1e-6);
    // Spread over at most half the range, 7.5–12.5 m: bins 75–124.
    EXPECT_EQ(data[74], 0.0f);
    EXPECT_GT(data[75], 0.0f);
    EXPECT_GT(data[124], 0.0f);
    EXPECT_EQ(data[125], 0.0f);
    for (float v : data) ASSERT_TRUE(std::isfinite(v));
}

TEST(RangeBinner, APartialTapTakesTheRangeOfItsOwnPart) {
    // Range grows 1 m per row; the tap is the upper half of the pixel, so it
    // covers 10.0–10.5 m (the pixel as a whole covers 9.5–10.5 m).
    std::vector<float> data(100, 0.0f);
    const sonar::PixelTap upperHalf{0, 0, 0.01f, 0, 1, 0.25f, 0.5f};
    sonar::accumulate(onePixel(10, 1, 1, 1), {upperHalf}, {0.0, 20.0, 100}, data);  // 0.2 m bins
    EXPECT_EQ(data[49], 0.0f);
    for (int k = 50; k <= 51; ++k) EXPECT_NEAR(data[k], 0.01 * 0.4, 1e-7) << k;
    EXPECT_NEAR(data[52], 0.01 * 0.2, 1e-7);
    EXPECT_EQ(data[53], 0.0f);
}

TEST(RangeBinner, MissesAddNothing) {
    render::GBuffer g = onePixel(10, 1, 1, 0);
    g.rgba[3] = 0.0f;
    std::vector<float> data(500, 0.0f);
    const auto stats = sonar::accumulate(g, {wholePixel(0, 0.01f)}, {0.0, 50.0, 500}, data);
    EXPECT_EQ(stats.hits, 0u);
    EXPECT_EQ(sum(data), 0.0);
}
