// Pixel-to-beam mapping and solid-angle weights, against closed forms.
#include "sonar/beam_lut.hpp"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "sonar/view_plan.hpp"

using namespace sonarsim;

namespace {

sonar::FlsConfig fls(double fovDeg, double apertureDeg, int beams) {
    sonar::FlsConfig c;
    c.fovHorizontal = deg2rad(fovDeg);
    c.apertureVertical = deg2rad(apertureDeg);
    c.beams = beams;
    return c;
}

std::vector<double> solidAnglePerBeam(const sonar::FlsConfig& c) {
    std::vector<double> omega(static_cast<size_t>(c.beams), 0.0);
    for (const auto& v : sonar::planViews(c))
        for (const auto& t : sonar::buildBeamLut(v, c)) omega[t.beam] += t.solidAngle;
    return omega;
}

}  // namespace

// A beam Δφ wide with true elevations ±θ subtends Δφ · 2 sin θ steradians,
// whatever its azimuth: the same at the edge beams as at the centre.
TEST(BeamLut, EachBeamSubtendsItsAnalyticSolidAngle) {
    const std::tuple<double, double, int> cases[] = {{120, 20, 256}, {1, 1, 1},      {180, 30, 64},
                                                     {360, 10, 90},  {90, 60, 1024}, {45, 120, 8}};
    for (const auto& [fov, aperture, beams] : cases) {
        const auto c = fls(fov, aperture, beams);
        const double expected = c.beamSpacing() * 2 * std::sin(c.apertureVertical / 2);
        const auto omega = solidAnglePerBeam(c);
        for (int b = 0; b < beams; ++b)
            EXPECT_NEAR(omega[static_cast<size_t>(b)] / expected, 1.0, 0.01)
                << "fov " << fov << " aperture " << aperture << " beam " << b << "/" << beams;
    }
}

TEST(BeamLut, PixelRaysAreTrueAnglesOfTheViewGeometry) {
    render::ViewSpec v{deg2rad(30), std::tan(deg2rad(45)), 0.5, 4, 2, {}};
    const auto r = sonar::pixelRay(v, 3, 1);  // u = 0.75, w = 0.25
    EXPECT_NEAR(r.azimuth, deg2rad(30) + std::atan(0.75), 1e-12);
    EXPECT_NEAR(r.elevation, std::atan2(0.25, std::sqrt(1 + 0.75 * 0.75)), 1e-12);
    EXPECT_NEAR(r.solidAngle, 0.5 * 0.5 / std::pow(1 + 0.5625 + 0.0625, 1.5), 1e-12);
}

TEST(BeamLut, APixelStraddlingABeamEdgeIsSplitInProportion) {
    // One view, 2 beams of 45°: the centre column pair straddles nothing,
    // but with 3 columns the middle one is cut in half by the beam edge.
    auto c = fls(90, 10, 2);
    c.renderSize = sonar::RenderSize{3, 8};
    const auto views = sonar::planViews(c);
    const auto taps = sonar::buildBeamLut(views[0], c);
    std::map<std::pair<uint32_t, uint32_t>, double> w;
    for (const auto& t : taps) w[{t.pixel % 3, t.beam}] += t.solidAngle;
    using Key = std::pair<uint32_t, uint32_t>;
    EXPECT_EQ(w.count(Key{0, 1}), 0u);
    EXPECT_EQ(w.count(Key{2, 0}), 0u);
    const double left = w[Key{1, 0}], right = w[Key{1, 1}];
    EXPECT_GT(left, 0.0);
    EXPECT_NEAR(left, right, 1e-9);
    // Each half records which half of the pixel it is.
    for (const auto& t : taps)
        if (t.pixel % 3 == 1) {
            EXPECT_NEAR(t.colWidth, 0.5, 1e-6);
            EXPECT_NEAR(t.colCentre, t.beam == 0 ? -0.25 : 0.25, 1e-6);
        }
}

TEST(BeamLut, APixelStraddlingTheApertureEdgeKeepsOnlyItsInsidePart) {
    // One column (u = 0) of 3 rows, each tan 5° tall, over a ±5° aperture:
    // the aperture edges w = ±tan 5° cut the outer rows in half.
    auto c = fls(10, 10, 1);
    c.renderSize = sonar::RenderSize{1, 3};
    auto views = sonar::planViews(c);
    views[0].tanHalfHeight = 1.5 * std::tan(deg2rad(5));
    const auto taps = sonar::buildBeamLut(views[0], c);
    ASSERT_EQ(taps.size(), 3u);
    EXPECT_NEAR(taps[0].rowWidth, 0.5, 1e-6);  // bottom row: its upper half
    EXPECT_NEAR(taps[0].rowCentre, 0.25, 1e-6);
    EXPECT_NEAR(taps[1].rowWidth, 1.0, 1e-6);
    EXPECT_NEAR(taps[1].rowCentre, 0.0, 1e-6);
    EXPECT_NEAR(taps[2].rowWidth, 0.5, 1e-6);  // top row: its lower half
    EXPECT_NEAR(taps[2].rowCentre, -0.25, 1e-6);
    EXPECT_NEAR(taps[0].solidAngle, taps[2].solidAngle, 1e-12);
}
