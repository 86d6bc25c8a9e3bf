// Energy-consistent range binning.
#include "sonar/range_binner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <gtest/gtest.h>

using namespace sonarsim;
using sonar::RangeWindow;

namespace {
double sum(const std::vector<float>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

// The frame of one beam after adding [lo, hi] m intervals of energy 1 each.
std::vector<float> spread(const RangeWindow& w, std::initializer_list<std::pair<double, double>> intervals) {
    sonar::BinAccumulator acc(1, w);
    for (const auto& [lo, hi] : intervals) acc.add(0, lo, hi, 1.0);
    std::vector<float> out;
    acc.finish(out);
    return out;
}

std::vector<float> binned(const render::GBuffer& g, const std::vector<sonar::PixelTap>& taps, const RangeWindow& w,
                          int beams, sonar::BinningStats* stats = nullptr) {
    sonar::BinAccumulator acc(beams, w);
    const auto s = sonar::accumulate(g, taps, acc);
    if (stats) *stats = s;
    std::vector<float> out;
    acc.finish(out);
    return out;
}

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
    const auto bins = spread({0.0, 50.0, 500}, {{20.05, 20.05}});
    EXPECT_FLOAT_EQ(bins[200], 1.0f);
    EXPECT_DOUBLE_EQ(sum(bins), 1.0);
}

TEST(RangeBinner, SpreadEnergyIsSplitByOverlapAndConserved) {
    // 1 m bins; 0.5 m in bin 1, 1 m in bins 2 and 3.
    const auto bins = spread({1.0, 11.0, 10}, {{2.5, 5.0}});
    EXPECT_EQ(bins[0], 0.0f);
    EXPECT_EQ(bins[4], 0.0f);
    EXPECT_FLOAT_EQ(bins[1], 0.2f);
    EXPECT_FLOAT_EQ(bins[2], 0.4f);
    EXPECT_FLOAT_EQ(bins[3], 0.4f);
    EXPECT_NEAR(sum(bins), 1.0, 1e-6);
}

TEST(RangeBinner, ATapWhoseRangeVariesBothWaysSpreadsAsATrapezoid) {
    // Range 10 m at the centre, +2 m across the pixel's columns and +1 m across its rows: over the
    // pixel r = 10 + 2s + t, s and t uniform on [−½, ½]. Its density is a trapezoid on [8.5, 11.5]
    // rising over [8.5, 9.5] to ½ and falling over [10.5, 11.5]: 1 m bins get
    // ∫ from 8.5 to 9 of (x − 8.5)/2 = 1/16, then 3/16 + 1/4 = 7/16, 7/16 and 1/16.
    const RangeWindow w{0.0, 20.0, 20};
    render::GBuffer g = onePixel(10.0f, 1.0f, 1.0f, 1.0f);
    g.rangeGradient = {2.0f, 1.0f};
    const auto bins = binned(g, {wholePixel(0, 1.0f)}, w, 1);
    for (int k = 0; k < 20; ++k) {
        const double expected = k == 8 || k == 11 ? 1.0 / 16 : k == 9 || k == 10 ? 7.0 / 16 : 0.0;
        EXPECT_NEAR(bins[size_t(k)], expected, 1e-6) << k;
    }
    // Equal spreads: a triangle on [9, 11], ½ in each of bins 9 and 10; half a bin on, 1/8, 3/4, 1/8.
    g.rangeGradient = {1.0f, 1.0f};
    EXPECT_NEAR(binned(g, {wholePixel(0, 1.0f)}, w, 1)[9], 0.5, 1e-6);
    g.rgba[0] = 10.5f;
    const auto offset = binned(g, {wholePixel(0, 1.0f)}, w, 1);
    EXPECT_NEAR(offset[9], 0.125, 1e-6);
    EXPECT_NEAR(offset[10], 0.75, 1e-6);
    EXPECT_NEAR(offset[11], 0.125, 1e-6);
}

TEST(RangeBinner, TrapezoidsConserveTheirEnergy) {
    // Every placement, width and ramp inside the window: each bin's share is non-negative and the
    // shares sum to the energy.
    for (float x0 : {0.0f, 0.3f, 2.0f, 5.7f})
        for (float width : {0.01f, 0.5f, 1.0f, 2.6f, 7.3f})
            for (float rampShare : {0.0f, 0.01f, 0.2f, 0.5f}) {
                sonar::BinAccumulator acc(1, {0.0, 20.0, 20});
                acc.addTrapezoidUnits(0, x0, x0 + width, rampShare * width, 1.0f);
                std::vector<float> out;
                acc.finish(out);
                EXPECT_NEAR(sum(out), 1.0, 1e-5) << x0 << " " << width << " " << rampShare;
                for (float v : out) EXPECT_GE(v, 0.0f);
            }
}

TEST(RangeBinner, EnergyOutsideTheWindowIsDropped) {
    // Half below min_range, half above max_range, and wholly beyond.
    const auto bins = spread({10.0, 20.0, 10}, {{9.0, 11.0}, {19.5, 20.5}, {25.0, 26.0}});
    EXPECT_FLOAT_EQ(bins[0], 0.5f);
    EXPECT_FLOAT_EQ(bins[9], 0.5f);
    EXPECT_NEAR(sum(bins), 1.0, 1e-6);
}

TEST(RangeBinner, OneBinAndManyBinsHaveNoHoles) {
    for (int n : {1, 8192, 16384}) {
        const auto bins = spread({0.5, 50.0, n}, {{0.5, 50.0}});
        for (int k = 0; k < n; ++k) ASSERT_NEAR(bins[static_cast<size_t>(k)], 1.0 / n, 1e-6 / n) << n << " " << k;
    }
}

TEST(RangeBinner, PixelEnergyIsReflectivityTimesCosineTimesSolidAngle) {
    const auto g = onePixel(20.05f, 0.5f, 0.8f, 0.0f);
    const std::vector<sonar::PixelTap> taps{wholePixel(1, 0.01f)};
    sonar::BinningStats stats;
    const auto data = binned(g, taps, {0.0, 50.0, 500}, 2, &stats);
    EXPECT_EQ(stats.hits, 1u);
    EXPECT_NEAR(data[500 + 200], 0.8 * 0.5 * 0.01, 1e-9);
    EXPECT_NEAR(sum(data), 0.8 * 0.5 * 0.01, 1e-9);
}

TEST(RangeBinner, NonFiniteGBufferValuesAreRejectedNotBinned) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    for (const auto& g : {onePixel(nan, 1, 1, 0), onePixel(10, nan, 1, 0), onePixel(10, 1, nan, 0),
                          onePixel(10, 1, 1, nan), onePixel(10, 1, 1, inf)}) {
        sonar::BinningStats stats;
        const auto data = binned(g, {wholePixel(0, 0.01f)}, {0.0, 50.0, 500}, 1, &stats);
        EXPECT_EQ(stats.rejected, 1u);
        EXPECT_EQ(sum(data), 0.0);
    }
}

TEST(RangeBinner, AHugeRangeGradientAtGrazingIncidenceIsBounded) {
    sonar::BinningStats stats;
    const auto data = binned(onePixel(10, 1, 1, 1e30f), {wholePixel(0, 0.01f)}, {0.0, 50.0, 500}, 1, &stats);
    EXPECT_EQ(stats.rejected, 0u);
    EXPECT_NEAR(sum(data), 0.01, 1e-6);
    // Spread over at most half the range, 7.5–12.5 m: bins 75–124.
    EXPECT_EQ(data[74], 0.0f);
    EXPECT_GT(data[75], 0.0f);
    EXPECT_GT(data[124], 0.0f);
    EXPECT_EQ(data[125], 0.0f);
    for (float v : data) ASSERT_TRUE(std::isfinite(v));
}

TEST(RangeBinner, AHugeGradientCannotMoveAPartialTapFarFromItsPixel) {
    // Upper half of a pixel at 10 m with a 1e30 m/row gradient: its centre
    // moves at most r/4 and its spread at most r/2, so it lands in 10–15 m.
    const sonar::PixelTap upperHalf{0, 0, 0.01f, 0, 1, 0.25f, 0.5f};
    const auto data = binned(onePixel(10, 1, 1, 1e30f), {upperHalf}, {0.0, 50.0, 500}, 1);
    EXPECT_EQ(data[99], 0.0f);
    EXPECT_GT(data[100], 0.0f);
    EXPECT_GT(data[149], 0.0f);
    EXPECT_EQ(data[150], 0.0f);
    EXPECT_NEAR(sum(data), 0.01, 1e-6);
}

TEST(RangeBinner, APartialTapTakesTheRangeOfItsOwnPart) {
    // Range grows 1 m per row; the tap is the upper half of the pixel, so it
    // covers 10.0–10.5 m (the pixel as a whole covers 9.5–10.5 m).
    const sonar::PixelTap upperHalf{0, 0, 0.01f, 0, 1, 0.25f, 0.5f};
    const auto data = binned(onePixel(10, 1, 1, 1), {upperHalf}, {0.0, 20.0, 100}, 1);  // 0.2 m bins
    EXPECT_EQ(data[49], 0.0f);
    for (int k = 50; k <= 51; ++k) EXPECT_NEAR(data[k], 0.01 * 0.4, 1e-7) << k;
    EXPECT_NEAR(data[52], 0.01 * 0.2, 1e-7);
    EXPECT_EQ(data[53], 0.0f);
}

TEST(RangeBinner, MissesAddNothing) {
    render::GBuffer g = onePixel(10, 1, 1, 0);
    g.rgba[3] = 0.0f;
    sonar::BinningStats stats;
    const auto data = binned(g, {wholePixel(0, 0.01f)}, {0.0, 50.0, 500}, 1, &stats);
    EXPECT_EQ(stats.hits, 0u);
    EXPECT_EQ(sum(data), 0.0);
}

TEST(RangeBinner, ExtremeIntervalsStayFiniteAndConserveEnergy) {
    const RangeWindow w{0.0, 50.0, 500};
    // 2e-5 m wide: a huge energy density that must not overflow.
    EXPECT_NEAR(spread(w, {{20.05 - 1e-5, 20.05 + 1e-5}})[200], 1.0, 1e-6);
    // Straddling two bins by a hair.
    const auto two = spread(w, {{20.1 - 1e-5, 20.1 + 1e-5}});
    EXPECT_NEAR(two[200] + two[201], 1.0, 1e-5);
    // Astronomically wide, or NaN: nothing undefined, nothing non-finite, and
    // no more energy than the part of the interval inside the window.
    for (const auto& bins : {spread(w, {{-1e30, 1e30}}), spread(w, {{NAN, 20.0}}), spread(w, {{20.0, INFINITY}})}) {
        for (float v : bins) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f);
        EXPECT_LE(sum(bins), 1e-6);
    }
    EXPECT_THROW(sonar::BinAccumulator(1, w).add(0, 1, 2, 1e9), std::invalid_argument);
    EXPECT_THROW(sonar::BinAccumulator(1, w).add(1, 1, 2, 1), std::out_of_range);
}

TEST(RangeBinner, SumsAreExactWhateverTheOrder) {
    // Fixed-point sums do not depend on the order of the additions.
    const RangeWindow w{0.0, 10.0, 100};
    const std::pair<double, double> a{1.234, 5.678}, b{2.0, 2.05}, c{0.01, 9.75};
    EXPECT_EQ(spread(w, {a, b, c}), spread(w, {c, a, b}));
    // An empty bin after a spread is exactly zero, not a rounding residue.
    const auto bins = spread(w, {a, b, c});
    EXPECT_EQ(bins[98], 0.0f);
    EXPECT_GT(bins[97], 0.0f);
}

TEST(RangeBinner, ATrapezoidsBinsAreItsExactIntegralsAndEndCleanly) {
    // Any trapezoid inside the window, against the integral of its density over each bin
    // (closed form: quadratic on the ramps, linear on the plateau); past its end, exactly 0.
    const RangeWindow w{0.0, 64.0, 64};
    for (float x0 : {3.0f, 3.37f, 10.999f})
        for (float width : {0.05f, 0.9f, 1.5f, 7.25f, 40.0f})
            for (float rampShare : {0.002f, 0.1f, 0.25f, 0.5f}) {
                const float x1 = x0 + width, ramp = rampShare * width;
                sonar::BinAccumulator acc(1, w);
                acc.addTrapezoidUnits(0, x0, x1, ramp, 1e-3f);
                std::vector<float> out;
                acc.finish(out);
                const double top = 1e-3 / (double(x1 - x0) - ramp);
                auto below = [&](double x) {
                    const double t = std::clamp(x - x0, 0.0, double(x1 - x0)), rest = double(x1 - x0) - t;
                    if (t <= ramp) return top * t * t / (2 * ramp);
                    if (rest <= ramp) return 1e-3 - top * rest * rest / (2 * ramp);
                    return top * (t - ramp / 2.0);
                };
                for (int k = 0; k < 64; ++k) {
                    const double exact = below(k + 1.0) - below(k);
                    EXPECT_NEAR(out[size_t(k)], exact, 1e-9 + 1e-5 * exact)
                        << x0 << " " << width << " " << rampShare << " bin " << k;
                    if (k > x1) {
                        EXPECT_EQ(out[size_t(k)], 0.0f) << x0 << " " << width << " " << rampShare << " bin " << k;
                    }
                }
            }
}

TEST(RangeBinner, ARampThatRoundingMadeLongerThanHalfTheWidthKeepsTheEnergy) {
    // x1 − x0 rounds to 0 while the ramp, from the same gradients, does not: the tap is a point.
    sonar::BinAccumulator acc(1, {0.0, 50.0, 500});
    acc.addTrapezoidUnits(0, 200.5f, 200.5f, 2.3e-8f, 1e-5f);
    acc.addTrapezoidUnits(0, 300.25f, 300.25f + 1e-3f, 0.7e-3f, 1e-5f);
    std::vector<float> out;
    acc.finish(out);
    EXPECT_NEAR(out[200], 1e-5, 1e-11);
    EXPECT_NEAR(out[300], 1e-5, 1e-11);
    EXPECT_NEAR(sum(out), 2e-5, 1e-11);
}

TEST(RangeBinner, BeamsFinishedApartEqualTheWholeFinish) {
    sonar::BinAccumulator acc(4, {0.0, 10.0, 100});
    for (int b = 0; b < 4; ++b) acc.addTrapezoidUnits(b, 10.0f + b, 30.0f + 3 * b, 2.0f, 1e-3f * (b + 1));
    std::vector<float> whole, parts(400);
    acc.finish(whole);
    acc.finishBeams(parts, 0, 1);
    acc.finishBeams(parts, 1, 4);
    EXPECT_EQ(whole, parts);
    acc.clearBeams(1, 3);
    acc.finish(whole);
    EXPECT_GT(sum(std::vector<float>(whole.begin(), whole.begin() + 100)), 0.0);
    EXPECT_EQ(sum(std::vector<float>(whole.begin() + 100, whole.begin() + 300)), 0.0);
    EXPECT_GT(sum(std::vector<float>(whole.begin() + 300, whole.end())), 0.0);
}
