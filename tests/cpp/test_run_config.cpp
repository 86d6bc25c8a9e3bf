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

// The error for a config file holding `text`, with the file's path replaced by FILE.
std::string yamlError(const std::string& text) {
    test::TempDir dir;
    const auto file = dir.write("c.yaml", text);
    daemon::RunConfig c;
    try {
        daemon::loadConfigFile(file, c);
        daemon::validate(c);
    } catch (const ConfigError& e) {
        std::string msg = e.what();
        if (msg.rfind(file.string(), 0) == 0) msg = "FILE" + msg.substr(file.string().size());
        return msg;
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
    // Ranges are checked after the command line is merged in (by the CLI,
    // which then names the file; see test_cli.py).
    EXPECT_EQ(yamlError("sonar: {bins: 0}\nscene: x.sdf\n"), "bins: must be within [1, 16384], got 0");
    EXPECT_EQ(yamlError("sonar: {bins: many}\n").rfind("FILE: sonar.bins: expected a whole number", 0), 0u);
    EXPECT_EQ(yamlError("sonar: {colour: red}\n"), "FILE: sonar.colour: unknown key");
    EXPECT_EQ(yamlError("speed: 3\n").rfind("FILE: speed: unknown key", 0), 0u);
    EXPECT_EQ(yamlError("sonar: [1, 2\n").rfind("FILE: invalid YAML", 0), 0u);
    EXPECT_EQ(yamlError("scene: [a, b]\n").rfind("FILE: scene: expected a string", 0), 0u);
    EXPECT_EQ(yamlError("gl: vulkan\n").rfind("FILE: gl: unknown backend 'vulkan'", 0), 0u);
    EXPECT_EQ(yamlError("sonar: {type: sss}\n"), "FILE: sonar.type: only 'fls' is supported, got 'sss'");
    EXPECT_EQ(yamlError("sonar: {mount: {xyz: [1, 2]}}\n"), "FILE: sonar.mount.xyz: expected a list of 3 numbers");
    EXPECT_EQ(yamlError("scene: x.sdf\nvehicle_pose: {xyz: [0, 0, .nan]}\n"), "FILE: vehicle_pose: must be finite (got NaN or infinity)");
    daemon::RunConfig c;
    try {
        daemon::loadConfigFile("/nonexistent/c.yaml", c);
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_STREQ(e.what(), "config file not found: /nonexistent/c.yaml");
    }
}

TEST(RunConfig, ResourcePathIsOneFolderOrAList) {
    test::TempDir dir;
    daemon::RunConfig one, two;
    daemon::loadConfigFile(dir.write("one.yaml", "resource_path: models\n"), one);
    daemon::loadConfigFile(dir.write("two.yaml", "resource_path: [a, /abs/b]\n"), two);
    EXPECT_EQ(one.resourcePaths, std::vector<std::filesystem::path>{dir.path() / "models"});
    EXPECT_EQ(two.resourcePaths, (std::vector<std::filesystem::path>{dir.path() / "a", "/abs/b"}));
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
