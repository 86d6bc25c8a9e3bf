#include "acoustics/sound_speed_profile.hpp"

#include <gtest/gtest.h>

#include "acoustics/sound_speed.hpp"
#include "test_support.hpp"

using namespace sonarsim::acoustics;

namespace {
std::string error(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(SoundSpeedProfile, IsLinearBetweenPointsAndConstantBeyond) {
    const auto p = SoundSpeedProfile::fromPoints({{5, 1520}, {15, 1490}, {40, 1490}});
    EXPECT_DOUBLE_EQ(p.speedAt(0), 1520);
    EXPECT_DOUBLE_EQ(p.speedAt(10), 1505);
    EXPECT_DOUBLE_EQ(p.speedAt(12.5), 1497.5);
    EXPECT_DOUBLE_EQ(p.speedAt(100), 1490);
    EXPECT_FALSE(p.isoSpeed());
    EXPECT_TRUE(SoundSpeedProfile::fromPoints({{0, 1500}, {9, 1500}}).isoSpeed());
    EXPECT_DOUBLE_EQ(p.minSpeed(), 1490);
    EXPECT_DOUBLE_EQ(p.maxSpeed(), 1520);
}

TEST(SoundSpeedProfile, TemperatureAndSalinityGoThroughMackenzie) {
    const auto p = SoundSpeedProfile::fromWater({{0, 25, 35}, {1000, 25, 35}});
    // Mackenzie (1981)'s check value at 25 °C, 35 ppt, 1000 m.
    EXPECT_NEAR(p.speedAt(1000), 1550.744, 1e-3);
    EXPECT_DOUBLE_EQ(p.speedAt(0), mackenzieSoundSpeed({25, 35, 0, 8}));
}

TEST(SoundSpeedProfile, ABadProfileNamesThePointAtFault) {
    EXPECT_EQ(error([] {
                  SoundSpeedProfile::fromPoints({{0, 1500}}, "water.profile");
              }),
              "water.profile: needs at least two points, got 1");
    EXPECT_EQ(error([] {
                  SoundSpeedProfile::fromPoints({{0, 1500}, {10, 1500}, {10, 1490}}, "water.profile");
              }),
              "water.profile point 3: depths must increase: 10 m follows 10 m");
    EXPECT_EQ(error([] {
                  SoundSpeedProfile::fromPoints({{0, 1500}, {10, 1250}}, "water.profile");
              }),
              "water.profile point 2: speed must be within [1300, 1800] m/s, got 1250");
    EXPECT_EQ(error([] {
                  SoundSpeedProfile::fromPoints({{-1, 1500}, {10, 1500}}, "p");
              }).rfind("p point 1: depth", 0),
              0u);
    EXPECT_NE(error([] { SoundSpeedProfile::fromPoints({{0, NAN}, {10, 1500}}, "p"); }), "");
    EXPECT_EQ(error([] {
                  SoundSpeedProfile::fromWater({{0, 10, 35}, {10, 60, 35}}, "p");
              }),
              "p point 2: temperature must be within [-2, 40] °C, got 60.000000");
}

TEST(SvpFile, ReadsTwoColumnTextWithCommentsAndAnySeparator) {
    sonarsim::test::TempDir dir;
    const auto f = dir.write("cast.txt", "# depth (m)  speed (m/s)\n0.0 1520.0\n\n5, 1519.5\n10;1490  # thermocline\n");
    const auto p = readSvpFile(f);
    ASSERT_EQ(p.points().size(), 3u);
    EXPECT_DOUBLE_EQ(p.points()[1].depth, 5);
    EXPECT_DOUBLE_EQ(p.points()[1].speed, 1519.5);
    EXPECT_DOUBLE_EQ(p.points()[2].speed, 1490);
}

TEST(SvpFile, ReadsTheFirstSectionOfACarisSvpFile) {
    sonarsim::test::TempDir dir;
    const auto f = dir.write("cast.svp",
                             "[SVP_VERSION_2]\ncast.svp\n"
                             "Section 2026-355 10:00:00 -12:14:00 130:55:00\n"
                             "1.0 1521.2\n20.0 1498.7\n"
                             "Section 2026-355 14:00:00 -12:15:00 130:56:00\n"
                             "1.0 1530.0\n20.0 1500.0\n");
    const auto p = readSvpFile(f);
    ASSERT_EQ(p.points().size(), 2u);
    EXPECT_DOUBLE_EQ(p.points()[0].speed, 1521.2);
    EXPECT_DOUBLE_EQ(p.points()[1].depth, 20.0);
}

TEST(SvpFile, ReadsAKongsbergAsvpFile) {
    sonarsim::test::TempDir dir;
    const auto f = dir.write("cast.asvp",
                             "( SoundVelocity  1.0 0 202612211000 -12.23 130.91 -1 0 0 MVS01_00000 P 0003 )\n"
                             "0.00 1520.00\n4.50 1519.20\n30.00 1491.10\n");
    const auto p = readSvpFile(f);
    ASSERT_EQ(p.points().size(), 3u);
    EXPECT_DOUBLE_EQ(p.points()[2].depth, 30.0);
    EXPECT_DOUBLE_EQ(p.points()[2].speed, 1491.1);
}

TEST(SvpFile, ABadLineIsNamedByFileAndLineNumber) {
    sonarsim::test::TempDir dir;
    const auto bad = dir.write("bad.txt", "0 1500\n5 fast\n");
    EXPECT_EQ(error([&] { readSvpFile(bad); }),
              bad.string() + ":2: expected 'depth speed' (two numbers), got '5 fast'");
    const auto order = dir.write("order.txt", "0 1500\n5 1500\n3 1500\n");
    EXPECT_EQ(error([&] { readSvpFile(order); }), order.string() + ":3: depths must increase: 3 m follows 5 m");
    const auto slow = dir.write("slow.txt", "0 1500\n5 150\n");
    EXPECT_EQ(error([&] { readSvpFile(slow); }), slow.string() + ":2: speed must be within [1300, 1800] m/s, got 150");
    const auto one = dir.write("one.txt", "0 1500\n");
    EXPECT_EQ(error([&] { readSvpFile(one); }), one.string() + ": needs at least two points, got 1");
    EXPECT_EQ(error([&] { readSvpFile(dir.path() / "missing.svp"); }),
              (dir.path() / "missing.svp").string() + ": cannot read the sound-velocity profile");
}
