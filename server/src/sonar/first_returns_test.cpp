// Each beam's first return: the bottom detector's rule (sonar/bottom_detector.hpp)
// applied beam by beam, on lines whose answer follows from the rule by hand.
#include "sonar/first_returns.hpp"

#include <cmath>

#include <gtest/gtest.h>

using namespace sonarsim;

namespace {

// `beams` beams of 40 bins of 1 m from 0 m: centres at 0.5, 1.5, …
sonar::SonarFrame frameOf(const std::vector<std::vector<float>>& lines) {
    sonar::SonarFrame f;
    for (std::size_t k = 0; k < 40; ++k) f.binRanges.push_back(float(k) + 0.5f);
    for (const auto& line : lines) {
        f.beamAzimuths.push_back(0.0f);
        std::vector<float> full(40, 0.0f);
        std::copy(line.begin(), line.end(), full.begin());
        f.data.insert(f.data.end(), full.begin(), full.end());
    }
    return f;
}

}  // namespace

TEST(FirstReturns, EachBeamByTheDetectorsRule) {
    std::vector<float> step(40, 0.0f), none(40, 0.0f), weakFirst(40, 0.0f);
    for (int k = 10; k < 40; ++k) step[k] = 1.0f;
    weakFirst[5] = 0.2f;  // under half the peak: not the first return
    weakFirst[20] = 2.0f;
    const auto r = sonar::firstReturns(frameOf({step, none, weakFirst}));
    ASSERT_EQ(r.size(), 3u);
    // A step from 0 to 1 at bin 10 crosses half the peak half-way between the
    // centres 9.5 and 10.5 m: 10 m. Its floor (the median) is 1, though: the
    // peak stands 0 dB above it, under the 10 dB the rule asks: no return.
    EXPECT_EQ(r[0], sonar::BeamReturn{});
    EXPECT_EQ(r[1], sonar::BeamReturn{});
    // One bin at 20: the crossing is half-way from 19.5 to 20.5 m, at 20 m; the
    // floor is 0, so s = 1; the weak echo at bin 5 comes before it, so q = 1.
    EXPECT_FLOAT_EQ(r[2].range, 20.0f);
    EXPECT_FLOAT_EQ(r[2].intensity, 2.0f);
    EXPECT_FLOAT_EQ(r[2].confidence, 1.0f);
}

TEST(FirstReturns, AShortStepIsFoundAtItsEdge) {
    std::vector<float> step(40, 0.0f);
    for (int k = 10; k < 15; ++k) step[k] = 1.0f;  // the floor stays 0
    const auto r = sonar::firstReturns(frameOf({step}));
    EXPECT_FLOAT_EQ(r[0].range, 10.0f);
    EXPECT_FLOAT_EQ(r[0].intensity, 1.0f);
    EXPECT_FLOAT_EQ(r[0].confidence, 1.0f);
}

// A wall square to the sonar, 10 m ahead: each beam's first return is where
// its footprint meets the wall nearest, D / cos(the azimuth of its edge
// nearest the axis), to within a bin and the beam pattern's spread.
