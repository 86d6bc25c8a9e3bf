// The Ping360's own Ping protocol messages (ids 2000-2999), over the
// common framing of heads/ping. Layouts: heads/ping/messages.json (checked
// by server/src/heads/ping/ping_table_test.cpp); docs/wire-formats.md §1.3.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "heads/ping/ping_protocol.hpp"

namespace sonarsim::heads::ping360 {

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
constexpr std::uint16_t SetDeviceId = 2000;
constexpr std::uint16_t DeviceData = 2300;
constexpr std::uint16_t AutoDeviceData = 2301;
constexpr std::uint16_t Reset = 2600;
constexpr std::uint16_t Transducer = 2601;
constexpr std::uint16_t AutoTransmit = 2602;
constexpr std::uint16_t MotorOff = 2903;
}  // namespace id

// The most samples a Ping360 takes per ping, and so the biggest legal
// payload: auto_device_data's 20 bytes of fields plus 1200 samples.
constexpr std::size_t kMaxSamples = 1200;
constexpr std::size_t kMaxPayload = 20 + kMaxSamples;

struct SetDeviceId {
    static constexpr std::uint16_t id = id::SetDeviceId;
    std::uint8_t deviceId = 0;  // 1-254
    std::string encode() const;
    static SetDeviceId decode(const std::string& payload);
};

// Units as on the wire: angle in gradians (400 a turn), transmitDuration in
// µs, samplePeriod in 25 ns ticks, transmitFrequency in kHz.
struct DeviceData {
    static constexpr std::uint16_t id = id::DeviceData;
    std::uint8_t mode = 0, gainSetting = 0;
    std::uint16_t angle = 0, transmitDuration = 0, samplePeriod = 0, transmitFrequency = 0, numberOfSamples = 0;
    std::string data;  // u8 intensities, nearest first; data_length is its size
    std::string encode() const;
    static DeviceData decode(const std::string& payload);
};

struct AutoDeviceData {
    static constexpr std::uint16_t id = id::AutoDeviceData;
    std::uint8_t mode = 0, gainSetting = 0;
    std::uint16_t angle = 0, transmitDuration = 0, samplePeriod = 0, transmitFrequency = 0;
    std::uint16_t startAngle = 0, stopAngle = 0;
    std::uint8_t numSteps = 0, delay = 0;  // gradians per step; ms
    std::uint16_t numberOfSamples = 0;
    std::string data;
    std::string encode() const;
    static AutoDeviceData decode(const std::string& payload);
};

struct Reset {
    static constexpr std::uint16_t id = id::Reset;
    std::uint8_t bootloader = 0;
    std::string encode() const;
    static Reset decode(const std::string& payload);
};

struct Transducer {
    static constexpr std::uint16_t id = id::Transducer;
    std::uint8_t mode = 0, gainSetting = 0;
    std::uint16_t angle = 0, transmitDuration = 0, samplePeriod = 0, transmitFrequency = 0, numberOfSamples = 0;
    std::uint8_t transmit = 0;  // 0: move only; 1: ping once there
    std::string encode() const;
    static Transducer decode(const std::string& payload);
};

struct AutoTransmit {
    static constexpr std::uint16_t id = id::AutoTransmit;
    std::uint8_t mode = 0, gainSetting = 0;
    std::uint16_t transmitDuration = 0, samplePeriod = 0, transmitFrequency = 0, numberOfSamples = 0;
    std::uint16_t startAngle = 0, stopAngle = 0;
    std::uint8_t numSteps = 0, delay = 0;
    std::string encode() const;
    static AutoTransmit decode(const std::string& payload);
};

struct MotorOff {
    static constexpr std::uint16_t id = id::MotorOff;
    std::string encode() const { return {}; }
    static MotorOff decode(const std::string& payload);
};

}  // namespace sonarsim::heads::ping360
