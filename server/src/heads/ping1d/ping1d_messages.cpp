#include "heads/ping1d/ping1d_messages.hpp"

#include <stdexcept>

namespace sonarsim::heads::ping1d {

namespace {

using ping::expectAtLeast;
using ping::expectLength;
using ping::Reader;
using ping::Writer;

Writer& writeDistance(Writer& w, const DistanceFields& d) {
    return w.u32(d.distance)
        .u16(d.confidence)
        .u16(d.transmitDuration)
        .u32(d.pingNumber)
        .u32(d.scanStart)
        .u32(d.scanLength)
        .u32(d.gainSetting);
}

void readDistance(Reader& r, DistanceFields& d) {
    d.distance = r.u32();
    d.confidence = r.u16();
    d.transmitDuration = r.u16();
    d.pingNumber = r.u32();
    d.scanStart = r.u32();
    d.scanLength = r.u32();
    d.gainSetting = r.u32();
}

}  // namespace

const char* messageName(std::uint16_t messageId) {
    switch (messageId) {
        case id::Ack:
            return "ack";
        case id::Nack:
            return "nack";
        case id::AsciiText:
            return "ascii_text";
        case id::DeviceInformation:
            return "device_information";
        case id::ProtocolVersion:
            return "protocol_version";
        case id::GeneralRequest:
            return "general_request";
        case id::SetDeviceIdCommon:
            return "set_device_id";
        case id::SetDeviceId:
            return "set_device_id";
        case id::SetRange:
            return "set_range";
        case id::SetSpeedOfSound:
            return "set_speed_of_sound";
        case id::SetModeAuto:
            return "set_mode_auto";
        case id::SetPingInterval:
            return "set_ping_interval";
        case id::SetGainSetting:
            return "set_gain_setting";
        case id::SetPingEnable:
            return "set_ping_enable";
        case id::GotoBootloader:
            return "goto_bootloader";
        case id::FirmwareVersion:
            return "firmware_version";
        case id::DeviceId:
            return "device_id";
        case id::Voltage5:
            return "voltage_5";
        case id::SpeedOfSound:
            return "speed_of_sound";
        case id::Range:
            return "range";
        case id::ModeAuto:
            return "mode_auto";
        case id::PingInterval:
            return "ping_interval";
        case id::GainSetting:
            return "gain_setting";
        case id::TransmitDuration:
            return "transmit_duration";
        case id::GeneralInfo:
            return "general_info";
        case id::DistanceSimple:
            return "distance_simple";
        case id::Distance:
            return "distance";
        case id::ProcessorTemperature:
            return "processor_temperature";
        case id::PcbTemperature:
            return "pcb_temperature";
        case id::PingEnable:
            return "ping_enable";
        case id::Profile:
            return "profile";
        case id::ContinuousStart:
            return "continuous_start";
        case id::ContinuousStop:
            return "continuous_stop";
        default:
            return "";
    }
}

GotoBootloader GotoBootloader::decode(const std::string& payload) {
    expectLength("goto_bootloader", payload, 0);
    return {};
}

std::string FirmwareVersion::encode() const {
    return Writer().u8(deviceType).u8(deviceModel).u16(firmwareVersionMajor).u16(firmwareVersionMinor).out;
}

FirmwareVersion FirmwareVersion::decode(const std::string& payload) {
    expectLength("firmware_version", payload, 6);
    Reader r{payload};
    FirmwareVersion m;
    m.deviceType = r.u8();
    m.deviceModel = r.u8();
    m.firmwareVersionMajor = r.u16();
    m.firmwareVersionMinor = r.u16();
    return m;
}

std::string GeneralInfo::encode() const {
    return Writer()
        .u16(firmwareVersionMajor)
        .u16(firmwareVersionMinor)
        .u16(voltage5)
        .u16(pingInterval)
        .u8(gainSetting)
        .u8(modeAuto)
        .out;
}

GeneralInfo GeneralInfo::decode(const std::string& payload) {
    expectLength("general_info", payload, 10);
    Reader r{payload};
    GeneralInfo m;
    m.firmwareVersionMajor = r.u16();
    m.firmwareVersionMinor = r.u16();
    m.voltage5 = r.u16();
    m.pingInterval = r.u16();
    m.gainSetting = r.u8();
    m.modeAuto = r.u8();
    return m;
}

std::string DistanceSimple::encode() const { return Writer().u32(distance).u8(confidence).out; }

DistanceSimple DistanceSimple::decode(const std::string& payload) {
    expectLength("distance_simple", payload, 5);
    Reader r{payload};
    DistanceSimple m;
    m.distance = r.u32();
    m.confidence = r.u8();
    return m;
}

std::string Distance::encode() const {
    Writer w;
    return writeDistance(w, *this).out;
}

Distance Distance::decode(const std::string& payload) {
    expectLength("distance", payload, 24);
    Reader r{payload};
    Distance m;
    readDistance(r, m);
    return m;
}

std::string Profile::encode() const {
    if (profileData.size() > 0xFFFF)
        throw std::length_error("profile: " + std::to_string(profileData.size()) + " points do not fit the u16 length");
    Writer w;
    writeDistance(w, *this).u16(std::uint16_t(profileData.size()));
    return w.out + profileData;
}

Profile Profile::decode(const std::string& payload) {
    expectAtLeast("profile", payload, 26);
    Reader r{payload};
    Profile m;
    readDistance(r, m);
    const std::size_t declared = r.u16();
    m.profileData = r.rest();
    if (m.profileData.size() != declared)
        throw LayoutError("profile: profile_data_length is " + std::to_string(declared) + ", but " +
                          std::to_string(m.profileData.size()) + " bytes follow");
    return m;
}

}  // namespace sonarsim::heads::ping1d
