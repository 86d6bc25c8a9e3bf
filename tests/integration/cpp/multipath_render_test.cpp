// Surface multipath on the real renderer, against the image-source method
// worked out by hand (MODEL.md, "Multipath"): a path's range is half its
// length, and its energy in a frame with a 20 log r gain is, relative to
// the direct echo's μ A / r_d² (A the target's area), |R|⁴ (r_d / r')² for
// the ghost (both legs via the surface, r' to the image) and, for the two
// cross paths together, 2 |R|² r_c² / r'², r_c = (r_d + r') / 2 (one leg
// of each length, spreading 1 / (r_d² r'²), the gain r_c²).
#include <cmath>

#include <gtest/gtest.h>

#include "acoustics/image_source.hpp"
#include "render_support.hpp"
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
    sonar::SssConfig s;
    s.tilt = deg2rad(20);
    s.verticalBeamwidth = deg2rad(50);
    s.bins = 800;
    s.maxRange = 40;
    sonar::FlsConfig base;
    base.acoustics.surfaceZ = 0.0;
    base.acoustics.multipathOrder = 1;
    const std::string sdf =
        world(model("seabed", "0 0 -12 0 0 0", "<plane><normal>0 0 1</normal><size>400 400</size></plane>", 0.3));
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
    sonar::SonarFrame extra = with.frame;
    for (std::size_t k = 0; k < extra.data.size(); ++k) extra.data[k] -= without.frame.data[k];
    const int k = firstBinAbove(extra, 0, 1e-9f);
    ASSERT_GE(k, 0);
    EXPECT_NEAR(extra.binRanges[k], 0.5 * (rd + rm), bin);
    // Before it the frames are the same bytes.
    for (int j = 0; j < k; ++j) EXPECT_EQ(with.frame.data[j], without.frame.data[j]) << j;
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
