// The side-scan sonar on the real renderer: a ping made of the two channels,
// and pings over a flat seabed, checked against geometry and the echo model
// worked out by hand.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/run_config.hpp"
#include "render_support.hpp"
#include "sonar/sss/sss_kind.hpp"

using namespace sonarsim;
using namespace sonarsim::test;
using sonar::SssChannel;
using sonar::SssConfig;

// ---- a ping of two channels -----------------------------------------------

TEST(SssPing, RendersPortThenStarboardIntoOneFrameOfTwoBeams) {
    SssConfig c;
    c.tilt = deg2rad(15);
    const Pose sonarPose(1, 2, 3, 0, 0, deg2rad(10));
    std::vector<Pose> asked;
    const auto channel = [&](const Pose& pose) {
        asked.push_back(pose);
        sonar::SonarFrame f;
        f.timestamp = 7.5;
        f.sonarPose = pose;
        f.soundSpeed = 1500;
        f.beamWidth = c.horizontalBeamwidth;
        f.aperture = c.verticalBeamwidth;
        f.binLength = 1;
        f.beamAzimuths = {0.0f};
        f.binRanges = {0.5f, 1.5f, 2.5f};
        const float first = asked.size() == 1 ? 1.0f : 10.0f;
        f.data = {first, first + 1, first + 2};
        return f;
    };
    const sonar::SonarFrame f = sonar::sideScanPing(c, sonarPose, channel);
    ASSERT_EQ(asked.size(), 2u);
    EXPECT_EQ(asked[0], sonar::channelPose(sonarPose, c, SssChannel::Port));
    EXPECT_EQ(asked[1], sonar::channelPose(sonarPose, c, SssChannel::Starboard));
    ASSERT_EQ(f.beams(), 2u);
    EXPECT_FLOAT_EQ(f.beamAzimuths[0], float(-kPi / 2));
    EXPECT_FLOAT_EQ(f.beamAzimuths[1], float(kPi / 2));
    EXPECT_EQ(f.data, (std::vector<float>{1, 2, 3, 10, 11, 12}));  // beam-major: port's line, then starboard's
    EXPECT_EQ(f.binRanges, (std::vector<float>{0.5f, 1.5f, 2.5f}));
    EXPECT_EQ(f.sonarPose, sonarPose);  // the sonar on the vehicle, not a channel
    EXPECT_EQ(f.timestamp, 7.5);
    EXPECT_DOUBLE_EQ(f.beamWidth, c.horizontalBeamwidth);
    EXPECT_DOUBLE_EQ(f.aperture, c.verticalBeamwidth);

    const auto twoBeams = [&](const Pose& pose) {
        sonar::SonarFrame g = channel(pose);
        g.beamAzimuths = {0.0f, 0.1f};
        g.data.resize(6);
        return g;
    };
    EXPECT_THROW(sonar::sideScanPing(c, sonarPose, twoBeams), std::logic_error);
}

// ---- over a flat seabed, on the renderer ------------------------------------

namespace {

constexpr double kMu = 0.3;
constexpr double kAltitude = 5.0;
const std::string kSeabed =
    model("seabed", "0 0 0 0 0 0", "<plane><normal>0 0 1</normal><size>2000 2000</size></plane>", kMu);

// 0–40 m in 800 bins of 5 cm.
SssConfig flatSeabedSss(double tiltDeg, double verticalDeg) {
    SssConfig c;
    c.tilt = deg2rad(tiltDeg);
    c.verticalBeamwidth = deg2rad(verticalDeg);
    c.bins = 800;
    c.maxRange = 40;
    return c;
}

sonar::SonarFrame pingOver(const std::string& models, const SssConfig& c, bool beamPattern, const Pose& sonarPose) {
    TempDir dir;
    const scene::Scene scene = scene::loadSdfWorld(dir.write("world.sdf", world(models)), scene::ResourceResolver());
    sonar::FlsConfig base;
    base.acoustics.beamPattern = beamPattern;
    sonar::FlsPipeline pipeline(context(), scene, daemon::defaultShaderDir(), sonar::channelConfig(c, base));
    return sonar::sideScanPing(c, sonarPose, [&](const Pose& pose) { return pipeline.ping(pose, 0.0); });
}

int firstLit(const sonar::SonarFrame& f, size_t beam) {
    for (size_t k = 0; k < f.bins(); ++k)
        if (f.data[beam * f.bins() + k] > 0) return int(k);
    return -1;
}

int lastLit(const sonar::SonarFrame& f, size_t beam) {
    for (size_t k = f.bins(); k-- > 0;)
        if (f.data[beam * f.bins() + k] > 0) return int(k);
    return -1;
}

int binOf(const SssConfig& c, double range) { return int(std::floor((range - c.minRange) / c.binLength())); }

double energyBetween(const sonar::SonarFrame& f, const SssConfig& c, size_t beam, double r0, double r1) {
    double e = 0;
    for (int k = binOf(c, r0); k < binOf(c, r1); ++k) e += f.data[beam * f.bins() + size_t(k)];
    return e;
}

// The echo of a flat seabed h below, over slant ranges [r0, r1], with a
// 20 log r gain (MODEL.md: E = μ cos ψ dΩ). A ray at depression δ meets it
// at r = h / sin δ with incidence cos ψ = h / r; in the channel it is at
// elevation el = tilt − δ, where a beam β wide in azimuth spans
// dΩ = β cos(el) dδ, and dδ = h dr / (r √(r² − h²)). So
//   dE/dr = μ β h² cos(tilt − asin(h/r)) / (r² √(r² − h²)),
// integrated by Simpson's rule.
double seabedEcho(const SssConfig& c, double h, double r0, double r1) {
    const auto density = [&](double r) {
        const double el = c.tilt - std::asin(h / r);
        return kMu * c.horizontalBeamwidth * h * h * std::cos(el) / (r * r * std::sqrt(r * r - h * h));
    };
    const int n = 200;
    const double step = (r1 - r0) / n;
    double sum = density(r0) + density(r1);
    for (int i = 1; i < n; ++i) sum += density(r0 + i * step) * (i % 2 ? 4 : 2);
    return sum * step / 3;
}

}  // namespace

TEST(SssRender, AHardCutBeamMeetsTheSeabedBetweenItsEdgesAndFollowsTheGrazingLaw) {
    // 30° down, 40° wide: depressions 10° to 50°. From 5 m the near edge
    // meets the seabed at 5 / sin 50° = 6.527 m, the far edge at
    // 5 / sin 10° = 28.79 m; nothing comes back before (the water column
    // and the nadir gap) or after.
    const SssConfig c = flatSeabedSss(30, 40);
    const Pose sonarPose(0, 0, kAltitude, 0, 0, 0);
    const sonar::SonarFrame f = pingOver(kSeabed, c, false, sonarPose);
    ASSERT_EQ(f.beams(), 2u);
    for (size_t beam : {0u, 1u}) {
        EXPECT_NEAR(firstLit(f, beam), binOf(c, kAltitude / std::sin(deg2rad(50))), 1) << "beam " << beam;
        EXPECT_NEAR(lastLit(f, beam), binOf(c, kAltitude / std::sin(deg2rad(10))), 1) << "beam " << beam;
        // Between the edges the echo is the seabed's at its grazing angle, window by window.
        for (double r : {8.0, 12.0, 18.0, 25.0}) {
            const double expected = seabedEcho(c, kAltitude, r, r + 1);
            EXPECT_NEAR(energyBetween(f, c, beam, r, r + 1) / expected, 1.0, 0.005)
                << "beam " << beam << " at " << r << " m";
        }
    }
    // A flat seabed is symmetric about the track: the two lines are mirror
    // images, equal but for float rounding in two renders.
    for (size_t k = 0; k < f.bins(); ++k) {
        const float port = f.data[k], starboard = f.data[f.bins() + k];
        EXPECT_NEAR(port, starboard, 1e-5 * std::max(port, starboard)) << "bin " << k;
    }
}

TEST(SssRender, WithTheBeamPatternTheNadirGapIsTheAltitude) {
    // A 50° beam's pattern is rendered out to its first nulls: k sin θ = π
    // with k = 1.39156 / sin 25°, so θ = ±72.57° about the axis; tilted 20°
    // down it reaches 92.57° of depression, past nadir. The first return is
    // then the seabed straight below, at the altitude; beyond 40 m the far
    // side of the pattern is still on the seabed (20° − 72.57° < 0).
    const SssConfig c = flatSeabedSss(20, 50);
    const sonar::SonarFrame f = pingOver(kSeabed, c, true, Pose(0, 0, kAltitude, 0, 0, 0));
    for (size_t beam : {0u, 1u}) {
        EXPECT_NEAR(firstLit(f, beam), binOf(c, kAltitude), 1) << "beam " << beam;
        EXPECT_EQ(lastLit(f, beam), int(c.bins) - 1) << "beam " << beam;
    }
    // The pattern weights the grazing law by b(el)² (MODEL.md): at 12–13 m
    // (depression 22.6°–24.6°, el −2.6° to −4.6°) within 3 % of its peak;
    // its value at the window's middle stands for its mean to 0.3 %.
    const double k = 1.3915573782515103 / std::sin(c.verticalBeamwidth / 2);
    const auto b = [&](double el) {
        const double x = k * std::sin(el);
        return std::pow(std::sin(x) / x, 2);
    };
    const double elMid = c.tilt - std::asin(kAltitude / 12.5);
    const double expected = seabedEcho(c, kAltitude, 12, 13) * std::pow(b(elMid), 2);
    EXPECT_NEAR(energyBetween(f, c, 0, 12, 13) / expected, 1.0, 0.01);
}

TEST(SssRender, ABoxToStarboardEchoesOnTheStarboardLineAndShadowsTheSeabedBehindIt) {
    // A 1 m cube 15 m to starboard of a sonar 5 m up facing east: its near
    // top edge (14.5 m across, 1 m up) at √(14.5² + 4²) = 15.04 m, its far
    // top edge at √(15.5² + 4²) = 16.01 m; the ray over that edge meets the
    // seabed 15.5 · 5 / 4 = 19.375 m across, at √(19.375² + 5²) = 20.01 m.
    // The seabed between is in its shadow; port sees the bare seabed.
    const SssConfig c = flatSeabedSss(20, 50);
    const std::string box = model("box", "0 -15 0.5 0 0 0", "<box><size>1 1 1</size></box>", 1.0);
    const sonar::SonarFrame f = pingOver(kSeabed + box, c, false, Pose(0, 0, kAltitude, 0, 0, 0));
    const size_t port = 0, starboard = 1;
    EXPECT_GT(energyBetween(f, c, starboard, 14.9, 16.1), 3 * energyBetween(f, c, port, 14.9, 16.1));
    // The shadow: the starboard line is dark from the box's far edge to where the seabed reappears.
    int shadowStart = -1, shadowEnd = -1;
    for (int k = binOf(c, 15.04); k < int(f.bins()); ++k) {
        if (f.data[starboard * f.bins() + size_t(k)] != 0.0f) continue;
        if (shadowStart < 0) shadowStart = k;
        shadowEnd = k;
    }
    EXPECT_NEAR(shadowStart, binOf(c, 16.01) + 1, 1);
    EXPECT_NEAR(shadowEnd, binOf(c, 20.01) - 1, 1);
    for (int k = shadowStart; k <= shadowEnd; ++k) EXPECT_EQ(f.data[starboard * f.bins() + size_t(k)], 0.0f) << k;
    EXPECT_GT(energyBetween(f, c, port, 16.2, 19.8), 0.0);
    EXPECT_NEAR(energyBetween(f, c, starboard, 21, 25) / energyBetween(f, c, port, 21, 25), 1.0, 1e-4);
    // Nothing of the box before its near edge: the lines agree up to 15 m.
    EXPECT_NEAR(energyBetween(f, c, starboard, 6, 14.9) / energyBetween(f, c, port, 6, 14.9), 1.0, 1e-4);
}
