// The Ping1D's own Ping protocol messages (ids 1000-1999), over the common
// framing of heads/ping. Layouts: heads/ping/messages.json (checked by
// server/src/heads/ping/ping_table_test.cpp), from ping-protocol src/definitions/ping1d.json;
// docs/wire-formats.md §1.5. Every field little-endian, units as on the wire.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "heads/ping/payload.hpp"
#include "heads/ping/ping_protocol.hpp"

namespace sonarsim::heads::ping1d {

using ping::Ack;
using ping::DeviceInformation;
using ping::encode;
using ping::GeneralRequest;
using ping::LayoutError;
using ping::Message;
using ping::message;
using ping::Nack;
using ping::Parser;
using ping::ProtocolVersion;

namespace id {
using namespace ping::id;
constexpr std::uint16_t SetDeviceIdCommon = 100;  // common.json's set_device_id
constexpr std::uint16_t SetDeviceId = 1000;
constexpr std::uint16_t SetRange = 1001;
constexpr std::uint16_t SetSpeedOfSound = 1002;
constexpr std::uint16_t SetModeAuto = 1003;
constexpr std::uint16_t SetPingInterval = 1004;
constexpr std::uint16_t SetGainSetting = 1005;
constexpr std::uint16_t SetPingEnable = 1006;
constexpr std::uint16_t GotoBootloader = 1100;
constexpr std::uint16_t FirmwareVersion = 1200;
constexpr std::uint16_t DeviceId = 1201;
constexpr std::uint16_t Voltage5 = 1202;
constexpr std::uint16_t SpeedOfSound = 1203;
constexpr std::uint16_t Range = 1204;
constexpr std::uint16_t ModeAuto = 1205;
constexpr std::uint16_t PingInterval = 1206;
constexpr std::uint16_t GainSetting = 1207;
constexpr std::uint16_t TransmitDuration = 1208;
constexpr std::uint16_t GeneralInfo = 1210;
constexpr std::uint16_t DistanceSimple = 1211;
constexpr std::uint16_t Distance = 1212;
constexpr std::uint16_t ProcessorTemperature = 1213;
constexpr std::uint16_t PcbTemperature = 1214;
constexpr std::uint16_t PingEnable = 1215;
constexpr std::uint16_t Profile = 1300;
constexpr std::uint16_t ContinuousStart = 1400;
constexpr std::uint16_t ContinuousStop = 1401;
}  // namespace id

// The spec's name of a message id ("set_range"), or "" for one it does not define.
const char* messageName(std::uint16_t messageId);

// Points in a profile: the firmware's fixed 200 (ping-firmware-oss
// config.h PROFILE_MSG_BUFFER_SIZE; brping's ping1d-simulation.py).
constexpr std::size_t kProfilePoints = 200;
// profile: 26 bytes of fields, then its points; the biggest Ping1D payload.
constexpr std::size_t kMaxPayload = 26 + kProfilePoints;

// A message whose payload is one field of type T; `value` is it.
template <std::uint16_t Id, typename T>
struct OneField {
    static_assert(sizeof(T) == 1 || sizeof(T) == 2 || sizeof(T) == 4);
    static constexpr std::uint16_t id = Id;
    T value = 0;

    std::string encode() const {
        ping::Writer w;
        if constexpr (sizeof(T) == 1)
            w.u8(value);
        else if constexpr (sizeof(T) == 2)
            w.u16(value);
        else
            w.u32(value);
        return w.out;
    }
    static OneField decode(const std::string& payload) {
        ping::expectLength(messageName(Id), payload, sizeof(T));
        ping::Reader r{payload};
        if constexpr (sizeof(T) == 1)
            return {r.u8()};
        else if constexpr (sizeof(T) == 2)
            return {r.u16()};
        else
            return {r.u32()};
    }
};

using SetDeviceId = OneField<id::SetDeviceId, std::uint8_t>;  // 0-254
using SetDeviceIdCommon = OneField<id::SetDeviceIdCommon, std::uint8_t>;
using SetSpeedOfSound = OneField<id::SetSpeedOfSound, std::uint32_t>;  // mm/s
using SetModeAuto = OneField<id::SetModeAuto, std::uint8_t>;           // 0 manual, 1 auto
using SetPingInterval = OneField<id::SetPingInterval, std::uint16_t>;  // ms
using SetGainSetting = OneField<id::SetGainSetting, std::uint8_t>;     // index 0-6
using SetPingEnable = OneField<id::SetPingEnable, std::uint8_t>;       // 0/1
using ContinuousStart = OneField<id::ContinuousStart, std::uint16_t>;  // the id to stream
using ContinuousStop = OneField<id::ContinuousStop, std::uint16_t>;
using DeviceId = OneField<id::DeviceId, std::uint8_t>;
using Voltage5 = OneField<id::Voltage5, std::uint16_t>;          // mV
using SpeedOfSound = OneField<id::SpeedOfSound, std::uint32_t>;  // mm/s
using ModeAuto = OneField<id::ModeAuto, std::uint8_t>;
using PingInterval = OneField<id::PingInterval, std::uint16_t>;                  // ms
using GainSetting = OneField<id::GainSetting, std::uint32_t>;                    // u32 here, u8 in set_gain_setting
using TransmitDuration = OneField<id::TransmitDuration, std::uint16_t>;          // µs
using ProcessorTemperature = OneField<id::ProcessorTemperature, std::uint16_t>;  // cC (0.01 °C)
using PcbTemperature = OneField<id::PcbTemperature, std::uint16_t>;              // cC
using PingEnable = OneField<id::PingEnable, std::uint8_t>;

// set_range and range: the same two fields.
template <std::uint16_t Id>
struct RangeFields {
    static constexpr std::uint16_t id = Id;
    std::uint32_t scanStart = 0, scanLength = 0;  // mm from the transducer; mm
    std::string encode() const { return ping::Writer().u32(scanStart).u32(scanLength).out; }
    static RangeFields decode(const std::string& payload) {
        ping::expectLength(messageName(Id), payload, 8);
        ping::Reader r{payload};
        const std::uint32_t start = r.u32();
        return {start, r.u32()};
    }
};

using SetRange = RangeFields<id::SetRange>;
using Range = RangeFields<id::Range>;

struct GotoBootloader {
    static constexpr std::uint16_t id = id::GotoBootloader;
    std::string encode() const { return {}; }
    static GotoBootloader decode(const std::string& payload);
};

struct FirmwareVersion {
    static constexpr std::uint16_t id = id::FirmwareVersion;
    std::uint8_t deviceType = 0;   // 1: echosounder
    std::uint8_t deviceModel = 0;  // 1: Ping1D
    std::uint16_t firmwareVersionMajor = 0, firmwareVersionMinor = 0;
    std::string encode() const;
    static FirmwareVersion decode(const std::string& payload);
};

struct GeneralInfo {
    static constexpr std::uint16_t id = id::GeneralInfo;
    std::uint16_t firmwareVersionMajor = 0, firmwareVersionMinor = 0;
    std::uint16_t voltage5 = 0;      // mV
    std::uint16_t pingInterval = 0;  // ms
    std::uint8_t gainSetting = 0, modeAuto = 0;
    std::string encode() const;
    static GeneralInfo decode(const std::string& payload);
};

struct DistanceSimple {
    static constexpr std::uint16_t id = id::DistanceSimple;
    std::uint32_t distance = 0;   // mm
    std::uint8_t confidence = 0;  // %
    std::string encode() const;
    static DistanceSimple decode(const std::string& payload);
};

// The fields distance and profile share, in this order.
struct DistanceFields {
    std::uint32_t distance = 0;                   // mm
    std::uint16_t confidence = 0;                 // %
    std::uint16_t transmitDuration = 0;           // µs
    std::uint32_t pingNumber = 0;                 // pings since boot
    std::uint32_t scanStart = 0, scanLength = 0;  // mm
    std::uint32_t gainSetting = 0;
};

struct Distance : DistanceFields {
    static constexpr std::uint16_t id = id::Distance;
    std::string encode() const;
    static Distance decode(const std::string& payload);
};

// profile_data: u8 strengths, nearest first; point i at scan_start + i · scan_length / N.
struct Profile : DistanceFields {
    static constexpr std::uint16_t id = id::Profile;
    std::string profileData;  // its u16 length prefix is its size
    std::string encode() const;
    static Profile decode(const std::string& payload);
};

}  // namespace sonarsim::heads::ping1d
