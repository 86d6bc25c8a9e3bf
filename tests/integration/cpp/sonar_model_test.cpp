// Each sonar kind behind the one SonarModel interface: what the render
// thread gets from makeSonarModel is, ping for ping, what the kind's own
// functions make from a plain FlsPipeline.
#include "sonar/sonar_model.hpp"

#include <gtest/gtest.h>

#include "render_support.hpp"
#include "sonar/msis/msis_kind.hpp"
#include "sonar/msis/scan_schedule.hpp"
#include "sonar/sss/sss_kind.hpp"

using namespace sonarsim;
using namespace sonarsim::test;

namespace {

const scene::Scene& demoScene() {
    static const scene::Scene scene =
        scene::loadSdfWorld(SONARSIM_SOURCE_DIR "/scenes/demo_fls/world.sdf", scene::ResourceResolver());
    return scene;
}

sonar::RenderResources resources() { return {context(), demoScene(), daemon::defaultShaderDir()}; }

// Over the demo seabed, looking ahead and down; level, for a head that turns all round.
const Pose kSonarPose(0, 0, 5, 0, deg2rad(20), 0);
const Pose kLevel(0, 0, 5, 0, 0, 0);

// The default FLS fan with `beams` beams and `bins` bins over 0.5-20 m.
sonar::FlsConfig fan(int beams, int bins) {
    sonar::FlsConfig c;
    c.beams = beams;
    c.bins = bins;
    c.minRange = 0.5;
    c.maxRange = 20.0;
    return c;
}

sonar::SonarFrame finish(const sonar::SonarModel::Finish& f) {
    sonar::StageTimings t;
    return f(t);
}

sonar::SonarSpec msisSpec() {
    sonar::MsisConfig m;
    m.bins = 200;
    m.maxRange = 20.0;
    m.step = deg2rad(30.0);
    return sonar::msisSpec(m);
}

void expectSameFrame(const sonar::SonarFrame& a, const sonar::SonarFrame& b) {
    EXPECT_EQ(a.data, b.data);
    EXPECT_EQ(a.beamAzimuths, b.beamAzimuths);
    EXPECT_EQ(a.bins(), b.bins());
}

}  // namespace

TEST(SonarModel, AnFlsPingsAsItsPipeline) {
    sonar::SonarSpec spec;
    spec.fls = fan(64, 200);
    const auto model = sonar::makeSonarModel(spec, resources());
    const sonar::SonarFrame frame = finish(model->render(kSonarPose, 1.5));
    sonar::FlsPipeline plain(context(), demoScene(), daemon::defaultShaderDir(), spec.fls);
    expectSameFrame(frame, plain.ping(kSonarPose, 1.5));
    EXPECT_EQ(frame.timestamp, 1.5);
    ASSERT_EQ(frame.beams(), 64u);
    EXPECT_GT(beamEnergy(frame, 32), 0.0);  // the seabed ahead echoes
}

TEST(SonarModel, AnMsisPingsWhereItsScanPointsAndReportsTheHeadAngle) {
    const sonar::SonarSpec spec = msisSpec();
    const auto model = sonar::makeSonarModel(spec, resources());
    sonar::ScanSchedule scan(sonar::msisConfig(spec));
    sonar::FlsPipeline plain(context(), demoScene(), daemon::defaultShaderDir(), spec.fls);
    for (int k = 0; k < 3; ++k) {
        const sonar::SonarFrame frame = finish(model->render(kLevel, 0.0));
        const double azimuth = scan.next().azimuth;  // -180°, -150°, -120°
        EXPECT_NEAR(azimuth, deg2rad(-180.0 + 30.0 * k), 1e-12);
        ASSERT_EQ(frame.beams(), 1u);
        EXPECT_FLOAT_EQ(frame.beamAzimuths[0], float(azimuth));
        EXPECT_EQ(frame.data, plain.ping(sonar::headPose(kLevel, azimuth), 0.0).data) << k;
        EXPECT_GT(beamEnergy(frame, 0), 0.0) << k;
        // The frame is at the mount, not at the turned head.
        EXPECT_EQ(frame.sonarPose, kLevel);
    }
}

TEST(SonarModel, AnMsisKeepsItsHeadWhereItIsUnlessTheScanRestarts) {
    sonar::SonarSpec spec = msisSpec();
    const auto model = sonar::makeSonarModel(spec, resources());
    for (int k = 0; k < 2; ++k) finish(model->render(kLevel, 0.0));
    spec.fls.gainDb = 6.0;  // a change that is not of the scan
    model->configure(spec, false);
    EXPECT_FLOAT_EQ(finish(model->render(kLevel, 0.0)).beamAzimuths[0], float(deg2rad(-120.0)));
    model->configure(spec, true);
    EXPECT_FLOAT_EQ(finish(model->render(kLevel, 0.0)).beamAzimuths[0], float(deg2rad(-180.0)));
}

TEST(SonarModel, AnSssPutsPortThenStarboardInOneFrame) {
    sonar::SssConfig side;
    side.bins = 300;
    side.maxRange = 30.0;
    const sonar::SonarSpec spec = sonar::sssSpec(side);
    const sonar::SonarFrame frame = finish(sonar::makeSonarModel(spec, resources())->render(kLevel, 0.0));
    ASSERT_EQ(frame.beams(), 2u);
    EXPECT_FLOAT_EQ(frame.beamAzimuths[0], float(-kPi / 2));
    EXPECT_FLOAT_EQ(frame.beamAzimuths[1], float(kPi / 2));
    sonar::FlsPipeline plain(context(), demoScene(), daemon::defaultShaderDir(), spec.fls);
    const auto channel = [&](sonar::SssChannel c) { return plain.ping(sonar::channelPose(kLevel, side, c), 0.0).data; };
    const std::vector<float> port = channel(sonar::SssChannel::Port);
    const std::vector<float> starboard = channel(sonar::SssChannel::Starboard);
    EXPECT_EQ(std::vector<float>(frame.data.begin(), frame.data.begin() + 300), port);
    EXPECT_EQ(std::vector<float>(frame.data.begin() + 300, frame.data.end()), starboard);
}

TEST(SonarModel, AConfigThatCannotBeBuiltLeavesTheModelAsItWas) {
    sonar::SonarSpec spec;
    spec.fls = fan(32, 100);
    const auto model = sonar::makeSonarModel(spec, resources());
    const sonar::SonarFrame before = finish(model->render(kSonarPose, 0.0));
    sonar::SonarSpec bad = spec;
    bad.fls.beams = 0;  // a new geometry, which the pipeline refuses
    EXPECT_THROW(model->configure(bad, false), sonar::ConfigError);
    expectSameFrame(finish(model->render(kSonarPose, 0.0)), before);
}
