// The split of the field into views and the automatic render resolution.
#include "sonar/view_plan.hpp"

#include <cmath>

#include <gtest/gtest.h>

using namespace sonarsim;
using sonar::FlsConfig;

namespace {
FlsConfig fls(double fovDeg, double apertureDeg, int beams = 256, int bins = 500) {
    FlsConfig c;
    c.fovHorizontal = deg2rad(fovDeg);
    c.apertureVertical = deg2rad(apertureDeg);
    c.beams = beams;
    c.bins = bins;
    return c;
}
}  // namespace

TEST(ViewPlan, SplitsTheFieldIntoContiguousViewsOfAtMost90Degrees) {
    const std::pair<double, size_t> cases[] = {{1, 1}, {90, 1}, {91, 2}, {120, 2}, {180, 2}, {270, 3}, {360, 4}};
    for (const auto& [fov, expected] : cases) {
        const auto views = sonar::planViews(fls(fov, 20));
        ASSERT_EQ(views.size(), expected) << fov;
        double left = -deg2rad(fov) / 2;
        for (const auto& v : views) {
            const double half = std::atan(v.tanHalfWidth);
            EXPECT_LE(2 * half, deg2rad(90) + 1e-12);
            EXPECT_NEAR(v.yaw - half, left, 1e-12) << fov;
            left = v.yaw + half;
        }
        EXPECT_NEAR(left, deg2rad(fov) / 2, 1e-12) << fov;
    }
}

TEST(ViewPlan, TheConfigCanSetTheNumberOfViews) {
    FlsConfig c = fls(120, 20);
    for (int n : {1, 2, 3, 6}) {
        c.views = n;
        EXPECT_NO_THROW(sonar::validate(c));
        const auto views = sonar::planViews(c);
        ASSERT_EQ(views.size(), size_t(n));
        EXPECT_NEAR(2 * std::atan(views[0].tanHalfWidth), deg2rad(120.0 / n), 1e-12);
        EXPECT_NEAR(views.back().yaw, deg2rad(60 - 60.0 / n), 1e-12);
    }
    c.fovHorizontal = deg2rad(360);
    c.views = 2;  // 180° views: a pinhole cannot
    EXPECT_THROW(sonar::validate(c), sonar::ConfigError);
    c.views = 3;
    EXPECT_NO_THROW(sonar::validate(c));
    c.views = 65;
    EXPECT_THROW(sonar::validate(c), sonar::ConfigError);
}

TEST(ViewPlan, OpensEachViewToTheTrueElevationApertureAtItsEdgeColumns) {
    for (double fov : {30.0, 120.0, 180.0, 360.0}) {
        for (const auto& v : sonar::planViews(fls(fov, 40))) {
            // Top edge of the image at the view's edge column.
            const double elevationAtEdge = std::atan2(v.tanHalfHeight, std::hypot(1.0, v.tanHalfWidth));
            EXPECT_NEAR(elevationAtEdge, deg2rad(20), 1e-12) << fov;
        }
    }
}

TEST(ViewPlan, ColumnPitchIsTheFinerOfHalfABeamAndTwoBinsAtMaxRangeAndRowsHalveIt) {
    const double tanHalfHeight60 = std::tan(deg2rad(10)) / std::cos(deg2rad(30));
    // Demo: 120° in two 60° views; half a beam is 0.234°, two bins of
    // 0.099 m at 50 m are 0.227°, which wins.
    const auto demo = sonar::planViews(fls(120, 20));
    const double binPitch = 2 * (49.5 / 500) / 50;
    ASSERT_LT(binPitch, deg2rad(120.0 / 256) / 2);
    EXPECT_EQ(demo[0].width, static_cast<int>(std::ceil(2 * std::tan(deg2rad(30)) / binPitch)));
    EXPECT_EQ(demo[0].height, static_cast<int>(std::ceil(2 * tanHalfHeight60 / (binPitch / 2))));
    // Few bins: half a beam (60°/64/2) wins.
    const auto coarse = sonar::planViews(fls(120, 20, 128, 50));
    const double beamPitch = deg2rad(120.0 / 128) / 2;
    EXPECT_EQ(coarse[1].width, static_cast<int>(std::ceil(2 * std::tan(deg2rad(30)) / beamPitch)));
    EXPECT_EQ(coarse[1].height, static_cast<int>(std::ceil(2 * tanHalfHeight60 / (beamPitch / 2))));
}

TEST(ViewPlan, AViewNeverExceedsFourMegapixels) {
    // 8192 bins over 50 m would ask for 0.014° columns and 0.007° rows: 4773 × 3366, 16 Mpx a view.
    for (const auto& v : sonar::planViews(fls(120, 20, 256, 8192))) {
        EXPECT_LE(double(v.width) * v.height, sonar::ViewPlanRules::kMaxPixelsPerView * 1.01);
        EXPECT_GT(double(v.width) * v.height, sonar::ViewPlanRules::kMaxPixelsPerView * 0.99);
        EXPECT_NEAR(double(v.width) / v.height,
                    std::tan(deg2rad(30)) / (2 * std::tan(deg2rad(10)) / std::cos(deg2rad(30))), 0.01);
    }
}

TEST(ViewPlan, SizesStayWithinLimitsAndTheOverrideWins) {
    const auto tiny = sonar::planViews(fls(1, 1, 1, 1));
    EXPECT_EQ(tiny[0].width, sonar::ViewPlanRules::kMinPixels);
    EXPECT_EQ(tiny[0].height, sonar::ViewPlanRules::kMinPixels);
    const auto wide = sonar::planViews(
        fls(90, 1, 2048, 16384));  // asks 16550 × 408 (6.8 Mpx), coarsened to 4 Mpx: still over the side limit
    EXPECT_EQ(wide[0].width, sonar::ViewPlanRules::kMaxPixels);
    FlsConfig c = fls(120, 20);
    c.renderSize = sonar::RenderSize{640, 48};
    for (const auto& v : sonar::planViews(c)) {
        EXPECT_EQ(v.width, 640);
        EXPECT_EQ(v.height, 48);
    }
}
