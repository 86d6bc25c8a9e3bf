// Surface multipath on the real renderer, against the image-source method
// worked out by hand (MODEL.md, "Multipath"): a path's range is half its
// length, and its energy in a frame with a 20 log r gain is, relative to
// the direct echo's μ A / r_d² (A the target's area), |R|⁴ (r_d / r')² for
// the ghost (both legs via the surface, r' to the image) and, for the two
// cross paths together, 2 |R|² r_c² / r'², r_c = (r_d + r') / 2 (one leg
// of each length, spreading 1 / (r_d² r'²), the gain r_c²).
#include <cmath>

#include <gtest/gtest.h>

#include "acoustics/decibels.hpp"
#include "acoustics/image_source.hpp"
#include "acoustics/surface_backscatter.hpp"
#include "daemon/run_config.hpp"
#include "render_support.hpp"
#include "sonar/beam_lut.hpp"
#include "sonar/mbes/mbes_kind.hpp"
#include "sonar/sonar_model.hpp"
#include "sonar/sss/sss_config.hpp"

using namespace sonarsim;
using namespace sonarsim::test;

namespace {

double energyIn(const sonar::SonarFrame& f, double r0, double r1) {
    double e = 0;
    for (std::size_t b = 0; b < f.beams(); ++b)
        for (std::size_t k = 0; k < f.bins(); ++k)
            if (f.binRanges[k] >= r0 && f.binRanges[k] < r1) e += f.data[b * f.bins() + k];
    return e;
}

// Sand, as the built-in material gives it.
acoustics::AcousticConfig::SeabedPlane sandAt(double z) { return {z, "sand", 1900.0, 1650.0, 0.0}; }

// A frame less another of the same shape, bin by bin.
sonar::SonarFrame minus(sonar::SonarFrame a, const sonar::SonarFrame& b) {
    for (std::size_t k = 0; k < a.data.size(); ++k) a.data[k] -= b.data[k];
    return a;
}

// A side-scan tilted 20° down with a 50° hard-cut fan (depressions −5° to
// 45°), 800 bins to 40 m, and the flat seabed 12 m deep it looks at.
sonar::SssConfig sideScan() {
    sonar::SssConfig s;
    s.tilt = deg2rad(20);
    s.verticalBeamwidth = deg2rad(50);
    s.bins = 800;
    s.maxRange = 40;
    return s;
}
const std::string kSeabed12 =
    world(model("seabed", "0 0 -12 0 0 0", "<plane><normal>0 0 1</normal><size>400 400</size></plane>", 0.3));

}  // namespace

TEST(Multipath, APointTargetUnderTheSurfaceHasItsGhostAndCrossPathsWhereTheImageSays) {
    // The sonar level 2 m deep, a 5 cm sphere 5 m deep 20 m ahead: its image
    // is 5 m above the surface.
    const double rd = std::hypot(20.0, 3.0), rm = std::hypot(20.0, 7.0), rc = 0.5 * (rd + rm);
    sonar::FlsConfig c = squareFls(10, 8, 1000, 0.5, 25.5);  // 2.5 cm bins
    c.apertureVertical = deg2rad(50);
    c.frequency = 100e3;
    c.acoustics.surfaceZ = 0.0;
    c.acoustics.surfaceRoughness = 0.0025;
    c.acoustics.multipathOrder = 1;
    const std::string sdf = world(model("target", "20 0 -5 0 0 0", "<sphere><radius>0.05</radius></sphere>"));
    const Pose pose(0, 0, -2, 0, 0, 0);
    const Rendered r = renderWorld(sdf, c, pose);
    sonar::FlsConfig off = c;
    off.acoustics.multipathOrder = 0;
    const Rendered direct = renderWorld(sdf, off, pose);

    // Each echo spans the sphere's front, from its range less the radius to its range.
    const double bin = r.frame.binLength;
    const auto echo = [&](const sonar::SonarFrame& f, double range) {
        return energyIn(f, range - 0.05 - bin, range + bin);
    };
    const double ed = echo(direct.frame, rd);
    ASSERT_GT(ed, 0.0);
    EXPECT_NEAR(echo(r.frame, rd) / ed, 1.0, 1e-6);  // the direct echo is untouched
    // Where each path's echo starts: within a bin of its range less the radius.
    const auto firstAfter = [&](double from) {
        for (std::size_t k = 0; k < r.frame.bins(); ++k)
            if (r.frame.binRanges[k] > from &&
                energyIn(r.frame, r.frame.binRanges[k] - bin / 2, r.frame.binRanges[k] + bin / 2) > 0)
                return double(r.frame.binRanges[k]);
        return -1.0;
    };
    EXPECT_NEAR(firstAfter(rd + 0.1), rc - 0.05, bin);
    EXPECT_NEAR(firstAfter(rc + 0.1), rm - 0.05, bin);
    // Energies: the reflection at the image ray's grazing angle, sin θ = 7 / r'.
    const double R = acoustics::surfaceReflection(100e3, c.soundSpeed, 0.0025, 7.0 / rm);
    EXPECT_NEAR(echo(r.frame, rm) / ed, std::pow(R, 4) * rd * rd / (rm * rm), 0.05 * std::pow(R, 4));
    EXPECT_NEAR(echo(r.frame, rc) / ed, 2 * R * R * rc * rc / (rm * rm), 0.05 * 2 * R * R);
    EXPECT_LT(R, 0.9);  // the roughness is seen
}

TEST(Multipath, ASideScanOverAFlatSeabedShowsTheSurfaceMultipleAtTheCrossPathsRange) {
    // A side-scan 2 m deep over a seabed 12 m deep (altitude 10 m), tilted
    // 20° down with a 50° hard-cut fan: depressions −5° to 45°. The seabed's
    // image lies 12 m above the surface, 14 m above the sonar, always above
    // the fan here; the cross path of the seabed's nearest point (depression
    // 45°: 10 m out, r_d = 14.14 m, r' = √(10² + 14²) = 17.20 m) comes first,
    // at their mean, 15.67 m.
    const sonar::SssConfig s = sideScan();
    sonar::FlsConfig base;
    base.acoustics.surfaceZ = 0.0;
    base.acoustics.multipathOrder = 1;
    const std::string& sdf = kSeabed12;
    sonar::FlsConfig off = base;
    off.acoustics.multipathOrder = 0;
    const Pose pose(0, 0, -2, 0, 0, 0);
    const Rendered with =
        renderWorld(sdf, sonar::channelConfig(s, base), sonar::channelPose(pose, s, sonar::SssChannel::Starboard));
    const Rendered without =
        renderWorld(sdf, sonar::channelConfig(s, off), sonar::channelPose(pose, s, sonar::SssChannel::Starboard));
    const double rd = 10 / std::sin(deg2rad(45)), rm = std::hypot(10.0, 14.0);
    const double bin = s.binLength();
    EXPECT_NEAR(with.frame.binRanges[firstBinAbove(without.frame, 0, 0.0f)], rd, bin);
    const sonar::SonarFrame extra = minus(with.frame, without.frame);
    const int k = firstBinAbove(extra, 0, 1e-9f);
    ASSERT_GE(k, 0);
    EXPECT_NEAR(extra.binRanges[k], 0.5 * (rd + rm), bin);
    // Before it the frames are the same bytes.
    for (int j = 0; j < k; ++j) EXPECT_EQ(with.frame.data[j], without.frame.data[j]) << j;
}

TEST(Multipath, ASideScanSeesTheSeabedAgainAfterARoundTripOfTheWaterColumn) {
    // The side-scan above, 2 m deep over a seabed 12 m deep. Off the seabed
    // then the surface, the seabed's image lies 2 · 12 m lower, 34 m under
    // the sonar. The nearest seabed point in the fan (depression 45°, 10 m
    // out) is seen directly at r_d = 14.14 m and at r'' = √(10² + 34²) =
    // 35.44 m through that image: its path out one way and back the other
    // (sonar → seabed → surface → seabed → sonar) comes first, at their mean,
    // 24.79 m. The image itself lies below the fan's edge until 34 m out.
    const sonar::SssConfig s = sideScan();
    sonar::FlsConfig surfaceOnly;
    surfaceOnly.acoustics.surfaceZ = 0.0;
    surfaceOnly.acoustics.multipathOrder = 1;
    surfaceOnly.acoustics.seabed = sandAt(-12.0);
    sonar::FlsConfig both = surfaceOnly;
    both.acoustics.multipathOrder = 2;
    const std::string& sdf = kSeabed12;
    const Pose pose = sonar::channelPose(Pose(0, 0, -2, 0, 0, 0), s, sonar::SssChannel::Starboard);
    const Rendered one = renderWorld(sdf, sonar::channelConfig(s, surfaceOnly), pose);
    const Rendered two = renderWorld(sdf, sonar::channelConfig(s, both), pose);
    const sonar::SonarFrame extra = minus(two.frame, one.frame);
    const int k = firstBinAbove(extra, 0, 1e-9f);
    ASSERT_GE(k, 0);
    const double rd = std::hypot(10.0, 10.0), rb = std::hypot(10.0, 34.0);
    EXPECT_NEAR(extra.binRanges[k], 0.5 * (rd + rb), s.binLength());
    for (int j = 0; j < k; ++j) EXPECT_EQ(two.frame.data[j], one.frame.data[j]) << j;
    // Nothing is taken away: every path adds energy.
    for (float e : extra.data) EXPECT_GE(e, 0.0f);
    // The views drawn through that image see a plane 34 m under the sonar:
    // each pixel at 34 / sin(its depression).
    const std::size_t views = two.views.size();
    ASSERT_EQ(two.gbuffers.size(), 3 * views);  // direct, off the surface, off the seabed then the surface
    std::size_t hits = 0;
    for (std::size_t v = 0; v < views; ++v) {
        const render::GBuffer& g = two.gbuffers[2 * views + v];
        for (int row = 0; row < g.height; ++row)
            for (int col = 0; col < g.width; ++col) {
                const float* px = &g.rgba[4 * (std::size_t(row) * g.width + col)];
                if (px[3] == 0.0f) continue;
                const sonar::PixelRay ray = sonar::pixelRay(two.views[v], col, row);
                const Vec3 d(std::cos(ray.elevation) * std::cos(ray.azimuth),
                             -std::cos(ray.elevation) * std::sin(ray.azimuth), std::sin(ray.elevation));
                const double down = -pose.Rot().RotateVector(d).Z();
                ASSERT_GT(down, 0.0);
                EXPECT_NEAR(px[0], 34.0 / down, 1e-4 * px[0]) << "view " << v << " pixel " << col << "," << row;
                ++hits;
            }
    }
    EXPECT_GT(hits, 100u);
}

TEST(Multipath, AMultibeamSeesTheSecondBottomEchoAtAltitudePlusDepth) {
    // An MBES 10 m over a flat seabed, 2 m under the surface (water 12 m
    // deep). The seabed's image off the seabed then the surface lies 34 m
    // under the sonar. Beam φ from nadir sees the seabed at r_d = 10 / cos φ
    // and its image, 10 tan φ out, at r'' = √((10 tan φ)² + 34²); the path
    // out one way and back the other is at (r_d + r'') / 2: at nadir the
    // classic second bottom echo, altitude plus depth, 22 m.
    sonar::SonarSpec spec = sonar::mbesKind().defaults();
    spec.fls.acoustics.surfaceZ = 12.0;
    spec.fls.acoustics.seabed = sandAt(0.0);
    sonar::SonarSpec surfaceOnly = spec;
    surfaceOnly.fls.acoustics.multipathOrder = 1;
    spec.fls.acoustics.multipathOrder = 2;
    TempDir dir;
    const scene::Scene scene = scene::loadSdfWorld(
        dir.write("world.sdf",
                  world(model("seabed", "0 0 0 0 0 0", "<plane><normal>0 0 1</normal><size>2000 2000</size></plane>"))),
        scene::ResourceResolver());
    const auto ping = [&](const sonar::SonarSpec& sp) {
        const auto m = sonar::makeSonarModel(sp, {context(), scene, daemon::defaultShaderDir()});
        sonar::StageTimings t;
        return m->render(Pose(0, 0, 10, 0, 0, 0), 0.0)(t);
    };
    const sonar::SonarFrame one = ping(surfaceOnly);
    const sonar::SonarFrame extra = minus(ping(spec), one);
    const auto cross = [](double phi) { return 0.5 * (10.0 / std::cos(phi) + std::hypot(10.0 * std::tan(phi), 34.0)); };
    const double halfBeam = 0.5 * spec.fls.beamSpacing();
    int checked = 0;
    for (std::size_t b = 0; b < extra.beams(); b += 15) {
        const double phi = extra.beamAzimuths[b];
        if (std::abs(phi) > deg2rad(60)) continue;  // the far beams' paths reach past the seabed's test area
        const int k = firstBinAbove(extra, b, 1e-12f);
        ASSERT_GE(k, 0) << "beam " << b;
        // The first pixel of a beam is the one nearest nadir, up to half a beam away.
        const double spread = std::abs(cross(phi) - cross(std::abs(phi) - halfBeam));
        EXPECT_NEAR(extra.binRanges[k], cross(phi), extra.binLength + spread) << "beam " << b;
        ++checked;
    }
    EXPECT_GE(checked, 10);
    // At nadir, received from the seabed itself: out off the seabed and the
    // surface, back direct, at 22 m. Received from its image, 34 m away: out
    // direct, also at 22 m; out off the surface (14 m), at 24 m; and out as
    // back, the ghost seabed at 34 m. A patch seen through solid angle dΩ
    // returns σ dΩ / cos ψ after the 20 log r gain when both legs are the
    // same; with legs r_out and r_back, the gain at r_c = (r_out + r_back)/2,
    // (r_c / r_out)² of that. And |R_b|² for each leg by the seabed, sand's
    // at normal incidence 0.341055² (the surface is flat).
    const std::size_t nadir = extra.beams() / 2;
    const double rb2 = 0.341055 * 0.341055;
    sonar::SonarFrame nadirOnly = extra;
    for (std::size_t b = 0; b < nadirOnly.beams(); ++b)
        if (b != nadir) std::fill_n(nadirOnly.data.begin() + long(b * nadirOnly.bins()), nadirOnly.bins(), 0.0f);
    const auto at = [&](double r) {
        return energyIn(nadirOnly, r - 3 * nadirOnly.binLength, r + 3 * nadirOnly.binLength);
    };
    const int first = firstBinAbove(nadirOnly, nadir, 1e-12f);
    ASSERT_GE(first, 0);
    EXPECT_NEAR(nadirOnly.binRanges[first], 22.0, 1.5 * nadirOnly.binLength);
    ASSERT_GT(at(22.0), 0.0);
    const double e22 = rb2 * (std::pow(22.0 / 34, 2) + std::pow(22.0 / 10, 2)), e24 = rb2 * std::pow(24.0 / 14, 2),
                 e34 = rb2 * rb2;
    EXPECT_NEAR(at(24.0) / at(22.0), e24 / e22, 0.05 * e24 / e22);
    EXPECT_NEAR(at(34.0) / at(24.0), e34 / e24, 0.05 * e34 / e24);
    // Nothing else.
    EXPECT_NEAR(at(22.0) + at(24.0) + at(34.0), energyIn(nadirOnly, 0.0, 1e9), 1e-9 * at(22.0));
}

TEST(Reverberation, TheMeanVolumeBackgroundPerBinIsSvOmegaDeltaROverAHundredSpeckledPings) {
    // Empty water, S_v = −70 dB: each bin's mean energy is s_v Ω Δr
    // (MODEL.md, "Reverberation"), Ω = Δφ · 2 sin(aperture / 2) for a hard-cut beam.
    sonar::FlsConfig c = squareFls(30, 16, 200, 1.0, 21.0);  // 10 cm bins
    c.acoustics.volumeScatteringDb = -70.0;
    c.acoustics.speckle = true;
    TempDir dir;
    const scene::Scene scene = scene::loadSdfWorld(dir.write("w.sdf", world("")), scene::ResourceResolver());
    sonar::FlsPipeline pipeline(context(), scene, daemon::defaultShaderDir(), c);
    double sum = 0;
    std::size_t n = 0;
    std::vector<float> first;
    for (int ping = 0; ping < 100; ++ping) {
        const sonar::SonarFrame f = pipeline.ping(Pose(), ping * 0.1);
        if (ping == 0) first = f.data;
        if (ping == 1) EXPECT_NE(f.data, first);  // the volume's speckle changes from ping to ping
        for (float v : f.data) sum += v;
        n += f.data.size();
    }
    const double expected = 1e-7 * c.beamSpacing() * 2 * std::sin(c.apertureVertical / 2) * c.binLength();
    EXPECT_NEAR(sum / n / expected, 1.0, 0.05);
}

namespace {
// Each bin's energy summed over every beam.
std::vector<double> acrossBeams(const sonar::SonarFrame& f) {
    std::vector<double> e(f.bins(), 0.0);
    for (std::size_t b = 0; b < f.beams(); ++b)
        for (std::size_t k = 0; k < f.bins(); ++k) e[k] += f.data[b * f.bins() + k];
    return e;
}
}  // namespace

TEST(Reverberation, TheSurfaceEchoIsSigmaDeltaPhiDeltaROverRAndHidesBehindTheScene) {
    // A level FLS 2 m under the surface, 60° × 60°, hard-cut: the surface is
    // in its field from 2 / sin 30° = 4 m on. At range r the surface is met
    // at grazing θ = asin(2 / r); the strip of a bin, Δφ r Δr of surface,
    // returns σ(θ) Δφ Δr / r after the 20 log r gain (MODEL.md,
    // "Reverberation"), σ Chapman–Harris's at 5 m/s and 100 kHz.
    sonar::FlsConfig c = squareFls(60, 32, 400, 1.0, 41.0);  // 10 cm bins
    c.frequency = 100e3;
    c.acoustics.surfaceZ = 0.0;
    c.acoustics.surfaceWindSpeed = 5.0;
    const Pose pose(0, 0, -2, 0, 0, 0);
    const Rendered r = renderWorld(world(""), c, pose);
    const std::vector<double> e = acrossBeams(r.frame);
    const acoustics::ChapmanHarris law(5.0, 100e3);
    const auto closedForm = [&](double r0, double r1) {
        double sum = 0;
        const int n = 4000;
        for (int i = 0; i < n; ++i) {
            const double range = r0 + (i + 0.5) * (r1 - r0) / n;
            sum += acoustics::dbToPowerRatio(law.db(std::asin(2.0 / range))) / range * (r1 - r0) / n;
        }
        return c.fovHorizontal * sum;
    };
    for (double r0 = 6; r0 < 40; r0 += 5) {
        double binned = 0;
        for (std::size_t k = 0; k < e.size(); ++k)
            if (r.frame.binRanges[k] > r0 && r.frame.binRanges[k] < r0 + 5) binned += e[k];
        EXPECT_NEAR(binned / closedForm(r0, r0 + 5), 1.0, 0.01) << r0 << " to " << r0 + 5 << " m";
    }
    // Nothing nearer than where the surface enters the field.
    for (std::size_t k = 0; k < e.size(); ++k)
        if (r.frame.binRanges[k] < 3.9) EXPECT_EQ(e[k], 0.0) << r.frame.binRanges[k];

    // A wall 10 m ahead that rises out of the water hides the surface behind it.
    const std::string wall = world(model("wall", "10 0 -5 0 0 0", "<box><size>0.2 100 30</size></box>"));
    const Rendered hidden = renderWorld(wall, c, pose);
    sonar::FlsConfig calm = c;
    calm.acoustics.surfaceWindSpeed.reset();
    const Rendered wallOnly = renderWorld(wall, calm, pose);
    for (std::size_t k = 0; k < e.size(); ++k)
        if (hidden.frame.binRanges[k] > 14.0)
            for (std::size_t b = 0; b < hidden.frame.beams(); ++b)
                EXPECT_EQ(hidden.frame.data[b * e.size() + k], wallOnly.frame.data[b * e.size() + k]);
    EXPECT_GT(acrossBeams(hidden.frame)[60],
              acrossBeams(wallOnly.frame)[60]);  // 7 m: in front of the wall, the surface
}
