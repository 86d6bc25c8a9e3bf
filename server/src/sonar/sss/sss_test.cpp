// The side-scan sonar: its config, each channel's pose and beam, its YAML
// keys and its native messages. Its pings on the real renderer are in
// tests/integration/cpp/sss_render_test.cpp.
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/run_config.hpp"
#include "native/native_codec.hpp"
#include "sonar/sss/sss_kind.hpp"
#include "test_support.hpp"

using namespace sonarsim;
using namespace sonarsim::test;
using sonar::SssChannel;
using sonar::SssConfig;
namespace v1 = sonarsim::v1;

namespace {

std::string invalidMessage(const std::function<void()>& f) {
    try {
        f();
    } catch (const native::InvalidMessage& e) {
        EXPECT_EQ(e.code(), v1::ERROR_CODE_INVALID_CONFIG);
        return e.what();
    }
    return "";
}

sonar::SonarSpec sssSpec() { return sonar::sssSpec(SssConfig{}); }

// Where a world point lies as a channel sees it: (azimuth, elevation) in
// the channel's frame, by the definitions of geometry/pose.hpp.
std::pair<double, double> seenFrom(const Pose& channel, const Vec3& point) {
    const Vec3 v = channel.Rot().RotateVectorReverse(point - channel.Pos());
    return {std::atan2(-v.Y(), v.X()), std::atan2(v.Z(), std::hypot(v.X(), v.Y()))};
}

void expectVector(const Vec3& got, const Vec3& want, const std::string& what) {
    EXPECT_NEAR(got.X(), want.X(), 1e-12) << what;
    EXPECT_NEAR(got.Y(), want.Y(), 1e-12) << what;
    EXPECT_NEAR(got.Z(), want.Z(), 1e-12) << what;
}

}  // namespace

// ---- config ---------------------------------------------------------------

TEST(SssConfig, DefaultsAreAOneByFiftyDegreeFanTiltedTwentyDown) {
    const SssConfig c;
    EXPECT_DOUBLE_EQ(rad2deg(c.horizontalBeamwidth), 1.0);
    EXPECT_DOUBLE_EQ(rad2deg(c.verticalBeamwidth), 50.0);
    EXPECT_DOUBLE_EQ(rad2deg(c.tilt), 20.0);
    EXPECT_EQ(c.bins, 1000);
    EXPECT_DOUBLE_EQ(c.minRange, 0.0);
    EXPECT_DOUBLE_EQ(c.maxRange, 50.0);
    EXPECT_DOUBLE_EQ(c.binLength(), 0.05);
    EXPECT_EQ(validationError(c), "");
}

TEST(SssConfig, ValidationNamesTheFieldAsInYaml) {
    EXPECT_EQ(errorWith([](SssConfig& c) { c.horizontalBeamwidth = deg2rad(0.05); }),
              "horizontal_beamwidth_deg: must be within [0.1, 90] degrees, got 0.05");
    EXPECT_EQ(errorWith([](SssConfig& c) { c.horizontalBeamwidth = deg2rad(91); }),
              "horizontal_beamwidth_deg: must be within [0.1, 90] degrees, got 91");
    EXPECT_EQ(errorWith([](SssConfig& c) { c.verticalBeamwidth = 0; }),
              "vertical_beamwidth_deg: must be within (0, 120] degrees, got 0");
    EXPECT_EQ(errorWith([](SssConfig& c) { c.verticalBeamwidth = deg2rad(121); }),
              "vertical_beamwidth_deg: must be within (0, 120] degrees, got 121");
    EXPECT_EQ(errorWith([](SssConfig& c) { c.tilt = deg2rad(-1); }),
              "tilt_deg: must be within [0, 90] degrees, got -1");
    EXPECT_EQ(errorWith([](SssConfig& c) { c.tilt = deg2rad(90.5); }),
              "tilt_deg: must be within [0, 90] degrees, got 90.5");
    EXPECT_EQ(errorWith([](SssConfig& c) { c.tilt = NAN; }), "tilt_deg: must be within [0, 90] degrees, got nan");
    // The fields an SSS shares with an FLS are checked as an FLS's, under the same names.
    EXPECT_EQ(errorWith([](SssConfig& c) { c.bins = 0; }), "bins: must be within [1, 16384], got 0");
    EXPECT_EQ(errorWith([](SssConfig& c) { c.maxRange = c.minRange; }), "max_range: must be within (0, 1000] m, got 0");
    EXPECT_EQ(errorWith([](SssConfig& c) { c.minRange = -1; }), "min_range: must be within [0, 1000] m, got -1");
    EXPECT_EQ(errorWith([](SssConfig& c) { c.soundSpeed = 1000; }),
              "sound_speed: must be within [1300, 1800] m/s, got 1000");
    EXPECT_EQ(errorWith([](SssConfig& c) { c.frequency = 0; }), "frequency: must be within [1000, 10000000] Hz, got 0");
    EXPECT_EQ(errorWith([](SssConfig& c) { c.maxPingRate = 0; }),
              "max_ping_rate: must be within [0.001, 1000] Hz, got 0");
    // The limits themselves are valid: a beam straight down, the widest fan.
    EXPECT_EQ(errorWith([](SssConfig& c) {
                  c.tilt = deg2rad(90);
                  c.verticalBeamwidth = deg2rad(120);
                  c.horizontalBeamwidth = deg2rad(0.1);
              }),
              "");
}

TEST(SssConfig, AChannelIsOneFlsBeamOfTheSameGeometryAndKeepsTheBaseOutput) {
    SssConfig s;
    s.horizontalBeamwidth = deg2rad(0.5);
    s.verticalBeamwidth = deg2rad(40);
    s.bins = 640;
    s.minRange = 1;
    s.maxRange = 75;
    s.soundSpeed = 1480;
    s.frequency = 900e3;
    s.maxPingRate = 9;
    sonar::FlsConfig base;
    base.gainDb = 6;
    base.seed = 42;
    base.sampleType = sonar::SampleType::U16;
    base.dbMin = -90;
    base.dbMax = -10;
    base.acoustics.beamPattern = true;
    const sonar::FlsConfig f = sonar::channelConfig(s, base);
    EXPECT_DOUBLE_EQ(f.fovHorizontal, deg2rad(0.5));
    EXPECT_EQ(f.beams, 1);
    EXPECT_DOUBLE_EQ(f.apertureVertical, deg2rad(40));
    EXPECT_EQ(f.bins, 640);
    EXPECT_DOUBLE_EQ(f.minRange, 1);
    EXPECT_DOUBLE_EQ(f.maxRange, 75);
    EXPECT_DOUBLE_EQ(f.soundSpeed, 1480);
    EXPECT_DOUBLE_EQ(f.frequency, 900e3);
    EXPECT_DOUBLE_EQ(f.maxPingRate, 9);
    // A channel pings once per round trip to max_range: 1480 / 150 = 9.87 Hz, capped at 9.
    EXPECT_DOUBLE_EQ(f.pingRate(), 9);
    EXPECT_EQ(f.gainDb, 6);
    EXPECT_EQ(f.seed, 42u);
    EXPECT_EQ(f.sampleType, sonar::SampleType::U16);
    EXPECT_EQ(f.dbMin, -90);
    EXPECT_EQ(f.dbMax, -10);
    EXPECT_TRUE(f.acoustics.beamPattern);
    // withChannel takes the shared fields back; the tilt is the SSS's own.
    sonar::FlsConfig changed = f;
    changed.fovHorizontal = deg2rad(2);
    changed.apertureVertical = deg2rad(60);
    changed.bins = 100;
    changed.maxRange = 20;
    const SssConfig back = sonar::withChannel(s, changed);
    EXPECT_DOUBLE_EQ(back.horizontalBeamwidth, deg2rad(2));
    EXPECT_DOUBLE_EQ(back.verticalBeamwidth, deg2rad(60));
    EXPECT_EQ(back.bins, 100);
    EXPECT_DOUBLE_EQ(back.maxRange, 20);
    EXPECT_DOUBLE_EQ(back.minRange, 1);
    EXPECT_DOUBLE_EQ(back.tilt, s.tilt);
}

// ---- geometry -------------------------------------------------------------

TEST(SssGeometry, ChannelsLookAbeamTiltedDownInTheAcrossTrackPlane) {
    EXPECT_DOUBLE_EQ(sonar::channelAzimuth(SssChannel::Port), -kPi / 2);
    EXPECT_DOUBLE_EQ(sonar::channelAzimuth(SssChannel::Starboard), kPi / 2);
    SssConfig c;
    c.tilt = deg2rad(30);
    const double ct = std::cos(c.tilt), st = std::sin(c.tilt);
    // A level sonar at (1, 2, 3) facing east (FLU x = east, y = north): port
    // is north, starboard south. Each beam axis points abeam and 30° down;
    // the channel's z axis leans away from the vehicle, and its y axis (the
    // one its horizontal beamwidth turns about the z axis from) stays level
    // along the track, so the fan is the across-track vertical plane.
    const Pose sonarPose(1, 2, 3, 0, 0, 0);
    const Pose port = sonar::channelPose(sonarPose, c, SssChannel::Port);
    const Pose starboard = sonar::channelPose(sonarPose, c, SssChannel::Starboard);
    expectVector(port.Pos(), Vec3(1, 2, 3), "port position");
    expectVector(starboard.Pos(), Vec3(1, 2, 3), "starboard position");
    expectVector(port.Rot().RotateVector(Vec3(1, 0, 0)), Vec3(0, ct, -st), "port axis");
    expectVector(starboard.Rot().RotateVector(Vec3(1, 0, 0)), Vec3(0, -ct, -st), "starboard axis");
    expectVector(port.Rot().RotateVector(Vec3(0, 0, 1)), Vec3(0, st, ct), "port z");
    expectVector(starboard.Rot().RotateVector(Vec3(0, 0, 1)), Vec3(0, -st, ct), "starboard z");
    expectVector(port.Rot().RotateVector(Vec3(0, 1, 0)), Vec3(-1, 0, 0), "port y");
    expectVector(starboard.Rot().RotateVector(Vec3(0, 1, 0)), Vec3(1, 0, 0), "starboard y");

    // A vehicle heading north (yaw 90° in ENU): port looks west, starboard east.
    const Pose north(0, 0, 0, 0, 0, deg2rad(90));
    expectVector(sonar::channelPose(north, c, SssChannel::Port).Rot().RotateVector(Vec3(1, 0, 0)), Vec3(-ct, 0, -st),
                 "heading north, port axis");
    expectVector(sonar::channelPose(north, c, SssChannel::Starboard).Rot().RotateVector(Vec3(1, 0, 0)),
                 Vec3(ct, 0, -st), "heading north, starboard axis");
}

TEST(SssGeometry, ASeabedPointAbeamIsAtAzimuthZeroAndElevationTiltMinusDepression) {
    // Seen from 5 m up, the seabed abeam at ground range g lies at depression
    // δ = atan(5 / g); in the channel, whose axis is `tilt` down, at
    // elevation tilt − δ and on its axis in azimuth. A point ahead of the
    // vehicle is to the right of the port channel (which looks to port) and
    // to the left of the starboard one: positive azimuth on port, negative
    // on starboard.
    SssConfig c;
    c.tilt = deg2rad(20);
    const Pose sonarPose(10, -3, 5, 0, 0, deg2rad(37));               // heading 37° left of east
    const Vec3 across = sonarPose.Rot().RotateVector(Vec3(0, 1, 0));  // to port, level
    const Vec3 ahead = sonarPose.Rot().RotateVector(Vec3(1, 0, 0));
    const Vec3 below(sonarPose.Pos().X(), sonarPose.Pos().Y(), 0);
    for (double g : {2.0, 5.0, 13.7, 40.0}) {
        const double depression = std::atan2(5.0, g);
        const auto [azPort, elPort] = seenFrom(sonar::channelPose(sonarPose, c, SssChannel::Port), below + across * g);
        const auto [azStbd, elStbd] =
            seenFrom(sonar::channelPose(sonarPose, c, SssChannel::Starboard), below - across * g);
        EXPECT_NEAR(azPort, 0, 1e-12) << g;
        EXPECT_NEAR(azStbd, 0, 1e-12) << g;
        EXPECT_NEAR(elPort, c.tilt - depression, 1e-12) << g;
        EXPECT_NEAR(elStbd, c.tilt - depression, 1e-12) << g;
    }
    // 10 m abeam and 1 m ahead, level with the sonar: in the port channel's
    // frame x = 10 cos t, y = −1 (its y axis points aft), z = 10 sin t.
    const Vec3 level = sonarPose.Pos() + across * 10.0 + ahead * 1.0;
    const auto [az, el] = seenFrom(sonar::channelPose(sonarPose, c, SssChannel::Port), level);
    EXPECT_NEAR(az, std::atan2(1.0, 10 * std::cos(c.tilt)), 1e-12);
    EXPECT_NEAR(el, std::atan2(10 * std::sin(c.tilt), std::hypot(10 * std::cos(c.tilt), 1.0)), 1e-12);
    const auto [azS, elS] = seenFrom(sonar::channelPose(sonarPose, c, SssChannel::Starboard),
                                     sonarPose.Pos() - across * 10.0 + ahead * 1.0);
    EXPECT_NEAR(azS, std::atan2(-1.0, 10 * std::cos(c.tilt)), 1e-12);
    EXPECT_NEAR(elS, el, 1e-12);
}

// ---- the daemon's YAML config -------------------------------------------------

TEST(SssYaml, ASideScanTakesItsOwnKeysAndItsChannelIsDerived) {
    const daemon::RunConfig c = loadYaml(R"(
scene: x.sdf
sonars:
  - {name: side, type: sss, horizontal_beamwidth_deg: 0.5, vertical_beamwidth_deg: 40, tilt_deg: 15, bins: 600,
     min_range: 1, max_range: 60, sound_speed: 1490, frequency: 900000, max_ping_rate: 12, gain_db: 3, dtype: u8,
     db_min: -90, db_max: -10, seed: 7, acoustics: {beam_pattern: true}, mount: {xyz: [0.5, 0, -0.3]}}
)");
    ASSERT_EQ(c.sonars.size(), 1u);
    const auto& s = c.sonars[0];
    ASSERT_EQ(s.kind, &sonar::sssKind());
    EXPECT_EQ(s.name, "side");
    const SssConfig ss = sonar::sssConfig(s);
    EXPECT_DOUBLE_EQ(ss.horizontalBeamwidth, deg2rad(0.5));
    EXPECT_DOUBLE_EQ(ss.verticalBeamwidth, deg2rad(40));
    EXPECT_DOUBLE_EQ(ss.tilt, deg2rad(15));
    EXPECT_EQ(ss.bins, 600);
    EXPECT_DOUBLE_EQ(ss.minRange, 1);
    EXPECT_DOUBLE_EQ(ss.maxRange, 60);
    EXPECT_DOUBLE_EQ(ss.soundSpeed, 1490);
    EXPECT_DOUBLE_EQ(ss.frequency, 900e3);
    EXPECT_DOUBLE_EQ(ss.maxPingRate, 12);
    // The channel it renders: one beam of the SSS's geometry, with the output fields.
    EXPECT_EQ(s.fls.beams, 1);
    EXPECT_DOUBLE_EQ(s.fls.fovHorizontal, deg2rad(0.5));
    EXPECT_DOUBLE_EQ(s.fls.apertureVertical, deg2rad(40));
    EXPECT_EQ(s.fls.bins, 600);
    EXPECT_DOUBLE_EQ(s.fls.maxRange, 60);
    EXPECT_DOUBLE_EQ(s.fls.gainDb, 3);
    EXPECT_EQ(s.fls.sampleType, sonar::SampleType::U8);
    EXPECT_EQ(s.fls.seed, 7u);
    EXPECT_TRUE(s.fls.acoustics.beamPattern);
    EXPECT_DOUBLE_EQ(s.mount.Pos().Z(), -0.3);
    // Both channels ping at once, once per round trip to 60 m: 1490 / 120 = 12.4 Hz, capped at 12.
    EXPECT_DOUBLE_EQ(s.pingRate(), 12);
    EXPECT_NO_THROW(daemon::validate(c));

    const daemon::RunConfig d = loadYaml("sonars: [{type: sss}]\n");
    ASSERT_EQ(d.sonars[0].kind, &sonar::sssKind());
    EXPECT_DOUBLE_EQ(sonar::sssConfig(d.sonars[0]).tilt, deg2rad(20));
    EXPECT_DOUBLE_EQ(d.sonars[0].fls.apertureVertical, deg2rad(50));
    EXPECT_EQ(d.sonars[0].fls.bins, 1000);
    // Water without a sound speed: Mackenzie's, 1550.744 m/s at 25 °C, 35 ppt, 1000 m (its check value).
    const daemon::RunConfig w =
        loadYaml("sonars: [{type: sss, acoustics: {water: {temperature: 25, salinity: 35, depth: 1000}}}]\n");
    EXPECT_NEAR(sonar::sssConfig(w.sonars[0]).soundSpeed, 1550.744, 0.001);
    EXPECT_NEAR(w.sonars[0].fls.soundSpeed, 1550.744, 0.001);
}

TEST(SssYaml, KeysOfOtherKindsAndBadValuesAreNamed) {
    const std::string own = " one (its own keys: horizontal_beamwidth_deg, vertical_beamwidth_deg, tilt_deg, beams)";
    for (const auto& [key, owners] :
         std::vector<std::pair<std::string, std::string>>{{"fov_deg", "fls"},
                                                          {"views", "fls"},
                                                          {"aperture_deg", "fls or msis"},
                                                          {"beam_width_deg", "fls or msis or mbes"},
                                                          {"step_deg", "msis"},
                                                          {"mode", "msis"}})
        EXPECT_EQ(yamlError("sonars: [{type: sss, " + key + ": 1}]\n"),
                  "FILE: sonars[0]." + key + ": not a key of an sss sonar but of an " + owners + own)
            << key;
    // Its two beams are a fact, not a setting.
    EXPECT_EQ(yamlError("sonars: [{type: sss, beams: 1}]\n"),
              "FILE: sonars[0].beams: an sss has two beams (port and starboard), got 1");
    EXPECT_EQ(yamlError("sonars: [{tilt_deg: 10}]\n"),
              "FILE: sonars[0].tilt_deg: not a key of an fls sonar but of an sss one (its own keys: fov_deg, "
              "aperture_deg, beams, beam_width_deg, views)");
    EXPECT_EQ(yamlError("sonars: [{type: msis, vertical_beamwidth_deg: 10}]\n"),
              "FILE: sonars[0].vertical_beamwidth_deg: not a key of an msis sonar but of an sss one (its own keys: "
              "beam_width_deg, aperture_deg, beams, step_deg, sector_start_deg, sector_stop_deg, mode, "
              "motor_step_time)");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{type: sss, tilt_deg: 95}]\n"),
              "sonars[0].tilt_deg: must be within [0, 90] degrees, got 95");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{type: sss, horizontal_beamwidth_deg: 0}]\n"),
              "sonars[0].horizontal_beamwidth_deg: must be within [0.1, 90] degrees, got 0");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{type: sss, vertical_beamwidth_deg: 130}]\n"),
              "sonars[0].vertical_beamwidth_deg: must be within (0, 120] degrees, got 130");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{type: sss, max_range: 2000}]\n"),
              "sonars[0].max_range: must be within (0, 1000] m, got 2000");
    EXPECT_EQ(yamlError("sonars: [{type: sss, tilt_deg: steep}]\n"),
              "FILE: sonars[0].tilt_deg: expected a number, got 'steep'");
    EXPECT_EQ(yamlError("sonars: [{type: sss, preset: gemini_720is}]\n"),
              "FILE: sonars[0].preset: gemini_720is is a preset of an fls sonar; this sonar is an sss");
}

// ---- the native protocol ------------------------------------------------------

TEST(SssNative, TheConfigHasTwoBeamsAndATiltAndSetConfigChangesThem) {
    const sonar::SonarSpec spec = sssSpec();
    const v1::SonarConfig m = native::toMessage(spec);
    EXPECT_EQ(m.type(), v1::SONAR_TYPE_SSS);
    EXPECT_EQ(m.beams(), 2u);                 // port and starboard, as its frames have
    EXPECT_DOUBLE_EQ(m.fov(), deg2rad(1.0));  // each beam's horizontal width
    EXPECT_DOUBLE_EQ(m.aperture(), deg2rad(50.0));
    ASSERT_TRUE(m.has_tilt());
    EXPECT_DOUBLE_EQ(m.tilt(), deg2rad(20.0));
    EXPECT_FALSE(m.has_step());
    EXPECT_FALSE(native::toMessage(sonar::SonarSpec{}).has_tilt());

    v1::SonarConfig update;
    update.set_tilt(deg2rad(10));
    update.set_fov(deg2rad(0.5));
    update.set_aperture(deg2rad(60));
    update.set_beams(2);
    update.set_bins(300);
    update.set_max_range(30);
    update.set_gain_db(-3);
    const sonar::SonarSpec applied = native::applyConfig(spec, update);
    const SssConfig side = sonar::sssConfig(applied);
    EXPECT_DOUBLE_EQ(side.tilt, deg2rad(10));
    EXPECT_DOUBLE_EQ(side.horizontalBeamwidth, deg2rad(0.5));
    EXPECT_DOUBLE_EQ(side.verticalBeamwidth, deg2rad(60));
    EXPECT_EQ(side.bins, 300);
    EXPECT_DOUBLE_EQ(side.maxRange, 30);
    EXPECT_EQ(applied.fls.beams, 1);
    EXPECT_DOUBLE_EQ(applied.fls.fovHorizontal, deg2rad(0.5));
    EXPECT_DOUBLE_EQ(applied.fls.apertureVertical, deg2rad(60));
    EXPECT_EQ(applied.fls.bins, 300);
    EXPECT_DOUBLE_EQ(applied.fls.gainDb, -3);
    EXPECT_DOUBLE_EQ(native::toMessage(applied).tilt(), deg2rad(10));

    const auto refused = [&](const sonar::SonarSpec& s, const std::function<void(v1::SonarConfig&)>& set) {
        v1::SonarConfig u;
        set(u);
        return invalidMessage([&] { native::applyConfig(s, u); });
    };
    EXPECT_EQ(refused(spec, [](auto& u) { u.set_beams(1); }),
              "beams: an sss has two beams (port and starboard), got 1");
    EXPECT_EQ(refused(spec, [](auto& u) { u.set_tilt(-0.1); }).rfind("tilt_deg: must be within [0, 90] degrees", 0),
              0u);
    EXPECT_EQ(refused(spec, [](auto& u) { u.set_fov(0.0); }),
              "horizontal_beamwidth_deg: must be within [0.1, 90] degrees, got 0");
    EXPECT_EQ(refused(spec, [](auto& u) { u.set_aperture(3.0); }).rfind("vertical_beamwidth_deg:", 0), 0u);
    EXPECT_EQ(refused(spec, [](auto& u) { u.set_type(v1::SONAR_TYPE_FLS); }), "type: a sonar's type cannot be changed");
    EXPECT_EQ(refused(spec, [](auto& u) { u.set_step(0.1); }), "step: not a field of an sss sonar");
    EXPECT_EQ(refused(sonar::SonarSpec{}, [](auto& u) { u.set_tilt(0.2); }), "tilt: not a field of an fls sonar");
    EXPECT_EQ(refused(sonar::SonarSpec{}, [](auto& u) { u.set_type(v1::SONAR_TYPE_SSS); }),
              "type: a sonar's type cannot be changed");
}

TEST(SssNative, AFrameGivesEachBeamItsSideAndTheTiltAsItsElevation) {
    const sonar::SonarSpec spec = sssSpec();
    const auto channel = [&](const Pose&) {
        sonar::SonarFrame f;
        f.beamWidth = sonar::sssConfig(spec).horizontalBeamwidth;
        f.aperture = sonar::sssConfig(spec).verticalBeamwidth;
        f.binLength = 0.05;
        f.beamAzimuths = {0.0f};
        f.binRanges = {0.025f, 0.075f};
        f.data = {1.0f, 2.0f};
        return f;
    };
    const sonar::SonarFrame frame = sonar::sideScanPing(sonar::sssConfig(spec), Pose(), channel);
    const v1::SonarFrame m = native::toMessage(frame, spec);
    EXPECT_EQ(m.beams(), 2u);
    EXPECT_EQ(m.bins(), 2u);
    ASSERT_EQ(m.beam_azimuths_size(), 2);
    EXPECT_FLOAT_EQ(m.beam_azimuths(0), float(-kPi / 2));
    EXPECT_FLOAT_EQ(m.beam_azimuths(1), float(kPi / 2));
    ASSERT_EQ(m.beam_elevations_size(), 2);
    EXPECT_FLOAT_EQ(m.beam_elevations(0), float(-deg2rad(20)));
    EXPECT_FLOAT_EQ(m.beam_elevations(1), float(-deg2rad(20)));
    EXPECT_FLOAT_EQ(m.rx_beamwidths(1), float(deg2rad(1)));
    EXPECT_FLOAT_EQ(m.tx_beamwidths(0), float(deg2rad(50)));
    EXPECT_EQ(m.data().size(), 4 * sizeof(float));
}
