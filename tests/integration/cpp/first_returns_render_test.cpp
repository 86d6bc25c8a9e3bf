// Each beam's first return on the real renderer: a wall whose range follows
// from geometry. The rule itself is tested in server/src/sonar/first_returns_test.cpp.
#include <cmath>

#include <gtest/gtest.h>

#include "render_support.hpp"
#include "sonar/sonar_model.hpp"

using namespace sonarsim;
using namespace sonarsim::test;

TEST(FirstReturns, AnFlsFrameCarriesEachBeamsRangeToAWall) {
    TempDir dir;
    const auto file =
        dir.write("world.sdf", world(model("wall", "10.1 0 0 0 0 0", "<box><size>0.2 40 40</size></box>")));
    const scene::Scene scene = scene::loadSdfWorld(file, scene::ResourceResolver());
    sonar::SonarSpec spec;
    spec.fls = squareFls(20, 16, 400, 1.0, 21.0);  // 5 cm bins
    const auto model = sonar::makeSonarModel(spec, {context(), scene, daemon::defaultShaderDir()});
    sonar::StageTimings t;
    const sonar::SonarFrame frame = model->render(Pose(), 0.0)(t);
    ASSERT_EQ(frame.firstReturns.size(), 16u);
    const double halfBeam = deg2rad(20.0) / 16 / 2;
    for (std::size_t b = 0; b < 16; ++b) {
        const double nearest = std::max(0.0, std::abs(double(frame.beamAzimuths[b])) - halfBeam);
        const double expected = 10.0 / std::cos(nearest);
        const auto& r = frame.firstReturns[b];
        EXPECT_NEAR(r.range, expected, 2 * 0.05) << b;
        EXPECT_GT(r.confidence, 0.5f) << b;
        EXPECT_GT(r.intensity, 0.0f) << b;
        EXPECT_LE(r.intensity, *std::max_element(frame.data.begin() + std::ptrdiff_t(b * 400),
                                                 frame.data.begin() + std::ptrdiff_t((b + 1) * 400)))
            << b;
    }
}
