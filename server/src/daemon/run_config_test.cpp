// Config validation: every bad field is refused with its name.
#include "daemon/run_config.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "sonar/msis/msis_kind.hpp"
#include "test_support.hpp"

using namespace sonarsim;
using sonar::ConfigError;
using test::validationError;
using test::yamlError;

TEST(RunConfig, TheDefaultsAreValid) { EXPECT_EQ(validationError(sonar::FlsConfig{}), ""); }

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
        {[](auto& c) {
             c.renderSize = sonar::RenderSize{0, 10};
         },
         "render_size:"},
        {[](auto& c) { c.frequency = 0; }, "frequency: must be within [1000, 10000000] Hz, got 0"},
        {[](auto& c) { c.gainDb = NAN; }, "gain_db: must be within [-200, 200] dB"},
        {[](auto& c) { c.maxPingRate = 0; }, "max_ping_rate: must be within [0.001, 1000] Hz, got 0"},
        {[](auto& c) { c.dbMax = c.dbMin; }, "db_max: must be finite and above db_min"},
    };
    for (const auto& [breakIt, message] : cases) {
        sonar::FlsConfig c;
        breakIt(c);
        EXPECT_EQ(validationError(c).rfind(message, 0), 0u) << validationError(c);
    }
}

TEST(RunConfig, TheDemoConfigLoads) {
    daemon::RunConfig c;
    daemon::loadConfigFile(daemon::demoConfigPath(), c);
    EXPECT_NO_THROW(daemon::validate(c));
    ASSERT_EQ(c.sonars.size(), 1u);
    EXPECT_EQ(c.sonars[0].name, "fls");
    EXPECT_EQ(c.sonars[0].fls.beams, 256);
    EXPECT_EQ(c.sonars[0].fls.bins, 500);
    EXPECT_NEAR(c.sonars[0].fls.fovHorizontal, deg2rad(120), 1e-12);
    EXPECT_EQ(c.listen, std::vector<std::string>{"tcp://127.0.0.1:4750"});
    EXPECT_TRUE(std::filesystem::is_regular_file(c.scene));
    // Tilted 20° down: the sonar's forward axis points 20° below horizontal.
    const Vec3 forward = c.sonarPose().Rot().RotateVector(Vec3::UnitX);
    EXPECT_NEAR(std::asin(-forward.Z()), deg2rad(20), 1e-9);
}

TEST(RunConfig, BadYamlIsRefusedWithTheKeyAndFile) {
    // Ranges are checked after the command line is merged in (by the CLI,
    // which then names the file; see tests/integration/python/test_sonarsimd_cli.py).
    EXPECT_EQ(yamlError("sonars: [{bins: 0}]\nscene: x.sdf\n"), "sonars[0].bins: must be within [1, 16384], got 0");
    EXPECT_EQ(yamlError("sonars: [{}, {bins: many}]\n").rfind("FILE: sonars[1].bins: expected a whole number", 0), 0u);
    EXPECT_EQ(yamlError("sonars: [{colour: red}]\n"), "FILE: sonars[0].colour: unknown key");
    EXPECT_EQ(yamlError("sonars: {bins: 3}\n"), "FILE: sonars: expected a list of one or more sonars");
    EXPECT_EQ(yamlError("speed: 3\n").rfind("FILE: speed: unknown key", 0), 0u);
    EXPECT_EQ(yamlError("sonars: [1, 2\n").rfind("FILE: invalid YAML", 0), 0u);
    EXPECT_EQ(yamlError("scene: [a, b]\n").rfind("FILE: scene: expected a string", 0), 0u);
    EXPECT_EQ(yamlError("gl: vulkan\n").rfind("FILE: gl: unknown backend 'vulkan'", 0), 0u);
    EXPECT_EQ(yamlError("sonars: [{type: sbes}]\n"),
              "FILE: sonars[0].type: expected fls, msis, sss or mbes, got 'sbes'");
    EXPECT_EQ(yamlError("sonars: [{mount: {xyz: [1, 2]}}]\n"),
              "FILE: sonars[0].mount.xyz: expected a list of 3 numbers");
    EXPECT_EQ(yamlError("sonars: [{dtype: f64}]\n"),
              "FILE: sonars[0].dtype: expected f32, u16, u8 or f32_db, got 'f64'");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{name: a}, {name: a}]\n"),
              "sonars[1].name: 'a' is already the name of sonars[0]");
    EXPECT_EQ(yamlError("scene: x.sdf\nlisten: tcp://0.0.0.0:4750\n"),
              "listen: tcp://0.0.0.0:4750 is reachable beyond this machine; pass --allow-remote (or "
              "allow_remote: true) to serve it");
    EXPECT_EQ(yamlError("scene: x.sdf\nlisten: tcp://0.0.0.0:4750\nallow_remote: true\n"), "");
    EXPECT_EQ(yamlError("scene: x.sdf\nlisten: udp://127.0.0.1:5\n"),
              "listen: udp://127.0.0.1:5: the native protocol is served on tcp://, serial:// and pty://");
    EXPECT_EQ(yamlError("scene: x.sdf\nlisten: ftp://1.2.3.4:5\n"),
              "listen: 'ftp://1.2.3.4:5': unknown scheme 'ftp' (expected tcp, udp, serial or pty)");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{listen: udp://0.0.0.0:12345}]\n"),
              "heads[0].listen: udp://0.0.0.0:12345 is reachable beyond this machine; pass --allow-remote (or "
              "allow_remote: true) to serve it");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{listen: tcp://127.0.0.1:1}]\n"),
              "heads[0].listen: tcp://127.0.0.1:1: a Ping360 is served on udp://, serial:// or pty://");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: ping720, listen: udp://127.0.0.1:1}]\n"),
              "FILE: heads[0].type: expected ping360, ping1d, oculus or nmea0183, got 'ping720'");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{}]\n"),
              "heads[0].listen: a Ping360 needs a line: udp://, serial:// or pty://");
    EXPECT_EQ(
        yamlError("scene: x.sdf\nheads: [{type: nmea0183}]\n"),
        "heads[0].listen: a NMEA 0183 depth sounder needs a line: tcp://, udp://, serial:// or pty:// (or send_to)");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: nmea0183, send_to: udp://127.0.0.1:10110}]\n"), "");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: nmea0183, send_to: udp://127.0.0.1:0}]\n"),
              "heads[0].send_to: udp://127.0.0.1:0: needs a port to send to");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: nmea0183, send_to: tcp://127.0.0.1:1}]\n"),
              "heads[0].send_to: tcp://127.0.0.1:1: expected a udp:// address");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: nmea0183, listen: tcp://127.0.0.1:0, talker: sd}]\n"),
              "heads[0].talker: expected two capital letters (SD: sounder), got 'sd'");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: nmea0183, listen: tcp://127.0.0.1:0, rate: 0}]\n"),
              "heads[0].rate: must be within [0.001, 1000] Hz, got 0");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: nmea0183, listen: tcp://127.0.0.1:0, max_range: 0.5}]\n"),
              "heads[0].max_range: must be within [1, 1000] m, got 0.5");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: ping1d, listen: tcp://127.0.0.1:1}]\n"),
              "heads[0].listen: tcp://127.0.0.1:1: a Ping1D is served on udp://, serial:// or pty://");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: oculus, listen: udp://127.0.0.1:1}]\n"),
              "heads[0].listen: udp://127.0.0.1:1: an Oculus is served on tcp://");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: oculus, model: m900}]\n"),
              "heads[0].model: oculus model 'm900': expected m750d or m1200d");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: oculus, status: udp://0.0.0.0:52102}]\n"),
              "heads[0].status: udp://0.0.0.0:52102 is reachable beyond this machine; pass --allow-remote (or "
              "allow_remote: true) to serve it");
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: oculus, rate: 5}]\n"),
              "FILE: heads[0].rate: applies to type nmea0183, not oculus");
    EXPECT_EQ(
        yamlError("scene: x.sdf\nheads: [{type: ping1d, listen: pty:///tmp/p, discovery: udp://127.0.0.1:30303}]\n"),
        "FILE: heads[0].discovery: applies to type ping360, not ping1d");
    EXPECT_EQ(yamlError("scene: x.sdf\nlisten: tcp://127.0.0.1:99999\n"),
              "listen: 'tcp://127.0.0.1:99999': port '99999' is not a number within [0, 65535]");
    EXPECT_EQ(yamlError("scene: x.sdf\nvehicle_pose: {xyz: [0, 0, .nan]}\n"),
              "FILE: vehicle_pose: must be finite (got NaN or infinity)");
    daemon::RunConfig c;
    try {
        daemon::loadConfigFile("/nonexistent/c.yaml", c);
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_STREQ(e.what(), "config file not found: /nonexistent/c.yaml");
    }
}

TEST(RunConfig, AnMsisTakesItsScanAndItsBeamIsDerived) {
    test::TempDir dir;
    daemon::RunConfig c;
    daemon::loadConfigFile(dir.write("m.yaml", R"(
scene: x.sdf
sonars:
  - {name: head, type: msis, beam_width_deg: 2, aperture_deg: 25, bins: 800, min_range: 0, max_range: 30,
     step_deg: 0.9, mode: sector, sector_start_deg: -45, sector_stop_deg: 45, motor_step_time: 0.006,
     max_ping_rate: 100, gain_db: 6, dtype: u8, db_min: -90, db_max: -10}
)"),
                           c);
    ASSERT_EQ(c.sonars.size(), 1u);
    const auto& s = c.sonars[0];
    ASSERT_EQ(s.kind, &sonar::msisKind());
    const auto m = sonar::msisConfig(s);
    EXPECT_DOUBLE_EQ(m.beamWidth, deg2rad(2.0));
    EXPECT_DOUBLE_EQ(m.step, deg2rad(0.9));
    EXPECT_EQ(m.mode, sonar::ScanMode::Sector);
    EXPECT_DOUBLE_EQ(m.sectorStart, deg2rad(-45.0));
    EXPECT_DOUBLE_EQ(m.sectorStop, deg2rad(45.0));
    // The beam it renders: one beam as wide as the MSIS's, with its output fields.
    EXPECT_EQ(s.fls.beams, 1);
    EXPECT_DOUBLE_EQ(s.fls.fovHorizontal, deg2rad(2.0));
    EXPECT_DOUBLE_EQ(s.fls.apertureVertical, deg2rad(25.0));
    EXPECT_EQ(s.fls.bins, 800);
    EXPECT_DOUBLE_EQ(s.fls.maxRange, 30.0);
    EXPECT_DOUBLE_EQ(s.fls.gainDb, 6.0);
    EXPECT_EQ(s.fls.sampleType, sonar::SampleType::U8);
    EXPECT_DOUBLE_EQ(s.fls.dbMin, -90.0);
    // A ping every round trip to 30 m (40 ms at 1500 m/s) plus a 6 ms step.
    EXPECT_DOUBLE_EQ(s.pingRate(), 1.0 / (2.0 * 30.0 / acoustics::kSoundSpeedSeawater + 0.006));
    EXPECT_NO_THROW(daemon::validate(c));
}

TEST(RunConfig, KeysOfTheOtherKindAndBadScansAreNamed) {
    EXPECT_EQ(yamlError("sonars: [{type: msis, fov_deg: 30}]\n"),
              "FILE: sonars[0].fov_deg: not a key of an msis sonar but of an fls one (its own keys: "
              "beam_width_deg, aperture_deg, beams, step_deg, sector_start_deg, sector_stop_deg, mode, "
              "motor_step_time)");
    EXPECT_EQ(yamlError("sonars: [{step_deg: 1}]\n"),
              "FILE: sonars[0].step_deg: not a key of an fls sonar but of an msis one (its own keys: fov_deg, "
              "aperture_deg, beams, beam_width_deg, views)");
    EXPECT_EQ(yamlError("sonars: [{type: msis, mode: spiral}]\n"),
              "FILE: sonars[0].mode: expected continuous or sector, got 'spiral'");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{type: msis, step_deg: 0}]\n"),
              "sonars[0].step_deg: must be within (0, 90] degrees, got 0");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{type: msis, sector_start_deg: 10, sector_stop_deg: 5}]\n"),
              "sonars[0].sector_stop_deg: must be within (sector_start_deg, sector_start_deg + 360] degrees, got 5");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{type: msis, bins: 0}]\n"),
              "sonars[0].bins: must be within [1, 16384], got 0");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{type: msis, motor_step_time: .nan}]\n"),
              "sonars[0].motor_step_time: must be within [0, 10] s, got nan");
}

TEST(RunConfig, AcousticTermsAreReadAndTheirErrorsNamed) {
    test::TempDir dir;
    daemon::RunConfig c;
    daemon::loadConfigFile(dir.write("a.yaml", R"(
scene: x.sdf
sonars:
  - {acoustics: {tvg: 40log, beam_pattern: true, pulse_length: 1.0e-4, speckle: true, noise_floor_db: -90,
                 water: {temperature: 25, salinity: 35, depth: 1000, ph: 8}}}
  - {name: two, sound_speed: 1480, acoustics: {absorption: false, water: {temperature: 25}}}
)"),
                           c);
    const auto& a = c.sonars[0].fls.acoustics;
    EXPECT_EQ(a.tvg, acoustics::Tvg::Spreading40);
    EXPECT_TRUE(a.beamPattern && a.speckle && a.absorption);
    EXPECT_DOUBLE_EQ(a.pulseLength, 1e-4);
    ASSERT_TRUE(a.noiseFloorDb);
    EXPECT_DOUBLE_EQ(*a.noiseFloorDb, -90.0);
    // Water without a sound speed: Mackenzie's (its check value at 25 °C, 35 ppt, 1000 m).
    EXPECT_NEAR(c.sonars[0].fls.soundSpeed, 1550.744, 0.001);
    EXPECT_DOUBLE_EQ(c.sonars[1].fls.soundSpeed, 1480.0);  // a given sound speed stays
    EXPECT_FALSE(c.sonars[1].fls.acoustics.absorption);
    EXPECT_NO_THROW(daemon::validate(c));
    EXPECT_EQ(yamlError("sonars: [{acoustics: {tvg: 30log}}]\n"),
              "FILE: sonars[0].acoustics.tvg: expected off, 20log or 40log, got '30log'");
    EXPECT_EQ(
        yamlError("sonars: [{acoustics: {colour: red}}]\n").rfind("FILE: sonars[0].acoustics.colour: unknown key", 0),
        0u);
    EXPECT_EQ(yamlError("sonars: [{acoustics: {water: {ph: 8, tide: 1}}}]\n"),
              "FILE: sonars[0].acoustics.water.tide: unknown key (expected temperature, salinity, depth, ph, profile, "
              "profile_file)");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{acoustics: {pulse_length: -1}}]\n"),
              "sonars[0].acoustics.pulse_length: must be within [0, 0.1] s, got -1");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{sound_speed: 1500, acoustics: {water: {salinity: 80}}}]\n"),
              "sonars[0].acoustics.water.salinity: must be within [0, 45] ppt, got 80");
}

TEST(RunConfig, TheWaterColumnComesFromAListOrAFile) {
    test::TempDir dir;
    dir.write("cast.asvp", "( SoundVelocity 1.0 0 202612221000 0 0 -1 0 0 MVS01_00000 P 0003 )\n0 1520\n10 1490\n");
    daemon::RunConfig c;
    daemon::loadConfigFile(dir.write("w.yaml", R"(
sonars:
  - name: a
    acoustics:
      water: {depth: 5, profile: [[0, 1520], [5, 1519], [15, 1490]]}
      surface: {z: 12.5}
      refraction_max_edge: 0.5
  - name: b
    acoustics:
      water: {profile: [{depth: 0, temperature: 25}, {depth: 1000, temperature: 25, salinity: 35}]}
      refraction: false
  - {name: c, acoustics: {water: {profile_file: cast.asvp}, surface: {z: 0}}}
)"),
                           c);
    const auto& a = c.sonars[0].fls.acoustics;
    ASSERT_TRUE(a.profile && a.surfaceZ);
    EXPECT_EQ(a.profile->points().size(), 3u);
    EXPECT_DOUBLE_EQ(*a.surfaceZ, 12.5);
    EXPECT_DOUBLE_EQ(a.refractionMaxEdge, 0.5);
    EXPECT_TRUE(a.refraction);
    // The sonar assumes the profile's speed at its water's depth.
    EXPECT_DOUBLE_EQ(c.sonars[0].fls.soundSpeed, 1519.0);
    // Temperature and salinity through Mackenzie: its check value at 1000 m.
    EXPECT_NEAR(c.sonars[1].fls.acoustics.profile->speedAt(1000), 1550.744, 1e-3);
    EXPECT_FALSE(c.sonars[1].fls.acoustics.refraction);
    EXPECT_DOUBLE_EQ(c.sonars[2].fls.acoustics.profile->speedAt(5), 1505.0);
    c.scene = "x.sdf";
    EXPECT_NO_THROW(daemon::validate(c));
}

TEST(RunConfig, ABadProfileIsAConfigErrorNamingItsLine) {
    EXPECT_EQ(yamlError("sonars:\n  - acoustics:\n      water:\n        profile:\n          - [0, 1500]\n"
                        "          - [10, 1500]\n          - [5, 1490]\n"),
              "FILE: sonars[0].acoustics.water.profile[2] (line 7): depths must increase: 5 m follows 10 m");
    EXPECT_EQ(yamlError("sonars: [{acoustics: {water: {profile: [[0, 1500], [10, 2000]]}}}]\n"),
              "FILE: sonars[0].acoustics.water.profile[1] (line 1): speed must be within [1300, 1800] m/s, got 2000");
    EXPECT_EQ(yamlError("sonars: [{acoustics: {water: {profile: [[0, 1500]]}}}]\n"),
              "FILE: sonars[0].acoustics.water.profile: needs at least two points, got 1");
    EXPECT_EQ(yamlError("sonars: [{acoustics: {water: {profile: [[0, 1500], {depth: 9, temperature: 9}]}}}]\n"),
              "FILE: sonars[0].acoustics.water.profile[1] (line 1): mixes [depth, speed] points and {depth, "
              "temperature} samples; use one form");
    EXPECT_EQ(yamlError("sonars: [{acoustics: {water: {profile: [[0, fast], [9, 1500]]}}}]\n"),
              "FILE: sonars[0].acoustics.water.profile[0] (line 1) speed: expected a number, got 'fast'");
    const std::string missing = yamlError("sonars: [{acoustics: {water: {profile_file: none.svp}}}]\n");
    EXPECT_NE(missing.find("sonars[0].acoustics.water.profile_file: "), std::string::npos) << missing;
    EXPECT_NE(missing.find("none.svp: cannot read the sound-velocity profile"), std::string::npos) << missing;
    // A layered column needs the surface its depths are measured from.
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{acoustics: {water: {profile: [[0, 1520], [9, 1490]]}}}]\n"),
              "sonars[0].acoustics.water.profile: its depths are below the sea surface; give surface: {z: <the "
              "surface's world height>}, or refraction: false");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{acoustics: {refraction_max_edge: 0}}]\n"),
              "sonars[0].acoustics.refraction_max_edge: must be within [0.05, 100] m, got 0");
}

TEST(RunConfig, ASeabedTakesItsReflectionFromANamedMaterial) {
    test::TempDir dir;
    daemon::RunConfig c;
    daemon::loadConfigFile(dir.write("s.yaml", R"(
scene: x.sdf
sonars:
  - name: a
    acoustics:
      surface: {z: 0, wind_speed: 7.5}
      seabed: {z: -30, material: silt, roughness: 0.02}
      multipath: {order: 2}
  - {name: b, acoustics: {surface: {z: 0}, seabed: {z: -30, material: hull}, multipath: {order: 1}}}
materials: {hull: {density: 7850, sound_speed: 5960}}
)"),
                           c);
    const auto& b = *c.sonars[0].fls.acoustics.seabed;
    EXPECT_EQ(b.z, -30.0);
    EXPECT_EQ(b.material, "silt");
    EXPECT_EQ(b.density, 1700.0);  // the built-in silt's
    EXPECT_EQ(b.soundSpeed, 1575.0);
    EXPECT_EQ(b.roughness, 0.02);
    EXPECT_EQ(c.sonars[0].fls.acoustics.multipathOrder, 2);
    EXPECT_EQ(c.sonars[0].fls.acoustics.surfaceWindSpeed, 7.5);
    // A material the config adds after the sonars is found too.
    EXPECT_EQ(c.sonars[1].fls.acoustics.seabed->density, 7850.0);
    EXPECT_NO_THROW(daemon::validate(c));
}

TEST(RunConfig, ABadSeabedIsAConfigErrorNamingTheProblem) {
    const std::string unknown = yamlError("sonars: [{acoustics: {seabed: {z: -9, material: cheese}}}]\n");
    EXPECT_EQ(unknown.rfind("FILE: sonars[0].acoustics.seabed.material: unknown material 'cheese' (known: sand, ", 0),
              0u)
        << unknown;
    EXPECT_EQ(yamlError("sonars: [{acoustics: {seabed: {z: -9, material: foam}}}]\nmaterials: {foam: {lambert_mu: "
                        "0.01}}\n"),
              "FILE: sonars[0].acoustics.seabed.material: 'foam' has no density and sound_speed, which its "
              "reflection needs");
    EXPECT_EQ(yamlError("sonars: [{acoustics: {seabed: {material: sand}}}]\n"),
              "FILE: sonars[0].acoustics.seabed: needs z, the seabed's world height");
    EXPECT_EQ(yamlError("sonars: [{acoustics: {seabed: {z: -9, depth: 3}}}]\n"),
              "FILE: sonars[0].acoustics.seabed.depth: unknown key (expected z, material, roughness)");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{acoustics: {surface: {z: 0}, multipath: {order: 2}}}]\n"),
              "sonars[0].acoustics.multipath.order: 2 bounces off the seabed too; give seabed: {z: ...}");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{acoustics: {surface: {z: 0}, seabed: {z: 5}}}]\n"),
              "sonars[0].acoustics.seabed.z: must be below surface.z (0.000000), got 5.000000");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{acoustics: {surface: {z: 0, wind_speed: 0}}}]\n"),
              "sonars[0].acoustics.surface.wind_speed: must be within [0.1, 30] m/s, got 0");
    EXPECT_EQ(yamlError("sonars: [{acoustics: {surface: {z: 0, wind: 3}}}]\n"),
              "FILE: sonars[0].acoustics.surface.wind: unknown key (expected z, roughness, wind_speed)");
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{acoustics: {surface: {z: 0}, multipath: {order: 3}}}]\n"),
              "sonars[0].acoustics.multipath.order: must be 0 (off), 1 (the surface) or 2 (also the seabed, then "
              "the surface), got 3");
}

TEST(RunConfig, MaterialsChangeBuiltInsAndAddNewOnes) {
    test::TempDir dir;
    daemon::RunConfig c;
    daemon::loadConfigFile(dir.write("m.yaml",
                                     "materials: {sand: {lambert_mu_db: -30}, hull: {density: 7850, "
                                     "sound_speed: 5960, roughness: 0.1}}\n"),
                           c);
    const auto named = [&](const std::string& n) {
        return *std::find_if(c.materials.begin(), c.materials.end(), [&](const auto& m) { return m.name == n; });
    };
    EXPECT_NEAR(*named("sand").lambertMu, 1e-3, 1e-15);
    EXPECT_EQ(named("sand").density, 1900.0);  // what the config did not change stays
    EXPECT_EQ(named("hull").roughness, 0.1);
    EXPECT_FALSE(named("hull").lambertMu);
    EXPECT_EQ(c.materials.size(), acoustics::builtinMaterials().size() + 1);
    EXPECT_EQ(yamlError("materials: {goo: {density: 1000}}\n"),
              "FILE: materials.goo: density and sound_speed go together (the impedance ρc)");
    EXPECT_EQ(yamlError("materials: {sand: {colour: 1}}\n"),
              "FILE: materials.sand.colour: unknown key (expected lambert_mu, lambert_mu_db, density, sound_speed, "
              "roughness)");
    EXPECT_EQ(yamlError("materials: {sand: {roughness: 2}}\n"),
              "FILE: materials.sand.roughness: must be within [0, 1] rad, got 2");
}

TEST(RunConfig, PresetsSetTheirFieldsAndTheSonarsKeysOverrideThem) {
    test::TempDir dir;
    daemon::RunConfig c;
    daemon::loadConfigFile(dir.write("p.yaml", R"(
scene: x.sdf
sonars:
  - {name: paper, preset: cerqueira2016, bins: 750, acoustics: {water: {temperature: 20}}}
  - {name: head, type: msis, preset: ping360, max_range: 20}
)"),
                           c);
    const auto& paper = c.sonars[0].fls;
    EXPECT_EQ(paper.acoustics.law, acoustics::EchoLaw::Cerqueira2016);
    EXPECT_DOUBLE_EQ(rad2deg(paper.fovHorizontal), 120.0);
    EXPECT_EQ(paper.beams, 256);
    EXPECT_EQ(paper.bins, 750);                  // the sonar's own key wins
    EXPECT_DOUBLE_EQ(paper.soundSpeed, 1497.0);  // the preset's, not Mackenzie's for the water given
    EXPECT_DOUBLE_EQ(paper.acoustics.water.temperature, 20.0);
    EXPECT_DOUBLE_EQ(paper.acoustics.water.salinity, 0.0);  // the preset's, kept
    const auto& head = c.sonars[1];
    ASSERT_EQ(head.kind, &sonar::msisKind());
    EXPECT_EQ(sonar::msisConfig(head).bins, 1200);
    EXPECT_DOUBLE_EQ(sonar::msisConfig(head).maxRange, 20.0);
    EXPECT_DOUBLE_EQ(head.fls.maxRange, 20.0);
    EXPECT_NO_THROW(daemon::validate(c));
    EXPECT_EQ(yamlError("sonars: [{preset: gemini}]\n"),
              "FILE: sonars[0].preset: unknown preset 'gemini' (known: cerqueira2016, oculus_m750d_lf, "
              "oculus_m750d_hf, oculus_m1200d_lf, oculus_m1200d_hf, gemini_720is, ping360, r2sonic_2024)");
    EXPECT_EQ(yamlError("sonars: [{preset: ping360}]\n"),
              "FILE: sonars[0].preset: ping360 is a preset of an msis sonar; this sonar is an fls");
    EXPECT_EQ(yamlError("sonars: [{type: msis, preset: gemini_720is}]\n"),
              "FILE: sonars[0].preset: gemini_720is is a preset of an fls sonar; this sonar is an msis");
    EXPECT_EQ(yamlError("sonars: [{acoustics: {law: seed}}]\n"),
              "FILE: sonars[0].acoustics.law: expected physical or cerqueira2016, got 'seed'");
}

TEST(RunConfig, RealHeadPresetsHaveTheirReceiveBeamsAndSideLobes) {
    test::TempDir dir;
    daemon::RunConfig c;
    daemon::loadConfigFile(dir.write("p.yaml", R"(
scene: x.sdf
sonars:
  - {name: lf, preset: oculus_m750d_lf, max_range: 30}
  - {name: hf, preset: oculus_m750d_hf}
  - {name: gemini, preset: gemini_720is, beam_width_deg: 1.5}
  - {name: plain, beams: 100, fov_deg: 50}
)"),
                           c);
    const auto& lf = c.sonars[0].fls;
    EXPECT_DOUBLE_EQ(lf.frequency, 750e3);
    EXPECT_EQ(lf.beams, 512);
    EXPECT_DOUBLE_EQ(rad2deg(lf.beamWidth()), 1.0);
    EXPECT_DOUBLE_EQ(rad2deg(lf.beamSpacing()), 130.0 / 512);
    EXPECT_TRUE(lf.acoustics.beamPattern);
    EXPECT_DOUBLE_EQ(lf.maxRange, 30.0);  // the sonar's own key wins
    // HF is the same array at 1.2 MHz: L/λ grows by 1.6, so the widths shrink
    // to 2 asin(sin(w/2) / 1.6): 1° → 0.6250°, 20° → 12.46°.
    const auto& hf = c.sonars[1].fls;
    EXPECT_DOUBLE_EQ(hf.frequency, 1.2e6);
    EXPECT_NEAR(rad2deg(hf.beamWidth()), 2 * rad2deg(std::asin(std::sin(deg2rad(0.5)) / 1.6)), 1e-12);
    EXPECT_NEAR(rad2deg(hf.beamWidth()), 0.6250, 5e-5);
    EXPECT_NEAR(rad2deg(hf.apertureVertical), 12.46, 0.005);
    EXPECT_DOUBLE_EQ(hf.maxRange, 40.0);
    EXPECT_DOUBLE_EQ(hf.maxPingRate, 40.0);
    const auto& gemini = c.sonars[2].fls;
    EXPECT_DOUBLE_EQ(rad2deg(gemini.beamSpacing()), 0.25);  // the manual's effective resolution
    EXPECT_DOUBLE_EQ(rad2deg(gemini.beamWidth()), 1.5);
    const auto& plain = c.sonars[3].fls;
    EXPECT_DOUBLE_EQ(plain.beamWidth(), plain.beamSpacing());  // no width of its own: its spacing
    EXPECT_NO_THROW(daemon::validate(c));
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{fov_deg: 10, beam_width_deg: 11}]\n"),
              "sonars[0].beam_width_deg: must be at most fov_deg, got 11");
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

// Every registered head kind: found by its type, and each key of another
// kind's refused on it with the kinds that take the key named.
TEST(RunConfig, EachHeadKindTakesItsOwnKeysAndNamesTheOwnersOfOthers) {
    const auto& kinds = daemon::headKinds();
    ASSERT_EQ(kinds.size(), 4u);
    for (const daemon::HeadKind* kind : kinds) {
        EXPECT_EQ(&daemon::headKind(kind->type(), "type"), kind);
        const auto own = kind->keys();
        for (const daemon::HeadKind* other : kinds)
            for (const auto& key : other->keys()) {
                if (std::count(own.begin(), own.end(), key)) continue;
                std::string owners;
                for (const daemon::HeadKind* k : kinds) {
                    const auto keys = k->keys();
                    if (std::count(keys.begin(), keys.end(), key))
                        owners += std::string(owners.empty() ? "" : " or ") + k->type();
                }
                EXPECT_EQ(
                    yamlError("scene: x.sdf\nheads: [{type: " + std::string(kind->type()) + ", " + key + ": 1}]\n"),
                    "FILE: heads[0]." + key + ": applies to type " + owners + ", not " + kind->type());
            }
    }
    EXPECT_EQ(yamlError("scene: x.sdf\nheads: [{type: ping1d, colour: red}]\n"),
              "FILE: heads[0].colour: unknown key (expected name, type, mount, listen, timing, baud, discovery, "
              "db_min, db_max, model, status, send_to, talker, offset, rate, max_range)");
}
