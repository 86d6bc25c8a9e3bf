// Config validation: every bad field is refused with its name.
#include <gtest/gtest.h>

#include <cmath>

#include "daemon/run_config.hpp"
#include "test_support.hpp"

using namespace sonarsim;
using sonar::ConfigError;

namespace {

std::string errorOf(const sonar::FlsConfig& c) {
    try {
        sonar::validate(c);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

std::string yamlError(const std::string& text) {
    test::TempDir dir;
    daemon::RunConfig c;
    try {
        daemon::loadConfigFile(dir.write("c.yaml", text), c);
        daemon::validate(c);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(RunConfig, TheDefaultsAreValid) { EXPECT_EQ(errorOf(sonar::FlsConfig{}), ""); }

TEST(RunConfig, EachInvalidSonarFieldIsNamed) {
    const std::pair<std::function<void(sonar::FlsConfig&)>, std::string> cases[] = {
        {[](auto& c) { c.bins = 0; }, "bins: must be within [1, 16384], got 0"},
        {[](auto& c) { c.bins = 20000; }, "bins:"},
        {[](auto& c) { c.beams = 0; }, "beams:"},
        {[](auto& c) { c.minRange = -1; }, "min_range:"},
        {[](auto& c) { c.maxRange = -5; }, "max_range:"},
        {[](auto& c) { c.maxRange = c.minRange; }, "max_range:"},
        {[](auto& c) { c.fovHorizontal = NAN; }, "fov_deg:"},
        {[](auto& c) { c.fovHorizontal = deg2rad(400); }, "fov_deg:"},
        {[](auto& c) { c.apertureVertical = 0; }, "aperture_deg:"},
        {[](auto& c) { c.soundSpeed = 340; }, "sound_speed:"},
        {[](auto& c) { c.renderSize = sonar::RenderSize{0, 10}; }, "render_size:"},
    };
    for (const auto& [breakIt, message] : cases) {
        sonar::FlsConfig c;
        breakIt(c);
        EXPECT_EQ(errorOf(c).rfind(message, 0), 0u) << errorOf(c);
    }
}

TEST(RunConfig, TheDemoConfigLoads) {
    daemon::RunConfig c;
    daemon::loadConfigFile(daemon::demoConfigPath(), c);
    EXPECT_NO_THROW(daemon::validate(c));
    EXPECT_EQ(c.sonar.beams, 256);
    EXPECT_EQ(c.sonar.bins, 500);
    EXPECT_NEAR(c.sonar.fovHorizontal, deg2rad(120), 1e-12);
    EXPECT_TRUE(std::filesystem::is_regular_file(c.scene));
    // Tilted 20° down: the sonar's forward axis points 20° below horizontal.
    const Vec3 forward = c.sonarPose().Rot().RotateVector(Vec3::UnitX);
    EXPECT_NEAR(std::asin(-forward.Z()), deg2rad(20), 1e-9);
}

TEST(RunConfig, BadYamlIsRefusedWithTheKeyAndFile) {
    EXPECT_NE(yamlError("sonar: {bins: 0}\nscene: x.sdf\n").find("bins: must be within"), std::string::npos);
    EXPECT_NE(yamlError("sonar: {bins: many}\n").find("sonar.bins: expected a whole number"), std::string::npos);
    EXPECT_NE(yamlError("sonar: {colour: red}\n").find("sonar.colour: unknown key"), std::string::npos);
    EXPECT_NE(yamlError("speed: 3\n").find("speed: unknown key"), std::string::npos);
    EXPECT_NE(yamlError("sonar: [1, 2\n").find("invalid YAML"), std::string::npos);
    EXPECT_NE(yamlError("scene: x.sdf\nvehicle_pose: {xyz: [0, 0, .nan]}\n").find("vehicle_pose: must be finite"), std::string::npos);
    EXPECT_NE(yamlError("sonar: {type: sss}\n").find("sonar.type: only 'fls'"), std::string::npos);
    EXPECT_NE(yamlError("sonar: {mount: {xyz: [1, 2]}}\n").find("sonar.mount.xyz: expected a list of 3 numbers"), std::string::npos);
    daemon::RunConfig c;
    try {
        daemon::loadConfigFile("/nonexistent/c.yaml", c);
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_STREQ(e.what(), "config file not found: /nonexistent/c.yaml");
    }
}

TEST(RunConfig, PosesParseInMetresAndDegrees) {
    const Pose p = daemon::parsePose("1,2,3,0,90,0", "--pose");
    EXPECT_EQ(p.Pos(), Vec3(1, 2, 3));
    EXPECT_NEAR(p.Rot().Pitch(), kPi / 2, 1e-9);
    EXPECT_THROW(daemon::parsePose("1,2,3", "--pose"), ConfigError);
    EXPECT_THROW(daemon::parsePose("1,2,3,0,0,x", "--pose"), ConfigError);
    daemon::RunConfig c;
    c.scene = "x.sdf";
    c.vehiclePose = daemon::parsePose("nan,0,0,0,0,0", "--pose");
    EXPECT_THROW(daemon::validate(c), ConfigError);
}
