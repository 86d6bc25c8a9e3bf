#include "native/native_codec.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>

#include "acoustics/decibels.hpp"
#include "sonar/sample_encoding.hpp"
#include "sonar/sonar_kind.hpp"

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

namespace pb = google::protobuf;

std::string upper(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return char(std::toupper(c)); });
    return text;
}

// The value of an enum that ends in _NAME: SONAR_TYPE_MSIS for msis, DATA_TYPE_F32_DB for f32_db.
const pb::EnumValueDescriptor* enumValueNamed(const pb::EnumDescriptor& e, const std::string& name) {
    const std::string suffix = "_" + upper(name);
    for (int i = 0; i < e.value_count(); ++i) {
        const std::string& n = e.value(i)->name();
        if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
            return e.value(i);
    }
    return nullptr;
}

// A kind's SonarType is the one named after it.
v1::SonarType typeOf(const sonar::SonarSpec& spec) {
    const auto* v = enumValueNamed(*v1::SonarType_descriptor(), spec.kind->type());
    if (!v) throw std::logic_error("protocol: no SonarType for the " + spec.kind->type() + " kind");
    return v1::SonarType(v->number());
}

// The SonarConfig field of a table row; every row that names one names a real one (test_field_table).
const pb::FieldDescriptor& wireField(const sonar::Field& f) {
    const pb::FieldDescriptor* d = v1::SonarConfig::descriptor()->FindFieldByName(f.proto);
    if (!d) throw std::logic_error("field table: SonarConfig has no field " + f.proto);
    return *d;
}

void writeField(v1::SonarConfig& m, const sonar::Field& f, const sonar::FieldValue& v) {
    const pb::FieldDescriptor& d = wireField(f);
    const pb::Reflection& r = *m.GetReflection();
    switch (d.cpp_type()) {
        case pb::FieldDescriptor::CPPTYPE_DOUBLE:
            return r.SetDouble(&m, &d, std::get<double>(v) * f.perUnit);
        case pb::FieldDescriptor::CPPTYPE_UINT32:
            return r.SetUInt32(&m, &d, std::uint32_t(std::get<double>(v)));
        case pb::FieldDescriptor::CPPTYPE_UINT64:
            return r.SetUInt64(&m, &d, std::get<std::uint64_t>(v));
        case pb::FieldDescriptor::CPPTYPE_ENUM: {
            const auto* e = enumValueNamed(*d.enum_type(), std::get<std::string>(v));
            if (!e) throw std::logic_error("protocol: " + d.name() + " has no value for " + std::get<std::string>(v));
            return r.SetEnum(&m, &d, e);
        }
        default:
            throw std::logic_error("field table: " + d.name() + " is of a type the codec does not map");
    }
}

[[noreturn]] void invalid(const std::string& text) { throw InvalidMessage(v1::ERROR_CODE_INVALID_CONFIG, text); }

// The value `m` sets in `d`, in the row's unit.
sonar::FieldValue readField(const v1::SonarConfig& m, const pb::FieldDescriptor& d, const sonar::Field& f) {
    const pb::Reflection& r = *m.GetReflection();
    switch (d.cpp_type()) {
        case pb::FieldDescriptor::CPPTYPE_DOUBLE:
            return r.GetDouble(m, &d) / f.perUnit;
        case pb::FieldDescriptor::CPPTYPE_UINT32: {
            // Counts beyond int would wrap: refused here, in the words of the row's limits.
            const std::uint32_t v = r.GetUInt32(m, &d);
            if (v > std::uint32_t(std::numeric_limits<int>::max()))
                invalid(d.name() + ": must be within " + (f.limits ? f.limits->text() : "[0, 2^31)") + ", got " +
                        std::to_string(v));
            return double(v);
        }
        case pb::FieldDescriptor::CPPTYPE_UINT64:
            return r.GetUInt64(m, &d);
        case pb::FieldDescriptor::CPPTYPE_ENUM: {
            const int number = r.GetEnumValue(m, &d);
            for (const auto& choice : f.choices) {
                const auto* e = enumValueNamed(*d.enum_type(), choice);
                if (e && e->number() == number) return choice;
            }
            invalid(d.name() + ": " + std::to_string(number) + " is not " + sonar::oneOf(f.choices));
        }
        default:
            throw std::logic_error("field table: " + d.name() + " is of a type the codec does not map");
    }
}

// The fields of SonarConfig that every kind has, outside the table.
bool everyKindHas(const pb::FieldDescriptor& d) {
    return d.name() == "name" || d.name() == "type" || d.name() == "mount" || d.name() == "acoustics";
}

// The row of `kind` that maps the wire field `d`, or null.
const sonar::Field* rowOf(const sonar::SonarKind& kind, const pb::FieldDescriptor& d) {
    for (const auto& f : kind.fields())
        if (f.proto == d.name()) return &f;
    return nullptr;
}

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
    v1::SonarConfig m;
    m.set_name(spec.name);
    m.set_type(typeOf(spec));
    *m.mutable_mount() = toMessage(spec.mount);
    for (const auto& f : spec.kind->fields()) {
        if (f.proto.empty()) continue;
        if (const auto v = f.get(spec)) writeField(m, f, *v);
    }
    *m.mutable_acoustics() = toMessage(spec.fls.acoustics);
    return m;
}

namespace {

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

bool restartsScan(const sonar::SonarSpec& spec, const v1::SonarConfig& u) {
    std::vector<const pb::FieldDescriptor*> given;
    u.GetReflection()->ListFields(u, &given);
    for (const auto* d : given)
        if (const sonar::Field* f = rowOf(*spec.kind, *d); f && f->restartsScan) return true;
    return false;
}

sonar::SonarSpec applyConfig(const sonar::SonarSpec& current, const v1::SonarConfig& u) {
    sonar::SonarSpec s = current;
    if (u.type() != v1::SONAR_TYPE_UNSPECIFIED && u.type() != typeOf(current))
        invalid("type: a sonar's type cannot be changed");
    if (u.has_mount()) s.mount = fromMessage(u.mount(), "mount");
    std::vector<const pb::FieldDescriptor*> given;
    u.GetReflection()->ListFields(u, &given);
    for (const auto* d : given) {
        if (everyKindHas(*d)) continue;
        const sonar::Field* f = rowOf(*current.kind, *d);
        if (!f) invalid(d->name() + ": not a field of an " + current.kind->type() + " sonar");
        try {
            f->set(s, readField(u, *d, *f));
        } catch (const sonar::ConfigError& e) {
            const std::string what = e.what();
            invalid(what.rfind(f->key + ":", 0) == 0 ? d->name() + what.substr(f->key.size()) : what);
        }
    }
    if (u.has_acoustics()) applyTerms(s.fls.acoustics, u.acoustics());
    try {
        sonar::validate(s);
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
    m.mutable_beam_elevations()->Resize(int(f.beams()), f.beamElevation);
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
    m.mutable_bottom_depths()->Add(f.bottomDepths.begin(), f.bottomDepths.end());
    return m;
}

}  // namespace sonarsim::native
