// The mechanical scanning sonar: its config and the head's scan schedule
// (angles and times worked out by hand). A scan on the real renderer is in
// tests/integration/cpp/msis_render_test.cpp.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sonar/msis/msis_config.hpp"
#include "sonar/msis/scan_schedule.hpp"
#include "sonar/presets.hpp"
#include "test_support.hpp"

using namespace sonarsim;
using namespace sonarsim::test;
using sonar::ConfigError;
using sonar::MsisConfig;
using sonar::ScanMode;
using sonar::ScanSchedule;

namespace {

std::vector<double> azimuthsDeg(ScanSchedule& s, int n) {
    std::vector<double> out;
    for (int i = 0; i < n; ++i) out.push_back(rad2deg(s.next().azimuth));
    return out;
}

void expectAnglesDeg(const std::vector<double>& got, const std::vector<double>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-9) << "ping " << i;
}

// 30 m at 1500 m/s: the echo is back after 40 ms; with 10 ms of motor per
// step a one-step ping interval is 50 ms.
MsisConfig timedConfig() {
    MsisConfig c;
    c.maxRange = 30.0;
    c.soundSpeed = 1500.0;
    c.motorStepTime = 0.01;
    c.maxPingRate = 100.0;  // 10 ms: does not bind
    return c;
}

}  // namespace

// ---- config ---------------------------------------------------------------

TEST(MsisConfig, DefaultsAreTheSeedPapersMsis) {
    const MsisConfig c;
    EXPECT_DOUBLE_EQ(rad2deg(c.beamWidth), 3.0);
    EXPECT_DOUBLE_EQ(rad2deg(c.apertureVertical), 35.0);
    EXPECT_EQ(c.bins, 500);
    EXPECT_DOUBLE_EQ(rad2deg(c.step), 1.8);
    EXPECT_EQ(c.mode, ScanMode::Continuous);
    EXPECT_DOUBLE_EQ(rad2deg(c.sectorStop - c.sectorStart), 360.0);
    EXPECT_EQ(validationError(c), "");
    EXPECT_EQ(ScanSchedule(c).pingsPerScan(), 200u);
}

TEST(MsisConfig, Ping360PresetIsValidAndStepsOneGradian) {
    const MsisConfig c = sonar::ping360Config();
    EXPECT_EQ(validationError(c), "");
    EXPECT_DOUBLE_EQ(rad2deg(c.step), 0.9);
    EXPECT_EQ(ScanSchedule(c).pingsPerScan(), 400u);
    EXPECT_EQ(c.bins, 1200);
    EXPECT_DOUBLE_EQ(c.motorStepTime, 0.006);
    EXPECT_DOUBLE_EQ(rad2deg(c.beamWidth), 2.0);
    EXPECT_DOUBLE_EQ(rad2deg(c.apertureVertical), 25.0);
}

TEST(MsisConfig, ValidationNamesTheFieldAsInYaml) {
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.beamWidth = 0; }),
              "beam_width_deg: must be within [0.1, 90] degrees, got 0");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.apertureVertical = deg2rad(130); }),
              "aperture_deg: must be within (0, 120] degrees, got 130");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.bins = 0; }), "bins: must be within [1, 16384], got 0");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.minRange = -1; }), "min_range: must be within [0, 1000] m, got -1");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.maxRange = 0.2; }), "max_range: must be greater than min_range, got 0.2");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.soundSpeed = 340; }),
              "sound_speed: must be within [1300, 1800] m/s, got 340");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.frequency = 10; }),
              "frequency: must be within [1000, 10000000] Hz, got 10");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.step = 0; }), "step_deg: must be within (0, 90] degrees, got 0");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.step = deg2rad(100); }),
              "step_deg: must be within (0, 90] degrees, got 100");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.sectorStart = deg2rad(200); }),
              "sector_start_deg: must be within [-180, 180] degrees, got 200");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.sectorStart = c.sectorStop = deg2rad(-90); }),
              "sector_stop_deg: must be within (sector_start_deg, sector_start_deg + 360] degrees, got -90");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.sectorStart = 0, c.sectorStop = deg2rad(361); }),
              "sector_stop_deg: must be within (sector_start_deg, sector_start_deg + 360] degrees, got 361");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.motorStepTime = -0.5; }),
              "motor_step_time: must be within [0, 10] s, got -0.5");
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.maxPingRate = 0; }),
              "max_ping_rate: must be within [0.001, 1000] Hz, got 0");
    // A sector through the stern (170° → 190°) is valid.
    EXPECT_EQ(errorWith([](MsisConfig& c) { c.sectorStart = deg2rad(170), c.sectorStop = deg2rad(190); }), "");
    MsisConfig bad;
    bad.step = -1;
    EXPECT_THROW(ScanSchedule{bad}, ConfigError);
}

TEST(MsisConfig, ParsesTheModeByName) {
    EXPECT_EQ(sonar::parseScanMode("continuous", "mode"), ScanMode::Continuous);
    EXPECT_EQ(sonar::parseScanMode("sector", "mode"), ScanMode::Sector);
    try {
        sonar::parseScanMode("pingpong", "sonars[0].mode");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_STREQ(e.what(), "sonars[0].mode: expected continuous or sector, got 'pingpong'");
    }
}

TEST(MsisConfig, BeamConfigIsOneFlsBeamOfTheSameGeometry) {
    MsisConfig m;
    m.maxRange = 30;
    m.minRange = 1;
    m.bins = 300;
    const sonar::FlsConfig f = sonar::beamConfig(m);
    EXPECT_EQ(f.beams, 1);
    EXPECT_DOUBLE_EQ(f.fovHorizontal, deg2rad(3));
    EXPECT_DOUBLE_EQ(f.beamWidth(), deg2rad(3));
    EXPECT_DOUBLE_EQ(f.apertureVertical, deg2rad(35));
    EXPECT_EQ(f.bins, 300);
    EXPECT_DOUBLE_EQ(f.minRange, 1);
    EXPECT_DOUBLE_EQ(f.maxRange, 30);
    EXPECT_DOUBLE_EQ(f.binLength(), m.binLength());
    EXPECT_DOUBLE_EQ(f.frequency, m.frequency);
    EXPECT_DOUBLE_EQ(f.soundSpeed, m.soundSpeed);
    EXPECT_NO_THROW(sonar::validate(f));
    EXPECT_NO_THROW(sonar::validate(sonar::beamConfig(sonar::ping360Config())));
}

TEST(MsisConfig, BeamConfigKeepsTheBaseOutputAndWithBeamInvertsIt) {
    sonar::FlsConfig base;
    base.gainDb = 6;
    base.seed = 7;
    base.sampleType = sonar::SampleType::U8;
    base.beams = 99;  // geometry of the base is replaced
    const MsisConfig ping360 = sonar::ping360Config();
    const sonar::FlsConfig f = sonar::beamConfig(ping360, base);
    EXPECT_EQ(f.beams, 1);
    EXPECT_EQ(f.bins, 1200);
    EXPECT_DOUBLE_EQ(f.gainDb, 6);
    EXPECT_EQ(f.seed, 7u);
    EXPECT_EQ(f.sampleType, sonar::SampleType::U8);
    // Back: the beam's fields into a default MSIS give the Ping360's geometry, not its scan.
    const MsisConfig back = sonar::withBeam(MsisConfig{}, f);
    EXPECT_DOUBLE_EQ(back.beamWidth, ping360.beamWidth);
    EXPECT_DOUBLE_EQ(back.apertureVertical, ping360.apertureVertical);
    EXPECT_EQ(back.bins, ping360.bins);
    EXPECT_DOUBLE_EQ(back.minRange, ping360.minRange);
    EXPECT_DOUBLE_EQ(back.maxRange, ping360.maxRange);
    EXPECT_DOUBLE_EQ(back.frequency, ping360.frequency);
    EXPECT_DOUBLE_EQ(back.step, MsisConfig{}.step);
    EXPECT_DOUBLE_EQ(back.motorStepTime, MsisConfig{}.motorStepTime);
}

// ---- schedule: angles -------------------------------------------------------

TEST(MsisSchedule, ContinuousStepsStarboardAndWrapsAfterAFullTurn) {
    ScanSchedule s{MsisConfig{}};  // from -180°, 1.8° a ping
    const auto a = azimuthsDeg(s, 402);
    EXPECT_NEAR(a[0], -180.0, 1e-9);
    EXPECT_NEAR(a[1], -178.2, 1e-9);
    EXPECT_NEAR(a[50], -90.0, 1e-9);
    EXPECT_NEAR(a[100], 0.0, 1e-9);
    EXPECT_NEAR(a[150], 90.0, 1e-9);
    EXPECT_NEAR(a[199], 178.2, 1e-9);
    EXPECT_DOUBLE_EQ(a[200], -180.0);  // exactly the first angle again, not 180° − ε
    EXPECT_NEAR(a[201], -178.2, 1e-9);
    EXPECT_DOUBLE_EQ(a[400], -180.0);
    for (double x : a) EXPECT_TRUE(x >= -180.0 && x < 180.0) << x;
    ScanSchedule t{MsisConfig{}};
    for (int i = 0; i < 3; ++i) {
        const auto p = t.next();
        EXPECT_EQ(p.index, static_cast<std::uint64_t>(i));
        EXPECT_EQ(p.stepsMoved, i == 0 ? 0 : 1);
    }
}

TEST(MsisSchedule, ContinuousFromAnyStartAndAStepThatDoesNotDivideTheCircle) {
    MsisConfig c;
    c.sectorStart = deg2rad(90);
    c.step = deg2rad(45);
    ScanSchedule s(c);
    EXPECT_EQ(s.pingsPerScan(), 8u);
    expectAnglesDeg(azimuthsDeg(s, 10), {90, 135, -180, -135, -90, -45, 0, 45, 90, 135});

    // 0.7°: 514.29 steps a turn; ping 515 is 515 · 0.7 − 360 = 0.5° past the start.
    c.sectorStart = deg2rad(-180);
    c.step = deg2rad(0.7);
    ScanSchedule u(c);
    EXPECT_EQ(u.pingsPerScan(), 515u);
    EXPECT_NEAR(rad2deg(u.at(514).azimuth), 179.8, 1e-9);  // -180 + 514 · 0.7
    EXPECT_NEAR(rad2deg(u.at(515).azimuth), -179.5, 1e-9);
}

TEST(MsisSchedule, SectorBouncesWithoutRepeatingTheLimits) {
    MsisConfig c;
    c.mode = ScanMode::Sector;
    c.sectorStart = deg2rad(-30);
    c.sectorStop = deg2rad(30);
    c.step = deg2rad(10);
    ScanSchedule s(c);
    EXPECT_EQ(s.pingsPerScan(), 7u);
    expectAnglesDeg(azimuthsDeg(s, 15), {-30, -20, -10, 0, 10, 20, 30, 20, 10, 0, -10, -20, -30, -20, -10});
    for (std::uint64_t k = 1; k < 30; ++k) EXPECT_EQ(s.at(k).stepsMoved, 1) << k;
}

TEST(MsisSchedule, SectorStopsAtTheLastWholeStepAndMayCrossTheStern) {
    MsisConfig c;
    c.mode = ScanMode::Sector;
    c.sectorStart = 0;
    c.sectorStop = deg2rad(25);  // 2.5 steps: turns at 20°
    c.step = deg2rad(10);
    ScanSchedule s(c);
    EXPECT_EQ(s.pingsPerScan(), 3u);
    expectAnglesDeg(azimuthsDeg(s, 7), {0, 10, 20, 10, 0, 10, 20});

    c.sectorStart = deg2rad(170);
    c.sectorStop = deg2rad(190);  // through the stern; reported wrapped
    ScanSchedule t(c);
    expectAnglesDeg(azimuthsDeg(t, 6), {170, -180, -170, -180, 170, -180});

    c.sectorStart = deg2rad(-180);
    c.sectorStop = deg2rad(180);  // a cable-limited head: 360° there and back
    c.step = deg2rad(90);
    ScanSchedule u(c);
    EXPECT_EQ(u.pingsPerScan(), 5u);
    expectAnglesDeg(azimuthsDeg(u, 9), {-180, -90, 0, 90, -180, 90, 0, -90, -180});
}

TEST(MsisSchedule, SectorNarrowerThanAStepKeepsTheHeadStill) {
    MsisConfig c = timedConfig();
    c.mode = ScanMode::Sector;
    c.sectorStart = deg2rad(10);
    c.sectorStop = deg2rad(11);
    c.step = deg2rad(1.8);
    ScanSchedule s(c);
    EXPECT_EQ(s.pingsPerScan(), 1u);
    for (int k = 0; k < 4; ++k) {
        const auto p = s.next();
        EXPECT_NEAR(rad2deg(p.azimuth), 10.0, 1e-9);
        EXPECT_EQ(p.stepsMoved, 0);
        EXPECT_NEAR(p.time, 0.04 * k, 1e-12);  // the echo only: no motor time
    }
}

// ---- schedule: times ---------------------------------------------------------

TEST(MsisSchedule, PingsWaitForTheEchoThenTheMotor) {
    const MsisConfig c = timedConfig();  // 40 ms echo + 10 ms motor
    ScanSchedule s(c);
    EXPECT_NEAR(s.interval(1), 0.05, 1e-12);
    EXPECT_NEAR(s.interval(3), 0.07, 1e-12);
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(s.next().time, 0.05 * k, 1e-12) << k;
    EXPECT_NEAR(s.at(200).time, 10.0, 1e-9);  // a 360° scan at 1.8° takes 200 × 50 ms

    ScanSchedule late(c, 100.0);
    EXPECT_NEAR(late.at(0).time, 100.0, 1e-12);
    EXPECT_NEAR(late.at(3).time, 100.15, 1e-9);

    MsisConfig sector = c;
    sector.mode = ScanMode::Sector;
    sector.sectorStart = deg2rad(-10);
    sector.sectorStop = deg2rad(10);
    sector.step = deg2rad(5);
    ScanSchedule sw(sector);
    for (int k = 0; k < 10; ++k) EXPECT_NEAR(sw.at(k).time, 0.05 * k, 1e-12) << k;  // turning costs a step too
}

TEST(MsisSchedule, MaxPingRateCapsTheRate) {
    MsisConfig c = timedConfig();
    c.maxPingRate = 10.0;  // 100 ms > 50 ms
    ScanSchedule s(c);
    EXPECT_NEAR(s.interval(1), 0.1, 1e-12);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(s.next().time, 0.1 * k, 1e-12);
    // The Cerqueira simulator's MSIS at 50 m: 2 · 50 / 1500 = 66.7 ms, which is also the 15 Hz cap.
    EXPECT_NEAR(ScanSchedule(MsisConfig{}).at(200).time, 200.0 / 15.0, 1e-9);
    // Ping360 preset: 66.7 ms echo + 6 ms a gradian, below the cap: 400 pings in 29.07 s.
    EXPECT_NEAR(ScanSchedule(sonar::ping360Config()).at(400).time, 400 * (100.0 / 1500.0 + 0.006), 1e-9);
}

TEST(MsisSchedule, HeadPoseTurnsTheSonarToStarboard) {
    const Pose mounted(1, 2, 3, 0, 0, 0);
    const Pose head = sonar::headPose(mounted, deg2rad(90));  // to starboard: −y in a level, east-facing frame
    EXPECT_NEAR(head.Pos().X(), 1, 1e-12);
    EXPECT_NEAR(head.Pos().Z(), 3, 1e-12);
    const Vec3 fwd = head.Rot().RotateVector(Vec3(1, 0, 0));
    EXPECT_NEAR(fwd.X(), 0, 1e-12);
    EXPECT_NEAR(fwd.Y(), -1, 1e-12);
    // A vehicle facing north (yaw +90° in ENU) with the head at +90° looks east.
    const Vec3 east = sonar::headPose(Pose(0, 0, 0, 0, 0, deg2rad(90)), deg2rad(90)).Rot().RotateVector(Vec3(1, 0, 0));
    EXPECT_NEAR(east.X(), 1, 1e-12);
    EXPECT_NEAR(east.Y(), 0, 1e-12);
    EXPECT_NEAR(sonar::wrapAzimuth(kPi), -kPi, 1e-15);
    EXPECT_NEAR(sonar::wrapAzimuth(3 * kPi / 2), -kPi / 2, 1e-12);
}
