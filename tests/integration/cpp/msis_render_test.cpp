// The mechanical scanning sonar on the real renderer: a 360° scan of the
// demo_msis grid of posts, checked against the post positions.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "render_support.hpp"
#include "sonar/msis/msis_config.hpp"
#include "sonar/msis/scan_schedule.hpp"

using namespace sonarsim;
using namespace sonarsim::test;
using sonar::MsisConfig;
using sonar::ScanSchedule;

// ---- a 360° scan of the grid of posts (scenes/demo_msis) -----------------------

TEST(MsisRender, A360ScanFindsEachNearPostAtItsRangeAndBearing) {
    const MsisConfig m;  // 3° × 35°, 500 bins, 0.5–50 m, 1.8° steps from -180°
    const sonar::FlsConfig beam = sonar::beamConfig(m);
    const scene::Scene scene =
        scene::loadSdfWorld(SONARSIM_SOURCE_DIR "/scenes/demo_msis/world.sdf", scene::ResourceResolver());
    sonar::FlsPipeline pipeline(context(), scene, daemon::defaultShaderDir(), beam);

    // The vehicle at (0, 0, 2.7), the MSIS 0.3 m above it: the sonar at
    // (0, 0, 3) (scenes/demo_msis/README.md). The vehicle is yawed 18° (ten
    // steps) so that the scene is not mirror-symmetric in the sonar frame:
    // a port/starboard mix-up would point the beams between posts.
    const Pose mounted = Pose(0, 0, 2.7, 0, 0, deg2rad(18)) * Pose(0, 0, 0.3, 0, 0, 0);
    const double sonarZ = 3.0, postRadius = 0.15;
    const auto binOf = [&](double r) { return static_cast<int>(std::floor((r - m.minRange) / m.binLength())); };
    // A post's bearing in the sonar frame (before the head turns), positive to starboard.
    const auto bearingOf = [&](double x, double y) {
        const Vec3 v = mounted.Rot().RotateVectorReverse(Vec3(x, y, sonarZ) - mounted.Pos());
        return std::atan2(-v.Y(), v.X());
    };

    ScanSchedule schedule(m);
    const std::uint64_t n = schedule.pingsPerScan();
    ASSERT_EQ(n, 200u);
    std::vector<double> azimuth(n);
    std::vector<int> first(n, -1);
    for (std::uint64_t k = 0; k < n; ++k) {
        const sonar::ScanPing p = schedule.next();
        const sonar::SonarFrame f = pipeline.ping(sonar::headPose(mounted, p.azimuth), p.time);
        ASSERT_EQ(f.beams(), 1u);
        ASSERT_EQ(f.bins(), 500u);
        EXPECT_DOUBLE_EQ(f.timestamp, p.time);
        azimuth[k] = p.azimuth;
        for (size_t b = 0; b < f.bins(); ++b)
            if (f.data[b] > 0) {
                first[k] = static_cast<int>(b);
                break;
            }
    }
    const auto pingNearest = [&](double bearing) {
        std::uint64_t best = 0;
        for (std::uint64_t k = 1; k < n; ++k)
            if (std::abs(sonar::wrapAzimuth(azimuth[k] - bearing)) <
                std::abs(sonar::wrapAzimuth(azimuth[best] - bearing)))
                best = k;
        return best;
    };

    // The 8 posts of the first ring, in the world (ENU).
    const double ring[8][2] = {{4, 0}, {4, 4}, {0, 4}, {-4, 4}, {-4, 0}, {-4, -4}, {0, -4}, {4, -4}};
    for (const auto& post : ring) {
        const double x = post[0], y = post[1];
        const double bearing = bearingOf(x, y);
        const double range = std::hypot(x - mounted.Pos().X(), y - mounted.Pos().Y()) - postRadius;
        const std::string where = "post (" + std::to_string(x) + ", " + std::to_string(y) + ")";

        // The ping that points at the post sees it first, at its range.
        const std::uint64_t k = pingNearest(bearing);
        EXPECT_LE(std::abs(sonar::wrapAzimuth(azimuth[k] - bearing)), m.step / 2 + 1e-9) << where;
        EXPECT_NEAR(first[k], binOf(range), 1) << where << ": ping " << k << " at " << rad2deg(azimuth[k]) << "°";

        // The pings that see it (a first return within 0.3 m of its range)
        // are centred on its bearing, within one step.
        double sum = 0;
        int count = 0;
        for (std::uint64_t j = 0; j < n; ++j) {
            const double d = sonar::wrapAzimuth(azimuth[j] - bearing);
            if (std::abs(d) > deg2rad(10) || first[j] < 0) continue;
            if (first[j] >= binOf(range) - 1 && first[j] <= binOf(range + 0.3)) {
                sum += d;
                ++count;
            }
        }
        if (count == 0) {
            ADD_FAILURE() << where << ": no ping within 10° sees it";
            continue;
        }
        EXPECT_LE(std::abs(sum / count), m.step) << where << ": mean offset " << rad2deg(sum / count) << "°";
        // A 3° beam over a post 2 × asin(0.15 / r) wide: at most 5 pings of 1.8° see it.
        EXPECT_LE(count, 5) << where;
    }

    // Between the posts (12.6° either side of each side post of ring 1) no
    // post lies in the beam: nothing comes back before the second ring
    // (7.85 m), and the first return is the seabed entering the beam's
    // lower edge, at 3 / sin 17.5° = 9.98 m.
    const double seabed = sonarZ / std::sin(m.apertureVertical / 2);
    const double secondRing = 8.0 - postRadius;
    for (const auto& side : {ring[0], ring[2], ring[4], ring[6]})
        for (double offset : {-12.6, 12.6}) {
            const double between = sonar::wrapAzimuth(bearingOf(side[0], side[1]) + deg2rad(offset));
            const std::uint64_t k = pingNearest(between);
            EXPECT_NEAR(rad2deg(azimuth[k]), rad2deg(between), 1e-6);
            EXPECT_GE(first[k], binOf(secondRing)) << "ping " << k << " at " << rad2deg(azimuth[k]) << "°";
            EXPECT_NEAR(first[k], binOf(seabed), 1) << "ping " << k << " at " << rad2deg(azimuth[k]) << "°";
        }
}
