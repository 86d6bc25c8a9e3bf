// The multibeam echo sounder: its config and preset, and its soundings from
// a frame worked out by hand. Its pings on the renderer are in
// tests/integration/cpp/mbes_render_test.cpp.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/run_config.hpp"
#include "native/native_codec.hpp"
#include "sonar/mbes/bathymetry.hpp"
#include "sonar/mbes/mbes_kind.hpp"
#include "test_support.hpp"

using namespace sonarsim;
using namespace sonarsim::test;
namespace v1 = sonarsim::v1;

namespace {

// A frame of one beam per angle in `azimuths`, `bins` bins of `binLength` from 0, all silent.
sonar::SonarFrame silentFrame(const std::vector<float>& azimuths, std::size_t bins, float binLength) {
    sonar::SonarFrame f;
    f.beamAzimuths = azimuths;
    f.binLength = binLength;
    for (std::size_t k = 0; k < bins; ++k) f.binRanges.push_back((float(k) + 0.5f) * binLength);
    f.data.assign(azimuths.size() * bins, 0.0f);
    return f;
}

}  // namespace

// ---- config -----------------------------------------------------------------

TEST(MbesConfig, ATypeAloneIsAFanOf256BeamsOver130DegreesOneDegreeAlongTrack) {
    const daemon::RunConfig c = loadYaml("sonars: [{type: mbes}]\n");
    const sonar::SonarSpec& s = c.sonars[0];
    EXPECT_EQ(s.kind, &sonar::mbesKind());
    EXPECT_EQ(s.name, "mbes");
    EXPECT_EQ(s.fls.beams, 256);
    EXPECT_DOUBLE_EQ(rad2deg(s.fls.fovHorizontal), 130.0);
    EXPECT_DOUBLE_EQ(rad2deg(s.fls.apertureVertical), 1.0);
    EXPECT_EQ(s.fls.bins, 1000);
    EXPECT_DOUBLE_EQ(s.fls.maxRange, 100.0);
    // One round trip to 100 m at 1500 m/s: 7.5 pings a second.
    EXPECT_DOUBLE_EQ(s.pingRate(), acoustics::kSoundSpeedSeawater / 200.0);
}

TEST(MbesConfig, ItsKeysAndTheR2Sonic2024PresetAreRead) {
    const daemon::RunConfig c =
        loadYaml("sonars: [{type: mbes, preset: r2sonic_2024, swath_deg: 120, along_track_deg: 2, max_range: 60}]\n");
    const auto& f = c.sonars[0].fls;
    EXPECT_DOUBLE_EQ(f.frequency, 400e3);  // the preset's
    EXPECT_EQ(f.beams, 256);
    EXPECT_DOUBLE_EQ(rad2deg(*f.receiveBeamWidth), 0.5);
    EXPECT_DOUBLE_EQ(f.maxPingRate, 60.0);
    EXPECT_TRUE(f.acoustics.beamPattern);
    EXPECT_DOUBLE_EQ(rad2deg(f.fovHorizontal), 120.0);  // the sonar's own keys win
    EXPECT_DOUBLE_EQ(rad2deg(f.apertureVertical), 2.0);
    EXPECT_DOUBLE_EQ(f.maxRange, 60.0);
    // Without its own swath, the preset's widest opening.
    EXPECT_DOUBLE_EQ(rad2deg(loadYaml("sonars: [{type: mbes, preset: r2sonic_2024}]\n").sonars[0].fls.fovHorizontal),
                     160.0);
    EXPECT_EQ(yamlError("scene: x.sdf\nsonars: [{type: mbes, swath_deg: 200}]\n"),
              "sonars[0].swath_deg: must be within [0.1, 180] degrees, got 200");
    EXPECT_EQ(yamlError("sonars: [{type: mbes, fov_deg: 90}]\n"),
              "FILE: sonars[0].fov_deg: not a key of an mbes sonar but of an fls one (its own keys: swath_deg, "
              "along_track_deg, beams, beam_width_deg)");
}

TEST(MbesConfig, OnTheWireItIsAnMbesWhoseFovIsTheSwath) {
    const sonar::SonarSpec spec = sonar::mbesKind().defaults();
    const v1::SonarConfig m = native::toMessage(spec);
    EXPECT_EQ(m.type(), v1::SONAR_TYPE_MBES);
    EXPECT_DOUBLE_EQ(m.fov(), deg2rad(130.0));
    EXPECT_DOUBLE_EQ(m.aperture(), deg2rad(1.0));
    EXPECT_EQ(m.beams(), 256u);
    v1::SonarConfig update;
    update.set_fov(deg2rad(90.0));
    update.set_beams(128);
    const sonar::SonarSpec applied = native::applyConfig(spec, update);
    EXPECT_DOUBLE_EQ(applied.fls.fovHorizontal, deg2rad(90.0));
    EXPECT_EQ(applied.fls.beams, 128);
    update.Clear();
    update.set_tilt(0.1);
    try {
        native::applyConfig(spec, update);
        ADD_FAILURE() << "an mbes took a tilt";
    } catch (const native::InvalidMessage& e) {
        EXPECT_STREQ(e.what(), "tilt: not a field of an mbes sonar");
    }
}

// ---- soundings from a frame, by hand ----------------------------------------

TEST(MbesSoundings, AnEchoIsPlacedAtItsCentroidAndItsDepthAlongTheBeamAngle) {
    // 0.1 m bins; beam 0 at nadir, beam 1 at 60° to starboard.
    sonar::SonarFrame f = silentFrame({0.0f, float(deg2rad(60.0))}, 400, 0.1f);
    // Beam 0: bins 200 and 201 (centres 20.05, 20.15 m), energies 2 and 3,
    // both at half the peak or more: centroid (2 · 20.05 + 3 · 20.15) / 5 = 20.11 m.
    // A weaker bin before them (below half the peak) is not part of the echo.
    f.data[199] = 1.0f;
    f.data[200] = 2.0f;
    f.data[201] = 3.0f;
    // Beam 1: three equal bins 300–302 (30.05, 30.15, 30.25): centroid 30.15 m.
    for (std::size_t k = 300; k < 303; ++k) f.data[400 + k] = 2.0f;
    const auto s = sonar::soundings(f);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_NEAR(s[0].range, 20.11, 1e-5);
    EXPECT_NEAR(s[0].depth, 20.11, 1e-5);
    EXPECT_NEAR(s[0].across, 0.0, 1e-6);
    EXPECT_FLOAT_EQ(s[0].intensity, 3.0f);
    EXPECT_NEAR(s[1].range, 30.15, 1e-5);
    EXPECT_NEAR(s[1].depth, 30.15 * 0.5, 1e-4);                  // cos 60°
    EXPECT_NEAR(s[1].across, 30.15 * std::sqrt(3.0) / 2, 1e-4);  // sin 60°
    // Silent water (median 0): the detector trusts both fully, so quality is
    // clamp((QF − 1) / 1.5) with QF = log10(R / σR), σR² = spread² + δ²/12.
    const auto quality = [](double range, double spread2) {
        const double qf = std::log10(range / std::sqrt(spread2 + 0.01 / 12.0));
        return std::clamp((qf - 1.0) / 1.5, 0.0, 1.0);
    };
    // Beam 0's spread: weights 0.4 and 0.6, 0.1 m apart: variance 0.1² · 0.24.
    EXPECT_NEAR(s[0].quality, quality(20.11, 0.01 * 0.24), 1e-5);
    EXPECT_NEAR(s[1].quality, quality(30.15, 0.01 * 2.0 / 3.0), 1e-5);
}

TEST(MbesSoundings, AnEchoCutOffByTheRangeWindowHasNoQualityAndASilentBeamNoSounding) {
    sonar::SonarFrame f = silentFrame({0.0f, 0.1f}, 100, 0.1f);
    f.data[98] = f.data[99] = 1.0f;  // beam 0's last two bins: the echo runs on past max_range
    const auto s = sonar::soundings(f);
    EXPECT_GT(s[0].range, 9.8f);
    EXPECT_EQ(s[0].quality, 0.0f);
    EXPECT_EQ(s[1].range, 0.0f);
    EXPECT_EQ(s[1].depth, 0.0f);
    EXPECT_EQ(s[1].quality, 0.0f);
}
