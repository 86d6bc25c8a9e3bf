// The Ping codecs (heads/ping, heads/ping1d, heads/ping360) checked against
// the one table of the messages they speak, server/src/heads/ping/messages.json:
// every message of the table has a codec here and no codec is missing from
// it; each encodes what the table lays out (fields in its order, of its
// types, reserved bytes 0, a vector after its u16 length) and decodes it back.
// The table is checked against brping by server/src/heads/ping/test_ping_layout.py.
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "heads/ping1d/ping1d_messages.hpp"
#include "heads/ping360/ping360_messages.hpp"

using namespace sonarsim::heads;

namespace {

using Value = std::variant<std::uint64_t, std::string>;
using Values = std::map<std::string, Value>;

// A codec seen through the table's field names.
struct Codec {
    std::function<std::string(const Values&)> encode;
    std::function<Values(const std::string&)> decode;
};

template <typename M>
struct Field {
    std::string name;
    std::function<void(M&, const Value&)> set;
    std::function<Value(const M&)> get;
};

// `member` may be of a base of M (the Ping1D distance fields).
template <typename M, typename T, typename C>
Field<M> field(std::string name, T C::*member) {
    if constexpr (std::is_same_v<T, std::string>)
        return {name, [member](M& m, const Value& v) { m.*member = std::get<std::string>(v); },
                [member](const M& m) { return Value(m.*member); }};
    else
        return {name, [member](M& m, const Value& v) { m.*member = T(std::get<std::uint64_t>(v)); },
                [member](const M& m) { return Value(std::uint64_t(m.*member)); }};
}

template <typename M>
std::pair<const std::uint16_t, Codec> codec(std::vector<Field<M>> fields = {}) {
    Codec c;
    c.encode = [fields](const Values& values) {
        M m;
        for (const auto& f : fields) f.set(m, values.at(f.name));
        return m.encode();
    };
    c.decode = [fields](const std::string& payload) {
        const M m = M::decode(payload);
        Values out;
        for (const auto& f : fields) out[f.name] = f.get(m);
        return out;
    };
    return {M::id, c};
}

// A message of one field, `value`.
template <typename M>
std::pair<const std::uint16_t, Codec> one(const char* name) {
    return codec<M>({field<M>(name, &M::value)});
}

template <typename M>
std::vector<Field<M>> ping360Settings() {
    return {field<M>("mode", &M::mode),
            field<M>("gain_setting", &M::gainSetting),
            field<M>("angle", &M::angle),
            field<M>("transmit_duration", &M::transmitDuration),
            field<M>("sample_period", &M::samplePeriod),
            field<M>("transmit_frequency", &M::transmitFrequency)};
}

template <typename M>
std::vector<Field<M>> distanceFields() {
    return {field<M>("distance", &M::distance),
            field<M>("confidence", &M::confidence),
            field<M>("transmit_duration", &M::transmitDuration),
            field<M>("ping_number", &M::pingNumber),
            field<M>("scan_start", &M::scanStart),
            field<M>("scan_length", &M::scanLength),
            field<M>("gain_setting", &M::gainSetting)};
}

template <typename M>
std::vector<Field<M>> operator+(std::vector<Field<M>> a, std::vector<Field<M>> b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// The C++ member behind each of the table's field names; reserved bytes have none.
const std::map<std::uint16_t, Codec>& codecs() {
    using namespace ping1d;
    namespace p360 = ping360;
    using p360::AutoDeviceData, p360::AutoTransmit, p360::DeviceData, p360::Transducer;
    static const std::map<std::uint16_t, Codec> all{
        codec<Ack>({field<Ack>("acked_id", &Ack::ackedId)}),
        codec<Nack>({field<Nack>("nacked_id", &Nack::nackedId), field<Nack>("nack_message", &Nack::text)}),
        codec<DeviceInformation>(
            {field<DeviceInformation>("device_type", &DeviceInformation::deviceType),
             field<DeviceInformation>("device_revision", &DeviceInformation::deviceRevision),
             field<DeviceInformation>("firmware_version_major", &DeviceInformation::firmwareMajor),
             field<DeviceInformation>("firmware_version_minor", &DeviceInformation::firmwareMinor),
             field<DeviceInformation>("firmware_version_patch", &DeviceInformation::firmwarePatch)}),
        codec<ProtocolVersion>({field<ProtocolVersion>("version_major", &ProtocolVersion::major),
                                field<ProtocolVersion>("version_minor", &ProtocolVersion::minor),
                                field<ProtocolVersion>("version_patch", &ProtocolVersion::patch)}),
        codec<GeneralRequest>({field<GeneralRequest>("requested_id", &GeneralRequest::requestedId)}),
        one<SetDeviceIdCommon>("device_id"),
        one<SetDeviceId>("device_id"),
        codec<SetRange>({field<SetRange>("scan_start", &SetRange::scanStart),
                         field<SetRange>("scan_length", &SetRange::scanLength)}),
        one<SetSpeedOfSound>("speed_of_sound"),
        one<SetModeAuto>("mode_auto"),
        one<SetPingInterval>("ping_interval"),
        one<SetGainSetting>("gain_setting"),
        one<SetPingEnable>("ping_enabled"),
        codec<GotoBootloader>(),
        codec<FirmwareVersion>(
            {field<FirmwareVersion>("device_type", &FirmwareVersion::deviceType),
             field<FirmwareVersion>("device_model", &FirmwareVersion::deviceModel),
             field<FirmwareVersion>("firmware_version_major", &FirmwareVersion::firmwareVersionMajor),
             field<FirmwareVersion>("firmware_version_minor", &FirmwareVersion::firmwareVersionMinor)}),
        one<DeviceId>("device_id"),
        one<Voltage5>("voltage_5"),
        one<SpeedOfSound>("speed_of_sound"),
        codec<Range>({field<Range>("scan_start", &Range::scanStart), field<Range>("scan_length", &Range::scanLength)}),
        one<ModeAuto>("mode_auto"),
        one<PingInterval>("ping_interval"),
        one<GainSetting>("gain_setting"),
        one<TransmitDuration>("transmit_duration"),
        codec<GeneralInfo>({field<GeneralInfo>("firmware_version_major", &GeneralInfo::firmwareVersionMajor),
                            field<GeneralInfo>("firmware_version_minor", &GeneralInfo::firmwareVersionMinor),
                            field<GeneralInfo>("voltage_5", &GeneralInfo::voltage5),
                            field<GeneralInfo>("ping_interval", &GeneralInfo::pingInterval),
                            field<GeneralInfo>("gain_setting", &GeneralInfo::gainSetting),
                            field<GeneralInfo>("mode_auto", &GeneralInfo::modeAuto)}),
        codec<DistanceSimple>({field<DistanceSimple>("distance", &DistanceSimple::distance),
                               field<DistanceSimple>("confidence", &DistanceSimple::confidence)}),
        codec<Distance>(distanceFields<Distance>()),
        one<ProcessorTemperature>("processor_temperature"),
        one<PcbTemperature>("pcb_temperature"),
        one<PingEnable>("ping_enabled"),
        codec<Profile>(distanceFields<Profile>() + std::vector{field<Profile>("profile_data", &Profile::profileData)}),
        one<ContinuousStart>("id"),
        one<ContinuousStop>("id"),
        codec<p360::SetDeviceId>({field<p360::SetDeviceId>("id", &p360::SetDeviceId::deviceId)}),
        codec<DeviceData>(ping360Settings<DeviceData>() +
                          std::vector{field<DeviceData>("number_of_samples", &DeviceData::numberOfSamples),
                                      field<DeviceData>("data", &DeviceData::data)}),
        codec<AutoDeviceData>(ping360Settings<AutoDeviceData>() +
                              std::vector{field<AutoDeviceData>("start_angle", &AutoDeviceData::startAngle),
                                          field<AutoDeviceData>("stop_angle", &AutoDeviceData::stopAngle),
                                          field<AutoDeviceData>("num_steps", &AutoDeviceData::numSteps),
                                          field<AutoDeviceData>("delay", &AutoDeviceData::delay),
                                          field<AutoDeviceData>("number_of_samples", &AutoDeviceData::numberOfSamples),
                                          field<AutoDeviceData>("data", &AutoDeviceData::data)}),
        codec<p360::Reset>({field<p360::Reset>("bootloader", &p360::Reset::bootloader)}),
        codec<Transducer>(ping360Settings<Transducer>() +
                          std::vector{field<Transducer>("number_of_samples", &Transducer::numberOfSamples),
                                      field<Transducer>("transmit", &Transducer::transmit)}),
        codec<AutoTransmit>({field<AutoTransmit>("mode", &AutoTransmit::mode),
                             field<AutoTransmit>("gain_setting", &AutoTransmit::gainSetting),
                             field<AutoTransmit>("transmit_duration", &AutoTransmit::transmitDuration),
                             field<AutoTransmit>("sample_period", &AutoTransmit::samplePeriod),
                             field<AutoTransmit>("transmit_frequency", &AutoTransmit::transmitFrequency),
                             field<AutoTransmit>("number_of_samples", &AutoTransmit::numberOfSamples),
                             field<AutoTransmit>("start_angle", &AutoTransmit::startAngle),
                             field<AutoTransmit>("stop_angle", &AutoTransmit::stopAngle),
                             field<AutoTransmit>("num_steps", &AutoTransmit::numSteps),
                             field<AutoTransmit>("delay", &AutoTransmit::delay)}),
        codec<p360::MotorOff>(),
    };
    return all;
}

// The table's messages, by id.
std::map<std::uint16_t, nlohmann::json> table() {
    std::ifstream in(SONARSIM_SOURCE_DIR "/server/src/heads/ping/messages.json");
    const nlohmann::json doc = nlohmann::json::parse(in);
    std::map<std::uint16_t, nlohmann::json> out;
    for (const auto& [device, messages] : doc.at("messages").items())
        for (const auto& m : messages) out[m.at("id").get<std::uint16_t>()] = m;
    return out;
}

int bytesOf(const std::string& type) { return type == "u8" ? 1 : type == "u16" ? 2 : type == "u32" ? 4 : 0; }

void putLittleEndian(std::string& out, std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(char((v >> (8 * i)) & 0xFF));
}

// Distinct values within each field's type; a vector's and a string's bytes.
Values sampleValues(const nlohmann::json& message) {
    Values v;
    int i = 0;
    for (const auto& f : message.at("payload")) {
        const std::string type = f.at("type");
        const std::string name = f.at("name");
        ++i;
        if (type == "vector")
            v[name] = std::string("\x00\x07\x80\xff", 4);
        else if (type == "string")
            v[name] = std::string("unknown message id 9");
        else if (name != "reserved")
            v[name] = std::uint64_t(i) * 100003u % (std::uint64_t(1) << (8 * bytesOf(type)));
    }
    return v;
}

// The payload as the table lays it out.
std::string pack(const nlohmann::json& message, const Values& values) {
    std::string out;
    for (const auto& f : message.at("payload")) {
        const std::string type = f.at("type");
        const std::string name = f.at("name");
        if (type == "vector") {
            const auto& bytes = std::get<std::string>(values.at(name));
            putLittleEndian(out, bytes.size(), bytesOf(f.at("sizetype")));
            out += bytes;
        } else if (type == "string") {
            out += std::get<std::string>(values.at(name));
        } else {
            putLittleEndian(out, name == "reserved" ? 0 : std::get<std::uint64_t>(values.at(name)), bytesOf(type));
        }
    }
    return out;
}

std::size_t fixedSize(const nlohmann::json& message) {
    std::size_t n = 0;
    for (const auto& f : message.at("payload"))
        n += f.at("type") == "vector" ? bytesOf(f.at("sizetype")) : bytesOf(f.at("type"));
    return n;
}

}  // namespace

TEST(PingTable, EveryMessageOfTheTableHasACodecAndNoCodecIsMissingFromIt) {
    std::set<std::uint16_t> inTable, coded;
    for (const auto& [id, m] : table()) inTable.insert(id);
    for (const auto& [id, c] : codecs()) coded.insert(id);
    EXPECT_EQ(inTable, coded);
    EXPECT_EQ(inTable.size(), 39u);
}

TEST(PingTable, EachCodecEncodesAndDecodesTheTablesLayout) {
    for (const auto& [id, m] : table()) {
        const auto codec = codecs().find(id);
        if (codec == codecs().end()) continue;  // the test above fails
        const Values values = sampleValues(m);
        const std::string payload = pack(m, values);
        EXPECT_EQ(codec->second.encode(values), payload) << m.at("name");
        EXPECT_EQ(codec->second.decode(payload), values) << m.at("name");
        if (fixedSize(m) == 0) continue;
        EXPECT_THROW(codec->second.decode(payload.substr(0, fixedSize(m) - 1)), ping::LayoutError) << m.at("name");
    }
}

TEST(PingTable, Ping1dNamesEachIdAsTheTableDoes) {
    for (const auto& [id, m] : table()) {
        if (id >= ping360::id::SetDeviceId) continue;  // the Ping360's own
        EXPECT_EQ(ping1d::messageName(id), m.at("name").get<std::string>()) << id;
    }
}
