// End-to-end FLS frames on the real renderer (llvmpipe on CPU), checked
// against geometry worked out by hand.
#include <cctype>
#include <cmath>
#include <cstring>
#include <numeric>

#include <gtest/gtest.h>

#include "render_support.hpp"

using namespace sonarsim;
using namespace sonarsim::test;

namespace {

const std::string kSeabed =
    model("seabed", "0 0 0 0 0 0", "<plane><normal>0 0 1</normal><size>2000 2000</size></plane>", 0.3);

sonar::FlsConfig demoFls() { return sonar::FlsConfig{}; }  // 120° × 20°, 256 beams, 500 bins, 0.5–50 m

// Sonar at `altitude` above the origin, facing +x, tilted down by `tiltDeg`.
Pose sonarAt(double altitude, double tiltDeg) { return Pose(0, 0, altitude, 0, deg2rad(tiltDeg), 0); }

int firstNonZeroBin(const sonar::SonarFrame& f, size_t beam) {
    for (size_t k = 0; k < f.bins(); ++k)
        if (f.data[beam * f.bins() + k] > 0) return static_cast<int>(k);
    return -1;
}

int lastNonZeroBin(const sonar::SonarFrame& f, size_t beam) {
    for (size_t k = f.bins(); k-- > 0;)
        if (f.data[beam * f.bins() + k] > 0) return static_cast<int>(k);
    return -1;
}

int binOf(const sonar::FlsConfig& c, double range) {
    return static_cast<int>(std::floor((range - c.minRange) / c.binLength()));
}

// Range to a flat bed `h` below along bearing φ and true elevation θ, for a
// sonar pitched down by τ: the ray's downward component is
// cos θ cos φ sin τ − sin θ cos τ.
double bedRange(double h, double tau, double phi, double theta) {
    const double down = std::cos(theta) * std::cos(phi) * std::sin(tau) - std::sin(theta) * std::cos(tau);
    return down > 0 ? h / down : INFINITY;
}

void expectBedEdges(const sonar::SonarFrame& f, const sonar::FlsConfig& c, double h, double tau) {
    const double half = c.apertureVertical / 2;
    for (size_t b = 0; b < f.beams(); ++b) {
        const double lo = -c.fovHorizontal / 2 + b * c.beamSpacing(), hi = lo + c.beamSpacing();
        // Within a beam the nearest return is at the bearing closest to 0,
        // and the farthest at the bearing farthest from it.
        const double nearPhi = (lo <= 0 && hi >= 0) ? 0.0 : std::min(std::abs(lo), std::abs(hi));
        const double farPhi = std::max(std::abs(lo), std::abs(hi));
        const double first = bedRange(h, tau, nearPhi, -half);
        const double last = bedRange(h, tau, farPhi, half);
        if (first >= c.maxRange) {
            EXPECT_EQ(firstNonZeroBin(f, b), -1) << "beam " << b;
            continue;
        }
        EXPECT_NEAR(firstNonZeroBin(f, b), binOf(c, first), 1) << "beam " << b << " first return at " << first << " m";
        if (last < c.maxRange) {
            EXPECT_NEAR(lastNonZeroBin(f, b), binOf(c, last), 1) << "beam " << b << " last return at " << last << " m";
        }
    }
}

}  // namespace

TEST(FlsRender, FlatSeabedReturnsStartAndEndWhereGeometrySays) {
    // 5 m altitude, 20° down, ±10° true elevation: 10 m at the centre beam
    // and 15.1 m at the edge beams (±60°); the far edge is 28.8 m at the centre.
    const auto c = demoFls();
    const auto r = renderWorld(world(kSeabed), c, sonarAt(5, 20));
    expectBedEdges(r.frame, c, 5, deg2rad(20));
    EXPECT_NEAR(firstNonZeroBin(r.frame, 128), binOf(c, 10.0), 1);
    EXPECT_NEAR(firstNonZeroBin(r.frame, 0),
                binOf(c, 5 / (std::sin(deg2rad(10)) * std::cos(deg2rad(20)) +
                              std::cos(deg2rad(10)) * std::cos(deg2rad(60 - 120.0 / 256)) * std::sin(deg2rad(20)))),
                1);
}

TEST(FlsRender, WideFieldsCoverTheTrueApertureInEveryBeam) {
    // Level sonar: every beam's first return is at h / sin(θ) whatever its bearing.
    for (double fov : {180.0, 360.0}) {
        sonar::FlsConfig c;
        c.fovHorizontal = deg2rad(fov);
        c.beams = 90;
        const auto r = renderWorld(world(kSeabed), c, sonarAt(5, 0));
        const int expected = binOf(c, 5 / std::sin(deg2rad(10)));
        for (size_t b = 0; b < r.frame.beams(); ++b) {
            EXPECT_NEAR(firstNonZeroBin(r.frame, b), expected, 1) << fov << "° beam " << b;
            EXPECT_EQ(lastNonZeroBin(r.frame, b), static_cast<int>(c.bins) - 1) << fov << "° beam " << b;
        }
    }
}

TEST(FlsRender, APlaneAtNormalIncidencePutsItsEnergyInTheExpectedBin) {
    // A wall 20.05 m ahead, a 2° × 2° single beam: ranges 20.050–20.056 m,
    // all inside bin 200 (20.0–20.1 m).
    sonar::FlsConfig c;
    c.fovHorizontal = c.apertureVertical = deg2rad(2);
    c.beams = 1;
    c.minRange = 0;
    c.maxRange = 50;
    const double mu = 0.7;
    const auto r =
        renderWorld(world(model("wall", "20.15 0 0 0 0 0", "<box><size>0.2 50 50</size></box>", mu)), c, sonarAt(0, 0));
    const double total = beamEnergy(r.frame, 0);
    EXPECT_GT(r.frame.data[200], 0.99 * total);
    // Σ μ cos ψ dΩ over the beam, with cos ψ = cos θ cos φ for this wall.
    const double half = deg2rad(1);
    const double expected = mu * 2 * std::sin(half) * (half + std::sin(2 * half) / 2);
    EXPECT_NEAR(total / expected, 1.0, 0.01);
}

TEST(FlsRender, BeamEdgesMatchTheConfiguredAzimuths) {
    // A wall 20 m ahead covering every bearing up to 15° starboard, which
    // is the edge between beams 159 and 160 of 256 over 120°. For a wall
    // normal to x, cos ψ = cos θ cos φ, so beam [φ0, φ1] returns
    // μ (sin φ1 − sin φ0)(θ + sin 2θ / 2) for a half-aperture θ.
    sonar::FlsConfig c = demoFls();
    c.minRange = 0;
    const double edge = deg2rad(15);
    const double yEdge = -20 * std::tan(edge);
    const double width = 300 - yEdge;
    const std::string wall = model("wall", "20.5 " + std::to_string(yEdge + width / 2) + " 0 0 0 0",
                                   "<box><size>1 " + std::to_string(width) + " 60</size></box>", 1.0);
    const auto r = renderWorld(world(wall), c, sonarAt(0, 0));
    const double half = c.apertureVertical / 2;
    auto expected = [&](double phi0, double phi1) {
        return (std::sin(phi1) - std::sin(phi0)) * (half + std::sin(2 * half) / 2);
    };
    for (int b = 0; b < c.beams; ++b) {
        const double lo = -c.fovHorizontal / 2 + b * c.beamSpacing(), hi = lo + c.beamSpacing();
        const double e = beamEnergy(r.frame, static_cast<size_t>(b));
        if (b <= 158) {
            EXPECT_NEAR(e / expected(lo, hi), 1.0, 0.01) << "beam " << b;
        } else if (b >= 161) {
            EXPECT_EQ(e, 0.0) << "beam " << b;
        }
    }
    // At the edge itself the wall is drawn by whole pixels (a pixel is in
    // when its centre is): beam 159 may lose, or beam 160 gain, at most the
    // half of the edge pixel that lies past the edge.
    const auto& view = r.views[1];
    const double uEdge = std::tan(edge - view.yaw), du = 2 * view.tanHalfWidth / view.width;
    const double halfPixel = 0.5 * (std::atan(uEdge + du) - std::atan(uEdge));
    const double perRadian = expected(edge - c.beamSpacing(), edge) / c.beamSpacing();
    EXPECT_NEAR(beamEnergy(r.frame, 159), expected(edge - c.beamSpacing(), edge), 1.01 * halfPixel * perRadian);
    EXPECT_LE(beamEnergy(r.frame, 160), 1.01 * halfPixel * perRadian);
}

TEST(FlsRender, GBufferHoldsUnclampedRangeCosineAndSurface) {
    sonar::FlsConfig c = demoFls();
    // 15 m ahead: every ray of the 120° × 20° field hits it within 31 m.
    const auto r = renderWorld(world(model("wall", "15.1 0 0 0 0 0", "<box><size>0.2 200 200</size></box>", 0.25)), c,
                               sonarAt(0, 0));
    size_t hits = 0;
    for (size_t i = 0; i < r.views.size(); ++i) {
        const auto& v = r.views[i];
        const auto& g = r.gbuffers[i];
        for (int row = 0; row < v.height; ++row)
            for (int col = 0; col < v.width; ++col) {
                const auto ray = sonar::pixelRay(v, col, row);
                const double dirX = std::cos(ray.elevation) * std::cos(ray.azimuth);
                const float* p = &g.rgba[4 * static_cast<size_t>(row * v.width + col)];
                ASSERT_EQ(p[3], 1.0f);
                EXPECT_NEAR(p[0], 15.0 / dirX, 2e-4 * p[0]) << "view " << i << " px " << col << "," << row;
                EXPECT_NEAR(p[1], dirX, 1e-4);
                EXPECT_EQ(p[2], 0.0f);  // the scene's one surface
                EXPECT_GT(p[0], 1.0f);
                ++hits;
            }
    }
    EXPECT_GT(hits, 0u);
    ASSERT_EQ(r.surfaces.size(), 1u);
    EXPECT_EQ(r.surfaces[0].lambertMu, 0.25);
}

TEST(FlsRender, ImageRowsAndColumnsKeepTheirTrueDirections) {
    // A box up and to starboard must appear only in pixels whose rays point
    // up and to starboard: catches flipped rows, mirrored columns, wrong yaw.
    sonar::FlsConfig c = demoFls();
    c.apertureVertical = deg2rad(40);
    const auto r =
        renderWorld(world(model("box", "15 -4 2.5 0 0 0", "<box><size>1 1 1</size></box>")), c, sonarAt(0, 0));
    size_t hits = 0;
    for (size_t i = 0; i < r.views.size(); ++i)
        for (int row = 0; row < r.views[i].height; ++row)
            for (int col = 0; col < r.views[i].width; ++col)
                if (r.gbuffers[i].rgba[4 * static_cast<size_t>(row * r.views[i].width + col) + 3] > 0) {
                    const auto ray = sonar::pixelRay(r.views[i], col, row);
                    EXPECT_NEAR(rad2deg(ray.azimuth), rad2deg(std::atan2(4, 15)), 3.0);
                    EXPECT_NEAR(rad2deg(ray.elevation), rad2deg(std::atan2(2.5, std::hypot(15, 4))), 3.0);
                    ++hits;
                }
    EXPECT_GT(hits, 10u);
}

TEST(FlsRender, ManyBinsAndManyBeamsLeaveNoHoles) {
    // 1024 beams × 8192 bins (6 mm bins): along every beam, each bin between
    // the first and the last seabed return holds energy.
    sonar::FlsConfig c = demoFls();
    c.beams = 1024;
    c.bins = 8192;
    const auto r = renderWorld(world(kSeabed), c, sonarAt(5, 20));
    for (size_t b = 0; b < r.frame.beams(); b += 7) {
        const int first = firstNonZeroBin(r.frame, b), last = lastNonZeroBin(r.frame, b);
        ASSERT_GT(last, first + 1000) << "beam " << b;
        for (int k = first; k <= last; ++k)
            ASSERT_GT(r.frame.data[b * r.frame.bins() + k], 0.0f) << "beam " << b << " bin " << k;
    }
}

TEST(FlsRender, EnergyIsTheSameWhateverTheBinCount) {
    // The bed lies between 10.0 and 28.8 m, inside 0.5–50 m: one bin holds
    // what 500 or 8192 bins share, to the same render.
    sonar::FlsConfig c = demoFls();
    c.beams = 1;
    c.fovHorizontal = deg2rad(1);
    c.renderSize = sonar::RenderSize{16, 64};
    std::vector<double> totals;
    for (int bins : {1, 500, 8192}) {
        c.bins = bins;
        totals.push_back(beamEnergy(renderWorld(world(kSeabed), c, sonarAt(5, 20)).frame, 0));
    }
    EXPECT_GT(totals[0], 0.0);
    EXPECT_NEAR(totals[1] / totals[0], 1.0, 1e-6);
    EXPECT_NEAR(totals[2] / totals[0], 1.0, 1e-5);
}

TEST(FlsRender, AnEmptySceneGivesAnAllZeroFrameWithoutNaN) {
    const auto r = renderWorld(world(""), demoFls(), sonarAt(5, 20));
    ASSERT_EQ(r.frame.data.size(), 256u * 500u);
    for (float v : r.frame.data) ASSERT_EQ(v, 0.0f);
}

TEST(FlsRender, ALargerTargetOfTheSameMaterialReturnsMoreEnergy) {
    // A Lambertian sphere of radius R at distance d (R ≪ d) returns
    // μ · (2/3) π R² / d²: the mean of cos ψ over its disc is 2/3.
    sonar::FlsConfig c = demoFls();
    auto energy = [&](double radius) {
        const auto r =
            renderWorld(world(model("ball", "20 0 0 0 0 0",
                                    "<sphere><radius>" + std::to_string(radius) + "</radius></sphere>", 0.5)),
                        c, sonarAt(0, 0));
        double e = 0;
        for (float v : r.frame.data) e += v;
        return e;
    };
    const double small = energy(0.5), large = energy(1.0);
    EXPECT_NEAR(small / (0.5 * 2.0 / 3.0 * kPi * 0.25 / 400), 1.0, 0.03);
    EXPECT_NEAR(large / (0.5 * 2.0 / 3.0 * kPi * 1.0 / 400), 1.0, 0.03);
    EXPECT_GT(large, 3.5 * small);
}

TEST(FlsRender, TheSameSceneAndPoseGiveByteIdenticalFrames) {
    const auto a = renderWorld(world(kSeabed), demoFls(), sonarAt(5, 20));
    const auto b = renderWorld(world(kSeabed), demoFls(), sonarAt(5, 20));
    ASSERT_EQ(a.frame.data.size(), b.frame.data.size());
    EXPECT_EQ(0, std::memcmp(a.frame.data.data(), b.frame.data.data(), a.frame.data.size() * sizeof(float)));
}

TEST(FlsRender, FramesAreByteIdenticalWhateverTheNumberOfBinningThreads) {
    // Every term on (speckle and noise draw per tap and per cell), over a seabed and a post:
    // 1, 2, 3 and 7 workers, each owning other beams, give the same bytes.
    sonar::FlsConfig c = demoFls();
    auto& a = c.acoustics;
    a.beamPattern = a.speckle = true;
    a.pulseLength = 200e-6;
    a.noiseFloorDb = -90.0;
    a.gainNoiseDb = 1.0;
    const auto r =
        renderWorld(world(kSeabed + model("post", "12 -2 0 0 0 0",
                                          "<cylinder><radius>0.3</radius><length>4</length></cylinder>", 0.9)),
                    c, sonarAt(5, 20));
    std::vector<float> first;
    for (std::size_t threads : {1u, 2u, 3u, 7u}) {
        sonar::ForwardLookingSonar sonar(c, r.surfaces, threads);
        const auto f = sonar.makeFrame(r.gbuffers, sonarAt(5, 20), 3, 0.0);
        if (first.empty()) first = f.data;
        ASSERT_EQ(f.data.size(), first.size());
        EXPECT_EQ(0, std::memcmp(f.data.data(), first.data(), first.size() * sizeof(float))) << threads << " threads";
    }
    EXPECT_GT(std::accumulate(first.begin(), first.end(), 0.0), 0.0);
}

TEST(FlsRender, FrameCarriesItsGeometryAndMetadata) {
    const auto c = demoFls();
    const Pose pose = sonarAt(5, 20);
    const auto r = renderWorld(world(""), c, pose);
    ASSERT_EQ(r.frame.beams(), 256u);
    ASSERT_EQ(r.frame.bins(), 500u);
    EXPECT_NEAR(r.frame.beamAzimuths.front(), deg2rad(-60 + 120.0 / 512), 1e-6);
    EXPECT_NEAR(r.frame.beamAzimuths.back(), deg2rad(60 - 120.0 / 512), 1e-6);
    EXPECT_NEAR(r.frame.binRanges.front(), 0.5 + 49.5 / 1000, 1e-5);
    EXPECT_NEAR(r.frame.binRanges.back(), 50 - 49.5 / 1000, 1e-5);
    EXPECT_EQ(r.frame.soundSpeed, 1500.0);
    EXPECT_EQ(r.frame.sonarPose, pose);
}

TEST(FlsRender, TheContextReportsARealRendererAndVersion) {
    // Creation refuses a core profile and a null GL_VERSION; what is left
    // must name the renderer and start with a version number.
    const auto& info = context().info();
    EXPECT_FALSE(info.renderer.empty());
    ASSERT_FALSE(info.version.empty());
    EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(info.version[0]))) << info.version;
}

// ---- the Cerqueira simulator's formula (preset cerqueira2016) ------------------------------

namespace {

// The value of the bin at 10.05 m (bins of 0.1 m from 0) of a plate facing
// the sonar, its face at 10.05 m, under the Cerqueira simulator's formula.
double seedBinAt10m(double size, double reflectivity, bool absorption) {
    sonar::FlsConfig c;
    c.fovHorizontal = c.apertureVertical = deg2rad(4.0);  // cos ψ ≥ cos 2.8° = 0.9988 on the plate
    c.beams = 4;
    c.bins = 500;
    c.minRange = 0.0;
    c.maxRange = 50.0;
    c.frequency = 300e3;
    c.acoustics.law = acoustics::EchoLaw::Cerqueira2016;
    c.acoustics.absorption = absorption;
    c.acoustics.water = {25.0, 0.0, 10.0, 8.0};  // the orogen defaults (docs/cerqueira.md §5)
    const std::string plate = "<box><size>0.01 " + std::to_string(size) + " " + std::to_string(size) + "</size></box>";
    const auto r = renderWorld(world(model("plate", "10.055 0 0 0 0 0", plate, reflectivity)), c, sonarAt(0, 0));
    double best = 0;
    for (size_t b = 0; b < r.frame.beams(); ++b) best = std::max(best, double(r.frame.data[b * r.frame.bins() + 100]));
    return best;
}

}  // namespace

TEST(SeedFormula, ABinIsTheMeanSigmoidOfItsPixelsWhateverTheTargetsSize) {
    // sigmoid(x) = 1 / (1 + e^{−18 (x − 2/3)}); intensity = |cos ψ| · reflectance.
    EXPECT_NEAR(seedBinAt10m(0.4, 1.0, false), 1.0 / (1.0 + std::exp(-18.0 / 3.0)), 2e-4);  // 0.99753
    EXPECT_NEAR(seedBinAt10m(0.4, 0.5, false), 1.0 / (1.0 + std::exp(3.0)), 1e-3);          // 0.04743
    // The Cerqueira simulator's defect (e): the mean throws the area away, so a plate of 4× the area is no brighter.
    EXPECT_NEAR(seedBinAt10m(0.2, 1.0, false), seedBinAt10m(0.4, 1.0, false), 2e-4);
    // Its absorption: Ainslie–McColm at 300 kHz, 25 °C, no salt, pH 8: 0.00201 Np/m (docs/cerqueira.md §5),
    // so the intensity at 10.05 m is e^{−2 · 0.00201 · 10.05} = 0.9604.
    const double x = std::exp(-2 * 0.00201 * 10.05);
    EXPECT_NEAR(seedBinAt10m(0.4, 1.0, true), 1.0 / (1.0 + std::exp(-18.0 * (x - 2.0 / 3.0))), 2e-4);
}
