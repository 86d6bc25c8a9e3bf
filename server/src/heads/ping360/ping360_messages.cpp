#include "heads/ping360/ping360_messages.hpp"

#include <stdexcept>

#include "heads/ping/payload.hpp"

namespace sonarsim::heads::ping360 {

namespace {

using ping::expectAtLeast;
using ping::expectLength;
using ping::Reader;
using ping::Writer;

// The u16 data_length before a vector must count exactly the bytes after it.
std::string vectorTail(const char* name, Reader& r) {
    const std::size_t declared = r.u16();
    std::string data = r.rest();
    if (data.size() != declared)
        throw LayoutError(std::string(name) + ": data_length is " + std::to_string(declared) + ", but " +
                          std::to_string(data.size()) + " bytes follow");
    return data;
}

std::uint16_t dataLength(const char* name, const std::string& data) {
    if (data.size() > kMaxSamples)
        throw std::length_error(std::string(name) + ": " + std::to_string(data.size()) + " samples, at most " +
                                std::to_string(kMaxSamples));
    return std::uint16_t(data.size());
}

// The six fields transducer, device_data and auto_device_data begin with,
// in this order (docs/wire-formats.md §1.3).
template <typename M>
Writer& writeSettings(Writer& w, const M& m) {
    return w.u8(m.mode)
        .u8(m.gainSetting)
        .u16(m.angle)
        .u16(m.transmitDuration)
        .u16(m.samplePeriod)
        .u16(m.transmitFrequency);
}

template <typename M>
void readSettings(Reader& r, M& m) {
    m.mode = r.u8();
    m.gainSetting = r.u8();
    m.angle = r.u16();
    m.transmitDuration = r.u16();
    m.samplePeriod = r.u16();
    m.transmitFrequency = r.u16();
}

}  // namespace

std::string SetDeviceId::encode() const { return Writer().u8(deviceId).u8(0).out; }

SetDeviceId SetDeviceId::decode(const std::string& payload) {
    expectLength("set_device_id", payload, 2);
    return SetDeviceId{std::uint8_t(payload[0])};
}

std::string DeviceData::encode() const {
    Writer w;
    writeSettings(w, *this).u16(numberOfSamples).u16(dataLength("device_data", data));
    return w.out + data;
}

DeviceData DeviceData::decode(const std::string& payload) {
    expectAtLeast("device_data", payload, 14);
    Reader r{payload};
    DeviceData m;
    readSettings(r, m);
    m.numberOfSamples = r.u16();
    m.data = vectorTail("device_data", r);
    return m;
}

std::string AutoDeviceData::encode() const {
    Writer w;
    writeSettings(w, *this).u16(startAngle).u16(stopAngle).u8(numSteps).u8(delay).u16(numberOfSamples);
    w.u16(dataLength("auto_device_data", data));
    return w.out + data;
}

AutoDeviceData AutoDeviceData::decode(const std::string& payload) {
    expectAtLeast("auto_device_data", payload, 20);
    Reader r{payload};
    AutoDeviceData m;
    readSettings(r, m);
    m.startAngle = r.u16();
    m.stopAngle = r.u16();
    m.numSteps = r.u8();
    m.delay = r.u8();
    m.numberOfSamples = r.u16();
    m.data = vectorTail("auto_device_data", r);
    return m;
}

std::string Reset::encode() const { return Writer().u8(bootloader).u8(0).out; }

Reset Reset::decode(const std::string& payload) {
    expectLength("reset", payload, 2);
    return Reset{std::uint8_t(payload[0])};
}

std::string Transducer::encode() const {
    Writer w;
    writeSettings(w, *this).u16(numberOfSamples).u8(transmit).u8(0);
    return w.out;
}

Transducer Transducer::decode(const std::string& payload) {
    expectLength("transducer", payload, 14);
    Reader r{payload};
    Transducer m;
    readSettings(r, m);
    m.numberOfSamples = r.u16();
    m.transmit = r.u8();
    return m;
}

std::string AutoTransmit::encode() const {
    Writer w;
    w.u8(mode).u8(gainSetting).u16(transmitDuration).u16(samplePeriod).u16(transmitFrequency);
    w.u16(numberOfSamples).u16(startAngle).u16(stopAngle).u8(numSteps).u8(delay);
    return w.out;
}

AutoTransmit AutoTransmit::decode(const std::string& payload) {
    expectLength("auto_transmit", payload, 16);
    Reader r{payload};
    AutoTransmit m;
    m.mode = r.u8();
    m.gainSetting = r.u8();
    m.transmitDuration = r.u16();
    m.samplePeriod = r.u16();
    m.transmitFrequency = r.u16();
    m.numberOfSamples = r.u16();
    m.startAngle = r.u16();
    m.stopAngle = r.u16();
    m.numSteps = r.u8();
    m.delay = r.u8();
    return m;
}

MotorOff MotorOff::decode(const std::string& payload) {
    expectLength("motor_off", payload, 0);
    return MotorOff{};
}

}  // namespace sonarsim::heads::ping360
