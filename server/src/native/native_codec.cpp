#include "native/native_codec.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "acoustics/decibels.hpp"
#include "sonar/sample_encoding.hpp"

namespace sonarsim::native {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the wire is little-endian; add byte swapping");

v1::Pose3 toMessage(const Pose& pose) {
    v1::Pose3 m;
    m.mutable_position()->set_x(pose.Pos().X());
    m.mutable_position()->set_y(pose.Pos().Y());
    m.mutable_position()->set_z(pose.Pos().Z());
    m.mutable_orientation()->set_w(pose.Rot().W());
    m.mutable_orientation()->set_x(pose.Rot().X());
    m.mutable_orientation()->set_y(pose.Rot().Y());
    m.mutable_orientation()->set_z(pose.Rot().Z());
    return m;
}

Pose fromMessage(const v1::Pose3& m, const std::string& field) {
    const auto& p = m.position();
    const auto& q = m.orientation();
    for (const double v : {p.x(), p.y(), p.z()})
        if (!std::isfinite(v))
            throw InvalidMessage(v1::ERROR_CODE_INVALID_POSE,
                                 field + ".position: must be finite (got NaN or infinity)");
    for (const double v : {q.w(), q.x(), q.y(), q.z()})
        if (!std::isfinite(v))
            throw InvalidMessage(v1::ERROR_CODE_INVALID_POSE,
                                 field + ".orientation: must be finite (got NaN or infinity)");
    const double norm = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
    if (std::abs(norm - 1.0) > 1e-6)
        throw InvalidMessage(v1::ERROR_CODE_INVALID_POSE, field + ".orientation: quaternion norm is " +
                                                              std::to_string(norm) +
                                                              ", not 1 (send w = 1 for no rotation)");
    return Pose(Vec3(p.x(), p.y(), p.z()), Quat(q.w() / norm, q.x() / norm, q.y() / norm, q.z() / norm));
}

v1::DataType toMessage(sonar::SampleType type) {
    switch (type) {
        case sonar::SampleType::F32:
            return v1::DATA_TYPE_F32;
        case sonar::SampleType::U16:
            return v1::DATA_TYPE_U16;
        case sonar::SampleType::U8:
            return v1::DATA_TYPE_U8;
        case sonar::SampleType::F32Db:
            return v1::DATA_TYPE_F32_DB;
    }
    return v1::DATA_TYPE_UNSPECIFIED;
}

namespace {

v1::SonarType typeOf(const sonar::SonarSpec& spec) {
    return spec.msis ? v1::SONAR_TYPE_MSIS : spec.sss ? v1::SONAR_TYPE_SSS : v1::SONAR_TYPE_FLS;
}

// An SSS's frames and config have two beams, port and starboard; its spec.fls is one channel's.
constexpr std::uint32_t kSssBeams = 2;

v1::AcousticTerms toMessage(const acoustics::AcousticConfig& a) {
    v1::AcousticTerms m;
    m.set_law(a.law == acoustics::EchoLaw::Cerqueira2016 ? v1::ECHO_LAW_CERQUEIRA2016 : v1::ECHO_LAW_PHYSICAL);
    m.set_absorption(a.absorption);
    m.set_water_temperature(a.water.temperature);
    m.set_water_salinity(a.water.salinity);
    m.set_water_depth(a.water.depth);
    m.set_water_ph(a.water.pH);
    m.set_tvg(a.tvg == acoustics::Tvg::Off           ? v1::TVG_OFF
              : a.tvg == acoustics::Tvg::Spreading40 ? v1::TVG_40LOG
                                                     : v1::TVG_20LOG);
    m.set_beam_pattern(a.beamPattern);
    m.set_side_lobe_floor_db(a.sideLobeFloorDb);
    m.set_pulse_length(a.pulseLength);
    m.set_speckle(a.speckle);
    m.set_speckle_cell(a.speckleCell);
    m.set_noise_floor(a.noiseFloorDb.has_value());
    if (a.noiseFloorDb) m.set_noise_floor_db(*a.noiseFloorDb);
    m.set_gain_noise_db(a.gainNoiseDb);
    return m;
}

}  // namespace

v1::SonarConfig toMessage(const sonar::SonarSpec& spec) {
    const auto& c = spec.fls;
    v1::SonarConfig m;
    m.set_name(spec.name);
    m.set_type(typeOf(spec));
    *m.mutable_mount() = toMessage(spec.mount);
    m.set_fov(c.fovHorizontal);
    m.set_aperture(c.apertureVertical);
    m.set_beams(spec.sss ? kSssBeams : std::uint32_t(c.beams));
    m.set_bins(std::uint32_t(c.bins));
    m.set_min_range(c.minRange);
    m.set_max_range(c.maxRange);
    m.set_sound_speed(c.soundSpeed);
    m.set_frequency(c.frequency);
    m.set_gain_db(c.gainDb);
    m.set_seed(c.seed);
    m.set_max_ping_rate(c.maxPingRate);
    m.set_dtype(toMessage(c.sampleType));
    m.set_db_min(c.dbMin);
    m.set_db_max(c.dbMax);
    *m.mutable_acoustics() = toMessage(c.acoustics);
    if (spec.sss) m.set_tilt(spec.sss->tilt);
    if (spec.msis) {
        const auto& s = *spec.msis;
        m.set_step(s.step);
        m.set_sector_start(s.sectorStart);
        m.set_sector_stop(s.sectorStop);
        m.set_scan_mode(s.mode == sonar::ScanMode::Sector ? v1::SCAN_MODE_SECTOR : v1::SCAN_MODE_CONTINUOUS);
        m.set_motor_step_time(s.motorStepTime);
    }
    return m;
}

namespace {

[[noreturn]] void invalid(const std::string& text) { throw InvalidMessage(v1::ERROR_CODE_INVALID_CONFIG, text); }

// The MSIS fields of `u` into `m`; the fields both kinds have are the beam's.
void applyScan(sonar::MsisConfig& m, const sonar::FlsConfig& beam, const v1::SonarConfig& u) {
    if (u.has_beams() && u.beams() != 1) invalid("beams: an msis has one beam, got " + std::to_string(u.beams()));
    m = sonar::withBeam(m, beam);
    if (u.has_step()) m.step = u.step();
    if (u.has_sector_start()) m.sectorStart = u.sector_start();
    if (u.has_sector_stop()) m.sectorStop = u.sector_stop();
    if (u.has_scan_mode()) {
        switch (u.scan_mode()) {
            case v1::SCAN_MODE_CONTINUOUS:
                m.mode = sonar::ScanMode::Continuous;
                break;
            case v1::SCAN_MODE_SECTOR:
                m.mode = sonar::ScanMode::Sector;
                break;
            default:
                invalid("scan_mode: " + std::to_string(int(u.scan_mode())) + " is not continuous or sector");
        }
    }
    if (u.has_motor_step_time()) m.motorStepTime = u.motor_step_time();
}

// The terms `u` sets, into `a`; validated later with the rest of the config.
void applyTerms(acoustics::AcousticConfig& a, const v1::AcousticTerms& u) {
    if (u.has_law()) {
        switch (u.law()) {
            case v1::ECHO_LAW_PHYSICAL:
                a.law = acoustics::EchoLaw::Physical;
                break;
            case v1::ECHO_LAW_CERQUEIRA2016:
                a.law = acoustics::EchoLaw::Cerqueira2016;
                break;
            default:
                invalid("acoustics.law: " + std::to_string(int(u.law())) + " is not physical or cerqueira2016");
        }
    }
    if (u.has_absorption()) a.absorption = u.absorption();
    if (u.has_water_temperature()) a.water.temperature = u.water_temperature();
    if (u.has_water_salinity()) a.water.salinity = u.water_salinity();
    if (u.has_water_depth()) a.water.depth = u.water_depth();
    if (u.has_water_ph()) a.water.pH = u.water_ph();
    if (u.has_tvg()) {
        switch (u.tvg()) {
            case v1::TVG_OFF:
                a.tvg = acoustics::Tvg::Off;
                break;
            case v1::TVG_20LOG:
                a.tvg = acoustics::Tvg::Spreading20;
                break;
            case v1::TVG_40LOG:
                a.tvg = acoustics::Tvg::Spreading40;
                break;
            default:
                invalid("acoustics.tvg: " + std::to_string(int(u.tvg())) + " is not off, 20log or 40log");
        }
    }
    if (u.has_beam_pattern()) a.beamPattern = u.beam_pattern();
    if (u.has_side_lobe_floor_db()) a.sideLobeFloorDb = u.side_lobe_floor_db();
    if (u.has_pulse_length()) a.pulseLength = u.pulse_length();
    if (u.has_speckle()) a.speckle = u.speckle();
    if (u.has_speckle_cell()) a.speckleCell = u.speckle_cell();
    if (u.has_noise_floor_db()) a.noiseFloorDb = u.noise_floor_db();
    if (u.has_noise_floor() && !u.noise_floor()) a.noiseFloorDb.reset();
    if (u.has_noise_floor() && u.noise_floor() && !a.noiseFloorDb)
        invalid("acoustics.noise_floor: turning the floor on needs a noise_floor_db");
    if (u.has_gain_noise_db()) a.gainNoiseDb = u.gain_noise_db();
}

}  // namespace

bool setsScan(const v1::SonarConfig& u) {
    return u.has_step() || u.has_sector_start() || u.has_sector_stop() || u.has_scan_mode();
}

sonar::SonarSpec applyConfig(const sonar::SonarSpec& current, const v1::SonarConfig& u) {
    sonar::SonarSpec s = current;
    auto& c = s.fls;
    if (u.type() != v1::SONAR_TYPE_UNSPECIFIED && u.type() != typeOf(current))
        invalid("type: a sonar's type cannot be changed");
    if (!current.sss && u.has_tilt()) invalid("tilt: only an sss sonar has a tilt");
    if (current.sss && u.has_beams() && u.beams() != kSssBeams)
        invalid("beams: an sss has two beams (port and starboard), got " + std::to_string(u.beams()));
    if (!current.msis && (setsScan(u) || u.has_motor_step_time()))
        invalid("step, sector_start, sector_stop, scan_mode, motor_step_time: only an msis sonar has a scan");
    if (u.has_mount()) s.mount = fromMessage(u.mount(), "mount");
    // Counts arrive as uint32; beyond int they would wrap, so they are refused here.
    const auto count = [](std::uint32_t v, const char* field, int max) {
        if (v > std::uint32_t(std::numeric_limits<int>::max()))
            throw InvalidMessage(
                v1::ERROR_CODE_INVALID_CONFIG,
                std::string(field) + ": must be within [1, " + std::to_string(max) + "], got " + std::to_string(v));
        return int(v);
    };
    if (u.has_fov()) c.fovHorizontal = u.fov();
    if (u.has_aperture()) c.apertureVertical = u.aperture();
    if (u.has_beams()) c.beams = count(u.beams(), "beams", sonar::FlsLimits::kMaxBeams);
    if (u.has_bins()) c.bins = count(u.bins(), "bins", sonar::FlsLimits::kMaxBins);
    if (u.has_min_range()) c.minRange = u.min_range();
    if (u.has_max_range()) c.maxRange = u.max_range();
    if (u.has_sound_speed()) c.soundSpeed = u.sound_speed();
    if (u.has_frequency()) c.frequency = u.frequency();
    if (u.has_gain_db()) c.gainDb = u.gain_db();
    if (u.has_seed()) c.seed = u.seed();
    if (u.has_max_ping_rate()) c.maxPingRate = u.max_ping_rate();
    if (u.has_dtype()) {
        switch (u.dtype()) {
            case v1::DATA_TYPE_F32:
                c.sampleType = sonar::SampleType::F32;
                break;
            case v1::DATA_TYPE_U16:
                c.sampleType = sonar::SampleType::U16;
                break;
            case v1::DATA_TYPE_U8:
                c.sampleType = sonar::SampleType::U8;
                break;
            case v1::DATA_TYPE_F32_DB:
                c.sampleType = sonar::SampleType::F32Db;
                break;
            default:
                throw InvalidMessage(v1::ERROR_CODE_INVALID_CONFIG,
                                     "dtype: " + std::to_string(int(u.dtype())) + " is not f32, u16, u8 or f32_db");
        }
    }
    if (u.has_db_min()) c.dbMin = u.db_min();
    if (u.has_db_max()) c.dbMax = u.db_max();
    if (u.has_acoustics()) applyTerms(c.acoustics, u.acoustics());
    try {
        if (s.msis) {
            applyScan(*s.msis, c, u);
            sonar::validate(*s.msis);
            c = sonar::beamConfig(*s.msis, c);
        }
        if (s.sss) {
            *s.sss = sonar::withChannel(*s.sss, c);
            if (u.has_tilt()) s.sss->tilt = u.tilt();
            sonar::validate(*s.sss);
            c = sonar::channelConfig(*s.sss, c);
        }
        sonar::validate(c);
    } catch (const sonar::ConfigError& e) {
        throw InvalidMessage(v1::ERROR_CODE_INVALID_CONFIG, e.what());
    }
    return s;
}

v1::SonarFrame toMessage(const sonar::SonarFrame& f, const sonar::SonarSpec& spec) {
    const auto& c = spec.fls;
    v1::SonarFrame m;
    m.set_sonar(spec.name);
    m.set_ping_number(f.pingNumber);
    m.set_stamp(f.timestamp);
    *m.mutable_sonar_pose() = toMessage(f.sonarPose);
    m.set_frequency(f.frequency);
    m.set_sound_speed(f.soundSpeed);
    m.mutable_tx_beamwidths()->Resize(int(f.beams()), float(f.aperture));
    m.mutable_rx_beamwidths()->Resize(int(f.beams()), float(f.beamWidth));
    m.mutable_beam_azimuths()->Add(f.beamAzimuths.begin(), f.beamAzimuths.end());
    m.mutable_beam_elevations()->Resize(int(f.beams()), spec.sss ? float(-spec.sss->tilt) : 0.0f);
    m.mutable_ranges()->Add(f.binRanges.begin(), f.binRanges.end());
    m.set_bin_length(f.binLength);
    m.set_beams(std::uint32_t(f.beams()));
    m.set_bins(std::uint32_t(f.bins()));
    m.set_dtype(toMessage(c.sampleType));
    m.set_db_min(c.dbMin);
    m.set_db_max(c.dbMax);
    m.set_data(sonar::encodeSamples(f.data, c.sampleType, c.dbMin, c.dbMax));
    for (const auto& r : f.firstReturns) {
        m.add_first_return_ranges(r.range);
        m.add_first_return_intensities(r.intensity);
        m.add_first_return_confidences(r.confidence);
    }
    return m;
}

}  // namespace sonarsim::native
