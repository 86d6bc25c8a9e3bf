// Eigenrays against the closed form of a linear gradient c(z) = c0 + g z,
// whose rays are arcs of circles centred on the depth where c would be 0
// (MODEL.md, "Refraction"). The expected values come from circle geometry
// and the angle form of the travel time, t = (atanh sin β_S − atanh sin β_P) / g,
// not from the layer formulas the tracer steps with.
#include "acoustics/eigenrays.hpp"

#include <cmath>

#include <gtest/gtest.h>

using namespace sonarsim::acoustics;

namespace {

SoundSpeedProfile linear(double c0, double g, double depth = 400.0) {
    return SoundSpeedProfile::fromPoints({{0.0, c0}, {depth, c0 + g * depth}});
}

struct Arc {
    double launch;  // elevation, positive up
    double time;
    double arrival;
};

// The circle through S = (0, zs) and P = (x, z) centred on z0 = −c0/g.
Arc circleEigenray(double c0, double g, double zs, double x, double z) {
    const double z0 = -c0 / g;
    const double xc = (x * x + (z - z0) * (z - z0) - (zs - z0) * (zs - z0)) / (2 * x);
    const double sg = g > 0 ? 1.0 : -1.0;
    // Grazing angles, positive down, of the direction of travel (towards +x at S).
    const double betaS = std::atan2(sg * xc, std::abs(zs - z0));
    const double betaP = std::atan2(sg * (xc - x), std::abs(z - z0));
    return {-betaS, (std::atanh(std::sin(betaS)) - std::atanh(std::sin(betaP))) / g, -betaP};
}

EigenrayGridSpec grid(double zs, double step, int columns, int rows) {
    EigenrayGridSpec s;
    s.sourceDepth = zs;
    s.step = step;
    s.firstDepth = zs - (rows / 2 - 0.5) * step;  // the source between two rows
    s.columns = columns;
    s.rows = rows;
    return s;
}

}  // namespace

TEST(LayerStep, NoGradientIsTheStraightRay) {
    const double beta = 0.3, c = 1500, p = std::cos(beta) / c;
    const RayStep s = layerStep(p, c, c, 10.0);
    EXPECT_NEAR(s.dx, 10.0 / std::tan(beta), 1e-9);
    EXPECT_NEAR(s.dt, 10.0 / std::sin(beta) / c, 1e-12);
    const RayStep v = layerStep(0.0, c, c, -4.0);  // vertical, upwards
    EXPECT_DOUBLE_EQ(v.dx, 0.0);
    EXPECT_NEAR(v.dt, 4.0 / c, 1e-15);
}

TEST(LayerStep, AVerticalRayTakesTheIntegralOfSlowness) {
    // ∫ dz / (c0 + g z) = ln(c2 / c1) / g.
    const RayStep s = layerStep(0.0, 1500, 1530, 10.0);
    EXPECT_NEAR(s.dt, std::log(1530.0 / 1500.0) / 3.0, 1e-13);
}

TEST(LayerStep, AGradientStepMatchesTheCircle) {
    // Launched 20° down at c1 = 1500 in g = 0.5 s⁻¹, 30 m down.
    const double c1 = 1500, g = 0.5, beta = 20 * M_PI / 180, dz = 30;
    const double p = std::cos(beta) / c1, c2 = c1 + g * dz;
    const double betaP = std::acos(p * c2);
    const double radius = 1 / (p * g);
    const RayStep s = layerStep(p, c1, c2, dz);
    EXPECT_NEAR(s.dx, radius * (std::sin(beta) - std::sin(betaP)), 1e-9);
    EXPECT_NEAR(s.dt, (std::atanh(std::sin(beta)) - std::atanh(std::sin(betaP))) / g, 1e-12);
}

class LinearGradient : public ::testing::TestWithParam<double> {};

TEST_P(LinearGradient, NodesCarryTheCircleThroughSourceAndNode) {
    const double c0 = 1500, g = GetParam(), zs = 60;
    const EigenrayGrid eg = traceEigenrays(linear(c0, g), grid(zs, 0.5, 121, 161));
    int checked = 0;
    for (int row = 2; row < eg.spec.rows; row += 7)
        for (int col = 4; col < eg.spec.columns; col += 9) {
            const double x = col * eg.spec.step, z = eg.spec.firstDepth + row * eg.spec.step;
            const Eigenray& e = eg.at(col, row);
            ASSERT_TRUE(e.reached) << x << " " << z;
            const Arc a = circleEigenray(c0, g, zs, x, z);
            // A millimetre of range, a hundredth of a degree.
            EXPECT_NEAR(e.time * c0, a.time * c0, 1e-3) << x << " " << z;
            EXPECT_NEAR(e.launch, a.launch, 2e-4) << x << " " << z;
            EXPECT_NEAR(e.arrival, a.arrival, 2e-4) << x << " " << z;
            ++checked;
        }
    EXPECT_GT(checked, 200);
}

INSTANTIATE_TEST_SUITE_P(UpwardAndDownward, LinearGradient, ::testing::Values(0.5, -0.5));

TEST(Eigenrays, ADownwardGradientCastsAShadowBeyondTheSurfaceGrazingRay) {
    // c falls with depth: rays bend down, and the ray that grazes the surface
    // bounds the region direct rays reach (Urick §5.5, the shadow zone).
    // Its circle has radius ρ = c0/|g|, centre depth z0 = c0/|g|, and touches
    // the surface at xg = √(ρ² − (z0 − zs)²).
    const double c0 = 1500, g = -0.5, zs = 20;
    const EigenrayGrid eg = traceEigenrays(linear(c0, g), grid(zs, 0.5, 801, 121));
    const double rho = c0 / -g, z0 = rho, xg = std::sqrt(rho * rho - (z0 - zs) * (z0 - zs));
    int checked = 0;
    for (int col = 0; col < eg.spec.columns; col += 20) {
        const double x = col * eg.spec.step;
        if (x < xg + 20) continue;
        const double edge = z0 - std::sqrt(rho * rho - (x - xg) * (x - xg));
        for (int row = 0; row < eg.spec.rows; ++row) {
            const double z = eg.spec.firstDepth + row * eg.spec.step;
            if (z <= 0) continue;
            if (z < edge - 2 * eg.spec.step) {
                EXPECT_FALSE(eg.at(col, row).reached) << x << " " << z;
            } else if (z > edge + 2 * eg.spec.step) {
                EXPECT_TRUE(eg.at(col, row).reached) << x << " " << z;
            }
        }
        ++checked;
    }
    EXPECT_EQ(checked, 4);
}

TEST(Eigenrays, AnUpwardGradientReachesTheWholeColumnAndNothingAboveTheSurface) {
    // c rising with depth bends every ray up: the circle through S and any
    // point below the surface keeps its lower arc in the water, so nothing
    // is in shadow; above the surface there is no water.
    const EigenrayGrid eg = traceEigenrays(linear(1500, 0.5), grid(10, 0.5, 201, 81));
    for (int row = 0; row < eg.spec.rows; ++row)
        for (int col = 0; col < eg.spec.columns; ++col) {
            const double z = eg.spec.firstDepth + row * eg.spec.step;
            EXPECT_EQ(eg.at(col, row).reached, z > 0) << col << " " << z;
        }
}

TEST(Eigenrays, IsoSpeedWaterGivesStraightRays) {
    const EigenrayGrid eg =
        traceEigenrays(SoundSpeedProfile::fromPoints({{0, 1480}, {100, 1480}}), grid(30, 1, 41, 41));
    for (int row = 0; row < eg.spec.rows; ++row)
        for (int col = 1; col < eg.spec.columns; ++col) {
            const double x = col, dz = eg.spec.firstDepth + row - 30;
            const Eigenray& e = eg.at(col, row);
            ASSERT_TRUE(e.reached);
            EXPECT_NEAR(e.time * 1480, std::hypot(x, dz), 2e-4);  // linear between rays: 0.2 mm
            EXPECT_NEAR(e.launch, std::atan2(-dz, x), 1e-5);      // 0.5 mm at 50 m
            EXPECT_NEAR(e.arrival, e.launch, 1e-9);
        }
}
