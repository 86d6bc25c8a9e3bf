// The multibeam echo sounder's pings over a flat seabed, a seabed sloped 10°
// and one met at grazing incidence, on the real renderer, against the
// geometry of each beam's ray.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/run_config.hpp"
#include "render_support.hpp"
#include "sonar/mbes/mbes_kind.hpp"
#include "sonar/sonar_model.hpp"

using namespace sonarsim;
using namespace sonarsim::test;

// ---- pings on the renderer ----------------------------------------------------

namespace {

constexpr double kAltitude = 20.0;

// A seabed through the origin, rolled `slopeDeg` about x: z = tan(slope) · y, rising to port.
std::string seabed(double slopeDeg) {
    return model("seabed", "0 0 0 " + std::to_string(deg2rad(slopeDeg)) + " 0 0",
                 "<plane><normal>0 0 1</normal><size>2000 2000</size></plane>");
}

struct Ping {
    sonar::SonarFrame frame;
    sonar::SonarSpec spec;
};

Ping pingOver(const std::string& models, const Pose& sonarPose, sonar::SonarSpec spec) {
    TempDir dir;
    const scene::Scene scene = scene::loadSdfWorld(dir.write("world.sdf", world(models)), scene::ResourceResolver());
    const auto model = sonar::makeSonarModel(spec, {context(), scene, daemon::defaultShaderDir()});
    sonar::StageTimings t;
    return {model->render(sonarPose, 0.0)(t), spec};
}

// Where beam `b`'s centre ray from `sonarPose` meets the seabed z = tan(slope) · y,
// as a depth below the sonar along its −z: r cos θ, r the ray's length. NaN: it never does.
double trueDepth(const Pose& sonarPose, double acrossTrack, double slopeDeg) {
    const Vec3 d = sonarPose.Rot().RotateVector(Vec3(0, -std::sin(acrossTrack), -std::cos(acrossTrack)));
    const Vec3 o = sonarPose.Pos();
    const double t = std::tan(deg2rad(slopeDeg));
    // o.z + r d.z = t (o.y + r d.y)
    const double denom = d.Z() - t * d.Y();
    const double r = (t * o.Y() - o.Z()) / denom;
    return r > 0 ? r * std::cos(acrossTrack) : std::nan("");
}

}  // namespace

TEST(MbesRender, OverAFlatSeabedEveryBeamsDepthIsTheAltitudeWithinABin) {
    const Pose sonarPose(0, 0, kAltitude, 0, 0, 0);
    const Ping p = pingOver(seabed(0), sonarPose, sonar::mbesKind().defaults());
    const auto& f = p.frame;
    ASSERT_EQ(f.beams(), 256u);
    ASSERT_EQ(f.bottomDepths.size(), 256u);
    ASSERT_EQ(f.firstReturns.size(), 256u);
    // The beams span the swath across the track, port (−) to starboard (+).
    EXPECT_NEAR(f.beamAzimuths.front(), -deg2rad(65.0) + deg2rad(130.0) / 512, 1e-5);
    EXPECT_NEAR(f.beamAzimuths.back(), deg2rad(65.0) - deg2rad(130.0) / 512, 1e-5);
    for (std::size_t b = 0; b < f.beams(); ++b) {
        EXPECT_NEAR(f.bottomDepths[b], kAltitude, f.binLength) << "beam " << b;
        EXPECT_NEAR(f.firstReturns[b].range, kAltitude / std::cos(f.beamAzimuths[b]),
                    f.binLength / std::cos(f.beamAzimuths[b]))
            << "beam " << b;
        EXPECT_GT(f.firstReturns[b].confidence, 0.5) << "beam " << b;
    }
    // The frame is the fan's: its x axis at nadir.
    const Vec3 nadir = f.sonarPose.Rot().RotateVector(Vec3(1, 0, 0));
    EXPECT_NEAR(nadir.Z(), -1.0, 1e-9);
}

TEST(MbesRender, OverASeabedSloped10DegreesTheDepthsFollowTheSlope) {
    const Pose sonarPose(0, 0, kAltitude, 0, 0, 0);
    const Ping p = pingOver(seabed(10), sonarPose, sonar::mbesKind().defaults());
    const auto& f = p.frame;
    ASSERT_EQ(f.bottomDepths.size(), 256u);
    // Shallower to port (rising seabed), deeper to starboard: from 20 / (cos θ − tan 10° sin θ) · cos θ,
    // 14.7 m at the port edge beam to 31.9 m at the starboard one.
    for (std::size_t b = 0; b < f.beams(); ++b) {
        const double want = trueDepth(sonarPose, f.beamAzimuths[b], 10.0);
        EXPECT_NEAR(f.bottomDepths[b], want, f.binLength) << "beam " << b;
        EXPECT_GT(f.firstReturns[b].confidence, 0.3) << "beam " << b;
    }
    EXPECT_LT(f.bottomDepths.front(), 15.0);
    EXPECT_GT(f.bottomDepths.back(), 31.5);
}

TEST(MbesRender, OuterBeamsAtGrazingIncidenceAreFoundOrHaveLowQualityNeverAWrongDepthWithHighQuality) {
    // 5 m up, rolled 20° starboard side down: the starboard beams meet the
    // seabed up to 85° from the vertical (57 m away), past it they never do;
    // the port ones no further than 45°.
    const Pose sonarPose(0, 0, 5.0, deg2rad(20.0), 0, 0);
    const Ping p = pingOver(seabed(0), sonarPose, sonar::mbesKind().defaults());
    const auto& f = p.frame;
    int trusted = 0, grazing = 0;
    for (std::size_t b = 0; b < f.beams(); ++b) {
        const double want = trueDepth(sonarPose, f.beamAzimuths[b], 0.0);
        const float quality = f.firstReturns[b].confidence;
        const Vec3 d =
            sonarPose.Rot().RotateVector(Vec3(0, -std::sin(f.beamAzimuths[b]), -std::cos(f.beamAzimuths[b])));
        const double fromVertical = rad2deg(std::acos(-d.Z()));
        if (fromVertical > 75.0) ++grazing;
        if (quality >= 0.5) {
            ++trusted;
            EXPECT_NEAR(f.bottomDepths[b], want, f.binLength)
                << "beam " << b << " at " << fromVertical << " deg from the vertical, quality " << quality;
        }
        if (fromVertical < 45.0) {
            EXPECT_GE(quality, 0.5) << "beam " << b << " is an inner one";
        }
    }
    EXPECT_GT(grazing, 10);
    EXPECT_GT(trusted, 128);
}
