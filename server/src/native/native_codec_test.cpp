// The native protocol's codec over the internal frame.
#include "native/native_codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "sonar/msis/msis_kind.hpp"
#include "sonar/sample_encoding.hpp"
#include "sonarsim_protocol/framing.hpp"

using namespace sonarsim;
namespace v1 = sonarsim::v1;

namespace {

std::string invalid(const std::function<void()>& f, v1::ErrorCode expected) {
    try {
        f();
    } catch (const native::InvalidMessage& e) {
        EXPECT_EQ(e.code(), expected);
        return e.what();
    }
    return "";
}

}  // namespace

TEST(NativeHead, QuantisesEnergyOnTheDbWindow) {
    // [-100, -20] dB over 255 codes: 1e-5 is -50 dB, (50 / 80) · 255 = 159.375.
    const std::vector<float> energy{0.0f, 1e-5f, 1e-12f, 1.0f, -1.0f};
    const std::string u8 = sonar::encodeSamples(energy, sonar::SampleType::U8, -100, -20);
    ASSERT_EQ(u8.size(), 5u);
    EXPECT_EQ(std::uint8_t(u8[0]), 0);  // no echo
    EXPECT_EQ(std::uint8_t(u8[1]), 159);
    EXPECT_EQ(std::uint8_t(u8[2]), 0);    // below the window
    EXPECT_EQ(std::uint8_t(u8[3]), 255);  // above it
    EXPECT_EQ(std::uint8_t(u8[4]), 0);
    // u16: (50 / 80) · 65535 = 40959.375 → 40959 = 0x9FFF, little-endian.
    const std::string u16 = sonar::encodeSamples({1e-5f}, sonar::SampleType::U16, -100, -20);
    ASSERT_EQ(u16.size(), 2u);
    EXPECT_EQ(std::uint8_t(u16[0]), 0xFF);
    EXPECT_EQ(std::uint8_t(u16[1]), 0x9F);
    const std::string f32 = sonar::encodeSamples({1.5f}, sonar::SampleType::F32, -100, -20);
    EXPECT_EQ(f32, std::string("\x00\x00\xc0\x3f", 4));  // IEEE 754 1.5, little-endian
    // f32 dB: 1e-5 is −50 dB; no echo and below the window are −100, above it −20.
    const std::string db = sonar::encodeSamples(energy, sonar::SampleType::F32Db, -100, -20);
    ASSERT_EQ(db.size(), 5u * 4u);
    float v[5];
    std::memcpy(v, db.data(), sizeof v);
    EXPECT_FLOAT_EQ(v[0], -100.0f);
    EXPECT_NEAR(v[1], -50.0f, 1e-4);
    EXPECT_FLOAT_EQ(v[2], -100.0f);
    EXPECT_FLOAT_EQ(v[3], -20.0f);
    EXPECT_FLOAT_EQ(v[4], -100.0f);
}

TEST(NativeHead, LongU8FramesQuantiseAsTheDefinitionSaysEverySample) {
    // A frame as long as a fan's takes a table, not a logarithm a sample: each
    // code must still be round((10 log10 E − db_min) · s), s = 255 / (db_max −
    // db_min), in that order (at a tie, as at 60 dB on [−300, 100], the order
    // decides), clamped, and 0 for no echo. Tried on random floats of every
    // magnitude, on each code's boundary and a few floats either side, and on
    // windows narrower than the table's buckets and wider than the floats.
    for (const auto& [dbMin, dbMax] : {std::pair{-100.0, -20.0}, {-60.0, -55.0}, {-300.0, 100.0}}) {
        std::vector<float> energy{0.0f,
                                  -0.0f,
                                  -1.0f,
                                  std::numeric_limits<float>::quiet_NaN(),
                                  std::numeric_limits<float>::infinity(),
                                  std::numeric_limits<float>::denorm_min(),
                                  std::numeric_limits<float>::max()};
        std::mt19937 random(7);
        std::uniform_int_distribution<std::uint32_t> bits(0, 0x7F7FFFFFu);
        for (int i = 0; i < 20000; ++i) {
            const std::uint32_t b = bits(random);
            float e;
            std::memcpy(&e, &b, sizeof e);
            energy.push_back(e);
        }
        const double step = (dbMax - dbMin) / 255.0;
        for (int k = 0; k <= 256; ++k) {
            float e = float(std::pow(10.0, (dbMin + (k - 0.5) * step) / 10.0));
            for (int n = 0; n < 3; ++n) e = std::nextafter(e, 0.0f);
            for (int n = 0; n < 7; ++n, e = std::nextafter(e, std::numeric_limits<float>::infinity()))
                energy.push_back(e);
        }
        const std::string codes = sonar::encodeSamples(energy, sonar::SampleType::U8, dbMin, dbMax);
        ASSERT_EQ(codes.size(), energy.size());
        for (std::size_t i = 0; i < energy.size(); ++i) {
            const double e = energy[i];
            const double s = 255.0 / (dbMax - dbMin);
            const double expected =
                e > 0.0 ? std::clamp(std::round((10.0 * std::log10(e) - dbMin) * s), 0.0, 255.0) : 0.0;
            ASSERT_EQ(std::uint8_t(codes[i]), std::uint8_t(expected))
                << "E = " << e << " on [" << dbMin << ", " << dbMax << "]";
        }
    }
}

TEST(NativeHead, RefusesPosesThatAreNotPoses) {
    v1::Pose3 p;
    p.mutable_orientation()->set_w(1);
    EXPECT_EQ(invalid([&] { native::fromMessage(p, "vehicle"); }, v1::ERROR_CODE_INVALID_POSE), "");
    p.mutable_position()->set_y(NAN);
    EXPECT_EQ(invalid([&] { native::fromMessage(p, "vehicle"); }, v1::ERROR_CODE_INVALID_POSE),
              "vehicle.position: must be finite (got NaN or infinity)");
    p.mutable_position()->set_y(0);
    p.mutable_orientation()->set_w(2);
    EXPECT_EQ(invalid([&] { native::fromMessage(p, "mount"); }, v1::ERROR_CODE_INVALID_POSE),
              "mount.orientation: quaternion norm is 2.000000, not 1 (send w = 1 for no rotation)");
    // A 90° yaw survives the round trip.
    const Pose yaw(1, 2, 3, 0, 0, kPi / 2);
    const Pose back = native::fromMessage(native::toMessage(yaw), "vehicle");
    EXPECT_NEAR(back.Rot().Yaw(), kPi / 2, 1e-12);
    EXPECT_EQ(back.Pos(), yaw.Pos());
}

TEST(NativeHead, AppliesOnlyTheFieldsAnUpdateSets) {
    sonar::SonarSpec spec;
    v1::SonarConfig update;
    update.set_beams(64);
    const auto applied = native::applyConfig(spec, update);
    EXPECT_EQ(applied.fls.beams, 64);
    EXPECT_EQ(applied.fls.bins, spec.fls.bins);
    EXPECT_EQ(applied.fls.maxRange, spec.fls.maxRange);
    update.set_bins(0);
    EXPECT_EQ(invalid([&] { native::applyConfig(spec, update); }, v1::ERROR_CODE_INVALID_CONFIG),
              "bins: must be within [1, 16384], got 0");
    update.Clear();
    update.set_beams(4000000000u);  // beyond int: refused, not wrapped
    EXPECT_EQ(invalid([&] { native::applyConfig(spec, update); }, v1::ERROR_CODE_INVALID_CONFIG),
              "beams: must be within [1, 2048], got 4000000000");
    update.Clear();
    update.set_dtype(v1::DataType(9));
    EXPECT_EQ(invalid([&] { native::applyConfig(spec, update); }, v1::ERROR_CODE_INVALID_CONFIG),
              "dtype: 9 is not f32, u16, u8 or f32_db");
    // Every field of a reply is set, in SI units.
    const auto m = native::toMessage(spec);
    EXPECT_TRUE(m.has_fov() && m.has_db_max() && m.has_seed());
    EXPECT_DOUBLE_EQ(m.fov(), spec.fls.fovHorizontal);
}

TEST(NativeHead, AcousticTermsGoBothWaysAndBadOnesAreNamed) {
    sonar::SonarSpec spec;
    const auto m = native::toMessage(spec);
    ASSERT_TRUE(m.has_acoustics());
    EXPECT_EQ(m.acoustics().tvg(), v1::TVG_20LOG);
    EXPECT_TRUE(m.acoustics().absorption());
    EXPECT_FALSE(m.acoustics().noise_floor());
    EXPECT_FALSE(m.acoustics().has_noise_floor_db());
    v1::SonarConfig update;
    update.mutable_acoustics()->set_tvg(v1::TVG_40LOG);
    update.mutable_acoustics()->set_speckle(true);
    update.mutable_acoustics()->set_noise_floor_db(-80.0);
    update.mutable_acoustics()->set_law(v1::ECHO_LAW_CERQUEIRA2016);
    const auto applied = native::applyConfig(spec, update);
    EXPECT_EQ(applied.fls.acoustics.tvg, acoustics::Tvg::Spreading40);
    EXPECT_TRUE(applied.fls.acoustics.speckle);
    EXPECT_EQ(applied.fls.acoustics.noiseFloorDb, -80.0);
    EXPECT_EQ(applied.fls.acoustics.law, acoustics::EchoLaw::Cerqueira2016);
    EXPECT_TRUE(applied.fls.acoustics.absorption);  // not in the update: kept
    v1::SonarConfig off;
    off.mutable_acoustics()->set_noise_floor(false);
    EXPECT_FALSE(native::applyConfig(applied, off).fls.acoustics.noiseFloorDb);
    off.mutable_acoustics()->set_noise_floor(true);  // on, but at which level?
    EXPECT_EQ(invalid([&] { native::applyConfig(spec, off); }, v1::ERROR_CODE_INVALID_CONFIG),
              "acoustics.noise_floor: turning the floor on needs a noise_floor_db");
    v1::SonarConfig bad;
    bad.mutable_acoustics()->set_water_ph(12.0);
    EXPECT_EQ(invalid([&] { native::applyConfig(spec, bad); }, v1::ERROR_CODE_INVALID_CONFIG),
              "acoustics.water.ph: must be within [6, 9], got 12");
    bad.Clear();
    bad.mutable_acoustics()->set_tvg(v1::Tvg(7));
    EXPECT_EQ(invalid([&] { native::applyConfig(spec, bad); }, v1::ERROR_CODE_INVALID_CONFIG),
              "acoustics.tvg: 7 is not off, 20log or 40log");
}

TEST(NativeHead, AnMsisConfigCarriesItsScanAndKeepsOneBeam) {
    const sonar::SonarSpec spec = sonar::msisSpec(sonar::MsisConfig{});
    const auto m = native::toMessage(spec);
    EXPECT_EQ(m.type(), v1::SONAR_TYPE_MSIS);
    EXPECT_EQ(m.beams(), 1u);
    EXPECT_DOUBLE_EQ(m.fov(), deg2rad(3.0));  // the beam's width
    EXPECT_DOUBLE_EQ(m.step(), deg2rad(1.8));
    EXPECT_EQ(m.scan_mode(), v1::SCAN_MODE_CONTINUOUS);
    EXPECT_TRUE(m.has_sector_start() && m.has_sector_stop() && m.has_motor_step_time());

    v1::SonarConfig update;
    update.set_fov(deg2rad(2.0));
    update.set_max_range(20.0);
    update.set_scan_mode(v1::SCAN_MODE_SECTOR);
    update.set_sector_start(-0.5);
    update.set_sector_stop(0.5);
    update.set_gain_db(3.0);
    EXPECT_TRUE(native::restartsScan(spec, update));
    const auto applied = native::applyConfig(spec, update);
    ASSERT_EQ(applied.kind, &sonar::msisKind());
    const sonar::MsisConfig scan = sonar::msisConfig(applied);
    EXPECT_DOUBLE_EQ(scan.beamWidth, deg2rad(2.0));
    EXPECT_DOUBLE_EQ(scan.maxRange, 20.0);
    EXPECT_EQ(scan.mode, sonar::ScanMode::Sector);
    EXPECT_DOUBLE_EQ(scan.sectorStop, 0.5);
    EXPECT_DOUBLE_EQ(applied.fls.fovHorizontal, deg2rad(2.0));
    EXPECT_DOUBLE_EQ(applied.fls.maxRange, 20.0);
    EXPECT_EQ(applied.fls.beams, 1);
    EXPECT_DOUBLE_EQ(applied.fls.gainDb, 3.0);

    update.Clear();
    update.set_motor_step_time(0.01);
    EXPECT_FALSE(native::restartsScan(spec, update));  // the head keeps its place
    update.set_beams(2);
    EXPECT_EQ(invalid([&] { native::applyConfig(spec, update); }, v1::ERROR_CODE_INVALID_CONFIG),
              "beams: an msis has one beam, got 2");
    update.Clear();
    update.set_sector_stop(10.0);
    EXPECT_EQ(
        invalid([&] { native::applyConfig(spec, update); }, v1::ERROR_CODE_INVALID_CONFIG).rfind("sector_stop_deg:", 0),
        0u);
    update.Clear();
    update.set_type(v1::SONAR_TYPE_FLS);
    EXPECT_EQ(invalid([&] { native::applyConfig(spec, update); }, v1::ERROR_CODE_INVALID_CONFIG),
              "type: a sonar's type cannot be changed");
    // An FLS has no scan.
    update.Clear();
    update.set_step(0.1);
    EXPECT_EQ(invalid([&] { native::applyConfig(sonar::SonarSpec{}, update); }, v1::ERROR_CODE_INVALID_CONFIG),
              "step: not a field of an fls sonar");
    EXPECT_FALSE(native::toMessage(sonar::SonarSpec{}).has_step());
}

TEST(NativeHead, FramesCarryPerBeamWidthsAndTheirShape) {
    sonar::SonarSpec spec;
    spec.name = "bow";
    sonar::SonarFrame f;
    f.beamAzimuths = {-0.1f, 0.0f, 0.1f};
    f.binRanges = {1.0f, 2.0f};
    f.data.assign(6, 0.25f);
    f.beamWidth = 0.1;
    f.aperture = 0.35;
    f.frequency = 350e3;
    const auto m = native::toMessage(f, spec);
    EXPECT_EQ(m.sonar(), "bow");
    EXPECT_EQ(m.beams(), 3u);
    EXPECT_EQ(m.bins(), 2u);
    ASSERT_EQ(m.rx_beamwidths_size(), 3);
    EXPECT_FLOAT_EQ(m.rx_beamwidths(2), 0.1f);
    EXPECT_FLOAT_EQ(m.tx_beamwidths(0), 0.35f);
    EXPECT_EQ(m.beam_elevations_size(), 3);
    EXPECT_EQ(m.data().size(), 6u * 4u);
    EXPECT_EQ(m.dtype(), v1::DATA_TYPE_F32);
}
