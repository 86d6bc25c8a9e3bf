// Stiff and extreme cases (issue 6): each renders on the real renderer and
// asserts finite, correctly shaped output and the documented behaviour.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "render_support.hpp"
#include "sonar/sample_encoding.hpp"

using namespace sonarsim;
using namespace sonarsim::test;

namespace {

void expectFiniteAndShaped(const sonar::SonarFrame& f, const sonar::FlsConfig& c) {
    ASSERT_EQ(f.beams(), size_t(c.beams));
    ASSERT_EQ(f.bins(), size_t(c.bins));
    ASSERT_EQ(f.data.size(), size_t(c.beams) * size_t(c.bins));
    for (float v : f.data) {
        ASSERT_TRUE(std::isfinite(v));
        ASSERT_GE(v, 0.0f);
    }
}

int firstLitBin(const sonar::SonarFrame& f) {
    int first = -1;
    for (size_t b = 0; b < f.beams(); ++b)
        for (size_t k = 0; k < f.bins(); ++k)
            if (f.data[b * f.bins() + k] > 0 && (first < 0 || int(k) < first)) first = int(k);
    return first;
}

const std::string kWall = "<box><size>0.2 40 40</size></box>";

}  // namespace

// UTM-size coordinates: a sonar 10,000 km from the origin sees a wall 10 m
// ahead in the same bin as at the origin. The renderer works relative to
// the sonar (OSG composes the model-view matrix in double), not in world float32.
TEST(Extremes, ASonarTenThousandKilometresOutSeesWhatItSeesAtTheOrigin) {
    const sonar::FlsConfig c = squareFls(10, 8, 1000, 5, 15);  // 1 cm bins
    const double far = 1e7;
    const auto near = renderWorld(world(model("wall", "10.105 0 0 0 0 0", kWall)), c, Pose(0, 0, 0, 0, 0, 0));
    const auto utm = renderWorld(world(model("wall", std::to_string(far + 10.105) + " 0 0 0 0 0", kWall)), c,
                                 Pose(far, 0, 0, 0, 0, 0));
    expectFiniteAndShaped(utm.frame, c);
    EXPECT_EQ(firstLitBin(near.frame), 500);  // the face at 10.005 m: bin (10.005 − 5) / 0.01
    EXPECT_EQ(firstLitBin(utm.frame), firstLitBin(near.frame));
    double a = 0, b = 0;
    for (float v : near.frame.data) a += v;
    for (float v : utm.frame.data) b += v;
    EXPECT_NEAR(b / a, 1.0, 1e-3);  // the same echo, not just the same first bin
}

TEST(Extremes, AnEmptySceneGivesAnAllZeroFrame) {
    sonar::FlsConfig c;
    c.beams = 16;
    c.bins = 64;
    const auto r = renderWorld(world(""), c, Pose());
    expectFiniteAndShaped(r.frame, c);
    for (float v : r.frame.data) EXPECT_EQ(v, 0.0f);
}

TEST(Extremes, TargetsAtAndBeyondTheRangeLimits) {
    const sonar::FlsConfig c = squareFls(4, 4, 100, 5, 15);
    // Beyond max range: nothing.
    const auto beyond = renderWorld(world(model("wall", "15.6 0 0 0 0 0", kWall)), c, Pose());
    expectFiniteAndShaped(beyond.frame, c);
    EXPECT_EQ(firstLitBin(beyond.frame), -1);
    // Nearer than min range: nothing in the window either.
    const auto before = renderWorld(world(model("wall", "4.6 0 0 0 0 0", kWall)), c, Pose());
    EXPECT_EQ(firstLitBin(before.frame), -1);
    // Just inside each limit: the first and the last bin.
    EXPECT_EQ(firstLitBin(renderWorld(world(model("wall", "5.15 0 0 0 0 0", kWall)), c, Pose()).frame), 0);
    EXPECT_EQ(firstLitBin(renderWorld(world(model("wall", "15.05 0 0 0 0 0", kWall)), c, Pose()).frame), 99);
}

TEST(Extremes, ASonarInsideAMeshSeesItsInsideFinitely) {
    sonar::FlsConfig c;
    c.beams = 32;
    c.bins = 100;
    c.minRange = 0.5;
    c.maxRange = 10;
    // A hollow-looking box 4 m across around the sonar: its faces are two-sided.
    const auto r = renderWorld(world(model("room", "0 0 0 0 0 0", "<box><size>4 4 4</size></box>")), c, Pose());
    expectFiniteAndShaped(r.frame, c);
    EXPECT_GE(firstLitBin(r.frame), 0);
}

TEST(Extremes, ConfigurationExtremesRenderFinitely) {
    const std::string scene = world(model("wall", "20.1 0 -5 0 0 0", "<box><size>0.2 200 200</size></box>"));
    struct Case {
        const char* what;
        void (*change)(sonar::FlsConfig&);
    };
    const Case cases[] = {
        {"1 beam, 1 bin",
         [](sonar::FlsConfig& c) {
             c.beams = 1;
             c.bins = 1;
         }},
        {"1024 beams, 8192 bins",
         [](sonar::FlsConfig& c) {
             c.beams = 1024;
             c.bins = 8192;
         }},
        {"fov 1°",
         [](sonar::FlsConfig& c) {
             c.fovHorizontal = deg2rad(1);
             c.beams = 10;
         }},
        {"fov 360°",
         [](sonar::FlsConfig& c) {
             c.fovHorizontal = deg2rad(360);
             c.beams = 360;
         }},
        {"0.1° beams",
         [](sonar::FlsConfig& c) {
             c.fovHorizontal = deg2rad(10);
             c.beams = 100;
         }},
        {"0.02° beams",
         [](sonar::FlsConfig& c) {
             c.fovHorizontal = deg2rad(2);
             c.beams = 100;
         }},
        {"0.1 m range",
         [](sonar::FlsConfig& c) {
             c.minRange = 0;
             c.maxRange = 0.1;
             c.bins = 10;
         }},
        {"1000 m range",
         [](sonar::FlsConfig& c) {
             c.maxRange = 1000;
             c.bins = 8192;
         }},
        {"1 kHz",
         [](sonar::FlsConfig& c) {
             c.frequency = 1e3;
             c.acoustics.tvg = acoustics::Tvg::Off;
         }},
        {"2 MHz",
         [](sonar::FlsConfig& c) {
             c.frequency = 2e6;
             c.acoustics.tvg = acoustics::Tvg::Off;
         }},
        {"+200 dB gain", [](sonar::FlsConfig& c) { c.gainDb = 200; }},
        {"−200 dB gain", [](sonar::FlsConfig& c) { c.gainDb = -200; }},
        {"every term on",
         [](sonar::FlsConfig& c) {
             auto& a = c.acoustics;
             a.beamPattern = a.speckle = true;
             a.pulseLength = 1e-3;
             a.noiseFloorDb = -120.0;
             a.gainNoiseDb = 3.0;
         }},
    };
    for (const auto& k : cases) {
        sonar::FlsConfig c;
        k.change(c);
        ASSERT_NO_THROW(sonar::validate(c)) << k.what;
        const auto r = renderWorld(scene, c, Pose(0, 0, 0, 0, deg2rad(10), 0));
        SCOPED_TRACE(k.what);
        expectFiniteAndShaped(r.frame, c);
    }
}

TEST(Extremes, DegenerateAndZeroAreaTrianglesAreHarmless) {
    TempDir dir;
    // A 2 m square facing the sonar 10.05 m ahead, plus a triangle with three equal
    // vertices and one with three collinear vertices, right in front of it.
    dir.write("plate.obj",
              "v 10.05 -1 -1\nv 10.05 1 -1\nv 10.05 1 1\nv 10.05 -1 1\n"
              "v 9 0 0\nv 9 0.5 0\nv 9 1 0\n"
              "f 1 2 3\nf 1 3 4\nf 5 5 5\nf 5 6 7\n");
    const std::string sdf =
        world("<model name=\"m\"><static>true</static><link name=\"l\"><visual name=\"v\"><geometry><mesh><uri>" +
              (dir.path() / "plate.obj").string() + "</uri></mesh></geometry></visual></link></model>");
    const sonar::FlsConfig c = squareFls(8, 8, 100, 5, 15);
    const auto r = renderWorld(sdf, c, Pose(), {dir.path()});
    expectFiniteAndShaped(r.frame, c);
    // The degenerate triangles at 9 m return nothing; the plate at 10.05 m does (bin 50).
    EXPECT_EQ(firstLitBin(r.frame), 50);
}

// Grazing incidence: a level sonar 0.5 m above a flat seabed sees it at
// cos ψ = h / r, down to 0.01 at 50 m. The echo of a bin [r₀, r₁] is
// μ h² Δφ (1/r₀² − 1/r₁²) / 2 (tests/integration/python/test_reference.py derives it).
// A pixel row there spans tens of bins down-range, more than a linear range
// across the pixel can place: the frame stays finite and keeps the total
// echo, and per bin it converges as rows are added (render_size).
// A seabed level with the sonar (cos ψ = 0 everywhere) returns nothing.
TEST(Extremes, GrazingIncidenceKeepsTheEchoAndConvergesWithRows) {
    const double h = 0.5, mu = 0.3;
    sonar::FlsConfig c = squareFls(20, 4, 50, 10, 50);  // 0.8 m bins
    const std::string seabed =
        world(model("seabed", "0 0 0 0 0 0", "<plane><normal>0 0 1</normal><size>400 400</size></plane>", mu));
    const double spacing = c.fovHorizontal / c.beams;
    std::vector<double> exact;
    double exactTotal = 0;
    for (int k = 0; k < c.bins; ++k) {
        const double r0 = c.minRange + k * c.binLength(), r1 = r0 + c.binLength();
        exact.push_back(mu * h * h * spacing * (1 / (r0 * r0) - 1 / (r1 * r1)) / 2);
        exactTotal += c.beams * exact.back();
    }
    const auto worstBin = [&](const sonar::SonarFrame& f) {
        double worst = 0;
        for (size_t b = 0; b < f.beams(); ++b)
            for (int k = 0; k < c.bins; ++k)
                worst = std::max(worst, std::abs(f.data[b * f.bins() + k] / exact[size_t(k)] - 1));
        return worst;
    };
    std::vector<double> worst;
    for (const int rows : {0, 256, 2048}) {  // 0: the automatic size, 18 × 40 px
        if (rows) c.renderSize = sonar::RenderSize{16, rows};
        const auto r = renderWorld(seabed, c, Pose(0, 0, h, 0, 0, 0));
        SCOPED_TRACE(rows);
        expectFiniteAndShaped(r.frame, c);
        double total = 0;
        for (float v : r.frame.data) total += v;
        EXPECT_NEAR(total / exactTotal, 1.0, 0.1);
        worst.push_back(worstBin(r.frame));
    }
    EXPECT_GT(worst[0], 0.5);   // the automatic rows: bins off by more than half
    EXPECT_LT(worst[2], 0.05);  // 2048 rows: within 5 %
    EXPECT_LT(worst[2], worst[1]);
    c.renderSize.reset();
    const auto edgeOn = renderWorld(seabed, c, Pose(0, 0, 0, 0, 0, 0));
    expectFiniteAndShaped(edgeOn.frame, c);
    for (float v : edgeOn.frame.data) EXPECT_EQ(v, 0.0f);
}

// Near-plane clipping: the near plane lies at half min_range (README,
// Numerics), and what is nearer neither echoes nor shadows what lies behind.
TEST(Extremes, SurfacesNearerThanTheNearPlaneNeitherEchoNorShadow) {
    const sonar::FlsConfig c = squareFls(10, 8, 100, 1, 11);  // near plane at 0.5 m or a little less
    const std::string wall = model("wall", "5.15 0 0 0 0 0", kWall);
    const auto alone = renderWorld(world(wall), c, Pose());
    const auto screened =
        renderWorld(world(wall + model("screen", "0.3 0 0 0 0 0", "<box><size>0.01 4 4</size></box>")), c, Pose());
    expectFiniteAndShaped(screened.frame, c);
    EXPECT_EQ(firstLitBin(screened.frame), 40);  // the wall's face at 5.05 m: bin (5.05 − 1) / 0.1
    EXPECT_EQ(screened.frame.data, alone.frame.data);
}

// Float precision of range at long range: 8192 bins over [0.5, 1000] m are
// 0.122 m long, and a wall face at 987.654 m lands in the bin its range
// gives in double, not one off.
TEST(Extremes, RangeStaysExactToTheBinAtAThousandMetres) {
    const sonar::FlsConfig c = squareFls(1, 4, 8192, 0.5, 1000);
    const double face = 987.654;
    const auto r = renderWorld(world(model("wall", std::to_string(face + 0.1) + " 0 0 0 0 0", kWall)), c, Pose());
    expectFiniteAndShaped(r.frame, c);
    EXPECT_EQ(firstLitBin(r.frame), int((face - c.minRange) / c.binLength()));
}

// A pose far from the scene: nothing in range, a finite all-zero frame.
TEST(Extremes, APoseFarFromTheSceneSeesNothing) {
    const sonar::FlsConfig c = squareFls(30, 16, 100, 1, 50);
    const auto r = renderWorld(world(model("wall", "10.1 0 0 0 0 0", kWall)), c, Pose(-1e5, 3e5, -2e3, 0, 0, 1.0));
    expectFiniteAndShaped(r.frame, c);
    for (float v : r.frame.data) EXPECT_EQ(v, 0.0f);
}

// Gain extremes: ±200 dB keeps the energy finite, and the u8 output
// saturates: every lit bin is code 255 at +200 dB and 0 (no echo) at −200.
TEST(Extremes, GainExtremesSaturateTheQuantisedOutput) {
    for (const double gain : {200.0, -200.0}) {
        sonar::FlsConfig c = squareFls(10, 8, 100, 5, 15);
        c.gainDb = gain;
        const auto r = renderWorld(world(model("wall", "10.1 0 0 0 0 0", kWall)), c, Pose());
        expectFiniteAndShaped(r.frame, c);
        const std::string u8 = sonar::encodeSamples(r.frame.data, sonar::SampleType::U8, c.dbMin, c.dbMax);
        int lit = 0;
        for (size_t i = 0; i < u8.size(); ++i) {
            if (r.frame.data[i] == 0.0f) continue;
            ++lit;
            EXPECT_EQ(std::uint8_t(u8[i]), gain > 0 ? 255 : 0) << i;
        }
        EXPECT_GT(lit, 0);
    }
}
