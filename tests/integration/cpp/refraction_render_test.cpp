// Refraction on the real renderer, against the closed form of a linear
// gradient c(z) = c_top + g·z, whose rays are arcs of circles centred where
// c would be 0 (MODEL.md, "Refraction"). Expected values come from circle
// geometry and t = (atanh sin β_S − atanh sin β_P) / g (β the grazing angle,
// positive down), not from the tracer or the renderer.
#include <cmath>

#include <gtest/gtest.h>

#include "linear_gradient.hpp"
#include "render_support.hpp"
#include "sonar/beam_lut.hpp"

using namespace sonarsim;
using namespace sonarsim::test;

namespace {

constexpr double kTop = 1520.0;  // m/s at the surface

// An FLS at `depth` in water of gradient `g`; the sonar assumes the speed at its depth.
sonar::FlsConfig layeredFls(double g, double depth, double fovDeg, double apertureDeg, int beams, int bins,
                            double maxRange) {
    sonar::FlsConfig c = squareFls(fovDeg, beams, bins, 0.5, maxRange);
    c.apertureVertical = deg2rad(apertureDeg);
    c.acoustics.profile = LinearGradient{kTop, g}.profile(50.0);
    c.acoustics.surfaceZ = 0.0;
    c.acoustics.refractionMaxEdge = 1.0;
    c.soundSpeed = kTop + g * depth;
    return c;
}

std::string seabedAt(double z) {
    return model("seabed", "0 0 " + std::to_string(z) + " 0 0 0",
                 "<plane><normal>0 0 1</normal><size>300 300</size></plane>", 0.5);
}

class Gradient : public ::testing::TestWithParam<double> {};

}  // namespace

TEST_P(Gradient, FlatSeabedFirstReturnsFollowTheCircularRays) {
    // A sonar 5 m deep, pitched 30° down, over a seabed 35 m deep: each beam's
    // first echo is the earliest arrival over the beam's directions.
    const double g = GetParam(), zs = 5.0, zb = 35.0, pitch = deg2rad(30.0);
    const sonar::FlsConfig config = layeredFls(g, zs, 40, 20, 16, 1400, 70.0);
    const Rendered r = renderWorld(world(seabedAt(-zb)), config, Pose(0, 0, -zs, 0, pitch, 0));
    const double c0 = config.soundSpeed, bin = r.frame.binLength;
    const double halfBeam = config.beamSpacing() / 2, halfAperture = config.apertureVertical / 2;
    double largestShift = 0;
    for (std::size_t b = 0; b < r.frame.beams(); ++b) {
        double expected = 1e9, straight = 1e9;
        for (int i = 0; i <= 20; ++i)
            for (int j = 0; j <= 40; ++j) {
                const double az = r.frame.beamAzimuths[b] - halfBeam + 2 * halfBeam * i / 20;
                const double el = -halfAperture + 2 * halfAperture * j / 40;
                const double beta = worldGrazing(pitch, az, el);
                if (const auto t = LinearGradient{kTop, g}.timeToDepth(zs, beta, zb))
                    expected = std::min(expected, c0 * *t);
                if (beta > 0) straight = std::min(straight, (zb - zs) / std::sin(beta));
            }
        const float* line = r.frame.data.data() + b * r.frame.bins();
        const int k = firstBinAbove(r.frame, b, 1e-3f * *std::max_element(line, line + r.frame.bins()));
        ASSERT_GE(k, 0) << b;
        EXPECT_NEAR(r.frame.binRanges[k], expected, bin) << "beam " << b;
        largestShift = std::max(largestShift, std::abs(expected - straight));
    }
    // The test resolves the bending: straight rays would land bins away.
    EXPECT_GT(largestShift, 5 * bin);
}

TEST_P(Gradient, APointTargetAppearsAtItsEigenraysDepth) {
    // A 5 cm sphere 40 m ahead and 20 m below a sonar 5 m deep. The sonar
    // places its echo at the launch elevation, at range c0·t: an apparent
    // depth below the sonar of c0·t·sin β0.
    const double g = GetParam(), zs = 5.0, x = 40.0, z = 25.0, radius = 0.05;
    const sonar::FlsConfig config = layeredFls(g, zs, 20, 20, 16, 1000, 50.0);
    const double pitch = deg2rad(26.0);
    const Rendered r = renderWorld(
        world(model("target", "40 0 -25 0 0 0", "<sphere><radius>" + std::to_string(radius) + "</radius></sphere>")),
        config, Pose(0, 0, -zs, 0, pitch, 0));
    // The sphere's nearest pixel; its centre lies a radius further along the same apparent ray.
    double best = 1e9, apparentDepth = 0, pixel = 0;
    for (std::size_t v = 0; v < r.views.size(); ++v) {
        const auto& gb = r.gbuffers[v];
        for (int row = 0; row < gb.height; ++row)
            for (int col = 0; col < gb.width; ++col) {
                const float* px = &gb.rgba[4u * (static_cast<std::size_t>(row) * gb.width + col)];
                if (px[3] == 0.0f || px[0] >= best) continue;
                const sonar::PixelRay ray = sonar::pixelRay(r.views[v], col, row);
                best = px[0];
                apparentDepth = (best + radius) * std::sin(worldGrazing(pitch, ray.azimuth, ray.elevation));
                pixel = best * ray.dw;
            }
    }
    ASSERT_LT(best, 1e8);
    const LinearGradient::Arc arc = LinearGradient{kTop, g}.through(zs, x, z);
    const double c0 = config.soundSpeed;
    const double expected = c0 * arc.time * std::sin(arc.launch);
    EXPECT_NEAR(apparentDepth, expected, 2 * pixel);
    EXPECT_NEAR(best + radius, c0 * arc.time, r.frame.binLength);
    EXPECT_GT(std::abs(expected - (z - zs)), 3 * 2 * pixel);  // the bending is resolved
}

TEST_P(Gradient, AWallEchoesUpToTheShadowEdgeOrTheSurface) {
    // A sonar 2 m deep looks level at a wall 70 m away that rises above the
    // surface, in a 3 s⁻¹ gradient. Speed falling with depth bends rays down:
    // the ray that grazes the surface (cos β = c_s / c_top, circle radius
    // c_top/|g| tangent to the surface) bounds what direct rays reach, and
    // the wall echoes from that ray's depth at the wall down. Speed rising
    // with depth bends rays up: the wall echoes up to the surface, along the
    // circle through the sonar and the wall's foot there. Either way its top
    // echo comes in at that ray's launch elevation.
    const double g = GetParam() < 0 ? -3.0 : 3.0, zs = 2.0, x = 70.0;
    sonar::FlsConfig config = layeredFls(g, zs, 10, 20, 8, 800, 80.0);
    config.acoustics.refractionMaxEdge = 0.25;
    const Rendered r = renderWorld(world(model("wall", "70.25 0 -10 0 0 0", "<box><size>0.5 20 30</size></box>")),
                                   config, Pose(0, 0, -zs, 0, 0, 0));
    double highest = -1;
    for (std::size_t v = 0; v < r.views.size(); ++v) {
        const auto& gb = r.gbuffers[v];
        for (int row = 0; row < gb.height; ++row)
            for (int col = gb.width / 2 - 1; col <= gb.width / 2; ++col)
                if (gb.rgba[4u * (static_cast<std::size_t>(row) * gb.width + col) + 3] != 0.0f)
                    highest = std::max(highest, sonar::pixelRay(r.views[v], col, row).elevation);
    }
    const double pixel = sonar::pixelRay(r.views[0], 0, 1).elevation - sonar::pixelRay(r.views[0], 0, 0).elevation;
    const double cs = kTop + g * zs;
    if (g > 0) {
        const double expected = -LinearGradient{kTop, g}.through(zs, x, 0.0).launch;
        EXPECT_NEAR(highest, expected, 2 * pixel);
        EXPECT_GT(std::abs(expected - std::atan2(zs, x)), 5 * pixel);  // the straight ray's top lies elsewhere
        return;
    }
    // The edge's depth at the wall, and its place to within one node of the
    // eigenray table below it, where the launch angle changes fastest.
    const double rho = kTop / -g, xg = std::sqrt(rho * rho - (rho - zs) * (rho - zs));
    const double edge = rho - std::sqrt(rho * rho - (x - xg) * (x - xg));
    const double expected = std::acos(cs / kTop);
    const double step = sonar::Refraction::forConfig(config.acoustics, config.soundSpeed, config.maxRange)->step();
    const double cellSlack = std::abs(-LinearGradient{kTop, g}.through(zs, x, edge + step).launch - expected);
    EXPECT_LT(highest, expected + 2 * pixel);
    EXPECT_GT(highest, expected - cellSlack - 2 * pixel);
    EXPECT_GT(expected - std::atan2(zs, x), 5 * (cellSlack + 2 * pixel));  // the straight ray's top lies elsewhere
}

INSTANTIATE_TEST_SUITE_P(UpwardAndDownward, Gradient, ::testing::Values(1.0, -1.0), [](const auto& info) {
    return info.param > 0 ? "SpeedRisingWithDepth" : "SpeedFallingWithDepth";
});

TEST(Refraction, UniformWaterGivesByteIdenticalFramesWithRefractionOnAndOff) {
    const std::string sdf = world(seabedAt(-20) + model("post", "15 0 -17 0 0 0", "<box><size>1 1 6</size></box>"));
    sonar::FlsConfig on = squareFls(60, 32, 400, 0.5, 30.0);
    on.acoustics.profile = acoustics::SoundSpeedProfile::fromPoints({{0, 1500}, {50, 1500}});
    on.acoustics.surfaceZ = 0.0;
    sonar::FlsConfig off = on;
    off.acoustics.refraction = false;
    sonar::FlsConfig none = squareFls(60, 32, 400, 0.5, 30.0);
    const Pose pose(0, 0, -5, 0, deg2rad(25), 0);
    const auto a = renderWorld(sdf, on, pose), b = renderWorld(sdf, off, pose), c = renderWorld(sdf, none, pose);
    ASSERT_EQ(a.frame.data.size(), b.frame.data.size());
    EXPECT_EQ(0, std::memcmp(a.frame.data.data(), b.frame.data.data(), a.frame.data.size() * sizeof(float)));
    EXPECT_EQ(0, std::memcmp(a.frame.data.data(), c.frame.data.data(), a.frame.data.size() * sizeof(float)));
    EXPECT_GT(beamEnergy(a.frame, 16), 0.0);
}

TEST(Refraction, ALayeredColumnChangesTheFrameAndIsDeterministic) {
    const std::string sdf = world(seabedAt(-20));
    sonar::FlsConfig c = squareFls(60, 32, 400, 0.5, 30.0);
    c.acoustics.profile = acoustics::SoundSpeedProfile::fromPoints({{0, 1520}, {5, 1520}, {15, 1490}, {50, 1490}});
    c.acoustics.surfaceZ = 0.0;
    sonar::FlsConfig straight = c;
    straight.acoustics.refraction = false;
    const Pose pose(0, 0, -3, 0, deg2rad(25), 0);
    const auto a = renderWorld(sdf, c, pose), b = renderWorld(sdf, c, pose), s = renderWorld(sdf, straight, pose);
    EXPECT_EQ(0, std::memcmp(a.frame.data.data(), b.frame.data.data(), a.frame.data.size() * sizeof(float)));
    EXPECT_NE(0, std::memcmp(a.frame.data.data(), s.frame.data.data(), a.frame.data.size() * sizeof(float)));
}
